//! The SDRE controller of one deputy (DESIGN §6.3): at each gain update the
//! SDC model at the current state, scaled ([`Scaling`]), its controllability
//! checked ([`margin`](super::margin)), the CARE
//! `ÃᵀP + PÃ − PB̃R̃⁻¹B̃ᵀP + Q̃ = 0` solved warm-started from the previous
//! update's P ([`riccati::newton::WarmCare`]), and the gain
//! `K = U R̃⁻¹B̃ᵀP S⁻¹`; at every tick `u = u_ff − K x` with the feed-forward
//! that cancels the drift, `B u_ff = −d` ([`feedforward`](super::feedforward)).
//! The input width N is the actuation model's (6 for the ideal wrench).
//!
//! Timing: the gain is recomputed every `update_every` ticks and held in
//! between; with `delay` a gain computed at one tick is applied from the next
//! (the computation takes a tick); the wall time of every update is kept
//! ([`UpdateTimes`]).
//!
//! Failures never reach the loop: an update whose model is not controllable
//! (margin below the tolerance), whose CARE has no stabilising solution or
//! whose gain is not finite keeps the last good gain and is reported as a
//! [`GainFailure`]. Before the first good gain the command is the
//! feed-forward alone; a non-finite command is replaced by zero.
//!
//! Designs ([`Design`]): the SDRE; the textbook linear baseline `Lqr` — one
//! constant gain, designed at the first tick on the model linearised at the
//! reference (the chief's orbit at that tick: Tschauner–Hempel, or
//! Clohessy–Wiltshire for a circular chief; zero attitude error about the
//! target frame with its rates at that tick), and that same linear model's
//! feed-forward along the current reference; and `LqrScheduled`, the gain
//! re-designed at each update on the model linearised at the chief at that
//! time, with the SDRE's nonlinear feed-forward at the current state (it
//! separates what the state-dependent gain brings from what the nonlinear
//! feed-forward brings).
//!
//! After its first gain update a tick allocates nothing (tested with a
//! counting allocator in `tests/allocation.rs`).

use super::feedforward::{drift_wrench, Feedforward};
use super::lqr::{linearised, LinearBaseline};
use super::margin::MarginWorkspace;
use super::timing::UpdateTimes;
use crate::gnc::model::sdc::model::{DW, EV};
use crate::gnc::model::sdc::scaling::Scaling;
use crate::gnc::model::sdc::{ChiefMotion, SdcModel, SdcSystem};
use crate::gnc::model::target::TargetState;
use nalgebra::{DMatrix, DVector, Vector3};
use riccati::newton::{NewtonOptions, WarmCare};
use riccati::RiccatiError;
use std::time::Instant;

/// Failed updates explained by a PBH test (the flight software keeps the
/// first 20 events in full).
const EXPLAINED_FAILURES: u64 = 20;

/// Characteristic sizes (Bryson's rule): `Q = diag(1/size²)` per state,
/// `R = diag(1/size²)` per input, in the units a user thinks in.
#[derive(Debug, Clone, PartialEq)]
pub struct SdreWeights {
    /// Position error, m.
    pub position_m: f64,
    /// Velocity error, m/s.
    pub velocity_m_s: f64,
    /// Attitude error angle, rad (the MRP size is tan(angle/4)).
    pub attitude_rad: f64,
    /// Rate error, rad/s.
    pub rate_rad_s: f64,
    /// Integral states: the size of ∫x is size(x) × this, of ∫∫x size(x) ×
    /// this², s.
    pub integral_time_s: f64,
    /// Per input, in the input's unit (N, N·m, or a thruster's level); 0
    /// removes the input (no authority).
    pub input_sizes: DVector<f64>,
}

impl SdreWeights {
    /// Sizes for the ideal wrench: `force_n` per body axis (N) and
    /// `torque_n_m` per body axis (N·m); 0 removes that input.
    pub fn for_wrench(
        position_m: f64,
        velocity_m_s: f64,
        attitude_rad: f64,
        rate_rad_s: f64,
        integral_time_s: f64,
        force_n: f64,
        torque_n_m: f64,
    ) -> Self {
        Self {
            position_m,
            velocity_m_s,
            attitude_rad,
            rate_rad_s,
            integral_time_s,
            input_sizes: DVector::from_row_slice(&[force_n, force_n, force_n, torque_n_m, torque_n_m, torque_n_m]),
        }
    }
}

/// Which model the gain is designed on (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Design {
    /// The SDC model at the current state (SDRE).
    #[default]
    Sdre,
    /// The textbook linear LQR: a constant gain and the linear model's
    /// feed-forward.
    Lqr,
    /// A gain re-designed at each update on the model linearised at the
    /// chief, with the SDRE's nonlinear feed-forward.
    LqrScheduled,
}

impl Design {
    /// As in a scenario file.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Sdre => "sdre",
            Self::Lqr => "lqr",
            Self::LqrScheduled => "lqr_scheduled",
        }
    }
}

/// Where a known acceleration the SDC form leaves out is to be evaluated
/// for this design's feed-forward: at the current state (SDRE and the
/// scheduled LQR) or on the reference (the linear LQR).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedforwardPoint {
    State,
    Reference,
}

/// How the controller runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SdreSettings {
    /// SDRE or a linear baseline.
    pub design: Design,
    pub weights: SdreWeights,
    /// Gain recomputed every this many control ticks (≥ 1).
    pub update_every: u32,
    /// A gain computed at one tick is applied from the next.
    pub delay: bool,
    /// Time unit of the scaling, s.
    pub scaling_time_s: f64,
    /// Smallest acceptable controllability margin σ_min(F̃)/σ_max(F̃).
    pub controllability_tolerance: f64,
}

/// Why a gain update was not used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GainFailure {
    #[error(
        "not controllable: actuation margin {margin:.3e} below {tolerance:.1e} (an input without authority, or a layout that does not span force and torque)"
    )]
    NotControllable { margin: f64, tolerance: f64 },
    #[error("CARE failed: {source}{pbh}")]
    Riccati {
        #[source]
        source: RiccatiError,
        /// The PBH stabilisability margin and worst eigenvalue, when computable.
        pbh: String,
    },
    #[error("the gain is not finite")]
    NonFiniteGain,
}

/// A bad setting (the controller cannot be built).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SdreSetupError {
    #[error("weight `{0}` must be a finite size > 0, got {1}")]
    Weight(&'static str, f64),
    #[error("input size {index} must be finite and ≥ 0, got {value}")]
    InputSize { index: usize, value: f64 },
    #[error("{sizes} input sizes for a model with {inputs} inputs")]
    InputWidth { sizes: usize, inputs: usize },
    #[error("`update_every` must be at least 1")]
    UpdateEvery,
    #[error("the model's integral states are inconsistent (a double integral without its single one)")]
    Integrals,
    #[error("`{0}` must be finite and > 0, got {1}")]
    Setting(&'static str, f64),
}

/// What the flight software knows of the motion beyond its SDC form, added
/// to the drift.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Known {
    /// An acceleration of the relative motion, Hill axes, m/s²: the
    /// differential J2 and the frame terms of a J2 chief
    /// ([`crate::gnc::model::chief::ChiefView::unmodelled_acceleration`],
    /// evaluated where [`SdreController::feedforward_point`] says).
    pub acceleration_hill: Vector3<f64>,
    /// An angular acceleration of the body, body axes, rad/s²: J⁻¹ times a
    /// modelled environment torque (the gravity gradient). Not used by the
    /// linear `lqr` design's constant feed-forward.
    pub angular_acceleration_body: Vector3<f64>,
}

/// What one tick did (the command itself is [`SdreController::input`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TickOutcome {
    /// Whether a gain update ran this tick (successful or not).
    pub updated: bool,
    /// Why the update, if it ran, was not used.
    pub failure: Option<GainFailure>,
    /// The command was not finite and was replaced by zero.
    pub non_finite_command: bool,
}

/// Zero the columns of B of inputs without authority.
fn remove_absent_inputs(system: &mut SdcSystem, inputs_on: &[bool]) {
    for (j, on) in inputs_on.iter().enumerate() {
        if !on {
            system.b.column_mut(j).fill(0.0);
        }
    }
}

/// The controller's state across ticks.
#[derive(Debug, Clone)]
pub struct SdreController {
    model: SdcModel,
    settings: SdreSettings,
    scaling: Scaling,
    /// Q̃, R̃⁻¹ (diagonal).
    q_scaled: DMatrix<f64>,
    r_inverse_scaled: DVector<f64>,
    /// Inputs present (size > 0).
    inputs_on: Vec<bool>,
    feedforward: Feedforward,
    system: SdcSystem,
    /// The linearised model of the LQR designs, and the linear LQR's
    /// constant model.
    linear: SdcSystem,
    baseline: LinearBaseline,
    scaled: SdcSystem,
    g_scaled: DMatrix<f64>,
    margin: MarginWorkspace,
    warm: WarmCare,
    newton: NewtonOptions,
    /// The last good P̃ (scaled), if `has_p`.
    p_scaled: DMatrix<f64>,
    has_p: bool,
    k_scaled: DMatrix<f64>,
    k_new: DMatrix<f64>,
    /// The gain in use (physical units) and the one waiting a tick (delay).
    gain: DMatrix<f64>,
    has_gain: bool,
    pending: DMatrix<f64>,
    has_pending: bool,
    /// x = 0, for the linearised model.
    zero_state: DVector<f64>,
    /// The command of the last tick, its feed-forward part, K x.
    input: DVector<f64>,
    feedforward_input: DVector<f64>,
    kx: DVector<f64>,
    ticks: u64,
    times: UpdateTimes,
    failures: u64,
    /// Wall time spent building the SDC model at the ticks, s.
    build_s: f64,
}

fn positive(name: &'static str, v: f64) -> Result<f64, SdreSetupError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SdreSetupError::Weight(name, v))
    }
}

impl SdreController {
    /// A controller for `model` (its order and input width fix the gain's size).
    pub fn new(model: SdcModel, settings: SdreSettings) -> Result<Self, SdreSetupError> {
        if settings.update_every == 0 {
            return Err(SdreSetupError::UpdateEvery);
        }
        if !model.options.integrals.is_consistent() {
            return Err(SdreSetupError::Integrals);
        }
        for (name, v) in [
            ("scaling_time_s", settings.scaling_time_s),
            ("controllability_tolerance", settings.controllability_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SdreSetupError::Setting(name, v));
            }
        }
        let w = &settings.weights;
        let sizes = [
            positive("position_m", w.position_m)?,
            positive("velocity_m_s", w.velocity_m_s)?,
            (positive("attitude_rad", w.attitude_rad)? / 4.0).tan(),
            positive("rate_rad_s", w.rate_rad_s)?,
        ];
        let tau = positive("integral_time_s", w.integral_time_s)?;
        let inputs = model.inputs();
        if w.input_sizes.len() != inputs {
            return Err(SdreSetupError::InputWidth { sizes: w.input_sizes.len(), inputs });
        }
        for (index, &value) in w.input_sizes.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SdreSetupError::InputSize { index, value });
            }
        }
        let n = model.order();
        let mut state_size = DVector::zeros(n);
        for (k, s) in sizes.iter().enumerate() {
            state_size.rows_mut(3 * k, 3).fill(*s);
        }
        for (row, source) in model.integral_rows().iter() {
            let s = state_size[source] * tau;
            state_size.rows_mut(row, 3).fill(s);
        }
        let inputs_on: Vec<bool> = w.input_sizes.iter().map(|s| *s > 0.0).collect();
        let scaling = Scaling::for_model(&model, settings.scaling_time_s, w.position_m, sizes[2]);
        let q = DMatrix::from_diagonal(&state_size.map(|s| 1.0 / (s * s)));
        // An input without authority gets weight 1 and a zero column of B.
        let r = DMatrix::from_diagonal(&w.input_sizes.map(|s| if s > 0.0 { 1.0 / (s * s) } else { 1.0 }));
        let (q_scaled, r_scaled) = scaling.scale_weights(&q, &r);
        let feedforward = Feedforward::new(&model.actuation, &w.input_sizes);
        Ok(Self {
            scaling,
            q_scaled,
            r_inverse_scaled: r_scaled.diagonal().map(|v| 1.0 / v),
            inputs_on,
            feedforward,
            system: model.zero_system(),
            linear: model.zero_system(),
            baseline: LinearBaseline::default(),
            scaled: model.zero_system(),
            g_scaled: DMatrix::zeros(n, n),
            margin: MarginWorkspace::new(inputs),
            warm: WarmCare::new(n),
            newton: NewtonOptions::default(),
            p_scaled: DMatrix::zeros(n, n),
            has_p: false,
            k_scaled: DMatrix::zeros(inputs, n),
            k_new: DMatrix::zeros(inputs, n),
            gain: DMatrix::zeros(inputs, n),
            has_gain: false,
            pending: DMatrix::zeros(inputs, n),
            has_pending: false,
            zero_state: DVector::zeros(n),
            input: DVector::zeros(inputs),
            feedforward_input: DVector::zeros(inputs),
            kx: DVector::zeros(inputs),
            ticks: 0,
            times: UpdateTimes::default(),
            failures: 0,
            build_s: 0.0,
            model,
            settings,
        })
    }

    /// Where this design's feed-forward wants the known acceleration.
    pub fn feedforward_point(&self) -> FeedforwardPoint {
        if self.settings.design == Design::Lqr {
            FeedforwardPoint::Reference
        } else {
            FeedforwardPoint::State
        }
    }

    /// The command for the state `x` (the model's order) at `time_s`; see
    /// [`Self::command_with`].
    pub fn command(&mut self, time_s: f64, chief: &ChiefMotion, target: &TargetState, x: &DVector<f64>) -> TickOutcome {
        self.command_with(time_s, chief, target, x, &Known::default())
    }

    /// One tick: the command u for the state `x`, with what the flight
    /// software knows that the SDC form leaves out ([`Known`]) added to the
    /// drift d, so the feed-forward compensates it. The command is then
    /// [`Self::input`].
    pub fn command_with(
        &mut self,
        time_s: f64,
        chief: &ChiefMotion,
        target: &TargetState,
        x: &DVector<f64>,
        known: &Known,
    ) -> TickOutcome {
        let known_acceleration = &known.acceleration_hill;
        let _ = time_s;
        let started = Instant::now();
        // The linear LQR never uses the SDC model at the state.
        if self.settings.design != Design::Lqr {
            self.model.build(chief, target, x, &mut self.system);
            for i in 0..3 {
                self.system.d[EV + i] += known_acceleration[i];
                self.system.d[DW + i] += known.angular_acceleration_body[i];
            }
            remove_absent_inputs(&mut self.system, &self.inputs_on);
        }
        self.build_s += started.elapsed().as_secs_f64();
        if self.has_pending {
            std::mem::swap(&mut self.gain, &mut self.pending);
            self.has_pending = false;
            self.has_gain = true;
        }
        let due = self.ticks.is_multiple_of(u64::from(self.settings.update_every));
        // The linear LQR designs once (until a design succeeds).
        let updated = due && !(self.settings.design == Design::Lqr && (self.has_gain || self.has_pending));
        self.ticks += 1;
        let mut failure = None;
        if updated {
            let started = Instant::now();
            if self.settings.design != Design::Sdre {
                self.build_linear(chief, target);
            }
            let result = self.update();
            self.times.record(started.elapsed().as_secs_f64() * 1e6);
            match result {
                Ok(()) => {
                    let slot = if self.settings.delay { &mut self.pending } else { &mut self.gain };
                    slot.copy_from(&self.k_new);
                    if self.settings.delay {
                        self.has_pending = true;
                    } else {
                        self.has_gain = true;
                    }
                }
                Err(reason) => {
                    self.failures += 1;
                    failure = Some(reason);
                }
            }
        }
        self.compute_feedforward(target, known_acceleration);
        self.input.copy_from(&self.feedforward_input);
        if self.has_gain {
            self.kx.gemv(1.0, &self.gain, x, 0.0);
            self.input -= &self.kx;
        }
        let non_finite_command = !self.input.iter().all(|v| v.is_finite());
        if non_finite_command {
            self.input.fill(0.0);
        }
        TickOutcome { updated, failure, non_finite_command }
    }

    /// The linearised model of this tick ([`super::lqr`]); for the linear
    /// LQR, kept as its constant model.
    fn build_linear(&mut self, chief: &ChiefMotion, target: &TargetState) {
        linearised(&self.model, chief, target, &self.zero_state, &mut self.linear);
        remove_absent_inputs(&mut self.linear, &self.inputs_on);
        if self.settings.design == Design::Lqr {
            self.baseline.keep(chief);
        }
    }

    /// `feedforward_input` for this tick: the nonlinear one from the system
    /// just built, or the linear LQR's from its constant model.
    fn compute_feedforward(&mut self, target: &TargetState, known_acceleration: &Vector3<f64>) {
        let (mass, j) = (self.model.mass, &self.model.body.inertia);
        let linear = (self.settings.design == Design::Lqr)
            .then(|| self.baseline.drift_wrench(&self.model.body, mass, target, known_acceleration))
            .flatten();
        let wrench = linear.unwrap_or_else(|| drift_wrench(&self.system, mass, j));
        self.feedforward.inputs_for(&wrench, &mut self.feedforward_input);
    }

    /// One gain update on the model already built: `k_new` or the reason.
    fn update(&mut self) -> Result<(), GainFailure> {
        let design = if self.settings.design == Design::Sdre { &self.system } else { &self.linear };
        self.scaling.scale_system(design, &mut self.scaled);
        let n = self.scaled.a.nrows();
        let margin = self.margin.margin(&self.scaled.b);
        // A NaN margin fails too.
        if margin.is_nan() || margin < self.settings.controllability_tolerance {
            return Err(GainFailure::NotControllable { margin, tolerance: self.settings.controllability_tolerance });
        }
        // G̃ = B̃ R̃⁻¹ B̃ᵀ (R̃ diagonal).
        let b = &self.scaled.b;
        let inputs = b.ncols();
        for j in 0..n {
            for i in 0..=j {
                let mut g = 0.0;
                for k in 0..inputs {
                    g += b[(i, k)] * self.r_inverse_scaled[k] * b[(j, k)];
                }
                self.g_scaled[(i, j)] = g;
                self.g_scaled[(j, i)] = g;
            }
        }
        let solved = if self.has_p {
            // P̃ is the warm start and receives the result (unchanged on error).
            self.warm.solve_in_place(&self.scaled.a, &self.g_scaled, &self.q_scaled, &mut self.p_scaled, &self.newton)
        } else {
            riccati::care::solve_care_g(&self.scaled.a, &self.g_scaled, &self.q_scaled).map(|solution| {
                self.p_scaled.copy_from(&solution.x);
                solution.diagnostics
            })
        };
        if let Err(e) = solved {
            // The warm state may hold a reference that no longer helps; the
            // next update warm-starts from the last good P̃ (left unchanged).
            self.warm.reset();
            // The PBH test (an eigen-decomposition) explains the first
            // failures; a run of failures is not slowed by it at every tick.
            let pbh = if self.failures < EXPLAINED_FAILURES {
                riccati::structure::stabilisability(
                    &self.scaled.a,
                    &self.scaled.b,
                    riccati::structure::DEFAULT_RANK_TOLERANCE,
                )
                .map(|r| {
                    format!("; PBH stabilisability margin {:.3e} at eigenvalue {:?}", r.margin, r.worst_eigenvalue)
                })
                .unwrap_or_default()
            } else {
                String::new()
            };
            return Err(GainFailure::Riccati { source: e, pbh });
        }
        // K̃ = R̃⁻¹ B̃ᵀ P̃, then K = U K̃ S⁻¹.
        self.k_scaled.gemm_tr(1.0, b, &self.p_scaled, 0.0);
        for (mut row, r_inv) in self.k_scaled.row_iter_mut().zip(self.r_inverse_scaled.iter()) {
            row *= *r_inv;
        }
        self.scaling.unscale_gain(&self.k_scaled, &mut self.k_new);
        if !self.k_new.iter().all(|v| v.is_finite()) {
            // This P̃ is no start for the next update.
            self.has_p = false;
            return Err(GainFailure::NonFiniteGain);
        }
        self.has_p = true;
        Ok(())
    }

    /// The gain in use, if any (inputs × states, physical units).
    pub fn gain(&self) -> Option<&DMatrix<f64>> {
        self.has_gain.then_some(&self.gain)
    }

    /// The latest gain designed: the one waiting a tick with `delay`, else
    /// the one in use.
    pub fn latest_gain(&self) -> Option<&DMatrix<f64>> {
        if self.has_pending {
            Some(&self.pending)
        } else {
            self.gain()
        }
    }

    /// The command of the last tick, u (N inputs).
    pub fn input(&self) -> &DVector<f64> {
        &self.input
    }

    /// Its feed-forward part u_ff.
    pub fn feedforward_input(&self) -> &DVector<f64> {
        &self.feedforward_input
    }

    /// The system the last gain was designed on: the SDC model at the state
    /// for the SDRE, the linearised model for the LQR designs (B with the
    /// columns of inputs without authority zeroed).
    pub fn design_system(&self) -> &SdcSystem {
        if self.settings.design == Design::Sdre {
            &self.system
        } else {
            &self.linear
        }
    }

    /// Wall time of the gain updates.
    pub fn update_times(&self) -> &UpdateTimes {
        &self.times
    }

    /// Wall time spent building the SDC model at the ticks (the gain
    /// updates' model included), s.
    pub fn build_time_s(&self) -> f64 {
        self.build_s
    }

    /// Gain updates that failed (the Riccati or controllability failures).
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// Its model's mass from now on, kg (the flight software's estimate as
    /// propellant is spent).
    pub fn set_mass(&mut self, mass_kg: f64) {
        self.model.mass = mass_kg;
    }

    pub fn model(&self) -> &SdcModel {
        &self.model
    }

    pub fn settings(&self) -> &SdreSettings {
        &self.settings
    }

    /// The state indices of the translation loop (e_p, e_v and their
    /// integrals) and of the attitude loop (σ, δω and theirs).
    pub fn loop_rows(&self) -> (Vec<usize>, Vec<usize>) {
        let mut translation: Vec<usize> = (0..6).collect();
        let mut attitude: Vec<usize> = (6..12).collect();
        for (row, source) in self.model.integral_rows().iter() {
            let list = if translation.contains(&source) { &mut translation } else { &mut attitude };
            list.extend(row..row + 3);
        }
        (translation, attitude)
    }
}

#[cfg(test)]
mod tests;
