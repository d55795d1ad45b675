//! Wall time of the gain updates, kept in constant memory: a histogram with
//! logarithmic bins (a run of a billion updates costs the same as one of ten,
//! and recording allocates nothing).
//!
//! Bins: [`BINS_PER_DECADE`] per decade from [`LOWEST_US`] µs up, over
//! [`DECADES`] decades; a time below the range counts in the first bin and one
//! above in the last. A quantile is reported as the geometric centre of its
//! bin, so within a factor 10^(1/(2·BINS_PER_DECADE)) ≈ 1.036 of the exact
//! order statistic (3.6 %); the sum, the count and the maximum are exact.

/// Bins per decade.
pub const BINS_PER_DECADE: usize = 32;
/// Lower edge of the first bin, µs.
pub const LOWEST_US: f64 = 0.1;
/// Decades covered (0.1 µs to 10 s).
pub const DECADES: usize = 8;
const BINS: usize = BINS_PER_DECADE * DECADES;

/// Update times, µs.
#[derive(Debug, Clone, PartialEq)]
pub struct UpdateTimes {
    counts: [u64; BINS],
    count: u64,
    sum_us: f64,
    max_us: f64,
}

impl Default for UpdateTimes {
    fn default() -> Self {
        Self { counts: [0; BINS], count: 0, sum_us: 0.0, max_us: 0.0 }
    }
}

impl UpdateTimes {
    /// Count one update of `us` microseconds.
    pub fn record(&mut self, us: f64) {
        let position = (us / LOWEST_US).log10() * BINS_PER_DECADE as f64;
        let bin = if position.is_finite() && position > 0.0 { (position as usize).min(BINS - 1) } else { 0 };
        self.counts[bin] += 1;
        self.count += 1;
        self.sum_us += us;
        self.max_us = self.max_us.max(us);
    }

    /// Updates counted.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Their total, s.
    pub fn total_s(&self) -> f64 {
        self.sum_us * 1e-6
    }

    /// The longest, µs.
    pub fn max_us(&self) -> f64 {
        self.max_us
    }

    /// The `q`-quantile (0 ≤ q ≤ 1) within its bin (module documentation);
    /// NaN when nothing was counted.
    pub fn quantile_us(&self, q: f64) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        // The same order statistic as sorting and taking index round((n − 1)q).
        let rank = ((self.count - 1) as f64 * q.clamp(0.0, 1.0)).round() as u64;
        let mut seen = 0;
        for (bin, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen > rank {
                let centre = (bin as f64 + 0.5) / BINS_PER_DECADE as f64;
                return (LOWEST_US * 10f64.powf(centre)).min(self.max_us);
            }
        }
        self.max_us
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Quantiles within the documented 3.6 % of the exact order statistic,
    /// exact sums, and nothing counted gives NaN.
    #[test]
    fn quantiles_are_within_a_bin() {
        let mut times = UpdateTimes::default();
        assert!(times.quantile_us(0.5).is_nan());
        let samples: Vec<f64> =
            (1..=1000).map(|k| 5.0 + 0.02 * k as f64 + if k % 97 == 0 { 40.0 } else { 0.0 }).collect();
        for s in &samples {
            times.record(*s);
        }
        let mut sorted = samples.clone();
        sorted.sort_by(f64::total_cmp);
        for q in [0.0, 0.5, 0.9, 0.99, 1.0] {
            let exact = sorted[((sorted.len() - 1) as f64 * q).round() as usize];
            let got = times.quantile_us(q);
            assert!((got / exact - 1.0).abs() <= 0.037, "q = {q}: {got} vs {exact}");
        }
        assert_eq!(times.count(), 1000);
        assert!((times.total_s() - samples.iter().sum::<f64>() * 1e-6).abs() < 1e-15);
        assert_eq!(times.max_us(), sorted[999]);
        // Out of range on both sides.
        times.record(0.0);
        times.record(1e12);
        assert_eq!(times.max_us(), 1e12);
    }
}
