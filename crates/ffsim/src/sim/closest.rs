//! The closest approach of a relative path between two samples of its
//! position and velocity, by cubic Hermite interpolation — used before the
//! run on the target paths (`super::preflight`) and during it on the truth
//! (`super::safety`), so that a pass between two samples is not missed.
//!
//! The cubic matching both ends' positions and velocities has an error of
//! h⁴·max|ρ⁗|/384 over a segment of length h (de Boor, *A Practical Guide
//! to Splines*, 2001, ch. II): for relative motion of size ρ at mean motion
//! n, about (nh)⁴·ρ/384 — 3·10⁻⁹ ρ for a 60 s segment in LEO. The closest
//! approach on the cubic is taken at evenly spaced fractions of the segment:
//! at 16 fractions a straight fly-by at speed v is caught to within
//! (v·h/16)²/(8 d) of its miss distance d.

use nalgebra::Vector3;

/// A relative path at one time: position and its velocity (in the same
/// axes: Hill axes with rotating-frame velocities, or inertial axes with
/// inertial ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PathSample {
    pub(super) t: f64,
    pub(super) position: Vector3<f64>,
    pub(super) velocity: Vector3<f64>,
}

impl PathSample {
    /// The path of `self` relative to `other` (same time).
    pub(super) fn relative_to(&self, other: &Self) -> Self {
        Self { t: self.t, position: self.position - other.position, velocity: self.velocity - other.velocity }
    }
}

/// The position at fraction `s` ∈ [0, 1] of the segment from `a` to `b`.
pub(super) fn hermite(a: &PathSample, b: &PathSample, s: f64) -> Vector3<f64> {
    let h = b.t - a.t;
    let (s2, s3) = (s * s, s * s * s);
    a.position * (2.0 * s3 - 3.0 * s2 + 1.0)
        + a.velocity * (h * (s3 - 2.0 * s2 + s))
        + b.position * (-2.0 * s3 + 3.0 * s2)
        + b.velocity * (h * (s3 - s2))
}

/// The times and ranges |ρ| at `fractions` (each in (0, 1]) of the segment
/// from `a` to `b`, in order; `b` itself at fraction 1.
pub(super) fn ranges_on_segment<'a>(
    a: &'a PathSample,
    b: &'a PathSample,
    fractions: &'a [f64],
) -> impl Iterator<Item = (f64, f64)> + 'a {
    fractions.iter().map(move |&f| {
        let position = if f < 1.0 { hermite(a, b, f) } else { b.position };
        (a.t + f * (b.t - a.t), position.norm())
    })
}

/// `N` evenly spaced fractions of a segment, k/N for k = 1..=N (the last 1).
const fn evenly_spaced<const N: usize>() -> [f64; N] {
    let mut f = [0.0; N];
    let mut k = 0;
    while k < N {
        f[k] = (k + 1) as f64 / N as f64;
        k += 1;
    }
    f
}

/// Sixteen and eight evenly spaced fractions of a segment.
pub(super) const SIXTEENTHS: [f64; 16] = evenly_spaced();
pub(super) const EIGHTHS: [f64; 8] = evenly_spaced();

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact for a cubic path; a straight fly-by between two samples far
    /// apart is found at its closest point to the bound of the module
    /// documentation.
    #[test]
    fn cubic_paths_and_a_fly_by() {
        let path = |t: f64| Vector3::new(t * t * t - t, 2.0 * t, 1.0);
        let speed = |t: f64| Vector3::new(3.0 * t * t - 1.0, 2.0, 0.0);
        let (a, b) = (
            PathSample { t: 1.0, position: path(1.0), velocity: speed(1.0) },
            PathSample { t: 3.0, position: path(3.0), velocity: speed(3.0) },
        );
        for s in [0.0, 0.3, 0.5, 1.0] {
            assert!((hermite(&a, &b, s) - path(1.0 + 2.0 * s)).norm() < 1e-12);
        }
        // 10 m/s past at 2 m, samples 3 s apart: |ρ| is 15.1 and 15.1 m at
        // the ends, 2 m at the middle (a fraction on the grid).
        let v = Vector3::new(10.0, 0.0, 0.0);
        let at = |t: f64| PathSample { t, position: Vector3::new(10.0 * t - 15.0, 2.0, 0.0), velocity: v };
        let (a, b) = (at(0.0), at(3.0));
        let (when, closest) = ranges_on_segment(&a, &b, &SIXTEENTHS).min_by(|x, y| x.1.total_cmp(&y.1)).unwrap();
        assert!((closest - 2.0).abs() < 1e-12 && (when - 1.5).abs() < 1e-12, "{closest} at {when}");
        // Off the grid (centre at 1.4 s): within (v h / 16)² / (8 d).
        let at = |t: f64| PathSample { t, position: Vector3::new(10.0 * t - 14.0, 2.0, 0.0), velocity: v };
        let closest = ranges_on_segment(&at(0.0), &at(3.0), &SIXTEENTHS).map(|x| x.1).fold(f64::INFINITY, f64::min);
        let bound = (10.0 * 3.0 / 16.0f64).powi(2) / (8.0 * 2.0);
        assert!(closest - 2.0 <= bound && closest >= 2.0, "{closest} vs 2 + {bound}");
        let other = PathSample { t: 1.0, position: Vector3::new(1.0, 2.0, 3.0), velocity: Vector3::new(0.0, 1.0, 0.0) };
        let relative = at(1.0).relative_to(&other);
        assert_eq!(
            (relative.position, relative.velocity),
            (Vector3::new(-5.0, 0.0, -3.0), Vector3::new(10.0, -1.0, 0.0))
        );
        assert_eq!((SIXTEENTHS[0], SIXTEENTHS[15]), (0.0625, 1.0));
        assert_eq!(EIGHTHS, [0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0]);
    }
}
