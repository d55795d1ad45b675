//! A low-precision analytic Moon: its geocentric position in the mean
//! equator and equinox of J2000 (≈ GCRF), from the truncated lunar theory
//! of Montenbruck & Gill, *Satellite Orbits* (2000), §3.3.2 (after Brown's
//! theory, the terms above ~1′ and ~100 km):
//!
//! ```text
//! T = (JD_TT − 2451545)/36525
//! L₀ = 218.31617° + 481267.88088° T − 1.3972° T   (mean longitude; the last
//!                                                  term takes it to J2000)
//! l  = 134.96292° + 477198.86753° T   (Moon's mean anomaly)
//! l′ = 357.52543° +  35999.04944° T   (Sun's mean anomaly)
//! F  =  93.27283° + 483202.01873° T   (argument of latitude)
//! D  = 297.85027° + 445267.11135° T   (elongation)
//! λ = L₀ + 22640″ sin l + 769″ sin 2l − 4586″ sin(l − 2D) + 2370″ sin 2D
//!        − 668″ sin l′ − 412″ sin 2F − 212″ sin(2l − 2D) − 206″ sin(l + l′ − 2D)
//!        + 192″ sin(l + 2D) − 165″ sin(l′ − 2D) + 148″ sin(l − l′) − 125″ sin D
//!        − 110″ sin(l + l′) − 55″ sin(2F − 2D)
//! β = 18520″ sin(F + λ − L₀ + 412″ sin 2F + 541″ sin l′) − 526″ sin(F − 2D)
//!        + 44″ sin(l + F − 2D) − 31″ sin(−l + F − 2D) − 25″ sin(−2l + F)
//!        − 23″ sin(l′ + F − 2D) + 21″ sin(−l + F) + 11″ sin(−l′ + F − 2D)
//! r = 385000 − 20905 cos l − 3699 cos(2D − l) − 2956 cos 2D − 570 cos 2l
//!        + 246 cos(2l − 2D) − 205 cos(l′ − 2D) − 171 cos(l + 2D)
//!        − 152 cos(l + l′ − 2D)   km
//! r_eq = R_x(−ε) r (cos λ cos β, sin λ cos β, sin β),  ε = 23.43929111°
//! ```
//!
//! Checked against JPL DE421 over 2000–2049 (`docs/validation.md`).

use super::ecliptic::to_equator;
use nalgebra::Vector3;

/// The geocentric Moon position at `tt_seconds_past_j2000`, m, J2000 axes.
pub fn moon_position(tt_seconds_past_j2000: f64) -> Vector3<f64> {
    let t = tt_seconds_past_j2000 / (86_400.0 * 36_525.0);
    let deg = std::f64::consts::PI / 180.0;
    let arcsec = deg / 3600.0;
    let l0 = (218.316_17 + 481_267.880_88 * t - 1.3972 * t) * deg;
    let l = (134.962_92 + 477_198.867_53 * t) * deg;
    let lp = (357.525_43 + 35_999.049_44 * t) * deg;
    let f = (93.272_83 + 483_202.018_73 * t) * deg;
    let d = (297.850_27 + 445_267.111_35 * t) * deg;
    let longitude = l0
        + arcsec
            * (22_640.0 * l.sin() + 769.0 * (2.0 * l).sin() - 4_586.0 * (l - 2.0 * d).sin()
                + 2_370.0 * (2.0 * d).sin()
                - 668.0 * lp.sin()
                - 412.0 * (2.0 * f).sin()
                - 212.0 * (2.0 * l - 2.0 * d).sin()
                - 206.0 * (l + lp - 2.0 * d).sin()
                + 192.0 * (l + 2.0 * d).sin()
                - 165.0 * (lp - 2.0 * d).sin()
                + 148.0 * (l - lp).sin()
                - 125.0 * d.sin()
                - 110.0 * (l + lp).sin()
                - 55.0 * (2.0 * f - 2.0 * d).sin());
    let latitude = arcsec
        * (18_520.0 * (f + longitude - l0 + arcsec * (412.0 * (2.0 * f).sin() + 541.0 * lp.sin())).sin()
            - 526.0 * (f - 2.0 * d).sin()
            + 44.0 * (l + f - 2.0 * d).sin()
            - 31.0 * (-l + f - 2.0 * d).sin()
            - 25.0 * (-2.0 * l + f).sin()
            - 23.0 * (lp + f - 2.0 * d).sin()
            + 21.0 * (-l + f).sin()
            + 11.0 * (-lp + f - 2.0 * d).sin());
    let distance_km = 385_000.0
        - 20_905.0 * l.cos()
        - 3_699.0 * (2.0 * d - l).cos()
        - 2_956.0 * (2.0 * d).cos()
        - 570.0 * (2.0 * l).cos()
        + 246.0 * (2.0 * l - 2.0 * d).cos()
        - 205.0 * (lp - 2.0 * d).cos()
        - 171.0 * (l + 2.0 * d).cos()
        - 152.0 * (l + lp - 2.0 * d).cos();
    let r = distance_km * 1e3;
    let (sl, cl) = longitude.sin_cos();
    let (sb, cb) = latitude.sin_cos();
    to_equator(&Vector3::new(r * cl * cb, r * sl * cb, r * sb))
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
        tt_seconds_past_j2000: f64,
        position_km: [f64; 3],
    }

    /// Against DE421 (tools/reference/gen_moon.py), 80 epochs 2000–2049:
    /// position within 500 km (issue #12's bound).
    #[test]
    fn matches_de421() {
        let text = include_str!("../../tests/data/moon_positions.json");
        let fixture: Fixture = serde_json::from_str(text).unwrap();
        let mut worst = 0.0f64;
        for c in &fixture.cases {
            let got = moon_position(c.tt_seconds_past_j2000) / 1e3;
            worst = worst.max((got - Vector3::from(c.position_km)).norm());
        }
        println!("worst Moon position error {worst:.1} km");
        assert!(worst < 500.0, "worst Moon position error {worst:.1} km");
    }
}
