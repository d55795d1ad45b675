//! The fraction of the Sun's disc a spacecraft sees past the Earth: the
//! shadow function ν (1 sunlit, 0 umbra), for radiation pressure and power
//! (DESIGN §5).
//!
//! **Conical** (Montenbruck & Gill, *Satellite Orbits*, 2000, §3.4.2): seen
//! from the spacecraft at r, the Sun's disc of apparent radius
//! a = asin(R_☉/|s − r|) and the Earth's of b = asin(R_⊕/|r|), their
//! centres c = acos(−r·(s − r)/(|r||s − r|)) apart:
//!
//! ```text
//! c ≥ a + b: ν = 1;   c < b − a: ν = 0;   c < a − b: ν = 1 − b²/a² (annular)
//! otherwise ν = 1 − A/(πa²),  A = a² acos(x/a) + b² acos((c − x)/b) − c y,
//!           x = (c² + a² − b²)/(2c),  y = √(a² − x²)
//! ```
//!
//! (the two discs taken as plane circles of those angular radii).
//! **Cylindrical**: ν = 0 where the spacecraft is behind the Earth
//! (r·ŝ < 0) within R_⊕ of the Earth–Sun line, else 1 (no penumbra).

use nalgebra::Vector3;

/// The Sun's radius, m (IAU 2015 nominal).
pub const SUN_RADIUS_M: f64 = 6.957e8;

/// Which shadow model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShadowModel {
    Conical,
    Cylindrical,
}

/// ν for the spacecraft at `r` and the Sun at `sun` (both geocentric, same
/// axes, m), an Earth of `earth_radius_m` and a Sun of `sun_radius_m`.
pub fn shadow(model: ShadowModel, r: &Vector3<f64>, sun: &Vector3<f64>, earth_radius_m: f64, sun_radius_m: f64) -> f64 {
    match model {
        ShadowModel::Conical => conical(r, sun, earth_radius_m, sun_radius_m),
        ShadowModel::Cylindrical => cylindrical(r, sun, earth_radius_m),
    }
}

fn conical(r: &Vector3<f64>, sun: &Vector3<f64>, earth_radius_m: f64, sun_radius_m: f64) -> f64 {
    let d = sun - r;
    let (nr, nd) = (r.norm(), d.norm());
    let a = (sun_radius_m / nd).min(1.0).asin();
    let b = (earth_radius_m / nr).min(1.0).asin();
    // The separation from its sine and cosine (exact near 0 and π).
    let c = r.cross(&d).norm().atan2(-r.dot(&d));
    if c >= a + b {
        1.0
    } else if c < b - a {
        0.0
    } else if c < a - b {
        1.0 - (b * b) / (a * a)
    } else {
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = (a * a - x * x).max(0.0).sqrt();
        let area = a * a * (x / a).clamp(-1.0, 1.0).acos() + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos() - c * y;
        (1.0 - area / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
    }
}

fn cylindrical(r: &Vector3<f64>, sun: &Vector3<f64>, earth_radius_m: f64) -> f64 {
    let u = sun.normalize();
    let along = r.dot(&u);
    if along < 0.0 && (r - u * along).norm() < earth_radius_m {
        0.0
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Deserialize)]
    struct Fixture {
        cases: Vec<Case>,
    }

    #[derive(Deserialize)]
    struct Case {
        r_gcrf: [f64; 3],
        sun_gcrf: [f64; 3],
        earth_radius: f64,
        sun_radius: f64,
        conical: f64,
        cylindrical: f64,
    }

    /// Against Montenbruck & Gill's formula in 50-digit arithmetic
    /// (tools/reference/gen_shadow.py), 400 geometries across umbra,
    /// penumbra, annular and sunlit: within 1e-8 (issue #12).
    #[test]
    fn matches_the_reference_formula() {
        let text = include_str!("../../tests/data/shadow.json");
        let fixture: Fixture = serde_json::from_str(text).unwrap();
        let mut worst = 0.0f64;
        for c in &fixture.cases {
            let (r, s) = (Vector3::from(c.r_gcrf), Vector3::from(c.sun_gcrf));
            let nu = shadow(ShadowModel::Conical, &r, &s, c.earth_radius, c.sun_radius);
            worst = worst.max((nu - c.conical).abs());
            assert_eq!(shadow(ShadowModel::Cylindrical, &r, &s, c.earth_radius, c.sun_radius), c.cylindrical);
        }
        println!("worst conical error {worst:e}");
        assert!(worst <= 1e-8, "worst {worst:e}");
    }

    /// Against Basilisk 2.12.1's `eclipse` module (tools/reference/gen_shadow_bsk.py)
    /// on the same 400 geometries with Basilisk's radii (R⊕ 6 378 136.6 m,
    /// R☉ 695 000 km; the small-body cases with their own radius): within
    /// 1e-8 (issue #12). Basilisk evaluates the same two-disc formula in
    /// double precision; it and ours each lose ~1e-10 to rounding where the
    /// Earth's disc is far larger than the Sun's.
    #[test]
    fn matches_basilisk_eclipse() {
        let fixture: serde_json::Value =
            serde_json::from_str(include_str!("../../tests/data/shadow_bsk.json")).unwrap();
        let sun_radius = fixture["sun_radius"].as_f64().unwrap();
        let vector =
            |v: &serde_json::Value| Vector3::from_iterator(v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()));
        let mut worst = 0.0f64;
        let cases = fixture["cases"].as_array().unwrap();
        for c in cases {
            let (r, s) = (vector(&c["r_gcrf"]), vector(&c["sun_gcrf"]));
            let nu = shadow(ShadowModel::Conical, &r, &s, c["earth_radius"].as_f64().unwrap(), sun_radius);
            worst = worst.max((nu - c["nu_bsk"].as_f64().unwrap()).abs());
        }
        println!("worst difference from Basilisk {worst:e}");
        assert_eq!(cases.len(), 400);
        assert!(worst <= 1e-8, "worst {worst:e}");
    }

    /// The penumbral fraction against a direct count of the Sun's disc
    /// (a 1000 × 1000 grid of its apparent disc, the points outside the
    /// Earth's): the geometry, independent of the area formula.
    #[test]
    fn the_penumbra_is_the_visible_part_of_the_disc() {
        let (a, b) = (0.004_65f64, 0.012f64);
        // Spacecraft at the origin looking along +x: Earth's centre at angle
        // 0, the Sun's at c; build r and s for those angles.
        for c in [b - a + 1e-4, b, b + a - 1e-4] {
            let r = Vector3::new(-1.0, 0.0, 0.0) * (6.378e6 / b.sin());
            let dir = Vector3::new(c.cos(), c.sin(), 0.0);
            let sun = r + dir * (6.957e8 / a.sin());
            let nu = shadow(ShadowModel::Conical, &r, &sun, 6.378e6, 6.957e8);
            let n = 1000;
            let (mut inside, mut visible) = (0u64, 0u64);
            for i in 0..n {
                for j in 0..n {
                    let (u, v) = ((i as f64 + 0.5) / n as f64 * 2.0 - 1.0, (j as f64 + 0.5) / n as f64 * 2.0 - 1.0);
                    if u * u + v * v > 1.0 {
                        continue;
                    }
                    inside += 1;
                    let (px, py) = (c + a * u, a * v);
                    if px * px + py * py > b * b {
                        visible += 1;
                    }
                }
            }
            let counted = visible as f64 / inside as f64;
            assert!((nu - counted).abs() < 2e-3, "c = {c}: {nu} vs {counted}");
        }
    }
}
