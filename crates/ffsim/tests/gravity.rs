//! Zonal gravity J2..J6 (`env::gravity`) against Orekit.
//!
//! Fixture `tests/data/zonal_gravity.json`, made once by `tools/reference/gen_zonal_gravity.py`
//! (see `tools/reference/README.md`): 200 body-frame positions (r from 6578 km to 50 000 km; exact
//! poles, exact equator, colatitudes 1e-1..1e-15 rad, random directions), and for each truncation
//! degree N = 2..6 (order 0) of EGM96:
//!
//! * `orekit` (primary oracle): Orekit 13.1.9 `HolmesFeatherstoneAttractionModel.gradient`, which is
//!   the non-central acceleration only, `nonCentralPart` (potential) and `NewtonianAttraction` for the
//!   central term. Orekit's gradient is NaN exactly on the axis, so it is null for the 12 pole cases;
//! * `mpmath` (secondary, 50 digits rounded to double): the gradient of the explicit
//!   Legendre-polynomial potential, everywhere including the poles.
//!
//! Checks, for every case, degree and available reference:
//!
//! * non-central acceleration `zonal_acceleration(GM_EARTH, R_EARTH, &EGM96_ZONALS[..N-1], r)`:
//!   |Δa| ≤ 1e-13 · μ|J2|R²/r⁴ (the "J2 scale": |a_J2| is 1.5 to 3 times it; see
//!   `J2_SCALE_TOLERANCE`);
//! * full acceleration `Gravity::egm96_zonal(N).acceleration_at(r)`: |Δa| ≤ 1e-15 |a|;
//! * non-central potential `zonal_potential`: |ΔU| ≤ 1e-13 · μ|J2|R²/r³;
//!
//! plus the constants (μ, R equal to Orekit's, J_n = −C_n0 of Orekit's unnormalised provider) and the
//! coverage of the fixture. Run with `--nocapture` to see the error tables.

use ffsim::astro::constants::{GM_EARTH, R_EARTH};
use ffsim::env::gravity::{zonal_acceleration, zonal_potential, Gravity, EGM96_ZONALS};
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Non-central acceleration (and potential) error allowed, relative to the J2 scale μ|J2|R²/r⁴
/// (μ|J2|R²/r³ for the potential).
///
/// Both sides are sums of at most five terms dominated by J2, so each rounds to a few ulp of the
/// J2 term; |a_J2| ≤ 3 μ|J2|R²/r⁴. Orekit (Holmes–Featherstone, normalised recursion, spherical to
/// Cartesian conversion) is measured at 3.3e-15 of the scale against 50-digit mpmath, i.e. ~15 ulp.
/// 1e-13 leaves a factor 30 for our recursion, and is still 1e6 below the smallest J6 contribution
/// in the fixture (J6 (R/r)⁴ / J2 ≈ 1e-7 at 50 000 km), and 1e-10 of J2 itself, so a wrong
/// coefficient, sign, normalisation or degree index cannot pass.
const J2_SCALE_TOLERANCE: f64 = 1e-13;

/// Full acceleration error allowed, relative to |a|: about 4.5 ε. The central term dominates
/// (|a_J2|/|a| ≤ 1.6e-3) and both −μr/r³ evaluations round to ~1.5 ε (Orekit's measured against
/// mpmath: 1.5 ε), the reference sum is rounded once (0.5 ε), and the zonal part adds < 1e-3 of its
/// own 1e-13 budget.
const FULL_TOLERANCE: f64 = 1e-15;

#[derive(Deserialize)]
struct Fixture {
    packages: BTreeMap<String, String>,
    gravity_file: GravityFile,
    mu_m3_s2: f64,
    radius_m: f64,
    degrees: Vec<usize>,
    coefficients: Vec<Coefficient>,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct GravityFile {
    name: String,
    sha256: String,
}

#[derive(Deserialize)]
struct Coefficient {
    n: usize,
    orekit_unnormalized_c_n0: f64,
    orekit_unnormalized_c_n0_bits: String,
}

#[derive(Deserialize)]
struct Case {
    id: usize,
    class: String,
    note: Option<String>,
    position_m: [f64; 3],
    position_m_bits: [String; 3],
    orekit: BTreeMap<String, Values>,
    mpmath: BTreeMap<String, Values>,
}

#[derive(Deserialize)]
struct Values {
    acc_non_central: Option<[f64; 3]>,
    acc_non_central_bits: Option<[String; 3]>,
    acc_full: Option<[f64; 3]>,
    acc_full_bits: Option<[String; 3]>,
    potential_non_central: f64,
    potential_non_central_bits: String,
}

/// The stored bit pattern (exact), checked against the stored decimal. serde_json without its
/// `float_roundtrip` feature is not correctly rounded: it reads some of these decimals 2 ulp off,
/// which is why the fixture carries the bits. The check only guards against mismatched pairs.
fn exact(decimal: f64, bits: &str) -> f64 {
    let x = f64::from_bits(u64::from_str_radix(bits, 16).unwrap_or_else(|e| panic!("bad bits {bits}: {e}")));
    assert!(
        x == decimal || (x - decimal).abs() <= 8.0 * f64::EPSILON * x.abs(),
        "decimal {decimal:e} and bits {bits} ({x:e}) disagree"
    );
    x
}

fn exact3(decimal: &[f64; 3], bits: &[String; 3]) -> Vector3<f64> {
    Vector3::new(exact(decimal[0], &bits[0]), exact(decimal[1], &bits[1]), exact(decimal[2], &bits[2]))
}

struct Reference {
    acc_non_central: Option<Vector3<f64>>,
    acc_full: Option<Vector3<f64>>,
    potential_non_central: f64,
}

fn reference(v: &Values) -> Reference {
    let vector = |d: &Option<[f64; 3]>, b: &Option<[String; 3]>| match (d, b) {
        (Some(d), Some(b)) => Some(exact3(d, b)),
        (None, None) => None,
        _ => panic!("value and bits disagree on null"),
    };
    Reference {
        acc_non_central: vector(&v.acc_non_central, &v.acc_non_central_bits),
        acc_full: vector(&v.acc_full, &v.acc_full_bits),
        potential_non_central: exact(v.potential_non_central, &v.potential_non_central_bits),
    }
}

fn load() -> Fixture {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("data").join("zonal_gravity.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("cannot parse {}: {e}", path.display()))
}

/// Worst error of one (reference, degree, quantity), and the case where it occurs.
#[derive(Default, Clone)]
struct Worst {
    error: f64,
    case: String,
    count: usize,
}

#[derive(Default)]
struct Report {
    failures: Vec<String>,
    /// (reference, quantity, degree) → worst
    worst: BTreeMap<(String, String, usize), Worst>,
}

impl Report {
    fn check(&mut self, source: &str, quantity: &str, degree: usize, case: &Case, error: f64, tolerance: f64) {
        let label =
            format!("#{} {}{}", case.id, case.class, case.note.as_ref().map(|n| format!(" ({n})")).unwrap_or_default());
        let w = self.worst.entry((source.to_string(), quantity.to_string(), degree)).or_default();
        w.count += 1;
        if error > w.error || w.case.is_empty() {
            w.error = w.error.max(error);
            w.case = label.clone();
        }
        if error.is_nan() || error > tolerance {
            self.failures.push(format!(
                "{source} {quantity} N={degree} case {label} r = {:?}: error {error:.3e} > tolerance {tolerance:.1e}",
                case.position_m
            ));
        }
    }

    fn print(&self, title: &str) {
        println!("{title}");
        println!("  {:<8} {:<34} {:>2} {:>5} {:>11}  worst case", "vs", "quantity", "N", "cases", "max error");
        for ((source, quantity, degree), w) in &self.worst {
            println!("  {source:<8} {quantity:<34} {degree:>2} {:>5} {:>11.3e}  {}", w.count, w.error, w.case);
        }
    }

    fn assert_clean(&self) {
        assert!(self.failures.is_empty(), "{} failures:\n{}", self.failures.len(), self.failures.join("\n"));
    }
}

#[test]
fn constants_match_orekit_and_the_gravity_file() {
    let f = load();
    println!(
        "fixture packages: {:?}; gravity file {} (sha256 {})",
        f.packages, f.gravity_file.name, f.gravity_file.sha256
    );
    assert_eq!(f.mu_m3_s2, GM_EARTH, "Orekit's mu (file header) vs GM_EARTH");
    assert_eq!(f.radius_m, R_EARTH, "Orekit's ae (file header) vs R_EARTH");
    assert_eq!(f.degrees, vec![2, 3, 4, 5, 6]);
    assert_eq!(f.coefficients.len(), EGM96_ZONALS.len());
    for c in &f.coefficients {
        let orekit_j = -exact(c.orekit_unnormalized_c_n0, &c.orekit_unnormalized_c_n0_bits);
        let ours = EGM96_ZONALS[c.n - 2];
        println!(
            "J{}: ffsim {ours:e}, -Orekit unnormalised C_n0 {orekit_j:e}, bit-identical {}",
            c.n,
            ours == orekit_j
        );
        assert!((ours - orekit_j).abs() <= f64::EPSILON * orekit_j.abs(), "J{}: {ours:e} vs {orekit_j:e}", c.n);
    }
}

#[test]
fn fixture_covers_poles_equator_near_poles_and_the_radius_range() {
    let f = load();
    assert_eq!(f.cases.len(), 200);
    let mut count: BTreeMap<&str, usize> = BTreeMap::new();
    let (mut r_min, mut r_max) = (f64::INFINITY, 0.0_f64);
    let (mut north, mut south) = (0, 0);
    for c in &f.cases {
        *count.entry(c.class.as_str()).or_default() += 1;
        let r = exact3(&c.position_m, &c.position_m_bits);
        let on_axis = r.x == 0.0 && r.y == 0.0;
        assert_eq!(on_axis, c.class == "pole", "case #{}", c.id);
        if on_axis {
            if r.z > 0.0 {
                north += 1
            } else {
                south += 1
            }
        }
        if c.class == "equator" {
            assert_eq!(r.z, 0.0, "case #{}", c.id);
        }
        r_min = r_min.min(r.norm());
        r_max = r_max.max(r.norm());
        for n in &f.degrees {
            // Orekit has no acceleration exactly on the axis (NaN there), everywhere else it has.
            let o = &c.orekit[&n.to_string()];
            assert_eq!(o.acc_non_central.is_none(), on_axis, "case #{}", c.id);
            assert_eq!(o.acc_full.is_none(), on_axis, "case #{}", c.id);
            assert!(c.mpmath[&n.to_string()].acc_non_central.is_some());
        }
    }
    println!("classes {count:?}, r from {r_min} m to {r_max} m, poles N {north} S {south}");
    assert!(north >= 1 && south >= 1 && count["equator"] >= 1 && count["near_pole"] >= 1);
    assert!((r_min - 6_578_000.0).abs() < 1e-6 && (r_max - 50_000_000.0).abs() < 1e-3);
}

#[test]
fn zonal_gravity_matches_orekit() {
    let f = load();
    let mut report = Report::default();
    // The fixture's own references against each other: Orekit's round-off, for scale.
    let mut oracle = Report::default();
    for c in &f.cases {
        let r = exact3(&c.position_m, &c.position_m_bits);
        let rn = r.norm();
        let j2_scale = GM_EARTH * EGM96_ZONALS[0].abs() * (R_EARTH / rn).powi(2) / (rn * rn);
        let j2_potential_scale = j2_scale * rn;
        for &n in &f.degrees {
            let zonals = &EGM96_ZONALS[..n - 1];
            let non_central = zonal_acceleration(GM_EARTH, R_EARTH, zonals, &r);
            let full =
                Gravity::egm96_zonal(n).expect("degree 2..6").acceleration_at(&r, &ffsim::env::Ephemerides::NONE);
            let potential = zonal_potential(GM_EARTH, R_EARTH, zonals, &r);
            let key = n.to_string();
            let orekit = reference(&c.orekit[&key]);
            let mpmath = reference(&c.mpmath[&key]);
            for (source, reference) in [("orekit", &orekit), ("mpmath", &mpmath)] {
                if let Some(a) = reference.acc_non_central {
                    let e = (non_central - a).norm() / j2_scale;
                    report.check(source, "acc non-central / (mu J2 R^2/r^4)", n, c, e, J2_SCALE_TOLERANCE);
                }
                if let Some(a) = reference.acc_full {
                    let e = (full - a).norm() / a.norm();
                    report.check(source, "acc full / |a|", n, c, e, FULL_TOLERANCE);
                }
                let e = (potential - reference.potential_non_central).abs() / j2_potential_scale;
                report.check(source, "potential / (mu J2 R^2/r^3)", n, c, e, J2_SCALE_TOLERANCE);
            }
            if let (Some(o), Some(m)) = (orekit.acc_non_central, mpmath.acc_non_central) {
                let e = (o - m).norm() / j2_scale;
                oracle.check("orekit", "acc non-central / (mu J2 R^2/r^4)", n, c, e, J2_SCALE_TOLERANCE);
                let (o, m) = (orekit.acc_full.unwrap(), mpmath.acc_full.unwrap());
                oracle.check("orekit", "acc full / |a|", n, c, (o - m).norm() / m.norm(), FULL_TOLERANCE);
            }
            let e = (orekit.potential_non_central - mpmath.potential_non_central).abs() / j2_potential_scale;
            oracle.check("orekit", "potential / (mu J2 R^2/r^3)", n, c, e, J2_SCALE_TOLERANCE);
        }
    }
    report.print(&format!(
        "ffsim zonal gravity vs references (tolerances: non-central {J2_SCALE_TOLERANCE:e} of the J2 scale, \
         full {FULL_TOLERANCE:e} relative; orekit has no acceleration at the 12 exact poles)"
    ));
    oracle.print("fixture self-consistency: Orekit vs mpmath (mpmath as truth)");
    oracle.assert_clean();
    report.assert_clean();
}
