//! The Newton start of the batch undistortion: a Chebyshev interpolant of the inverse of the
//! lens's *radial* map, fitted once per batch over the distorted radii the batch contains.
//!
//! For a radial map r ↦ r_d = g(r) (increasing on the fit range) the start is
//!
//! ```text
//! x₀ = s(|x_d|²)·x_d,   s(q) = g⁻¹(√q)/√q   (the undistorted-to-distorted radius ratio)
//! ```
//!
//! s is even in r_d, so it is smooth in q = r_d²; it is interpolated at [`START_NODES`]
//! Chebyshev nodes of [0, q_max] and evaluated by Clenshaw's recurrence (branch-free,
//! vectorised). g⁻¹ at each node is found by bisection on the fit range, so the interpolant
//! costs [`START_NODES`] × [`BISECTIONS`] evaluations of g once per batch (≈ 10 µs in f64).
//! For the OpenCV models the tangential and thin-prism terms are left out of g: the start is
//! then off by about |p|·r², which two Newton steps remove (quadratic convergence:
//! 10⁻³ → 10⁻⁶ → 10⁻¹²). Outside [0, q_max] the interpolant is clamped; the start only
//! shortens the iteration, the accuracy and the status come from the residual test.

use crate::math::{Real, c};

use super::lanes::{LANES, Lane};

/// Chebyshev nodes of the start interpolant. 12 nodes resolve s(q) of ordinary lenses to
/// 10⁻⁶–10⁻⁴ relative (measured on the bench cameras), below the tangential error it
/// leaves anyway.
pub const START_NODES: usize = 12;

/// Bisection steps for g⁻¹ at each node: the bracket [0, r_hi] shrinks to 2⁻⁶⁴·r_hi, below
/// one ulp of f64 for any r_hi, so the node values are exact to the precision.
pub const BISECTIONS: u32 = 64;

/// A fitted start s(q) (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseStart<S> {
    /// Chebyshev coefficients c₀ … c_{n−1} of s on [0, q_max] (c₀ already halved).
    coefficients: [S; START_NODES],
    /// 2/q_max: t = q·(2/q_max) − 1 maps [0, q_max] onto [−1, 1].
    two_over_q_max: S,
}

impl<S: Real> InverseStart<S> {
    /// The interpolant of s(q) = g⁻¹(√q)/√q on q ∈ [0, rd_max²], for an increasing radial map
    /// `g` on [0, `r_hi`] with g(0) = 0 and g′(0) = 1. Where g never reaches a node's radius
    /// on [0, r_hi] the node takes r_hi (the start is only a start). `rd_max` is clamped to a
    /// tiny positive value so the map is defined.
    pub(crate) fn fit(g: impl Fn(S) -> S, r_hi: S, rd_max: S) -> Self {
        let tiny = S::EPSILON.sqrt();
        let rd_max = if rd_max > tiny && rd_max.is_finite() {
            rd_max
        } else {
            tiny
        };
        let q_max = rd_max * rd_max;
        let mut values = [S::ONE; START_NODES];
        let n = c::<S>(START_NODES as f64);
        for (j, v) in values.iter_mut().enumerate() {
            let angle = S::PI * (c::<S>(j as f64) + S::HALF) / n;
            let q = q_max * S::HALF * (S::ONE + angle.cos());
            let rd = q.sqrt();
            let (mut lo, mut hi) = (S::ZERO, r_hi);
            for _ in 0..BISECTIONS {
                let mid = S::HALF * (lo + hi);
                if g(mid) < rd {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let r = S::HALF * (lo + hi);
            let s = r / rd;
            *v = if s.is_finite() && s > S::ZERO {
                s
            } else {
                S::ONE
            };
        }
        // c_k = (2/n)·Σ_j s_j·cos(πk(j + ½)/n), c₀ halved for the Clenshaw sum.
        let mut coefficients = [S::ZERO; START_NODES];
        for (k, ck) in coefficients.iter_mut().enumerate() {
            let mut sum = S::ZERO;
            for (j, &v) in values.iter().enumerate() {
                let angle = S::PI * c::<S>(k as f64) * (c::<S>(j as f64) + S::HALF) / n;
                sum += v * angle.cos();
            }
            *ck = S::TWO * sum / n;
        }
        coefficients[0] *= S::HALF;
        Self {
            coefficients,
            two_over_q_max: S::TWO / q_max,
        }
    }

    /// s(q) for every lane (q clamped to the fit range; NaN stays NaN).
    #[inline(always)]
    pub(crate) fn eval(&self, q: &Lane<S>) -> Lane<S> {
        let mut out = *q;
        let cf = &self.coefficients;
        for i in 0..LANES {
            let t = q[i] * self.two_over_q_max - S::ONE;
            let t = if t > S::ONE { S::ONE } else { t };
            let two_t = t + t;
            let mut b1 = S::ZERO;
            let mut b2 = S::ZERO;
            for k in (1..START_NODES).rev() {
                let b0 = cf[k] + two_t * b1 - b2;
                b2 = b1;
                b1 = b0;
            }
            out[i] = cf[0] + t * b1 - b2;
        }
        out
    }
}
