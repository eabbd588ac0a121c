//! Comparing Obscura's camera with a reference's (OpenCV, mrcal, the truth of a scene) through
//! [`crate::compare`]: the parameters side by side ([`parameter_rows`]) and the projection
//! difference over the image ([`projection_difference`], [`Alignment::AsIs`]: two solvers on
//! the same observations must agree in their own frames). Plus the cross-check's own
//! single-point projection ([`project_core`]) and corner-order alignment ([`align_corners`]).

use obscura_core::linalg::Point2;

use super::error::XcheckError;
use crate::compare::{self, Alignment, ParameterComparison, ProjectionDifference};
use crate::formats::camera_json::CameraFile;
use crate::scene::SceneCamera;

/// A camera file as the core's camera; `which` names it in errors.
fn scene_camera(which: &str, c: &CameraFile) -> Result<SceneCamera, XcheckError> {
    let err = |e: obscura_core::Error| XcheckError::Camera {
        which: which.to_owned(),
        reason: e.to_string(),
    };
    Ok(SceneCamera::new(
        c.pinhole().map_err(err)?,
        c.distortion().map_err(err)?,
    ))
}

/// The parameters of `ours` (with its standard deviations) beside those of `theirs`
/// ([`compare::compare_parameters`]: fx fy cx cy, skew when either has one, then the
/// coefficients).
///
/// # Errors
/// [`XcheckError::Unsupported`] when the two cameras are of different models;
/// [`XcheckError::Camera`] for a camera the core rejects.
pub fn parameter_rows(
    ours: &CameraFile,
    theirs: &CameraFile,
) -> Result<Vec<ParameterComparison>, XcheckError> {
    if ours.model != theirs.model {
        return Err(XcheckError::Unsupported(format!(
            "cannot compare a {} camera with a {} camera parameter by parameter",
            ours.model, theirs.model
        )));
    }
    let sigma: Option<Vec<f64>> = ours
        .stddev
        .as_ref()
        .map(|(p, d)| p.iter().chain(d).copied().collect());
    compare::compare_parameters(
        &scene_camera("obscura", ours)?,
        sigma.as_deref(),
        &scene_camera("reference", theirs)?,
    )
    .map_err(|e| XcheckError::Unsupported(e.to_string()))
}

/// The projection difference of `ours` against `theirs` ([`compare::projection_difference`]
/// with the reference's rays, [`Alignment::AsIs`]). `which` names the reference in errors.
///
/// # Errors
/// [`XcheckError::Camera`] for a camera the core rejects; [`XcheckError::Unsupported`] for
/// different image sizes.
///
/// ```
/// use obscura::formats::camera_json::CameraFile;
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
/// assert!((d.errors.max - 0.25).abs() < 1e-9 && d.skipped() == 0);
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
    Ok(compare::projection_difference(
        &scene_camera(which, theirs)?,
        &scene_camera("obscura", ours)?,
        ours.image_size,
        Alignment::AsIs,
    ))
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
    let cam = scene_camera("camera", camera)?;
    let (k, d) = (cam.pinhole, cam.distortion);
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
