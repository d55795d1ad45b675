//! The CIP coordinates X, Y and the CIO locator s in the GCRS: IAU 2006
//! precession with IAU 2000A_R06 nutation, as series.
//!
//! IERS Conventions (2010), TN36, §5.5.4 eq. (5.16): each quantity is a
//! polynomial in t (TT Julian centuries since J2000) plus
//! `Σ_j Σ_i [a_{s,j} sin(ARG_i) + a_{c,j} cos(ARG_i)] tʲ`, with the
//! coefficients in µas and ARG_i an integer combination of the 14
//! fundamental arguments (`fundamental.rs`). The tables are the IERS
//! files `tab5.2a.txt` (X, 2 467 terms), `tab5.2b.txt` (Y, 1 275 terms) and
//! `tab5.2d.txt` (s + XY/2, 66 terms), shipped in `data/` and parsed once.
//! The polynomial parts are the first lines of those files.
//!
//! A full evaluation sums all of them, so the truth samples it sparsely
//! ([`super::EarthOrientation`]) and interpolates.

use super::fundamental::arguments;
use std::sync::OnceLock;

/// Microarcseconds to radians.
const MICROARCSEC: f64 = std::f64::consts::PI / 648_000.0e6;

/// One periodic term: coefficient of sin and cos (µas), power of t, and
/// the integer multipliers of the 14 arguments.
#[derive(Debug, Clone, Copy)]
struct Term {
    sin: f64,
    cos: f64,
    power: u8,
    multipliers: [i8; 14],
}

/// One series: polynomial (µas, ascending powers) and periodic terms.
#[derive(Debug)]
struct Series {
    polynomial: [f64; 6],
    terms: Vec<Term>,
}

impl Series {
    fn parse(text: &str, polynomial: [f64; 6]) -> Self {
        let mut power = 0;
        let mut terms = Vec::new();
        for line in text.lines() {
            let trimmed = line.trim_start();
            if let Some(rest) = trimmed.strip_prefix("j = ") {
                power =
                    rest.split_whitespace().next().and_then(|p| p.parse().ok()).expect("tab5.2: a power after `j =`");
                continue;
            }
            let words: Vec<&str> = trimmed.split_whitespace().collect();
            if words.len() != 17 || words[0].parse::<usize>().is_err() {
                continue;
            }
            let number = |w: &str| w.parse::<f64>().expect("tab5.2: a coefficient");
            let mut multipliers = [0i8; 14];
            for (k, w) in words[3..].iter().enumerate() {
                multipliers[k] = w.parse().expect("tab5.2: an integer multiplier");
            }
            terms.push(Term { sin: number(words[1]), cos: number(words[2]), power, multipliers });
        }
        Self { polynomial, terms }
    }

    /// Value at `t` with the fundamental arguments `args`, radians.
    fn value(&self, t: f64, args: &[f64; 14]) -> f64 {
        let mut by_power = [0.0; 5];
        for term in &self.terms {
            let arg: f64 = term.multipliers.iter().zip(args).map(|(&k, a)| f64::from(k) * a).sum();
            let (s, c) = arg.sin_cos();
            by_power[usize::from(term.power)] += term.sin * s + term.cos * c;
        }
        let p = &self.polynomial;
        let poly = p[0] + t * (p[1] + t * (p[2] + t * (p[3] + t * (p[4] + t * p[5]))));
        let periodic = by_power[0] + t * (by_power[1] + t * (by_power[2] + t * (by_power[3] + t * by_power[4])));
        (poly + periodic) * MICROARCSEC
    }
}

fn tables() -> &'static [Series; 3] {
    static TABLES: OnceLock<[Series; 3]> = OnceLock::new();
    TABLES.get_or_init(|| {
        [
            Series::parse(
                include_str!("../../../data/tab5.2a.txt"),
                [-16_617.0, 2_004_191_898.0, -429_782.9, -198_618.34, 7.578, 5.928_5],
            ),
            Series::parse(
                include_str!("../../../data/tab5.2b.txt"),
                [-6_951.0, -25_896.0, -22_407_274.7, 1_900.59, 1_112.526, 0.135_8],
            ),
            Series::parse(
                include_str!("../../../data/tab5.2d.txt"),
                [94.0, 3_808.65, -122.68, -72_574.11, 27.98, 15.62],
            ),
        ]
    })
}

/// X, Y of the CIP and the CIO locator s, radians, at `t` TT Julian
/// centuries since J2000 (TDB − TT, below 2 ms, is neglected, as ERFA does).
pub fn xys(t: f64) -> [f64; 3] {
    let args = arguments(t);
    let [x, y, s_plus] = tables().each_ref().map(|series| series.value(t, &args));
    [x, y, s_plus - x * y / 2.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_have_the_published_term_counts() {
        let counts: Vec<usize> = tables().iter().map(|s| s.terms.len()).collect();
        assert_eq!(counts, [1306 + 253 + 36 + 4 + 1, 962 + 277 + 30 + 5 + 1, 33 + 3 + 25 + 4 + 1]);
    }
}
