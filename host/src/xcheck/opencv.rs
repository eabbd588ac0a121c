//! OpenCV's functions on Obscura's types (cargo feature `opencv`: the `opencv` crate built
//! against the system OpenCV, modules calib3d and imgproc; image files are decoded by
//! Obscura, see [`read_grey`]).
//!
//! | Obscura | OpenCV |
//! |---------|--------|
//! | `calibrate`, opencv4/5/8/12 | `calibrateCameraExtended`: opencv4 = `CALIB_FIX_K3`, opencv8 = `CALIB_RATIONAL_MODEL`, opencv12 = `… \| CALIB_THIN_PRISM_MODEL`; fixes as `CALIB_FIX_*` |
//! | `calibrate`, kb4 | `fisheye::calibrate`, `RECOMPUTE_EXTRINSIC \| FIX_SKEW \| USE_INTRINSIC_GUESS` from f = [`FISHEYE_GUESS_FOCAL`]·w, the image centre, D = 0 (without a guess 4.6's `InitExtrinsics` fails on the sample photos, opencv #23962) |
//! | `Camera::project` | `projectPoints` / `fisheye::projectPoints` |
//! | undistortion | `undistortPoints` (with a termination criterion) / `fisheye::undistortPoints` |
//! | `detect` | `findChessboardCorners` (`ADAPTIVE_THRESH \| NORMALIZE_IMAGE`) + `cornerSubPix` |
//!
//! Termination of the calibrations: (COUNT + EPS, [`CALIBRATION_MAX_ITERATIONS`],
//! [`CALIBRATION_EPS`]), as calib-data/calibrate/opencv_calibrate.py. `calibrateCamera`
//! copies the image points into `f32`; the points are passed as `f32` here so that the
//! rounding is explicit (see [`super::run::round_to_f32`]).

use opencv::calib3d;
use opencv::core::{
    self, Mat, Point2d, Point2f, Point3d, Point3f, Size, TermCriteria, TermCriteria_Type, Vector,
};
use opencv::imgproc;
use opencv::prelude::*;

use super::error::XcheckError;
use super::scene::GreyImage;
use crate::calibrate::{CalibrationOptions, Fix, Observations};
use crate::detect::BoardSize;
use crate::formats::camera_json::CameraFile;
use obscura_core::camera::distortion::LensModel;

/// Iteration cap of the calibrations.
pub const CALIBRATION_MAX_ITERATIONS: i32 = 200;
/// Their relative-change threshold.
pub const CALIBRATION_EPS: f64 = 1e-15;
/// The fisheye focal-length guess as a fraction of the image width.
pub const FISHEYE_GUESS_FOCAL: f64 = 0.85;
/// `cornerSubPix`'s half-window as a fraction of the smallest grid spacing (a window ≈ 0.6
/// of a square; calib-data/detect/opencv_detect.py).
pub const SUBPIX_WINDOW_FRACTION: f64 = 0.3;
/// Smallest `cornerSubPix` half-window (px).
pub const SUBPIX_MIN_HALF_WINDOW: i32 = 2;
/// Largest `cornerSubPix` half-window (px; the tutorial's 11).
pub const SUBPIX_MAX_HALF_WINDOW: i32 = 11;
/// `cornerSubPix` iterations (the tutorial's).
pub const SUBPIX_MAX_ITERATIONS: i32 = 30;
/// `cornerSubPix`'s movement threshold (px; the tutorial's).
pub const SUBPIX_EPS: f64 = 0.001;

fn cv_err(call: &'static str) -> impl FnOnce(opencv::Error) -> XcheckError {
    move |e| XcheckError::OpenCv {
        call: call.to_owned(),
        message: e.message,
    }
}

/// OpenCV's version string.
#[must_use]
pub fn version() -> String {
    core::get_version_string().unwrap_or_else(|_| "unknown".to_owned())
}

/// COUNT + EPS criteria.
///
/// # Errors
/// [`XcheckError::OpenCv`] if OpenCV refuses them.
pub fn criteria(max_iterations: i32, eps: f64) -> Result<TermCriteria, XcheckError> {
    TermCriteria::new(
        TermCriteria_Type::COUNT as i32 + TermCriteria_Type::EPS as i32,
        max_iterations,
        eps,
    )
    .map_err(cv_err("TermCriteria"))
}

/// One OpenCV calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenCvCalibration {
    /// The camera (skew 0).
    pub camera: CameraFile,
    /// OpenCV's RMS (px).
    pub rms_px: f64,
    /// rvec of each view (camera_from_board).
    pub rvecs: Vec<[f64; 3]>,
    /// tvec of each view.
    pub tvecs: Vec<[f64; 3]>,
    /// The flags, by name.
    pub flags: Vec<&'static str>,
    /// Per-view RMS (`calibrateCameraExtended`; empty for the fisheye).
    pub per_view_rms_px: Vec<f64>,
}

/// The camera matrix of (fx, fy, cx, cy).
///
/// # Errors
/// [`XcheckError::OpenCv`].
pub fn camera_matrix(p: &[f64; 5]) -> Result<Mat, XcheckError> {
    Mat::from_slice_2d(&[[p[0], p[4], p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]])
        .map_err(cv_err("Mat"))
}

fn mat_f64(m: &Mat, call: &'static str) -> Result<Vec<f64>, XcheckError> {
    let mut c = Mat::default();
    m.convert_to(&mut c, core::CV_64F, 1.0, 0.0)
        .map_err(cv_err(call))?;
    let c = c.reshape(1, 1).map_err(cv_err(call))?;
    let n = c.cols();
    (0..n)
        .map(|i| c.at_2d::<f64>(0, i).copied().map_err(cv_err(call)))
        .collect()
}

fn vec3(m: &Mat, call: &'static str) -> Result<[f64; 3], XcheckError> {
    match mat_f64(m, call)?.as_slice() {
        [a, b, c] => Ok([*a, *b, *c]),
        v => Err(XcheckError::OpenCv {
            call: call.to_owned(),
            message: format!("expected 3 values, got {}", v.len()),
        }),
    }
}

fn size_of(obs: &Observations) -> Size {
    Size::new(obs.image_size[0] as i32, obs.image_size[1] as i32)
}

/// The flags of `options` for `calibrateCamera` (opencv models) or `fisheye::calibrate`.
fn flags(options: &CalibrationOptions) -> Result<(i32, Vec<&'static str>), XcheckError> {
    let mut f = 0;
    let mut names = Vec::new();
    let mut add = |flag: i32, name: &'static str| {
        f |= flag;
        names.push(name);
    };
    if options.fixes.skew_is_free() {
        return Err(XcheckError::Unsupported(
            "--opencv: OpenCV's calibrateCamera has no skew (drop --free-skew)".into(),
        ));
    }
    let fisheye = options.model == LensModel::KannalaBrandt4;
    if fisheye {
        add(
            calib3d::Fisheye_CALIB_RECOMPUTE_EXTRINSIC,
            "fisheye::CALIB_RECOMPUTE_EXTRINSIC",
        );
        add(calib3d::Fisheye_CALIB_FIX_SKEW, "fisheye::CALIB_FIX_SKEW");
        add(
            calib3d::Fisheye_CALIB_USE_INTRINSIC_GUESS,
            "fisheye::CALIB_USE_INTRINSIC_GUESS",
        );
    }
    match options.model {
        LensModel::OpenCv4 => add(calib3d::CALIB_FIX_K3, "CALIB_FIX_K3"),
        LensModel::OpenCv8 => add(calib3d::CALIB_RATIONAL_MODEL, "CALIB_RATIONAL_MODEL"),
        LensModel::OpenCv12 => {
            add(calib3d::CALIB_RATIONAL_MODEL, "CALIB_RATIONAL_MODEL");
            add(calib3d::CALIB_THIN_PRISM_MODEL, "CALIB_THIN_PRISM_MODEL");
        }
        _ => {}
    }
    let mut prism_fixed = false;
    for fix in &options.fixes.fixes {
        match (*fix, fisheye) {
            (Fix::Skew, _) => {}
            (Fix::Aspect, false) => add(calib3d::CALIB_FIX_ASPECT_RATIO, "CALIB_FIX_ASPECT_RATIO"),
            (Fix::PrincipalPoint, false) => {
                add(
                    calib3d::CALIB_FIX_PRINCIPAL_POINT,
                    "CALIB_FIX_PRINCIPAL_POINT",
                );
            }
            (Fix::PrincipalPoint, true) => add(
                calib3d::Fisheye_CALIB_FIX_PRINCIPAL_POINT,
                "fisheye::CALIB_FIX_PRINCIPAL_POINT",
            ),
            (Fix::ZeroTangential, false) => {
                add(calib3d::CALIB_ZERO_TANGENT_DIST, "CALIB_ZERO_TANGENT_DIST");
            }
            (Fix::K(n), false) => {
                let flag = match n {
                    1 => calib3d::CALIB_FIX_K1,
                    2 => calib3d::CALIB_FIX_K2,
                    3 => calib3d::CALIB_FIX_K3,
                    4 => calib3d::CALIB_FIX_K4,
                    5 => calib3d::CALIB_FIX_K5,
                    _ => calib3d::CALIB_FIX_K6,
                };
                add(
                    flag,
                    [
                        "CALIB_FIX_K1",
                        "CALIB_FIX_K2",
                        "CALIB_FIX_K3",
                        "CALIB_FIX_K4",
                        "CALIB_FIX_K5",
                        "CALIB_FIX_K6",
                    ][usize::from(n.clamp(1, 6) - 1)],
                );
            }
            (Fix::K(n @ 1..=4), true) => {
                let flag = match n {
                    1 => calib3d::Fisheye_CALIB_FIX_K1,
                    2 => calib3d::Fisheye_CALIB_FIX_K2,
                    3 => calib3d::Fisheye_CALIB_FIX_K3,
                    _ => calib3d::Fisheye_CALIB_FIX_K4,
                };
                add(
                    flag,
                    [
                        "fisheye::CALIB_FIX_K1",
                        "fisheye::CALIB_FIX_K2",
                        "fisheye::CALIB_FIX_K3",
                        "fisheye::CALIB_FIX_K4",
                    ][usize::from(n - 1)],
                );
            }
            (Fix::S(_), false) => {
                // OpenCV fixes the four thin-prism coefficients together only.
                let all = (1..=4).all(|k| options.fixes.has(Fix::S(k)));
                if !all {
                    return Err(XcheckError::Unsupported(
                        "--opencv: OpenCV fixes s1..s4 only together (CALIB_FIX_S1_S2_S3_S4)"
                            .into(),
                    ));
                }
                if !prism_fixed {
                    prism_fixed = true;
                    add(calib3d::CALIB_FIX_S1_S2_S3_S4, "CALIB_FIX_S1_S2_S3_S4");
                }
            }
            (Fix::Focal | Fix::Intrinsics, false) => {
                return Err(XcheckError::Unsupported(format!(
                    "--opencv: --fix {fix} keeps a known camera's values, and xcheck starts \
                     from none"
                )));
            }
            (other, true) => {
                return Err(XcheckError::Unsupported(format!(
                    "--opencv: cv::fisheye::calibrate has no equivalent of --fix {other}"
                )));
            }
        }
    }
    Ok((f, names))
}

/// Board points of every view, as `calibrateCamera` takes them.
type ObjectPoints = Vector<Vector<Point3f>>;
/// Corners of every view, as `calibrateCamera` takes them.
type ImagePoints = Vector<Vector<Point2f>>;

/// The board points and the corners (f32) of every view's used corners; every used corner
/// must have weight 1 (OpenCV takes no weights).
fn points(obs: &Observations) -> Result<(ObjectPoints, ImagePoints), XcheckError> {
    let mut objs = Vector::<Vector<Point3f>>::new();
    let mut imgs = Vector::<Vector<Point2f>>::new();
    for v in &obs.views {
        let mut o = Vector::<Point3f>::new();
        let mut i = Vector::<Point2f>::new();
        for c in v.corners.iter().filter(|c| c.weight > 0.0) {
            if c.weight != 1.0 {
                return Err(XcheckError::Unsupported(format!(
                    "--opencv: {} has a corner of weight {} (OpenCV takes none)",
                    v.image, c.weight
                )));
            }
            let p = c.board_point;
            o.push(Point3f::new(p.x as f32, p.y as f32, p.z as f32));
            i.push(Point2f::new(c.pixel[0] as f32, c.pixel[1] as f32));
        }
        objs.push(o);
        imgs.push(i);
    }
    Ok((objs, imgs))
}

/// `calibrateCameraExtended` (OpenCV models) or `fisheye::calibrate` (kb4) on the views of
/// `obs` with the model and fixes of `options` (module docs).
///
/// # Errors
/// [`XcheckError::Unsupported`] for options OpenCV has no flag for; [`XcheckError::OpenCv`]
/// when OpenCV fails.
pub fn calibrate(
    obs: &Observations,
    options: &CalibrationOptions,
) -> Result<OpenCvCalibration, XcheckError> {
    calibrate_with(
        obs,
        options,
        criteria(CALIBRATION_MAX_ITERATIONS, CALIBRATION_EPS)?,
        true,
    )
}

/// OpenCV's default termination of `calibrateCamera`: (COUNT + EPS, 30, DBL_EPSILON).
///
/// # Errors
/// [`XcheckError::OpenCv`].
pub fn default_calibration_criteria() -> Result<TermCriteria, XcheckError> {
    criteria(30, f64::EPSILON)
}

/// [`calibrate`] with other termination `crit`, and with `extended` false the plain
/// `calibrateCamera` (no standard deviations, no per-view errors; the fisheye ignores it).
///
/// # Errors
/// As [`calibrate`].
pub fn calibrate_with(
    obs: &Observations,
    options: &CalibrationOptions,
    crit: TermCriteria,
    extended: bool,
) -> Result<OpenCvCalibration, XcheckError> {
    let (flag_bits, flag_names) = flags(options)?;
    let (objs, imgs) = points(obs)?;
    let size = size_of(obs);
    let mut rvecs = Vector::<Mat>::new();
    let mut tvecs = Vector::<Mat>::new();
    let [w, h] = obs.image_size.map(|v| v as f64);
    let (rms, k, d, per_view) = if options.model == LensModel::KannalaBrandt4 {
        let f0 = FISHEYE_GUESS_FOCAL * w;
        let mut k = camera_matrix(&[f0, f0, (w - 1.0) * 0.5, (h - 1.0) * 0.5, 0.0])?;
        let mut d = Mat::from_slice(&[0.0_f64; 4])
            .and_then(|m| m.try_clone())
            .map_err(cv_err("Mat"))?;
        // fisheye::calibrate wants CV_64F points: one 1×N CV_64FC3 / CV_64FC2 matrix per view.
        let mut obj64 = Vector::<Mat>::new();
        let mut img64 = Vector::<Mat>::new();
        for (o, i) in objs.iter().zip(imgs.iter()) {
            let o: Vec<Point3d> = o
                .iter()
                .map(|p| Point3d::new(p.x.into(), p.y.into(), p.z.into()))
                .collect();
            let i: Vec<Point2d> = i
                .iter()
                .map(|p| Point2d::new(p.x.into(), p.y.into()))
                .collect();
            obj64.push(
                Mat::from_slice(&o)
                    .and_then(|m| m.try_clone())
                    .map_err(cv_err("Mat"))?,
            );
            img64.push(
                Mat::from_slice(&i)
                    .and_then(|m| m.try_clone())
                    .map_err(cv_err("Mat"))?,
            );
        }
        let rms = calib3d::calibrate(
            &obj64, &img64, size, &mut k, &mut d, &mut rvecs, &mut tvecs, flag_bits, crit,
        )
        .map_err(cv_err("fisheye::calibrate"))?;
        (rms, k, d, Vec::new())
    } else {
        let mut k = camera_matrix(&[1.0, options.fixes.aspect_ratio, 0.0, 0.0, 0.0])?;
        let mut d = Mat::default();
        if extended {
            let (mut si, mut se, mut pv) = (Mat::default(), Mat::default(), Mat::default());
            let rms = calib3d::calibrate_camera_extended(
                &objs, &imgs, size, &mut k, &mut d, &mut rvecs, &mut tvecs, &mut si, &mut se,
                &mut pv, flag_bits, crit,
            )
            .map_err(cv_err("calibrateCameraExtended"))?;
            (rms, k, d, mat_f64(&pv, "calibrateCameraExtended")?)
        } else {
            let rms = calib3d::calibrate_camera(
                &objs, &imgs, size, &mut k, &mut d, &mut rvecs, &mut tvecs, flag_bits, crit,
            )
            .map_err(cv_err("calibrateCamera"))?;
            (rms, k, d, Vec::new())
        }
    };
    let kk = mat_f64(&k, "camera matrix")?;
    let mut dist = mat_f64(&d, "distortion")?;
    dist.truncate(options.model.n_distortion());
    let camera = CameraFile {
        model: options.model,
        image_size: obs.image_size,
        pinhole: [
            kk.first().copied().unwrap_or(f64::NAN),
            kk.get(4).copied().unwrap_or(f64::NAN),
            kk.get(2).copied().unwrap_or(f64::NAN),
            kk.get(5).copied().unwrap_or(f64::NAN),
            0.0,
        ],
        distortion: dist,
        stddev: None,
        rms_px: Some(rms),
    };
    Ok(OpenCvCalibration {
        camera,
        rms_px: rms,
        rvecs: rvecs
            .iter()
            .map(|m| vec3(&m, "rvec"))
            .collect::<Result<_, _>>()?,
        tvecs: tvecs
            .iter()
            .map(|m| vec3(&m, "tvec"))
            .collect::<Result<_, _>>()?,
        flags: flag_names,
        per_view_rms_px: per_view,
    })
}

/// Board points as OpenCV's f64 vector.
#[must_use]
pub fn points3(points: &[[f64; 3]]) -> Vector<Point3d> {
    points
        .iter()
        .map(|p| Point3d::new(p[0], p[1], p[2]))
        .collect()
}

/// Pixels as OpenCV's f64 vector.
#[must_use]
pub fn points2(points: &[[f64; 2]]) -> Vector<Point2d> {
    points.iter().map(|p| Point2d::new(p[0], p[1])).collect()
}

/// The distortion coefficients as a 1×N matrix.
fn dist_mat(camera: &CameraFile) -> Result<Mat, XcheckError> {
    Mat::from_slice(&camera.distortion)
        .and_then(|m| m.try_clone())
        .map_err(cv_err("Mat"))
}

/// A prepared OpenCV camera (matrices built once, for benchmarks).
#[derive(Debug)]
pub struct CvCamera {
    /// The camera matrix.
    pub k: Mat,
    /// The distortion coefficients.
    pub d: Mat,
    /// Whether it is `cv::fisheye`.
    pub fisheye: bool,
}

impl CvCamera {
    /// The OpenCV matrices of `camera`.
    ///
    /// # Errors
    /// [`XcheckError::OpenCv`]; [`XcheckError::Unsupported`] for a non-zero skew with an
    /// OpenCV model (which has none).
    pub fn new(camera: &CameraFile) -> Result<Self, XcheckError> {
        let fisheye = camera.model == LensModel::KannalaBrandt4;
        if !fisheye && camera.pinhole[4] != 0.0 {
            return Err(XcheckError::Unsupported(
                "OpenCV's projectPoints has no skew".into(),
            ));
        }
        Ok(Self {
            k: camera_matrix(&camera.pinhole)?,
            d: dist_mat(camera)?,
            fisheye,
        })
    }

    /// `projectPoints` (or `fisheye::projectPoints`) of `points` seen from (rvec, tvec), into
    /// `out`.
    ///
    /// # Errors
    /// [`XcheckError::OpenCv`].
    pub fn project_into(
        &self,
        points: &Vector<Point3d>,
        rvec: [f64; 3],
        tvec: [f64; 3],
        out: &mut Vector<Point2d>,
    ) -> Result<(), XcheckError> {
        let r = Vector::<f64>::from_slice(&rvec);
        let t = Vector::<f64>::from_slice(&tvec);
        if self.fisheye {
            calib3d::fisheye_project_points_vec_def(points, out, &r, &t, &self.k, &self.d)
                .map_err(cv_err("fisheye::projectPoints"))
        } else {
            calib3d::project_points_def(points, &r, &t, &self.k, &self.d, out)
                .map_err(cv_err("projectPoints"))
        }
    }

    /// `undistortPoints` (or `fisheye::undistortPoints`) of `pixels` to normalised points,
    /// iterating until `criteria` (OpenCV: EPS on the pixel residual), into `out`.
    ///
    /// # Errors
    /// [`XcheckError::OpenCv`].
    pub fn undistort_into(
        &self,
        pixels: &Vector<Point2d>,
        criteria: TermCriteria,
        out: &mut Vector<Point2d>,
    ) -> Result<(), XcheckError> {
        let none = core::no_array();
        if self.fisheye {
            calib3d::fisheye_undistort_points(pixels, out, &self.k, &self.d, &none, &none, criteria)
                .map_err(cv_err("fisheye::undistortPoints"))
        } else {
            calib3d::undistort_points_iter(pixels, out, &self.k, &self.d, &none, &none, criteria)
                .map_err(cv_err("undistortPoints"))
        }
    }
}

/// `projectPoints` of `points` (board frame) seen from (rvec, tvec) by `camera`.
///
/// # Errors
/// As [`CvCamera::new`] and [`CvCamera::project_into`].
pub fn project_points(
    camera: &CameraFile,
    rvec: [f64; 3],
    tvec: [f64; 3],
    points: &[[f64; 3]],
) -> Result<Vec<[f64; 2]>, XcheckError> {
    let cam = CvCamera::new(camera)?;
    let mut out = Vector::<Point2d>::new();
    cam.project_into(&points3(points), rvec, tvec, &mut out)?;
    Ok(out.iter().map(|p| [p.x, p.y]).collect())
}

/// `undistortPoints` of `pixels` by `camera` to normalised points, iterating at most
/// `max_iterations` times until the pixel residual is below `eps_px`.
///
/// # Errors
/// As [`CvCamera::new`] and [`CvCamera::undistort_into`].
pub fn undistort_points(
    camera: &CameraFile,
    pixels: &[[f64; 2]],
    max_iterations: i32,
    eps_px: f64,
) -> Result<Vec<[f64; 2]>, XcheckError> {
    let cam = CvCamera::new(camera)?;
    let mut out = Vector::<Point2d>::new();
    cam.undistort_into(
        &points2(pixels),
        criteria(max_iterations, eps_px)?,
        &mut out,
    )?;
    Ok(out.iter().map(|p| [p.x, p.y]).collect())
}

/// An 8-bit grey image as an OpenCV matrix (a copy).
///
/// # Errors
/// [`XcheckError::OpenCv`] for a size that does not match the samples.
pub fn grey_mat(img: &GreyImage) -> Result<Mat, XcheckError> {
    let m = Mat::new_rows_cols_with_data(img.height as i32, img.width as i32, &img.pixels)
        .map_err(cv_err("Mat"))?;
    m.try_clone().map_err(cv_err("Mat"))
}

/// An image file as an 8-bit grey OpenCV matrix, decoded by Obscura
/// ([`crate::imageio::load_grey`], then [`GreyImage::from_f32`]: exact for 8-bit files), so
/// that OpenCV's detector sees the very pixels Obscura's detector sees and the comparison is
/// of detectors, not of JPEG decoders. OpenCV's own `imread` is not linked: its `imgcodecs`
/// module pulls 117 more shared libraries into every start of the `obscura` binary (0.133 s
/// instead of 0.018 s). The cv2 suites still read files with `cv2.imread`.
///
/// # Errors
/// [`XcheckError::Parse`] when the file cannot be read or decoded; [`XcheckError::OpenCv`]
/// for the matrix.
pub fn read_grey(path: &std::path::Path) -> Result<Mat, XcheckError> {
    let loaded = crate::imageio::load_grey(path).map_err(|e| XcheckError::Parse {
        file: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let grey = GreyImage::from_f32(path.display().to_string(), &loaded.image);
    grey_mat(&grey)
}

/// The smallest distance between grid neighbours (px).
fn min_spacing(c: &[[f64; 2]], board: BoardSize) -> f64 {
    let (w, h) = (board.cols(), board.rows());
    let mut best = f64::INFINITY;
    let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    for i in 0..h {
        for j in 0..w {
            let Some(&p) = c.get(i * w + j) else { continue };
            if let Some(&q) = c.get(i * w + j + 1).filter(|_| j + 1 < w) {
                best = best.min(d(p, q));
            }
            if let Some(&q) = c.get((i + 1) * w + j).filter(|_| i + 1 < h) {
                best = best.min(d(p, q));
            }
        }
    }
    best
}

/// OpenCV's classic detector on a grey matrix: `findChessboardCorners` (`ADAPTIVE_THRESH |
/// NORMALIZE_IMAGE`), then `cornerSubPix` with a half-window of [`SUBPIX_WINDOW_FRACTION`] of
/// the smallest grid spacing, clamped to [[`SUBPIX_MIN_HALF_WINDOW`],
/// [`SUBPIX_MAX_HALF_WINDOW`]], criteria (EPS + COUNT, [`SUBPIX_MAX_ITERATIONS`],
/// [`SUBPIX_EPS`]). `None` when it finds no board. Corners in OpenCV's own order.
///
/// # Errors
/// [`XcheckError::OpenCv`].
pub fn find_corners(image: &Mat, board: BoardSize) -> Result<Option<Vec<[f64; 2]>>, XcheckError> {
    let mut corners = Vector::<Point2f>::new();
    let pattern = Size::new(board.cols() as i32, board.rows() as i32);
    let found = calib3d::find_chessboard_corners(
        image,
        pattern,
        &mut corners,
        calib3d::CALIB_CB_ADAPTIVE_THRESH | calib3d::CALIB_CB_NORMALIZE_IMAGE,
    )
    .map_err(cv_err("findChessboardCorners"))?;
    if !found {
        return Ok(None);
    }
    let raw: Vec<[f64; 2]> = corners.iter().map(|p| [p.x.into(), p.y.into()]).collect();
    let half = ((SUBPIX_WINDOW_FRACTION * min_spacing(&raw, board)).floor() as i32)
        .clamp(SUBPIX_MIN_HALF_WINDOW, SUBPIX_MAX_HALF_WINDOW);
    imgproc::corner_sub_pix(
        image,
        &mut corners,
        Size::new(half, half),
        Size::new(-1, -1),
        criteria(SUBPIX_MAX_ITERATIONS, SUBPIX_EPS)?,
    )
    .map_err(cv_err("cornerSubPix"))?;
    Ok(Some(
        corners.iter().map(|p| [p.x.into(), p.y.into()]).collect(),
    ))
}

/// Runs OpenCV single-threaded (`cv::setNumThreads(1)`), for benchmarks beside Obscura's
/// single-threaded solver.
///
/// # Errors
/// [`XcheckError::OpenCv`].
pub fn single_threaded() -> Result<(), XcheckError> {
    core::set_num_threads(1).map_err(cv_err("setNumThreads"))
}
