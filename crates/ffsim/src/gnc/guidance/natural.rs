//! The J2-free target (DESIGN §6.1): the deputy's natural relative motion in
//! the chief's J2 field, from drift-free initial conditions, so that control
//! fights only what the flight software's field leaves out.
//!
//! At the first evaluation, a reference chief is started at the chief's
//! state and a virtual deputy at the relative orbit's state about it
//! ([`RelativeOrbit`], Keplerian offsets); the virtual deputy's along-track
//! velocity is then corrected by a shooting method (secant on the mean
//! along-track drift per orbit, two orbits propagated) so that its mean
//! along-track position does not drift in the J2 field. Both are propagated
//! by RK4 (steps of at most [`STEP_S`]) to each time asked for; the target is
//! the virtual deputy's relative state in the reference chief's (J2) Hill
//! frame, with its natural relative acceleration.
//!
//! The shooting's result is reported ([`ShootingReport`]): the drift per
//! orbit it reached and whether that is within the target's tolerance
//! ([`DRIFT_TOLERANCE_M`], 1 µm per orbit, by default; the sample mission's
//! shooting reaches it in a few secant steps, down to the measure's rounding
//! floor of about 3e-8 m per orbit); the flight software records a shooting
//! that does not converge as an event, and the target then flies with the
//! best correction found. The shooting's measure averages over the
//! osculating Keplerian period at the start, which differs from the period
//! of the relative motion's along-track oscillation (u̇ − ω̇: 0.25 % longer in
//! the sample orbit), so a zero of that measure is not quite a zero of the
//! secular drift: measured over the oscillation's own period, the sample
//! mission's target drifts 3.7 mm per day along-track, against 1.9 m for the
//! uncorrected start (`tests`) — far below what the controller holds to.
//! Its propagations take [`SHOOTING_STEP_S`] steps, at most
//! [`MAX_SHOOTING_STEPS_PER_ORBIT`] per orbit (so a very long period costs
//! no more than a LEO one).
//!
//! Assumptions: the field is two-body + J2 ([`ChiefGravity::J2`]); the
//! along-track drift is cancelled, the cross-track one is not: an inclination
//! difference (`ix_m ≠ 0`) leaves a differential nodal precession that slowly
//! grows the cross-track motion (use `iy_m`, a node difference, for a
//! drift-free cross-track oscillation); the reference chief follows J2 only,
//! so the geometry is the J2 natural motion, not the J3–J6 one.
//!
//! Configuration ([`J2FreeTarget`], plain values) and run state
//! ([`J2FreePropagator`], the propagated pair) are separate: the state lives
//! in the flight software that runs it.

use super::relative_orbit::{RelativeOrbit, RelativeOrbitError};
use crate::gnc::model::chief::{ChiefGravity, ChiefState};
use crate::gnc::model::target::RelativeState;
use nalgebra::Vector3;

/// Largest propagation step, s.
pub const STEP_S: f64 = 1.0;
/// Step of the shooting propagations, s.
pub const SHOOTING_STEP_S: f64 = 5.0;
/// At most this many shooting steps per orbit.
pub const MAX_SHOOTING_STEPS_PER_ORBIT: usize = 4000;
/// Along-track drift per orbit the shooting aims for by default, m.
pub const DRIFT_TOLERANCE_M: f64 = 1e-6;
/// Secant iterations of the shooting.
const MAX_SHOOTING_ITERATIONS: usize = 20;

/// Propagated states: (time, reference chief r v, virtual deputy r v).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pair {
    t: f64,
    chief: [Vector3<f64>; 2],
    deputy: [Vector3<f64>; 2],
}

/// A J2-free target built on a relative orbit: its configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2FreeTarget {
    pub orbit: RelativeOrbit,
    /// The field: unnormalised J2 and its reference radius, m.
    pub j2: f64,
    pub radius_m: f64,
    /// The mean along-track drift per orbit the shooting accepts, m
    /// ([`DRIFT_TOLERANCE_M`] by [`J2FreeTarget::new`]).
    pub drift_tolerance_m: f64,
}

/// What the shooting reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingReport {
    /// Secant iterations made.
    pub iterations: usize,
    /// The mean along-track drift per orbit left, m.
    pub drift_m_per_orbit: f64,
    /// Whether |drift| ≤ the target's tolerance.
    pub converged: bool,
    /// That tolerance, m per orbit.
    pub tolerance_m: f64,
    /// The along-track velocity correction applied, m/s.
    pub correction_m_s: f64,
}

/// A J2-free target being flown: its configuration and propagated pair.
#[derive(Debug, Clone, PartialEq)]
pub struct J2FreePropagator {
    config: J2FreeTarget,
    pair: Option<Pair>,
    report: Option<ShootingReport>,
    /// Largest RK4 step, s ([`STEP_S`] unless coarsened for a check).
    step_s: f64,
}

impl J2FreeTarget {
    /// A target on `orbit` in the field two-body + J2 (`j2`, reference
    /// `radius_m`).
    pub fn new(orbit: RelativeOrbit, j2: f64, radius_m: f64) -> Self {
        Self { orbit, j2, radius_m, drift_tolerance_m: DRIFT_TOLERANCE_M }
    }

    fn field(&self, mu: f64) -> ChiefState {
        ChiefState {
            mu,
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            gravity: ChiefGravity::J2 { j2: self.j2, radius: self.radius_m },
        }
    }
}

impl J2FreePropagator {
    /// Not started: the first evaluation starts it.
    pub fn new(config: J2FreeTarget) -> Self {
        Self { config, pair: None, report: None, step_s: STEP_S }
    }

    /// Propagate from now on in steps of at most `step_s` (a coarser target,
    /// for a check that samples the path; the flight software keeps
    /// [`STEP_S`]).
    pub fn set_step(&mut self, step_s: f64) {
        if step_s.is_finite() && step_s > 0.0 {
            self.step_s = step_s;
        }
    }

    /// The configuration.
    pub fn config(&self) -> &J2FreeTarget {
        &self.config
    }

    /// The shooting's result, once started.
    pub fn shooting(&self) -> Option<&ShootingReport> {
        self.report.as_ref()
    }

    /// The target at time `t` (s); the first call starts the propagation
    /// from `chief`'s state.
    pub fn evaluate(&mut self, t: f64, chief: &ChiefState) -> Result<RelativeState, RelativeOrbitError> {
        let field = self.config.field(chief.mu);
        let pair = match self.pair {
            Some(p) => p,
            None => {
                let (pair, report) = self.start(t, chief, &field)?;
                self.report = Some(report);
                pair
            }
        };
        let pair = propagate(&field, pair, t, self.step_s);
        self.pair = Some(pair);
        relative_state(&field, &pair)
    }

    /// The initial pair at `t`, its along-track velocity corrected.
    fn start(
        &self,
        t: f64,
        chief: &ChiefState,
        field: &ChiefState,
    ) -> Result<(Pair, ShootingReport), RelativeOrbitError> {
        let reference = ChiefState { gravity: field.gravity, ..*chief };
        let initial = self.config.orbit.evaluate(&reference)?;
        let frame = reference.hill_frame().ok_or(RelativeOrbitError::NotElliptic(f64::NAN, f64::NAN))?;
        let a = 1.0 / (2.0 / chief.position.norm() - chief.velocity.norm_squared() / chief.mu);
        if !(a > 0.0 && a.is_finite()) {
            return Err(RelativeOrbitError::NotElliptic(f64::NAN, a));
        }
        let period = 2.0 * std::f64::consts::PI * (a.powi(3) / chief.mu).sqrt();
        let pair_with = |dv_y: f64| {
            let (dr, dv) =
                frame.relative_from_hill(&initial.position, &(initial.velocity + Vector3::new(0.0, dv_y, 0.0)));
            Pair { t, chief: [chief.position, chief.velocity], deputy: [chief.position + dr, chief.velocity + dv] }
        };
        let steps = ((period / SHOOTING_STEP_S).ceil() as usize).clamp(1, MAX_SHOOTING_STEPS_PER_ORBIT);
        // Mean along-track position over the second orbit minus the first
        // (trapezoids).
        let drift = |dv_y: f64| -> Result<f64, RelativeOrbitError> {
            let h = period / steps as f64;
            let mut pair = pair_with(dv_y);
            let mut means = [0.0; 2];
            let mut y0 = along_track(&pair)?;
            for mean in &mut means {
                for _ in 0..steps {
                    pair = propagate(field, pair, pair.t + h, h);
                    let y1 = along_track(&pair)?;
                    *mean += 0.5 * (y0 + y1) / steps as f64;
                    y0 = y1;
                }
            }
            Ok(means[1] - means[0])
        };
        // Secant on the along-track velocity correction.
        let (mut x0, mut x1) = (0.0, 1e-4);
        let (mut f0, mut f1) = (drift(x0)?, drift(x1)?);
        let mut iterations = 0;
        let tolerance = self.config.drift_tolerance_m;
        while iterations < MAX_SHOOTING_ITERATIONS && f1.abs() > tolerance && f1 != f0 {
            let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
            (x0, f0) = (x1, f1);
            x1 = x2;
            f1 = drift(x1)?;
            iterations += 1;
        }
        if !f1.is_finite() {
            return Err(RelativeOrbitError::NotElliptic(f64::NAN, a));
        }
        let report = ShootingReport {
            iterations,
            drift_m_per_orbit: f1,
            converged: f1.abs() <= tolerance,
            tolerance_m: tolerance,
            correction_m_s: x1,
        };
        Ok((pair_with(x1), report))
    }
}

/// The field's acceleration of both bodies.
fn derivative(field: &ChiefState, p: &[Vector3<f64>; 4]) -> [Vector3<f64>; 4] {
    [p[1], field.gravity(&p[0]), p[3], field.gravity(&p[2])]
}

/// RK4 from `pair.t` to `t` in steps of at most `max_step` (either sign).
fn propagate(field: &ChiefState, pair: Pair, t: f64, max_step: f64) -> Pair {
    let span = t - pair.t;
    if span == 0.0 {
        return pair;
    }
    let steps = (span.abs() / max_step).ceil().max(1.0) as usize;
    let h = span / steps as f64;
    let mut y = [pair.chief[0], pair.chief[1], pair.deputy[0], pair.deputy[1]];
    let add = |y: &[Vector3<f64>; 4], k: &[Vector3<f64>; 4], s: f64| std::array::from_fn(|i| y[i] + k[i] * s);
    for _ in 0..steps {
        let k1 = derivative(field, &y);
        let k2 = derivative(field, &add(&y, &k1, h / 2.0));
        let k3 = derivative(field, &add(&y, &k2, h / 2.0));
        let k4 = derivative(field, &add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0));
    }
    Pair { t, chief: [y[0], y[1]], deputy: [y[2], y[3]] }
}

/// The virtual deputy's along-track position in the reference chief's Hill
/// frame, ŷ·(r_d − r_c) with ŷ = ẑ × x̂ (the frame's orientation needs no
/// rates: cheaper than [`relative_state`], for the shooting).
fn along_track(pair: &Pair) -> Result<f64, RelativeOrbitError> {
    let [r, v] = pair.chief;
    let (x_hat, h) = (r.normalize(), r.cross(&v));
    let y_hat = h.normalize().cross(&x_hat);
    let y = y_hat.dot(&(pair.deputy[0] - r));
    if y.is_finite() {
        Ok(y)
    } else {
        Err(RelativeOrbitError::NotElliptic(f64::NAN, f64::NAN))
    }
}

/// The virtual deputy relative to the reference chief, in its J2 Hill frame.
fn relative_state(field: &ChiefState, pair: &Pair) -> Result<RelativeState, RelativeOrbitError> {
    let chief = ChiefState { position: pair.chief[0], velocity: pair.chief[1], ..*field };
    let frame = chief.hill_frame().ok_or(RelativeOrbitError::NotElliptic(f64::NAN, f64::NAN))?;
    let (dr, dv) = (pair.deputy[0] - pair.chief[0], pair.deputy[1] - pair.chief[1]);
    let (position, velocity) = frame.relative_to_hill(&dr, &dv);
    let da = chief.gravity(&pair.deputy[0]) - chief.gravity(&pair.chief[0]);
    let acceleration = frame.relative_acceleration_to_hill(&da, &position, &velocity);
    Ok(RelativeState { position, velocity, acceleration })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::{GM_EARTH, R_EARTH};
    use crate::astro::elements::ClassicalElements;
    use crate::env::gravity::EGM96_ZONALS;

    fn chief() -> ChiefState {
        let el = ClassicalElements {
            p: 7.078e6 * (1.0 - 1e-6),
            e: 0.001,
            i: 98.19f64.to_radians(),
            raan: 0.5,
            argp: 1.5,
            nu: 0.0,
        };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        ChiefState {
            mu: GM_EARTH,
            position,
            velocity,
            gravity: ChiefGravity::J2 { j2: EGM96_ZONALS[0], radius: R_EARTH },
        }
    }

    fn orbit() -> RelativeOrbit {
        RelativeOrbit { along_track_m: -100.0, ex_m: 20.0, ey_m: 0.0, ix_m: 0.0, iy_m: 20.0 }
    }

    /// The mean time the reference chief takes to sweep 2π in its plane in
    /// the J2 field, over `orbits` revolutions (the period of the relative
    /// motion's oscillations: 0.25 % longer than the osculating Keplerian
    /// period of the sample orbit at its epoch).
    fn swept_period(c: &ChiefState, field: &ChiefState, orbits: u32) -> f64 {
        let mut pair = Pair { t: 0.0, chief: [c.position, c.velocity], deputy: [c.position, c.velocity] };
        let (mut swept, mut previous) = (0.0, c.position);
        let goal = 2.0 * std::f64::consts::PI * f64::from(orbits);
        loop {
            let next = propagate(field, pair, pair.t + 1.0, 1.0);
            let r = next.chief[0];
            let step = previous.cross(&r).norm().atan2(previous.dot(&r));
            if swept + step >= goal {
                return (pair.t + (goal - swept) / step) / f64::from(orbits);
            }
            (swept, previous, pair) = (swept + step, r, next);
        }
    }

    /// The mean along-track position, averaged over the period of the
    /// relative motion's along-track oscillation, stays within millimetres
    /// over a day in the J2 field (observed 3.7 mm), where the uncorrected
    /// (Keplerian-offset) start drifts by metres (1.9 m). That oscillation, 2a|δe| sin(u − arg δe), has
    /// the frequency u̇ − ω̇: the chief's in-plane rate (measured: 2π over the
    /// mean time to sweep 2π in the plane) less the apsidal rate at which J2
    /// turns the relative eccentricity vector, ω̇ = ¾ n J2 (R/p)² (5cos²i − 1)
    /// (Vallado eq. 9-41, D'Amico 2010 §2.3). Averaged over the osculating
    /// Keplerian period instead, the 40 m oscillation aliases into an apparent
    /// drift of 0.2 m per day.
    #[test]
    fn the_j2_free_target_does_not_drift() {
        let c = chief();
        let config = J2FreeTarget::new(orbit(), EGM96_ZONALS[0], R_EARTH);
        let field = config.field(GM_EARTH);
        let swept = swept_period(&c, &field, 15);
        let (a, e, i) = (7.078e6f64, 0.001f64, 98.19f64.to_radians());
        let n = (GM_EARTH / a.powi(3)).sqrt();
        let p = a * (1.0 - e * e);
        let apsidal = 0.75 * n * EGM96_ZONALS[0] * (R_EARTH / p).powi(2) * (5.0 * i.cos().powi(2) - 1.0);
        let period = 2.0 * std::f64::consts::PI / (2.0 * std::f64::consts::PI / swept - apsidal);
        let mut target = J2FreePropagator::new(config);
        let n = 400;
        let mut mean_y = |from: f64| {
            (0..n).map(|k| target.evaluate(from + period * k as f64 / n as f64, &c).unwrap().position.y).sum::<f64>()
                / n as f64
        };
        let first = mean_y(0.0);
        let day_later = mean_y(86_400.0);
        assert!((day_later - first).abs() < 0.005, "mean along-track {first} m → {day_later} m");
        assert!((first + 100.0).abs() < 1.0, "{first}");
        // The uncorrected start (the Keplerian offsets, δa = 0 osculating)
        // drifts by metres.
        let initial = orbit().evaluate(&c).unwrap();
        let frame = c.hill_frame().unwrap();
        let (dr, dv) = frame.relative_from_hill(&initial.position, &initial.velocity);
        let start = Pair { t: 0.0, chief: [c.position, c.velocity], deputy: [c.position + dr, c.velocity + dv] };
        let mean_uncorrected = |from: f64| {
            let mut pair = propagate(&field, start, from, STEP_S);
            let mut sum = 0.0;
            for k in 0..n {
                pair = propagate(&field, pair, from + period * k as f64 / n as f64, STEP_S);
                sum += relative_state(&field, &pair).unwrap().position.y;
            }
            sum / n as f64
        };
        let uncorrected = mean_uncorrected(86_400.0) - mean_uncorrected(0.0);
        eprintln!("along-track drift over a day: corrected {:.4} m, uncorrected {uncorrected:.3} m", day_later - first);
        assert!(uncorrected.abs() > 1.5 && uncorrected.abs() < 2.3, "uncorrected drift {uncorrected} m");
    }

    /// ρ̇_T and ρ̈_T are the time derivatives of ρ_T and ρ̇_T (fourth-order
    /// finite differences of the propagated target).
    #[test]
    fn the_target_derivatives_are_consistent() {
        let c = chief();
        let mut target = J2FreePropagator::new(J2FreeTarget::new(orbit(), EGM96_ZONALS[0], R_EARTH));
        let t0 = 1000.0;
        let s = target.evaluate(t0, &c).unwrap();
        let h = 2.0;
        let mut at = |t: f64| target.evaluate(t, &c).unwrap();
        let (p1, m1, p2, m2) = (at(t0 + h), at(t0 - h), at(t0 + 2.0 * h), at(t0 - 2.0 * h));
        let d = |f: fn(&RelativeState) -> Vector3<f64>| ((f(&p1) - f(&m1)) * 8.0 - (f(&p2) - f(&m2))) / (12.0 * h);
        let floor = 4.0 * f64::EPSILON * c.position.norm() / h;
        assert!((d(|s| s.position) - s.velocity).norm() < 1e-8 * s.velocity.norm() + floor);
        assert!((d(|s| s.velocity) - s.acceleration).norm() < 1e-6 * s.acceleration.norm() + 1e-11);
    }

    /// The shooting reaches the drift tolerance it documents on the sample
    /// mission's orbit, and says so.
    #[test]
    fn the_shooting_reaches_its_tolerance() {
        let mut target = J2FreePropagator::new(J2FreeTarget::new(orbit(), EGM96_ZONALS[0], R_EARTH));
        target.evaluate(0.0, &chief()).unwrap();
        let report = *target.shooting().unwrap();
        assert!(report.converged && report.drift_m_per_orbit.abs() <= DRIFT_TOLERANCE_M, "{report:?}");
        assert!(report.iterations >= 1 && report.correction_m_s.abs() < 0.1, "{report:?}");
    }

    /// A chief a million kilometres out: the shooting's step count is capped
    /// at [`MAX_SHOOTING_STEPS_PER_ORBIT`] (it used to take minutes: 2 million
    /// steps per orbit) and the target is still evaluated.
    #[test]
    fn a_far_chief_is_shot_quickly() {
        let el = ClassicalElements { p: 1.0e9, e: 0.0, i: 0.5, raan: 0.0, argp: 0.0, nu: 0.0 };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        let c = ChiefState { mu: GM_EARTH, position, velocity, gravity: chief().gravity };
        let mut target = J2FreePropagator::new(J2FreeTarget::new(orbit(), EGM96_ZONALS[0], R_EARTH));
        let s = target.evaluate(0.0, &c).unwrap();
        assert!(s.position.iter().all(|v| v.is_finite()));
        assert!(target.shooting().is_some());
    }
}
