//! The one seeded random number generator of the project: the same seed
//! gives the same numbers on every machine, byte for byte.
//!
//! xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number
//! generators", ACM TOMS 47, 2021), its 256-bit state filled from the seed by
//! SplitMix64 (Steele, Lea & Flood, OOPSLA 2014), as the authors recommend.
//! Doubles take the top 53 bits (`(x >> 11) · 2⁻⁵³`, uniform on [0, 1)).
//! Independent streams for the cases of a campaign come from
//! [`SeededRng::stream`] (seed and stream index mixed by SplitMix64).
//!
//! Not for cryptography. Every use of randomness (dispersions, test cases,
//! later sensor and thruster noise) draws from this generator, so a scenario
//! and its seed fix every number.

use nalgebra::Vector3;

/// xoshiro256** seeded by SplitMix64.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeededRng {
    state: [u64; 4],
}

/// One SplitMix64 step: advances `x` and returns the next output.
fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SeededRng {
    /// The generator for `seed`.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        Self { state: std::array::from_fn(|_| splitmix64(&mut x)) }
    }

    /// Stream `index` of `seed`: independent generators for the cases of a
    /// campaign (case k draws from `stream(seed, k)` whatever the order the
    /// cases run in).
    pub fn stream(seed: u64, index: u64) -> Self {
        let mut x = seed;
        let a = splitmix64(&mut x);
        let mut y = a ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03);
        Self { state: std::array::from_fn(|_| splitmix64(&mut y)) }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform on [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on [−1, 1).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// Uniform on [lo, hi).
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Each component uniform on [−scale, scale).
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.symmetric(), self.symmetric(), self.symmetric()) * scale
    }

    /// A standard normal deviate (Box–Muller; one of the pair is used).
    pub fn normal(&mut self) -> f64 {
        // 1 − u is in (0, 1]: the logarithm is finite.
        let radius = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        radius * (2.0 * std::f64::consts::PI * self.uniform()).cos()
    }

    /// A direction uniform on the unit sphere.
    pub fn unit_vector(&mut self) -> Vector3<f64> {
        let z = self.symmetric();
        let phi = 2.0 * std::f64::consts::PI * self.uniform();
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference outputs: xoshiro256** from the state {1, 2, 3, 4} and
    /// SplitMix64 from 0 (both computed by an independent Python transcription
    /// of the authors' C code; SplitMix64(0)'s first output 0xE220A8397B1DCDAF
    /// is the published test value).
    #[test]
    fn matches_the_reference_sequences() {
        let mut g = SeededRng { state: [1, 2, 3, 4] };
        let got: Vec<u64> = (0..4).map(|_| g.next_u64()).collect();
        assert_eq!(got, vec![11520, 0, 1509978240, 1215971899390074240]);
        let mut x = 0;
        assert_eq!(splitmix64(&mut x), 16294208416658607535);
        assert_eq!(splitmix64(&mut x), 7960286522194355700);
        assert_eq!(splitmix64(&mut x), 487617019471545679);
    }

    #[test]
    fn same_seed_same_numbers_and_streams_differ() {
        let (mut a, mut b) = (SeededRng::new(42), SeededRng::new(42));
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let (mut s0, mut s1) = (SeededRng::stream(42, 0), SeededRng::stream(42, 1));
        assert_ne!(s0.next_u64(), s1.next_u64());
    }

    /// Moments of the uniform and normal deviates over 100 000 draws.
    #[test]
    fn the_distributions_have_their_moments() {
        let mut g = SeededRng::new(7);
        let n = 100_000;
        let (mut mean_u, mut mean_n, mut var_n) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let u = g.uniform();
            assert!((0.0..1.0).contains(&u));
            mean_u += u / n as f64;
            let z = g.normal();
            mean_n += z / n as f64;
            var_n += z * z / n as f64;
        }
        // 5σ of the sample mean: 5·sqrt(1/12/n) ≈ 0.0046, 5/sqrt(n) ≈ 0.016.
        assert!((mean_u - 0.5).abs() < 0.005, "{mean_u}");
        assert!(mean_n.abs() < 0.016, "{mean_n}");
        assert!((var_n - 1.0).abs() < 0.03, "{var_n}");
        let v = g.unit_vector();
        assert!((v.norm() - 1.0).abs() < 1e-15);
    }
}
