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
//! the whole window, and the second-order interpolation errors of `S(c + u)` and `S(c − u)`
//! are equal (the same offset on a mirror-image signal) and cancel in `r_u`: there is no
//! central-difference bias of the kind gradient methods have on sharp edges. What remains is
//! a third-order term that depends on the sub-pixel phase; it is largest for sharp edges
//! aligned with the pixel grid, measured ≤ 0.015 px at σ = 1.5 with R ≥ 6 (it shrinks as R
//! grows) and ≈ 0.005 px on rotated boards.
//!
//! # Window and safeguards (hard-cases CORNER-3, CORNER-4)
//! The caller chooses `R ≤ 0.45 ×` the smallest distance to a neighbouring corner, so the
//! window holds only the two edges through the corner, and a move limit `≤ 0.4 ×` that
//! distance: a refined corner that would move further is reported [`RefineStatus::NotConverged`]
//! at its initial position. Near the image border `R` shrinks so that no sample is read
//! outside the image; below [`MIN_HALF_WINDOW`] the window is clipped (next section). A
//! flat or edge-like window (structure tensor `det < 1e-6 · trace²`, or contrast below
//! [`MIN_CONTRAST`]) is [`RefineStatus::LowContrast`]. Outputs are always finite.
//!
//! # Near the border: the clipped window
//! Where a disc of radius [`MIN_HALF_WINDOW`] (with its move margin) no longer fits, the
//! window is clipped to the box `|u_x| ≤ r_x`, `|u_y| ≤ r_y` that the image holds, keeping the
//! disc `|u| ≤ R` and its weights: `r_a = min(R, n_a − m, size_a − 2 − m − n_a)` on each axis
//! `a`, with `n` the start pixel and `m` = `CLIPPED_MOVE_MARGIN` = 1 px (the move limit is
//! then 1 px). The clipped set is still symmetric under `u ↦ −u`, so `E(c, g)` keeps its
//! minimum at the centre of symmetry: the estimator is the same, on fewer samples. Two
//! details differ from the disc:
//! * the outer lattice line that only feeds the central-difference gradient of the outermost
//!   samples may lie outside the image; it is extrapolated linearly, which makes that
//!   gradient one-sided (it changes the Gauss–Newton steps, not the residuals);
//! * the fit must be conditioned in both directions: the position information left after
//!   eliminating `g` (a Schur complement of `JᵀWJ`) must have
//!   `λ_min ≥ CLIPPED_MIN_ISOTROPY · λ_max`, and the residual must be below
//!   [`MAX_RESIDUAL`]. A clipped window always holds both sides of every line through its
//!   centre (point symmetry); what can fail is an edge that crosses it over too few pixels.
//!   A clipped corner that fails either test is [`RefineStatus::NearBorder`] (left out, never
//!   a doubtful position).
//!
//! Domain: `r_x, r_y ≥` [`MIN_CLIPPED_HALF_WIDTH`], i.e. corners farther than
//! [`BORDER_REACH_PX`] = 3.5 px from the image edge. The smoothing near the border replicates
//! the edge pixels, which biases the samples within ≈ 3σ of the border slightly: measured
//! ≤ 0.082 px on clean synthetic corners from the reach inward and RMS 0.023 px on the
//! rendered border corners of `partial-border` (vs ≈ 0.01 px inside).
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
/// Default iteration cap of the damped Gauss–Newton loop ([`RefineSettings::max_iterations`]).
pub const MAX_ITERATIONS: usize = 30;
/// Convergence: a position step below this (px) ends the loop.
const STEP_TOLERANCE: f64 = 1e-4;
/// A converged position farther than this fraction of the move limit from the start is
/// treated as pinned against the limit (the true minimum lies beyond): not converged.
const PINNED_FRACTION: f64 = 0.95;
/// Largest move margin (px) around the start for a [`Source::Raw`] image, whose patch is
/// smoothed per corner: the move limit is then at most this − 1 px.
const RAW_MOVE_MARGIN: i64 = 6;
/// Raw samples at or above this (full scale 1.0) are clipped: the top code value of 8-bit
/// (254.5/255) and 16-bit images.
const SATURATION_LEVEL: f32 = 1.0 - 0.5 / 255.0;
/// Fraction of clipped samples in the window above which the saturation test applies.
const SATURATED_FRACTION: f64 = 0.05;
/// Illumination change across the window (2·|g|·R), relative to the contrast, above which a
/// clipped window is flagged.
const GRADIENT_FRACTION: f64 = 0.1;
/// Least room (px) left for the centre to move when a window near the border is shrunk.
const MIN_MOVE_MARGIN: i64 = 2;
/// A corner farther than this from every image border (px, from the image edge at −0.5 or
/// size − 0.5) can be refined: its clipped window (module docs, "Near the border") keeps
/// [`MIN_CLIPPED_HALF_WIDTH`] px on each side of the centre plus the move margin (1 px)
/// plus the pixel's half width: on the low side the start must lie in pixel
/// `n ≥ m + r_min`, i.e. `x ≥ m + r_min` = 3 px from the centre of pixel 0, 3.5 px from the
/// image edge (the high side is the mirror image). Measured on clean corners from this reach
/// inward: ≤ 0.082 px from the truth on supersampled junctions at four angles on all four
/// borders (`detect_robustness`), RMS 0.023 px (max 0.044 px) over the 9 corners of the
/// `partial-border` scene within 10 px of the border. Nearer the border a corner is dropped
/// (its squares are in view over fewer pixels than the fit needs), except that a start
/// error of up to 1 px towards the border is absorbed (see `pull_inward`).
pub const BORDER_REACH_PX: f64 = (MIN_CLIPPED_HALF_WIDTH as i64 + CLIPPED_MOVE_MARGIN) as f64 + 0.5;
/// Least half-width (px) of a clipped window across the border (module docs, "Near the
/// border"): 5 sample columns (lines) across it, two on each side of the centre, so that an
/// edge crossing the window is seen over at least 5 px and the gradient's extrapolated outer
/// line (one-sided differences) touches only the outermost samples.
pub const MIN_CLIPPED_HALF_WIDTH: usize = 2;
/// Move margin (px) of a clipped window: a centre within 1 px of its start reads only the
/// samples the window was clipped for, so the move limit is 1 px.
const CLIPPED_MOVE_MARGIN: i64 = 1;
/// Largest inward pull (px per axis) of a clipped fit's start ([`pull_inward`]): the start
/// error of a grid estimate (≤ 0.5 px measured on the hard scenes) with a margin; the move
/// limit of 1 px still has to reach the corner from the pulled start.
const CLIPPED_MAX_PULL_PX: f64 = 1.0;
/// How far inside the last admissible pixel a start pulled from the high side is placed
/// (px): any value in (0, 1) works; small keeps the pull minimal.
const PULL_INSIDE_PX: f64 = 1.0 / 64.0;
/// Least ratio of the smaller to the larger eigenvalue of a clipped window's position
/// information ([`clipped_conditioning_ok`]). A full disc on a square corner has 1; clipped
/// windows of the `partial-border` scene's border corners measured ≥ 0.19, a lone edge ≈ 0
/// (≤ 1e-4 measured). 0.05 separates the two with a margin of 4× on the good side.
const CLIPPED_MIN_ISOTROPY: f64 = 0.05;
/// Initial Levenberg–Marquardt damping relative to the diagonal.
const INITIAL_DAMPING: f64 = 1e-3;
/// Damping floor after accepted steps.
const MIN_DAMPING: f64 = 1e-9;
/// Damping at which the search gives up stepping (steps are then ≈ 1e-6 of Gauss–Newton's).
const MAX_DAMPING: f64 = 1e6;

/// What became of one corner's refinement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RefineStatus {
    /// Converged with a symmetric window: the position is sub-pixel accurate.
    Converged,
    /// Converged, but the window is not point-symmetric (residual above [`MAX_RESIDUAL`]):
    /// the position may be off; down-weight or drop it.
    Asymmetric,
    /// Converged, but part of the window is clipped at full scale under an illumination
    /// gradient (glare): clipping then breaks the symmetry in a way the residual does not
    /// show. Measured errors up to ≈ 0.3 px; down-weight or drop it.
    Saturated,
    /// Too close to the image border for a window of [`MIN_HALF_WINDOW`]: the position is the
    /// unrefined estimate.
    NearBorder,
    /// Flat or edge-like window: the position is the unrefined estimate.
    LowContrast,
    /// Diverged, or would move further than allowed: the position is the unrefined estimate.
    NotConverged,
}

impl RefineStatus {
    /// `true` when the position was refined (`Converged`, `Asymmetric` or `Saturated`).
    #[must_use]
    #[inline]
    pub fn is_refined(self) -> bool {
        matches!(self, Self::Converged | Self::Asymmetric | Self::Saturated)
    }

    /// The stable lower-case name used in `corners.json`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Converged => "ok",
            Self::Asymmetric => "asymmetric",
            Self::Saturated => "saturated",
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
            "saturated" => Self::Saturated,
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
    /// When it equals [`DetectorSettings::detect_sigma`](super::DetectorSettings) and the image
    /// is searched at full resolution, the detector's smoothed image is reused (no extra
    /// smoothing per corner).
    pub sigma: f32,
    /// Largest half-window (px). Cost grows as its square.
    pub max_half_window: usize,
    /// Half-window as a fraction of the smallest neighbour distance (≤ 0.5, CORNER-3).
    pub window_fraction: f64,
    /// Move limit as a fraction of the smallest neighbour distance (≤ 0.5, CORNER-3).
    pub max_move_fraction: f64,
    /// Iteration cap of the damped Gauss–Newton fit; a corner that has not converged by then
    /// is [`RefineStatus::NotConverged`]. Default [`MAX_ITERATIONS`].
    pub max_iterations: usize,
}

impl Default for RefineSettings {
    fn default() -> Self {
        Self {
            sigma: 1.5,
            max_half_window: 9,
            window_fraction: 0.45,
            max_move_fraction: 0.4,
            max_iterations: MAX_ITERATIONS,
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

/// Where the fit reads its samples.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Source<'a> {
    /// The whole image, already smoothed with the fit's σ, row-major `width × height`.
    Smoothed {
        /// Samples.
        data: &'a [f32],
        /// Width (px).
        width: usize,
        /// Height (px).
        height: usize,
        /// The raw image it was smoothed from (for the saturation test).
        raw: &'a ImageF32,
    },
    /// The raw image: the refiner smooths a patch around each corner.
    Raw(&'a ImageF32),
}

impl Source<'_> {
    fn raw(&self) -> &ImageF32 {
        match self {
            Self::Smoothed { raw, .. } => raw,
            Self::Raw(img) => img,
        }
    }

    fn dims(&self) -> (i64, i64) {
        match self {
            Self::Smoothed { width, height, .. } => (*width as i64, *height as i64),
            Self::Raw(img) => (img.width() as i64, img.height() as i64),
        }
    }
}

/// Smoothed samples the fit may read: `data[(y − oy)·stride + (x − ox)]` for
/// `x ∈ vx`, `y ∈ vy` (inclusive, image px).
#[derive(Clone, Copy, Debug)]
struct View<'a> {
    data: &'a [f32],
    stride: usize,
    ox: i64,
    oy: i64,
    vx: (i64, i64),
    vy: (i64, i64),
}

/// The sample window of one fit: the offsets `u` of the disc `|u| ≤ r` (weights from `r`)
/// with `|u_x| ≤ rx` and `|u_y| ≤ ry`. A full window has `rx = ry = r`; a *clipped* one
/// (near the border) is narrower on the axis that meets the border, and may lack the outer
/// lattice line there (see [`extrapolate_outer_lines`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Window {
    r: usize,
    rx: usize,
    ry: usize,
    clipped: bool,
}

impl Window {
    /// The full disc of radius `r`.
    fn disc(r: usize) -> Self {
        Self {
            r,
            rx: r,
            ry: r,
            clipped: false,
        }
    }

    /// The clipped window for a start in pixel `n` of a `dims` image with disc radius
    /// `half_window`, or `None` when the border leaves less than [`MIN_CLIPPED_HALF_WIDTH`]
    /// on an axis (or the disc is below [`MIN_HALF_WINDOW`]). A centre within
    /// [`CLIPPED_MOVE_MARGIN`] of `n` reads its residual samples from
    /// `n − m − r_a ..= n + m + r_a + 1` on axis `a` (the bilinear footprint), so
    /// `r_a = min(r, n − m, size − 2 − m − n)`.
    fn clipped(half_window: usize, n: [i64; 2], dims: [i64; 2]) -> Option<Self> {
        let r = half_window as i64;
        if r < MIN_HALF_WINDOW as i64 {
            return None;
        }
        let m = CLIPPED_MOVE_MARGIN;
        let reach = |n: i64, size: i64| r.min(n - m).min(size - 2 - m - n);
        let (rx, ry) = (reach(n[0], dims[0]), reach(n[1], dims[1]));
        if rx.min(ry) < MIN_CLIPPED_HALF_WIDTH as i64 {
            return None;
        }
        Some(Self {
            r: half_window,
            rx: rx as usize,
            ry: ry as usize,
            clipped: true,
        })
    }
}

/// The start of a clipped fit: `init` moved inward, by at most [`CLIPPED_MAX_PULL_PX`] per
/// axis, into the pixels `lo ..= size − 2 − lo` (`lo` = move margin + least half-width) whose
/// clipped window has [`MIN_CLIPPED_HALF_WIDTH`]; `None` when a larger pull is needed (the
/// corner is nearer the border than the reach by more than a start error) or the image is
/// too small. A start estimate that is off by up to that much towards the border thus does
/// not lose a corner that lies inside the reach; the 1 px move limit is then measured from
/// the pulled start.
fn pull_inward(init: [f64; 2], dims: [i64; 2]) -> Option<[f64; 2]> {
    let lo = (CLIPPED_MOVE_MARGIN + MIN_CLIPPED_HALF_WIDTH as i64) as f64;
    let mut out = init;
    for (v, size) in out.iter_mut().zip(dims) {
        // The last start inside pixel size − 2 − lo.
        let hi = (size - 1) as f64 - lo - PULL_INSIDE_PX;
        if hi < lo {
            return None;
        }
        let pulled = v.clamp(lo, hi);
        if !((pulled - *v).abs() <= CLIPPED_MAX_PULL_PX) {
            return None;
        }
        *v = pulled;
    }
    Some(out)
}

/// A window offset `u` (one of each ± pair): lattice indices of `+u` and `−u`, `u`, weight.
#[derive(Clone, Copy, Debug)]
struct Offset {
    plus: usize,
    minus: usize,
    ux: f64,
    uy: f64,
    w: f64,
}

/// Reusable buffers for refining many corners without allocating.
#[derive(Debug, Default)]
pub(crate) struct Refiner {
    kernel: Vec<f32>,
    kernel_sigma: f32,
    raw: Vec<f32>,
    tmp: Vec<f32>,
    smooth: Vec<f32>,
    lattice: Vec<f64>,
    offsets: Vec<Offset>,
    offsets_window: Option<Window>,
}

impl Refiner {
    /// Refines the corner near `init` (full-resolution px) with half-window `half_window` and
    /// move limit `max_move` (px); `sigma` is the smoothing of a [`Source::Raw`] image, with
    /// the default iteration cap (the unit tests' entry point).
    #[cfg(test)]
    pub(crate) fn refine(
        &mut self,
        src: Source<'_>,
        init: [f64; 2],
        half_window: usize,
        max_move: f64,
        sigma: f32,
    ) -> Refined {
        self.refine_capped(src, init, half_window, max_move, sigma, MAX_ITERATIONS)
    }

    /// [`refine`](Self::refine) with an explicit iteration cap (`max_iterations` Gauss–Newton
    /// steps at most).
    pub(crate) fn refine_capped(
        &mut self,
        src: Source<'_>,
        init: [f64; 2],
        half_window: usize,
        max_move: f64,
        sigma: f32,
        max_iterations: usize,
    ) -> Refined {
        let (w, h) = src.dims();
        let fallback = |status, half_window| Refined {
            pos: clamp_to_image(init, w, h),
            sigma: f64::from(u16::MAX),
            residual: f64::from(u16::MAX),
            contrast: 0.0,
            half_window,
            status,
        };
        if !init[0].is_finite() || !init[1].is_finite() || !max_move.is_finite() || w < 1 || h < 1 {
            return fallback(RefineStatus::NotConverged, 0);
        }
        let (ix, iy) = (init[0].floor() as i64, init[1].floor() as i64);
        // Room to the border: samples reach n − R − 1 .. n + R + 2 around the moving centre n.
        let room = [ix - 1, w - 3 - ix, iy - 1, h - 3 - iy]
            .into_iter()
            .min()
            .unwrap_or(0);
        let mut wanted_margin = max_move.max(0.5).ceil() as i64 + 1;
        if matches!(src, Source::Raw(_)) {
            // Each raw corner costs a patch smoothing that grows with the margin.
            wanted_margin = wanted_margin.min(RAW_MOVE_MARGIN);
        }
        // Keep the full window if possible and give up move room first (down to
        // MIN_MOVE_MARGIN), then shrink the window.
        let r = (half_window as i64).min(room - MIN_MOVE_MARGIN);
        let (window, vx, vy, max_move, start) = if r >= MIN_HALF_WINDOW as i64 {
            let margin = wanted_margin.min(room - r);
            let max_move = max_move.max(0.5).min((margin - 1) as f64);
            let window = Window::disc(r as usize);
            let vx = (ix - margin - r - 1, ix + margin + r + 2);
            let vy = (iy - margin - r - 1, iy + margin + r + 2);
            (window, vx, vy, max_move, init)
        } else {
            // Too near the border for a disc: the clipped window (module docs, "Near the
            // border"), from a start pulled inward to where the narrowest window fits.
            let Some(start) = pull_inward(init, [w, h]) else {
                return fallback(RefineStatus::NearBorder, r.max(0) as usize);
            };
            let (ix, iy) = (start[0].floor() as i64, start[1].floor() as i64);
            let Some(window) = Window::clipped(half_window, [ix, iy], [w, h]) else {
                return fallback(RefineStatus::NearBorder, r.max(0) as usize);
            };
            let m = CLIPPED_MOVE_MARGIN;
            let (rx, ry) = (window.rx as i64, window.ry as i64);
            let vx = ((ix - m - rx - 1).max(0), (ix + m + rx + 2).min(w - 1));
            let vy = ((iy - m - ry - 1).max(0), (iy + m + ry + 2).min(h - 1));
            (window, vx, vy, max_move.max(0.5).min(m as f64), start)
        };
        // The fit's start (the move limit is measured from it); a failure still reports
        // `init`.
        let init = start;
        let r = window.r;
        self.build_offsets(window);
        let view = match src {
            Source::Smoothed { data, width, .. } => View {
                data,
                stride: width,
                ox: 0,
                oy: 0,
                vx,
                vy,
            },
            Source::Raw(img) => {
                self.smooth_patch(img, vx, vy, sigma);
                let k = (self.kernel.len() / 2) as i64;
                View {
                    data: &self.smooth,
                    stride: (vx.1 - vx.0 + 1 + 2 * k) as usize,
                    ox: vx.0 - k,
                    oy: vy.0 - k,
                    vx,
                    vy,
                }
            }
        };
        let lattice = &mut self.lattice;
        let offsets = &self.offsets;

        let mut c = [init[0], init[1]];
        let mut g = [0.0f64; 2];
        let Some(mut cur) = eval(&view, lattice, offsets, c, g, window) else {
            return fallback(RefineStatus::NotConverged, r);
        };
        if !(cur.contrast >= MIN_CONTRAST) || !cornerness_ok(&cur.a) {
            return fallback(RefineStatus::LowContrast, r);
        }
        let mut lambda = INITIAL_DAMPING;
        let mut converged = false;
        for _ in 0..max_iterations {
            let mut m = cur.a;
            for (k, row) in m.iter_mut().enumerate() {
                row[k] *= 1.0 + lambda;
            }
            let Some(step) = solve4(&m, &cur.b) else {
                lambda *= 10.0;
                if lambda > MAX_DAMPING {
                    break;
                }
                continue;
            };
            let dc = step[0].hypot(step[1]);
            if dc < STEP_TOLERANCE {
                // The next step would not move the corner measurably.
                converged = true;
                break;
            }
            let c_new = [c[0] - step[0], c[1] - step[1]];
            let g_new = [g[0] - step[2], g[1] - step[3]];
            let moved = (c_new[0] - init[0]).hypot(c_new[1] - init[1]);
            let trial = if moved <= max_move {
                eval(&view, lattice, offsets, c_new, g_new, window)
            } else {
                None
            };
            match trial {
                Some(e) if e.cost <= cur.cost => {
                    c = c_new;
                    g = g_new;
                    cur = e;
                    lambda = (lambda * 0.1).max(MIN_DAMPING);
                }
                _ => {
                    lambda *= 10.0;
                    if lambda > MAX_DAMPING {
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
        // Cornerness and contrast at the optimum (CORNER-4).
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
        // A clipped window is kept only when it fits as well as a full one would: symmetric,
        // and conditioned in both directions; otherwise the corner is left out.
        if window.clipped && (residual > MAX_RESIDUAL || !clipped_conditioning_ok(&cur.a)) {
            return fallback(RefineStatus::NearBorder, r);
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
            status: if residual > MAX_RESIDUAL {
                RefineStatus::Asymmetric
            } else if saturated_under_gradient(src.raw(), c, r, g, cur.contrast) {
                RefineStatus::Saturated
            } else {
                RefineStatus::Converged
            },
        }
    }

    /// The offsets of `window` (one of each ± pair) with biweight weights and their lattice
    /// indices (lattice `(2 rx + 3) × (2 ry + 3)`, centre at `(rx + 1, ry + 1)`).
    fn build_offsets(&mut self, window: Window) {
        if self.offsets_window == Some(window) && !self.offsets.is_empty() {
            return;
        }
        self.offsets.clear();
        let ri = window.r as i64;
        let (rx, ry) = (window.rx as i64, window.ry as i64);
        let side = 2 * rx + 3;
        let (ox, oy) = (rx + 1, ry + 1);
        let scale = 1.0 / ((window.r + 1) * (window.r + 1)) as f64;
        for uy in 0..=ry {
            for ux in -rx..=rx {
                if uy == 0 && ux <= 0 {
                    continue;
                }
                let d2 = (ux * ux + uy * uy) as f64;
                if d2 > (ri * ri) as f64 {
                    continue;
                }
                let t = 1.0 - d2 * scale;
                self.offsets.push(Offset {
                    plus: ((uy + oy) * side + ux + ox) as usize,
                    minus: ((oy - uy) * side + ox - ux) as usize,
                    ux: ux as f64,
                    uy: uy as f64,
                    w: t * t,
                });
            }
        }
        self.offsets_window = Some(window);
    }

    /// Copies the raw samples the fit may read (plus the kernel's reach, replicated at the
    /// image border, non-finite samples as 0) and smooths them into `self.smooth`.
    fn smooth_patch(&mut self, img: &ImageF32, vx: (i64, i64), vy: (i64, i64), sigma: f32) {
        if self.kernel.is_empty() || self.kernel_sigma.to_bits() != sigma.to_bits() {
            gaussian_kernel(sigma, &mut self.kernel);
            self.kernel_sigma = sigma;
        }
        let k = (self.kernel.len() / 2) as i64;
        let (ox, oy) = (vx.0 - k, vy.0 - k);
        let rw = (vx.1 - vx.0 + 1 + 2 * k) as usize;
        let rh = (vy.1 - vy.0 + 1 + 2 * k) as usize;
        let (w, h) = (img.width() as i64, img.height() as i64);
        self.raw.clear();
        for yy in 0..rh as i64 {
            let y = (oy + yy).clamp(0, h - 1) as usize;
            let row = img.row(y).unwrap_or(&[]);
            for xx in 0..rw as i64 {
                let x = (ox + xx).clamp(0, w - 1) as usize;
                let v = row.get(x).copied().unwrap_or(0.0);
                self.raw.push(if v.is_finite() { v } else { 0.0 });
            }
        }
        super::smooth::blur(
            &self.raw,
            rw,
            rh,
            &self.kernel,
            &mut self.tmp,
            &mut self.smooth,
        );
    }
}

/// Residuals and normal equations at `(c, g)`; `None` if the window leaves the view.
fn eval(
    view: &View<'_>,
    lattice: &mut Vec<f64>,
    offsets: &[Offset],
    c: [f64; 2],
    g: [f64; 2],
    window: Window,
) -> Option<Eval> {
    let (nx, ny) = (c[0].floor(), c[1].floor());
    let (fx, fy) = (c[0] - nx, c[1] - ny);
    let (nx, ny) = (nx as i64, ny as i64);
    let (rx, ry) = (window.rx as i64, window.ry as i64);
    // Samples reach n − R − 1 .. n + R + 2 (the lattice ± 1 for the gradient, + 1 for the
    // bilinear weights); a clipped window may lack the outer lattice line on each side (it
    // only serves the gradient and is extrapolated below).
    let e = i64::from(window.clipped);
    if nx - rx - 1 + e < view.vx.0
        || nx + rx + 2 - e > view.vx.1
        || ny - ry - 1 + e < view.vy.0
        || ny + ry + 2 - e > view.vy.1
    {
        return None;
    }
    // Interpolated lattice B(n + d), |d| ≤ R + 1: one bilinear weight set for all. Lattice
    // columns `lo_x..hi_x` and rows `lo_y..hi_y` are read from the view.
    let side = 2 * window.rx + 3;
    let side_y = 2 * window.ry + 3;
    let lo_x = usize::from(nx - rx - 1 < view.vx.0);
    let hi_x = side - usize::from(nx + rx + 2 > view.vx.1);
    let lo_y = usize::from(ny - ry - 1 < view.vy.0);
    let hi_y = side_y - usize::from(ny + ry + 2 > view.vy.1);
    let (w00, w10, w01, w11) = (
        (1.0 - fx) * (1.0 - fy),
        fx * (1.0 - fy),
        (1.0 - fx) * fy,
        fx * fy,
    );
    lattice.resize(side * side_y, 0.0);
    // The first column read and the row of lattice row 0, in view coordinates; signed, since a
    // clipped window's lattice row 0 (never read) may lie one line outside the view.
    let x0 = usize::try_from(nx - rx - 1 - view.ox + lo_x as i64).ok()?;
    let row_of_lattice_0 = ny - ry - 1 - view.oy;
    let n_read = hi_x - lo_x;
    for (dy, out) in lattice
        .chunks_exact_mut(side)
        .enumerate()
        .take(hi_y)
        .skip(lo_y)
    {
        let y = usize::try_from(row_of_lattice_0 + dy as i64).ok()?;
        let (Some(row0), Some(row1), Some(out)) = (
            view.data
                .get(y * view.stride + x0..y * view.stride + x0 + n_read + 1),
            view.data
                .get((y + 1) * view.stride + x0..(y + 1) * view.stride + x0 + n_read + 1),
            out.get_mut(lo_x..hi_x),
        ) else {
            return None;
        };
        for ((o, a), b) in out.iter_mut().zip(row0.windows(2)).zip(row1.windows(2)) {
            *o = w00 * f64::from(a[0])
                + w10 * f64::from(a[1])
                + w01 * f64::from(b[0])
                + w11 * f64::from(b[1]);
        }
    }
    if window.clipped {
        extrapolate_outer_lines(lattice, side, side_y, [lo_x, hi_x, lo_y, hi_y]);
    }
    let at = |k: usize| lattice.get(k).copied().unwrap_or(0.0);
    let mut a = [[0.0f64; 4]; 4];
    let mut bv = [0.0f64; 4];
    let (mut cost, mut sum_w, mut s1, mut s2) = (0.0, 0.0, 0.0, 0.0);
    for o in offsets {
        let (p, m) = (o.plus, o.minus);
        let bp = at(p);
        let bm = at(m);
        let gpx = 0.5 * (at(p + 1) - at(p - 1));
        let gpy = 0.5 * (at(p + side) - at(p - side));
        let gmx = 0.5 * (at(m + 1) - at(m - 1));
        let gmy = 0.5 * (at(m + side) - at(m - side));
        let res = bp - bm - 2.0 * (g[0] * o.ux + g[1] * o.uy);
        let j = [gpx - gmx, gpy - gmy, -2.0 * o.ux, -2.0 * o.uy];
        let wt = o.w;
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

/// Fills the lattice lines a clipped window could not read (column 0 when `lo_x = 1`,
/// column `side − 1` when `hi_x = side − 1`, likewise rows) by linear extrapolation from the
/// two lines inside, `B₀ = 2 B₁ − B₂`. Those lines serve only the central-difference
/// gradient of the outermost samples, which thereby becomes the one-sided difference
/// `B₂ − B₁`; the residuals (hence the minimum of `E` on a clean corner) do not use them.
/// Needs at least 3 read lines per axis (`rx, ry ≥ 1`).
fn extrapolate_outer_lines(lattice: &mut [f64], side: usize, side_y: usize, read: [usize; 4]) {
    let [lo_x, hi_x, lo_y, hi_y] = read;
    let set = |k: usize, a: usize, b: usize, lattice: &mut [f64]| {
        let v =
            2.0 * lattice.get(a).copied().unwrap_or(0.0) - lattice.get(b).copied().unwrap_or(0.0);
        if let Some(o) = lattice.get_mut(k) {
            *o = v;
        }
    };
    for y in lo_y..hi_y {
        let row = y * side;
        if lo_x == 1 {
            set(row, row + 1, row + 2, lattice);
        }
        if hi_x + 1 == side {
            set(row + side - 1, row + side - 2, row + side - 3, lattice);
        }
    }
    for x in 0..side {
        if lo_y == 1 {
            set(x, side + x, 2 * side + x, lattice);
        }
        if hi_y + 1 == side_y {
            let last = (side_y - 1) * side + x;
            set(last, last - side, last - 2 * side, lattice);
        }
    }
}

/// The conditioning test of a clipped window: the information about the position after the
/// illumination gradient is eliminated — the Schur complement
/// `M = A_cc − A_cg A_gg⁻¹ A_gc` of `A = JᵀWJ` (c = position, g = gradient) — must be
/// nearly as isotropic as a full window's, `λ_min(M) ≥ CLIPPED_MIN_ISOTROPY · λ_max(M)`. A
/// clipped window holds both sides of every line through its centre (it is point-symmetric),
/// so what can go wrong is that one of the two edges crosses it over too few pixels to fix
/// the position across that edge.
#[must_use]
fn clipped_conditioning_ok(a: &[[f64; 4]; 4]) -> bool {
    let (g00, g01, g11) = (a[2][2], a[2][3], a[3][3]);
    let det_g = g00 * g11 - g01 * g01;
    if !(det_g > 0.0) {
        return false;
    }
    let ginv = [[g11 / det_g, -g01 / det_g], [-g01 / det_g, g00 / det_g]];
    let mut m = [[a[0][0], a[0][1]], [a[1][0], a[1][1]]];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let mut s = 0.0;
            for (k, gk) in ginv.iter().enumerate() {
                for (l, gkl) in gk.iter().enumerate() {
                    s += a[i][2 + k] * gkl * a[2 + l][j];
                }
            }
            *v -= s;
        }
    }
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
    let (lo, hi) = (0.5 * tr - disc, 0.5 * tr + disc);
    hi > 0.0 && lo >= CLIPPED_MIN_ISOTROPY * hi
}

/// `true` if more than [`SATURATED_FRACTION`] of the raw samples within `r` of `c` are at
/// full scale while the fitted illumination gradient changes the brightness across the window
/// by more than [`GRADIENT_FRACTION`] of the contrast. A clipped window without a gradient
/// stays symmetric (hard-cases CORNER-2: accurate); with one (a highlight), the clipped part
/// is lopsided and biases the centre.
fn saturated_under_gradient(
    raw: &ImageF32,
    c: [f64; 2],
    r: usize,
    g: [f64; 2],
    contrast: f64,
) -> bool {
    let ramp = 2.0 * g[0].hypot(g[1]) * r as f64;
    if !(ramp > GRADIENT_FRACTION * contrast) {
        return false;
    }
    let (cx, cy) = (c[0].round() as i64, c[1].round() as i64);
    let ri = r as i64;
    let (mut n, mut sat) = (0usize, 0usize);
    for y in cy - ri..=cy + ri {
        let Some(row) = usize::try_from(y).ok().and_then(|y| raw.row(y)) else {
            continue;
        };
        for x in cx - ri..=cx + ri {
            if (x - cx) * (x - cx) + (y - cy) * (y - cy) > ri * ri {
                continue;
            }
            if let Some(&v) = usize::try_from(x).ok().and_then(|x| row.get(x)) {
                n += 1;
                sat += usize::from(v >= SATURATION_LEVEL);
            }
        }
    }
    n > 0 && sat as f64 > SATURATED_FRACTION * n as f64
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
        let b: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|k| m[i][k] * x[k]).sum())
            .collect();
        let s = solve4(&m, &[b[0], b[1], b[2], b[3]]).unwrap();
        for i in 0..4 {
            assert!((s[i] - x[i]).abs() < 1e-12);
        }
        assert!(solve4(&[[0.0; 4]; 4], &[1.0; 4]).is_none());
    }

    #[test]
    fn symmetric_x_junction_is_found() {
        // An ideal axis-aligned junction centred at (20.3, 19.6), exactly area-sampled: the
        // integral of sign(x − cx)·sign(y − cy) over a pixel is (2 fx − 1)(2 fy − 1) with f the
        // pixel's fraction beyond the edge.
        let (cx, cy) = (20.3, 19.6);
        let img = ImageF32::from_fn(40, 40, |x, y| {
            let fx = (x as f64 + 0.5 - cx).clamp(0.0, 1.0);
            let fy = (y as f64 + 0.5 - cy).clamp(0.0, 1.0);
            (0.5 + 0.3 * (2.0 * fx - 1.0) * (2.0 * fy - 1.0)) as f32
        });
        let mut r = Refiner::default();
        // Axis-aligned sharp edges are the worst case of the bilinear lattice: measured
        // (+0.015, −0.010) px at σ = 1.5, R = 6; the bound leaves room for the phase.
        let out = r.refine(Source::Raw(&img), [21.0, 19.0], 6, 3.0, 1.5);
        assert_eq!(out.status, RefineStatus::Converged);
        assert!(
            (out.pos[0] - cx).abs() < 0.02 && (out.pos[1] - cy).abs() < 0.02,
            "{out:?}"
        );
        // A flat image is refused without NaN.
        let flat = ImageF32::filled(40, 40, 0.5);
        let out = r.refine(Source::Raw(&flat), [20.0, 20.0], 6, 3.0, 1.5);
        assert!(!out.status.is_refined());
        assert!(out.pos.iter().all(|v| v.is_finite()));
        // A corner at the border is flagged, not read out of bounds.
        let out = r.refine(Source::Raw(&img), [0.2, 39.4], 6, 3.0, 1.5);
        assert_eq!(out.status, RefineStatus::NearBorder);
    }
}
