//! Guidance (DESIGN §6.1): where each deputy should be and how it should
//! point, at any time, with the derivatives the SDRE feed-forward needs:
//! ρ_T, ρ̇_T, ρ̈_T in the chief's Hill frame and a target frame T with ω_T, ω̇_T
//! ([`crate::gnc::model::target`]).
//!
//! - translation: a hold point, a periodic relative orbit (the natural
//!   Keplerian motion of a virtual deputy, [`relative_orbit`]), the J2-free
//!   target (the natural J2 motion of a virtual deputy from drift-free initial
//!   conditions, [`natural`]), and transfers between any two of them, as a
//!   step or smooth over a given time ([`profile`]);
//! - attitude ([`attitude`]): Hill-aligned, inertial, any body axis at the
//!   chief or at the Sun, and slews between them.
//!
//! Configuration and run state are separate: [`GuidanceConfig`] (with
//! [`TranslationTarget`] and [`AttitudeTarget`]) is plain data, what a
//! scenario holds; [`Guidance`] is built from it by the flight software and
//! owns what changes during a run (the J2-free target's propagated pair).
//!
//! Not here yet: Proba-3's apogee arc (its own mission issue).

pub mod attitude;
pub mod natural;
pub mod profile;
pub mod relative_orbit;

pub use attitude::{axis_onto_x, AttitudeTarget, AttitudeTargetError, BodyAxis};
pub use natural::{J2FreePropagator, J2FreeTarget, ShootingReport};
pub use relative_orbit::{RelativeOrbit, RelativeOrbitError};

use crate::gnc::model::chief::{ChiefState, ChiefView};
use crate::gnc::model::target::{RelativeState, TargetState};
use nalgebra::Vector3;

/// Where the deputy should be (configuration).
#[derive(Debug, Clone, PartialEq)]
pub enum TranslationTarget {
    /// A fixed Hill-frame position, m.
    HoldPoint(Vector3<f64>),
    /// A periodic relative orbit.
    RelativeOrbit(RelativeOrbit),
    /// The natural J2 motion from drift-free initial conditions ([`natural`]).
    J2Free(J2FreeTarget),
    /// From one target to another: `ρ_T = (1 − s) ρ_from + s ρ_to` with the
    /// quintic smoothstep s over `duration_s` from `start_s` (0: a step).
    Transfer { from: Box<TranslationTarget>, to: Box<TranslationTarget>, start_s: f64, duration_s: f64 },
}

/// A deputy's translation and attitude targets together (configuration).
#[derive(Debug, Clone, PartialEq)]
pub struct GuidanceConfig {
    pub translation: TranslationTarget,
    pub attitude: AttitudeTarget,
}

/// A time at which the target changes its law: the start or end of a
/// transfer or a slew (an integration boundary of the runner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceEvent {
    /// s since the epoch.
    pub time_s: f64,
    pub what: GuidanceEventKind,
}

/// What happens at a [`GuidanceEvent`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GuidanceEventKind {
    TransferStart,
    TransferEnd,
    SlewStart,
    SlewEnd,
}

impl GuidanceEventKind {
    /// As written in reports.
    pub fn describe(&self) -> &'static str {
        match self {
            Self::TransferStart => "reconfiguration starts",
            Self::TransferEnd => "reconfiguration ends",
            Self::SlewStart => "slew starts",
            Self::SlewEnd => "slew ends",
        }
    }
}

impl GuidanceConfig {
    /// Whether a target is propagated (a J2-free one: its cost grows with
    /// the time spanned).
    pub fn has_propagated_target(&self) -> bool {
        fn propagated(t: &TranslationTarget) -> bool {
            match t {
                TranslationTarget::J2Free(_) => true,
                TranslationTarget::Transfer { from, to, .. } => propagated(from) || propagated(to),
                _ => false,
            }
        }
        propagated(&self.translation)
    }

    /// Every start and end of a transfer or slew, in time order.
    pub fn events(&self) -> Vec<GuidanceEvent> {
        let mut out = Vec::new();
        translation_events(&self.translation, &mut out);
        attitude_events(&self.attitude, &mut out);
        out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        out
    }
}

fn translation_events(t: &TranslationTarget, out: &mut Vec<GuidanceEvent>) {
    if let TranslationTarget::Transfer { from, to, start_s, duration_s } = t {
        out.push(GuidanceEvent { time_s: *start_s, what: GuidanceEventKind::TransferStart });
        if *duration_s > 0.0 {
            out.push(GuidanceEvent { time_s: start_s + duration_s, what: GuidanceEventKind::TransferEnd });
        }
        translation_events(from, out);
        translation_events(to, out);
    }
}

fn attitude_events(a: &AttitudeTarget, out: &mut Vec<GuidanceEvent>) {
    match a {
        AttitudeTarget::Slew { from, to, start_s, duration_s } => {
            out.push(GuidanceEvent { time_s: *start_s, what: GuidanceEventKind::SlewStart });
            if *duration_s > 0.0 {
                out.push(GuidanceEvent { time_s: start_s + duration_s, what: GuidanceEventKind::SlewEnd });
            }
            attitude_events(from, out);
            attitude_events(to, out);
        }
        AttitudeTarget::Offset { base, .. } => attitude_events(base, out),
        _ => {}
    }
}

/// Why guidance cannot produce a target.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GuidanceError {
    #[error("translation target: {0}")]
    RelativeOrbit(#[from] RelativeOrbitError),
    #[error("attitude target: {0}")]
    Attitude(#[from] AttitudeTargetError),
    /// The target came out NaN or infinite (a configuration at the edge of
    /// the representable, e.g. an MRP of 1e300).
    #[error("the target is not finite")]
    NotFinite,
}

/// A translation target being flown: the configuration's tree with the run
/// state of its J2-free parts.
#[derive(Debug, Clone, PartialEq)]
enum Translation {
    Hold(Vector3<f64>),
    Orbit(RelativeOrbit),
    J2Free(J2FreePropagator),
    Transfer { from: Box<Translation>, to: Box<Translation>, start_s: f64, duration_s: f64 },
}

impl Translation {
    fn new(config: &TranslationTarget) -> Self {
        match config {
            TranslationTarget::HoldPoint(p) => Self::Hold(*p),
            TranslationTarget::RelativeOrbit(o) => Self::Orbit(*o),
            TranslationTarget::J2Free(t) => Self::J2Free(J2FreePropagator::new(*t)),
            TranslationTarget::Transfer { from, to, start_s, duration_s } => Self::Transfer {
                from: Box::new(Self::new(from)),
                to: Box::new(Self::new(to)),
                start_s: *start_s,
                duration_s: *duration_s,
            },
        }
    }

    /// ρ_T, ρ̇_T, ρ̈_T at time `t` (s).
    fn evaluate(&mut self, t: f64, chief: &ChiefState) -> Result<RelativeState, GuidanceError> {
        match self {
            Self::Hold(p) => Ok(RelativeState::at_rest(*p)),
            Self::Orbit(orbit) => Ok(orbit.evaluate(chief)?),
            Self::J2Free(target) => Ok(target.evaluate(t, chief)?),
            Self::Transfer { from, to, start_s, duration_s } => {
                let (s, ds, dds) = profile::smoothstep(t, *start_s, *duration_s);
                // Only the side(s) that count are evaluated.
                if s == 0.0 {
                    return from.evaluate(t, chief);
                }
                if s == 1.0 {
                    return to.evaluate(t, chief);
                }
                let (a, b) = (from.evaluate(t, chief)?, to.evaluate(t, chief)?);
                let dp = b.position - a.position;
                let dv = b.velocity - a.velocity;
                Ok(RelativeState {
                    position: a.position + dp * s,
                    velocity: a.velocity + dv * s + dp * ds,
                    acceleration: a.acceleration + (b.acceleration - a.acceleration) * s + dv * (2.0 * ds) + dp * dds,
                })
            }
        }
    }

    /// The J2-free parts' propagation step (see [`Guidance::set_propagation_step`]).
    fn set_step(&mut self, step_s: f64) {
        match self {
            Self::J2Free(p) => p.set_step(step_s),
            Self::Transfer { from, to, .. } => {
                from.set_step(step_s);
                to.set_step(step_s);
            }
            _ => {}
        }
    }

    /// The shooting reports of the J2-free parts started so far.
    fn shootings(&self, out: &mut Vec<ShootingReport>) {
        match self {
            Self::J2Free(p) => out.extend(p.shooting().copied()),
            Self::Transfer { from, to, .. } => {
                from.shootings(out);
                to.shootings(out);
            }
            _ => {}
        }
    }
}

/// A deputy's guidance during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Guidance {
    translation: Translation,
    attitude: AttitudeTarget,
}

impl Guidance {
    /// Guidance flying `config` (nothing propagated yet).
    pub fn new(config: &GuidanceConfig) -> Self {
        Self { translation: Translation::new(&config.translation), attitude: config.attitude.clone() }
    }

    /// The target at time `t` for the chief of this tick.
    pub fn evaluate(&mut self, t: f64, chief: &ChiefView) -> Result<TargetState, GuidanceError> {
        let translation = self.translation.evaluate(t, &chief.state)?;
        let attitude = self.attitude.evaluate(t, &chief.hill, &translation)?;
        let target = TargetState::new(&translation, &attitude);
        if target.is_finite() {
            Ok(target)
        } else {
            Err(GuidanceError::NotFinite)
        }
    }

    /// Propagate the J2-free targets from now on in RK4 steps of at most
    /// `step_s` (coarser than the flight software's 1 s: for a check that
    /// samples the path, e.g. the keep-out check before a run).
    pub fn set_propagation_step(&mut self, step_s: f64) {
        self.translation.set_step(step_s);
    }

    /// The results of the J2-free targets' shootings made so far.
    pub fn shootings(&self) -> Vec<ShootingReport> {
        let mut out = Vec::new();
        self.translation.shootings(&mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::elements::ClassicalElements;
    use crate::astro::propagation::propagate_two_body;
    use crate::gnc::model::sdc::{BodyModel, SdcModel, SdcOptions};
    use crate::gnc::model::ActuationModel;
    use nalgebra::{DVector, Matrix3};

    fn chief_state() -> ChiefState {
        let el = ClassicalElements { p: 7.0e6, e: 0.0, i: 1.7, raan: 0.2, argp: 0.0, nu: 0.5 };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        ChiefState::keplerian(GM_EARTH, position, velocity)
    }

    fn orbit(scale: f64) -> TranslationTarget {
        TranslationTarget::RelativeOrbit(RelativeOrbit {
            along_track_m: -100.0 * scale,
            ex_m: 30.0 * scale,
            ey_m: 10.0 * scale,
            ix_m: 20.0 * scale,
            iy_m: 0.0,
        })
    }

    fn translation(target: &TranslationTarget, t: f64, chief: &ChiefState) -> RelativeState {
        Translation::new(target).evaluate(t, chief).unwrap()
    }

    /// A smooth transfer's velocity and acceleration are the derivatives of
    /// its position (finite differences along the chief's motion), and it
    /// starts and ends on its two targets.
    #[test]
    fn a_transfer_is_smooth_and_consistent() {
        let c0 = chief_state();
        let transfer = TranslationTarget::Transfer {
            from: Box::new(orbit(1.0)),
            to: Box::new(orbit(2.0)),
            start_s: 100.0,
            duration_s: 1000.0,
        };
        let at = |t: f64| {
            let (r, v) = propagate_two_body(GM_EARTH, &c0.position, &c0.velocity, t).unwrap();
            let c = ChiefState::keplerian(GM_EARTH, r, v);
            (translation(&transfer, t, &c), c)
        };
        for t in [300.0, 600.0, 1050.0] {
            let (s, _) = at(t);
            let h = 1.0;
            let (p, m) = (at(t + h).0, at(t - h).0);
            let v = (p.position - m.position) / (2.0 * h);
            let a = (p.velocity - m.velocity) / (2.0 * h);
            assert!((v - s.velocity).norm() <= 1e-5 * s.velocity.norm(), "t = {t}: {v} vs {}", s.velocity);
            assert!((a - s.acceleration).norm() <= 1e-4 * s.acceleration.norm(), "t = {t}: {a} vs {}", s.acceleration);
        }
        let (before, c) = at(50.0);
        assert_eq!(before, translation(&orbit(1.0), 50.0, &c));
        let (after, c) = at(1200.0);
        assert_eq!(after, translation(&orbit(2.0), 1200.0, &c));
        let step = TranslationTarget::Transfer {
            from: Box::new(TranslationTarget::HoldPoint(Vector3::x())),
            to: Box::new(TranslationTarget::HoldPoint(Vector3::y())),
            start_s: 10.0,
            duration_s: 0.0,
        };
        assert_eq!(translation(&step, 9.9, &c).position, Vector3::x());
        assert_eq!(translation(&step, 10.0, &c).position, Vector3::y());
    }

    /// On a natural target (a relative orbit, Hill-aligned) at zero error the
    /// SDC model's orbital drift vanishes: no feed-forward force is needed.
    #[test]
    fn a_relative_orbit_needs_no_orbital_feedforward() {
        let config = GuidanceConfig { translation: orbit(1.0), attitude: AttitudeTarget::PointAtChief };
        let view = chief_state().view().unwrap();
        let target = Guidance::new(&config).evaluate(0.0, &view).unwrap();
        let inertia = Matrix3::from_diagonal(&Vector3::new(50.0, 60.0, 70.0));
        let model = SdcModel {
            mass: 100.0,
            body: BodyModel { inertia, inertia_inverse: inertia.try_inverse().unwrap() },
            options: SdcOptions::default(),
            actuation: ActuationModel::ideal_wrench(),
        };
        let mut s = model.zero_system();
        model.build(&view.motion, &target, &DVector::zeros(12), &mut s);
        let d_orbit = s.d.rows(3, 3).norm();
        assert!(d_orbit <= 1e-7 * target.acceleration.norm(), "{d_orbit:e} vs {:e}", target.acceleration.norm());
    }

    /// Transfers and slews list their start and end (nested ones too), in
    /// time order; a step has only its start.
    #[test]
    fn guidance_lists_its_events() {
        let config = GuidanceConfig {
            translation: TranslationTarget::Transfer {
                from: Box::new(orbit(1.0)),
                to: Box::new(orbit(2.0)),
                start_s: 100.0,
                duration_s: 50.5,
            },
            attitude: AttitudeTarget::Slew {
                from: Box::new(AttitudeTarget::HillAligned),
                to: Box::new(AttitudeTarget::PointAtChief),
                start_s: 20.0,
                duration_s: 0.0,
            },
        };
        let events: Vec<(f64, GuidanceEventKind)> = config.events().iter().map(|e| (e.time_s, e.what)).collect();
        assert_eq!(
            events,
            vec![
                (20.0, GuidanceEventKind::SlewStart),
                (100.0, GuidanceEventKind::TransferStart),
                (150.5, GuidanceEventKind::TransferEnd)
            ]
        );
    }
}
