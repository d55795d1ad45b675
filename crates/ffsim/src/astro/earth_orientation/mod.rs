//! GCRF → ITRF: the CIO-based transformation of the IERS Conventions (2010).
//!
//! `[ITRS] = W(t) · R₃(θ) · [C(X, Y, s)] · [GCRS]` (TN36 eq. 5.1 inverted;
//! ERFA `c2t06a`):
//!
//! - C = R₃(−(E + s)) R₂(d) R₃(E), with E = atan2(Y, X) and
//!   d = atan(√((X² + Y²)/(1 − X² − Y²))): the CIP X, Y and the CIO locator
//!   s from the IAU 2006/2000A series ([`cip`]);
//! - θ = 2π(0.779 057 273 264 0 + 1.002 737 811 911 354 48 T_u), T_u = JD(UT1) −
//!   2 451 545.0, the Earth rotation angle (TN36 eq. 5.15);
//! - W = R₁(−y_p) R₂(−x_p) R₃(s′), s′ = −47 µas · t, polar motion (eq. 5.3).
//!
//! R₁,₂,₃ are frame rotations ([`crate::astro::rotation::rotation_x`] …).
//!
//! The series have some 3 800 terms, so an [`EarthOrientation`] built for a run
//! samples X, Y and s every [`SAMPLE_STEP_S`] over the run and interpolates
//! them with a cubic (four-point Lagrange) polynomial: the shortest-period
//! term of any size (13.66 days, 0.1″ in X) is then reproduced to far below
//! a microarcsecond. The rotation angle, the fast part, is computed exactly at
//! every call from TT and the EOP; polar motion and UT1 − TAI come from the
//! [`eop`] source at every call too. Outside the sampled span the series are
//! evaluated in full (slow but never extrapolated).

pub mod cip;
pub mod eop;
mod fundamental;

use crate::astro::rotation::{rotation_x, rotation_y, rotation_z};
use crate::astro::time::TT_MINUS_TAI_S;
use eop::{Eop, EopTable, OutsideTable};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// Spacing of the samples of X, Y and s, s.
pub const SAMPLE_STEP_S: f64 = 3.0 * 3600.0;
/// Seconds in a Julian century.
const CENTURY_S: f64 = 36_525.0 * 86_400.0;
/// Microarcseconds to radians.
const MICROARCSEC: f64 = std::f64::consts::PI / 648_000.0e6;
/// The Earth's nominal mean angular velocity, rad/s (IERS Conventions 2010,
/// Table 1.1, for the relative wind of drag; its day-to-day variation, about
/// 1e-8 relative, is neglected there).
pub const EARTH_ANGULAR_VELOCITY: f64 = 7.292_115e-5;

/// The Earth rotation angle at `ut1_s` UT1 seconds past 2000-01-01T12:00 UT1, rad.
pub fn earth_rotation_angle(ut1_s: f64) -> f64 {
    let days = ut1_s / 86_400.0;
    // The integer day's whole turns dropped first, as ERFA's era00 does.
    let fraction = days.rem_euclid(1.0);
    (TAU * (fraction + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * days)).rem_euclid(TAU)
}

/// The GCRS → CIRS matrix C(X, Y, s).
pub fn celestial_to_intermediate(x: f64, y: f64, s: f64) -> Matrix3<f64> {
    let r2 = x * x + y * y;
    let e = if r2 > 0.0 { y.atan2(x) } else { 0.0 };
    let d = (r2 / (1.0 - r2)).sqrt().atan();
    *rotation_z(-(e + s)).then_from(&rotation_y(d)).then_from(&rotation_z(e)).matrix()
}

/// The polar-motion matrix W(x_p, y_p, s′), TIRS → ITRS.
pub fn polar_motion(xp: f64, yp: f64, tt_seconds_past_j2000: f64) -> Matrix3<f64> {
    let s_prime = -47.0 * MICROARCSEC * tt_seconds_past_j2000 / CENTURY_S;
    *rotation_x(-yp).then_from(&rotation_y(-xp)).then_from(&rotation_z(s_prime)).matrix()
}

/// GCRF → ITRF evaluated in full (the series at this instant): TT and UT1 in
/// seconds past J2000 (TT) and 2000-01-01T12:00 UT1, polar motion in rad.
pub fn gcrf_to_itrf(tt_seconds_past_j2000: f64, ut1_seconds_past_j2000: f64, xp: f64, yp: f64) -> Matrix3<f64> {
    let [x, y, s] = cip::xys(tt_seconds_past_j2000 / CENTURY_S);
    polar_motion(xp, yp, tt_seconds_past_j2000)
        * rotation_z(earth_rotation_angle(ut1_seconds_past_j2000)).matrix()
        * celestial_to_intermediate(x, y, s)
}

/// Where UT1 − UTC and polar motion come from.
#[derive(Debug, Clone, Copy)]
pub enum EopSource {
    /// Constants: UT1 − UTC (s) and x_p, y_p (rad); TAI − UTC from the
    /// leap-second table, so UT1 − TAI steps at a leap second by the same
    /// second UTC does.
    Constant {
        /// UT1 − UTC, s.
        ut1_minus_utc_s: f64,
        /// x_p, rad.
        xp_rad: f64,
        /// y_p, rad.
        yp_rad: f64,
    },
    /// The shipped daily table, interpolated linearly.
    Table(&'static EopTable),
}

impl EopSource {
    /// No EOP: UT1 = UTC, no polar motion.
    pub const ZERO: Self = Self::Constant { ut1_minus_utc_s: 0.0, xp_rad: 0.0, yp_rad: 0.0 };
}

/// The Earth's orientation over one run: sampled slow part, exact rotation angle.
#[derive(Debug, Clone)]
pub struct EarthOrientation {
    /// TT seconds past J2000 of the first sample.
    first_tt_s: f64,
    /// `[X, Y, s]` every [`SAMPLE_STEP_S`].
    samples: Vec<[f64; 3]>,
    eop: EopNodes,
}

/// The EOP over the run, ready for cheap lookups.
#[derive(Debug, Clone)]
enum EopNodes {
    /// Constant x_p, y_p and UT1 − UTC, with TAI − UTC by TT: `(tt_from, tai_minus_utc)`.
    Constant {
        ut1_minus_utc_s: f64,
        xp_rad: f64,
        yp_rad: f64,
        tai_minus_utc: Vec<(f64, f64)>,
    },
    Table(&'static EopTable),
}

impl EarthOrientation {
    /// The orientation for a run from `start_tt_s` (TT seconds past J2000) lasting
    /// `duration_s`, with `eop`. Fails if the EOP table does not cover the run.
    pub fn for_run(start_tt_s: f64, duration_s: f64, eop: EopSource) -> Result<Self, OutsideTable> {
        let first_tt_s = start_tt_s - 2.0 * SAMPLE_STEP_S;
        let count = ((duration_s.max(0.0) + 4.0 * SAMPLE_STEP_S) / SAMPLE_STEP_S).ceil() as usize + 1;
        let samples = (0..count).map(|k| cip::xys((first_tt_s + k as f64 * SAMPLE_STEP_S) / CENTURY_S)).collect();
        let eop = match eop {
            EopSource::Table(table) => {
                for tt in [start_tt_s, start_tt_s + duration_s] {
                    table.at(tt - TT_MINUS_TAI_S)?;
                }
                EopNodes::Table(table)
            }
            EopSource::Constant { ut1_minus_utc_s, xp_rad, yp_rad } => EopNodes::Constant {
                ut1_minus_utc_s,
                xp_rad,
                yp_rad,
                tai_minus_utc: leap_steps(start_tt_s, duration_s),
            },
        };
        Ok(Self { first_tt_s, samples, eop })
    }

    /// EOP at `tt_s` (TT seconds past J2000).
    pub fn eop(&self, tt_s: f64) -> Eop {
        match &self.eop {
            EopNodes::Table(table) => {
                // The run's span was checked when built; past the table's
                // end (a query beyond the run) the EOP are taken as zero.
                table.at(tt_s - TT_MINUS_TAI_S).unwrap_or_default()
            }
            EopNodes::Constant { ut1_minus_utc_s, xp_rad, yp_rad, tai_minus_utc } => {
                let offset = tai_minus_utc.iter().rev().find(|(from, _)| tt_s >= *from).or(tai_minus_utc.first());
                let tai_minus_utc = offset.map_or(0.0, |(_, v)| *v);
                Eop { ut1_minus_tai_s: ut1_minus_utc_s - tai_minus_utc, xp_rad: *xp_rad, yp_rad: *yp_rad }
            }
        }
    }

    /// X, Y, s at `tt_s`, interpolated (or in full outside the sampled span).
    pub fn xys(&self, tt_s: f64) -> [f64; 3] {
        let position = (tt_s - self.first_tt_s) / SAMPLE_STEP_S;
        let base = position.floor() as isize - 1;
        if base < 0 || base as usize + 3 >= self.samples.len() {
            return cip::xys(tt_s / CENTURY_S);
        }
        let p = position - (base + 1) as f64; // in [0, 1) between nodes 1 and 2
        let nodes = &self.samples[base as usize..base as usize + 4];
        // Lagrange weights for nodes at −1, 0, 1, 2.
        let w = [
            -p * (p - 1.0) * (p - 2.0) / 6.0,
            (p + 1.0) * (p - 1.0) * (p - 2.0) / 2.0,
            -(p + 1.0) * p * (p - 2.0) / 2.0,
            (p + 1.0) * p * (p - 1.0) / 6.0,
        ];
        std::array::from_fn(|i| (0..4).map(|k| w[k] * nodes[k][i]).sum())
    }

    /// GCRF → ITRF at `tt_s` (TT seconds past J2000): r_itrf = M r_gcrf.
    pub fn gcrf_to_itrf(&self, tt_s: f64) -> Matrix3<f64> {
        let [x, y, s] = self.xys(tt_s);
        let eop = self.eop(tt_s);
        let ut1_s = tt_s - TT_MINUS_TAI_S + eop.ut1_minus_tai_s;
        polar_motion(eop.xp_rad, eop.yp_rad, tt_s)
            * rotation_z(earth_rotation_angle(ut1_s)).matrix()
            * celestial_to_intermediate(x, y, s)
    }
}

/// The Earth's angular velocity, GCRF components, rad/s, for the orientation
/// `gcrf_to_itrf`: the nominal rate about the ITRF pole (its third row;
/// polar motion's own rotation and precession–nutation, 1e-11 rad/s, are
/// neglected).
pub fn angular_velocity_gcrf(gcrf_to_itrf: &Matrix3<f64>) -> Vector3<f64> {
    EARTH_ANGULAR_VELOCITY * gcrf_to_itrf.row(2).transpose()
}

/// TAI − UTC over a run: the value at the start and after each leap second
/// in it, keyed by TT seconds past J2000.
fn leap_steps(start_tt_s: f64, duration_s: f64) -> Vec<(f64, f64)> {
    use crate::astro::time::{epoch_from_tt_seconds_past_j2000 as epoch_at, tai_minus_utc_s};
    let mut steps = vec![(f64::NEG_INFINITY, tai_minus_utc_s(&epoch_at(start_tt_s)))];
    // Leap seconds are at least months apart: hourly probes find each one,
    // then bisection to a microsecond.
    let end = start_tt_s + duration_s.max(0.0);
    let mut t = start_tt_s;
    while t < end {
        let next = (t + 3600.0).min(end);
        let (before, after) = (tai_minus_utc_s(&epoch_at(t)), tai_minus_utc_s(&epoch_at(next)));
        if after != before {
            let (mut lo, mut hi) = (t, next);
            while hi - lo > 1e-6 {
                let mid = 0.5 * (lo + hi);
                if tai_minus_utc_s(&epoch_at(mid)) == before {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            steps.push((hi, after));
        }
        t = next;
    }
    steps
}

#[cfg(test)]
mod tests;
