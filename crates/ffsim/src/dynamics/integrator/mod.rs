//! Numerical integrators for the truth dynamics.
//!
//! - [`Method::Rk4`]: classical fourth-order Runge–Kutta, fixed step;
//! - [`Method::DormandPrince54`]: Dormand & Prince (1980) RK5(4)7M, adaptive, FSAL;
//! - [`Method::PrinceDormand87`]: Prince & Dormand (1981) RK8(7)13M, adaptive.
//!
//! The caller gives the end of each interval ([`Integrator::advance`]); the
//! integrator lands on it exactly and never steps across it, because control
//! ticks and thruster switching edges are discontinuities of the right-hand
//! side (DESIGN §4). The adaptive step size carries over from one interval to
//! the next; the FSAL stage does not (the right-hand side may change at the
//! boundary).
//!
//! A run can bound the work of an interval ([`Limits`]): a cap on the steps
//! since the last [`Integrator::reset_step_count`] (the runner resets it at
//! every output time, so a diverging solution that makes the adaptive step
//! collapse stops instead of crawling), an interrupt flag (Ctrl-C) and a
//! wall-clock deadline, checked at every step.
//!
//! Error control (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4):
//! `err = √(mean((ê_i / (atol + rtol·max(|y_i|, |ŷ_i|)))²))`, step accepted
//! when err ≤ 1, new step `h·clamp(0.9·err^(−1/(q+1)), 0.2, 5)` with q the
//! order of the embedded (lower-order) solution.

mod dopri54_tableau;
mod embedded;
mod rk4;
mod rk87_tableau;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

/// A first-order ODE system `ẏ = f(t, y)` on a flat state vector.
pub trait OdeSystem {
    /// Length of the state vector.
    fn dimension(&self) -> usize;

    /// Write `f(t, y)` into `dydt`. Models that fail (a NaN, a state outside
    /// their domain) return an error naming themselves.
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError>;

    /// Called after every accepted step with the new state: a place for
    /// projections such as quaternion renormalisation or an MRP shadow-set
    /// switch. Returns whether `y` was changed (a first-same-as-last stage is
    /// then re-evaluated). Default: nothing.
    fn after_step(&mut self, _t: f64, _y: &mut [f64]) -> bool {
        false
    }
}

/// A right-hand side that could not be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{model} failed at t = {t} s: {detail}")]
pub struct DerivativeError {
    /// The model that failed (e.g. "gravity: zonal J2..J6").
    pub model: String,
    /// Simulation time, s.
    pub t: f64,
    /// What went wrong.
    pub detail: String,
}

/// Why an integration stopped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrationError {
    /// The right-hand side failed.
    #[error(transparent)]
    Derivative(#[from] DerivativeError),
    /// The state became NaN or infinite during a step.
    #[error("the state became non-finite (component {component}) in the step from t = {t} s")]
    NonFiniteState {
        /// Start time of the failing step, s.
        t: f64,
        /// Index of the first non-finite component.
        component: usize,
    },
    /// The adaptive step size collapsed below round-off.
    #[error("step size {h:e} s underflowed at t = {t} s (tolerance too tight or a singularity)")]
    StepSizeUnderflow {
        /// Time, s.
        t: f64,
        /// The rejected step, s.
        h: f64,
    },
    /// A configuration value is unusable.
    #[error("invalid integrator setting: {0}")]
    InvalidSetting(String),
    /// More steps than [`Limits::max_steps`] since the last reset.
    #[error("{steps} integrator steps since the last output without reaching it, at t = {t} s (the limit: the solution is diverging or stiff)")]
    StepLimit {
        /// Time reached, s.
        t: f64,
        /// Steps taken since the last reset.
        steps: u64,
    },
    /// The interrupt flag was raised.
    #[error("interrupted at t = {t} s")]
    Interrupted {
        /// Time reached, s.
        t: f64,
    },
    /// The wall-clock deadline passed.
    #[error("wall-clock limit reached at t = {t} s")]
    Deadline {
        /// Time reached, s.
        t: f64,
    },
}

/// Bounds on the work of an integration (module documentation).
#[derive(Debug, Clone, Default)]
pub struct Limits {
    /// Steps (accepted and rejected) allowed between two
    /// [`Integrator::reset_step_count`] calls.
    pub max_steps: Option<u64>,
    /// Stop when this becomes true.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Stop after this instant.
    pub deadline: Option<Instant>,
}

/// What the engines check at each step.
#[derive(Debug, Clone, Default)]
pub(crate) struct Guard {
    limits: Limits,
    steps: u64,
}

impl Guard {
    /// One more step from time `t`: an error if a limit is reached.
    fn step(&mut self, t: f64) -> Result<(), IntegrationError> {
        self.steps += 1;
        if let Some(max) = self.limits.max_steps {
            if self.steps > max {
                return Err(IntegrationError::StepLimit { t, steps: self.steps - 1 });
            }
        }
        if let Some(flag) = &self.limits.interrupt {
            if flag.load(Ordering::Relaxed) {
                return Err(IntegrationError::Interrupted { t });
            }
        }
        // The clock every 64 steps (reading it costs about 20 ns).
        if let Some(deadline) = self.limits.deadline {
            if self.steps % 64 == 1 && Instant::now() >= deadline {
                return Err(IntegrationError::Deadline { t });
            }
        }
        Ok(())
    }
}

/// Tolerances of the adaptive methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance, in the units of each state component.
    pub absolute: f64,
    /// First trial step, s (`None`: estimated from the derivative).
    pub initial_step: Option<f64>,
    /// Largest step allowed, s (`None`: unlimited).
    pub max_step: Option<f64>,
}

/// The integration method and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step RK4 with nominal step `step` s; each interval is split into
    /// equal steps no longer than it.
    Rk4 {
        /// Nominal step, s.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    DormandPrince54(Tolerances),
    /// Adaptive Prince–Dormand 8(7).
    PrinceDormand87(Tolerances),
}

/// Work counters, cumulative over the integrator's life.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

/// An integrator with its preallocated workspace (no allocation per step).
#[derive(Debug, Clone)]
pub struct Integrator {
    engine: Engine,
    stats: Statistics,
    guard: Guard,
}

#[derive(Debug, Clone)]
enum Engine {
    Rk4(rk4::Rk4),
    Dp54(embedded::Embedded<7>),
    Pd87(embedded::Embedded<13>),
}

impl Integrator {
    /// An integrator for systems of `dimension` components.
    pub fn new(method: Method, dimension: usize) -> Result<Self, IntegrationError> {
        let engine = match method {
            Method::Rk4 { step } => {
                if !(step.is_finite() && step > 0.0) {
                    return Err(IntegrationError::InvalidSetting(format!("RK4 step must be positive, got {step}")));
                }
                Engine::Rk4(rk4::Rk4::new(step, dimension))
            }
            Method::DormandPrince54(tol) => {
                check_tolerances(&tol)?;
                Engine::Dp54(embedded::Embedded::new(&dopri54_tableau::TABLEAU, tol, dimension))
            }
            Method::PrinceDormand87(tol) => {
                check_tolerances(&tol)?;
                Engine::Pd87(embedded::Embedded::new(&embedded::RK87, tol, dimension))
            }
        };
        Ok(Self { engine, stats: Statistics::default(), guard: Guard::default() })
    }

    /// Bound the work of the next intervals ([`Limits`]).
    pub fn set_limits(&mut self, limits: Limits) {
        self.guard.limits = limits;
    }

    /// Start counting steps for [`Limits::max_steps`] afresh.
    pub fn reset_step_count(&mut self) {
        self.guard.steps = 0;
    }

    /// Integrate `y` from `*t` to exactly `t_end` (either direction), leaving
    /// `*t == t_end` on success. On error, `*t` and `y` hold the last accepted step.
    pub fn advance<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), IntegrationError> {
        if !t_end.is_finite() {
            return Err(IntegrationError::InvalidSetting(format!("end time {t_end} is not finite")));
        }
        let guard = &mut self.guard;
        match &mut self.engine {
            Engine::Rk4(e) => e.advance(system, t, y, t_end, &mut self.stats, guard),
            Engine::Dp54(e) => e.advance(system, t, y, t_end, &mut self.stats, guard),
            Engine::Pd87(e) => e.advance(system, t, y, t_end, &mut self.stats, guard),
        }
    }

    /// Work done so far.
    pub fn statistics(&self) -> Statistics {
        self.stats
    }
}

fn check_tolerances(tol: &Tolerances) -> Result<(), IntegrationError> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if !(ok(tol.relative) && ok(tol.absolute)) {
        return Err(IntegrationError::InvalidSetting(format!(
            "tolerances must be positive: rtol = {}, atol = {}",
            tol.relative, tol.absolute
        )));
    }
    for (name, value) in [("initial step", tol.initial_step), ("max step", tol.max_step)] {
        if let Some(v) = value {
            if !ok(v) {
                return Err(IntegrationError::InvalidSetting(format!("{name} must be positive, got {v}")));
            }
        }
    }
    Ok(())
}

/// Index of the first non-finite component, if any.
fn first_non_finite(y: &[f64]) -> Option<usize> {
    y.iter().position(|x| !x.is_finite())
}

#[cfg(test)]
mod tests;
