//! One deputy's flight software: the single entry point of `gnc`
//! (DESIGN §2): `tick(t, &[Measurement]) -> Command`.
//!
//! At each tick, from the measurements alone:
//!
//! 1. navigation ([`super::nav`]): the knowledge of the chief's orbit, the
//!    relative state, the attitude and rate;
//! 2. the chief as the flight software models it (its own μ and field,
//!    [`ModelConstants`]): its Hill frame and the SDC model's motion;
//! 3. guidance: the target of this instant;
//! 4. the error state x = [ρ − ρ_T; ρ̇ − ρ̇_T; σ_BT; ω_B − [BT]ω_T; integrals]
//!    with `[BT] = [BN][NH][HT]`, σ its MRP (short set);
//! 5. the controller's command u (N inputs), held until the next tick;
//! 6. the integral states advanced by the rectangle rule (x_i += x_src·P).
//!
//! Nothing here can name a truth type: `gnc` looks down to `astro`, `env`
//! and `riccati` only (checked by `tests/layering.rs`, `docs/theory.md` §8).
//! What went wrong in the flight software without stopping it — a gain
//! update not used, a non-finite command replaced by zero, a J2-free
//! shooting that did not converge — is an [`FswEvent`].

use super::command::Command;
use super::config::{FlightSoftwareConfig, ModelConstants};
use super::control::bandwidth::{loop_rates, LoopRates};
use super::control::sdre::{FeedforwardPoint, Known};
use super::control::{Design, GainFailure, SdreController, SdreSetupError};
use super::guidance::{Guidance, GuidanceError, ShootingReport};
use super::measurement::Measurement;
use super::model::chief::ChiefState;
use super::model::sdc::{BodyModel, SdcModel};
use super::model::target::TargetState;
use super::nav::{Knowledge, NavError};
use crate::astro::rotation::{Dcm, Mrp};
use crate::env::torque::GravityGradient;
use crate::event_log::{Event, EventLog};
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

/// The flight software could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FswSetupError {
    #[error("the model inertia is singular")]
    SingularInertia,
    #[error("the model mass must be finite and > 0, got {0} kg")]
    Mass(f64),
    #[error("the tick period must be finite and > 0, got {0} s")]
    Period(f64),
    #[error("the actuation model has {actuation} inputs, the controller's input sizes {controller}")]
    InputWidth { actuation: usize, controller: usize },
    #[error(transparent)]
    Controller(#[from] SdreSetupError),
}

/// A tick that produced no command (the run stops: the flight software has
/// nothing to fly on).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FswError {
    #[error("navigation at t = {time_s:.3} s: {source}")]
    Navigation {
        time_s: f64,
        #[source]
        source: NavError,
    },
    #[error("the chief's state is degenerate at t = {time_s:.3} s (no Hill frame: r × v = 0)")]
    DegenerateChief { time_s: f64 },
    #[error("guidance at t = {time_s:.3} s: {source}")]
    Guidance {
        time_s: f64,
        #[source]
        source: GuidanceError,
    },
}

/// Something the flight software noted and lived with.
#[derive(Debug, Clone, PartialEq)]
pub struct FswEvent {
    /// s since the epoch.
    pub time_s: f64,
    pub what: FswEventKind,
}

/// The kinds of [`FswEvent`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FswEventKind {
    /// A gain update was not used; the last good gain (or the feed-forward
    /// alone) flies on.
    GainUpdateFailed(GainFailure),
    /// The command was not finite and was replaced by zero.
    NonFiniteCommand,
    /// A J2-free target's shooting did not reach its drift tolerance.
    ShootingNotConverged(ShootingReport),
}

impl Event for FswEvent {
    fn kind(&self) -> &'static str {
        match self.what {
            FswEventKind::GainUpdateFailed(_) => "gain_update_failed",
            FswEventKind::NonFiniteCommand => "non_finite_command",
            FswEventKind::ShootingNotConverged(_) => "shooting_not_converged",
        }
    }
}

impl std::fmt::Display for FswEventKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::GainUpdateFailed(failure) => write!(f, "gain update not used: {failure}"),
            Self::NonFiniteCommand => write!(f, "non-finite command replaced by zero"),
            Self::ShootingNotConverged(r) => write!(
                f,
                "the J2-free target's shooting left an along-track drift of {:.3e} m per orbit after {} iterations (tolerance {:e} m): the target drifts by that much",
                r.drift_m_per_orbit, r.iterations, r.tolerance_m
            ),
        }
    }
}

/// One deputy's flight software during a run.
#[derive(Debug, Clone)]
pub struct FlightSoftware {
    constants: ModelConstants,
    guidance: Guidance,
    controller: SdreController,
    period_s: f64,
    /// The error state (integrals at x[12..]).
    x: DVector<f64>,
    integrals: DVector<f64>,
    command: Command,
    target: Option<TargetState>,
    events: EventLog<FswEvent>,
    /// The failed gain update of the last tick, if any.
    tick_failure: Option<GainFailure>,
    /// Whether the J2-free shootings have been looked at.
    shootings_seen: bool,
    ticks: u64,
    /// Wall time in `tick`, s.
    tick_s: f64,
}

impl FlightSoftware {
    /// The flight software of `config`.
    pub fn new(config: &FlightSoftwareConfig) -> Result<Self, FswSetupError> {
        let c = &config.constants;
        if !(c.mass_kg.is_finite() && c.mass_kg > 0.0) {
            return Err(FswSetupError::Mass(c.mass_kg));
        }
        if !(config.period_s.is_finite() && config.period_s > 0.0) {
            return Err(FswSetupError::Period(config.period_s));
        }
        let body = BodyModel::new(c.inertia_kg_m2).ok_or(FswSetupError::SingularInertia)?;
        let inputs = config.actuation.inputs();
        if config.controller.weights.input_sizes.len() != inputs {
            return Err(FswSetupError::InputWidth {
                actuation: inputs,
                controller: config.controller.weights.input_sizes.len(),
            });
        }
        let model = SdcModel { mass: c.mass_kg, body, options: config.sdc, actuation: config.actuation.clone() };
        let n = model.order();
        let controller = SdreController::new(model, config.controller.clone())?;
        Ok(Self {
            constants: c.clone(),
            guidance: Guidance::new(&config.guidance),
            controller,
            period_s: config.period_s,
            x: DVector::zeros(n),
            integrals: DVector::zeros(n - 12),
            command: Command::zeros(inputs),
            target: None,
            events: EventLog::default(),
            tick_failure: None,
            shootings_seen: false,
            ticks: 0,
            tick_s: 0.0,
        })
    }

    /// One tick at time `t` (s since the epoch) from this tick's
    /// measurements: the command to hold until the next tick.
    pub fn tick(&mut self, t: f64, measurements: &[Measurement]) -> Result<&Command, FswError> {
        let started = Instant::now();
        let result = self.tick_inner(t, measurements);
        self.tick_s += started.elapsed().as_secs_f64();
        result?;
        Ok(&self.command)
    }

    fn tick_inner(&mut self, t: f64, measurements: &[Measurement]) -> Result<(), FswError> {
        let k =
            Knowledge::from_measurements(measurements).map_err(|source| FswError::Navigation { time_s: t, source })?;
        let chief = ChiefState {
            mu: self.constants.mu_m3_s2,
            position: k.chief_position_eci,
            velocity: k.chief_velocity_eci,
            gravity: self.constants.gravity,
        };
        let view = chief.view().ok_or(FswError::DegenerateChief { time_s: t })?;
        let target = self.guidance.evaluate(t, &view).map_err(|source| FswError::Guidance { time_s: t, source })?;
        if !self.shootings_seen {
            self.shootings_seen = true;
            for report in self.guidance.shootings() {
                if !report.converged {
                    self.events.push(FswEvent { time_s: t, what: FswEventKind::ShootingNotConverged(report) });
                }
            }
        }
        let (rho, rho_dot) = view.hill.relative_to_hill(&k.relative_position_eci, &k.relative_velocity_eci);
        // [BT] = [BN][NT], [NT] = [NH][HT].
        let bn = k.attitude.to_dcm();
        let nt = view.hill.hill_from_eci.matrix().transpose() * target.hill_from_target;
        let bt = bn.matrix() * nt;
        let sigma = *Mrp::from_dcm(&Dcm::from_matrix_unchecked(bt)).vector();
        let delta_omega = k.angular_velocity_body - bt * target.rates.omega;
        let (e_p, e_v) = (rho - target.position, rho_dot - target.velocity);
        for (block, v) in [e_p, e_v, sigma, delta_omega].iter().enumerate() {
            self.x.rows_mut(3 * block, 3).copy_from(v);
        }
        self.x.rows_mut(12, self.integrals.len()).copy_from(&self.integrals);
        let acceleration_hill = match self.controller.feedforward_point() {
            FeedforwardPoint::State => view.unmodelled_acceleration(&rho, &rho_dot),
            FeedforwardPoint::Reference => view.unmodelled_acceleration(&target.position, &target.velocity),
        };
        // Its own model of the gravity-gradient torque, at its knowledge.
        let angular_acceleration_body = if self.constants.gravity_gradient {
            let body = &self.controller.model().body;
            let r_body = bn.apply(&(k.chief_position_eci + k.relative_position_eci));
            body.inertia_inverse * GravityGradient::new(self.constants.mu_m3_s2).torque(&r_body, &body.inertia)
        } else {
            nalgebra::Vector3::zeros()
        };
        let known = Known { acceleration_hill, angular_acceleration_body };
        let outcome = self.controller.command_with(t, &view.motion, &target, &self.x, &known);
        self.tick_failure = outcome.failure.clone();
        if let Some(failure) = outcome.failure {
            self.events.push(FswEvent { time_s: t, what: FswEventKind::GainUpdateFailed(failure) });
        }
        if outcome.non_finite_command {
            self.events.push(FswEvent { time_s: t, what: FswEventKind::NonFiniteCommand });
        }
        self.command.time_s = t;
        self.command.inputs.copy_from(self.controller.input());
        // The integral states for the next tick.
        for (row, source) in self.controller.model().integral_rows().iter() {
            for i in 0..3 {
                self.integrals[row - 12 + i] += self.x[source + i] * self.period_s;
            }
        }
        self.target = Some(target);
        self.ticks += 1;
        Ok(())
    }

    /// A copy of this flight software after one tick at `t` on
    /// `measurements` (this one is left as it was): to look at the gain it
    /// would design, or at its guidance once started.
    pub fn probe(&self, t: f64, measurements: &[Measurement]) -> Result<Self, FswError> {
        let mut probe = self.clone();
        probe.tick_inner(t, measurements)?;
        Ok(probe)
    }

    /// The fastest closed-loop modes of the latest gain designed (the one in
    /// use, or the one waiting a tick with `delay`; `None` before a good
    /// gain).
    pub fn loop_rates(&self) -> Option<LoopRates> {
        self.loop_rates_with(self.controller.latest_gain()?)
    }

    /// The latest gain designed (as in [`Self::loop_rates`]).
    pub fn latest_gain(&self) -> Option<&DMatrix<f64>> {
        self.controller.latest_gain()
    }

    /// The closed-loop rates of `gain` (another flight software's, of the
    /// same order and inputs) on the system this one designed on: to close
    /// a gain on another model of the plant, e.g. the truth's. `None` for a
    /// gain of another shape.
    pub fn loop_rates_with(&self, gain: &DMatrix<f64>) -> Option<LoopRates> {
        let c = &self.controller;
        let system = c.design_system();
        if gain.shape() != (system.b.ncols(), system.a.nrows()) {
            return None;
        }
        let (translation, attitude) = c.loop_rows();
        Some(loop_rates(&system.a, &system.b, gain, self.period_s, &translation, &attitude))
    }

    /// Its guidance (with the state of its targets).
    pub fn guidance(&self) -> &Guidance {
        &self.guidance
    }

    /// The error state of the last tick (the model's order).
    pub fn error_state(&self) -> &DVector<f64> {
        &self.x
    }

    /// The target of the last tick.
    pub fn target(&self) -> Option<&TargetState> {
        self.target.as_ref()
    }

    /// The command of the last tick.
    pub fn command(&self) -> &Command {
        &self.command
    }

    /// The controller (its gain, timing, settings).
    pub fn controller(&self) -> &SdreController {
        &self.controller
    }

    /// The tick period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Its constants.
    pub fn constants(&self) -> &ModelConstants {
        &self.constants
    }

    /// What it noted.
    pub fn events(&self) -> &EventLog<FswEvent> {
        &self.events
    }

    /// The gain update of the last tick, if it ran and was not used.
    pub fn tick_failure(&self) -> Option<&GainFailure> {
        self.tick_failure.as_ref()
    }

    /// Count `kg` of propellant spent by the firing it commanded: its mass
    /// model decreases by it (from the next gain update on). Its own
    /// estimate: the nominal thrusts and on-times, not what the hardware
    /// delivered. A mass that would not stay positive is kept as it was.
    pub fn spend_propellant(&mut self, kg: f64) {
        let mass = self.constants.mass_kg - kg;
        if kg > 0.0 && mass > 0.0 {
            self.constants.mass_kg = mass;
            self.controller.set_mass(mass);
        }
    }

    /// Ticks made.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Wall time spent in `tick`, s.
    pub fn wall_time_s(&self) -> f64 {
        self.tick_s
    }

    /// Whether every gain update failed (and at least one was tried): the
    /// deputy flew on feed-forward alone.
    pub fn never_had_a_gain(&self) -> bool {
        let c = &self.controller;
        c.update_times().count() > 0 && c.failures() == c.update_times().count()
    }

    /// The design's name, as in a scenario.
    pub fn design(&self) -> Design {
        self.controller.settings().design
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::{GM_EARTH, R_EARTH};
    use crate::astro::elements::ClassicalElements;
    use crate::astro::rotation::Quaternion;
    use crate::env::gravity::EGM96_ZONALS;
    use crate::gnc::control::{Design, SdreSettings, SdreWeights};
    use crate::gnc::guidance::{AttitudeTarget, GuidanceConfig, J2FreeTarget, RelativeOrbit, TranslationTarget};
    use crate::gnc::model::{ActuationModel, ChiefGravity, SdcOptions};
    use nalgebra::{Matrix3, Vector3};

    fn config(translation: TranslationTarget) -> FlightSoftwareConfig {
        FlightSoftwareConfig {
            constants: ModelConstants {
                mu_m3_s2: GM_EARTH,
                gravity: ChiefGravity::J2 { j2: EGM96_ZONALS[0], radius: R_EARTH },
                mass_kg: 120.0,
                inertia_kg_m2: Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 8.0)),
                gravity_gradient: false,
            },
            actuation: ActuationModel::ideal_wrench(),
            guidance: GuidanceConfig { translation, attitude: AttitudeTarget::HillAligned },
            sdc: SdcOptions::default(),
            controller: SdreSettings {
                design: Design::Sdre,
                weights: SdreWeights::for_wrench(
                    0.1,
                    1e-3,
                    0.1f64.to_radians(),
                    0.01f64.to_radians(),
                    600.0,
                    0.01,
                    1e-3,
                ),
                update_every: 1,
                delay: false,
                scaling_time_s: 100.0,
                controllability_tolerance: 1e-9,
            },
            period_s: 1.0,
        }
    }

    /// The chief's orbit and the deputy (relative, ECI axes) on the Hill axes
    /// at `rho` (at rest in the Hill frame), with the Hill frame's rate.
    fn measurements(rho: Vector3<f64>) -> Vec<Measurement> {
        let el = ClassicalElements { p: 7.078e6, e: 0.0, i: 1.7, raan: 0.5, argp: 0.0, nu: 0.3 };
        let (r, v) = el.to_cartesian(GM_EARTH).unwrap();
        let view = ChiefState {
            mu: GM_EARTH,
            position: r,
            velocity: v,
            gravity: config(TranslationTarget::HoldPoint(rho)).constants.gravity,
        }
        .view()
        .unwrap();
        let (dr, dv) = view.hill.relative_from_hill(&rho, &Vector3::zeros());
        let bn = Quaternion::from_dcm(&view.hill.hill_from_eci);
        vec![
            Measurement::ChiefOrbit { position_eci: r, velocity_eci: v },
            Measurement::RelativePosition { position_eci: dr },
            Measurement::RelativeVelocity { velocity_eci: dv },
            Measurement::Attitude { body_from_eci: bn },
            Measurement::AngularRate { body: view.hill.angular_velocity_hill },
        ]
    }

    /// A deputy on its hold point, Hill-aligned and turning with the Hill
    /// frame, has a zero error state (to rounding) and gets the feed-forward
    /// alone; a missing measurement is a navigation error naming it.
    #[test]
    fn on_target_the_error_is_zero() {
        let rho = Vector3::new(10.0, -100.0, 5.0);
        let mut fsw = FlightSoftware::new(&config(TranslationTarget::HoldPoint(rho))).unwrap();
        let command = fsw.tick(0.0, &measurements(rho)).unwrap().clone();
        let x = fsw.error_state();
        assert!(x.rows(0, 6).norm() < 1e-9 && x.rows(6, 6).norm() < 1e-12, "{x}");
        let ff = fsw.controller().feedforward_input();
        assert!((&command.inputs - ff).norm() <= 1e-6 * ff.norm(), "{} vs {ff}", command.inputs);
        let mut partial = measurements(rho);
        partial.remove(3);
        let e = fsw.tick(1.0, &partial).unwrap_err();
        assert!(matches!(e, FswError::Navigation { .. }) && e.to_string().contains("no attitude measurement"), "{e}");
    }

    /// A J2-free target whose shooting cannot reach its tolerance (here an
    /// impossible 1e-30 m per orbit) is an event with the drift reached; the
    /// flight software flies on with the best correction.
    #[test]
    fn a_shooting_that_does_not_converge_is_an_event() {
        let orbit = RelativeOrbit { along_track_m: -100.0, ex_m: 20.0, ey_m: 0.0, ix_m: 0.0, iy_m: 20.0 };
        let mut target = J2FreeTarget::new(orbit, EGM96_ZONALS[0], R_EARTH);
        target.drift_tolerance_m = 1e-30;
        let mut fsw = FlightSoftware::new(&config(TranslationTarget::J2Free(target))).unwrap();
        fsw.tick(0.0, &measurements(Vector3::new(0.0, -100.0, 0.0))).unwrap();
        assert_eq!(fsw.events().count("shooting_not_converged"), 1);
        let event = &fsw.events().kept()[0];
        assert!(event.what.to_string().contains("m per orbit after"), "{}", event.what);
        fsw.tick(1.0, &measurements(Vector3::new(0.0, -100.0, 0.0))).unwrap();
        assert_eq!(fsw.events().count("shooting_not_converged"), 1, "reported once");
    }
}
