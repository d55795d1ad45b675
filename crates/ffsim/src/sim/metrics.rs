//! Control metrics taken from the truth (DESIGN §2: "metrics ← truth vs
//! target, never the flight software's own view").
//!
//! At every tick the deputy's **true** state is compared with its target
//! evaluated at the **true** chief: a guidance of the metrics' own, built
//! from the flight software's guidance configuration and constants but fed
//! the truth, gives ρ_T and the target frame T (their values depend on the
//! chief's state, not on the field it is assumed to move in, which enters
//! only the rates: the chief is viewed as two-body here, the cheaper frame);
//! then
//!
//! ```text
//! e_p = [HN](r_d − r_c) − ρ_T,    attitude error = 4·atan|σ([BN][NH][HT])|
//! ```
//!
//! with the true [BN] and the Hill frame of the true chief. (With ideal
//! sensors this is the flight software's own error to rounding; once its
//! knowledge is estimated the two differ and both are reported.)
//!
//! Statistics after the scenario's settling time: RMS and maximum of |e_p|,
//! per Hill axis, of the attitude error; the settling time itself (from when
//! both errors stayed inside their bands). Actuator use is integrated over
//! the intervals actually flown — the wrench the actuators applied and how
//! long (a tick's last period may be cut short by the end of the run):
//! Δv = ∫|F|/m dt (m the mass at each interval's start), the RMS over time
//! and the maximum of |F| and |τ|.

use crate::astro::rotation::{Dcm, Mrp};
use crate::dynamics::formation::SpacecraftTruth;
use crate::gnc::guidance::{Guidance, GuidanceConfig, GuidanceError};
use crate::gnc::model::chief::{ChiefGravity, ChiefState};
use crate::gnc::ModelConstants;
use crate::scenario::MetricsSettings;
use nalgebra::Vector3;

/// Why the target could not be evaluated at the true chief.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MetricsError {
    #[error("the true chief has no Hill frame at t = {time_s:.3} s")]
    DegenerateChief { time_s: f64 },
    #[error("the target at the true chief at t = {time_s:.3} s: {source}")]
    Guidance {
        time_s: f64,
        #[source]
        source: GuidanceError,
    },
}

/// One controlled deputy's metrics so far.
#[derive(Debug, Clone)]
pub struct ControlMetrics {
    settings: MetricsSettings,
    guidance: Guidance,
    constants: ModelConstants,
    ticks: u64,
    /// After the settling time: samples, Σ e², maxima.
    samples: u64,
    position_sq: [f64; 3],
    position_max: f64,
    position_axis_max: [f64; 3],
    attitude_sq: f64,
    attitude_max: f64,
    /// Last tick outside either band (None: never), and the last tick.
    last_outside: Option<f64>,
    last_tick: f64,
    /// Actuator use over the intervals flown.
    delta_v: f64,
    delta_v_settled: f64,
    settled_time_s: f64,
    flown_s: f64,
    force_sq_time: f64,
    torque_sq_time: f64,
    force_max: f64,
    torque_max: f64,
    /// The last errors (the latest tick).
    last_position_error: Vector3<f64>,
    last_attitude_error: f64,
}

/// The errors of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickErrors {
    /// e_p, Hill axes, m.
    pub position_hill_m: Vector3<f64>,
    /// The attitude error angle, rad.
    pub attitude_rad: f64,
}

impl ControlMetrics {
    /// Metrics for a deputy flying `guidance` with the flight software's
    /// `constants` (its field defines the target).
    pub fn new(settings: MetricsSettings, guidance: &GuidanceConfig, constants: &ModelConstants) -> Self {
        Self {
            settings,
            guidance: Guidance::new(guidance),
            constants: constants.clone(),
            ticks: 0,
            samples: 0,
            position_sq: [0.0; 3],
            position_max: 0.0,
            position_axis_max: [0.0; 3],
            attitude_sq: 0.0,
            attitude_max: 0.0,
            last_outside: None,
            last_tick: 0.0,
            delta_v: 0.0,
            delta_v_settled: 0.0,
            settled_time_s: 0.0,
            flown_s: 0.0,
            force_sq_time: 0.0,
            torque_sq_time: 0.0,
            force_max: 0.0,
            torque_max: 0.0,
            last_position_error: Vector3::zeros(),
            last_attitude_error: 0.0,
        }
    }

    /// The errors at tick `t` of the true `deputy` (relative to the true
    /// `chief`, ECI axes), recorded.
    pub fn record_tick(
        &mut self,
        t: f64,
        chief: &SpacecraftTruth,
        deputy: &SpacecraftTruth,
    ) -> Result<TickErrors, MetricsError> {
        // The target's position and frame depend on the chief's state, not on
        // the field it is assumed to move in (that enters only the rates,
        // which the metrics do not use): the cheaper two-body view serves.
        let chief_state = ChiefState {
            mu: self.constants.mu_m3_s2,
            position: chief.position,
            velocity: chief.velocity,
            gravity: ChiefGravity::Keplerian,
        };
        let view = chief_state.view().ok_or(MetricsError::DegenerateChief { time_s: t })?;
        let target = self.guidance.evaluate(t, &view).map_err(|source| MetricsError::Guidance { time_s: t, source })?;
        let rho = view.hill.hill_from_eci.apply(&deputy.position);
        let e_p = rho - target.position;
        let nt = view.hill.hill_from_eci.matrix().transpose() * target.hill_from_target;
        let bt = deputy.attitude.to_dcm().matrix() * nt;
        let angle = 4.0 * Mrp::from_dcm(&Dcm::from_matrix_unchecked(bt)).vector().norm().atan();
        self.ticks += 1;
        self.last_tick = t;
        if e_p.norm() > self.settings.settle_position_m || angle > self.settings.settle_attitude_rad {
            self.last_outside = Some(t);
        }
        if t >= self.settings.settling_time_s {
            self.samples += 1;
            for i in 0..3 {
                self.position_sq[i] += e_p[i] * e_p[i];
                self.position_axis_max[i] = self.position_axis_max[i].max(e_p[i].abs());
            }
            self.position_max = self.position_max.max(e_p.norm());
            self.attitude_sq += angle * angle;
            self.attitude_max = self.attitude_max.max(angle);
        }
        self.last_position_error = e_p;
        self.last_attitude_error = angle;
        Ok(TickErrors { position_hill_m: e_p, attitude_rad: angle })
    }

    /// The wrench `force` (N) and `torque` (N·m) applied from `t0` to `t1`
    /// on a deputy of mass `mass_kg` (at `t0`).
    pub fn record_interval(&mut self, t0: f64, t1: f64, force: &Vector3<f64>, torque: &Vector3<f64>, mass_kg: f64) {
        let dt = t1 - t0;
        if dt <= 0.0 {
            return;
        }
        let (f, tau) = (force.norm(), torque.norm());
        let dv = f / mass_kg * dt;
        self.delta_v += dv;
        let settled = (t1 - t0.max(self.settings.settling_time_s)).max(0.0);
        if settled > 0.0 {
            self.delta_v_settled += f / mass_kg * settled;
            self.settled_time_s += settled;
        }
        self.flown_s += dt;
        self.force_sq_time += f * f * dt;
        self.torque_sq_time += tau * tau * dt;
        self.force_max = self.force_max.max(f);
        self.torque_max = self.torque_max.max(tau);
    }

    /// The errors of the last tick.
    pub fn last(&self) -> TickErrors {
        TickErrors { position_hill_m: self.last_position_error, attitude_rad: self.last_attitude_error }
    }

    /// The time from which both errors stayed inside their bands (0 if they
    /// always were; `None` if they were outside at the last tick, or there
    /// was no tick).
    fn settling_time(&self) -> Option<f64> {
        if self.ticks == 0 {
            return None;
        }
        match self.last_outside {
            None => Some(0.0),
            Some(t) if t >= self.last_tick => None,
            Some(t) => Some(t),
        }
    }

    /// The statistics so far.
    pub fn summary(&self) -> MetricsSummary {
        let rms = |sum: f64| if self.samples > 0 { (sum / self.samples as f64).sqrt() } else { f64::NAN };
        // No sample after the settling time: no statistics (NaN), not zero.
        let max = |value: f64| if self.samples > 0 { value } else { f64::NAN };
        let over_time = |sum: f64| if self.flown_s > 0.0 { (sum / self.flown_s).sqrt() } else { f64::NAN };
        MetricsSummary {
            ticks: self.ticks,
            settling_time_s: self.settling_time(),
            position_error_rms_m: rms(self.position_sq.iter().sum()),
            position_error_max_m: max(self.position_max),
            position_error_rms_hill_m: self.position_sq.map(rms),
            position_error_max_hill_m: self.position_axis_max.map(max),
            attitude_error_rms_rad: rms(self.attitude_sq),
            attitude_error_max_rad: max(self.attitude_max),
            delta_v_m_s: self.delta_v,
            delta_v_after_settling_m_s: self.delta_v_settled,
            delta_v_per_day_after_settling_m_s: if self.settled_time_s > 0.0 {
                self.delta_v_settled / self.settled_time_s * 86_400.0
            } else {
                f64::NAN
            },
            force_max_n: self.force_max,
            torque_max_n_m: self.torque_max,
            force_rms_n: over_time(self.force_sq_time),
            torque_rms_n_m: over_time(self.torque_sq_time),
        }
    }
}

/// The metrics of one controlled deputy (in `summary.json`'s `control`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MetricsSummary {
    pub ticks: u64,
    /// Time after which the position and attitude errors stayed in their
    /// bands (`null`: not settled at the end).
    pub settling_time_s: Option<f64>,
    /// |e_p| after the settling time, m.
    pub position_error_rms_m: f64,
    pub position_error_max_m: f64,
    /// Per Hill axis (radial, along-track, cross-track), m.
    pub position_error_rms_hill_m: [f64; 3],
    pub position_error_max_hill_m: [f64; 3],
    /// The attitude error angle after the settling time, rad.
    pub attitude_error_rms_rad: f64,
    pub attitude_error_max_rad: f64,
    /// ∫|F|/m dt over the run, and from the settling time on (also per day).
    pub delta_v_m_s: f64,
    pub delta_v_after_settling_m_s: f64,
    pub delta_v_per_day_after_settling_m_s: f64,
    /// The applied force and torque: maximum and RMS over time.
    pub force_max_n: f64,
    pub torque_max_n_m: f64,
    pub force_rms_n: f64,
    pub torque_rms_n_m: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnc::guidance::{AttitudeTarget, TranslationTarget};
    use nalgebra::Matrix3;

    fn metrics(settling_time_s: f64) -> ControlMetrics {
        let guidance = GuidanceConfig {
            translation: TranslationTarget::HoldPoint(Vector3::new(0.0, -100.0, 0.0)),
            attitude: AttitudeTarget::HillAligned,
        };
        let constants = ModelConstants {
            mu_m3_s2: crate::astro::constants::GM_EARTH,
            gravity: ChiefGravity::Keplerian,
            mass_kg: 100.0,
            inertia_kg_m2: Matrix3::identity(),
            gravity_gradient: false,
        };
        let settings = MetricsSettings { settling_time_s, settle_position_m: 0.01, settle_attitude_rad: 1e-3 };
        ControlMetrics::new(settings, &guidance, &constants)
    }

    /// Δv integrates over the intervals flown: a last period cut short by
    /// the end of the run counts only what was flown (it used to count the
    /// whole period: 38 166 against 22.9 m/s on one case).
    #[test]
    fn delta_v_counts_the_time_flown() {
        let mut m = metrics(5.0);
        let f = Vector3::new(3.0, 4.0, 0.0);
        m.record_interval(0.0, 10.0, &f, &Vector3::zeros(), 100.0);
        m.record_interval(10.0, 10.25, &f, &Vector3::new(0.0, 0.0, 2.0), 100.0);
        let s = m.summary();
        assert!((s.delta_v_m_s - 5.0 / 100.0 * 10.25).abs() < 1e-15);
        assert!((s.delta_v_after_settling_m_s - 5.0 / 100.0 * 5.25).abs() < 1e-15);
        assert!((s.delta_v_per_day_after_settling_m_s - 0.05 * 86_400.0).abs() < 1e-9);
        assert_eq!((s.force_max_n, s.torque_max_n_m), (5.0, 2.0));
        assert!((s.force_rms_n - 5.0).abs() < 1e-15);
        assert!((s.torque_rms_n_m - (4.0 * 0.25 / 10.25f64).sqrt()).abs() < 1e-15);
    }
}
