//! Classical fourth-order Runge–Kutta (Kutta 1901; Hairer et al. table II.1.2).

use super::{first_non_finite, Guard, IntegrationError, OdeSystem, Statistics};

#[derive(Debug, Clone)]
pub(super) struct Rk4 {
    step: f64,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl Rk4 {
    pub(super) fn new(step: f64, dimension: usize) -> Self {
        Self { step, k: std::array::from_fn(|_| vec![0.0; dimension]), stage: vec![0.0; dimension] }
    }

    pub(super) fn advance<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Statistics,
        guard: &mut Guard,
    ) -> Result<(), IntegrationError> {
        let span = t_end - *t;
        if span == 0.0 {
            return Ok(());
        }
        // Equal steps no longer than the nominal one; an interval that is a
        // whole number of steps (to round-off) keeps the nominal step.
        let steps = ((span.abs() / self.step) * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let t0 = *t;
        let h = span / steps as f64;
        for n in 0..steps {
            let ts = t0 + h * n as f64;
            guard.step(ts)?;
            let [k1, k2, k3, k4] = &mut self.k;
            system.derivative(ts, y, k1)?;
            for i in 0..y.len() {
                self.stage[i] = y[i] + 0.5 * h * k1[i];
            }
            system.derivative(ts + 0.5 * h, &self.stage, k2)?;
            for i in 0..y.len() {
                self.stage[i] = y[i] + 0.5 * h * k2[i];
            }
            system.derivative(ts + 0.5 * h, &self.stage, k3)?;
            for i in 0..y.len() {
                self.stage[i] = y[i] + h * k3[i];
            }
            let t_next = if n + 1 == steps { t_end } else { t0 + h * (n + 1) as f64 };
            system.derivative(t_next, &self.stage, k4)?;
            for i in 0..y.len() {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            if let Some(component) = first_non_finite(y) {
                return Err(IntegrationError::NonFiniteState { t: ts, component });
            }
            system.after_step(t_next, y);
            *t = t_next;
            stats.accepted_steps += 1;
            stats.evaluations += 4;
        }
        Ok(())
    }
}
