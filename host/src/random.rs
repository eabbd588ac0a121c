//! The seeded generator of the host — synthetic scenes, view generation, sensor noise,
//! cross-validation splits, test fixtures — is the core's [`SplitMix64`] (one generator for the
//! whole workspace, the same stream on every platform). This module adds the one thing the core
//! cannot (it has no `ln`/`cos` without `std`): normal deviates by the Box–Muller transform,
//! with the standard library's math so that every stream stays bit-identical.

use std::f64::consts::TAU;

pub use obscura_core::random::SplitMix64;

/// Two independent standard normal deviates from two independent uniforms (Box–Muller):
/// r = √(−2 ln u₁), (r·cos 2πu₂, r·sin 2πu₂).
///
/// Domain: u₁ ∈ (0, 1] (u₁ = 0 would give r = +∞), u₂ any (only 2πu₂ mod 2π matters; a uniform
/// in [0, 1) gives the full circle). Which uniforms a caller draws is part of its stream:
/// [`standard_normal`] takes 1 − [`SplitMix64::next_f64`] and `next_f64`, the sensor noise two
/// [`SplitMix64::next_f64_nonzero`].
#[inline]
#[must_use]
pub fn box_muller(u1: f64, u2: f64) -> (f64, f64) {
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    (r * c, r * s)
}

/// A standard normal deviate N(0, 1): the first output of [`box_muller`] with u₁ = 1 − u ∈ (0, 1]
/// and u₂ = u' ∈ [0, 1), u and u' two successive [`SplitMix64::next_f64`] draws (the stream of
/// the synthetic scenes and of the tests built on them).
#[inline]
pub fn standard_normal(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64();
    let u2 = rng.next_f64();
    box_muller(u1, u2).0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_muller_matches_its_formula_on_known_uniforms() {
        // u₁ = e^{-1/2}: r = 1; u₂ = 1/8: angle π/4.
        let (a, b) = box_muller((-0.5f64).exp(), 0.125);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((a - h).abs() < 1e-15 && (b - h).abs() < 1e-15, "{a} {b}");
        // u₁ = 1 gives r = 0 exactly.
        assert_eq!(box_muller(1.0, 0.3), (0.0, 0.0));
    }

    #[test]
    fn standard_normal_has_unit_moments() {
        let mut rng = SplitMix64::new(5);
        let n = 200_000;
        let v: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.011, "{mean}");
        assert!((var - 1.0).abs() < 0.016, "{var}");
    }
}
