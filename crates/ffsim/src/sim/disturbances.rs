//! What the controller fights: each environment model's share of every
//! deputy's relative acceleration (deputy minus chief) and of its torque,
//! sampled at the output rows, as RMS and maximum per model (the summary's
//! `deputies[].disturbances`). The flight software models some of it (J2 in
//! its chief and relative dynamics, gravity gradient if asked); the rest
//! reaches the loop as an unmodelled disturbance.

use super::summary::{DisturbanceSummary, ModelDisturbance};
use crate::dynamics::formation::FormationDynamics;
use nalgebra::Vector3;

/// Running sums per deputy and model.
#[derive(Debug, Default)]
pub(super) struct DisturbanceTracker {
    /// `[deputy][model]` = (Σ|a|², max |a|) for forces, then torques.
    forces: Vec<Vec<(f64, f64)>>,
    torques: Vec<Vec<(f64, f64)>>,
    samples: usize,
    force_buffer: Vec<Vector3<f64>>,
    torque_buffer: Vec<Vector3<f64>>,
}

impl DisturbanceTracker {
    /// Add the state `(t, y)`.
    pub(super) fn record(&mut self, dynamics: &FormationDynamics, t: f64, y: &[f64]) {
        let deputies = dynamics.spacecraft_count() - 1;
        self.forces.resize_with(deputies, Vec::new);
        self.torques.resize_with(deputies, Vec::new);
        for d in 0..deputies {
            dynamics.disturbances(t, y, d + 1, &mut self.force_buffer, &mut self.torque_buffer);
            for (sums, values) in
                [(&mut self.forces[d], &self.force_buffer), (&mut self.torques[d], &self.torque_buffer)]
            {
                sums.resize(values.len(), (0.0, 0.0));
                for (sum, v) in sums.iter_mut().zip(values.iter()) {
                    let n = v.norm();
                    if n.is_finite() {
                        sum.0 += n * n;
                        sum.1 = sum.1.max(n);
                    }
                }
            }
        }
        self.samples += 1;
    }

    /// Deputy `index`'s statistics (0-based among the deputies).
    pub(super) fn summary(&self, dynamics: &FormationDynamics, index: usize) -> DisturbanceSummary {
        let stats = |sums: Option<&Vec<(f64, f64)>>, names: Vec<String>| -> Vec<ModelDisturbance> {
            names
                .into_iter()
                .enumerate()
                .map(|(k, model)| {
                    let (sq, max) = sums.and_then(|s| s.get(k)).copied().unwrap_or((0.0, 0.0));
                    let rms = if self.samples > 0 { (sq / self.samples as f64).sqrt() } else { 0.0 };
                    ModelDisturbance { model, rms, max }
                })
                .collect()
        };
        DisturbanceSummary {
            samples: self.samples,
            accelerations_m_s2: stats(self.forces.get(index), dynamics.force_names()),
            torques_n_m: stats(self.torques.get(index), dynamics.torque_names()),
        }
    }
}
