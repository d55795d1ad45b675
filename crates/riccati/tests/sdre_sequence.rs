//! Warm-started Newton–Kleinman (one `riccati::newton::WarmCare` for the whole sequence, as the
//! SDRE loop uses it) against the direct solver
//! along an SDRE sequence: 1000 slowly varying 12-state coupled orbit + attitude problems over one
//! Proba-3-like orbit.
//!
//! The model is the SDC (state-dependent coefficient) form of the project's DESIGN §6.2, written
//! out here so that the test depends on nothing but the solver:
//!
//! * state x = [e_p; e_v; σ; δω]: Hill-frame position and velocity error of the deputy about a hold
//!   point ρ_T (ρ = ρ_T + e_p, ρ̇_T = 0), MRP σ of the deputy body B relative to the target frame T
//!   (here T = Hill frame, ω_T = θ̇ ẑ), δω = ω_B − [BT]ω_T in body axes;
//! * orbit (Keplerian elliptic chief; θ̇ = h/r_c², θ̈ = −2ṙ_c θ̇/r_c; r_d = |(r_c + x, y, z)|,
//!   η = μ(r_d² + r_d r_c + r_c²)/(r_c² r_d³ (r_d + r_c))):
//!   A_orb = [[0, I], [A21, A22]],
//!   A21 = [[θ̇² − μ/r_d³ + η(2r_c + x), θ̈ + ηy, ηz], [−θ̈, θ̇² − μ/r_d³, 0], [0, 0, −μ/r_d³]],
//!   A22 = [[0, 2θ̇, 0], [−2θ̇, 0, 0], [0, 0, 0]],
//!   the exact factorisation A_orb(ρ)[ρ; ρ̇] of the nonlinear relative equations
//!   ẍ = 2θ̇ẏ + θ̈y + θ̇²x + μ/r_c² − μ(r_c + x)/r_d³, ÿ = −2θ̇ẋ − θ̈x + θ̇²y − μy/r_d³, z̈ = −μz/r_d³
//!   (DESIGN §6.2, after Tschauner–Hempel; η from μ/r_c² − μr_c/r_d³ = η(r_d² − r_c²));
//! * attitude (w = [BT]ω_T, ω_B = δω + w): σ̇ = ¼[(1 − σᵀσ)I + 2[σ×] + 2σσᵀ]δω (Schaub & Junkins,
//!   *Analytical Mechanics of Space Systems*, eq. 3.162), and
//!   δω̇ = J⁻¹(−ω_B × Jω_B + τ) − w × δω − [BT]ω̇_T factored as
//!   A22,att = J⁻¹(−[δω×]J + [(Jw)×] − [w×]J) − [w×], d = −J⁻¹(w × Jw) − [BT]ω̇_T (DESIGN §6.2);
//!   [BT] = I + (8[σ×]² − 4(1 − σᵀσ)[σ×])/(1 + σᵀσ)² (Schaub & Junkins eq. 3.152);
//! * coupled input (DESIGN §6.2): six opposed thruster pairs with signed commands u (N), directions
//!   D (3 × 6) and moment arms G_τ = [(r_i − c) × d_i] about the centre of mass c, body axes:
//!   B(x) = [0; (1/m)[HB](σ) D; 0; J⁻¹ G_τ], [HB] = [HT][TB] = [BT]ᵀ: the orbital authority turns
//!   with the attitude.
//!
//! Scaling (DESIGN §6.2 asks for it): time unit T = 1000 s, x = S x̃ with S = diag(L I, (L/T) I,
//! s I, (4s/T) I), L = 1 m, s = 0.01, and u = U ũ with U = m L/T² (0.34 mN) per pair, so that the
//! kinematic blocks are I and ¼B(σ)·4 ≈ I; the scaled CARE is Ã = T S⁻¹AS, B̃ = T S⁻¹BU, Q̃ = I,
//! R̃ = I. With this T the orbital rate θ̇T runs from 0.016 (apogee) to 1.46 (perigee), comparable
//! with the closed-loop bandwidth, so ‖X‖ changes by a factor ≈ 3 around the orbit.
//!
//! The chief: a = 36 943 km, e = 0.811, μ = 3.986004415e14 m³/s², sampled at 1000 instants equally
//! spaced in time over one period (≈ 19.6 h, Δt ≈ 71 s), starting at apogee so that perigee, where
//! θ̇ grows to ≈ 90 × its apogee value and the problem changes fastest (Δθ ≈ 0.1 rad per step), is
//! mid-sequence. The deputy: ρ_T = [0, −500, 0] m, errors of 50–200 m and cm/s, σ up to 0.03
//! (≈ 14°), δω up to 1e-3 rad/s, all varying smoothly with the orbit.
//!
//! At each step the warm solve starts from the previous step's warm solution (the first step from
//! the cold one) and is compared with the cold solve `solve_care`: ‖X_warm − X_cold‖_F/‖X_cold‖_F
//! ≤ 1e-10. `sdc_model_matches_the_nonlinear_equations` checks the model itself, A(x)x + d = f(x).

// `!(x <= bound)` is deliberate: a NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{DMatrix, Matrix3, Vector3};
use riccati::care::{control_weight, solve_care, Method};
use riccati::newton::{NewtonOptions, WarmCare};
use std::time::{Duration, Instant};

const MU: f64 = 3.986004415e14;
const SEMI_MAJOR_AXIS_M: f64 = 36_943e3;
const ECCENTRICITY: f64 = 0.811;
const STEPS: usize = 1000;
/// Warm vs cold relative difference allowed (issue requirement).
const AGREEMENT: f64 = 1e-10;

const MASS_KG: f64 = 340.0;
const TIME_UNIT_S: f64 = 1000.0;
const LENGTH_UNIT_M: f64 = 1.0;
const MRP_UNIT: f64 = 0.01;

fn inertia() -> Matrix3<f64> {
    Matrix3::new(60.0, 2.0, -1.0, 2.0, 80.0, 1.5, -1.0, 1.5, 50.0)
}

/// Six opposed thruster pairs: (position in body axes, m; direction). Centre of mass offset below.
fn thruster_pairs() -> [(Vector3<f64>, Vector3<f64>); 6] {
    [
        (Vector3::new(0.0, 0.5, 0.0), Vector3::x()),
        (Vector3::new(0.0, -0.5, 0.0), Vector3::x()),
        (Vector3::new(0.0, 0.0, 0.5), Vector3::y()),
        (Vector3::new(0.0, 0.0, -0.5), Vector3::y()),
        (Vector3::new(0.5, 0.0, 0.0), Vector3::z()),
        (Vector3::new(-0.5, 0.0, 0.0), Vector3::z()),
    ]
}

fn centre_of_mass() -> Vector3<f64> {
    Vector3::new(0.02, -0.01, 0.03)
}

/// Chief on the Keplerian ellipse at time `t` after perigee: r_c, θ̇, θ̈ (θ̈ = −2ṙ_c θ̇/r_c).
struct Chief {
    r: f64,
    theta_dot: f64,
    theta_ddot: f64,
}

fn chief_at(t: f64) -> Chief {
    let (a, e) = (SEMI_MAJOR_AXIS_M, ECCENTRICITY);
    let mean_motion = (MU / a.powi(3)).sqrt();
    let mean_anomaly = (mean_motion * t).rem_euclid(2.0 * std::f64::consts::PI);
    let mut ecc_anomaly = if e > 0.8 { std::f64::consts::PI } else { mean_anomaly };
    for _ in 0..50 {
        let step = (ecc_anomaly - e * ecc_anomaly.sin() - mean_anomaly) / (1.0 - e * ecc_anomaly.cos());
        ecc_anomaly -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let nu = 2.0 * (((1.0 + e) / (1.0 - e)).sqrt() * (ecc_anomaly / 2.0).tan()).atan();
    let p = a * (1.0 - e * e);
    let h = (MU * p).sqrt();
    let r = a * (1.0 - e * ecc_anomaly.cos());
    let r_dot = (MU / p).sqrt() * e * nu.sin();
    let theta_dot = h / (r * r);
    Chief { r, theta_dot, theta_ddot: -2.0 * r_dot * theta_dot / r }
}

fn cross_matrix(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// [BT] from the MRP σ of B relative to T.
fn dcm_from_mrp(sigma: &Vector3<f64>) -> Matrix3<f64> {
    let s2 = sigma.norm_squared();
    let sx = cross_matrix(sigma);
    Matrix3::identity() + (sx * sx * 8.0 - sx * (4.0 * (1.0 - s2))) / (1.0 + s2).powi(2)
}

/// ¼[(1 − σᵀσ)I + 2[σ×] + 2σσᵀ].
fn mrp_kinematics(sigma: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * (1.0 - sigma.norm_squared()) + cross_matrix(sigma) * 2.0 + sigma * sigma.transpose() * 2.0)
        * 0.25
}

/// The deputy's state at one instant (SI, Hill / body axes) and the target motion.
struct State {
    rho_target: Vector3<f64>,
    e_p: Vector3<f64>,
    e_v: Vector3<f64>,
    sigma: Vector3<f64>,
    delta_omega: Vector3<f64>,
}

impl State {
    fn x(&self) -> [Vector3<f64>; 4] {
        [self.e_p, self.e_v, self.sigma, self.delta_omega]
    }
}

fn state_at(k: usize) -> State {
    let phi = 2.0 * std::f64::consts::PI * k as f64 / STEPS as f64;
    State {
        rho_target: Vector3::new(0.0, -500.0, 0.0),
        e_p: Vector3::new(100.0 * (3.0 * phi).sin(), 200.0 * (2.0 * phi).cos(), 50.0 * phi.sin()),
        e_v: Vector3::new(0.01 * (3.0 * phi).cos(), -0.02 * (2.0 * phi).sin(), 0.005 * phi.cos()),
        sigma: Vector3::new(0.03 * (2.0 * phi).sin(), 0.02 * (3.0 * phi).cos(), 0.01 * (5.0 * phi).sin()),
        delta_omega: Vector3::new(1e-3 * phi.cos(), -5e-4 * (2.0 * phi).sin(), 8e-4 * (3.0 * phi).cos()),
    }
}

/// SDC matrices A(x) (12 × 12) and B(x) (12 × 6), SI units, and the drift d(x) (12).
struct Sdc {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    d: DMatrix<f64>,
}

fn sdc(chief: &Chief, s: &State) -> Sdc {
    let rho = s.rho_target + s.e_p;
    let (x, y, z) = (rho.x, rho.y, rho.z);
    let rc = chief.r;
    let rd = ((rc + x).powi(2) + y * y + z * z).sqrt();
    let (td, tdd) = (chief.theta_dot, chief.theta_ddot);
    let mu_rd3 = MU / rd.powi(3);
    let eta = MU * (rd * rd + rd * rc + rc * rc) / (rc * rc * rd.powi(3) * (rd + rc));
    let a21 = Matrix3::new(
        td * td - mu_rd3 + eta * (2.0 * rc + x),
        tdd + eta * y,
        eta * z,
        -tdd,
        td * td - mu_rd3,
        0.0,
        0.0,
        0.0,
        -mu_rd3,
    );
    let a22 = Matrix3::new(0.0, 2.0 * td, 0.0, -2.0 * td, 0.0, 0.0, 0.0, 0.0, 0.0);

    let j = inertia();
    let j_inv = j.try_inverse().expect("J is positive definite");
    let bt = dcm_from_mrp(&s.sigma);
    let omega_t = Vector3::new(0.0, 0.0, td);
    let omega_t_dot = Vector3::new(0.0, 0.0, tdd);
    let w = bt * omega_t;
    let wx = cross_matrix(&w);
    let a22_att = j_inv * (-cross_matrix(&s.delta_omega) * j + cross_matrix(&(j * w)) - wx * j) - wx;
    let d_att = -j_inv * w.cross(&(j * w)) - bt * omega_t_dot;

    let mut a = DMatrix::zeros(12, 12);
    a.view_mut((0, 3), (3, 3)).copy_from(&Matrix3::identity());
    a.view_mut((3, 0), (3, 3)).copy_from(&a21);
    a.view_mut((3, 3), (3, 3)).copy_from(&a22);
    a.view_mut((6, 9), (3, 3)).copy_from(&mrp_kinematics(&s.sigma));
    a.view_mut((9, 9), (3, 3)).copy_from(&a22_att);

    // Hold point: ρ̇_T = ρ̈_T = 0, so the orbital drift is A_orb(ρ)[ρ_T; 0] = [0; A21 ρ_T].
    let mut d = DMatrix::zeros(12, 1);
    d.view_mut((3, 0), (3, 1)).copy_from(&(a21 * s.rho_target));
    d.view_mut((9, 0), (3, 1)).copy_from(&d_att);

    let pairs = thruster_pairs();
    let c = centre_of_mass();
    let hb = bt.transpose();
    let mut b = DMatrix::zeros(12, 6);
    for (i, (r, dir)) in pairs.iter().enumerate() {
        let force_hill = hb * dir / MASS_KG;
        let torque = j_inv * (r - c).cross(dir);
        b.view_mut((3, i), (3, 1)).copy_from(&force_hill);
        b.view_mut((9, i), (3, 1)).copy_from(&torque);
    }
    Sdc { a, b, d }
}

/// The non-dimensional problem (Ã, B̃, Q̃, R̃).
fn scaled_problem(sdc: &Sdc) -> [DMatrix<f64>; 4] {
    let t = TIME_UNIT_S;
    let units = [LENGTH_UNIT_M, LENGTH_UNIT_M / t, MRP_UNIT, 4.0 * MRP_UNIT / t];
    let s = DMatrix::from_fn(12, 12, |i, j| if i == j { units[i / 3] } else { 0.0 });
    let s_inv = DMatrix::from_fn(12, 12, |i, j| if i == j { 1.0 / units[i / 3] } else { 0.0 });
    let input_unit = MASS_KG * LENGTH_UNIT_M / (t * t);
    let a = &s_inv * &sdc.a * &s * t;
    let b = &s_inv * &sdc.b * (t * input_unit);
    [a, b, DMatrix::identity(12, 12), DMatrix::identity(6, 6)]
}

#[test]
fn sdc_model_matches_the_nonlinear_equations() {
    // A(x)x + d(x) + B(x)u against the equations of motion written directly, at 50 states around the orbit.
    let j = inertia();
    let j_inv = j.try_inverse().unwrap();
    let period = 2.0 * std::f64::consts::PI * (SEMI_MAJOR_AXIS_M.powi(3) / MU).sqrt();
    let u = DMatrix::from_column_slice(6, 1, &[0.01, -0.02, 0.015, 0.005, -0.01, 0.02]);
    let mut worst: f64 = 0.0;
    for k in (0..STEPS).step_by(20) {
        let chief = chief_at(period * (0.5 + k as f64 / STEPS as f64));
        let s = state_at(k);
        let model = sdc(&chief, &s);
        let mut x = DMatrix::zeros(12, 1);
        for (block, v) in s.x().iter().enumerate() {
            x.view_mut((3 * block, 0), (3, 1)).copy_from(v);
        }
        let f_model = &model.a * &x + &model.d + &model.b * &u;

        // Direct: relative orbit equations, MRP kinematics, Euler's equations with the thrust wrench.
        let rho = s.rho_target + s.e_p;
        let rho_dot = s.e_v;
        let (rc, td, tdd) = (chief.r, chief.theta_dot, chief.theta_ddot);
        let rd = ((rc + rho.x).powi(2) + rho.y.powi(2) + rho.z.powi(2)).sqrt();
        let bt = dcm_from_mrp(&s.sigma);
        let (mut force_body, mut torque_body) = (Vector3::zeros(), Vector3::zeros());
        for (i, (r, dir)) in thruster_pairs().iter().enumerate() {
            force_body += dir * u[i];
            torque_body += (r - centre_of_mass()).cross(dir) * u[i];
        }
        let a_u = bt.transpose() * force_body / MASS_KG;
        let rho_ddot = Vector3::new(
            2.0 * td * rho_dot.y + tdd * rho.y + td * td * rho.x + MU / (rc * rc) - MU * (rc + rho.x) / rd.powi(3),
            -2.0 * td * rho_dot.x - tdd * rho.x + td * td * rho.y - MU * rho.y / rd.powi(3),
            -MU * rho.z / rd.powi(3),
        ) + a_u;
        let w = bt * Vector3::new(0.0, 0.0, td);
        let omega_b = s.delta_omega + w;
        let sigma_dot = mrp_kinematics(&s.sigma) * s.delta_omega;
        let delta_omega_dot = j_inv * (-omega_b.cross(&(j * omega_b)) + torque_body)
            - w.cross(&s.delta_omega)
            - bt * Vector3::new(0.0, 0.0, tdd);
        let f_direct = [rho_dot, rho_ddot, sigma_dot, delta_omega_dot];
        // Scale of each block for round-off: the largest term entering it (μ/r_c² for the orbit).
        let scales = [
            rho_dot.norm(),
            MU / (rc * rc),
            sigma_dot.norm() + s.delta_omega.norm(),
            (j_inv * omega_b.cross(&(j * omega_b))).norm()
                + (j_inv * torque_body).norm()
                + (w.norm() * s.delta_omega.norm()),
        ];
        for block in 0..4 {
            let diff = (f_model.fixed_view::<3, 1>(3 * block, 0) - f_direct[block]).norm() / scales[block];
            worst = worst.max(diff);
            assert!(diff <= 64.0 * f64::EPSILON, "step {k}, block {block}: A(x)x + d + Bu differs by {diff:e}");
        }
    }
    println!("SDC model vs nonlinear equations: worst difference {worst:.1e} of the block scale");
}

#[test]
fn warm_started_newton_kleinman_matches_the_direct_solver_along_an_orbit() {
    let period = 2.0 * std::f64::consts::PI * (SEMI_MAJOR_AXIS_M.powi(3) / MU).sqrt();
    let options = NewtonOptions::default();
    let mut previous: Option<DMatrix<f64>> = None;
    let mut state = WarmCare::new(12);
    let (mut exact_abscissa, mut worst_drift) = (0usize, 0.0_f64);
    let mut failures = Vec::new();
    let (mut newton, mut fallback, mut other) = (0usize, 0usize, 0usize);
    let mut newton_iterations = Vec::new();
    let mut most_iterations = (0usize, 0usize);
    let mut worst_difference = (0.0_f64, 0usize);
    let (mut worst_residual_warm, mut worst_residual_cold) = (0.0_f64, 0.0_f64);
    let mut closest_abscissa = f64::NEG_INFINITY;
    let (mut time_warm, mut time_cold) = (Duration::ZERO, Duration::ZERO);
    let mut fallback_steps = Vec::new();
    let mut x_norms = (f64::INFINITY, 0.0_f64);
    for k in 0..STEPS {
        // From apogee (half a period after perigee) round to apogee: perigee at k = 500.
        let t = period * (0.5 + k as f64 / STEPS as f64);
        let chief = chief_at(t);
        let model = sdc(&chief, &state_at(k));
        let [a, b, q, r] = scaled_problem(&model);

        let start = Instant::now();
        let cold = solve_care(&a, &b, &q, &r);
        time_cold += start.elapsed();
        let cold = match cold {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("step {k}: cold solve_care failed: {e}"));
                previous = None;
                continue;
            }
        };
        let start_x = previous.take().unwrap_or_else(|| cold.x.clone());
        let start = Instant::now();
        let warm = control_weight(&a, &b, &r).and_then(|g| state.solve(&a, &g, &q, &start_x, &options));
        time_warm += start.elapsed();
        let warm = match warm {
            Ok(s) => s,
            Err(e) => {
                failures.push(format!("step {k}: solve_care_warm failed: {e}"));
                continue;
            }
        };
        match warm.diagnostics.method {
            Method::NewtonKleinman => {
                newton += 1;
                newton_iterations.push(warm.diagnostics.iterations);
                if warm.diagnostics.iterations > most_iterations.0 {
                    most_iterations = (warm.diagnostics.iterations, k);
                }
            }
            Method::NewtonKleinmanFallback => {
                fallback += 1;
                fallback_steps.push(k);
            }
            Method::SignFunction => other += 1,
        }
        let difference = (&warm.x - &cold.x).norm() / cold.x.norm();
        if difference > worst_difference.0 {
            worst_difference = (difference, k);
        }
        worst_residual_warm = worst_residual_warm.max(warm.diagnostics.residual);
        if warm.diagnostics.abscissa_drift == 0.0 {
            exact_abscissa += 1;
        }
        worst_drift = worst_drift.max(warm.diagnostics.abscissa_drift / warm.diagnostics.closed_loop_abscissa.abs());
        worst_residual_cold = worst_residual_cold.max(cold.diagnostics.residual);
        closest_abscissa = closest_abscissa.max(warm.diagnostics.closed_loop_abscissa);
        x_norms = (x_norms.0.min(cold.x.norm()), x_norms.1.max(cold.x.norm()));
        if !(difference <= AGREEMENT) {
            failures.push(format!(
                "step {k} (r_c = {:.0} km, θ̇ = {:.3e} rad/s): ‖X_warm − X_cold‖/‖X_cold‖ = {difference:.3e} > \
                 {AGREEMENT:e} (warm: {:?}, {} iterations, residual {:.2e}; cold residual {:.2e})",
                chief.r / 1e3,
                chief.theta_dot,
                warm.diagnostics.method,
                warm.diagnostics.iterations,
                warm.diagnostics.residual,
                cold.diagnostics.residual
            ));
        }
        if !(warm.diagnostics.closed_loop_abscissa < 0.0) {
            failures.push(format!("step {k}: warm X not stabilising ({:e})", warm.diagnostics.closed_loop_abscissa));
        }
        previous = Some(warm.x);
    }
    let mean_iterations = newton_iterations.iter().sum::<usize>() as f64 / newton_iterations.len().max(1) as f64;
    println!("SDRE sequence: {STEPS} steps over one orbit (a = 36 943 km, e = 0.811), 12 states, 6 inputs");
    println!(
        "  warm start: NewtonKleinman {newton}, NewtonKleinmanFallback {fallback} (steps {fallback_steps:?}), \
         other {other}"
    );
    println!(
        "  Newton–Kleinman iterations: mean {mean_iterations:.2}, max {} (first at step {}; perigee is step 500)",
        most_iterations.0, most_iterations.1
    );
    println!(
        "  new reference Schur forms at the result (exact abscissa): {exact_abscissa} of {STEPS}; \
         max drift / |abscissa| {worst_drift:.3}"
    );
    println!("  max ‖X_warm − X_cold‖_F/‖X_cold‖_F = {:.3e} at step {}", worst_difference.0, worst_difference.1);
    println!("  max normalised residual: warm {worst_residual_warm:.2e}, cold {worst_residual_cold:.2e}");
    println!(
        "  ‖X‖_F range {:.3e} .. {:.3e}; closest closed-loop abscissa {closest_abscissa:.3e}",
        x_norms.0, x_norms.1
    );
    println!(
        "  wall-clock: warm {:.1} ms total ({:.1} µs/step), cold {:.1} ms total ({:.1} µs/step)",
        time_warm.as_secs_f64() * 1e3,
        time_warm.as_secs_f64() * 1e6 / STEPS as f64,
        time_cold.as_secs_f64() * 1e3,
        time_cold.as_secs_f64() * 1e6 / STEPS as f64
    );
    assert!(failures.is_empty(), "{} of {STEPS} steps failed:\n{}", failures.len(), failures.join("\n"));
}
