//! The linear LQR baselines' model (DESIGN §6.3, issue #10): the SDC model
//! linearised at the reference — about the chief's orbit (ρ = 0:
//! Tschauner–Hempel, Clohessy–Wiltshire for a circular chief) and at zero
//! attitude and rate error about the target frame (σ = 0, δω = 0, so
//! [HB] = [HT] and w = ω_T) — and the textbook LQR's feed-forward from that
//! model held constant from its design tick:
//!
//! ```text
//! d_ev = A21₀ ρ_T + A22₀ ρ̇_T − ρ̈_T + a_known(ρ_T, ρ̇_T)
//! d_δω = −J⁻¹(ω_T × Jω_T) − ω̇_T
//! w    = [−m [TH] d_ev; −J d_δω]
//! ```
//!
//! (A21₀, A22₀ the orbital block at the design tick; the body assumed on its
//! target frame). `lqr_scheduled` rebuilds the linearised model at every
//! update and keeps the SDRE's nonlinear feed-forward.

use super::feedforward::wrench_for;
use crate::gnc::model::sdc::attitude::BodyModel;
use crate::gnc::model::sdc::orbit::{self, OrbitCoefficients};
use crate::gnc::model::sdc::{ChiefMotion, SdcModel, SdcSystem};
use crate::gnc::model::target::TargetState;
use nalgebra::{DVector, Vector3, Vector6};

/// `out` = the model linearised at the chief and at zero attitude and rate
/// error, with this tick's chief motion and target rates (`zero` is x = 0
/// of the model's order).
pub(super) fn linearised(
    model: &SdcModel,
    chief: &ChiefMotion,
    target: &TargetState,
    zero: &DVector<f64>,
    out: &mut SdcSystem,
) {
    let origin = TargetState {
        position: Vector3::zeros(),
        velocity: Vector3::zeros(),
        acceleration: Vector3::zeros(),
        ..*target
    };
    model.build(chief, &origin, zero, out);
}

/// The textbook LQR's constant model (none before its design).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct LinearBaseline {
    orbit: Option<OrbitCoefficients>,
}

impl LinearBaseline {
    /// Keep the orbital block linearised about `chief` (Tschauner–Hempel).
    pub(super) fn keep(&mut self, chief: &ChiefMotion) {
        self.orbit = Some(orbit::tschauner_hempel(chief));
    }

    /// The body wrench of its feed-forward for this tick's target (module
    /// documentation), with `known` the known acceleration on the reference;
    /// `None` before the design.
    pub(super) fn drift_wrench(
        &self,
        body: &BodyModel,
        mass: f64,
        target: &TargetState,
        known: &Vector3<f64>,
    ) -> Option<Vector6<f64>> {
        let orbit = self.orbit?;
        let d_ev = orbit.a21 * target.position + orbit.a22 * target.velocity - target.acceleration + known;
        let (j, w) = (&body.inertia, target.rates.omega);
        let d_dw = -(body.inertia_inverse * w.cross(&(j * w))) - target.rates.omega_dot;
        Some(wrench_for(&(target.hill_from_target.transpose() * d_ev), &d_dw, mass, j))
    }
}
