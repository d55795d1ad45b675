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
//! before the run, `super::preflight`). The separation of every pair
//! (chief–deputy and deputy–deputy) is tracked: its minimum is reported and
//! every entry into the keep-out radius is an event with its time and range.

use super::preflight::LoopCheck;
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
        Self { safety, names, min_range: vec![f64::INFINITY; pairs], inside: vec![false; pairs], loops }
    }

    /// Check the state at `t` (`truths[0]` the chief in ECI, the others
    /// relative to it): a divergence stops the run; keep-out entries are
    /// pushed onto `violations`.
    pub fn check(
        &mut self,
        t: f64,
        truths: &[SpacecraftTruth],
        violations: &mut impl FnMut(KeepOutViolation),
    ) -> Result<(), Divergence> {
        let n = truths.len();
        for (i, s) in truths.iter().enumerate() {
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
        }
        for i in 0..n {
            for j in (i + 1)..n {
                let range =
                    if i == 0 { truths[j].position.norm() } else { (truths[j].position - truths[i].position).norm() };
                let k = pair_index(n, i, j);
                self.min_range[k] = self.min_range[k].min(range);
                let inside = range < self.safety.keep_out_radius_m;
                if inside && !self.inside[k] {
                    violations(KeepOutViolation {
                        time_s: t,
                        first: self.names[i].clone(),
                        second: self.names[j].clone(),
                        range_m: range,
                    });
                }
                self.inside[k] = inside;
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

    /// Three spacecraft: the pairs' minima, one event per entry into the
    /// keep-out zone, and a rate or a range beyond its limit stops the check.
    #[test]
    fn keep_out_entries_and_limits() {
        let names = vec!["chief".to_string(), "a".to_string(), "b".to_string()];
        let mut m = SafetyMonitor::new(safety(), names, vec![None, None, None]);
        let mut events = Vec::new();
        let chief = truth(Vector3::new(7e6, 0.0, 0.0), 0.0);
        for (t, b_y) in [(0.0, 100.0), (1.0, 3.0), (2.0, 2.0), (3.0, 50.0), (4.0, 4.0)] {
            let states =
                [chief, truth(Vector3::new(0.0, 10.0, 0.0), 0.1), truth(Vector3::new(0.0, 10.0 + b_y, 0.0), 0.0)];
            m.check(t, &states, &mut |v| events.push(v)).unwrap();
        }
        assert_eq!(events.iter().map(|e| e.time_s).collect::<Vec<_>>(), vec![1.0, 4.0]);
        assert_eq!((events[0].first.as_str(), events[0].second.as_str(), events[0].range_m), ("a", "b", 3.0));
        assert_eq!(m.min_range(1, 2), 2.0);
        assert_eq!(m.min_range(0, 1), 10.0);
        assert_eq!(m.min_separation(), 2.0);
        let spinning = [chief, truth(Vector3::new(0.0, 10.0, 0.0), 12.0), truth(Vector3::new(0.0, 60.0, 0.0), 0.0)];
        let e = m.check(5.0, &spinning, &mut |_| {}).unwrap_err();
        assert_eq!((e.spacecraft.as_str(), e.quantity, e.value), ("a", "angular rate", 12.0));
        assert!(
            e.to_string().contains("exceeds the 1 rad/s limit (safety.max_angular_rate_rad_s) at t = 5.000 s"),
            "{e}"
        );
        let far = [chief, truth(Vector3::new(0.0, 10.0, 0.0), 0.0), truth(Vector3::new(0.0, 2000.0, 0.0), 0.0)];
        let e = m.check(6.0, &far, &mut |_| {}).unwrap_err();
        assert_eq!((e.spacecraft.as_str(), e.quantity), ("b", "range from the chief"));
        let nan = [chief, truth(Vector3::new(0.0, 10.0, 0.0), f64::NAN), truth(Vector3::new(0.0, 60.0, 0.0), 0.0)];
        assert!(m.check(7.0, &nan, &mut |_| {}).is_err(), "a NaN rate is a divergence");
    }
}
