//! The fundamental arguments of the nutation theory.
//!
//! IERS Conventions (2010), TN36, eq. (5.43) for the five luni-solar
//! (Delaunay) arguments, in arcseconds of TT Julian centuries `t` since J2000
//! (Simon et al. 1994), and eq. (5.44) for the planetary mean longitudes and
//! the general precession in longitude p_A, in radians (IERS Conventions 2003,
//! from Souchay et al. 1999 and Kinoshita & Souchay 1990). They are the order
//! of the columns of tables 5.2a–d: l, l′, F, D, Ω, L_Me … L_Ne, p_A.

use std::f64::consts::TAU;

/// Arcseconds to radians.
const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
/// Arcseconds in a full turn.
const TURN_ARCSEC: f64 = 1_296_000.0;

/// The 14 arguments at `t` TT Julian centuries since J2000, radians.
pub fn arguments(t: f64) -> [f64; 14] {
    // Horner in arcseconds, reduced modulo a turn before conversion.
    let delaunay = |c: [f64; 5]| ((c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))) % TURN_ARCSEC) * ARCSEC;
    let planet = |a: f64, b: f64| (a + b * t) % TAU;
    [
        delaunay([485_868.249_036, 1_717_915_923.217_8, 31.879_2, 0.051_635, -0.000_244_70]),
        delaunay([1_287_104.793_048, 129_596_581.048_1, -0.553_2, 0.000_136, -0.000_011_49]),
        delaunay([335_779.526_232, 1_739_527_262.847_8, -12.751_2, -0.001_037, 0.000_004_17]),
        delaunay([1_072_260.703_692, 1_602_961_601.209_0, -6.370_6, 0.006_593, -0.000_031_69]),
        delaunay([450_160.398_036, -6_962_890.543_1, 7.472_2, 0.007_702, -0.000_059_39]),
        planet(4.402_608_842, 2_608.790_314_157_4),
        planet(3.176_146_697, 1_021.328_554_621_1),
        planet(1.753_470_314, 628.307_584_999_1),
        planet(6.203_480_913, 334.061_242_670_0),
        planet(0.599_546_497, 52.969_096_264_1),
        planet(0.874_016_757, 21.329_910_496_0),
        planet(5.481_293_872, 7.478_159_856_7),
        planet(5.311_886_287, 3.813_303_563_8),
        (0.024_381_750 + 0.000_005_386_91 * t) * t,
    ]
}
