//! Is a view's corner labelling wrong? Measured, not guessed: the view is re-fitted under
//! other labellings of the same pixels with the camera held at the current solution, and a
//! view is declared mislabelled only when another labelling explains it clearly better.
//!
//! For a labelling σ (the pixel labelled k belongs to board corner σ(k)) the view's pose is
//! the rigid pose of the rays of its pixels (unprojected through the current camera) to the
//! board points of σ ([`super::init::pose_from_rays`]), and its score is the RMS pixel
//! residual at that pose. The given labelling is scored the same way, so the comparison is
//! like for like. Candidates ([`Relabelling`]): the grid's mirror images and rotations
//! (transposes only for a square board, where they map the grid onto itself) and a shift by
//! one corner along the reading order.
//!
//! **What geometry can and cannot see.** A planar grid's symmetries are rigid motions or a
//! reflection: a labelling rotated by 180° (the order reversed) is the same board spun about
//! its normal, and a mirrored labelling is the board seen from behind. Both fit the corners
//! exactly as well as the true labelling, so no residual can detect them, and neither biases
//! the intrinsics (the pixels are explained by a valid camera). What remains measurable:
//! * a labelling whose RMS is at most 1/[`CLEARLY_BETTER`] of the given one's and within the
//!   outlier threshold (it fits like a good view), while the given one is beyond it: the
//!   given labelling is wrong (a shifted or partially wrong order);
//! * a view seen from the back of the board while the majority of views see its front, when
//!   the mirrored labelling fits as well (RMS within [`TIE`]) from the front: a board cannot be
//!   seen through, so the labelling is mirrored.

use obscura_core::camera::distortion::UndistortOptions;
use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point2, Point3, Vector3};

use super::init::pose_from_rays;
use super::lens::CalibrationLens;
use super::observations::{View, board_point};
use super::pose::Pose;
use crate::detect::BoardSize;

/// Views with more than this fraction of their corners flagged as outliers are re-fitted
/// under the other labellings (a one-corner shift flags a corner per row, 1/W of them;
/// 10 % catches it on boards up to 10 corners wide, and re-fitting a view costs ≈ 0.1 ms).
pub const LABEL_CHECK_FRACTION: f64 = 0.1;
/// A relabelling must bring the view's RMS down by this factor to count as clearly better:
/// a corner-order error moves corners by a whole square (tens of pixels), so a true fix
/// gains far more than 3×, while noise and misfit change an RMS by a few per cent.
pub const CLEARLY_BETTER: f64 = 3.0;
/// "Fits as well": a relabelling's RMS within 10 % of the given one's (a rigid relabelling
/// fits exactly as well; 10 % absorbs the distortion's slight asymmetry).
pub const TIE: f64 = 1.1;

/// A relabelling of a W×H grid (corner (i, j) is index i·W + j).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relabelling {
    /// (i, j) → (i, W − 1 − j).
    MirrorColumns,
    /// (i, j) → (H − 1 − i, j).
    MirrorRows,
    /// (i, j) → (H − 1 − i, W − 1 − j): the order reversed.
    Reversed,
    /// (i, j) → (j, i) (square boards).
    Transposed,
    /// (i, j) → (W − 1 − j, H − 1 − i) (square boards).
    AntiTransposed,
    /// k → k + 1 along the reading order (the last corner dropped).
    ShiftedForward,
    /// k → k − 1 along the reading order (the first corner dropped).
    ShiftedBack,
}

impl Relabelling {
    /// Every candidate.
    pub const ALL: [Self; 7] = [
        Self::MirrorColumns,
        Self::MirrorRows,
        Self::Reversed,
        Self::Transposed,
        Self::AntiTransposed,
        Self::ShiftedForward,
        Self::ShiftedBack,
    ];

    /// The name used in reasons.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::MirrorColumns => "mirrored (columns reversed)",
            Self::MirrorRows => "mirrored (rows reversed)",
            Self::Reversed => "reversed",
            Self::Transposed => "transposed",
            Self::AntiTransposed => "anti-transposed",
            Self::ShiftedForward => "shifted by one corner forward",
            Self::ShiftedBack => "shifted by one corner back",
        }
    }

    /// Whether it is a reflection of the grid (a board seen from the other side).
    #[must_use]
    pub fn is_reflection(self) -> bool {
        matches!(
            self,
            Self::MirrorColumns | Self::MirrorRows | Self::Transposed | Self::AntiTransposed
        )
    }

    /// σ(k) on a `cols`×`rows` grid, `None` when it leaves the grid or does not apply.
    #[must_use]
    pub fn map(self, k: usize, cols: usize, rows: usize) -> Option<usize> {
        let n = cols * rows;
        if k >= n || cols == 0 {
            return None;
        }
        let (i, j) = (k / cols, k % cols);
        let square = cols == rows;
        match self {
            Self::MirrorColumns => Some(i * cols + (cols - 1 - j)),
            Self::MirrorRows => Some((rows - 1 - i) * cols + j),
            Self::Reversed => Some(n - 1 - k),
            Self::Transposed => square.then_some(j * cols + i),
            Self::AntiTransposed => square.then_some((cols - 1 - j) * cols + (rows - 1 - i)),
            Self::ShiftedForward => (k + 1 < n).then_some(k + 1),
            Self::ShiftedBack => k.checked_sub(1),
        }
    }
}

/// The side of the board the camera is on: the sign of the camera centre's z in the board
/// frame, C = −Rᵀt (the board plane is z = 0).
#[must_use]
pub fn camera_side(pose: &Pose) -> f64 {
    let c = -pose.rotation.inverse().rotate(&pose.translation);
    c.z.signum()
}

/// A labelling verdict with what was measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Mislabelled {
    /// The labelling that fits.
    pub relabelling: Relabelling,
    /// RMS of the given labelling (px, camera fixed, pose re-fitted).
    pub rms_given_px: f64,
    /// RMS of the relabelled view (px).
    pub rms_relabelled_px: f64,
    /// The reason, with the numbers.
    pub reason: String,
}

/// The RMS residual and pose of `pixels` labelled as board corners `labels` under `camera`.
fn fit<L: CalibrationLens<N>, const N: usize>(
    camera: &Camera<f64, L>,
    rays: &[Vector3<f64>],
    pixels: &[[f64; 2]],
    points: &[Point3<f64>],
) -> Option<(f64, Pose)> {
    let board: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
    let pose = pose_from_rays(&board, rays)?;
    let mut sq = 0.0;
    for (p, u) in points.iter().zip(pixels) {
        let q = camera.project(&pose.transform(p)).ok()?;
        sq += (q.x - u[0]).powi(2) + (q.y - u[1]).powi(2);
    }
    let rms = (sq / points.len().max(1) as f64).sqrt();
    rms.is_finite().then_some((rms, pose))
}

/// Checks the labelling of `view` (all its corners, whatever their weight) under `camera`
/// (module docs). `majority_side` is the side of the board most views see (±1), `threshold`
/// the outlier threshold (px): a given labelling that fits within it is never called wrong,
/// and a relabelling is clearly better only if it fits within it. `solution_rms_px` is the
/// view's RMS over all its corners at the current solution: the given labelling's score is
/// the better of it and the re-fit (the re-fit's pose is not the optimum).
#[must_use]
pub fn check_view<L: CalibrationLens<N>, const N: usize>(
    camera: &Camera<f64, L>,
    view: &View,
    board: BoardSize,
    square: f64,
    majority_side: Option<f64>,
    threshold: f64,
    solution_rms_px: f64,
) -> Option<Mislabelled> {
    let (cols, rows) = (board.cols(), board.rows());
    let opts = UndistortOptions::default();
    let mut rays = Vec::with_capacity(view.corners.len());
    let mut pixels = Vec::with_capacity(view.corners.len());
    let mut labels = Vec::with_capacity(view.corners.len());
    for c in &view.corners {
        if let Ok(r) = camera.unproject(&Point2::new(c.pixel[0], c.pixel[1]), &opts) {
            rays.push(r);
            pixels.push(c.pixel);
            labels.push(c.index);
        }
    }
    if labels.len() < 4 {
        return None;
    }
    let points = |map: &dyn Fn(usize) -> Option<usize>| -> Option<Vec<Point3<f64>>> {
        labels
            .iter()
            .map(|&k| map(k).map(|m| board_point(board, square, m)))
            .collect()
    };
    let given_points = points(&Some)?;
    let (rms_refit, pose_given) = fit(camera, &rays, &pixels, &given_points)
        .map_or((f64::INFINITY, None), |(r, p)| (r, Some(p)));
    let rms_given = rms_refit.min(solution_rms_px);
    if !rms_given.is_finite() {
        return None;
    }
    let mut best: Option<Mislabelled> = None;
    for rl in Relabelling::ALL {
        // A shift drops one corner: score the corners it keeps, like for like.
        let keep: Vec<usize> = (0..labels.len())
            .filter(|&i| labels.get(i).and_then(|&k| rl.map(k, cols, rows)).is_some())
            .collect();
        if keep.len() < 4 {
            continue;
        }
        let sub_rays: Vec<Vector3<f64>> =
            keep.iter().filter_map(|&i| rays.get(i).copied()).collect();
        let sub_px: Vec<[f64; 2]> = keep
            .iter()
            .filter_map(|&i| pixels.get(i).copied())
            .collect();
        let Some(relabelled) = keep
            .iter()
            .map(|&i| {
                labels
                    .get(i)
                    .and_then(|&k| rl.map(k, cols, rows))
                    .map(|m| board_point(board, square, m))
            })
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        let Some((rms_rl, pose_rl)) = fit(camera, &sub_rays, &sub_px, &relabelled) else {
            continue;
        };
        let clearly =
            rms_given > threshold && rms_rl <= threshold && rms_rl * CLEARLY_BETTER <= rms_given;
        let side_fix = rl.is_reflection()
            && rms_rl <= TIE * rms_given
            && majority_side.is_some_and(|m| {
                pose_given.is_some_and(|p| camera_side(&p) != m) && camera_side(&pose_rl) == m
            });
        if !(clearly || side_fix) {
            continue;
        }
        let reason = if clearly {
            format!(
                "its corner labelling is wrong: relabelled {} its corners fit the camera with \
                 RMS {:.3} px, against {:.3} px as labelled ({:.0}× better)",
                rl.name(),
                rms_rl,
                rms_given,
                rms_given / rms_rl.max(f64::MIN_POSITIVE)
            )
        } else {
            format!(
                "its corner labelling is mirrored: as labelled the board is seen from behind \
                 (the other views see its front), while relabelled {} it fits from the front \
                 with RMS {:.3} px (as labelled {:.3} px)",
                rl.name(),
                rms_rl,
                rms_given
            )
        };
        if best.as_ref().is_none_or(|b| rms_rl < b.rms_relabelled_px) {
            best = Some(Mislabelled {
                relabelling: rl,
                rms_given_px: rms_given,
                rms_relabelled_px: rms_rl,
                reason,
            });
        }
    }
    best
}
