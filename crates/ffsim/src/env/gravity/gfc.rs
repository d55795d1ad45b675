//! Fully normalised spherical-harmonic coefficients and their ICGEM reader.
//!
//! The ICGEM format (Barthelmes & Förste, *The ICGEM-format*, GFZ Potsdam,
//! 2011): a header of `keyword value` lines (`earth_gravity_constant`,
//! `radius`, `max_degree`, `norm`, …) closed by `end_of_head`, then one
//! `gfc  n  m  C̄_nm  S̄_nm  [σC  σS]` line per coefficient. Only fully
//! normalised fields are accepted (`norm fully_normalized`, the default when
//! the keyword is absent), and time-variable terms (`gfct`, `trnd`, …) are
//! refused rather than silently dropped.
//!
//! Shipped fields (copied from `../shared/data`, see `data/README.md`):
//! EGM96 to degree 120 (Lemoine et al. 1998, NASA/TP-1998-206861) and JGM-3
//! to degree 70 (Tapley et al. 1996, JGR 101(B12)), both with
//! GM = 3.986004415e14 m³/s² and R = 6 378 136.3 m.

use std::sync::OnceLock;
use thiserror::Error;

/// Why a text is not a usable ICGEM gravity field.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GfcError {
    /// A line could not be read.
    #[error("line {line}: {reason}")]
    Line {
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        reason: String,
    },
    /// A required header keyword is missing.
    #[error("header keyword `{0}` is missing")]
    MissingHeader(&'static str),
}

/// Fully normalised Stokes coefficients C̄_nm, S̄_nm for 0 ≤ m ≤ n ≤ `max_degree`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients {
    /// Field name from the header (`modelname`).
    pub name: String,
    /// GM of the field, m³/s².
    pub gm: f64,
    /// Reference radius, m.
    pub radius: f64,
    /// Highest degree present.
    pub max_degree: usize,
    c: Vec<f64>,
    s: Vec<f64>,
}

/// Index of (n, m) in the triangular storage.
pub(crate) const fn triangle(n: usize, m: usize) -> usize {
    n * (n + 1) / 2 + m
}

impl Coefficients {
    /// C̄_nm (zero above `max_degree`).
    pub fn c(&self, n: usize, m: usize) -> f64 {
        if n <= self.max_degree && m <= n {
            self.c[triangle(n, m)]
        } else {
            0.0
        }
    }

    /// S̄_nm (zero above `max_degree`).
    pub fn s(&self, n: usize, m: usize) -> f64 {
        if n <= self.max_degree && m <= n {
            self.s[triangle(n, m)]
        } else {
            0.0
        }
    }

    /// Coefficients from triangular arrays (`c[n(n+1)/2 + m]`), for fields
    /// built in code (a magnetic potential in the same normalisation).
    pub fn from_triangles(name: &str, gm: f64, radius: f64, max_degree: usize, c: Vec<f64>, s: Vec<f64>) -> Self {
        let size = triangle(max_degree, max_degree) + 1;
        assert!(c.len() == size && s.len() == size, "triangular arrays of degree {max_degree} have {size} entries");
        Self { name: name.to_string(), gm, radius, max_degree, c, s }
    }

    /// Read an ICGEM `.gfc` text.
    pub fn parse_icgem(text: &str) -> Result<Self, GfcError> {
        let mut lines = text.lines().enumerate();
        let (mut name, mut gm, mut radius, mut max_degree) = (String::new(), None, None, None);
        for (index, line) in lines.by_ref() {
            let mut words = line.split_whitespace();
            let Some(key) = words.next() else { continue };
            let value = words.next().unwrap_or("");
            let number = |what: &str| {
                value.parse::<f64>().map_err(|_| GfcError::Line {
                    line: index + 1,
                    reason: format!("`{what}` must be a number, got `{value}`"),
                })
            };
            match key {
                "end_of_head" => break,
                "modelname" => name = value.to_string(),
                "earth_gravity_constant" => gm = Some(number(key)?),
                "radius" => radius = Some(number(key)?),
                "max_degree" => max_degree = Some(number(key)? as usize),
                "norm" if value != "fully_normalized" => {
                    return Err(GfcError::Line {
                        line: index + 1,
                        reason: format!("only fully normalised fields are supported, got norm `{value}`"),
                    })
                }
                _ => {}
            }
        }
        let gm = gm.ok_or(GfcError::MissingHeader("earth_gravity_constant"))?;
        let radius = radius.ok_or(GfcError::MissingHeader("radius"))?;
        let header_degree = max_degree.ok_or(GfcError::MissingHeader("max_degree"))?;
        let mut entries = Vec::new();
        let mut highest = 0;
        for (index, line) in lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            let Some(&key) = words.first() else { continue };
            let bad = |reason: String| GfcError::Line { line: index + 1, reason };
            if key != "gfc" {
                return Err(bad(format!("unsupported coefficient key `{key}` (only static `gfc` fields)")));
            }
            if words.len() < 5 {
                return Err(bad("expected `gfc n m C S`".into()));
            }
            let integer =
                |w: &str| w.parse::<usize>().map_err(|_| bad(format!("degree/order `{w}` is not an integer")));
            let real = |w: &str| {
                w.replace(['D', 'd'], "e").parse::<f64>().map_err(|_| bad(format!("coefficient `{w}` is not a number")))
            };
            let (n, m) = (integer(words[1])?, integer(words[2])?);
            if m > n || n > header_degree {
                return Err(bad(format!("degree {n}, order {m} outside 0 ≤ m ≤ n ≤ max_degree {header_degree}")));
            }
            entries.push((n, m, real(words[3])?, real(words[4])?));
            highest = highest.max(n);
        }
        let size = triangle(highest, highest) + 1;
        let (mut c, mut s) = (vec![0.0; size], vec![0.0; size]);
        for (n, m, cnm, snm) in entries {
            c[triangle(n, m)] = cnm;
            s[triangle(n, m)] = snm;
        }
        Ok(Self { name, gm, radius, max_degree: highest, c, s })
    }
}

/// The shipped gravity fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShippedField {
    /// EGM96, degree and order 120.
    Egm96,
    /// JGM-3, degree and order 70.
    Jgm3,
}

impl ShippedField {
    /// Its name in scenarios and `ffsim eval` (`egm96`, `jgm3`).
    pub fn key(self) -> &'static str {
        match self {
            Self::Egm96 => "egm96",
            Self::Jgm3 => "jgm3",
        }
    }

    /// The field with this key.
    pub fn from_key(key: &str) -> Option<Self> {
        match key {
            "egm96" => Some(Self::Egm96),
            "jgm3" => Some(Self::Jgm3),
            _ => None,
        }
    }

    /// Its coefficients (parsed once per process).
    pub fn coefficients(self) -> &'static Coefficients {
        static EGM96: OnceLock<Coefficients> = OnceLock::new();
        static JGM3: OnceLock<Coefficients> = OnceLock::new();
        let (cell, text) = match self {
            Self::Egm96 => (&EGM96, include_str!("../../../data/EGM96_deg120.gfc")),
            Self::Jgm3 => (&JGM3, include_str!("../../../data/JGM3.gfc")),
        };
        cell.get_or_init(|| Coefficients::parse_icgem(text).expect("the shipped gravity fields are valid ICGEM files"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_fields_parse_with_their_headers() {
        let egm = ShippedField::Egm96.coefficients();
        assert_eq!((egm.name.as_str(), egm.max_degree), ("EGM96", 120));
        assert_eq!((egm.gm, egm.radius), (3.986004415e14, 6378136.3));
        assert_eq!(egm.c(2, 0), -0.484165371736e-03);
        assert_eq!(egm.s(2, 2), -0.140016683654e-05);
        assert_eq!(egm.c(121, 0), 0.0);
        let jgm = ShippedField::Jgm3.coefficients();
        assert_eq!((jgm.name.as_str(), jgm.max_degree), ("JGM3", 70));
        assert_eq!(jgm.c(2, 0), -0.484169548456e-03);
    }

    #[test]
    fn the_zonal_closed_form_uses_the_same_egm96_coefficients() {
        let egm = ShippedField::Egm96.coefficients();
        for (k, jn) in super::super::EGM96_ZONALS.iter().enumerate() {
            let n = k + 2;
            let from_file = -egm.c(n, 0) * ((2 * n + 1) as f64).sqrt();
            assert!((jn - from_file).abs() <= 1e-15 * jn.abs(), "J{n}: {jn} vs {from_file}");
        }
    }

    #[test]
    fn malformed_files_name_the_line() {
        let head = "earth_gravity_constant 3.986e14\nradius 6378136.3\nmax_degree 2\nend_of_head ===\n";
        let err = Coefficients::parse_icgem(&format!("{head}gfc 2 3 1e-3 0\n")).unwrap_err();
        assert!(err.to_string().starts_with("line 5:"), "{err}");
        let err = Coefficients::parse_icgem(&format!("{head}gfct 2 0 1e-3 0 0 0 20000101\n")).unwrap_err();
        assert!(err.to_string().contains("gfct"), "{err}");
        let err = Coefficients::parse_icgem("radius 1\nmax_degree 2\nend_of_head\n").unwrap_err();
        assert_eq!(err, GfcError::MissingHeader("earth_gravity_constant"));
        let err = Coefficients::parse_icgem("norm unnormalized\nend_of_head\n").unwrap_err();
        assert!(err.to_string().contains("fully normalised"), "{err}");
    }
}
