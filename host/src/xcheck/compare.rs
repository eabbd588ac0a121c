//! Comparing two cameras: parameter by parameter (with Obscura's standard deviations), and by
//! what matters in the end, where they put the pixels.
//!
//! # Projection difference over the image
//! A grid of [`GRID_COLS`] × [`GRID_ROWS`] pixels spans the whole image, edge to edge
//! (x from −0.5 to w − 0.5, y from −0.5 to h − 0.5: the outer edges of the border pixels).
//! Each grid pixel u is unprojected with the reference camera to its ray,
//! x = D_ref⁻¹(K_ref⁻¹ u), and projected with Obscura's, u' = K·D(x); the difference is
//! ‖u' − u‖ in pixels. Grid pixels the reference cannot unproject (no preimage inside its
//! valid region, a fisheye ray at 90° or more) are counted, not compared.

use crate::demo::compare::grid_difference;
use obscura_core::Pinhole;
use obscura_core::camera::distortion::{AnyDistortion, UndistortOptions};
use obscura_core::linalg::Point2;

use super::error::XcheckError;
use crate::calibrate::camera_json::CameraFile;
use crate::calibrate::params::PINHOLE_NAMES;

/// Columns of the comparison grid (every 20 px at 640 wide).
pub const GRID_COLS: usize = 33;
/// Rows of the comparison grid (every 20 px at 480 high).
pub const GRID_ROWS: usize = 25;

/// One parameter of both cameras.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterRow {
    /// Its name (fx, fy, cx, cy, skew, then the model's coefficients).
    pub name: &'static str,
    /// Obscura's value.
    pub obscura: f64,
    /// Obscura's standard deviation (0 for a fixed parameter).
    pub sigma: f64,
    /// The reference's value.
    pub reference: f64,
}

impl ParameterRow {
    /// Obscura − reference.
    #[must_use]
    pub fn difference(&self) -> f64 {
        self.obscura - self.reference
    }

    /// (Obscura − reference) / σ_Obscura; `None` for a fixed parameter (σ = 0).
    #[must_use]
    pub fn difference_in_sigma(&self) -> Option<f64> {
        (self.sigma > 0.0).then(|| self.difference() / self.sigma)
    }
}

/// The parameters of `ours` (with its standard deviations) beside those of `theirs`, in
/// Obscura's order: fx fy cx cy, skew when either has one, then the coefficients.
///
/// # Errors
/// [`XcheckError::Unsupported`] when the two cameras are of different models.
pub fn parameter_rows(
    ours: &CameraFile,
    theirs: &CameraFile,
) -> Result<Vec<ParameterRow>, XcheckError> {
    if ours.model != theirs.model {
        return Err(XcheckError::Unsupported(format!(
            "cannot compare a {} camera with a {} camera parameter by parameter",
            ours.model, theirs.model
        )));
    }
    let zero = ([0.0; 5], vec![0.0; ours.distortion.len()]);
    let (sp, sd) = ours.stddev.as_ref().unwrap_or(&zero);
    let mut rows = Vec::new();
    for (i, name) in PINHOLE_NAMES.iter().enumerate() {
        let skew = i == 4;
        if skew && ours.pinhole[4] == 0.0 && theirs.pinhole[4] == 0.0 && sp[4] == 0.0 {
            continue;
        }
        rows.push(ParameterRow {
            name,
            obscura: ours.pinhole[i],
            sigma: sp[i],
            reference: theirs.pinhole[i],
        });
    }
    for (k, name) in ours.model.coefficient_names().iter().enumerate() {
        rows.push(ParameterRow {
            name,
            obscura: ours.distortion.get(k).copied().unwrap_or(f64::NAN),
            sigma: sd.get(k).copied().unwrap_or(0.0),
            reference: theirs.distortion.get(k).copied().unwrap_or(f64::NAN),
        });
    }
    Ok(rows)
}

/// How far apart two cameras put the pixels of the image (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionDifference {
    /// The largest difference (px).
    pub max_px: f64,
    /// √(mean squared difference) over the compared grid pixels (px).
    pub rms_px: f64,
    /// Grid pixels compared.
    pub compared: usize,
    /// Grid pixels the reference could not unproject.
    pub skipped: usize,
}

fn core_camera(
    which: &str,
    c: &CameraFile,
) -> Result<(Pinhole<f64>, AnyDistortion<f64>), XcheckError> {
    let err = |e: obscura_core::Error| XcheckError::Camera {
        which: which.to_owned(),
        reason: e.to_string(),
    };
    Ok((c.pinhole().map_err(err)?, c.distortion().map_err(err)?))
}

/// The projection difference of `ours` against `theirs` over the [`GRID_COLS`] ×
/// [`GRID_ROWS`] grid (module docs). `which` names the reference in errors.
///
/// # Errors
/// [`XcheckError::Camera`] for a camera the core rejects; [`XcheckError::Unsupported`] for
/// different image sizes or models.
///
/// ```
/// use obscura::calibrate::camera_json::CameraFile;
/// use obscura::xcheck::compare::projection_difference;
/// use obscura_core::camera::distortion::LensModel;
/// let a = CameraFile {
///     model: LensModel::OpenCv5,
///     image_size: [640, 480],
///     pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
///     distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
///     stddev: None,
///     rms_px: None,
/// };
/// let mut b = a.clone();
/// b.pinhole[2] += 0.25; // the principal point 0.25 px to the right moves every pixel by 0.25
/// let d = projection_difference(&a, &b, "b").unwrap();
/// assert!((d.max_px - 0.25).abs() < 1e-9 && d.skipped == 0);
/// ```
pub fn projection_difference(
    ours: &CameraFile,
    theirs: &CameraFile,
    which: &str,
) -> Result<ProjectionDifference, XcheckError> {
    if ours.image_size != theirs.image_size {
        return Err(XcheckError::Unsupported(format!(
            "{which}: image size {:?} differs from Obscura's {:?}",
            theirs.image_size, ours.image_size
        )));
    }
    let (k_ours, d_ours) = core_camera("obscura", ours)?;
    let (k_ref, d_ref) = core_camera(which, theirs)?;
    let [w, h] = ours.image_size.map(|v| v as f64);
    let options = UndistortOptions::default();
    let pixels = (0..GRID_ROWS).flat_map(|i| {
        (0..GRID_COLS).map(move |j| {
            Point2::new(
                -0.5 + w * j as f64 / (GRID_COLS - 1) as f64,
                -0.5 + h * i as f64 / (GRID_ROWS - 1) as f64,
            )
        })
    });
    let d = grid_difference(pixels, |u| {
        let xd = k_ref.normalized_from_pixel(u).ok()?;
        let x = d_ref.undistort(&xd, &options).ok()?;
        let back = d_ours
            .distort(&x.point)
            .and_then(|xd| k_ours.pixel_from_normalized(&xd))
            .ok()?;
        Some((back - *u).norm())
    });
    Ok(ProjectionDifference {
        max_px: d.max_px,
        rms_px: d.rms_px,
        compared: d.samples,
        skipped: d.skipped,
    })
}

/// The pixel of board point `p` seen from the pose (rvec, tvec) (OpenCV's camera_from_board)
/// through the core: P_c = R(r)·p + t, then u = K·D(P_c,x/P_c,z, P_c,y/P_c,z) with the same
/// operations as `obscura_core::Camera::project`.
///
/// # Errors
/// [`XcheckError::Camera`] for a camera the core rejects or a point it cannot project
/// (behind the camera, outside the valid region).
pub fn project_core(
    camera: &CameraFile,
    rvec: [f64; 3],
    tvec: [f64; 3],
    p: [f64; 3],
) -> Result<[f64; 2], XcheckError> {
    use obscura_core::Rigid3;
    use obscura_core::linalg::{Point3, Vector3};
    let (k, d) = core_camera("camera", camera)?;
    let pose = Rigid3::from_rvec_tvec(
        &Vector3::new(rvec[0], rvec[1], rvec[2]),
        &Vector3::new(tvec[0], tvec[1], tvec[2]),
    );
    let pc = pose.transform_point(&Point3::new(p[0], p[1], p[2]));
    let err = |e: obscura_core::Error| XcheckError::Camera {
        which: "projection".into(),
        reason: e.to_string(),
    };
    if !(pc.z > 0.0) {
        return Err(err(obscura_core::Error::BehindCamera));
    }
    let iz = pc.z.recip();
    let xd = d.distort(&Point2::new(pc.x * iz, pc.y * iz)).map_err(err)?;
    let u = k.pixel_from_normalized(&xd).map_err(err)?;
    Ok([u.x, u.y])
}

/// `candidate` (another detector's corners of the same W×H board) reordered to match
/// `reference` as well as possible: of the readings of the grid that keep it a W×H grid
/// (as is, rows reversed, columns reversed, both = 180°), the one with the smallest sum of
/// squared distances to `reference`; with its name. `None` for a wrong corner count.
///
/// ```
/// use obscura::detect::BoardSize;
/// use obscura::xcheck::compare::align_corners;
/// let board = BoardSize::new(3, 2).unwrap();
/// let ours: Vec<[f64; 2]> = (0..6).map(|k| [(k % 3) as f64, (k / 3) as f64]).collect();
/// let theirs: Vec<[f64; 2]> = ours.iter().rev().copied().collect();
/// let (aligned, how) = align_corners(&ours, &theirs, board).unwrap();
/// assert_eq!(aligned, ours);
/// assert_eq!(how, "rotated 180°");
/// ```
#[must_use]
pub fn align_corners(
    reference: &[[f64; 2]],
    candidate: &[[f64; 2]],
    board: crate::detect::BoardSize,
) -> Option<(Vec<[f64; 2]>, &'static str)> {
    let (w, h) = (board.cols(), board.rows());
    if reference.len() != w * h || candidate.len() != w * h {
        return None;
    }
    let readings: [(&'static str, bool, bool); 4] = [
        ("as is", false, false),
        ("rows reversed", true, false),
        ("columns reversed", false, true),
        ("rotated 180°", true, true),
    ];
    readings
        .iter()
        .map(|&(name, flip_rows, flip_cols)| {
            let v: Vec<[f64; 2]> = (0..w * h)
                .map(|k| {
                    let (i, j) = (k / w, k % w);
                    let i = if flip_rows { h - 1 - i } else { i };
                    let j = if flip_cols { w - 1 - j } else { j };
                    candidate[i * w + j]
                })
                .collect();
            let cost: f64 = v
                .iter()
                .zip(reference)
                .map(|(a, b)| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2))
                .sum();
            (cost, v, name)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, v, name)| (v, name))
}
