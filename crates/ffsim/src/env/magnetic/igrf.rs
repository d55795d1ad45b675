//! IGRF-14: the International Geomagnetic Reference Field, 14th generation.
//!
//! Alken et al. (2025), doi:10.5281/zenodo.14012302: Schmidt semi-normalised
//! Gauss coefficients g_n^m, h_n^m (nT) to degree 13 at the epochs 1900.0,
//! 1905.0, … 2025.0, and the predictive secular variation to 2030.0 (the
//! file's last column is 2025.0 + 5·SV). The potential, geocentric, a =
//! 6 371.2 km (Alken et al. 2021, Earth Planets Space 73:49, eq. 1):
//!
//! ```text
//! V = a Σ_{n=1}^{13} (a/r)^{n+1} Σ_{m=0}^{n} (g_n^m cos mφ + h_n^m sin mφ) P_n^m(cos θ),   B = −∇V
//! ```
//!
//! Schmidt semi-normalised P_n^m = N_nm/√(2n+1) in the full normalisation of
//! the gravity field, so V is a [`HarmonicField`] with "GM" a², radius a and
//! C̄ = g/√(2n+1), S̄ = h/√(2n+1), summed from degree 1: the same Pines
//! recursion, regular at the poles.
//!
//! Time: the coefficients are linear in time between the model epochs, taken
//! at 1 January 00:00 UTC of each epoch year (the convention of ppigrf and of
//! the IAGA synthesis programs up to the definition of the decimal year).
//! Since B is linear in the coefficients, B(t) is the same blend of the
//! fields of the two bracketing epochs, each built once.

use crate::astro::time::{parse_utc, tt_seconds_past_j2000};
use crate::env::gravity::gfc::Coefficients;
use crate::env::gravity::harmonics::HarmonicField;
use nalgebra::Vector3;
use std::sync::OnceLock;

/// IGRF reference radius, m.
pub const IGRF_RADIUS_M: f64 = 6_371_200.0;
/// Highest degree of IGRF-14.
pub const IGRF_DEGREE: usize = 13;

/// The IGRF-14 model: one field per epoch.
#[derive(Debug)]
pub struct Igrf {
    /// Model epochs as decimal years (1900.0 … 2030.0).
    epochs: Vec<f64>,
    /// TT seconds past J2000 of 1 January 00:00 UTC of each epoch year.
    epoch_tt_s: Vec<f64>,
    /// The potential at each epoch, in nT·m (B in nT).
    fields: Vec<HarmonicField>,
    /// Dipole coefficients (g₁⁰, g₁¹, h₁¹), nT, at each epoch.
    dipoles: Vec<[f64; 3]>,
}

/// Outside 1900.0–2030.0.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("IGRF-14 covers 1900.0 to 2030.0; asked for {0:.3}")]
pub struct OutsideIgrf(pub f64);

impl Igrf {
    /// The shipped IGRF-14 (`data/IGRF14.shc`, parsed once).
    pub fn shipped() -> &'static Self {
        static MODEL: OnceLock<Igrf> = OnceLock::new();
        MODEL.get_or_init(|| Self::parse(include_str!("../../../data/IGRF14.shc")))
    }

    fn parse(text: &str) -> Self {
        let mut rows = text.lines().filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty());
        let _header = rows.next().expect("IGRF14.shc: a header line");
        let epochs: Vec<f64> = rows
            .next()
            .expect("IGRF14.shc: an epochs line")
            .split_whitespace()
            .map(|w| w.parse().expect("an epoch"))
            .collect();
        let size = (IGRF_DEGREE + 1) * (IGRF_DEGREE + 2) / 2;
        let mut g = vec![vec![0.0; size]; epochs.len()];
        let mut h = vec![vec![0.0; size]; epochs.len()];
        for row in rows {
            let words: Vec<&str> = row.split_whitespace().collect();
            let n: usize = words[0].parse().expect("IGRF14.shc: a degree");
            let m: i64 = words[1].parse().expect("IGRF14.shc: an order");
            let k = n * (n + 1) / 2 + m.unsigned_abs() as usize;
            let scale = 1.0 / ((2 * n + 1) as f64).sqrt();
            for (e, w) in words[2..].iter().enumerate() {
                let value = w.parse::<f64>().expect("IGRF14.shc: a coefficient") * scale;
                if m >= 0 {
                    g[e][k] = value;
                } else {
                    h[e][k] = value;
                }
            }
        }
        let r2 = IGRF_RADIUS_M * IGRF_RADIUS_M;
        let unscale = |n: usize| ((2 * n + 1) as f64).sqrt();
        let dipoles =
            (0..epochs.len()).map(|e| [g[e][1] * unscale(1), g[e][2] * unscale(1), h[e][2] * unscale(1)]).collect();
        let fields = g
            .into_iter()
            .zip(h)
            .map(|(c, s)| {
                let coefficients = Coefficients::from_triangles("IGRF-14", r2, IGRF_RADIUS_M, IGRF_DEGREE, c, s);
                HarmonicField::new(&coefficients, IGRF_DEGREE, IGRF_DEGREE).expect("degree 13 fits").from_degree(1)
            })
            .collect();
        let epoch_tt_s = epochs
            .iter()
            .map(|year| {
                let text = format!("{:04}-01-01T00:00:00", *year as i64);
                tt_seconds_past_j2000(&parse_utc(&text).expect("a model epoch is a valid date"))
            })
            .collect();
        Self { epochs, epoch_tt_s, fields, dipoles }
    }

    /// The bracketing epochs and the weight of the later one at `tt_s`.
    fn bracket(&self, tt_s: f64) -> Result<(usize, f64), OutsideIgrf> {
        let last = self.epoch_tt_s.len() - 1;
        let k = self.epoch_tt_s.partition_point(|&t| t <= tt_s);
        if k == 0 || (k > last && tt_s > self.epoch_tt_s[last]) {
            return Err(OutsideIgrf(self.decimal_year(tt_s)));
        }
        let k = (k - 1).min(last - 1);
        Ok((k, (tt_s - self.epoch_tt_s[k]) / (self.epoch_tt_s[k + 1] - self.epoch_tt_s[k])))
    }

    /// Whether the model covers `tt_s` (1900.0 to 2030.0).
    pub fn covers(&self, tt_s: f64) -> Result<(), OutsideIgrf> {
        self.bracket(tt_s).map(|_| ())
    }

    /// The model's decimal year at `tt_s` (linear between epochs, as above).
    pub fn decimal_year(&self, tt_s: f64) -> f64 {
        let k = self.epoch_tt_s.partition_point(|&t| t <= tt_s).clamp(1, self.epochs.len() - 1) - 1;
        let w = (tt_s - self.epoch_tt_s[k]) / (self.epoch_tt_s[k + 1] - self.epoch_tt_s[k]);
        self.epochs[k] + w * (self.epochs[k + 1] - self.epochs[k])
    }

    /// B at `position` (Earth-fixed, geocentric, m) and `tt_s` (TT seconds past
    /// J2000), Earth-fixed Cartesian components, tesla.
    pub fn field_ecef(&self, position: &Vector3<f64>, tt_s: f64) -> Result<Vector3<f64>, OutsideIgrf> {
        let (k, w) = self.bracket(tt_s)?;
        let b0 = -self.fields[k].acceleration(position);
        let b1 = -self.fields[k + 1].acceleration(position);
        Ok((b0 + w * (b1 - b0)) * 1e-9)
    }

    /// The potential at `tt_s` with its coefficients held (nT·m; B = −∇V in
    /// nT): one field evaluation instead of two, for a run that freezes the
    /// secular variation at its middle.
    pub fn potential_at(&self, tt_s: f64) -> Result<HarmonicField, OutsideIgrf> {
        let (k, w) = self.bracket(tt_s)?;
        Ok(HarmonicField::blend(&self.fields[k], &self.fields[k + 1], w))
    }

    /// The dipole coefficients (g₁⁰, g₁¹, h₁¹), nT, at `tt_s`.
    pub fn dipole_coefficients(&self, tt_s: f64) -> Result<[f64; 3], OutsideIgrf> {
        let (k, w) = self.bracket(tt_s)?;
        Ok(std::array::from_fn(|i| self.dipoles[k][i] + w * (self.dipoles[k + 1][i] - self.dipoles[k][i])))
    }
}

/// Earth-fixed Cartesian → geocentric spherical (up, south, east) components
/// at colatitude θ and longitude φ.
pub fn to_spherical(b: &Vector3<f64>, colatitude: f64, longitude: f64) -> [f64; 3] {
    let (st, ct) = colatitude.sin_cos();
    let (sp, cp) = longitude.sin_cos();
    let up = Vector3::new(st * cp, st * sp, ct);
    let south = Vector3::new(ct * cp, ct * sp, -st);
    let east = Vector3::new(-sp, cp, 0.0);
    [b.dot(&up), b.dot(&south), b.dot(&east)]
}
