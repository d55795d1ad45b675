//! Attitude targets (DESIGN §6.1): the target frame T as seen from the Hill
//! frame, `[HT]`, with T's inertial rate ω_T and its derivative ω̇_T in T axes.
//!
//! A frame given by its axes e₁, e₂, e₃ (Hill components) and their Hill-frame
//! derivatives turns relative to H at `ω_{T/H} = ½ Σ eᵢ × ėᵢ` with
//! `ω̇_{T/H} = ½ Σ eᵢ × ëᵢ` (the ėᵢ × ėᵢ terms vanish); then
//! `ω_{T/N} = ω_{T/H} + ω_{H/N}` and its inertial derivative is
//! `ω̇_{T/H} + ω̇_{H/N} + ω_{H/N} × ω_{T/H}` (Hill components, then rotated to T).

use crate::astro::hill::HillFrame;
use crate::astro::rotation::Dcm;
use crate::gnc::model::target::{AttitudeState, RelativeState, TargetRates};
use nalgebra::{Matrix3, Vector3};

/// Which attitude the deputy should hold.
#[derive(Debug, Clone, PartialEq)]
pub enum AttitudeTarget {
    /// Body axes on the Hill axes.
    HillAligned,
    /// A fixed inertial attitude, `[TN]`.
    Inertial(Dcm),
    /// Body +x toward the chief (from the target position ρ_T), body +z as
    /// close to the orbit normal as that allows.
    PointAtChief,
    /// Body +x toward the Sun ([`crate::astro::sun`], the run's epoch at
    /// `epoch_tt_s` TT seconds past J2000), body +z as close to the orbit
    /// normal as that allows.
    PointAtSun { epoch_tt_s: f64 },
    /// A slew from one target to another: a rotation about the axis of the
    /// relative rotation [T_to T_from] by s(τ) times its angle, s the quintic
    /// smoothstep over `duration_s` from `start_s`. The rates are exact when
    /// the two targets are fixed relative to each other (e.g. both fixed in
    /// the Hill frame, or both inertial); otherwise the orientation is still
    /// exact but the rates leave out the relative rotation's own change.
    Slew { from: Box<AttitudeTarget>, to: Box<AttitudeTarget>, start_s: f64, duration_s: f64 },
    /// Another target turned by a constant rotation: `[T N] = C [T_base N]`
    /// with `target_from_base` = C (e.g. a pointing target with another body
    /// axis toward the chief or the Sun: [`axis_onto_x`]).
    Offset { base: Box<AttitudeTarget>, target_from_base: Matrix3<f64> },
}

/// A body axis, for the pointing targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyAxis {
    PlusX,
    MinusX,
    PlusY,
    MinusY,
    PlusZ,
    MinusZ,
}

/// The constant rotation C = [T T_base] that puts body axis `axis` where the
/// base target has its +x (and keeps a right-handed frame): with C, a
/// pointing target points `axis` instead of +x.
pub fn axis_onto_x(axis: BodyAxis) -> Matrix3<f64> {
    // Rows: the new frame's axes in base components.
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let rows = match axis {
        BodyAxis::PlusX => [x, y, z],
        BodyAxis::MinusX => [-x, -y, z],
        BodyAxis::PlusY => [z, x, y],
        BodyAxis::MinusY => [y, -x, z],
        BodyAxis::PlusZ => [y, z, x],
        BodyAxis::MinusZ => [z, y, -x],
    };
    Matrix3::from_rows(&[rows[0].transpose(), rows[1].transpose(), rows[2].transpose()])
}

/// The rotation vector φ (|φ| ≤ π) of a DCM `c` = R(φ), with
/// R(φ) = cos|φ| I − sin|φ| [φ̂×] + (1 − cos|φ|) φ̂φ̂ᵀ (Schaub eq. 3.72),
/// through the quaternion (accurate for every angle).
fn rotation_vector(c: &Matrix3<f64>) -> Vector3<f64> {
    let q = crate::astro::rotation::Quaternion::from_dcm(&Dcm::from_matrix_unchecked(*c)).canonical();
    let v = q.vector_part();
    let s = v.norm();
    if s == 0.0 {
        return Vector3::zeros();
    }
    v * (2.0 * s.atan2(q.scalar()) / s)
}

/// R(φ) as above.
fn rotation_matrix(phi: &Vector3<f64>) -> Matrix3<f64> {
    let angle = phi.norm();
    if angle == 0.0 {
        return Matrix3::identity();
    }
    let e = phi / angle;
    let (s, c) = angle.sin_cos();
    Matrix3::identity() * c - crate::astro::rotation::skew(&e) * s + e * e.transpose() * (1.0 - c)
}

/// Why an attitude target cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AttitudeTargetError {
    #[error("pointing at the chief needs a target position away from it (|ρ_T| = {0:e} m)")]
    AtTheChief(f64),
    #[error("pointing at the chief along the orbit normal leaves the roll undefined")]
    AlongTheNormal,
}

/// A unit vector n = w/|w| and its first two derivatives from those of w.
fn unit_with_derivatives(w: [Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
    let [w, wd, wdd] = w;
    let len = w.norm();
    let n = w / len;
    let len_d = n.dot(&wd);
    let nd = (wd - n * len_d) / len;
    let len_dd = (wd.dot(&wd) + w.dot(&wdd) - len_d * len_d) / len;
    let ndd = (wdd - nd * (2.0 * len_d) - n * len_dd) / len;
    [n, nd, ndd]
}

/// a × b and its two derivatives.
fn cross_with_derivatives(a: &[Vector3<f64>; 3], b: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
    [
        a[0].cross(&b[0]),
        a[1].cross(&b[0]) + a[0].cross(&b[1]),
        a[2].cross(&b[0]) + 2.0 * a[1].cross(&b[1]) + a[0].cross(&b[2]),
    ]
}

/// `[HT]` and the rates for a frame whose axes (Hill components) move as given.
fn frame_state(axes: [[Vector3<f64>; 3]; 3], hill: &HillFrame) -> AttitudeState {
    let mut w_th = Vector3::zeros();
    let mut wd_th = Vector3::zeros();
    for [e, ed, edd] in &axes {
        w_th += e.cross(ed) * 0.5;
        wd_th += e.cross(edd) * 0.5;
    }
    let hill_from_target = Matrix3::from_columns(&[axes[0][0], axes[1][0], axes[2][0]]);
    let (w_h, wd_h) = (hill.angular_velocity_hill, hill.angular_acceleration_hill);
    let target_from_hill = hill_from_target.transpose();
    AttitudeState {
        hill_from_target,
        rates: TargetRates {
            omega: target_from_hill * (w_th + w_h),
            omega_dot: target_from_hill * (wd_th + wd_h + w_h.cross(&w_th)),
        },
    }
}

impl AttitudeTarget {
    /// The target frame at time `t` (s), for the chief's Hill frame and the
    /// translation target (used by the pointing targets).
    pub fn evaluate(
        &self,
        t: f64,
        hill: &HillFrame,
        translation: &RelativeState,
    ) -> Result<AttitudeState, AttitudeTargetError> {
        match self {
            Self::Offset { base, target_from_base } => {
                let b = base.evaluate(t, hill, translation)?;
                Ok(AttitudeState {
                    hill_from_target: b.hill_from_target * target_from_base.transpose(),
                    rates: TargetRates {
                        omega: target_from_base * b.rates.omega,
                        omega_dot: target_from_base * b.rates.omega_dot,
                    },
                })
            }
            Self::Slew { from, to, start_s, duration_s } => {
                let (s, ds, dds) = super::profile::smoothstep(t, *start_s, *duration_s);
                if s == 0.0 {
                    return from.evaluate(t, hill, translation);
                }
                if s == 1.0 {
                    return to.evaluate(t, hill, translation);
                }
                let (a, b) = (from.evaluate(t, hill, translation)?, to.evaluate(t, hill, translation)?);
                // [T_b T_a] = R(φ); the slew frame [T T_a] = R(sφ).
                let phi = rotation_vector(&(b.hill_from_target.transpose() * a.hill_from_target));
                let t_from_a = rotation_matrix(&(phi * s));
                let w_a = t_from_a * a.rates.omega;
                let w_rel = phi * ds;
                Ok(AttitudeState {
                    hill_from_target: a.hill_from_target * t_from_a.transpose(),
                    rates: TargetRates {
                        omega: w_rel + w_a,
                        omega_dot: phi * dds + t_from_a * a.rates.omega_dot - w_rel.cross(&w_a),
                    },
                })
            }
            Self::HillAligned => Ok(AttitudeState {
                hill_from_target: Matrix3::identity(),
                rates: TargetRates { omega: hill.angular_velocity_hill, omega_dot: hill.angular_acceleration_hill },
            }),
            Self::Inertial(target_from_eci) => Ok(AttitudeState {
                hill_from_target: hill.hill_from_eci.matrix() * target_from_eci.matrix().transpose(),
                rates: TargetRates { omega: Vector3::zeros(), omega_dot: Vector3::zeros() },
            }),
            Self::PointAtSun { epoch_tt_s } => {
                // The Sun direction and its derivatives (central differences
                // over ±10 min: it turns by 1°/day), ECI.
                let h = 600.0;
                let sun = |dt: f64| crate::astro::sun::sun_direction(epoch_tt_s + t + dt);
                let (s0, sp, sm) = (sun(0.0), sun(h), sun(-h));
                let x = [s0, (sp - sm) / (2.0 * h), (sp - s0 * 2.0 + sm) / (h * h)];
                // The orbit normal ĥ = [NH]ẑ: dĥ/dt = [NH](ω × ẑ), d²ĥ/dt² = [NH](ω × (ω × ẑ) + ω̇ × ẑ).
                let nh = hill.hill_from_eci.matrix().transpose();
                let (w, wd) = (hill.angular_velocity_hill, hill.angular_acceleration_hill);
                let z = Vector3::z();
                let normal = [nh * z, nh * w.cross(&z), nh * (w.cross(&w.cross(&z)) + wd.cross(&z))];
                let cross = cross_with_derivatives(&normal, &x);
                if cross[0].norm() < 1e-9 {
                    return Err(AttitudeTargetError::AlongTheNormal);
                }
                let y = unit_with_derivatives(cross);
                let z_axis = cross_with_derivatives(&x, &y);
                // Rates relative to N directly (ECI axes), then to T.
                let axes = [x, y, z_axis];
                let (mut w_tn, mut wd_tn) = (Vector3::zeros(), Vector3::zeros());
                for [e, ed, edd] in &axes {
                    w_tn += e.cross(ed) * 0.5;
                    wd_tn += e.cross(edd) * 0.5;
                }
                let eci_from_target = Matrix3::from_columns(&[x[0], y[0], z_axis[0]]);
                let target_from_eci = eci_from_target.transpose();
                Ok(AttitudeState {
                    hill_from_target: hill.hill_from_eci.matrix() * eci_from_target,
                    rates: TargetRates { omega: target_from_eci * w_tn, omega_dot: target_from_eci * wd_tn },
                })
            }
            Self::PointAtChief => {
                let rho = translation.position;
                if rho.norm() < 1e-6 {
                    return Err(AttitudeTargetError::AtTheChief(rho.norm()));
                }
                // x_T = −ρ/|ρ|, y_T = ẑ_H × x_T normalised, z_T = x_T × y_T.
                let x = unit_with_derivatives([-rho, -translation.velocity, -translation.acceleration]);
                let normal = [Vector3::z(), Vector3::zeros(), Vector3::zeros()];
                let w = cross_with_derivatives(&normal, &x);
                if w[0].norm() < 1e-9 {
                    return Err(AttitudeTargetError::AlongTheNormal);
                }
                let y = unit_with_derivatives(w);
                let z = cross_with_derivatives(&x, &y);
                Ok(frame_state([x, y, z], hill))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::astro::elements::ClassicalElements;
    use crate::astro::propagation::propagate_two_body;
    use crate::gnc::guidance::RelativeOrbit;
    use crate::gnc::model::ChiefState;
    use nalgebra::SMatrix;

    fn chief(e: f64) -> ChiefState {
        let a = 7.0e6 / (1.0 - e);
        let el = ClassicalElements { p: a * (1.0 - e * e), e, i: 0.9, raan: 0.4, argp: 1.1, nu: 0.8 };
        let (position, velocity) = el.to_cartesian(GM_EARTH).unwrap();
        ChiefState::keplerian(GM_EARTH, position, velocity)
    }

    /// ω_T and ω̇_T (T axes) by finite differences of [TN](t) along the
    /// chief's Keplerian motion, for a pointing target on a relative orbit.
    fn numerical_rates(
        target: &AttitudeTarget,
        rel: &RelativeOrbit,
        c: &ChiefState,
        t0: f64,
        h: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let tn = |dt: f64| {
            let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, dt).unwrap();
            let c = ChiefState::keplerian(GM_EARTH, r, v);
            let hill = c.hill_frame().unwrap();
            let s = target.evaluate(t0 + dt, &hill, &rel.evaluate(&c).unwrap()).unwrap();
            s.hill_from_target.transpose() * hill.hill_from_eci.matrix()
        };
        (frame_rate(tn, 0.0, h), central_difference(|t| frame_rate(tn, t, h), 0.0, h))
    }

    /// The fourth-order central difference of `f` at `t`, step `h`.
    fn central_difference<const R: usize, const C: usize>(
        f: impl Fn(f64) -> SMatrix<f64, R, C>,
        t: f64,
        h: f64,
    ) -> SMatrix<f64, R, C> {
        ((f(t + h) - f(t - h)) * 8.0 - (f(t + 2.0 * h) - f(t - 2.0 * h))) / (12.0 * h)
    }

    /// The rate ω (T axes) of a frame given by [TN](t), by finite differences:
    /// d[TN]/dt = −[ω×][TN]  ⇒  [ω×] = −(d[TN]/dt)[TN]ᵀ.
    fn frame_rate(tn: impl Fn(f64) -> Matrix3<f64>, t: f64, h: f64) -> Vector3<f64> {
        let w = -central_difference(&tn, t, h) * tn(t).transpose();
        Vector3::new(w[(2, 1)] - w[(1, 2)], w[(0, 2)] - w[(2, 0)], w[(1, 0)] - w[(0, 1)]) * 0.5
    }

    #[test]
    fn target_rates_match_the_motion_of_the_frame() {
        let rel = RelativeOrbit { along_track_m: -150.0, ex_m: 60.0, ey_m: 20.0, ix_m: 30.0, iy_m: -40.0 };
        for e in [0.0, 0.3] {
            let c = chief(e);
            let hill = c.hill_frame().unwrap();
            for target in [AttitudeTarget::HillAligned, AttitudeTarget::PointAtChief] {
                let target = &target;
                let s = target.evaluate(0.0, &hill, &rel.evaluate(&c).unwrap()).unwrap();
                let m = s.hill_from_target;
                assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-14 && m.determinant() > 0.0);
                let (w, wd) = numerical_rates(target, &rel, &c, 0.0, 1.0);
                assert!(
                    (w - s.rates.omega).norm() <= 1e-7 * s.rates.omega.norm(),
                    "{target:?}: {w} vs {}",
                    s.rates.omega
                );
                assert!(
                    (wd - s.rates.omega_dot).norm() <= 1e-4 * s.rates.omega_dot.norm() + 1e-14,
                    "{target:?}, e = {e}: {wd} vs {}",
                    s.rates.omega_dot
                );
            }
        }
    }

    #[test]
    fn pointing_puts_body_x_toward_the_chief() {
        let c = chief(0.0);
        let hill = c.hill_frame().unwrap();
        let rel = RelativeState {
            position: Vector3::new(10.0, -100.0, 5.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        let s = AttitudeTarget::PointAtChief.evaluate(0.0, &hill, &rel).unwrap();
        let x_t = s.hill_from_target.column(0).into_owned();
        assert!((x_t + rel.position.normalize()).norm() < 1e-15);
        // A hold point: the frame is fixed in H, so it turns with the Hill frame.
        assert!((s.hill_from_target * s.rates.omega - hill.angular_velocity_hill).norm() < 1e-18);
        let at_chief = RelativeState { position: Vector3::zeros(), ..rel };
        assert!(AttitudeTarget::PointAtChief.evaluate(0.0, &hill, &at_chief).is_err());
    }

    #[test]
    fn an_inertial_target_does_not_turn() {
        let c = chief(0.1);
        let hill = c.hill_frame().unwrap();
        let rel = RelativeState { position: Vector3::x(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
        let tn = crate::astro::rotation::rotation_z(0.3);
        let s = AttitudeTarget::Inertial(tn).evaluate(0.0, &hill, &rel).unwrap();
        assert_eq!(s.rates.omega, Vector3::zeros());
        let expected = hill.hill_from_eci.matrix() * tn.matrix().transpose();
        assert!((s.hill_from_target - expected).norm() < 1e-15);
    }

    /// A slew between two targets fixed in the Hill frame (Hill-aligned and
    /// pointing at the chief from a hold point off the orbit plane: about
    /// 119° about an axis off the orbit normal, so every term of ω̇ counts):
    /// starts and ends on them, and its rates match finite differences
    /// mid-slew.
    #[test]
    fn a_slew_between_hill_fixed_targets_has_exact_rates() {
        let c = chief(0.0);
        let slew = AttitudeTarget::Slew {
            from: Box::new(AttitudeTarget::HillAligned),
            to: Box::new(AttitudeTarget::PointAtChief),
            start_s: 100.0,
            duration_s: 600.0,
        };
        let hold = RelativeState {
            position: Vector3::new(30.0, 60.0, 40.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        let tn = |t: f64| {
            let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, t).unwrap();
            let hill = ChiefState::keplerian(GM_EARTH, r, v).hill_frame().unwrap();
            let s = slew.evaluate(t, &hill, &hold).unwrap();
            (s, s.hill_from_target.transpose() * hill.hill_from_eci.matrix(), hill)
        };
        let (start, _, hill0) = tn(50.0);
        assert_eq!(start, AttitudeTarget::HillAligned.evaluate(50.0, &hill0, &hold).unwrap());
        let (end, _, hill1) = tn(800.0);
        assert_eq!(end, AttitudeTarget::PointAtChief.evaluate(800.0, &hill1, &hold).unwrap());
        let phi = rotation_vector(&(end.hill_from_target.transpose() * start.hill_from_target));
        assert!(phi.norm().to_degrees() > 100.0 && phi.normalize().z.abs() < 0.99, "{phi}");
        let h = 0.5;
        let omega_at = |t: f64| frame_rate(|t| tn(t).1, t, h);
        for t in [200.0, 400.0, 650.0] {
            let s = tn(t).0;
            let w = omega_at(t);
            let wd = central_difference(omega_at, t, h);
            assert!((w - s.rates.omega).norm() <= 1e-8 * s.rates.omega.norm(), "t = {t}: {w} vs {}", s.rates.omega);
            assert!(
                (wd - s.rates.omega_dot).norm() <= 1e-5 * s.rates.omega_dot.norm() + 1e-12,
                "t = {t}: {wd} vs {}",
                s.rates.omega_dot
            );
        }
    }

    /// Pointing at the Sun: body +x on the Sun direction, the rates match
    /// finite differences of [TN](t) along a Keplerian chief (the frame turns
    /// with the Sun's apparent motion, about 2e-7 rad/s).
    #[test]
    fn pointing_at_the_sun() {
        let c = chief(0.05);
        let epoch = 8.0e8;
        let target = AttitudeTarget::PointAtSun { epoch_tt_s: epoch };
        let rest = RelativeState { position: Vector3::x(), velocity: Vector3::zeros(), acceleration: Vector3::zeros() };
        let at = |t: f64| {
            let (r, v) = propagate_two_body(GM_EARTH, &c.position, &c.velocity, t).unwrap();
            let hill = ChiefState { position: r, velocity: v, ..c }.hill_frame().unwrap();
            let s = target.evaluate(t, &hill, &rest).unwrap();
            (s, s.hill_from_target.transpose() * hill.hill_from_eci.matrix())
        };
        let (s, tn) = at(0.0);
        let x_eci = tn.transpose().column(0).into_owned();
        assert!((x_eci - crate::astro::sun::sun_direction(epoch)).norm() < 1e-15);
        let w = frame_rate(|t| at(t).1, 0.0, 30.0);
        assert!((w - s.rates.omega).norm() <= 1e-6 * s.rates.omega.norm(), "{w} vs {}", s.rates.omega);
    }

    /// Each body axis can be pointed: the offset target's column of that
    /// axis (its Hill components) is the base target's +x, the frame stays a
    /// rotation, and the rates rotate with it.
    #[test]
    fn any_body_axis_can_point_at_the_chief() {
        let c = chief(0.0);
        let hill = c.hill_frame().unwrap();
        let hold = RelativeState {
            position: Vector3::new(10.0, -100.0, 5.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        let base = AttitudeTarget::PointAtChief.evaluate(0.0, &hill, &hold).unwrap();
        let toward_chief = -hold.position.normalize();
        for (axis, column, sign) in [
            (BodyAxis::PlusX, 0, 1.0),
            (BodyAxis::MinusX, 0, -1.0),
            (BodyAxis::PlusY, 1, 1.0),
            (BodyAxis::MinusY, 1, -1.0),
            (BodyAxis::PlusZ, 2, 1.0),
            (BodyAxis::MinusZ, 2, -1.0),
        ] {
            let offset = axis_onto_x(axis);
            assert!(
                (offset.determinant() - 1.0).abs() < 1e-15
                    && (offset * offset.transpose() - Matrix3::identity()).norm() < 1e-15
            );
            let target =
                AttitudeTarget::Offset { base: Box::new(AttitudeTarget::PointAtChief), target_from_base: offset };
            let s = target.evaluate(0.0, &hill, &hold).unwrap();
            let axis_in_hill = s.hill_from_target.column(column) * sign;
            assert!((axis_in_hill - toward_chief).norm() < 1e-15, "{axis:?}");
            assert!((s.hill_from_target * s.rates.omega - base.hill_from_target * base.rates.omega).norm() < 1e-18);
        }
    }
}
