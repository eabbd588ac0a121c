//! Checkerboard detection: find the W×H inner corners of a checkerboard in a grey image and
//! refine them to sub-pixel accuracy.
//!
//! ```no_run
//! use obscura::detect::{BoardSize, Detector};
//! let img = obscura::imageio::load_grey("calib-data/photos/opencv-right/right01.jpg".as_ref())?.image;
//! let mut detector = Detector::default();
//! match detector.detect(&img, BoardSize::new(9, 6)?) {
//!     Ok(found) => println!("corner 0 at {:?}", found.corners[0].position),
//!     Err(reason) => println!("not found: {reason}"),
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Conventions
//! * Pixel (0, 0) is the **centre** of the top-left pixel (OpenCV's and mrcal's convention);
//!   x right, y down. Accepted positions lie in `[−0.5, w − 0.5] × [−0.5, h − 0.5]`.
//! * A board of W×H inner corners has W corners per row and H rows (mrcal's
//!   `--object-width-n W --object-height-n H`). Corner `(row i, col j)` is the board point
//!   `(j·s, i·s, 0)` for square size `s`, and corners are listed **row-major**: index
//!   `i·W + j`, row 0 first.
//!
//! # Corner ordering
//! The same physical corner comes first in every image of a set:
//! 1. **Rows have W corners.** For W ≠ H the long/short sides fix which grid direction is a
//!    row.
//! 2. **Not mirrored.** The board's x axis (along a row) turned towards its y axis (down the
//!    columns) is clockwise on the screen — as for any board seen from its printed side, so
//!    that the board frame's z axis points away from the camera.
//! 3. **Corner 0 is at a dark corner square.** The first cell (between corners 0, 1, W and
//!    W + 1) is dark, hence so is the board's corner square diagonally outside corner 0. When
//!    W + H is odd (e.g. 9×6) the two ends of each diagonal have squares of different colours,
//!    so this singles out one of the two readings left by rules 1–2: the order is the same in
//!    every image and does not change when the image is rotated by 180°. The colour is voted
//!    over all cells of the board, so glare on part of it does not flip the decision.
//! 4. **Symmetric boards** (W + H even: the 180° rotation keeps the colours; for W = H even
//!    also the 90° ones) cannot be disambiguated from the board alone. Among the readings that
//!    remain after rules 1–3, corner 0 is the one **nearest to pixel (0, 0)** of the image. This
//!    is consistent across images as long as the board is not turned by more than ≈ 45° (or
//!    90° for W ≠ H) between them; use a board with W + H odd when it matters.
//!
//! **Wrong input.** A mirrored print (or a mirrored image) is the same planar grid: rule 2
//! labels it without mirroring, so its view has an ordinary pose and the labelling is valid
//! for one camera (only the cross-view index consistency of rule 3 differs from a normal
//! print). With two boards of the requested size in view, one of them is reported whole; a
//! grid never mixes corners of the two (growth follows one lattice). A board of another size
//! is reported as the wrong size, or — when the image border may hide the rest — as a partial
//! view of the requested one, never as a full board.
//!
//! # Partial boards
//! A board cut by the image border or partly occluded still yields every corner that is
//! visible, as long as at least [`DetectorSettings::min_corners`] of them form one connected
//! grid. Each corner carries a [`BoardIndex`] (row, column) inside the board, and the labelling
//! follows the full board's rules as far as the visible part decides them:
//! 1. **Rows.** If the visible grid is longer than H along one direction, that direction is a
//!    row; otherwise both readings fit and the one whose rows run closer to the image's x axis
//!    is taken.
//! 2. **Not mirrored**, exactly as for a full board.
//! 3. **Colour parity.** The visible grid is placed on the board at an offset that keeps every
//!    index inside the board and makes the cell inside corner (0, 0) dark; of the offsets left,
//!    the one that puts the grid's first visible corner nearest the board's corner 0.
//!
//! For the calibration of **one camera** every such labelling is valid: two labellings of the
//! same visible grid differ by a rigid motion of the board plane (an integer shift, possibly a
//! quarter or half turn), which the view's pose absorbs. The board indices of a partial view
//! are therefore consistent *within the view* (neighbours are neighbours, distances are
//! multiples of the square), not necessarily *across views*. A stereo or multi-camera
//! calibration needs the same physical corner to carry the same index in every camera, which a
//! partial plain checkerboard cannot guarantee: use full boards for it, or a board with coded
//! markers (ChArUco, AprilGrid).
//!
//! # Pipeline
//! One job per module:
//! * `smooth` — Gaussian smoothing (σ = [`DetectorSettings::detect_sigma`]) and, for
//!   images larger than [`DetectorSettings::max_detect_side`], 2× box downsampling for the
//!   *search*; images larger than [`DetectorSettings::coarse_search_side`] are searched one
//!   level coarser first (refinement always runs at full resolution);
//! * `response` — the saddle response `ρ = −det H` of the smoothed image;
//! * `candidates` — its local maxima, strongest first, with their Hessians;
//! * `grid` — seed cell, growth by local prediction with checker-polarity tests, and
//!   completion by probing (no straight-row assumption);
//! * `order` — the ordering rules above;
//! * `refine` — the point-symmetry sub-pixel fit with a window adapted to the local corner
//!   spacing (see [`RefineStatus`] for what can go wrong with one corner).
//!
//! Buffers live in the [`Detector`] and are reused from image to image; detection of one image
//! is single-threaded (run one `Detector` per thread to parallelise over images).

mod board;
mod candidates;
mod grid;
mod order;
mod refine;
mod response;
mod smooth;

pub use board::{BoardSize, BoardSizeError};
pub use refine::{
    BORDER_REACH_PX, MAX_ITERATIONS, MAX_RESIDUAL, MIN_CLIPPED_HALF_WIDTH, MIN_CONTRAST,
    MIN_HALF_WINDOW, RefineSettings, RefineStatus,
};

use crate::imageio::ImageF32;
use candidates::{Buckets, Candidate};
use grid::{Assembler, GridOutcome};
use refine::{Refiner, Source};

/// One refined corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Position `[x, y]` in pixels (see the conventions); always finite.
    pub position: [f64; 2],
    /// Estimated standard deviation of each coordinate (px), from the fit's residual and
    /// curvature: a relative weight, not a calibrated error bar.
    pub sigma: f64,
    /// Normalised point-symmetry residual (RMS residual / window contrast; lower is better,
    /// ≈ noise/contrast on a clean corner).
    pub residual: f64,
    /// What became of the refinement.
    pub status: RefineStatus,
}

/// Where a corner sits on the board: row `i` in `0..H`, column `j` in `0..W` — the board point
/// `(j·s, i·s, 0)`, row-major index `i·W + j`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BoardIndex {
    /// Row `i` (`0..H`).
    pub row: usize,
    /// Column `j` (`0..W`).
    pub col: usize,
}

impl BoardIndex {
    /// The row-major index `i·W + j` on `board`.
    #[must_use]
    pub fn linear(self, board: BoardSize) -> usize {
        self.row * board.cols() + self.col
    }
}

/// A board found in an image: all of its W·H corners, or the part of it that is visible
/// (see [partial boards](self#partial-boards)).
#[derive(Clone, Debug, PartialEq)]
pub struct BoardCorners {
    /// The board that was searched for.
    pub board: BoardSize,
    /// The corners found, in board order (row-major by their [`indices`](Self::indices)).
    pub corners: Vec<Corner>,
    /// The board index of each corner (same length as `corners`, strictly increasing in
    /// row-major order, each inside the board). For a full board, every index in order.
    pub indices: Vec<BoardIndex>,
}

/// Why a [`BoardCorners`] cannot be assembled from labelled corners.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LabelError {
    /// `corners` and `indices` differ in length.
    #[error("{corners} corners but {indices} board indices")]
    LengthMismatch {
        /// Corners given.
        corners: usize,
        /// Indices given.
        indices: usize,
    },
    /// An index lies outside the board.
    #[error("board index (row {row}, col {col}) is outside the {board} board")]
    OutsideBoard {
        /// Row given.
        row: usize,
        /// Column given.
        col: usize,
        /// The board.
        board: BoardSize,
    },
    /// The same index appears twice.
    #[error("board index (row {row}, col {col}) appears twice")]
    Duplicate {
        /// Row given.
        row: usize,
        /// Column given.
        col: usize,
    },
    /// No corner at all.
    #[error("no corners")]
    Empty,
}

impl BoardCorners {
    /// A full board: W·H corners in board order.
    ///
    /// # Errors
    /// [`LabelError::LengthMismatch`] when `corners.len() != W·H`.
    pub fn full(board: BoardSize, corners: Vec<Corner>) -> Result<Self, LabelError> {
        let n = board.corner_count();
        if corners.len() != n {
            return Err(LabelError::LengthMismatch {
                corners: corners.len(),
                indices: n,
            });
        }
        let indices = (0..board.rows())
            .flat_map(|row| (0..board.cols()).map(move |col| BoardIndex { row, col }))
            .collect();
        Ok(Self {
            board,
            corners,
            indices,
        })
    }

    /// Labelled corners in any order: sorted into board order and checked (inside the board,
    /// no index twice, at least one corner).
    ///
    /// # Errors
    /// [`LabelError`] naming the problem.
    ///
    /// ```
    /// use obscura::detect::{BoardCorners, BoardIndex, BoardSize, Corner, RefineStatus};
    /// let c = |x: f64| Corner { position: [x, 1.0], sigma: 0.01, residual: 0.0, status: RefineStatus::Converged };
    /// let b = BoardSize::new(4, 3).unwrap();
    /// let part = BoardCorners::labelled(b, vec![
    ///     (BoardIndex { row: 1, col: 2 }, c(2.0)), (BoardIndex { row: 0, col: 3 }, c(3.0))]).unwrap();
    /// assert_eq!(part.indices[0], BoardIndex { row: 0, col: 3 });
    /// assert!(!part.is_full());
    /// assert!(BoardCorners::labelled(b, vec![(BoardIndex { row: 3, col: 0 }, c(0.0))]).is_err());
    /// ```
    pub fn labelled(
        board: BoardSize,
        mut labelled: Vec<(BoardIndex, Corner)>,
    ) -> Result<Self, LabelError> {
        if labelled.is_empty() {
            return Err(LabelError::Empty);
        }
        labelled.sort_by_key(|(k, _)| *k);
        for w in labelled.windows(2) {
            if let [(a, _), (b, _)] = w
                && a == b
            {
                return Err(LabelError::Duplicate {
                    row: a.row,
                    col: a.col,
                });
            }
        }
        if let Some((k, _)) = labelled
            .iter()
            .find(|(k, _)| k.row >= board.rows() || k.col >= board.cols())
        {
            return Err(LabelError::OutsideBoard {
                row: k.row,
                col: k.col,
                board,
            });
        }
        let (indices, corners) = labelled.into_iter().unzip();
        Ok(Self {
            board,
            corners,
            indices,
        })
    }

    /// `true` when every corner of the board is present.
    #[must_use]
    pub fn is_full(&self) -> bool {
        self.corners.len() == self.board.corner_count()
    }

    /// The corners with their board indices, in board order.
    pub fn iter(&self) -> impl Iterator<Item = (BoardIndex, &Corner)> {
        self.indices.iter().copied().zip(&self.corners)
    }

    /// The largest normalised residual over the corners.
    #[must_use]
    pub fn max_residual(&self) -> f64 {
        self.corners.iter().map(|c| c.residual).fold(0.0, f64::max)
    }

    /// Number of corners whose status is not [`RefineStatus::Converged`].
    #[must_use]
    pub fn flagged(&self) -> usize {
        self.corners
            .iter()
            .filter(|c| c.status != RefineStatus::Converged)
            .count()
    }
}

/// Why no board was reported for an image.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NotFound {
    /// The file could not be read or decoded (the decoder's message).
    #[error("unreadable: {0}")]
    Unreadable(String),
    /// No checkerboard structure at all.
    #[error("no board")]
    NoBoard,
    /// A grid of the board's pattern, but fewer corners than W·H (cut off by the image border,
    /// occluded, or too weak).
    #[error("partial board: {found} of {expected} corners")]
    PartialBoard {
        /// Corners found (written as `found_corners` in `corners.json`).
        found: usize,
        /// W·H.
        expected: usize,
    },
    /// A grid that does not fit the requested size in either orientation.
    #[error("wrong board size: found a grid of at least {cols}x{rows} inner corners")]
    WrongBoardSize {
        /// Corners per row of the grid found (a lower bound: growth stops past the board).
        cols: usize,
        /// Rows of the grid found.
        rows: usize,
    },
    /// The grid was found but some corners could not be refined.
    #[error("low quality: {failed} of {expected} corners could not be refined")]
    LowQuality {
        /// Corners whose refinement failed (near border, low contrast, not converged).
        failed: usize,
        /// W·H.
        expected: usize,
    },
}

impl NotFound {
    /// The stable lower-case name used in `corners.json`.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Unreadable(_) => "unreadable",
            Self::NoBoard => "no_board",
            Self::PartialBoard { .. } => "partial_board",
            Self::WrongBoardSize { .. } => "wrong_board_size",
            Self::LowQuality { .. } => "low_quality",
        }
    }
}

/// Tuning of the detector. The defaults suit 8- and 16-bit images of boards with squares from
/// ≈ 6 px to a few hundred px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectorSettings {
    /// σ (px at detection scale) of the smoothing before the saddle response.
    pub detect_sigma: f32,
    /// Images whose longer side exceeds this are searched at half resolution (repeatedly).
    pub max_detect_side: usize,
    /// Images whose longer side (after `max_detect_side`) exceeds this are first searched one
    /// level coarser, and at the finer level only if that fails: 4× less search work on large
    /// images with large squares, the same result otherwise.
    pub coarse_search_side: usize,
    /// The sub-pixel fit.
    pub refine: RefineSettings,
    /// Fewest visible corners for a [partial board](self#partial-boards) to be reported as
    /// found (a full board is always reported). Default [`DEFAULT_MIN_CORNERS`].
    pub min_corners: usize,
}

/// Default of [`DetectorSettings::min_corners`]: 12 corners (a 3×4 grid) determine the view's
/// pose (6 unknowns) with 18 equations to spare, and make an accidental grid of texture
/// saddles with alternating polarity implausible.
pub const DEFAULT_MIN_CORNERS: usize = 12;

impl Default for DetectorSettings {
    fn default() -> Self {
        Self {
            detect_sigma: 1.5,
            max_detect_side: 2048,
            coarse_search_side: 1024,
            refine: RefineSettings::default(),
            min_corners: DEFAULT_MIN_CORNERS,
        }
    }
}

/// Candidates kept per image: 4 per board corner plus 100 for clutter.
fn candidate_cap(board: BoardSize) -> usize {
    4 * board.corner_count() + 100
}

/// Smallest image side (px) searched: a board needs at least 2×2 squares of ≥ 3 px.
const MIN_IMAGE_SIDE: usize = 8;
/// Probe acceptance: largest move from the prediction, as a fraction of the spacing.
const PROBE_MOVE_FRACTION: f64 = 0.35;
/// A partial grid is cut by the border when the next corner beyond an outer line would lie
/// within this fraction of the square (the step between the last two corners) of the image
/// border, or outside it: a quarter square, above the ≈ 0.1–0.2 square error of the linear
/// extrapolation, and below the distance at which the probe still finds corners.
const CUT_MARGIN_FRACTION: f32 = 0.25;
/// Probe start: the strongest saddle response within this fraction of the spacing of the
/// prediction is the second starting point of a probe (the grid's match radius, so that the
/// start cannot be the neighbouring corner).
const PROBE_PEAK_FRACTION: f32 = 0.3;
/// Probe acceptance: largest normalised symmetry residual (half the flagging threshold: a
/// probed corner has no candidate to vouch for it).
const PROBE_MAX_RESIDUAL: f64 = 0.5 * MAX_RESIDUAL;
/// Probe acceptance: smallest saddle response relative to the median of the grid's candidates
/// (ρ ∝ contrast², so 0.01 ↔ 10 % of the typical contrast).
const PROBE_MIN_RELATIVE_RESPONSE: f32 = 0.01;

/// The checkerboard detector, holding its settings and reusable buffers.
#[derive(Debug, Default)]
pub struct Detector {
    settings: DetectorSettings,
    level_buf: Vec<f32>,
    level_tmp: Vec<f32>,
    smooth: Vec<f32>,
    tmp: Vec<f32>,
    kernel: Vec<f32>,
    response: Vec<f32>,
    maxbuf: Vec<f32>,
    rowmax: Vec<f32>,
    cands: Vec<Candidate>,
    buckets: Buckets,
    assembler: Assembler,
    refiner: Refiner,
}

impl Detector {
    /// A detector with the given settings.
    ///
    /// ```
    /// use obscura::detect::{Detector, DetectorSettings};
    /// let d = Detector::new(DetectorSettings::default());
    /// assert_eq!(d.settings().detect_sigma, 1.5);
    /// ```
    #[must_use]
    pub fn new(settings: DetectorSettings) -> Self {
        Self {
            settings,
            ..Self::default()
        }
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &DetectorSettings {
        &self.settings
    }

    /// Finds `board` in `image` (grey, any scale) and refines its corners.
    ///
    /// # Errors
    /// [`NotFound`] with the reason (never [`NotFound::Unreadable`], which is for files).
    ///
    /// ```
    /// use obscura::detect::{BoardSize, Detector, NotFound};
    /// use obscura::imageio::ImageF32;
    /// let blank = ImageF32::filled(64, 48, 0.5);
    /// let r = Detector::default().detect(&blank, BoardSize::new(4, 3).unwrap());
    /// assert_eq!(r, Err(NotFound::NoBoard));
    /// ```
    pub fn detect(&mut self, image: &ImageF32, board: BoardSize) -> Result<BoardCorners, NotFound> {
        let (w0, h0) = (image.width(), image.height());
        if w0 < MIN_IMAGE_SIDE || h0 < MIN_IMAGE_SIDE {
            return Err(NotFound::NoBoard);
        }
        // The finest search level: halve until the longer side fits `max_detect_side`.
        let halvable = |(w, h): (usize, usize)| w / 2 >= MIN_IMAGE_SIDE && h / 2 >= MIN_IMAGE_SIDE;
        let (mut dims, mut finest) = ((w0, h0), 0usize);
        while dims.0.max(dims.1) > self.settings.max_detect_side.max(MIN_IMAGE_SIDE)
            && halvable(dims)
        {
            dims = (dims.0 / 2, dims.1 / 2);
            finest += 1;
        }
        // Large images are first searched one level coarser (4× fewer pixels), falling back
        // to the finest level if that does not find the whole board (small squares).
        let coarse = if dims.0.max(dims.1) > self.settings.coarse_search_side && halvable(dims) {
            finest + 1
        } else {
            finest
        };
        let mut result: Result<BoardCorners, NotFound> = Err(NotFound::NoBoard);
        for levels in (finest..=coarse).rev() {
            let here = self.detect_at(image, board, levels);
            // A grid whose corners cannot be refined will not refine better from a finer
            // search; a partial board may be completed by one.
            let done = matches!(&here, Ok(b) if b.is_full())
                || matches!(here, Err(NotFound::LowQuality { .. }));
            let better = match (&here, &result) {
                (Ok(a), Ok(b)) => a.corners.len() > b.corners.len(),
                (Ok(_), Err(_)) => true,
                (Err(_), Ok(_)) => false,
                (Err(_), Err(_)) => true,
            };
            if better {
                result = here;
            }
            if done {
                break;
            }
        }
        result
    }

    /// Searches `levels` halvings down and refines at full resolution.
    fn detect_at(
        &mut self,
        image: &ImageF32,
        board: BoardSize,
        levels: usize,
    ) -> Result<BoardCorners, NotFound> {
        // The search image: the input with non-finite samples as 0, halved `levels` times.
        let (mut w, mut h) = (image.width(), image.height());
        let mut scale = 1usize;
        if levels == 0 {
            self.level_buf.clear();
            self.level_buf.extend(
                image
                    .data()
                    .iter()
                    .map(|&v| if v.is_finite() { v } else { 0.0 }),
            );
        } else {
            (w, h) = smooth::downsample2(image.data(), w, h, &mut self.level_buf);
            scale = 2;
            for _ in 1..levels {
                let dims = smooth::downsample2(&self.level_buf, w, h, &mut self.level_tmp);
                std::mem::swap(&mut self.level_buf, &mut self.level_tmp);
                (w, h) = dims;
                scale *= 2;
            }
        }
        smooth::gaussian_kernel(self.settings.detect_sigma, &mut self.kernel);
        smooth::blur(
            &self.level_buf,
            w,
            h,
            &self.kernel,
            &mut self.tmp,
            &mut self.smooth,
        );
        let max_resp = response::saddle_response(&self.smooth, w, h, &mut self.response);
        candidates::extract(
            &self.response,
            &self.smooth,
            w,
            h,
            max_resp,
            candidate_cap(board),
            &mut self.maxbuf,
            &mut self.rowmax,
            &mut self.cands,
        );
        if self.cands.len() < 4 {
            return Err(NotFound::NoBoard);
        }
        self.buckets.build(&self.cands, w, h);

        // Detection-scale ↔ full-resolution coordinates (pixel centres).
        let sc = scale as f64;
        let to_full = move |p: [f32; 2]| {
            [
                f64::from(p[0]) * sc + 0.5 * (sc - 1.0),
                f64::from(p[1]) * sc + 0.5 * (sc - 1.0),
            ]
        };
        let to_det = move |p: [f64; 2]| {
            [
                ((p[0] - 0.5 * (sc - 1.0)) / sc) as f32,
                ((p[1] - 0.5 * (sc - 1.0)) / sc) as f32,
            ]
        };

        let smooth_img = &self.smooth;
        let sample = |p: [f32; 2]| bilinear(smooth_img, w, h, p);
        let mut strengths: Vec<f32> = self
            .cands
            .iter()
            .take(board.corner_count())
            .map(|c| c.strength)
            .collect();
        strengths.sort_by(f32::total_cmp);
        let typical = strengths.get(strengths.len() / 2).copied().unwrap_or(0.0);
        let refiner = &mut self.refiner;
        let rs = self.settings.refine;
        // At full resolution with equal σ the detection smoothing is the fit's smoothing.
        let source = if scale == 1 && rs.sigma.to_bits() == self.settings.detect_sigma.to_bits() {
            Source::Smoothed {
                data: smooth_img,
                width: w,
                height: h,
                raw: image,
            }
        } else {
            Source::Raw(image)
        };
        let response_map = &self.response;
        let mut probe = |p: [f32; 2], spacing: f32, want: f32, (ej, ei): ([f32; 2], [f32; 2])| {
            let spacing_full = f64::from(spacing) * sc;
            let half = half_window(spacing_full, &rs);
            let max_move = PROBE_MOVE_FRACTION * spacing_full;
            // Start at the prediction and, where the fit does not converge from there (its
            // basin is a few px under strong curvature or blur), at the strongest saddle
            // response near it.
            let peak = response_peak(response_map, w, h, p, PROBE_PEAK_FRACTION * spacing);
            let starts = [Some(to_full(p)), peak.map(to_full)];
            let out = starts.into_iter().flatten().find_map(|start| {
                let out = refiner.refine_capped(
                    source,
                    start,
                    half,
                    max_move,
                    rs.sigma,
                    rs.max_iterations,
                );
                let pred = to_full(p);
                let moved = (out.pos[0] - pred[0]).hypot(out.pos[1] - pred[1]);
                (out.status == RefineStatus::Converged
                    && out.residual <= PROBE_MAX_RESIDUAL
                    && moved <= max_move)
                    .then_some(out)
            })?;
            let q = to_det(out.pos);
            let (xi, yi) = (q[0].round(), q[1].round());
            if !(xi >= 1.0 && yi >= 1.0 && xi < (w - 1) as f32 && yi < (h - 1) as f32) {
                return None;
            }
            let hs = response::hessian_at(smooth_img, w, h, xi as usize, yi as usize);
            let c = Candidate {
                p: q,
                strength: hs[1] * hs[1] - hs[0] * hs[2],
                hessian: hs,
            };
            // The ring is tried at the prediction's spacing and, if that fails on a sheared
            // cell, at the cell's height (see `cell_height`).
            let ring_ok =
                |s: f32| candidates::ring_is_x_junction(&sample, q, ring_spacing(q, s, w, h));
            let height = cell_height(ej, ei);
            (c.strength > PROBE_MIN_RELATIVE_RESPONSE * typical
                && c.mixed(ej, ei) * want > 0.0
                && (ring_ok(spacing) || (height < spacing && ring_ok(height))))
            .then_some(q)
        };
        let outcome =
            self.assembler
                .assemble(&self.cands, &self.buckets, board, &sample, &mut probe);
        let grid = match outcome {
            GridOutcome::Complete(g) => g,
            GridOutcome::Incomplete {
                grid,
                count,
                rows,
                cols,
                too_large,
            } => {
                let partial = grid.filter(|g| {
                    !too_large
                        && g.count >= self.settings.min_corners
                        && cut_by_border(g, board, w, h)
                });
                match partial {
                    Some(g) => g,
                    None => {
                        return Err(if too_large {
                            NotFound::WrongBoardSize {
                                cols: cols.max(rows),
                                rows: cols.min(rows),
                            }
                        } else if count >= 4 {
                            NotFound::PartialBoard {
                                found: count,
                                expected: board.corner_count(),
                            }
                        } else {
                            NotFound::NoBoard
                        });
                    }
                }
            }
        };
        let Some(labelled) = order::label(&grid, board, &sample) else {
            return Err(NotFound::PartialBoard {
                found: grid.count,
                expected: board.corner_count(),
            });
        };
        let full: Vec<(BoardIndex, [f64; 2])> =
            labelled.iter().map(|&(k, p)| (k, to_full(p))).collect();
        let refined = refine_all(refiner, source, board, &full, &rs);
        let failed = refined
            .iter()
            .filter(|(_, c)| !c.status.is_refined())
            .count();
        let kept: Vec<(BoardIndex, Corner)> = refined
            .into_iter()
            .filter(|(_, c)| c.status.is_refined())
            .collect();
        if kept.len() < board.corner_count() && kept.len() < self.settings.min_corners.max(4) {
            return Err(NotFound::LowQuality {
                failed,
                expected: board.corner_count(),
            });
        }
        BoardCorners::labelled(board, kept).map_err(|_| NotFound::PartialBoard {
            found: grid.count,
            expected: board.corner_count(),
        })
    }
}

/// Whether the image border explains what a partial grid lacks. A line of corners beyond an
/// outer line of the grid is *cut* when the next corner, extrapolated linearly from the last
/// two, lies within [`CUT_MARGIN_FRACTION`] of a square of the image border or outside it
/// (there it cannot be found: its squares are not in view; corners farther inside are probed
/// down to a few px from the border). The grid is explained when, in some orientation that
/// fits inside the board, every direction in which lines are missing (rows, columns) has a
/// cut side. Otherwise the grid is a smaller board, or one occluded inside the image, and is
/// not reported as found (see [partial boards](self#partial-boards)).
fn cut_by_border(grid: &grid::Grid, board: BoardSize, w: usize, h: usize) -> bool {
    let inside = |p: [f32; 2], margin: f32| {
        p[0] >= margin
            && p[1] >= margin
            && p[0] <= (w as f32 - 1.0) - margin
            && p[1] <= (h as f32 - 1.0) - margin
    };
    // Is the side beyond outer row (`row`) or column (`!row`) `k`, stepping by `d`, cut?
    let side_cut = |row: bool, k: i32, d: i32| {
        let (lo, hi) = if row {
            (grid.jmin, grid.jmax)
        } else {
            (grid.imin, grid.imax)
        };
        (lo..=hi).any(|m| {
            let (a, b) = if row {
                ((k, m), (k - d, m))
            } else {
                ((m, k), (m, k - d))
            };
            let (Some(p), Some(q)) = (grid.pos(a.0, a.1), grid.pos(b.0, b.1)) else {
                return false;
            };
            let step = [p[0] - q[0], p[1] - q[1]];
            let next = [p[0] + step[0], p[1] + step[1]];
            !inside(next, CUT_MARGIN_FRACTION * step[0].hypot(step[1]))
        })
    };
    let rows_cut = side_cut(true, grid.imin, -1) || side_cut(true, grid.imax, 1);
    let cols_cut = side_cut(false, grid.jmin, -1) || side_cut(false, grid.jmax, 1);
    let (gr, gc) = grid.dims();
    [(board.rows(), board.cols()), (board.cols(), board.rows())]
        .into_iter()
        .any(|(br, bc)| gr <= br && gc <= bc && (gr == br || rows_cut) && (gc == bc || cols_cut))
}

/// Refines every labelled corner with a window from its nearest grid neighbour (of 8).
fn refine_all(
    refiner: &mut Refiner,
    source: Source<'_>,
    board: BoardSize,
    pts: &[(BoardIndex, [f64; 2])],
    rs: &RefineSettings,
) -> Vec<(BoardIndex, Corner)> {
    let (w, h) = (board.cols(), board.rows());
    let mut dense: Vec<Option<[f64; 2]>> = vec![None; w * h];
    for &(k, p) in pts {
        if let Some(slot) = dense.get_mut(k.linear(board)) {
            *slot = Some(p);
        }
    }
    let mut out = Vec::with_capacity(pts.len());
    for &(k, p) in pts {
        let (r, c) = (k.row, k.col);
        // Nearest of the 8 grid neighbours: on a sheared or strongly foreshortened
        // board a diagonal neighbour can be nearer than the row/column ones.
        let mut spacing = f64::INFINITY;
        for (dr, dc) in [
            (-1i64, -1i64),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let (rr, cc) = (r as i64 + dr, c as i64 + dc);
            if rr < 0 || cc < 0 || rr >= h as i64 || cc >= w as i64 {
                continue;
            }
            if let Some(Some(q)) = dense.get(rr as usize * w + cc as usize) {
                spacing = spacing.min((q[0] - p[0]).hypot(q[1] - p[1]));
            }
        }
        let half = half_window(spacing, rs);
        let res = refiner.refine_capped(
            source,
            p,
            half,
            rs.max_move_fraction.min(0.5) * spacing,
            rs.sigma,
            rs.max_iterations,
        );
        out.push((
            k,
            Corner {
                position: res.pos,
                sigma: res.sigma,
                residual: res.residual,
                status: res.status,
            },
        ));
    }
    out
}

/// Refines one corner near `initial` (px) of a board whose corners are `spacing` px apart
/// (the smallest distance to a neighbouring corner): the window is
/// `min(window_fraction · spacing, max_half_window)` and the move limit
/// `min(max_move_fraction · spacing, 5 px)` (the image is smoothed in a patch around the
/// corner; see [`RefineSettings`] and the `refine` module's method).
///
/// ```
/// use obscura::detect::{RefineSettings, RefineStatus, refine_corner};
/// use obscura::imageio::ImageF32;
/// // An ideal X-junction through (15.25, 14.5) (sampled at pixel centres).
/// let img = ImageF32::from_fn(32, 32, |x, y| {
///     if (x as f64 > 15.25) == (y as f64 > 14.5) { 0.9 } else { 0.1 }
/// });
/// let c = refine_corner(&img, [16.0, 14.0], 20.0, &RefineSettings::default());
/// assert_eq!(c.status, RefineStatus::Converged);
/// assert!((c.position[0] - 15.25).abs() < 0.3 && (c.position[1] - 14.5).abs() < 0.3);
/// ```
#[must_use]
pub fn refine_corner(
    image: &ImageF32,
    initial: [f64; 2],
    spacing: f64,
    settings: &RefineSettings,
) -> Corner {
    let half = half_window(spacing, settings);
    let res = Refiner::default().refine_capped(
        Source::Raw(image),
        initial,
        half,
        settings.max_move_fraction.min(0.5) * spacing,
        settings.sigma,
        settings.max_iterations,
    );
    Corner {
        position: res.pos,
        sigma: res.sigma,
        residual: res.residual,
        status: res.status,
    }
}

/// Half-window for a corner whose nearest neighbour is `spacing` px away (CORNER-3: the window
/// never reaches half-way to the neighbour).
fn half_window(spacing: f64, rs: &RefineSettings) -> usize {
    let f = rs.window_fraction.clamp(0.1, 0.5);
    let r = (f * spacing).floor();
    if r.is_finite() && r > 0.0 {
        (r as usize).min(rs.max_half_window.max(MIN_HALF_WINDOW))
    } else {
        MIN_HALF_WINDOW
    }
}

/// The smaller height of the grid cell spanned by the local axes `e_j`, `e_i` (detection
/// px): `|e_j × e_i| / max(|e_j|, |e_i|)`, the distance from a corner to the far side of the
/// narrower of its four squares. A ring of radius `RING_FRACTION · spacing` stays inside the
/// four squares around the corner only when `spacing` is at most this height; on a steeply
/// tilted board the prediction's spacing (a distance along a grid line) can exceed it by far
/// (steep-tilt view 4, corner 0: line spacing 25.5 px, height 9.2 px at the coarse search
/// level), and the ring then crosses into the neighbouring squares or the board's margin.
/// Domain: any two vectors; 0 when they are parallel or zero (the ring then falls back to its
/// minimum radius), never NaN for finite input.
fn cell_height(ej: [f32; 2], ei: [f32; 2]) -> f32 {
    let cross = (ej[0] * ei[1] - ej[1] * ei[0]).abs();
    let longer = ej[0].hypot(ej[1]).max(ei[0].hypot(ei[1]));
    if longer > 0.0 { cross / longer } else { 0.0 }
}

/// The spacing to give the ring test at `q` (detection px) so that its ring, of radius
/// `RING_FRACTION · spacing`, stays one pixel inside the `w × h` image: a probed corner
/// near the border is judged on the part of its squares that is in view.
fn ring_spacing(q: [f32; 2], spacing: f32, w: usize, h: usize) -> f32 {
    let room = q[0]
        .min(q[1])
        .min(w as f32 - 1.0 - q[0])
        .min(h as f32 - 1.0 - q[1])
        - 1.0;
    if room.is_finite() && room > 0.0 {
        spacing.min(room / candidates::RING_FRACTION)
    } else {
        spacing
    }
}

/// The pixel of largest positive saddle response within `radius` (px, detection scale) of
/// `p` in the `w × h` response map, if any.
fn response_peak(resp: &[f32], w: usize, h: usize, p: [f32; 2], radius: f32) -> Option<[f32; 2]> {
    if !(p[0].is_finite() && p[1].is_finite() && radius.is_finite() && radius > 0.0) {
        return None;
    }
    let r2 = radius * radius;
    let clamp = |v: f32, n: usize| v.clamp(0.0, n.saturating_sub(1) as f32) as usize;
    let (x0, x1) = (clamp(p[0] - radius, w), clamp(p[0] + radius, w));
    let (y0, y1) = (clamp(p[1] - radius, h), clamp(p[1] + radius, h));
    let mut best: Option<([f32; 2], f32)> = None;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (dx, dy) = (x as f32 - p[0], y as f32 - p[1]);
            if dx * dx + dy * dy > r2 {
                continue;
            }
            let v = resp.get(y * w + x).copied().unwrap_or(0.0);
            if v > 0.0 && best.is_none_or(|(_, b)| v > b) {
                best = Some(([x as f32, y as f32], v));
            }
        }
    }
    best.map(|(q, _)| q)
}

/// Bilinear sample of a `w × h` buffer at `p` (clamped to the image).
fn bilinear(img: &[f32], w: usize, h: usize, p: [f32; 2]) -> f32 {
    if w == 0 || h == 0 || !p[0].is_finite() || !p[1].is_finite() {
        return 0.0;
    }
    let x = p[0].clamp(0.0, (w - 1) as f32);
    let y = p[1].clamp(0.0, (h - 1) as f32);
    let (x0, y0) = (x.floor() as usize, y.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let at = |xx: usize, yy: usize| img.get(yy * w + xx).copied().unwrap_or(0.0);
    (1.0 - fy) * ((1.0 - fx) * at(x0, y0) + fx * at(x1, y0))
        + fy * ((1.0 - fx) * at(x0, y1) + fx * at(x1, y1))
}
