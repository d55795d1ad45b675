//! What protects a run and its user while it goes (DESIGN §2): divergence
//! limits that stop it with a cause, and the keep-out zone around every
//! spacecraft.
//!
//! At every integration boundary, for every spacecraft: |ω| against
//! `safety.max_angular_rate_rad_s` and each deputy's range from the chief
//! against `safety.max_range_m` — a loop that goes unstable spins up or
//! flies off long before the integrator would notice, and stopping then
//! keeps the run from crawling for hours. The cause names what diverged, by
//! how much, when, and the likely reason (from the loop rates estimated
//! before the run, `super::preflight`). A spacecraft below the Earth's
//! surface ([`crate::astro::ellipsoid`]) stops the run too.
//!
//! The separation of every pair (chief–deputy and deputy–deputy) is
//! tracked between boundaries as well as at them: the relative path from
//! the last boundary to this one is interpolated from both ends' positions
//! and velocities (`super::closest`, 16 points per interval), so a fly-by
//! between two boundaries is seen. Its minimum is reported and every entry
//! into the keep-out radius is an event with its (interpolated) time and
//! range.

use super::closest::{ranges_on_segment, PathSample, SIXTEENTHS};
use super::preflight::LoopCheck;
use crate::astro::ellipsoid::radial_height;
use crate::dynamics::formation::SpacecraftTruth;
use crate::event_log::Event;
use crate::scenario::Safety;

/// A spacecraft beyond a limit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{spacecraft} {quantity} {value:.3e} {unit} exceeds the {limit} {unit} limit (safety.{key}) at t = {time_s:.3} s: {reason}")]
pub struct Divergence {
    pub spacecraft: String,
    /// "angular rate" or "range from the chief".
    pub quantity: &'static str,
    pub value: f64,
    pub limit: f64,
    pub unit: &'static str,
    /// The scenario key of the limit.
    pub key: &'static str,
    pub time_s: f64,
    /// The likely reason.
    pub reason: String,
}

/// A spacecraft below the Earth's surface.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{spacecraft} is {depth_m:.0} m below the Earth's surface (WGS-84 ellipsoid) at t = {time_s:.3} s: {reason}")]
pub struct BelowSurface {
    pub spacecraft: String,
    pub depth_m: f64,
    pub time_s: f64,
    /// The likely reason.
    pub reason: String,
}

/// What stops a run for its safety.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SafetyStop {
    #[error(transparent)]
    Divergence(#[from] Divergence),
    #[error(transparent)]
    BelowSurface(#[from] BelowSurface),
}

/// A pair closer than the keep-out radius.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KeepOutViolation {
    pub time_s: f64,
    /// The two spacecraft.
    pub first: String,
    pub second: String,
    /// Their separation when it was seen, m.
    pub range_m: f64,
}

impl Event for KeepOutViolation {
    fn kind(&self) -> &'static str {
        "keep_out"
    }
}

/// The limits being watched and the pairs' separations.
#[derive(Debug, Clone)]
pub struct SafetyMonitor {
    safety: Safety,
    names: Vec<String>,
    /// Per pair (i < j): the minimum separation seen and whether inside now.
    min_range: Vec<f64>,
    inside: Vec<bool>,
    /// Per spacecraft, the loop check of its flight software (None: not controlled).
    loops: Vec<Option<LoopCheck>>,
    /// The state at the last check (empty before the first), to
    /// interpolate the pairs' paths since.
    previous_t: f64,
    previous: Vec<SpacecraftTruth>,
}

/// Index of pair (i, j), i < j, among n spacecraft.
fn pair_index(n: usize, i: usize, j: usize) -> usize {
    i * n - i * (i + 1) / 2 + (j - i - 1)
}

impl SafetyMonitor {
    /// For spacecraft named `names` (chief first), with each one's loop check.
    pub fn new(safety: Safety, names: Vec<String>, loops: Vec<Option<LoopCheck>>) -> Self {
        let n = names.len();
        let pairs = n * n.saturating_sub(1) / 2;
        Self {
            safety,
            names,
            min_range: vec![f64::INFINITY; pairs],
            inside: vec![false; pairs],
            loops,
            previous_t: f64::NAN,
            previous: Vec::with_capacity(n),
        }
    }

    /// Check the state at `t` (`truths[0]` the chief in ECI, the others
    /// relative to it, in ECI axes): a divergence or a spacecraft below the
    /// surface stops the run; keep-out entries since the last check are
    /// pushed onto `violations`.
    pub fn check(
        &mut self,
        t: f64,
        truths: &[SpacecraftTruth],
        violations: &mut impl FnMut(KeepOutViolation),
    ) -> Result<(), SafetyStop> {
        for (i, s) in truths.iter().enumerate() {
            self.check_limits(i, s, t)?;
            let absolute = if i == 0 { s.position } else { truths[0].position + s.position };
            let height = radial_height(&absolute);
            if height < 0.0 {
                return Err(BelowSurface {
                    spacecraft: self.names[i].clone(),
                    depth_m: -height,
                    time_s: t,
                    reason: if i == 0 {
                        "the chief's orbit decayed or was driven into the Earth".to_string()
                    } else {
                        self.reason(i, "translation")
                    },
                }
                .into());
            }
        }
        let interpolate = self.previous.len() == truths.len() && t > self.previous_t;
        let n = truths.len();
        for i in 0..n {
            for j in (i + 1)..n {
                // The path of j relative to i (the chief's relative state is zero).
                let sample = |states: &[SpacecraftTruth], time: f64| {
                    let of = |k: usize| PathSample {
                        t: time,
                        position: if k == 0 { nalgebra::Vector3::zeros() } else { states[k].position },
                        velocity: if k == 0 { nalgebra::Vector3::zeros() } else { states[k].velocity },
                    };
                    of(j).relative_to(&of(i))
                };
                let now = sample(truths, t);
                let before = interpolate.then(|| sample(&self.previous, self.previous_t));
                let k = pair_index(n, i, j);
                let mut see = |time_s: f64, range: f64| {
                    self.min_range[k] = self.min_range[k].min(range);
                    let inside = range < self.safety.keep_out_radius_m;
                    if inside && !self.inside[k] {
                        violations(KeepOutViolation {
                            time_s,
                            first: self.names[i].clone(),
                            second: self.names[j].clone(),
                            range_m: range,
                        });
                    }
                    self.inside[k] = inside;
                };
                if let Some(before) = before {
                    for (time_s, range) in ranges_on_segment(&before, &now, &SIXTEENTHS) {
                        see(time_s, range);
                    }
                } else {
                    see(t, now.position.norm());
                }
            }
        }
        self.previous.clear();
        self.previous.extend_from_slice(truths);
        self.previous_t = t;
        Ok(())
    }

    /// Spacecraft `i`'s rate, and range from the chief, against the limits.
    fn check_limits(&self, i: usize, s: &SpacecraftTruth, t: f64) -> Result<(), Divergence> {
        let rate = s.angular_velocity_body.norm();
        if rate.is_nan() || rate > self.safety.max_angular_rate_rad_s {
            return Err(Divergence {
                spacecraft: self.names[i].clone(),
                quantity: "angular rate",
                value: rate,
                limit: self.safety.max_angular_rate_rad_s,
                unit: "rad/s",
                key: "max_angular_rate_rad_s",
                time_s: t,
                reason: self.reason(i, "attitude"),
            });
        }
        if i > 0 {
            let range = s.position.norm();
            if range.is_nan() || range > self.safety.max_range_m {
                return Err(Divergence {
                    spacecraft: self.names[i].clone(),
                    quantity: "range from the chief",
                    value: range,
                    limit: self.safety.max_range_m,
                    unit: "m",
                    key: "max_range_m",
                    time_s: t,
                    reason: self.reason(i, "translation"),
                });
            }
        }
        Ok(())
    }

    /// The likely reason spacecraft `index` diverged in `loop_name`.
    fn reason(&self, index: usize, loop_name: &str) -> String {
        match self.loops.get(index).and_then(|l| l.as_ref()) {
            None => "it is not controlled (its initial state or the environment took it there)".to_string(),
            Some(check) => check.explain_divergence(loop_name),
        }
    }

    /// The smallest separation seen between spacecraft `i` and `j`, m.
    pub fn min_range(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i < j { (i, j) } else { (j, i) };
        self.min_range.get(pair_index(self.names.len(), i, j)).copied().unwrap_or(f64::NAN)
    }

    /// The smallest separation of any pair, m (infinite for one spacecraft).
    pub fn min_separation(&self) -> f64 {
        self.min_range.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::rotation::Quaternion;
    use nalgebra::Vector3;

    fn truth(position: Vector3<f64>, rate: f64) -> SpacecraftTruth {
        SpacecraftTruth {
            position,
            velocity: Vector3::zeros(),
            attitude: Quaternion::identity(),
            angular_velocity_body: Vector3::new(0.0, 0.0, rate),
            mass_kg: 1.0,
            propellant_kg: 0.0,
        }
    }

    fn safety() -> Safety {
        Safety {
            keep_out_radius_m: 5.0,
            max_angular_rate_rad_s: 1.0,
            max_range_m: 1000.0,
            max_steps_per_output: 10,
            max_output_rows: 10,
            max_ticks: 10,
            max_wall_s: None,
        }
    }

    fn moving(position: Vector3<f64>, velocity: Vector3<f64>) -> SpacecraftTruth {
        SpacecraftTruth { velocity, ..truth(position, 0.0) }
    }

    /// Three spacecraft: a fly-by between two checks 3 s apart is seen,
    /// with its entry time and closest range to the interpolation's
    /// resolution (`super::closest`); one event per entry; the pairs'
    /// minima.
    #[test]
    fn keep_out_between_checks() {
        let names = vec!["chief".to_string(), "a".to_string(), "b".to_string()];
        let mut m = SafetyMonitor::new(safety(), names, vec![None, None, None]);
        let mut events = Vec::new();
        let chief = truth(Vector3::new(7e6, 0.0, 0.0), 0.0);
        // a holds 20 m from the chief; b flies past a at 10 m/s, 2 m off,
        // closest at t = 4.4 s, inside a's 5 m from 4.4 − 0.458 to 4.4 + 0.458 s.
        let a = truth(Vector3::new(0.0, 20.0, 0.0), 0.1);
        let v = Vector3::new(10.0, 0.0, 0.0);
        let b = |t: f64| moving(Vector3::new(10.0 * (t - 4.4), 22.0, 0.0), v);
        for t in [0.0, 3.0, 6.0, 9.0] {
            m.check(t, &[chief, a, b(t)], &mut |e| events.push(e)).unwrap();
        }
        assert_eq!(events.len(), 1, "{events:?}");
        let entry = 4.4 - (25.0f64 - 4.0).sqrt() / 10.0;
        let e = &events[0];
        assert_eq!((e.first.as_str(), e.second.as_str()), ("a", "b"));
        assert!(e.time_s >= entry && e.time_s <= entry + 3.0 / 16.0, "entry at {} for {entry}", e.time_s);
        assert!(e.range_m < 5.0);
        let bound = (10.0 * 3.0 / 16.0f64).powi(2) / (8.0 * 2.0);
        assert!(m.min_range(1, 2) >= 2.0 && m.min_range(1, 2) <= 2.0 + bound, "{}", m.min_range(1, 2));
        assert_eq!(m.min_range(0, 1), 20.0);
        assert_eq!(m.min_separation(), m.min_range(2, 1));
        // Sampled only at the checks, the pass would have been missed: b is
        // 15.6 m and 16.0 m from a at t = 3 and 6 s.
        assert!((b(3.0).position - a.position).norm() > 14.0 && (b(6.0).position - a.position).norm() > 14.0);
        // Back in for a second pass: a second event.
        let back = |t: f64| moving(Vector3::new(-10.0 * (t - 13.0), 22.0, 0.0), -v);
        for t in [12.0, 15.0] {
            m.check(t, &[chief, a, back(t)], &mut |e| events.push(e)).unwrap();
        }
        assert_eq!(events.len(), 2);
    }

    /// A rate or a range beyond its limit, or a NaN, stops the check with
    /// the key; so does a spacecraft below the surface, chief or deputy.
    #[test]
    fn limits_and_the_surface() {
        let names = vec!["chief".to_string(), "a".to_string(), "b".to_string()];
        let mut m = SafetyMonitor::new(safety(), names, vec![None, None, None]);
        let chief = truth(Vector3::new(7e6, 0.0, 0.0), 0.0);
        let spinning = [chief, truth(Vector3::new(0.0, 10.0, 0.0), 12.0), truth(Vector3::new(0.0, 60.0, 0.0), 0.0)];
        let SafetyStop::Divergence(e) = m.check(5.0, &spinning, &mut |_| {}).unwrap_err() else { panic!() };
        assert_eq!((e.spacecraft.as_str(), e.quantity, e.value), ("a", "angular rate", 12.0));
        assert!(
            e.to_string().contains("exceeds the 1 rad/s limit (safety.max_angular_rate_rad_s) at t = 5.000 s"),
            "{e}"
        );
        let far = [chief, truth(Vector3::new(0.0, 10.0, 0.0), 0.0), truth(Vector3::new(0.0, 2000.0, 0.0), 0.0)];
        let SafetyStop::Divergence(e) = m.check(6.0, &far, &mut |_| {}).unwrap_err() else { panic!() };
        assert_eq!((e.spacecraft.as_str(), e.quantity), ("b", "range from the chief"));
        let nan = [chief, truth(Vector3::new(0.0, 10.0, 0.0), f64::NAN), truth(Vector3::new(0.0, 60.0, 0.0), 0.0)];
        assert!(m.check(7.0, &nan, &mut |_| {}).is_err(), "a NaN rate is a divergence");
        let low = truth(Vector3::new(6_370e3, 0.0, 0.0), 0.0);
        let SafetyStop::BelowSurface(e) = m.check(8.0, &[low, spinning[2], far[1]], &mut |_| {}).unwrap_err() else {
            panic!()
        };
        assert_eq!(e.spacecraft, "chief");
        assert!((e.depth_m - 8_136.3).abs() < 1e-6, "{e}");
        // Over the pole, 6 370 km is 13 km up; a deputy 900 m under the
        // chief at 6 379 km over the equator is below.
        let polar = truth(Vector3::new(0.0, 0.0, 6_370e3), 0.0);
        m.check(9.0, &[polar, spinning[2], far[1]], &mut |_| {}).unwrap();
        let high = truth(Vector3::new(6_379e3, 0.0, 0.0), 0.0);
        let under = truth(Vector3::new(-900.0, 0.0, 0.0), 0.0);
        let SafetyStop::BelowSurface(e) = m.check(10.0, &[high, under, far[1]], &mut |_| {}).unwrap_err() else {
            panic!()
        };
        assert_eq!(e.spacecraft, "a");
        assert!(e.to_string().contains("below the Earth's surface (WGS-84 ellipsoid) at t = 10.000 s"), "{e}");
    }
}
