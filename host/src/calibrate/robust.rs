//! Outlier corners: residuals far beyond a robust estimate of the noise.
//!
//! At a solution, the per-coordinate noise is estimated from *all* corners (outliers
//! included) by the median absolute residual, σ̂ = 1.4826·median|e_i| (MAD; exact for Gaussian
//! noise, unaffected by up to half of the corners being wrong). A corner is an outlier when
//! 1. its residual distance exceeds τ = max(k·σ̂, [`FLOOR_PX`]) with k = [`DEFAULT_THRESHOLD`]
//!    = 5: for Gaussian noise P(‖e‖ > 5σ) = exp(−12.5) ≈ 3.7e-6 per corner, so a clean set of
//!    10⁴ corners loses none with probability 96 %; **and**
//! 2. it is *isolated*: its residual differs by more than τ from the component-wise median of
//!    the residuals of its grid neighbours in the same view (the up to 8 corners one step
//!    away on the board, at least [`MIN_NEIGHBOURS`] of them; with fewer, test 1 alone
//!    decides). A bad corner (a mis-detection, a reflection) stands out from its neighbours;
//!    a model misfit moves neighbouring corners alike (the residual field is smooth), so the
//!    corners of a steep or edge view where the model fits worst are not outliers — they are
//!    misfit, reported by [`super::misfit`] and kept in the fit.
//!
//! Outliers get weight 0 and the problem is solved again from the current solution, until the
//! set of outliers no longer changes (a corner can come back), at most [`DEFAULT_MAX_ROUNDS`]
//! times. Views are never dropped for their count of outliers: only a measured labelling
//! error drops a view ([`super::labelling`]).

/// 1/Φ⁻¹(3/4): the MAD of a Gaussian is 0.6745σ.
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;
/// k: outliers are beyond k·σ̂.
pub const DEFAULT_THRESHOLD: f64 = 5.0;
/// Smallest threshold (px): residuals below 1e-3 px are never outliers, so noise-free data
/// (σ̂ at rounding level) lose nothing.
pub const FLOOR_PX: f64 = 1e-3;
/// Fewest grid neighbours for the isolation test: with 3 the median of their residuals is
/// still robust to one bad neighbour.
pub const MIN_NEIGHBOURS: usize = 3;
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

/// Per view and corner: whether the corner is an outlier (module docs: ‖e‖ > τ and, with at
/// least [`MIN_NEIGHBOURS`] grid neighbours, ‖e − median of the neighbours' e‖ > τ).
/// `indices[k][c]` is the board index of corner c of view k on a board of `cols` corners per
/// row; `residuals` has the same shape.
#[must_use]
pub fn classify_isolated(
    residuals: &[Vec<[f64; 2]>],
    indices: &[Vec<usize>],
    cols: usize,
    tau: f64,
) -> Vec<Vec<bool>> {
    let cols = cols.max(1);
    residuals
        .iter()
        .zip(indices)
        .map(|(res, idx)| {
            let at: std::collections::HashMap<usize, [f64; 2]> =
                idx.iter().copied().zip(res.iter().copied()).collect();
            res.iter()
                .zip(idx)
                .map(|(e, &i)| {
                    if e[0].hypot(e[1]) <= tau {
                        return false;
                    }
                    let (r, c) = ((i / cols) as i64, (i % cols) as i64);
                    let mut xs = Vec::with_capacity(8);
                    let mut ys = Vec::with_capacity(8);
                    for dr in -1..=1_i64 {
                        for dc in -1..=1_i64 {
                            let (nr, nc) = (r + dr, c + dc);
                            if (dr, dc) == (0, 0) || nr < 0 || nc < 0 || nc >= cols as i64 {
                                continue;
                            }
                            if let Some(f) = at.get(&((nr as usize) * cols + nc as usize))
                                && f[0].is_finite()
                                && f[1].is_finite()
                            {
                                xs.push(f[0]);
                                ys.push(f[1]);
                            }
                        }
                    }
                    if xs.len() < MIN_NEIGHBOURS {
                        return true;
                    }
                    let (mx, my) = (median(&mut xs), median(&mut ys));
                    !((e[0] - mx).hypot(e[1] - my) <= tau)
                })
                .collect()
        })
        .collect()
}

/// The median of a non-empty slice (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len();
    match m {
        0 => 0.0,
        _ if m % 2 == 1 => v[m / 2],
        _ => 0.5 * (v[m / 2 - 1] + v[m / 2]),
    }
}
