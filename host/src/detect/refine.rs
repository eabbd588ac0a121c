//! Sub-pixel corner refinement by a point-symmetry fit.
//!
//! # Method
//! Two straight edges crossing at `c`, with alternating colours in the four sectors, form an
//! image that is symmetric under the point reflection `c + u ↦ c − u`, whatever the angle
//! between the edges (so perspective and shear do not matter). Any symmetric blur (defocus,
//! the pixel's area integration, the smoothing below) and any pointwise change of intensity
//! (gain, gamma, *saturation*) keep the symmetry. The corner is therefore the centre about
//! which the image is most nearly point-symmetric:
//!
//! ```text
//! minimise over c, g:   E(c, g) = Σ_u w(u) · r_u²,
//! r_u = S(c + u) − S(c − u) − 2 g·u
//! ```
//!
//! where `S` is the image smoothed with a Gaussian of σ = [`RefineSettings::sigma`]
//! (bilinearly interpolated), `u` runs over the integer offsets of a disc of radius `R` (one of
//! each ± pair), `w(u) = (1 − |u|²/(R+1)²)²` is a biweight that falls smoothly to 0, and `g` is
//! a nuisance gradient that absorbs a linear illumination ramp (glare, vignetting), which would
//! otherwise bias the centre. It is solved by damped Gauss–Newton (Levenberg–Marquardt) with
//! `∂r/∂c = ∇S(c + u) − ∇S(c − u)` (central differences of the interpolated image) and
//! `∂r/∂g = −2u`.
//!
//! Because every sample `c ± u` has the same fractional offset, one bilinear weight set serves
//! the whole window, and the interpolation errors of `S(c + u)` and `S(c − u)` are equal to
//! second order (mirror-image fractional offsets on a mirror-image signal) and cancel in `r_u`:
//! the fit has no central-difference or interpolation bias on sharp edges.
//!
//! # Window and safeguards (HARD-CASES CORNER-3, CORNER-4)
//! The caller chooses `R ≤ 0.45 ×` the smallest distance to a neighbouring corner, so the
//! window holds only the two edges through the corner, and a move limit `≤ 0.4 ×` that
//! distance: a refined corner that would move further is reported [`RefineStatus::NotConverged`]
//! at its initial position. Near the image border `R` shrinks so that no sample is read
//! outside the image; below [`MIN_HALF_WINDOW`] the corner is [`RefineStatus::NearBorder`]. A
//! flat or edge-like window (structure tensor `det < 1e-6 · trace²`, or contrast below
//! [`MIN_CONTRAST`]) is [`RefineStatus::LowContrast`]. Outputs are always finite.
//!
//! # Quality
//! * `residual = sqrt(E / Σw) / contrast` with `contrast = 2 ×` the weighted standard deviation
//!   of the window (bright − dark for an ideal corner): ≈ noise/contrast on a good corner; a
//!   window that is not an X-junction (occlusion, a glare edge, a neighbouring structure) gives
//!   a large value, flagged [`RefineStatus::Asymmetric`] above [`MAX_RESIDUAL`].
//! * `sigma`: the Gauss–Newton standard deviation of the position per axis,
//!   `sqrt(½ tr Cov)` with `Cov = (E / Σw) · (JᵀWJ)⁻¹` restricted to `c` — a relative
//!   uncertainty for weighting, not a calibrated error bar.

use super::smooth::gaussian_kernel;
use crate::imageio::ImageF32;

/// Smallest usable half-window (px): below it the fit has too few samples to separate the
/// corner from the illumination gradient.
pub const MIN_HALF_WINDOW: usize = 2;
/// Contrast below which a window is flat (full-scale units; ≈ 1.3 code values in 8 bits).
pub const MIN_CONTRAST: f64 = 0.005;
/// Normalised symmetry residual above which a converged corner is flagged
/// [`RefineStatus::Asymmetric`]. Good corners score < 0.05 even with 3 DN noise on 8-bit
/// images; half-occluded or glare-cut windows score > 0.3.
pub const MAX_RESIDUAL: f64 = 0.2;
/// The CORNER-4 singularity test: `det(T) < DEGENERATE_RATIO · trace(T)²` for the structure
/// tensor `T` of the window means an edge or a flat patch, not a corner.
const DEGENERATE_RATIO: f64 = 1e-6;
/// Iteration cap of the damped Gauss–Newton loop.
const MAX_ITERATIONS: usize = 30;
/// Convergence: a position step below this (px) ends the loop.
const STEP_TOLERANCE: f64 = 1e-4;
/// A converged position farther than this fraction of the move limit from the start is
/// treated as pinned against the limit (the true minimum lies beyond): not converged.
const PINNED_FRACTION: f64 = 0.95;
/// Least room (px) left for the centre to move when a window near the border is shrunk.
const MIN_MOVE_MARGIN: i64 = 2;
/// Initial Levenberg–Marquardt damping relative to the diagonal.
const INITIAL_DAMPING: f64 = 1e-3;

/// What became of one corner's refinement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RefineStatus {
    /// Converged with a symmetric window: the position is sub-pixel accurate.
    Converged,
    /// Converged, but the window is not point-symmetric (residual above [`MAX_RESIDUAL`]):
    /// the position may be off; down-weight or drop it.
    Asymmetric,
    /// Too close to the image border for a window of [`MIN_HALF_WINDOW`]: the position is the
    /// unrefined estimate.
    NearBorder,
    /// Flat or edge-like window: the position is the unrefined estimate.
    LowContrast,
    /// Diverged, or would move further than allowed: the position is the unrefined estimate.
    NotConverged,
}

impl RefineStatus {
    /// `true` when the position was refined (`Converged` or `Asymmetric`).
    #[must_use]
    #[inline]
    pub fn is_refined(self) -> bool {
        matches!(self, Self::Converged | Self::Asymmetric)
    }

    /// The stable lower-case name used in `corners.json`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "ok",
            Self::Asymmetric => "asymmetric",
            Self::NearBorder => "near_border",
            Self::LowContrast => "low_contrast",
            Self::NotConverged => "not_converged",
        }
    }

    /// Parses [`Self::as_str`]'s names.
    #[must_use]
    pub fn from_name(s: &str) -> Option<Self> {
        Some(match s {
            "ok" => Self::Converged,
            "asymmetric" => Self::Asymmetric,
            "near_border" => Self::NearBorder,
            "low_contrast" => Self::LowContrast,
            "not_converged" => Self::NotConverged,
            _ => return None,
        })
    }
}

/// Tuning of the refinement (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineSettings {
    /// σ (px) of the Gaussian applied before the fit. It removes noise and makes bilinear
    /// interpolation accurate; it cannot bias the centre (a symmetric blur keeps the symmetry).
    pub sigma: f32,
    /// Largest half-window (px). Cost grows as its square.
    pub max_half_window: usize,
    /// Half-window as a fraction of the smallest neighbour distance (≤ 0.5, CORNER-3).
    pub window_fraction: f64,
    /// Move limit as a fraction of the smallest neighbour distance (≤ 0.5, CORNER-3).
    pub max_move_fraction: f64,
}

impl Default for RefineSettings {
    fn default() -> Self {
        Self {
            sigma: 1.0,
            max_half_window: 9,
            window_fraction: 0.45,
            max_move_fraction: 0.4,
        }
    }
}

/// One refined corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Refined {
    /// Position (px, full resolution; always finite).
    pub(crate) pos: [f64; 2],
    /// Per-axis standard deviation estimate (px).
    pub(crate) sigma: f64,
    /// Normalised symmetry residual.
    pub(crate) residual: f64,
    /// Window contrast (full-scale units).
    pub(crate) contrast: f64,
    /// Half-window used (px).
    pub(crate) half_window: usize,
    /// Outcome.
    pub(crate) status: RefineStatus,
}

/// Normal equations of one evaluation: `A = JᵀWJ` (4×4, symmetric), `b = JᵀWr`.
#[derive(Clone, Copy, Debug)]
struct Eval {
    cost: f64,
    sum_w: f64,
    a: [[f64; 4]; 4],
    b: [f64; 4],
    contrast: f64,
}

/// Reusable buffers for refining many corners without allocating.
#[derive(Debug, Default)]
pub(crate) struct Refiner {
    kernel: Vec<f32>,
    kernel_sigma: f32,
    raw: Vec<f32>,
    tmp: Vec<f32>,
    smooth: Vec<f32>,
    /// Smoothed region: origin (image px) and size.
    ox: i64,
    oy: i64,
    rw: usize,
    rh: usize,
    /// Extent (image px, inclusive) inside which samples are valid.
    vx: (i64, i64),
    vy: (i64, i64),
    lattice: Vec<f64>,
    offsets: Vec<(i32, i32, f64)>,
    offsets_r: usize,
}

impl Refiner {
    /// Refines the corner near `init` (full-resolution px) with half-window `half_window` and
    /// move limit `max_move` (px).
    pub(crate) fn refine(
        &mut self,
        img: &ImageF32,
        init: [f64; 2],
        half_window: usize,
        max_move: f64,
        sigma: f32,
    ) -> Refined {
        let (w, h) = (img.width() as i64, img.height() as i64);
        let fallback = |status, half_window| Refined {
            pos: clamp_to_image(init, w, h),
            sigma: f64::from(u16::MAX),
            residual: f64::from(u16::MAX),
            contrast: 0.0,
            half_window,
            status,
        };
        if !init[0].is_finite() || !init[1].is_finite() || !max_move.is_finite() || w < 1 || h < 1
        {
            return fallback(RefineStatus::NotConverged, 0);
        }
        let (ix, iy) = (init[0].floor() as i64, init[1].floor() as i64);
        // Room to the border: samples reach n − R − 1 .. n + R + 2 around the moving centre n.
        let room = [ix - 1, w - 3 - ix, iy - 1, h - 3 - iy].into_iter().min().unwrap_or(0);
        let wanted_margin = max_move.max(0.5).ceil() as i64 + 1;
        // Keep the full window if possible and give up move room first (down to
        // MIN_MOVE_MARGIN), then shrink the window.
        let r = (half_window as i64).min(room - MIN_MOVE_MARGIN);
        if r < MIN_HALF_WINDOW as i64 {
            return fallback(RefineStatus::NearBorder, r.max(0) as usize);
        }
        let margin = wanted_margin.min(room - r);
        let max_move = max_move.max(0.5).min((margin - 1) as f64);
        let r = r as usize;
        self.prepare(img, ix, iy, margin, r, sigma);

        let mut c = [init[0], init[1]];
        let mut g = [0.0f64; 2];
        let Some(mut cur) = self.eval(c, g, r) else {
            return fallback(RefineStatus::NotConverged, r);
        };
        if !(cur.contrast >= MIN_CONTRAST) || !cornerness_ok(&cur.a) {
            return fallback(RefineStatus::LowContrast, r);
        }
        let mut lambda = INITIAL_DAMPING;
        let mut converged = false;
        for _ in 0..MAX_ITERATIONS {
            let mut m = cur.a;
            for (k, row) in m.iter_mut().enumerate() {
                row[k] *= 1.0 + lambda;
            }
            let Some(step) = solve4(&m, &cur.b) else {
                lambda *= 10.0;
                if lambda > 1e6 {
                    break;
                }
                continue;
            };
            let c_new = [c[0] - step[0], c[1] - step[1]];
            let g_new = [g[0] - step[2], g[1] - step[3]];
            let moved = (c_new[0] - init[0]).hypot(c_new[1] - init[1]);
            let trial = if moved <= max_move {
                self.eval(c_new, g_new, r)
            } else {
                None
            };
            match trial {
                Some(e) if e.cost <= cur.cost => {
                    let dc = step[0].hypot(step[1]);
                    c = c_new;
                    g = g_new;
                    cur = e;
                    lambda = (lambda * 0.1).max(1e-9);
                    if dc < STEP_TOLERANCE {
                        converged = true;
                        break;
                    }
                }
                _ => {
                    lambda *= 10.0;
                    if lambda > 1e6 {
                        // No step lowers the cost: the current point is a minimum to the
                        // precision of the arithmetic.
                        converged = true;
                        break;
                    }
                }
            }
        }
        // A minimum pinned against the move limit is the limit, not the corner.
        let moved = (c[0] - init[0]).hypot(c[1] - init[1]);
        if !converged || moved > PINNED_FRACTION * max_move {
            return fallback(RefineStatus::NotConverged, r);
        }
        // Cornerness and contrast (CORNER-4): the c-block of JᵀWJ is 4× the window's
        // structure tensor at the optimum.
        if !(cur.contrast >= MIN_CONTRAST) || !cornerness_ok(&cur.a) {
            return fallback(RefineStatus::LowContrast, r);
        }
        let rms = (cur.cost / cur.sum_w).max(0.0).sqrt();
        let residual = rms / cur.contrast;
        let sigma_pos = match inverse4(&cur.a) {
            Some(inv) => {
                let s2 = cur.cost / cur.sum_w;
                (0.5 * s2 * (inv[0][0] + inv[1][1])).max(0.0).sqrt()
            }
            None => f64::from(u16::MAX),
        };
        if !(c[0].is_finite() && c[1].is_finite()) {
            return fallback(RefineStatus::NotConverged, r);
        }
        Refined {
            pos: c,
            sigma: if sigma_pos.is_finite() {
                sigma_pos
            } else {
                f64::from(u16::MAX)
            },
            residual: if residual.is_finite() {
                residual
            } else {
                f64::from(u16::MAX)
            },
            contrast: cur.contrast,
            half_window: r,
            status: if residual <= MAX_RESIDUAL {
                RefineStatus::Converged
            } else {
                RefineStatus::Asymmetric
            },
        }
    }

    /// Extracts and smooths the region the fit may read, and the offset table for `r`.
    fn prepare(&mut self, img: &ImageF32, ix: i64, iy: i64, margin: i64, r: usize, sigma: f32) {
        if self.kernel.is_empty() || self.kernel_sigma.to_bits() != sigma.to_bits() {
            gaussian_kernel(sigma, &mut self.kernel);
            self.kernel_sigma = sigma;
        }
        let k = (self.kernel.len() / 2) as i64;
        let ri = r as i64;
        self.vx = (ix - margin - ri - 1, ix + margin + ri + 2);
        self.vy = (iy - margin - ri - 1, iy + margin + ri + 2);
        self.ox = self.vx.0 - k;
        self.oy = self.vy.0 - k;
        self.rw = (self.vx.1 - self.vx.0 + 1 + 2 * k) as usize;
        self.rh = (self.vy.1 - self.vy.0 + 1 + 2 * k) as usize;
        let (w, h) = (img.width() as i64, img.height() as i64);
        self.raw.clear();
        for yy in 0..self.rh as i64 {
            let y = (self.oy + yy).clamp(0, h - 1) as usize;
            let row = img.row(y).unwrap_or(&[]);
            for xx in 0..self.rw as i64 {
                let x = (self.ox + xx).clamp(0, w - 1) as usize;
                let v = row.get(x).copied().unwrap_or(0.0);
                self.raw.push(if v.is_finite() { v } else { 0.0 });
            }
        }
        super::smooth::blur(
            &self.raw,
            self.rw,
            self.rh,
            &self.kernel,
            &mut self.tmp,
            &mut self.smooth,
        );
        if self.offsets_r != r || self.offsets.is_empty() {
            self.offsets.clear();
            let ri = r as i32;
            let scale = 1.0 / ((r + 1) * (r + 1)) as f64;
            for uy in 0..=ri {
                for ux in -ri..=ri {
                    if uy == 0 && ux <= 0 {
                        continue;
                    }
                    let d2 = f64::from(ux * ux + uy * uy);
                    if d2 > f64::from(ri * ri) {
                        continue;
                    }
                    let t = 1.0 - d2 * scale;
                    self.offsets.push((ux, uy, t * t));
                }
            }
            self.offsets_r = r;
        }
    }

    /// Smoothed sample at integer image coordinates (inside the prepared region).
    #[inline]
    fn at(&self, x: i64, y: i64) -> f64 {
        let (xx, yy) = (x - self.ox, y - self.oy);
        if xx < 0 || yy < 0 || xx >= self.rw as i64 || yy >= self.rh as i64 {
            return 0.0;
        }
        f64::from(
            self.smooth
                .get(yy as usize * self.rw + xx as usize)
                .copied()
                .unwrap_or(0.0),
        )
    }

    /// Residuals and normal equations at `(c, g)`; `None` if the window leaves the region.
    fn eval(&mut self, c: [f64; 2], g: [f64; 2], r: usize) -> Option<Eval> {
        let (nx, ny) = (c[0].floor(), c[1].floor());
        let (fx, fy) = (c[0] - nx, c[1] - ny);
        let (nx, ny) = (nx as i64, ny as i64);
        let ri = r as i64;
        if nx - ri - 1 < self.vx.0
            || nx + ri + 2 > self.vx.1
            || ny - ri - 1 < self.vy.0
            || ny + ri + 2 > self.vy.1
        {
            return None;
        }
        // Interpolated lattice B(n + d), |d| ≤ R + 1.
        let side = 2 * r + 3;
        let (w00, w10, w01, w11) = ((1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy);
        let mut lattice = std::mem::take(&mut self.lattice);
        lattice.clear();
        for dy in -(ri + 1)..=ri + 1 {
            let y = ny + dy;
            for dx in -(ri + 1)..=ri + 1 {
                let x = nx + dx;
                lattice.push(
                    w00 * self.at(x, y)
                        + w10 * self.at(x + 1, y)
                        + w01 * self.at(x, y + 1)
                        + w11 * self.at(x + 1, y + 1),
                );
            }
        }
        let o = (r + 1) as i64;
        let s = side as i64;
        let b_at = |dx: i64, dy: i64| lattice.get(((dy + o) * s + dx + o) as usize).copied().unwrap_or(0.0);
        let mut a = [[0.0f64; 4]; 4];
        let mut bv = [0.0f64; 4];
        let (mut cost, mut sum_w, mut s1, mut s2) = (0.0, 0.0, 0.0, 0.0);
        for &(ux, uy, wt) in &self.offsets {
            let (ux, uy) = (i64::from(ux), i64::from(uy));
            let bp = b_at(ux, uy);
            let bm = b_at(-ux, -uy);
            let gpx = 0.5 * (b_at(ux + 1, uy) - b_at(ux - 1, uy));
            let gpy = 0.5 * (b_at(ux, uy + 1) - b_at(ux, uy - 1));
            let gmx = 0.5 * (b_at(-ux + 1, -uy) - b_at(-ux - 1, -uy));
            let gmy = 0.5 * (b_at(-ux, -uy + 1) - b_at(-ux, -uy - 1));
            let (fux, fuy) = (ux as f64, uy as f64);
            let res = bp - bm - 2.0 * (g[0] * fux + g[1] * fuy);
            let j = [gpx - gmx, gpy - gmy, -2.0 * fux, -2.0 * fuy];
            for p in 0..4 {
                let wj = wt * j[p];
                bv[p] += wj * res;
                for q in p..4 {
                    a[p][q] += wj * j[q];
                }
            }
            cost += wt * res * res;
            sum_w += wt;
            s1 += wt * (bp + bm);
            s2 += wt * (bp * bp + bm * bm);
        }
        self.lattice = lattice;
        for p in 0..4 {
            for q in 0..p {
                a[p][q] = a[q][p];
            }
        }
        if !(sum_w > 0.0) || !cost.is_finite() {
            return None;
        }
        let mean = s1 / (2.0 * sum_w);
        let var = (s2 / (2.0 * sum_w) - mean * mean).max(0.0);
        Some(Eval {
            cost,
            sum_w,
            a,
            b: bv,
            contrast: 2.0 * var.sqrt(),
        })
    }
}

/// The CORNER-4 test on the position block of `JᵀWJ` (4× the structure tensor at a
/// symmetric centre): `det > DEGENERATE_RATIO · trace²`.
#[must_use]
fn cornerness_ok(a: &[[f64; 4]; 4]) -> bool {
    let (t00, t01, t11) = (a[0][0], a[0][1], a[1][1]);
    let det = t00 * t11 - t01 * t01;
    let tr = t00 + t11;
    tr > 0.0 && det > DEGENERATE_RATIO * tr * tr
}

/// Clamps a position into the accepted range `[−0.5, w − 0.5] × [−0.5, h − 0.5]`; non-finite
/// coordinates become 0.
#[must_use]
fn clamp_to_image(p: [f64; 2], w: i64, h: i64) -> [f64; 2] {
    let cl = |v: f64, n: i64| {
        if v.is_finite() {
            v.clamp(-0.5, (n as f64 - 0.5).max(-0.5))
        } else {
            0.0
        }
    };
    [cl(p[0], w), cl(p[1], h)]
}

/// Solves the symmetric positive-definite 4×4 system `m x = b` by Cholesky; `None` if `m` is
/// not numerically positive definite.
#[must_use]
fn solve4(m: &[[f64; 4]; 4], b: &[f64; 4]) -> Option<[f64; 4]> {
    let l = cholesky4(m)?;
    let mut y = [0.0; 4];
    for i in 0..4 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; 4];
    for i in (0..4).rev() {
        let mut s = y[i];
        for k in i + 1..4 {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Lower Cholesky factor of a symmetric 4×4 matrix, `None` unless every pivot is positive
/// relative to the matrix scale.
#[must_use]
fn cholesky4(m: &[[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let scale = (0..4).map(|i| m[i][i].abs()).fold(0.0, f64::max);
    if !(scale > 0.0) || !scale.is_finite() {
        return None;
    }
    let mut l = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..=i {
            let mut s = m[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if !(s > scale * 1e-14) {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// Inverse of a symmetric positive-definite 4×4 matrix (column by column).
#[must_use]
fn inverse4(m: &[[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let mut inv = [[0.0; 4]; 4];
    for j in 0..4 {
        let mut e = [0.0; 4];
        e[j] = 1.0;
        let col = solve4(m, &e)?;
        for i in 0..4 {
            inv[i][j] = col[i];
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve4_solves() {
        let m = [
            [4.0, 1.0, 0.0, 0.5],
            [1.0, 3.0, 0.2, 0.0],
            [0.0, 0.2, 2.0, 0.1],
            [0.5, 0.0, 0.1, 1.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = (0..4).map(|i| (0..4).map(|k| m[i][k] * x[k]).sum()).collect();
        let s = solve4(&m, &[b[0], b[1], b[2], b[3]]).unwrap();
        for i in 0..4 {
            assert!((s[i] - x[i]).abs() < 1e-12);
        }
        assert!(solve4(&[[0.0; 4]; 4], &[1.0; 4]).is_none());
    }

    #[test]
    fn symmetric_x_junction_is_found() {
        // An ideal axis-aligned junction centred at (20.3, 19.6), area-sampled 8×8.
        let (cx, cy) = (20.3, 19.6);
        let img = ImageF32::from_fn(40, 40, |x, y| {
            let mut acc = 0.0;
            for sy in 0..8 {
                for sx in 0..8 {
                    let px = x as f64 - 0.5 + (sx as f64 + 0.5) / 8.0 - cx;
                    let py = y as f64 - 0.5 + (sy as f64 + 0.5) / 8.0 - cy;
                    acc += if (px > 0.0) == (py > 0.0) { 0.8 } else { 0.2 };
                }
            }
            (acc / 64.0) as f32
        });
        let mut r = Refiner::default();
        let out = r.refine(&img, [21.0, 19.0], 6, 3.0, 1.0);
        assert_eq!(out.status, RefineStatus::Converged);
        assert!((out.pos[0] - cx).abs() < 0.01 && (out.pos[1] - cy).abs() < 0.01, "{out:?}");
        // A flat image is refused without NaN.
        let flat = ImageF32::filled(40, 40, 0.5);
        let out = r.refine(&flat, [20.0, 20.0], 6, 3.0, 1.0);
        assert!(!out.status.is_refined());
        assert!(out.pos.iter().all(|v| v.is_finite()));
        // A corner at the border is flagged, not read out of bounds.
        let out = r.refine(&img, [0.2, 39.4], 6, 3.0, 1.0);
        assert_eq!(out.status, RefineStatus::NearBorder);
    }
}
