//! Full spherical-harmonic gravity in Pines' singularity-free form, fully
//! normalised.
//!
//! The potential (Earth-fixed frame, geodesy convention without the
//! Condon–Shortley phase):
//!
//! ```text
//! U = (μ/r) Σ_n Σ_m (R/r)^n P̄_nm(sin φ) (C̄_nm cos mλ + S̄_nm sin mλ)
//! ```
//!
//! Pines (1973, *Uniform representation of the gravitational potential and
//! its derivatives*, AIAA J. 11(11)) writes it in the direction cosines
//! s = x/r, t = y/r, u = z/r: with the derived Legendre functions
//! A_nm(u) = dᵐP_n/duᵐ, `P_nm = (1−u²)^{m/2} A_nm` and
//! `(1−u²)^{m/2} e^{imλ} = (s + i t)^m = r_m + i i_m`, so
//!
//! ```text
//! U = Σ_n Σ_m K_n r Ā_nm D̄_nm,   K_n = μ Rⁿ / r^{n+2},
//! D̄_nm = C̄ r_m + S̄ i_m,  Ē_nm = C̄ r_{m−1} + S̄ i_{m−1},  F̄_nm = S̄ r_{m−1} − C̄ i_{m−1}
//! ```
//!
//! and, from ∂r_m/∂s = m r_{m−1}, ∂i_m/∂s = m i_{m−1}, ∂r_m/∂t = −m i_{m−1},
//! ∂i_m/∂t = m r_{m−1}, ∂A_nm/∂u = A_{n,m+1} and s·mĒ + t·mF̄ = mD̄
//! (Lundberg & Schutz 1988, *Recursion formulas of Legendre functions for use
//! with nonsingular geopotential models*, JGCD 11(1); Spencer 2014, NASA
//! CR-2014-218207, derive the same four sums):
//!
//! ```text
//! g₁ = Σ K_n m Ā_nm Ē_nm,   g₂ = Σ K_n m Ā_nm F̄_nm,   g₃ = Σ K_n ν_nm Ā_{n,m+1} D̄_nm,
//! g₄ = −Σ K_n [(n+m+1) Ā_nm + u ν_nm Ā_{n,m+1}] D̄_nm,
//! a  = (g₁ + s g₄, g₂ + t g₄, g₃ + u g₄)
//! ```
//!
//! with ν_nm = N_nm/N_{n,m+1} (= √((n−m)(n+m+1)), and √(n(n+1)/2) for m = 0)
//! carrying the normalisation N_nm = √((2−δ_m0)(2n+1)(n−m)!/(n+m)!) across
//! orders. Nothing divides by cos φ, so the poles are regular. The normalised
//! derived functions follow
//!
//! ```text
//! Ā_nn = √((1+δ_n1)(2n+1)/(2n)) Ā_{n−1,n−1},   Ā_00 = 1,
//! Ā_nm = u α_nm Ā_{n−1,m} − β_nm Ā_{n−2,m},
//! α_nm = √((2n+1)(2n−1)/((n−m)(n+m))),   β_nm = √((2n+1)(n+m−1)(n−m−1)/((2n−3)(n+m)(n−m)))
//! ```
//!
//! (the unnormalised `(n−m)A_nm = (2n−1)uA_{n−1,m} − (n+m−1)A_{n−2,m}` scaled by
//! N_nm). The factors are tabulated at construction, order by order; an
//! evaluation walks the orders m = 0..M keeping two columns (m and m+1) on
//! the stack, so it allocates nothing. Within one order r_m, i_m, r_{m−1},
//! i_{m−1} are common factors, so each order first sums its degrees (six
//! running sums, about a dozen flops per term) and multiplies once. Ā_nm grows like √((n+m)!/(n−m)!)/(2^m m!) at the pole
//! (about 1e23 at n = 120, m = 60), far from overflow below degree
//! [`MAX_HARMONIC_DEGREE`].
//!
//! Only degrees n ≥ 2 are summed: the central term μ/r² is added by the
//! caller in its well-conditioned form, and the degree-1 terms vanish in a
//! frame centred at the centre of mass.

use super::gfc::{triangle, Coefficients};
use nalgebra::Vector3;

/// Highest degree an evaluation supports (stack buffers are this long).
pub const MAX_HARMONIC_DEGREE: usize = 120;
/// Fields below this degree walk with short stack buffers.
const SMALL_DEGREE: usize = 40;

/// A spherical-harmonic field truncated to degree N and order M ≤ N, with its
/// recursion factors laid out order by order (the evaluation's walk order).
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicField {
    gm: f64,
    radius: f64,
    degree: usize,
    order: usize,
    /// Lowest degree summed (2 for gravity, 1 for a magnetic potential).
    lowest_degree: usize,
    /// α_n0, β_n0 of column 0, by n.
    first_column: Vec<[f64; 2]>,
    /// Ā_nn / Ā_{n−1,n−1}, by n.
    diagonal: Vec<f64>,
    /// For m = 0..=M, n = m..=N in that order: the term's data.
    terms: Vec<TermData>,
}

/// What the walk needs of term (n, m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TermData {
    c: f64,
    s: f64,
    /// ν_nm C̄_nm and ν_nm S̄_nm, ν_nm = N_nm / N_{n,m+1}.
    c_nu: f64,
    s_nu: f64,
    /// α and β of column m+1 at degree n (for the next column's recursion).
    alpha_next: f64,
    beta_next: f64,
}

/// Why a field cannot be truncated as asked.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TruncationError {
    /// Order above degree.
    #[error("order {order} exceeds degree {degree}")]
    OrderAboveDegree {
        /// Degree asked.
        degree: usize,
        /// Order asked.
        order: usize,
    },
    /// Degree beyond the coefficients (or the evaluator).
    #[error("degree {degree} exceeds the field's maximum {available}")]
    DegreeTooHigh {
        /// Degree asked.
        degree: usize,
        /// The most available.
        available: usize,
    },
}

/// The recursion factors α_nm, β_nm (zero where the recursion does not reach).
fn alpha_beta(n: usize, m: usize) -> [f64; 2] {
    let (nf, mf) = (n as f64, m as f64);
    if n <= m {
        return [0.0, 0.0];
    }
    let alpha = ((2.0 * nf + 1.0) * (2.0 * nf - 1.0) / ((nf - mf) * (nf + mf))).sqrt();
    let beta = if n >= m + 2 {
        ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0) / ((2.0 * nf - 3.0) * (nf + mf) * (nf - mf))).sqrt()
    } else {
        0.0
    };
    [alpha, beta]
}

impl HarmonicField {
    /// `coefficients` truncated to `degree` × `order`.
    pub fn new(coefficients: &Coefficients, degree: usize, order: usize) -> Result<Self, TruncationError> {
        if order > degree {
            return Err(TruncationError::OrderAboveDegree { degree, order });
        }
        let available = coefficients.max_degree.min(MAX_HARMONIC_DEGREE);
        if degree > available {
            return Err(TruncationError::DegreeTooHigh { degree, available });
        }
        let first_column = (0..=degree).map(|n| alpha_beta(n, 0)).collect();
        let diagonal = (0..=degree + 1)
            .map(|n| {
                let nf = n as f64;
                match n {
                    0 => 1.0,
                    1 => (2.0 * 3.0 / 2.0f64).sqrt(),
                    _ => ((2.0 * nf + 1.0) / (2.0 * nf)).sqrt(),
                }
            })
            .collect();
        let mut terms = Vec::with_capacity(triangle(degree, degree) + 1);
        for m in 0..=order {
            for n in m..=degree {
                let ratio = ((n - m) * (n + m + 1)) as f64;
                let nu = if m == 0 { (ratio / 2.0).sqrt() } else { ratio.sqrt() };
                let [alpha_next, beta_next] = alpha_beta(n, m + 1);
                let (c, s) = (coefficients.c(n, m), coefficients.s(n, m));
                terms.push(TermData { c, s, c_nu: nu * c, s_nu: nu * s, alpha_next, beta_next });
            }
        }
        Ok(Self {
            gm: coefficients.gm,
            radius: coefficients.radius,
            degree,
            order,
            lowest_degree: 2,
            first_column,
            diagonal,
            terms,
        })
    }

    /// The same field summed from degree `lowest` (≥ 1) instead of 2: for
    /// potentials whose degree-1 terms are physical (a magnetic dipole).
    pub fn from_degree(mut self, lowest: usize) -> Self {
        self.lowest_degree = lowest.max(1);
        self
    }

    /// The field `(1 − w) a + w b` of two fields of one truncation (a
    /// potential linear in its coefficients: IGRF between its epochs).
    pub(crate) fn blend(a: &Self, b: &Self, w: f64) -> Self {
        let mut out = a.clone();
        for (t, (p, q)) in out.terms.iter_mut().zip(a.terms.iter().zip(&b.terms)) {
            t.c = p.c + w * (q.c - p.c);
            t.s = p.s + w * (q.s - p.s);
            t.c_nu = p.c_nu + w * (q.c_nu - p.c_nu);
            t.s_nu = p.s_nu + w * (q.s_nu - p.s_nu);
        }
        out
    }

    /// GM of the field, m³/s².
    pub fn gm(&self) -> f64 {
        self.gm
    }

    /// Reference radius, m.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// (degree, order) of the truncation.
    pub fn truncation(&self) -> (usize, usize) {
        (self.degree, self.order)
    }

    /// The non-central acceleration (degrees 2..N, or from
    /// [`Self::from_degree`]) at `position` (Earth-fixed, m), m/s².
    pub fn acceleration(&self, position: &Vector3<f64>) -> Vector3<f64> {
        let (mut g1, mut g2, mut g3, mut g4) = (0.0, 0.0, 0.0, 0.0);
        let u = self.walk(position, |m, sums, x| {
            let mf = m as f64;
            g1 += mf * (sums.a_c * x.re_prev + sums.a_s * x.im_prev);
            g2 += mf * (sums.a_s * x.re_prev - sums.a_c * x.im_prev);
            g3 += sums.b_c * x.re_m + sums.b_s * x.im_m;
            g4 -= sums.g_c * x.re_m + sums.g_s * x.im_m;
        });
        Vector3::new(g1 + u.x * g4, g2 + u.y * g4, g3 + u.z * g4)
    }

    /// The non-central potential (degrees 2..N) at `position` (Earth-fixed, m), m²/s²
    /// (sign convention a = +∇U).
    pub fn potential(&self, position: &Vector3<f64>) -> f64 {
        let r = position.norm();
        let mut sum = 0.0;
        self.walk(position, |_, sums, x| sum += r * (sums.a_c * x.re_m + sums.a_s * x.im_m));
        sum
    }

    /// Walk the orders m = 0..=M; for each, sum over the degrees n the
    /// factors of r_m, i_m (and of r_{m−1}, i_{m−1}) that the four Pines
    /// sums and the potential share, and hand them to `visit`. Returns the
    /// direction cosines (s, t, u).
    fn walk(&self, position: &Vector3<f64>, visit: impl FnMut(usize, &OrderSums, &Harmonics)) -> Vector3<f64> {
        // Stack buffers sized for the field: a 20×20 field need not clear
        // the 120-degree ones at every call.
        if self.degree < SMALL_DEGREE {
            self.walk_with::<{ SMALL_DEGREE + 2 }>(position, visit)
        } else {
            self.walk_with::<{ MAX_HARMONIC_DEGREE + 2 }>(position, visit)
        }
    }

    /// [`Self::walk`] with buffers of `B` ≥ degree + 2 entries.
    fn walk_with<const B: usize>(
        &self,
        position: &Vector3<f64>,
        mut visit: impl FnMut(usize, &OrderSums, &Harmonics),
    ) -> Vector3<f64> {
        let r = position.norm();
        let unit = position / r;
        let u = unit.z;
        let big_n = self.degree;
        // K_n = μ Rⁿ / r^{n+2}.
        let mut k = [0.0; B];
        let mut nk = [0.0; B];
        let ratio = self.radius / r;
        k[0] = self.gm / (r * r);
        for n in 1..=big_n {
            k[n] = k[n - 1] * ratio;
            nk[n] = n as f64 * k[n];
        }
        // Column 0 of Ā, then each next column from its diagonal.
        // Two columns used in turn (swapping references, not copying arrays).
        let mut buffers = [[0.0; B]; 2];
        let (first_half, second_half) = buffers.split_at_mut(1);
        let (mut column, mut next) = (&mut first_half[0], &mut second_half[0]);
        column[0] = 1.0;
        for n in 1..=big_n {
            let [alpha, beta] = self.first_column[n];
            column[n] = u * alpha * column[n - 1] - if n >= 2 { beta * column[n - 2] } else { 0.0 };
        }
        let mut x = Harmonics { re_m: 1.0, im_m: 0.0, re_prev: 0.0, im_prev: 0.0 };
        let mut start = 0;
        for m in 0..=self.order {
            let count = big_n + 1 - m;
            let terms = &self.terms[start..start + count];
            start += count;
            // Ā_{n,m+1} for n = m+1..N from its diagonal, computed in the
            // same pass as order m's sums (the recursion's latency chain and
            // the sums' then overlap).
            next[m] = 0.0;
            if m < big_n {
                next[m + 1] = column[m] * self.diagonal[m + 1];
            }
            let mut sums = OrderSums::default();
            let (mut h_c, mut h_s) = (0.0, 0.0);
            let (mut below, mut below2) = (next[(m + 1).min(B - 1)], 0.0);
            let first = m.max(self.lowest_degree);
            for (offset, t) in terms.iter().enumerate() {
                let n = m + offset;
                if offset >= 2 {
                    let value = u * t.alpha_next * below - t.beta_next * below2;
                    next[n] = value;
                    (below2, below) = (below, value);
                }
                if n < first {
                    continue;
                }
                let (kn, a, b) = (k[n], column[n], next[n]);
                let (ka, nka, kb) = (kn * a, nk[n] * a, kn * b);
                sums.a_c += ka * t.c;
                sums.a_s += ka * t.s;
                h_c += nka * t.c;
                h_s += nka * t.s;
                sums.b_c += kb * t.c_nu;
                sums.b_s += kb * t.s_nu;
            }
            // Σ n K_n Ā C̄ (h) with (m+1)Σ K_n Ā C̄ and u Σ K_n ν Ā' C̄ makes the
            // g₄ sum Σ K_n [(n+m+1)Ā + uνĀ'] C̄ (and likewise S̄).
            let m1 = (m + 1) as f64;
            sums.g_c = h_c + m1 * sums.a_c + u * sums.b_c;
            sums.g_s = h_s + m1 * sums.a_s + u * sums.b_s;
            visit(m, &sums, &x);
            std::mem::swap(&mut column, &mut next);
            (x.re_prev, x.im_prev) = (x.re_m, x.im_m);
            (x.re_m, x.im_m) = (unit.x * x.re_m - unit.y * x.im_m, unit.x * x.im_m + unit.y * x.re_m);
        }
        unit
    }
}

/// The sums over n of one order m: Σ K_n Ā_nm (C̄, S̄), Σ K_n ν_nm Ā_{n,m+1}
/// (C̄, S̄) and Σ K_n [(n+m+1)Ā_nm + u ν_nm Ā_{n,m+1}] (C̄, S̄).
#[derive(Debug, Default)]
struct OrderSums {
    a_c: f64,
    a_s: f64,
    b_c: f64,
    b_s: f64,
    g_c: f64,
    g_s: f64,
}

/// r_m + i i_m = (s + i t)^m and the previous order's.
#[derive(Debug)]
struct Harmonics {
    re_m: f64,
    im_m: f64,
    re_prev: f64,
    im_prev: f64,
}

#[cfg(test)]
mod tests {
    use super::super::gfc::ShippedField;
    use super::super::{zonal_acceleration, EGM96_ZONALS};
    use super::*;

    fn egm96(degree: usize, order: usize) -> HarmonicField {
        HarmonicField::new(ShippedField::Egm96.coefficients(), degree, order).unwrap()
    }

    #[test]
    fn zonal_truncation_equals_the_closed_form() {
        let field = egm96(6, 0);
        for p in [Vector3::new(7.0e6, -1.2e6, 2.5e6), Vector3::new(0.0, 0.0, 7.1e6), Vector3::new(-3e6, 4e6, -6.3e6)] {
            let a = field.acceleration(&p);
            let b = zonal_acceleration(field.gm(), field.radius(), &EGM96_ZONALS, &p);
            assert!((a - b).norm() <= 1e-13 * b.norm(), "{a} vs {b}");
        }
    }

    #[test]
    fn acceleration_is_the_gradient_of_the_potential() {
        // Central differences of U at degree 120, including next to the pole.
        let field = egm96(120, 120);
        for p in [Vector3::new(6.9e6, 1.1e6, -0.8e6), Vector3::new(1e-3, -2e-3, 6.8e6), Vector3::new(-2e6, -5e6, 3.9e6)]
        {
            let a = field.acceleration(&p);
            let h = 1.0;
            let grad = Vector3::from_fn(|i, _| {
                let mut e = Vector3::zeros();
                e[i] = h;
                (field.potential(&(p + e)) - field.potential(&(p - e))) / (2.0 * h)
            });
            assert!((a - grad).norm() <= 2e-7 * a.norm(), "{p}: {a} vs {grad}");
        }
    }

    #[test]
    fn the_pole_is_regular() {
        let field = egm96(120, 120);
        let at_pole = field.acceleration(&Vector3::new(0.0, 0.0, 6.9e6));
        let near = field.acceleration(&Vector3::new(1e-7 * 6.9e6, 0.0, 6.9e6));
        assert!(at_pole.iter().all(|x| x.is_finite()));
        assert!((at_pole - near).norm() <= 1e-6 * at_pole.norm(), "{at_pole} vs {near}");
    }

    #[test]
    fn egm96_matches_satkit_and_a_50_digit_reference() {
        // tools/reference/gen_gravity.py: mpmath at 50 digits (satkit 0.24.1
        // agrees to 8 ulp of |a|), 20×20, 8×4, J2 only and 120×120, exact
        // poles, points 1e-12 rad from them, the equator, 6 500–45 000 km.
        let fixture: serde_json::Value =
            serde_json::from_str(include_str!("../../../tests/data/gravity_egm96.json")).unwrap();
        let vector =
            |v: &serde_json::Value| Vector3::from_iterator(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()));
        let mut worst: f64 = 0.0;
        let mut poles = 0;
        for case in fixture["cases"].as_array().unwrap() {
            let (n, m) = (case["degree"].as_u64().unwrap() as usize, case["order"].as_u64().unwrap() as usize);
            let p = vector(&case["r_ecef"]);
            let want = vector(&case["a_noncentral"]);
            let got = egm96(n, m).acceleration(&p);
            let error = (got - want).norm() / want.norm();
            assert!(error <= 1e-9, "{n}×{m} at {p}: {error:e}");
            worst = worst.max(error);
            poles += usize::from(case["class"] == "pole");
        }
        assert!(poles >= 4, "the fixture has exact poles");
        eprintln!("worst relative error of the non-central part: {worst:e}");
        assert!(worst <= 1e-12, "{worst:e}");
    }

    #[test]
    fn truncation_is_checked() {
        let c = ShippedField::Jgm3.coefficients();
        assert_eq!(HarmonicField::new(c, 4, 5).unwrap_err(), TruncationError::OrderAboveDegree { degree: 4, order: 5 });
        assert_eq!(
            HarmonicField::new(c, 71, 0).unwrap_err(),
            TruncationError::DegreeTooHigh { degree: 71, available: 70 }
        );
    }
}
