//! The coupled orbit + attitude SDC model of one deputy (DESIGN §6.2):
//! `ẋ = A(x) x + d(x, t) + B(x) u`.
//!
//! State (order 12 + 3 per integral state):
//! `x = [e_p; e_v; σ; δω; ∫e_p?; ∫σ?; ∫∫e_p?; ∫∫σ?]` with e_p = ρ − ρ_T,
//! e_v = ρ̇ − ρ̇_T (Hill axes, m and m/s), σ the MRP of the body B relative
//! to the target frame T, δω = ω_B − [BT]ω_T (body axes, rad/s); the integral
//! states present in that order ([`IntegralStates`]).
//!
//! Input: N inputs u acting on the body through the actuation model
//! ([`ActuationModel`]): force F = D u and torque τ = G u in body axes. The
//! force acts on the orbit through the attitude:
//! `B_ev = [HT][TB](σ) D / m` — the orbital authority turns with the body
//! (the coupled OACS) — and `B_δω = J⁻¹ G`. The ideal wrench is D = [I 0],
//! G = [0 I].
//!
//! Tracking (DESIGN §6.2): the orbital coefficients are taken at the full
//! relative position ρ = ρ_T + e_p, so
//! `ė_v = A21(ρ) e_p + A22 e_v + [A21(ρ) ρ_T + A22 ρ̇_T − ρ̈_T] + B F`,
//! the bracket being the orbital part of d (zero for a natural target at
//! x = 0 only if ρ_T follows the full nonlinear motion).

use super::attitude::{self, BodyModel};
use super::orbit::{self, ChiefMotion};
use crate::gnc::model::actuation::ActuationModel;
use crate::gnc::model::target::TargetState;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Which integral states the model carries (each adds three states).
///
/// Integrals of the position and attitude errors, and of those integrals
/// (orders 12, 15, 18, 21, 24). Integrals of the velocity or rate errors are
/// not offered: ∫e_v = e_p + const, so the mode ∫e_v − e_p could not be
/// controlled (an eigenvalue at 0 that no gain moves), and ∫δω ≈ 4σ near
/// σ = 0 likewise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegralStates {
    /// ∫e_p (m·s).
    pub position: bool,
    /// ∫σ (s).
    pub attitude: bool,
    /// ∫∫e_p (m·s²); needs `position`.
    pub position_twice: bool,
    /// ∫∫σ (s²); needs `attitude`.
    pub attitude_twice: bool,
}

impl IntegralStates {
    /// The state order: 12 + 3 per integral state.
    pub fn order(&self) -> usize {
        12 + 3 * [self.position, self.attitude, self.position_twice, self.attitude_twice].iter().filter(|&&f| f).count()
    }

    /// Whether every double integral has its single one.
    pub fn is_consistent(&self) -> bool {
        (self.position || !self.position_twice) && (self.attitude || !self.attitude_twice)
    }

    /// (row of each integral state in x, row of the state it integrates), in
    /// the order of x: ∫e_p, ∫σ, ∫∫e_p, ∫∫σ.
    pub fn rows(&self) -> IntegralRows {
        let mut rows = IntegralRows { rows: [(0, 0); 4], len: 0 };
        let mut push = |row: usize, source: usize| {
            rows.rows[rows.len] = (row, source);
            rows.len += 1;
        };
        let mut next = 12;
        let mut position_row = None;
        let mut attitude_row = None;
        if self.position {
            push(next, EP);
            position_row = Some(next);
            next += 3;
        }
        if self.attitude {
            push(next, SIGMA);
            attitude_row = Some(next);
            next += 3;
        }
        if let (true, Some(source)) = (self.position_twice, position_row) {
            push(next, source);
            next += 3;
        }
        if let (true, Some(source)) = (self.attitude_twice, attitude_row) {
            push(next, source);
        }
        rows
    }
}

/// The integral states' (row in x, row of the state each integrates), at most
/// four, without allocation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IntegralRows {
    rows: [(usize, usize); 4],
    len: usize,
}

impl IntegralRows {
    /// The pairs in the order of x.
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.rows[..self.len].iter().copied()
    }

    /// As a list (for tests and reports).
    pub fn to_vec(&self) -> Vec<(usize, usize)> {
        self.iter().collect()
    }
}

/// The weights of the SDC forms and the integral states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdcOptions {
    /// Weight α of the Design orbital form against the Symmetric one
    /// ([`orbit::OrbitForm`]), in [0, 1].
    pub orbit_alpha: f64,
    /// Weight β of the Design gyroscopic form against the Momentum one
    /// ([`attitude::GyroscopicForm`]), in [0, 1].
    pub attitude_beta: f64,
    pub integrals: IntegralStates,
}

impl Default for SdcOptions {
    fn default() -> Self {
        Self { orbit_alpha: 1.0, attitude_beta: 1.0, integrals: IntegralStates::default() }
    }
}

/// `A`, `B` and `d` of one instant, preallocated for the model's order n
/// and input width N.
#[derive(Debug, Clone, PartialEq)]
pub struct SdcSystem {
    /// n × n.
    pub a: DMatrix<f64>,
    /// n × N.
    pub b: DMatrix<f64>,
    /// n.
    pub d: DVector<f64>,
    /// `[HB] = [HT][TB](σ)` at the state the system was built at.
    pub hill_from_body: Matrix3<f64>,
}

impl SdcSystem {
    /// Zeros of order n with N inputs.
    pub fn zeros(n: usize, inputs: usize) -> Self {
        Self {
            a: DMatrix::zeros(n, n),
            b: DMatrix::zeros(n, inputs),
            d: DVector::zeros(n),
            hill_from_body: Matrix3::identity(),
        }
    }
}

/// The deputy's model: mass, body, SDC options, how the inputs act.
#[derive(Debug, Clone, PartialEq)]
pub struct SdcModel {
    /// Mass, kg.
    pub mass: f64,
    pub body: BodyModel,
    pub options: SdcOptions,
    pub actuation: ActuationModel,
}

/// Offsets of the blocks of x.
pub(crate) const EP: usize = 0;
pub(crate) const EV: usize = 3;
pub(crate) const SIGMA: usize = 6;
pub(crate) const DW: usize = 9;

fn block(x: &DVector<f64>, at: usize) -> Vector3<f64> {
    Vector3::new(x[at], x[at + 1], x[at + 2])
}

fn set_block(m: &mut DMatrix<f64>, row: usize, col: usize, value: &Matrix3<f64>) {
    for j in 0..3 {
        for i in 0..3 {
            m[(row + i, col + j)] = value[(i, j)];
        }
    }
}

impl SdcModel {
    /// The state order.
    pub fn order(&self) -> usize {
        self.options.integrals.order()
    }

    /// N, the number of inputs.
    pub fn inputs(&self) -> usize {
        self.actuation.inputs()
    }

    /// The rows of the integral states: (their offset in x, the offset of
    /// the state each integrates); see [`IntegralStates::rows`].
    pub fn integral_rows(&self) -> IntegralRows {
        self.options.integrals.rows()
    }

    /// A system of this model's order and width, zeros.
    pub fn zero_system(&self) -> SdcSystem {
        SdcSystem::zeros(self.order(), self.inputs())
    }

    /// Fill `out` (of the model's order) with A(x), B(x), d(x, t).
    pub fn build(&self, chief: &ChiefMotion, target: &TargetState, x: &DVector<f64>, out: &mut SdcSystem) {
        let n = self.order();
        debug_assert!(x.len() == n && out.a.nrows() == n && out.b.nrows() == n && out.d.len() == n);
        debug_assert!(out.b.ncols() == self.inputs());
        out.a.fill(0.0);
        out.b.fill(0.0);
        out.d.fill(0.0);
        let (e_p, sigma, dw) = (block(x, EP), block(x, SIGMA), block(x, DW));
        // Orbit.
        let rho = target.position + e_p;
        let k = orbit::coefficients(chief, &rho, self.options.orbit_alpha);
        set_block(&mut out.a, EP, EV, &Matrix3::identity());
        set_block(&mut out.a, EV, EP, &k.a21);
        set_block(&mut out.a, EV, EV, &k.a22);
        let d_orbit = k.a21 * target.position + k.a22 * target.velocity - target.acceleration;
        // Attitude.
        let att = attitude::coefficients(&self.body, &target.rates, &sigma, &dw, self.options.attitude_beta);
        set_block(&mut out.a, SIGMA, DW, &att.a_sigma_omega);
        set_block(&mut out.a, DW, DW, &att.a_omega_omega);
        for i in 0..3 {
            out.d[EV + i] = d_orbit[i];
            out.d[DW + i] = att.drift[i];
        }
        // Integral states.
        for (row, source) in self.integral_rows().iter() {
            set_block(&mut out.a, row, source, &Matrix3::identity());
        }
        // Input: F = D u through [HB] = [HT][TB] / m, τ = G u through J⁻¹.
        let hill_from_body = target.hill_from_target * att.body_from_target.transpose();
        let force_to_ev = hill_from_body / self.mass;
        let (d, g) = (self.actuation.force(), self.actuation.torque());
        for j in 0..self.inputs() {
            let ev = force_to_ev * d.column(j);
            let dw = self.body.inertia_inverse * g.column(j);
            for i in 0..3 {
                out.b[(EV + i, j)] = ev[i];
                out.b[(DW + i, j)] = dw[i];
            }
        }
        out.hill_from_body = hill_from_body;
    }

    /// ẋ for the input u (N entries), from the nonlinear equations directly
    /// (no factorisation): the reference for the SDC form and the filter's
    /// model.
    pub fn derivative(&self, chief: &ChiefMotion, target: &TargetState, x: &DVector<f64>, u: &[f64]) -> DVector<f64> {
        let (e_p, e_v, sigma, dw) = (block(x, EP), block(x, EV), block(x, SIGMA), block(x, DW));
        let (force, torque) = self.actuation.wrench(u);
        let rho = target.position + e_p;
        let rho_dot = target.velocity + e_v;
        let (sigma_dot, dw_dot) = attitude::error_derivative(&self.body, &target.rates, &sigma, &dw, &torque);
        let body_from_target = *crate::astro::rotation::Mrp::from_vector(sigma).to_dcm().matrix();
        let hill_from_body = target.hill_from_target * body_from_target.transpose();
        let e_v_dot = orbit::relative_acceleration(chief, &rho, &rho_dot) + hill_from_body * force / self.mass
            - target.acceleration;
        let mut out = DVector::zeros(self.order());
        for i in 0..3 {
            out[EP + i] = e_v[i];
            out[EV + i] = e_v_dot[i];
            out[SIGMA + i] = sigma_dot[i];
            out[DW + i] = dw_dot[i];
        }
        for (row, source) in self.integral_rows().iter() {
            for i in 0..3 {
                out[row + i] = x[source + i];
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::rotation::Mrp;
    use crate::gnc::model::target::TargetRates;
    use crate::random::SeededRng as Rng;
    use nalgebra::Matrix3xX;

    fn model(integrals: IntegralStates, alpha: f64, beta: f64) -> SdcModel {
        let inertia = Matrix3::new(60.0, 2.0, -1.0, 2.0, 80.0, 1.5, -1.0, 1.5, 50.0);
        SdcModel {
            mass: 340.0,
            body: BodyModel { inertia, inertia_inverse: inertia.try_inverse().unwrap() },
            options: SdcOptions { orbit_alpha: alpha, attitude_beta: beta, integrals },
            actuation: ActuationModel::ideal_wrench(),
        }
    }

    /// Twelve thrusters in six opposed pairs on the faces of a 1 m cube, each
    /// pushing along a face tangent (a layout with both force and torque per
    /// input).
    fn twelve_thrusters() -> ActuationModel {
        let mut force = Matrix3xX::zeros(12);
        let mut torque = Matrix3xX::zeros(12);
        for k in 0..6 {
            let axis = k / 2;
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let mut r = Vector3::zeros();
            r[axis] = 0.5 * sign;
            let mut t = Vector3::zeros();
            t[(axis + 1) % 3] = 1.0;
            for (j, d) in [t, -t].iter().enumerate() {
                let column = 2 * k + j;
                force.set_column(column, &(d * 0.02));
                torque.set_column(column, &r.cross(&(d * 0.02)));
            }
        }
        ActuationModel::new(force, torque).unwrap()
    }

    /// LEO circular and Proba-3-like (a = 36 943 km, e = 0.811) chiefs at
    /// perigee, apogee and in between.
    fn chiefs() -> Vec<ChiefMotion> {
        let mut out = Vec::new();
        for (a, e) in [(6.9e6, 0.0), (36_943e3, 0.811)] {
            let p: f64 = a * (1.0 - e * e);
            for nu in [0.0f64, 1.3, std::f64::consts::PI] {
                let r = p / (1.0 + e * nu.cos());
                let theta_dot = (GM_EARTH * p).sqrt() / (r * r);
                let r_dot = (GM_EARTH / p).sqrt() * e * nu.sin();
                out.push(ChiefMotion { mu: GM_EARTH, radius: r, theta_dot, theta_ddot: -2.0 * r_dot * theta_dot / r });
            }
        }
        out
    }

    fn target(rng: &mut Rng) -> TargetState {
        let q = Mrp::from_vector(rng.vector(0.4));
        TargetState {
            position: rng.vector(500.0),
            velocity: rng.vector(0.5),
            acceleration: rng.vector(1e-4),
            hill_from_target: *q.to_dcm().matrix(),
            rates: TargetRates { omega: rng.vector(1e-3), omega_dot: rng.vector(1e-6) },
        }
    }

    fn every_integral_set() -> Vec<IntegralStates> {
        (0..16)
            .map(|bits: u32| IntegralStates {
                position: bits & 1 != 0,
                attitude: bits & 2 != 0,
                position_twice: bits & 4 != 0,
                attitude_twice: bits & 8 != 0,
            })
            .filter(IntegralStates::is_consistent)
            .collect()
    }

    /// The property the SDRE rests on: A(x)x + d(x, t) + B(x)u equals the
    /// nonlinear right-hand side to round-off, for every parameterisation,
    /// every integral set and random states, targets and inputs.
    #[test]
    fn sdc_form_equals_the_nonlinear_dynamics() {
        let mut rng = Rng::new(0x1234_5678_9abc_def1);
        for chief in chiefs() {
            for integrals in every_integral_set() {
                for (alpha, beta, wide) in [(1.0, 1.0, false), (0.0, 0.0, true), (0.35, 0.7, false)] {
                    let mut m = model(integrals, alpha, beta);
                    if wide {
                        m.actuation = twelve_thrusters();
                    }
                    let n = m.order();
                    let mut system = m.zero_system();
                    for _ in 0..5 {
                        let tgt = target(&mut rng);
                        let mut x = DVector::zeros(n);
                        for (at, scale) in [(EP, 50.0), (EV, 0.05), (SIGMA, 0.3), (DW, 0.02)] {
                            let v = rng.vector(scale);
                            x.rows_mut(at, 3).copy_from(&v);
                        }
                        for i in 12..n {
                            x[i] = rng.symmetric() * 10.0;
                        }
                        let u: Vec<f64> = (0..m.inputs()).map(|_| rng.symmetric() * 0.1).collect();
                        m.build(&chief, &tgt, &x, &mut system);
                        let sdc = &system.a * &x + &system.d + &system.b * DVector::from_row_slice(&u);
                        let direct = m.derivative(&chief, &tgt, &x, &u);
                        // Per block: the floor of the direct orbit formula is
                        // ε μ/r_c² (it subtracts two gravity accelerations).
                        let floor = [0.0, 8.0 * f64::EPSILON * chief.mu / chief.radius.powi(2), 0.0, 0.0];
                        for (k, at) in [EP, EV, SIGMA, DW].into_iter().enumerate() {
                            let (s, r) = (sdc.rows(at, 3), direct.rows(at, 3));
                            let scale = r.norm() + (system.a.rows(at, 3) * &x).norm() + system.d.rows(at, 3).norm();
                            let err = (s - r).norm();
                            assert!(err <= 1e-13 * scale + floor[k], "block {at}, n = {n}, α = {alpha}: {err:e}");
                        }
                        for i in 12..n {
                            assert_eq!(sdc[i], direct[i]);
                        }
                    }
                }
            }
        }
    }

    /// At x = 0 with a hold point at the origin and T = H, the orbital block is
    /// Tschauner–Hempel and the attitude block has no σ dependence left.
    #[test]
    fn at_the_origin_the_orbit_block_is_tschauner_hempel() {
        for chief in chiefs() {
            let m = model(IntegralStates::default(), 0.5, 0.5);
            let tgt = TargetState {
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                acceleration: Vector3::zeros(),
                hill_from_target: Matrix3::identity(),
                rates: TargetRates { omega: Vector3::new(0.0, 0.0, chief.theta_dot), omega_dot: Vector3::zeros() },
            };
            let mut s = m.zero_system();
            m.build(&chief, &tgt, &DVector::zeros(12), &mut s);
            let th = orbit::tschauner_hempel(&chief);
            let a21 = s.a.view((EV, EP), (3, 3)).into_owned();
            assert!((a21 - th.a21).norm() <= 1e-15 * th.a21.norm());
            assert!(s.d.rows(EV, 3).norm() == 0.0);
            // σ̇ = ¼ δω at σ = 0; B's force block is I/m.
            assert!((s.a.view((SIGMA, DW), (3, 3)) - Matrix3::identity() * 0.25).norm() == 0.0);
            assert!((s.b.view((EV, 0), (3, 3)) - Matrix3::identity() / m.mass).norm() <= 1e-18);
        }
    }

    /// The force authority turns with the attitude: a 90° rotation of the
    /// body about the target's z axis maps body x thrust to Hill ±y.
    #[test]
    fn the_force_authority_turns_with_the_attitude() {
        let chief = chiefs()[0];
        let m = model(IntegralStates::default(), 1.0, 1.0);
        let tgt = TargetState {
            position: Vector3::new(0.0, -100.0, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            hill_from_target: Matrix3::identity(),
            rates: TargetRates { omega: Vector3::zeros(), omega_dot: Vector3::zeros() },
        };
        // σ for +90° about z: tan(Φ/4) ẑ.
        let mut x = DVector::zeros(12);
        x[SIGMA + 2] = (std::f64::consts::FRAC_PI_2 / 4.0).tan();
        let mut s = m.zero_system();
        m.build(&chief, &tgt, &x, &mut s);
        let hill_of_body_x = s.b.view((EV, 0), (3, 1)).into_owned() * m.mass;
        assert!((hill_of_body_x - Vector3::new(0.0, 1.0, 0.0)).norm() <= 1e-15);
    }

    #[test]
    fn orders_and_integral_rows() {
        let all = IntegralStates { position: true, attitude: true, position_twice: true, attitude_twice: false };
        assert_eq!(all.order(), 21);
        let m = model(all, 1.0, 1.0);
        assert_eq!(m.integral_rows().to_vec(), vec![(12, EP), (15, SIGMA), (18, 12)]);
        assert_eq!(IntegralStates::default().order(), 12);
        assert!(!IntegralStates { position_twice: true, ..Default::default() }.is_consistent());
        assert_eq!(every_integral_set().len(), 9);
    }
}
