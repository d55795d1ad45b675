//! Generic adaptive engine for explicit embedded Runge–Kutta pairs.
//!
//! Propagates the higher-order solution (local extrapolation) and controls the
//! step with the difference to the embedded lower-order one (module docs of
//! [`super`]). Initial step: Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! §II.4, "Starting step size".

// Stage sums walk several arrays (k, y, stage) in lockstep; index loops read
// like the tableau formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::{first_non_finite, rk87_tableau, Guard, IntegrationError, OdeSystem, Statistics, Tolerances};

/// An explicit embedded Runge–Kutta pair with `S` stages.
#[derive(Debug)]
pub(super) struct Tableau<const S: usize> {
    pub(super) c: [f64; S],
    pub(super) a: [[f64; S]; S],
    pub(super) b_high: [f64; S],
    pub(super) b_low: [f64; S],
    /// Order of the embedded (error-estimating) solution.
    pub(super) low_order: u32,
    /// First-same-as-last: the last stage is evaluated at the accepted solution.
    pub(super) fsal: bool,
}

pub(super) const RK87: Tableau<{ super::rk87_tableau::STAGES }> = Tableau {
    c: rk87_tableau::C,
    a: rk87_tableau::A,
    b_high: rk87_tableau::B_HIGH,
    b_low: rk87_tableau::B_LOW,
    low_order: 7,
    fsal: false,
};

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 5.0;
/// A step (other than one landing on the interval end) shorter than this
/// times max(|t|, |t_end|) is a step-size underflow: the solution is (near)
/// singular, e.g. a spacecraft through the Earth's centre. Without it, an
/// interval starting at t = 0 could creep on with steps of 1e-300 s.
const MIN_STEP_RELATIVE: f64 = 1e-12;

#[derive(Debug, Clone)]
pub(super) struct Embedded<const S: usize> {
    tableau: &'static Tableau<S>,
    tol: Tolerances,
    k: [Vec<f64>; S],
    stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Step magnitude to try next, carried across intervals.
    next_step: Option<f64>,
}

impl<const S: usize> Embedded<S> {
    pub(super) fn new(tableau: &'static Tableau<S>, tol: Tolerances, dimension: usize) -> Self {
        Self {
            tableau,
            tol,
            k: std::array::from_fn(|_| vec![0.0; dimension]),
            stage: vec![0.0; dimension],
            y_new: vec![0.0; dimension],
            next_step: tol.initial_step,
        }
    }

    fn scale(&self, y: f64, y_new: f64) -> f64 {
        self.tol.absolute + self.tol.relative * y.abs().max(y_new.abs())
    }

    /// RMS of `v / scale(y)`.
    fn scaled_norm(&self, v: &[f64], y: &[f64]) -> f64 {
        let sum: f64 = v.iter().zip(y).map(|(v, y)| (v / self.scale(*y, *y)).powi(2)).sum();
        (sum / v.len().max(1) as f64).sqrt()
    }

    /// Hairer's starting step; uses `k[0] = f(t, y)` and one more evaluation.
    fn starting_step<Sys: OdeSystem>(
        &mut self,
        system: &mut Sys,
        t: f64,
        y: &[f64],
        direction: f64,
        remaining: f64,
        stats: &mut Statistics,
    ) -> Result<f64, IntegrationError> {
        let d0 = self.scaled_norm(y, y);
        let d1 = self.scaled_norm(&self.k[0], y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(remaining);
        for i in 0..y.len() {
            self.stage[i] = y[i] + direction * h0 * self.k[0][i];
        }
        let (first, rest) = self.k.split_at_mut(1);
        system.derivative(t + direction * h0, &self.stage, &mut rest[0])?;
        stats.evaluations += 1;
        let (tol, k0, k1) = (self.tol, &first[0], &rest[0]);
        let mut sum = 0.0;
        for i in 0..y.len() {
            let scale = tol.absolute + tol.relative * y[i].abs();
            sum += ((k1[i] - k0[i]) / scale).powi(2);
        }
        let d2 = (sum / y.len().max(1) as f64).sqrt() / h0;
        let order = f64::from(self.tableau.low_order + 1);
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(1.0 / order) };
        Ok((100.0 * h0).min(h1))
    }

    pub(super) fn advance<Sys: OdeSystem>(
        &mut self,
        system: &mut Sys,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Statistics,
        guard: &mut Guard,
    ) -> Result<(), IntegrationError> {
        let tab = self.tableau;
        let exponent = -1.0 / f64::from(tab.low_order + 1);
        let direction = (t_end - *t).signum();
        let mut first_stage_valid = false;
        while *t != t_end {
            guard.step(*t)?;
            if !first_stage_valid {
                system.derivative(*t, y, &mut self.k[0])?;
                stats.evaluations += 1;
                first_stage_valid = true;
            }
            let suggested = match self.next_step {
                Some(h) => h,
                None => self.starting_step(system, *t, y, direction, (t_end - *t).abs(), stats)?,
            };
            let suggested = self.tol.max_step.map_or(suggested, |m| suggested.min(m));
            let remaining = (t_end - *t).abs();
            let last = suggested >= remaining * (1.0 - 1e-12);
            let h = if last { remaining } else { suggested };
            if !last && h < MIN_STEP_RELATIVE * t.abs().max(t_end.abs()) {
                return Err(IntegrationError::StepSizeUnderflow { t: *t, h });
            }
            let hs = direction * h;

            for s in 1..S {
                for i in 0..y.len() {
                    let mut acc = 0.0;
                    for j in 0..s {
                        acc += tab.a[s][j] * self.k[j][i];
                    }
                    self.stage[i] = y[i] + hs * acc;
                }
                system.derivative(*t + tab.c[s] * hs, &self.stage, &mut self.k[s])?;
            }
            stats.evaluations += (S - 1) as u64;

            let mut sum = 0.0;
            for i in 0..y.len() {
                let (mut high, mut error) = (0.0, 0.0);
                for j in 0..S {
                    high += tab.b_high[j] * self.k[j][i];
                    error += (tab.b_high[j] - tab.b_low[j]) * self.k[j][i];
                }
                self.y_new[i] = y[i] + hs * high;
                sum += (hs * error / self.scale(y[i], self.y_new[i])).powi(2);
            }
            let err = (sum / y.len().max(1) as f64).sqrt();

            if err.is_finite() && err <= 1.0 {
                if let Some(component) = first_non_finite(&self.y_new) {
                    return Err(IntegrationError::NonFiniteState { t: *t, component });
                }
                y.copy_from_slice(&self.y_new);
                *t = if last { t_end } else { *t + hs };
                let projected = system.after_step(*t, y);
                stats.accepted_steps += 1;
                let factor =
                    if err == 0.0 { MAX_FACTOR } else { (SAFETY * err.powf(exponent)).clamp(MIN_FACTOR, MAX_FACTOR) };
                // A step shortened to land on t_end says nothing against the longer one.
                self.next_step = Some(if last { suggested.max(h * factor) } else { h * factor });
                if tab.fsal && !projected {
                    self.k.swap(0, S - 1);
                } else {
                    first_stage_valid = false;
                }
            } else {
                stats.rejected_steps += 1;
                let factor = if err.is_finite() { (SAFETY * err.powf(exponent)).max(MIN_FACTOR) } else { MIN_FACTOR };
                let shrunk = h * factor.min(1.0);
                if *t + direction * shrunk == *t || shrunk < MIN_STEP_RELATIVE * t.abs().max(t_end.abs()) {
                    return Err(IntegrationError::StepSizeUnderflow { t: *t, h: shrunk });
                }
                self.next_step = Some(shrunk);
            }
        }
        Ok(())
    }
}
