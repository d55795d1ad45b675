//! Validation of the truth dynamics of a formation (DESIGN §4) against checks
//! that need no external oracle (DESIGN §8):
//!
//! 1. torque-free rigid body: inertial angular momentum and kinetic energy
//!    are invariants;
//! 2. MRP kinematics with the shadow-set switch reproduce the quaternion
//!    attitude of the same rigid body;
//! 3. the deputy integrated relative to the chief in ECI axes equals the
//!    difference of two independent absolute propagations (zonal gravity);
//! 4. the nonlinear Hill-frame equations of relative motion about an elliptic
//!    Keplerian chief (DESIGN §6.2) reproduce the truth;
//! 5. the Clohessy–Wiltshire solution differs from the truth by an error
//!    quadratic in the size of the formation (circular chief).
//!
//! Every assertion prints the error it achieved.

use ffsim::astro::constants::{GM_EARTH, R_EARTH};
use ffsim::astro::elements::ClassicalElements;
use ffsim::astro::hill::HillFrame;
use ffsim::astro::rotation::{Mrp, Quaternion};
use ffsim::dynamics::formation::{FormationDynamics, SpacecraftBody, SpacecraftTruth, STATE_SIZE};
use ffsim::dynamics::integrator::{DerivativeError, Integrator, Method, OdeSystem, Tolerances};
use ffsim::dynamics::rigid_body::{angular_acceleration, validate_inertia};
use ffsim::env::gravity::{zonal_acceleration, Gravity, EGM96_ZONALS};
use ffsim::env::ForceModel;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------

fn spacecraft(name: &str, inertia: Matrix3<f64>) -> SpacecraftBody {
    let inertia_inverse = validate_inertia(&inertia).expect("test inertia is physical");
    SpacecraftBody { name: name.into(), inertia_body: inertia, inertia_inverse }
}

fn pd87(relative: f64, absolute: f64, dimension: usize) -> Integrator {
    let tolerances = Tolerances { relative, absolute, initial_step: None, max_step: None };
    Integrator::new(Method::PrinceDormand87(tolerances), dimension).expect("valid settings")
}

/// A spacecraft with no rotation, for the translational tests.
fn translating(position: Vector3<f64>, velocity: Vector3<f64>) -> SpacecraftTruth {
    SpacecraftTruth {
        position,
        velocity,
        attitude: Quaternion::identity(),
        angular_velocity_body: Vector3::zeros(),
        mass_kg: 100.0,
        propellant_kg: 0.0,
    }
}

/// Any valid inertia: the translational tests carry no rotation.
fn translation_inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 15.0))
}

/// Two-body chief state (ECI, m, m/s) from classical elements (a, e, i, Ω, ω, ν).
fn chief_state(a: f64, e: f64, i: f64, raan: f64, argp: f64, nu: f64) -> (Vector3<f64>, Vector3<f64>) {
    ClassicalElements { p: a * (1.0 - e * e), e, i, raan, argp, nu }.to_cartesian(GM_EARTH).expect("valid elements")
}

fn period(a: f64) -> f64 {
    2.0 * PI * (a * a * a / GM_EARTH).sqrt()
}

/// Jerk of a point-mass (Keplerian) orbit, d/dt(−μ r/r³), m/s³.
fn keplerian_jerk(r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let rn = r.norm();
    -GM_EARTH * (v / rn.powi(3) - 3.0 * r.dot(v) * r / rn.powi(5))
}

/// The chief's Hill frame from the truth state of a point-mass formation.
fn truth_hill_frame(dynamics: &FormationDynamics, t: f64, y: &[f64]) -> HillFrame {
    let chief = SpacecraftTruth::read(y, 0);
    let a = dynamics.chief_acceleration(t, y).expect("finite acceleration");
    let jerk = keplerian_jerk(&chief.position, &chief.velocity);
    HillFrame::new(&chief.position, &chief.velocity, &a, &jerk).expect("non-rectilinear chief")
}

/// Chief + one deputy under point-mass gravity, the deputy placed at the Hill
/// state (ρ0, ρ̇0). Returns the dynamics and the flat initial state.
fn point_mass_formation(
    chief_r: Vector3<f64>,
    chief_v: Vector3<f64>,
    rho0: &Vector3<f64>,
    rho_dot0: &Vector3<f64>,
) -> (FormationDynamics, Vec<f64>) {
    let forces: Vec<Box<dyn ForceModel>> = vec![Box::new(Gravity::point_mass(GM_EARTH))];
    let dynamics = FormationDynamics::new(
        vec![spacecraft("chief", translation_inertia()), spacecraft("deputy", translation_inertia())],
        forces,
        Vec::new(),
        0.0,
    );
    let mut y = vec![0.0; 2 * STATE_SIZE];
    translating(chief_r, chief_v).write(&mut y, 0);
    let frame = truth_hill_frame(&dynamics, 0.0, &y);
    let (dr, dv) = frame.relative_from_hill(rho0, rho_dot0);
    translating(dr, dv).write(&mut y, 1);
    (dynamics, y)
}

/// Truth relative state in the Hill frame, (ρ, ρ̇).
fn truth_hill_state(dynamics: &FormationDynamics, t: f64, y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let deputy = SpacecraftTruth::read(y, 1);
    truth_hill_frame(dynamics, t, y).relative_to_hill(&deputy.position, &deputy.velocity)
}

// ---------------------------------------------------------------------------
// 1. Torque-free rigid body
// ---------------------------------------------------------------------------

/// Asymmetric inertia with products of inertia, kg·m² (diag(10, 20, 30) with
/// products would break the triangle inequality J1 + J2 ≥ J3, so J1 = 15).
fn tumbling_inertia() -> Matrix3<f64> {
    Matrix3::new(15.0, 1.2, -0.7, 1.2, 20.0, 1.5, -0.7, 1.5, 30.0)
}

/// Initial attitude `[BN]` and body rate (|ω| ≈ 0.71 rad/s: a rotation every ~9 s).
fn tumbling_initial_state() -> (Quaternion, Vector3<f64>) {
    (Quaternion::from_axis_angle(&Vector3::new(1.0, -2.0, 0.5), 2.6), Vector3::new(0.4, -0.3, 0.5))
}

/// 1000 s ≈ 110 rotations.
const TUMBLE_DURATION: f64 = 1000.0;

fn attitude_tolerances() -> (f64, f64) {
    (1e-14, 1e-15)
}

/// `(t, q_BN, ω_body)` of the torque-free tumbling body propagated through
/// `FormationDynamics` (one spacecraft in a point-mass orbit, no torques),
/// sampled every `sample` seconds.
fn quaternion_run(sample: f64) -> Vec<(f64, Quaternion, Vector3<f64>)> {
    let (q0, w0) = tumbling_initial_state();
    let (r, v) = chief_state(7.0e6, 0.0, 0.9, 0.0, 0.0, 0.0);
    let forces: Vec<Box<dyn ForceModel>> = vec![Box::new(Gravity::point_mass(GM_EARTH))];
    let mut dynamics = FormationDynamics::new(vec![spacecraft("tumbler", tumbling_inertia())], forces, Vec::new(), 0.0);
    let mut y = vec![0.0; STATE_SIZE];
    SpacecraftTruth {
        position: r,
        velocity: v,
        attitude: q0,
        angular_velocity_body: w0,
        mass_kg: 100.0,
        propellant_kg: 0.0,
    }
    .write(&mut y, 0);
    let (rtol, atol) = attitude_tolerances();
    let mut integrator = pd87(rtol, atol, STATE_SIZE);
    let steps = (TUMBLE_DURATION / sample).round() as usize;
    let mut out = vec![(0.0, q0, w0)];
    let mut t = 0.0;
    for k in 1..=steps {
        integrator.advance(&mut dynamics, &mut t, &mut y, k as f64 * sample).expect("integration succeeds");
        let s = SpacecraftTruth::read(&y, 0);
        out.push((t, s.attitude, s.angular_velocity_body));
    }
    out
}

/// Inertial angular momentum `H_N = [NB] J ω` (the attitude of a quaternion is
/// that of its unit-norm representative) and kinetic energy `½ ωᵀ J ω`.
fn momentum_and_energy(j: &Matrix3<f64>, q: &Quaternion, w: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let h_body = j * w;
    let h_inertial = q.normalized().to_dcm().transpose().apply(&h_body);
    (h_inertial, 0.5 * w.dot(&h_body))
}

#[test]
fn torque_free_body_conserves_inertial_momentum_and_energy() {
    let j = tumbling_inertia();
    let run = quaternion_run(5.0);
    let (h0, e0) = momentum_and_energy(&j, &run[0].1, &run[0].2);
    let (mut worst_h, mut worst_e, mut worst_norm) = (0.0f64, 0.0f64, 0.0f64);
    for (_, q, w) in &run {
        let (h, e) = momentum_and_energy(&j, q, w);
        worst_h = worst_h.max((h - h0).norm() / h0.norm());
        worst_e = worst_e.max((e - e0).abs() / e0);
        worst_norm = worst_norm.max((q.vector().norm() - 1.0).abs());
    }
    println!(
        "torque-free body: |ΔH_N|/|H_N| = {worst_h:.3e}, |ΔT|/T = {worst_e:.3e}, max ||q| − 1| = {worst_norm:.3e}"
    );
    assert!(worst_h <= 1e-12, "inertial angular momentum drifted by {worst_h:.3e} (relative)");
    assert!(worst_e <= 1e-12, "kinetic energy drifted by {worst_e:.3e} (relative)");
}

// ---------------------------------------------------------------------------
// 2. MRP kinematics with shadow switching vs quaternions
// ---------------------------------------------------------------------------

/// Euler's equation and MRP kinematics, state `[ω_body (3), σ_BN (3)]`, with
/// the shadow-set switch applied after every accepted step.
struct MrpRigidBody {
    inertia: Matrix3<f64>,
    inertia_inverse: Matrix3<f64>,
    switches: usize,
    /// Largest ‖[BN](σ) − [BN](σˢ)‖ at a switch (the attitude must not move).
    worst_switch_dcm_jump: f64,
}

impl OdeSystem for MrpRigidBody {
    fn dimension(&self) -> usize {
        6
    }

    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError> {
        let w = Vector3::new(y[0], y[1], y[2]);
        let sigma = Mrp::from_vector(Vector3::new(y[3], y[4], y[5]));
        let w_dot = angular_acceleration(&self.inertia, &self.inertia_inverse, &w, &Vector3::zeros());
        dydt[..3].copy_from_slice(w_dot.as_slice());
        dydt[3..].copy_from_slice(sigma.derivative(&w).as_slice());
        Ok(())
    }

    fn after_step(&mut self, _t: f64, y: &mut [f64]) -> bool {
        let sigma = Mrp::from_vector(Vector3::new(y[3], y[4], y[5]));
        if sigma.vector().norm_squared() <= 1.0 {
            return false;
        }
        let switched = sigma.shadow_switched();
        let jump = (switched.to_dcm().matrix() - sigma.to_dcm().matrix()).norm();
        self.worst_switch_dcm_jump = self.worst_switch_dcm_jump.max(jump);
        self.switches += 1;
        y[3..].copy_from_slice(switched.vector().as_slice());
        true
    }
}

#[test]
fn mrp_with_shadow_switching_matches_quaternion_kinematics() {
    const SAMPLE: f64 = 0.05;
    let (q0, w0) = tumbling_initial_state();
    let inertia = tumbling_inertia();
    let mut system = MrpRigidBody {
        inertia,
        inertia_inverse: validate_inertia(&inertia).unwrap(),
        switches: 0,
        worst_switch_dcm_jump: 0.0,
    };
    let sigma0 = Mrp::from_quaternion(&q0);
    let mut y = [w0.x, w0.y, w0.z, sigma0.vector().x, sigma0.vector().y, sigma0.vector().z];
    let (rtol, atol) = attitude_tolerances();
    let mut integrator = pd87(rtol, atol, 6);
    let reference = quaternion_run(SAMPLE);

    let mut t = 0.0;
    let mut worst_angle = 0.0f64;
    let mut worst_sigma_norm = sigma0.vector().norm();
    // Between consecutive samples the attitude turns by at most ∫|ω| dt, so
    // ‖C(t+Δt) − C(t)‖_F = 2√2 sin(Φ/2) ≤ √2 max|ω| Δt; |ω| is bounded by
    // √(2T/J_min) (ωᵀJω = 2T).
    let j_min = inertia.symmetric_eigenvalues().min();
    let energy = 0.5 * w0.dot(&(inertia * w0));
    let dcm_step_bound = 2f64.sqrt() * (2.0 * energy / j_min).sqrt() * SAMPLE;
    let mut worst_dcm_step = 0.0f64;
    let mut smallest_sigma_jump_at_switch = f64::INFINITY;
    let mut previous_sigma = *sigma0.vector();
    let mut previous_dcm = *sigma0.to_dcm().matrix();
    for (k, (t_ref, q_ref, _)) in reference.iter().enumerate().skip(1) {
        let switches_before = system.switches;
        integrator.advance(&mut system, &mut t, &mut y, k as f64 * SAMPLE).expect("integration succeeds");
        assert_eq!(t, *t_ref);
        let sigma = Mrp::from_vector(Vector3::new(y[3], y[4], y[5]));
        worst_sigma_norm = worst_sigma_norm.max(sigma.vector().norm());
        // Relative rotation [B_mrp B_quat] = [B_mrp N][N B_quat].
        let relative = sigma.to_quaternion().then_from(&q_ref.normalized().conjugate());
        worst_angle = worst_angle.max(relative.principal_angle());
        let dcm = *sigma.to_dcm().matrix();
        worst_dcm_step = worst_dcm_step.max((dcm - previous_dcm).norm());
        if system.switches > switches_before {
            smallest_sigma_jump_at_switch = smallest_sigma_jump_at_switch.min((sigma.vector() - previous_sigma).norm());
        }
        previous_sigma = *sigma.vector();
        previous_dcm = dcm;
    }
    println!(
        "MRP vs quaternion over {TUMBLE_DURATION} s: max principal angle {worst_angle:.3e} rad, max |σ| = {worst_sigma_norm:.17}, \
         {} switches, smallest σ jump at a switch {smallest_sigma_jump_at_switch:.3}, max DCM change per {SAMPLE} s sample \
         {worst_dcm_step:.4} (bound {dcm_step_bound:.4}), max DCM change at a switch {:.3e}",
        system.switches, system.worst_switch_dcm_jump
    );
    assert!(worst_angle <= 1e-10, "MRP and quaternion attitudes differ by {worst_angle:.3e} rad");
    assert!(worst_sigma_norm <= 1.0 + 1e-12, "|σ| reached {worst_sigma_norm:.17} at an output step");
    assert!(system.switches >= 1, "no shadow-set switch happened");
    assert!(
        smallest_sigma_jump_at_switch > 0.5,
        "σ should jump at a switch; the smallest jump over a sample was {smallest_sigma_jump_at_switch:.3e}"
    );
    assert!(
        worst_dcm_step <= dcm_step_bound,
        "the attitude jumped by {worst_dcm_step:.4} between samples (bound {dcm_step_bound:.4})"
    );
    assert!(
        system.worst_switch_dcm_jump <= 1e-14,
        "the shadow switch moved the DCM by {:.3e}",
        system.worst_switch_dcm_jump
    );
}

// ---------------------------------------------------------------------------
// 3. Relative-in-ECI deputy vs difference of two absolute propagations
// ---------------------------------------------------------------------------
//
// Why the reference is built this way. Two plain absolute propagations (one
// single-spacecraft `FormationDynamics` each) differ from the relative run by
// 1e-6..8e-6 m after one day for every setting tried (rtol 1e-12..1e-15, or
// fixed 30 s / 60 s steps), while the relative run agrees with itself to 5e-9 m
// between rtol 1e-14 and 1e-15. The floor is the reference's: every step
// rounds |r| ≈ 7e6 m to ±4.7e-10 m and |v| ≈ 7.5e3 m/s to ±4.5e-13 m/s, the
// along-track drift amplifies each rounding by ~3t (velocity) or ~6nt
// (position), so the error grows with the step count (3.1e-6 m with 1440
// identical 60 s steps, 7.6e-6 m with 2880 identical 30 s steps); and with
// adaptive steps the two runs' step sequences differ, so their truncation
// errors (1e-6..5e-6 m per run at rtol 1e-14) do not cancel either. The
// reference below removes both:
// - Encke form about an analytic orbit: r = r_ref(t) + δ, with r_ref a circular
//   two-body orbit evaluated in closed form and δ (≤ 7.2e5 m here) the only
//   integrated quantity, so each step rounds numbers ~10x smaller;
// - chief and deputy in one system: their equations stay uncoupled (each is an
//   absolute propagation that never sees the other), but they share one step
//   sequence, so truncation errors, nearly equal for neighbouring orbits,
//   cancel in the difference.
// Its own floor is ~3e-8..1.5e-7 m (rtol 1e-13..1e-15, atol 1e-9..1e-12).

/// Circular two-body orbit `r_ref(t) = a (cos nt p̂ + sin nt q̂)`, `n² a³ = μ`: an
/// exact solution of `r̈ = −μ r/r³`, evaluated in closed form (no accumulated round-off).
#[derive(Debug, Clone, Copy)]
struct CircularReference {
    radius: f64,
    rate: f64,
    p_hat: Vector3<f64>,
    q_hat: Vector3<f64>,
}

impl CircularReference {
    /// In the orbit plane of (r, v), starting along r.
    fn new(r: &Vector3<f64>, v: &Vector3<f64>, radius: f64) -> Self {
        let p_hat = r.normalize();
        let q_hat = r.cross(v).normalize().cross(&p_hat);
        Self { radius, rate: (GM_EARTH / radius.powi(3)).sqrt(), p_hat, q_hat }
    }

    fn position(&self, t: f64) -> Vector3<f64> {
        let (s, c) = (self.rate * t).sin_cos();
        self.radius * (c * self.p_hat + s * self.q_hat)
    }

    fn velocity(&self, t: f64) -> Vector3<f64> {
        let (s, c) = (self.rate * t).sin_cos();
        self.radius * self.rate * (c * self.q_hat - s * self.p_hat)
    }
}

/// `a(r_ref + δ) − a(r_ref)` for `a(r) = −μ r/r³`, by Battin's f(q) (Battin,
/// *An Introduction to the Mathematics and Methods of Astrodynamics*, ch. 8,
/// Encke's method), written independently of the library's form:
/// `q = δ·(δ + 2 r_ref)/r_ref²`, `s = (1 + q)^{3/2} = (r/r_ref)³`,
/// `f = 1 − 1/s = q (3 + 3q + q²) / ((1 + s) s)`, result `−μ/r_ref³ (δ/s − f r_ref)`.
fn encke_central_difference(r_ref: &Vector3<f64>, delta: &Vector3<f64>) -> Vector3<f64> {
    let r_ref2 = r_ref.norm_squared();
    let q = delta.dot(&(delta + 2.0 * r_ref)) / r_ref2;
    let s = (1.0 + q).powf(1.5);
    let f = q * (3.0 + 3.0 * q + q * q) / ((1.0 + s) * s);
    -(GM_EARTH / (r_ref2 * r_ref2.sqrt())) * (delta / s - f * r_ref)
}

/// Absolute motion of several uncoupled spacecraft under J2..J6, each in Encke
/// form about the same reference orbit: state `[δ_k (3), δ̇_k (3)]` per spacecraft,
/// `δ̈ = [a_c(r_ref + δ) − a_c(r_ref)] + a_zonal(r_ref + δ)`.
struct EnckeAbsolute {
    reference: CircularReference,
    spacecraft: usize,
}

impl EnckeAbsolute {
    fn position(&self, t: f64, y: &[f64], k: usize) -> Vector3<f64> {
        self.reference.position(t) + Vector3::new(y[6 * k], y[6 * k + 1], y[6 * k + 2])
    }
}

impl OdeSystem for EnckeAbsolute {
    fn dimension(&self) -> usize {
        6 * self.spacecraft
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError> {
        let r_ref = self.reference.position(t);
        for k in 0..self.spacecraft {
            let (s, d) = (&y[6 * k..6 * k + 6], &mut dydt[6 * k..6 * k + 6]);
            let delta = Vector3::new(s[0], s[1], s[2]);
            let a = encke_central_difference(&r_ref, &delta)
                + zonal_acceleration(GM_EARTH, R_EARTH, &EGM96_ZONALS, &(r_ref + delta));
            d[..3].copy_from_slice(&s[3..]);
            d[3..].copy_from_slice(a.as_slice());
        }
        Ok(())
    }
}

#[test]
fn relative_deputy_matches_difference_of_absolute_propagations() {
    const DAY: f64 = 86_400.0;
    const SAMPLE: f64 = 900.0;
    let gravity = || -> Vec<Box<dyn ForceModel>> { vec![Box::new(Gravity::egm96_zonal(6).expect("J2..J6"))] };
    let a = 7.0e6;
    let (rc, vc) = chief_state(a, 0.001, 51.6f64.to_radians(), 0.5, 1.0, 0.3);
    // Deputy ~700 m away: in-plane ellipse plus cross-track motion.
    let n = (GM_EARTH / (a * a * a)).sqrt();
    let chief_alone =
        || FormationDynamics::new(vec![spacecraft("chief", translation_inertia())], gravity(), Vec::new(), 0.0);
    let mut y_probe = vec![0.0; STATE_SIZE];
    translating(rc, vc).write(&mut y_probe, 0);
    let frame =
        HillFrame::new(&rc, &vc, &chief_alone().chief_acceleration(0.0, &y_probe).unwrap(), &keplerian_jerk(&rc, &vc))
            .unwrap();
    let (dr_hill, dv_hill) =
        frame.relative_from_hill(&Vector3::new(150.0, -600.0, 300.0), &Vector3::new(0.05, -2.0 * n * 150.0, -0.1));
    // The deputy's absolute state is the reference; the relative one is its
    // exact difference with the chief (no rounding between the two set-ups).
    let (rd, vd) = (rc + dr_hill, vc + dv_hill);
    let (dr0, dv0) = (rd - rc, vd - vc);

    // Under test: the deputy relative to the chief in ECI axes.
    let mut relative = FormationDynamics::new(
        vec![spacecraft("chief", translation_inertia()), spacecraft("deputy", translation_inertia())],
        gravity(),
        Vec::new(),
        0.0,
    );
    let mut y_rel = vec![0.0; 2 * STATE_SIZE];
    translating(rc, vc).write(&mut y_rel, 0);
    translating(dr0, dv0).write(&mut y_rel, 1);
    let mut int_rel = pd87(1e-14, 1e-12, 2 * STATE_SIZE);

    // Reference: both absolute, Encke form (see the section comment).
    let reference = CircularReference::new(&rc, &vc, a);
    let mut absolute = EnckeAbsolute { reference, spacecraft: 2 };
    let mut y_abs = [0.0; 12];
    for (k, (r, v)) in [(rc, vc), (rd, vd)].iter().enumerate() {
        let (delta, delta_dot) = (r - reference.position(0.0), v - reference.velocity(0.0));
        y_abs[6 * k..6 * k + 3].copy_from_slice(delta.as_slice());
        y_abs[6 * k + 3..6 * k + 6].copy_from_slice(delta_dot.as_slice());
    }
    let mut int_abs = pd87(1e-14, 1e-9, 12);

    // Diagnostic only (see the section comment): two plain absolute runs.
    let (mut plain_chief, mut plain_deputy) = (chief_alone(), chief_alone());
    let (mut y_plain_chief, mut y_plain_deputy) = (vec![0.0; STATE_SIZE], vec![0.0; STATE_SIZE]);
    translating(rc, vc).write(&mut y_plain_chief, 0);
    translating(rd, vd).write(&mut y_plain_deputy, 0);
    let (mut int_plain_chief, mut int_plain_deputy) = (pd87(1e-14, 1e-12, STATE_SIZE), pd87(1e-14, 1e-12, STATE_SIZE));

    let (mut t_rel, mut t_abs, mut t_plain_chief, mut t_plain_deputy) = (0.0, 0.0, 0.0, 0.0);
    let (mut worst, mut worst_chief, mut worst_plain, mut largest_deviation) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let samples = (DAY / SAMPLE).round() as usize;
    for k in 1..=samples {
        let t_end = k as f64 * SAMPLE;
        int_rel.advance(&mut relative, &mut t_rel, &mut y_rel, t_end).unwrap();
        int_abs.advance(&mut absolute, &mut t_abs, &mut y_abs, t_end).unwrap();
        int_plain_chief.advance(&mut plain_chief, &mut t_plain_chief, &mut y_plain_chief, t_end).unwrap();
        int_plain_deputy.advance(&mut plain_deputy, &mut t_plain_deputy, &mut y_plain_deputy, t_end).unwrap();
        let (chief, deputy) = (SpacecraftTruth::read(&y_rel, 0), SpacecraftTruth::read(&y_rel, 1));
        // δ_d − δ_c = r_d − r_c exactly (the reference orbit cancels).
        let abs_difference = Vector3::new(y_abs[6] - y_abs[0], y_abs[7] - y_abs[1], y_abs[8] - y_abs[2]);
        worst = worst.max((deputy.position - abs_difference).norm());
        worst_chief = worst_chief.max((chief.position - absolute.position(t_abs, &y_abs, 0)).norm());
        largest_deviation = largest_deviation.max(Vector3::new(y_abs[0], y_abs[1], y_abs[2]).norm());
        let plain_difference =
            SpacecraftTruth::read(&y_plain_deputy, 0).position - SpacecraftTruth::read(&y_plain_chief, 0).position;
        worst_plain = worst_plain.max((deputy.position - plain_difference).norm());
    }
    let final_separation = SpacecraftTruth::read(&y_rel, 1).position.norm();
    println!(
        "relative vs difference of absolute propagations over one day (J2..J6, separation {:.0}..{final_separation:.0} m): \
         max |Δδr| = {worst:.3e} m ({} + {} steps; Encke deviations up to {largest_deviation:.2e} m; chiefs differ by \
         {worst_chief:.3e} m); diagnostic, two plain absolute runs: {worst_plain:.3e} m ({} + {} steps)",
        dr0.norm(),
        int_rel.statistics().accepted_steps,
        int_abs.statistics().accepted_steps,
        int_plain_chief.statistics().accepted_steps,
        int_plain_deputy.statistics().accepted_steps,
    );
    assert!(worst <= 1e-6, "relative and absolute-difference positions differ by {worst:.3e} m");
}

// ---------------------------------------------------------------------------
// 4. Nonlinear Hill-frame equations (DESIGN §6.2), elliptic Keplerian chief
// ---------------------------------------------------------------------------

/// DESIGN §6.2, orbit part without control, with the chief's radius and
/// argument of latitude integrated alongside: state
/// `[r_c, ṙ_c, θ, x, y, z, ẋ, ẏ, ż]`, `h = r_c² θ̇` constant.
struct HillNonlinear {
    mu: f64,
    h: f64,
}

impl OdeSystem for HillNonlinear {
    fn dimension(&self) -> usize {
        9
    }

    fn derivative(&mut self, _t: f64, s: &[f64], d: &mut [f64]) -> Result<(), DerivativeError> {
        let (mu, h) = (self.mu, self.h);
        let (rc, rc_dot) = (s[0], s[1]);
        let (x, y, z) = (s[3], s[4], s[5]);
        let (x_dot, y_dot, z_dot) = (s[6], s[7], s[8]);
        let theta_dot = h / (rc * rc);
        let theta_ddot = -2.0 * rc_dot * theta_dot / rc;
        let rd = ((rc + x).powi(2) + y * y + z * z).sqrt();
        let rd3 = rd * rd * rd;
        d[0] = rc_dot;
        d[1] = rc * theta_dot * theta_dot - mu / (rc * rc);
        d[2] = theta_dot;
        d[3] = x_dot;
        d[4] = y_dot;
        d[5] = z_dot;
        d[6] =
            2.0 * theta_dot * y_dot + theta_ddot * y + theta_dot * theta_dot * x + mu / (rc * rc) - mu * (rc + x) / rd3;
        d[7] = -2.0 * theta_dot * x_dot - theta_ddot * x + theta_dot * theta_dot * y - mu * y / rd3;
        d[8] = -mu * z / rd3;
        Ok(())
    }
}

#[test]
fn nonlinear_hill_equations_match_truth_for_elliptic_chief() {
    const SAMPLE: f64 = 60.0;
    let a = 8.0e6;
    let e = 0.1;
    let (rc, vc) = chief_state(a, e, 0.7, 1.1, 0.4, 0.2);
    let rho0 = Vector3::new(400.0, -900.0, 250.0);
    let rho_dot0 = Vector3::new(0.1, -0.6, 0.2);
    let (mut truth, mut y) = point_mass_formation(rc, vc, &rho0, &rho_dot0);
    let (rho_truth0, rho_dot_truth0) = truth_hill_state(&truth, 0.0, &y);

    let mut hill = HillNonlinear { mu: GM_EARTH, h: rc.cross(&vc).norm() };
    let mut s = [
        rc.norm(),
        rc.dot(&vc) / rc.norm(),
        0.0,
        rho_truth0.x,
        rho_truth0.y,
        rho_truth0.z,
        rho_dot_truth0.x,
        rho_dot_truth0.y,
        rho_dot_truth0.z,
    ];
    let (rtol, atol) = (1e-14, 1e-12);
    let mut int_truth = pd87(rtol, atol, 2 * STATE_SIZE);
    let mut int_hill = pd87(rtol, atol, 9);
    let duration = period(a);
    let samples = (duration / SAMPLE).ceil() as usize;
    let (mut t_truth, mut t_hill) = (0.0, 0.0);
    let (mut worst_position, mut worst_velocity, mut worst_radius) = (0.0f64, 0.0f64, 0.0f64);
    let mut largest_separation = 0.0f64;
    for k in 1..=samples {
        let t_end = (k as f64 * SAMPLE).min(duration);
        int_truth.advance(&mut truth, &mut t_truth, &mut y, t_end).unwrap();
        int_hill.advance(&mut hill, &mut t_hill, &mut s, t_end).unwrap();
        let (rho, rho_dot) = truth_hill_state(&truth, t_truth, &y);
        worst_position = worst_position.max((Vector3::new(s[3], s[4], s[5]) - rho).norm());
        worst_velocity = worst_velocity.max((Vector3::new(s[6], s[7], s[8]) - rho_dot).norm());
        worst_radius = worst_radius.max((s[0] - SpacecraftTruth::read(&y, 0).position.norm()).abs());
        largest_separation = largest_separation.max(rho.norm());
    }
    println!(
        "nonlinear Hill equations (e = {e}) vs truth over one orbit ({duration:.0} s, separation up to {largest_separation:.0} m): \
         max |Δρ| = {worst_position:.3e} m, max |Δρ̇| = {worst_velocity:.3e} m/s, chief radius {worst_radius:.3e} m"
    );
    assert!(worst_position <= 1e-6, "Hill-frame equations and truth differ by {worst_position:.3e} m");
}

// ---------------------------------------------------------------------------
// 5. Clohessy–Wiltshire: error quadratic in the formation size
// ---------------------------------------------------------------------------

/// Clohessy & Wiltshire (1960), *J. Aerospace Sci.* 27(9); closed form as in
/// Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., §6.8,
/// and Schaub & Junkins, *Analytical Mechanics of Space Systems*, ch. 14:
/// x radial, y along-track, z orbit normal, n the chief's mean motion.
fn clohessy_wiltshire(n: f64, rho0: &Vector3<f64>, rho_dot0: &Vector3<f64>, t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (x0, y0, z0) = (rho0.x, rho0.y, rho0.z);
    let (vx0, vy0, vz0) = (rho_dot0.x, rho_dot0.y, rho_dot0.z);
    let (s, c) = (n * t).sin_cos();
    let nt = n * t;
    let position = Vector3::new(
        4.0 * x0 - 3.0 * x0 * c + vx0 / n * s + 2.0 * vy0 / n * (1.0 - c),
        y0 + 6.0 * x0 * (s - nt) - 2.0 * vx0 / n * (1.0 - c) + vy0 / n * (4.0 * s - 3.0 * nt),
        z0 * c + vz0 / n * s,
    );
    let velocity = Vector3::new(
        3.0 * n * x0 * s + vx0 * c + 2.0 * vy0 * s,
        6.0 * n * x0 * (c - 1.0) - 2.0 * vx0 * s + vy0 * (4.0 * c - 3.0),
        -z0 * n * s + vz0 * c,
    );
    (position, velocity)
}

#[test]
fn clohessy_wiltshire_error_is_quadratic_in_formation_size() {
    const SAMPLE: f64 = 60.0;
    let a = 7.0e6;
    let n = (GM_EARTH / (a * a * a)).sqrt();
    // e = 0 exactly: a circular chief, so CW's only error is the nonlinearity.
    let (rc, vc) = chief_state(a, 0.0, 0.9, 0.3, 0.0, 0.5);
    // Bounded CW motion (ẏ0 = −2n x0), |ρ0| ≈ 6 km at s = 1.
    let rho0 = Vector3::new(2000.0, 5000.0, 3000.0);
    let rho_dot0 = Vector3::new(1000.0 * n, -2.0 * n * 2000.0, 1500.0 * n);
    let duration = period(a);
    let samples = (duration / SAMPLE).ceil() as usize;
    let scales = [1.0, 0.5, 0.25, 0.125];
    let mut errors = Vec::new();
    for &scale in &scales {
        let (r0, v0) = (rho0 * scale, rho_dot0 * scale);
        let (mut truth, mut y) = point_mass_formation(rc, vc, &r0, &v0);
        let mut integrator = pd87(1e-14, 1e-12, 2 * STATE_SIZE);
        let mut t = 0.0;
        let mut worst = 0.0f64;
        for k in 1..=samples {
            integrator.advance(&mut truth, &mut t, &mut y, (k as f64 * SAMPLE).min(duration)).unwrap();
            let (rho, _) = truth_hill_state(&truth, t, &y);
            let (rho_cw, _) = clohessy_wiltshire(n, &r0, &v0, t);
            worst = worst.max((rho - rho_cw).norm());
        }
        errors.push(worst);
    }
    // Least-squares slope of log(error) against log(scale).
    let xs: Vec<f64> = scales.iter().map(|s| s.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / 4.0, ys.iter().sum::<f64>() / 4.0);
    let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
        / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    let ratios: Vec<String> = errors.iter().map(|e| format!("{:.4}", e / errors[0])).collect();
    println!(
        "CW vs truth over one circular orbit: max |Δρ| for s = {scales:?}: {:?} m; error(s)/error(1) = {ratios:?} \
         (s² = [1, 0.25, 0.0625, 0.015625]); fitted exponent {slope:.4}",
        errors.iter().map(|e| format!("{e:.4e}")).collect::<Vec<_>>()
    );
    assert!((1.8..=2.2).contains(&slope), "CW error scales with exponent {slope:.4}, errors {errors:?} m");
}
