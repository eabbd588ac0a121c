//! Sensor noise: Poisson shot noise of the photo-electrons plus Gaussian read noise, from a
//! counter-based generator so that every pixel's noise depends only on (seed, view, channel,
//! pixel) — the same image for any number of threads and any order of work.
//!
//! The generator hashes the key with the SplitMix64 finaliser (Steele, Lea and Flood) and
//! continues as a SplitMix64 stream. Gaussians come from the Box–Muller transform. A Poisson
//! count of mean λ < [`POISSON_EXACT_BELOW`] is drawn exactly by inversion of its CDF; above,
//! as the normal N(λ, λ) (rounding is left to the quantiser), whose skewness 1/√λ ≤ 0.18 is
//! invisible next to the read noise and quantisation.

use crate::random::{SplitMix64, box_muller};

/// Means at or above this use the normal approximation of the Poisson distribution.
pub const POISSON_EXACT_BELOW: f64 = 30.0;

/// Cap on the exact Poisson inversion loop: P(X > 200 | λ < 30) < 1e-60.
const POISSON_MAX_COUNT: u32 = 200;

/// Key multipliers of the view, channel and pixel index (odd constants with well-spread bits,
/// from the SplitMix/xxHash families): each key is folded into the state before one
/// [`SplitMix64::mix`].
const VIEW_KEY: u64 = 0xd1b5_4a32_d192_ed03;
const CHANNEL_KEY: u64 = 0xabc9_8388_fb8f_ac03;
const INDEX_KEY: u64 = 0x8cb9_2ba7_2f3d_8dd7;

/// The random stream of one pixel.
#[derive(Clone, Copy, Debug)]
pub struct PixelRng(SplitMix64);

impl PixelRng {
    /// The stream of pixel `index` (row-major) of channel `channel` in view `view`.
    #[inline]
    #[must_use]
    pub fn new(seed: u64, view: u64, channel: u64, index: u64) -> Self {
        let mix = SplitMix64::mix;
        let a = mix(seed.wrapping_add(SplitMix64::GOLDEN));
        let b = mix(a ^ view.wrapping_mul(VIEW_KEY));
        let c = mix(b ^ channel.wrapping_mul(CHANNEL_KEY));
        Self(SplitMix64::from_state(mix(
            c ^ index.wrapping_mul(INDEX_KEY)
        )))
    }

    /// Uniform in (0, 1] (never 0, so its logarithm is finite).
    #[inline]
    pub fn unit(&mut self) -> f64 {
        self.0.next_f64_nonzero()
    }

    /// A standard normal deviate (Box–Muller).
    #[inline]
    pub fn gaussian(&mut self) -> f64 {
        self.gaussian_pair().0
    }

    /// Two independent standard normal deviates (both outputs of one Box–Muller transform).
    #[inline]
    pub fn gaussian_pair(&mut self) -> (f64, f64) {
        let u1 = self.unit();
        box_muller(u1, self.unit())
    }

    /// Shot noise of mean `mean` electrons plus read noise of rms `read` electrons: a Poisson
    /// deviate (as [`PixelRng::poisson`]) plus `read`·N(0, 1), sharing one Box–Muller transform
    /// when the Poisson count is drawn as a normal.
    #[inline]
    pub fn shot_plus_read(&mut self, mean: f64, read: f64) -> f64 {
        if mean >= POISSON_EXACT_BELOW {
            let (a, b) = self.gaussian_pair();
            return mean + mean.sqrt() * a + read * b;
        }
        let shot = self.poisson(mean);
        if read > 0.0 {
            shot + read * self.gaussian()
        } else {
            shot
        }
    }

    /// A Poisson deviate of mean `mean` ≥ 0 (see the module docs for the method).
    #[inline]
    pub fn poisson(&mut self, mean: f64) -> f64 {
        if !(mean > 0.0) {
            return 0.0;
        }
        if mean >= POISSON_EXACT_BELOW {
            return mean + mean.sqrt() * self.gaussian();
        }
        let u = self.unit();
        let mut p = (-mean).exp();
        let mut cdf = p;
        let mut k = 0u32;
        while u > cdf && k < POISSON_MAX_COUNT {
            k += 1;
            p *= mean / f64::from(k);
            cdf += p;
        }
        f64::from(k)
    }
}
