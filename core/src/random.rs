//! A deterministic pseudo-random generator, the one the whole workspace uses for example sets,
//! synthetic scenes, sensor noise and benchmarks: the same numbers on every platform and for any
//! number of threads.
//!
//! SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014):
//! the state advances by the golden-ratio increment [`SplitMix64::GOLDEN`] and every output is
//! the state passed through the [`SplitMix64::mix`] finaliser. Integer arithmetic only, so the
//! bit stream is identical on Cortex-M and x86; the float conversions below are exact.

/// A deterministic pseudo-random generator (SplitMix64) for example sets that must be the same
/// on every platform.
#[derive(Clone, Copy, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator with the given seed.
    #[must_use]
    pub const fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The state increment: 2⁶⁴/φ rounded to odd, so the state visits every 64-bit value once.
    pub const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

    /// The SplitMix64 finaliser (a variant of MurmurHash3's fmix64): a bijection of u64 whose
    /// output bits each depend on every input bit. Also the hash that derives independent
    /// streams from a key (hash the key, then [`SplitMix64::from_state`]).
    #[inline]
    #[must_use]
    pub const fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// The generator whose state is `state` (the same as [`new`](Self::new): the seed is the
    /// initial state); named for code that derives a state by hashing.
    #[inline]
    #[must_use]
    pub const fn from_state(state: u64) -> Self {
        Self(state)
    }

    /// The current state: the generator continues as `from_state(state())`.
    #[inline]
    #[must_use]
    pub const fn state(&self) -> u64 {
        self.0
    }

    /// The next 64 random bits: the state advances by [`GOLDEN`](Self::GOLDEN) and is mixed.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(Self::GOLDEN);
        Self::mix(self.0)
    }

    /// Uniform in [0, 1) with 53 random bits: k·2⁻⁵³ for k in 0..2⁵³ (exact).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * UNIT_53
    }

    /// Uniform in (0, 1] with 53 random bits: (k + 1)·2⁻⁵³ (exact), never 0, so its logarithm is
    /// finite (the first uniform of a Box–Muller transform).
    #[inline]
    pub fn next_f64_nonzero(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * UNIT_53
    }

    /// Uniform in (0, 1), symmetric about ½ up to rounding: (k + ½)·2⁻⁵³ rounded to nearest, for
    /// the top 53 bits k. Exact for k < 2⁵² (k + ½ then fits in 53 bits); above, the half
    /// rounds to even, and the one value that would round to 1 (k = 2⁵³ − 1) is replaced by the
    /// largest float below 1, so the result is never 0 or 1.
    #[inline]
    pub fn next_f64_open(&mut self) -> f64 {
        let x = ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        if x < 1.0 { x } else { next_below(1.0) }
    }

    /// Uniform in [lo, hi) for finite lo < hi (lo for lo = hi; not a number in the range, NaN or
    /// ±∞, for NaN or infinite bounds):
    /// lo + (hi − lo)·u with u from [`next_f64`](Self::next_f64). Two corrections keep the
    /// result inside [lo, hi) without changing any other value: a sum that rounds up to hi is
    /// replaced by the largest float below hi, and a width hi − lo that overflows (bounds of
    /// opposite signs near `f64::MAX`) is replaced by the form lo·(1 − u) + hi·u, which cannot.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = self.next_f64();
        let width = hi - lo;
        let x = if width.is_finite() || !(lo.is_finite() && hi.is_finite()) {
            lo + width * u
        } else {
            // 1 − u is exact (u has 53 bits and is below 1).
            lo * (1.0 - u) + hi * u
        };
        if x >= hi && lo < hi {
            next_below(hi)
        } else {
            x
        }
    }
}

/// 2⁻⁵³: the spacing of the 53-bit uniforms.
const UNIT_53: f64 = 1.0 / (1u64 << 53) as f64;

/// The largest f64 below the finite `x`.
fn next_below(x: f64) -> f64 {
    if x == 0.0 {
        -f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() - 1)
    } else {
        f64::from_bits(x.to_bits() + 1)
    }
}
