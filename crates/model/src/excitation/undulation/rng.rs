//! The portable seeded generator behind the random undulations (docs/model.md §4,
//! `random_phase` and `random_height`).
//!
//! Reproducibility contract: a seed gives the same per-tooth phases and heights
//! on every platform and in every version of this crate. Everything here is
//! therefore written out explicitly:
//!
//! - the bit generator is xoshiro256** (Blackman & Vigna, 2018) with its state
//!   filled from the seed by SplitMix64, in wrapping `u64` arithmetic;
//! - uniforms take the top 53 bits of one output: U = (x >> 11)·2⁻⁵³ ∈ [0, 1);
//! - the transforms are inverse CDFs that use only IEEE-754 `+ − × ÷` and
//!   `sqrt` (all correctly rounded, hence identical everywhere) and [`ln`],
//!   a logarithm written here in those operations (the platform `f64::ln` may
//!   differ by an ulp between C libraries);
//! - Poisson variates come from Knuth's multiplication method with the
//!   constant e⁻³ written as a literal.
//!
//! Draw order: tooth 0, 1, …, z − 1, one variate each, from a generator seeded
//! with the gear's `undulation.<side>.seed` only (the pinion and the gear draw
//! the same stream when given the same seed).

/// SplitMix64 (Steele, Lea & Flood 2014): the seeding generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose state is `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256** (Blackman & Vigna 2018): the generator of undulation variates.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

impl Xoshiro256StarStar {
    /// Seeded as its authors recommend: the state is four SplitMix64 outputs.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        let s = [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()];
        Self::from_state(s)
    }

    /// A generator with an explicit state (not all zero; an all-zero state is
    /// replaced by the state of seed 0).
    pub fn from_state(s: [u64; 4]) -> Self {
        if s == [0; 4] {
            return Self::seed_from_u64(0);
        }
        Xoshiro256StarStar { s }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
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

    /// A uniform variate on [0, 1): the top 53 bits of one output times 2⁻⁵³.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform variate on (0, 1]: 1 − [`Self::next_f64`] (exact).
    pub fn next_f64_open0(&mut self) -> f64 {
        1.0 - self.next_f64()
    }
}

/// ln 2 split for exact `k·ln2` products: `LN2_HI` (bits 0x3FE62E42FEE00000)
/// has 32 significant bits, `LN2_LO` = ln 2 − `LN2_HI`.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// Natural logarithm of a positive, finite, normal `x`, in portable arithmetic
/// (accurate to about 1 ulp; bit-identical on every IEEE-754 platform).
/// Returns NaN for x ≤ 0, subnormal x or non-finite x (never needed here).
pub fn ln(x: f64) -> f64 {
    if !(x.is_finite() && x >= f64::MIN_POSITIVE) {
        return f64::NAN;
    }
    // x = 2^k · m, m ∈ [1, 2), then moved into [√½, √2).
    let bits = x.to_bits();
    let mut k = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        k += 1;
    }
    // ln m = 2 atanh f = 2 (f + f³/3 + f⁵/5 + …), f = (m − 1)/(m + 1), |f| ≤ 0.1716.
    let f = (m - 1.0) / (m + 1.0);
    let f2 = f * f;
    let mut series = 0.0;
    for n in (1..=12).rev() {
        series = series * f2 + 1.0 / (2 * n + 1) as f64;
    }
    // 2f + 2f·f²·series, the leading term kept apart for accuracy.
    let tail = 2.0 * f * f2 * series;
    let kf = k as f64;
    (kf * LN2_HI + 2.0 * f) + (tail + kf * LN2_LO)
}

/// e⁻³, the Knuth threshold for Poisson variates of mean 3.
const EXP_MINUS_3: f64 = 0.049_787_068_367_863_944;

/// Distribution of the per-tooth phases φ_j of `random_phase` (docs/model.md §4), rad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseDistribution {
    /// Uniform on [0, 2π): φ = 2π U. Mean π.
    Uniform,
    /// Exponential with mean π: φ = −π ln U′, U′ ∈ (0, 1].
    Exponential,
    /// Chi-square with 2 degrees of freedom (exponential of mean 2): φ = −2 ln U′. Mean 2.
    ChiSquare,
    /// Poisson with mean 3 (integer radians), by Knuth's multiplication method:
    /// the smallest k with U′₁·…·U′ₖ₊₁ ≤ e⁻³. Mean 3.
    Poisson,
    /// Rayleigh with σ = π/2: φ = σ sqrt(−2 ln U′). Mean σ sqrt(π/2) ≈ 1.9687.
    Rayleigh,
}

impl From<crate::config::choice::PhaseDistribution> for PhaseDistribution {
    /// From `undulation.<side>.phase_distribution`.
    fn from(d: crate::config::choice::PhaseDistribution) -> Self {
        use crate::config::choice::PhaseDistribution as Word;
        match d {
            Word::Uniform => Self::Uniform,
            Word::Exponential => Self::Exponential,
            Word::ChiSquare => Self::ChiSquare,
            Word::Poisson => Self::Poisson,
            Word::Rayleigh => Self::Rayleigh,
        }
    }
}

impl PhaseDistribution {
    /// The theoretical mean of the distribution, rad.
    pub fn mean(self) -> f64 {
        use std::f64::consts::PI;
        match self {
            Self::Uniform | Self::Exponential => PI,
            Self::ChiSquare => 2.0,
            Self::Poisson => 3.0,
            Self::Rayleigh => 0.5 * PI * (0.5 * PI).sqrt(),
        }
    }

    /// One variate (rad).
    pub fn sample(self, rng: &mut Xoshiro256StarStar) -> f64 {
        use std::f64::consts::PI;
        match self {
            Self::Uniform => 2.0 * PI * rng.next_f64(),
            Self::Exponential => -PI * ln(rng.next_f64_open0()),
            Self::ChiSquare => -2.0 * ln(rng.next_f64_open0()),
            Self::Poisson => {
                let mut k = 0u32;
                let mut product = rng.next_f64_open0();
                while product > EXP_MINUS_3 {
                    k += 1;
                    product *= rng.next_f64_open0();
                }
                f64::from(k)
            }
            Self::Rayleigh => 0.5 * PI * (-2.0 * ln(rng.next_f64_open0())).sqrt(),
        }
    }
}

/// Per-tooth phases φ_0..φ_{z−1} (rad) drawn from `distribution` with `seed`.
pub fn draw_phases(distribution: PhaseDistribution, seed: u64, teeth: u32) -> Vec<f64> {
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    (0..teeth).map(|_| distribution.sample(&mut rng)).collect()
}

/// Per-tooth heights H_0..H_{z−1} uniform on [0, 2·`mean_height`) with `seed`
/// (same unit as `mean_height`).
pub fn draw_heights(mean_height: f64, seed: u64, teeth: u32) -> Vec<f64> {
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    (0..teeth)
        .map(|_| 2.0 * mean_height * rng.next_f64())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln2_split_is_exact() {
        assert_eq!(LN2_HI.to_bits(), 0x3FE6_2E42_FEE0_0000);
        assert_eq!(LN2_HI + LN2_LO, std::f64::consts::LN_2);
        assert!((EXP_MINUS_3 - (-3.0f64).exp()).abs() <= 0.05 * f64::EPSILON);
    }
}
