//! Outlier corners: residuals far beyond a robust estimate of the noise.
//!
//! At a solution, the per-coordinate noise is estimated from *all* corners (outliers
//! included) by the median absolute residual, σ̂ = 1.4826·median|e_i| (MAD; exact for Gaussian
//! noise, unaffected by up to half of the corners being wrong). A corner is an outlier when its
//! residual distance exceeds τ = max(k·σ̂, [`FLOOR_PX`]) with k = [`DEFAULT_THRESHOLD`] = 5:
//! for Gaussian noise P(‖e‖ > 5σ) = exp(−12.5) ≈ 3.7e-6 per corner, so a clean set of 10⁴
//! corners loses none with probability 96 %. Outliers get weight 0 and the problem is solved
//! again from the current solution, until the set of outliers no longer changes (a corner can
//! come back), at most [`DEFAULT_MAX_ROUNDS`] times. A view with more than half of its corners
//! flagged is inconsistent with the others as a whole (a mis-ordered board, another board) and
//! is reported as such.

/// 1/Φ⁻¹(3/4): the MAD of a Gaussian is 0.6745σ.
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;
/// k: outliers are beyond k·σ̂.
pub const DEFAULT_THRESHOLD: f64 = 5.0;
/// Smallest threshold (px): residuals below 1e-3 px are never outliers, so noise-free data
/// (σ̂ at rounding level) lose nothing.
pub const FLOOR_PX: f64 = 1e-3;
/// Re-solves at most this many times.
pub const DEFAULT_MAX_ROUNDS: usize = 5;

/// Options of the outlier stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustOptions {
    /// Detect and drop outliers (false: plain least squares, like OpenCV).
    pub enabled: bool,
    /// k of τ = k·σ̂.
    pub threshold: f64,
    /// Re-solve rounds.
    pub max_rounds: usize,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            enabled: true,
            threshold: DEFAULT_THRESHOLD,
            max_rounds: DEFAULT_MAX_ROUNDS,
        }
    }
}

/// σ̂ = 1.4826·median of |e| over both coordinates of every residual (0 for none).
#[must_use]
pub fn robust_sigma(residuals: &[Vec<[f64; 2]>]) -> f64 {
    let mut a: Vec<f64> = residuals
        .iter()
        .flatten()
        .flat_map(|e| [e[0].abs(), e[1].abs()])
        .filter(|x| x.is_finite())
        .collect();
    if a.is_empty() {
        return 0.0;
    }
    a.sort_by(f64::total_cmp);
    let m = a.len();
    let median = if m % 2 == 1 {
        a[m / 2]
    } else {
        0.5 * (a[m / 2 - 1] + a[m / 2])
    };
    MAD_TO_SIGMA * median
}

/// The threshold τ = max(k·σ̂, floor).
#[must_use]
pub fn threshold(sigma: f64, k: f64) -> f64 {
    (k * sigma).max(FLOOR_PX)
}

/// Per view and corner: whether ‖e‖ > τ.
#[must_use]
pub fn classify(residuals: &[Vec<[f64; 2]>], tau: f64) -> Vec<Vec<bool>> {
    residuals
        .iter()
        .map(|v| v.iter().map(|e| !(e[0].hypot(e[1]) <= tau)).collect())
        .collect()
}
