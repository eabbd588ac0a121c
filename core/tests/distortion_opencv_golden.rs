//! obscura's distortion models against OpenCV 4.6 itself: `cv::projectPoints` (4, 5, 8, 12
//! coefficients), `cv::fisheye::projectPoints`, their Jacobians, `cv::undistortPointsIter` and
//! `cv::fisheye::undistortPoints`, from `calib-data/opencv/distortion_golden.json`
//! (regenerate with `/usr/bin/python3 calib-data/opencv/make_golden.py`).
//!
//! Tolerances: projections 1e-9 px (OpenCV's and obscura's f64 evaluations differ only in the
//! order of a dozen roundings, ≈ 1e-13 px); Jacobians 1e-6 relative (measured ≈ 1e-15);
//! undistortion 1e-9 px where OpenCV converged. Where OpenCV did *not* converge (its own
//! forward residual > 1e-9 px: the fixed-point iteration of `undistortPoints` diverges or takes
//! its `icdist < 0` pass-through branch beyond the fold, and `fisheye::undistortPoints` clamps
//! θ_d to π/2), OpenCV is excluded as a reference: obscura must then either return a point with
//! a forward residual ≤ 1e-12 (it solved what OpenCV could not) or an error, and only for
//! pixels outside the guaranteed image of its valid region.

use obscura_core::camera::distortion::{
    AnyDistortion, Distortion, KannalaBrandt4, LensModel, UndistortOptions,
};
use obscura_core::linalg::{Point2, Vector3};
use serde::Deserialize;

const FIXTURE: &str = include_str!("../../calib-data/opencv/distortion_golden.json");

/// Projection agreement, pixels.
const PROJECTION_TOL_PX: f64 = 1e-9;
/// Jacobian agreement, relative to the largest entry of the same Jacobian row block...
const JACOBIAN_REL_TOL: f64 = 1e-6;
/// ...or absolutely, in pixels per unit of the parameter, for blocks that vanish at the axis:
/// `cv::fisheye::projectPoints` switches to a distortion factor of 1 for r < 1e-8, and its
/// coefficient derivatives there are ≈ 1e-33 px where the exact ones are ≈ 1e-24 px (both
/// negligible, but not equal to 1e-6 relative).
const JACOBIAN_ABS_FLOOR_PX: f64 = 1e-12;
/// Undistortion agreement where OpenCV converged, pixels, plus what OpenCV's own residual
/// allows (its residual / σ_min(J)).
const UNDISTORT_TOL_PX: f64 = 1e-9;
/// OpenCV's own forward residual below which it counts as converged, pixels.
const OPENCV_CONVERGED_PX: f64 = 1e-9;
/// Forward residual obscura must reach where OpenCV failed, normalised units.
const OBSCURA_RESIDUAL: f64 = 1e-12;

#[derive(Deserialize)]
struct Golden {
    opencv_version: String,
    opencv: Vec<Case>,
    fisheye: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    model: String,
    #[serde(rename = "K")]
    k: [f64; 4],
    dist: Vec<f64>,
    pure: Projection,
    general: Projection,
    undistort: Undistortion,
}

#[derive(Deserialize)]
struct Projection {
    #[serde(default)]
    rvec: Option<[f64; 3]>,
    #[serde(default)]
    tvec: Option<[f64; 3]>,
    object_points: Vec<[f64; 3]>,
    image_points: Vec<[f64; 2]>,
    jacobian: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Undistortion {
    pixels: Vec<[f64; 2]>,
    normalized: Vec<[f64; 2]>,
    opencv_residual_px: Vec<f64>,
}

fn golden() -> Golden {
    serde_json::from_str(FIXTURE).expect("fixture parses")
}

/// R = cos θ I + (1 − cos θ) n nᵀ + sin θ [n]×, as `cv::Rodrigues` (host reference).
fn rodrigues(r: [f64; 3]) -> [[f64; 3]; 3] {
    let t = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    if t == 0.0 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    let n = [r[0] / t, r[1] / t, r[2] / t];
    let (s, c) = t.sin_cos();
    let k = [[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]];
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (1.0 - c) * n[i] * n[j] + s * k[i][j] + if i == j { c } else { 0.0 };
        }
    }
    m
}

/// The camera-frame point of an object point.
fn camera_point(p: &Projection, x: [f64; 3]) -> [f64; 3] {
    let (Some(rvec), Some(tvec)) = (p.rvec, p.tvec) else {
        return x;
    };
    let r = rodrigues(rvec);
    let mut out = tvec;
    for i in 0..3 {
        for j in 0..3 {
            out[i] += r[i][j] * x[j];
        }
    }
    out
}

fn pixel(k: [f64; 4], xd: Point2<f64>) -> [f64; 2] {
    [k[0] * xd.x + k[2], k[1] * xd.y + k[3]]
}

/// Smallest singular value of a 2×2 matrix (closed form).
fn sigma_min(m: obscura_core::linalg::Matrix2<f64>) -> f64 {
    let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let s1 = (a + d).hypot(c - b);
    let s2 = (a - d).hypot(c + b);
    0.5 * (s1 - s2).abs()
}

fn px_err(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// max |a − b| / max(max |b| over the block, floor/tol), for one point's Jacobian block.
fn jac_rel(ours: &[[f64; 2]], theirs: &[[f64; 2]]) -> f64 {
    let scale = theirs
        .iter()
        .flat_map(|c| c.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(JACOBIAN_ABS_FLOOR_PX / JACOBIAN_REL_TOL);
    ours.iter()
        .zip(theirs)
        .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn fixture_is_from_opencv_4() {
    let g = golden();
    assert!(g.opencv_version.starts_with("4."), "{}", g.opencv_version);
    assert_eq!(g.opencv.len(), 4);
    assert_eq!(g.fisheye.len(), 2);
}

#[test]
fn opencv_projections_and_jacobians() {
    for case in golden().opencv {
        let model = LensModel::from_name(&case.model).unwrap();
        let d = AnyDistortion::try_new(model, &case.dist).unwrap();
        let n = model.n_distortion();
        let mut worst_px = 0.0_f64;
        let mut worst_jk = 0.0_f64;
        let mut worst_jx = 0.0_f64;
        for (label, proj) in [("pure", &case.pure), ("general", &case.general)] {
            for (i, (obj, img)) in proj
                .object_points
                .iter()
                .zip(&proj.image_points)
                .enumerate()
            {
                let pc = camera_point(proj, *obj);
                let x = Point2::new(pc[0] / pc[2], pc[1] / pc[2]);
                let j = d
                    .distort_with_jacobians(&x)
                    .unwrap_or_else(|e| panic!("{} {label} {i}: {e}", case.name));
                let e = px_err(pixel(case.k, j.point), *img);
                assert!(
                    e <= PROJECTION_TOL_PX,
                    "{} {label} {i}: {e:e} px",
                    case.name
                );
                worst_px = worst_px.max(e);
                if let (Some(r0), Some(r1)) =
                    (proj.jacobian.get(2 * i), proj.jacobian.get(2 * i + 1))
                {
                    // distortion columns: 10 .. 10 + n, scaled by fx (row 0) and fy (row 1)
                    let ours: Vec<[f64; 2]> = (0..n)
                        .map(|c| {
                            [
                                case.k[0] * j.d_coefficients[(0, c)],
                                case.k[1] * j.d_coefficients[(1, c)],
                            ]
                        })
                        .collect();
                    let theirs: Vec<[f64; 2]> = (0..n).map(|c| [r0[10 + c], r1[10 + c]]).collect();
                    let e = jac_rel(&ours, &theirs);
                    assert!(
                        e <= JACOBIAN_REL_TOL,
                        "{} {label} {i}: d/dk rel {e:e}",
                        case.name
                    );
                    worst_jk = worst_jk.max(e);
                    if label == "pure" {
                        // rvec = tvec = 0, Z = 1: ∂pixel/∂(tx, ty) = K·∂x_d/∂x (columns 3, 4).
                        let ours = [
                            [case.k[0] * j.d_point[(0, 0)], case.k[1] * j.d_point[(1, 0)]],
                            [case.k[0] * j.d_point[(0, 1)], case.k[1] * j.d_point[(1, 1)]],
                        ];
                        let theirs = [[r0[3], r1[3]], [r0[4], r1[4]]];
                        let e = jac_rel(&ours, &theirs);
                        assert!(
                            e <= JACOBIAN_REL_TOL,
                            "{} pure {i}: d/dx rel {e:e}",
                            case.name
                        );
                        worst_jx = worst_jx.max(e);
                    }
                }
            }
        }
        println!(
            "{:18} projection {:.1e} px, d/dk {:.1e} rel, d/dx {:.1e} rel",
            case.name, worst_px, worst_jk, worst_jx
        );
    }
}

#[test]
fn opencv_undistortion() {
    let o = UndistortOptions::default();
    for case in golden().opencv {
        let model = LensModel::from_name(&case.model).unwrap();
        let d = AnyDistortion::try_new(model, &case.dist).unwrap();
        let region = d.valid_region();
        let f = case.k[0].max(case.k[1]);
        let u = &case.undistort;
        let (mut compared, mut opencv_failed_ours_ok, mut opencv_failed_ours_err) = (0, 0, 0);
        let mut worst = 0.0_f64;
        for ((px, cv), cv_res) in u
            .pixels
            .iter()
            .zip(&u.normalized)
            .zip(&u.opencv_residual_px)
        {
            let xd = Point2::new(
                (px[0] - case.k[2]) / case.k[0],
                (px[1] - case.k[3]) / case.k[1],
            );
            let ours = d.undistort(&xd, &o);
            if *cv_res <= OPENCV_CONVERGED_PX {
                let p = ours
                    .unwrap_or_else(|e| panic!("{} {px:?}: {e}", case.name))
                    .point;
                let e = f * (p.x - cv[0]).hypot(p.y - cv[1]);
                // OpenCV's point may be off by its own residual over the smallest singular
                // value of J (large near the edge of the region, where J is nearly singular).
                let j = d.distort_with_jacobians(&p).unwrap().d_point;
                let allowed = UNDISTORT_TOL_PX + cv_res / sigma_min(j);
                assert!(e <= allowed, "{} {px:?}: {e:e} px from OpenCV", case.name);
                worst = worst.max(e);
                compared += 1;
            } else {
                match ours {
                    Ok(r) => {
                        let back = d.distort(&r.point).unwrap();
                        let res = (back.x - xd.x).hypot(back.y - xd.y);
                        assert!(
                            res <= OBSCURA_RESIDUAL,
                            "{} {px:?}: residual {res:e}",
                            case.name
                        );
                        opencv_failed_ours_ok += 1;
                    }
                    Err(_) => {
                        let rd = xd.x.hypot(xd.y);
                        assert!(
                            rd >= region.inner_distorted_radius,
                            "{} {px:?}: Err inside the guaranteed image (r_d = {rd})",
                            case.name
                        );
                        opencv_failed_ours_err += 1;
                    }
                }
            }
        }
        assert!(
            compared > 100,
            "{}: only {compared} pixels compared",
            case.name
        );
        println!(
            "{:18} {compared} px agree with OpenCV to {worst:.1e} px; OpenCV unconverged at {} \
             (obscura converged at {opencv_failed_ours_ok}, rejected {opencv_failed_ours_err})",
            case.name,
            opencv_failed_ours_ok + opencv_failed_ours_err
        );
    }
}

#[test]
fn fisheye_projections_and_jacobians() {
    for case in golden().fisheye {
        assert_eq!(case.model, "kannala_brandt4");
        let kb = KannalaBrandt4::try_from_slice(&case.dist).unwrap();
        let (mut worst_px, mut worst_jk, mut worst_jr) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (label, proj) in [("pure", &case.pure), ("general", &case.general)] {
            for (i, (obj, img)) in proj
                .object_points
                .iter()
                .zip(&proj.image_points)
                .enumerate()
            {
                let pc = camera_point(proj, *obj);
                let ray = Vector3::new(pc[0], pc[1], pc[2]);
                let jr = kb.project_ray_with_jacobians(&ray).unwrap();
                let e = px_err(pixel(case.k, jr.point), *img);
                assert!(
                    e <= PROJECTION_TOL_PX,
                    "{} {label} {i}: ray {e:e} px",
                    case.name
                );
                // OpenCV's own convention (θ = atan r of the normalised point) agrees for Z > 0.
                let x = Point2::new(pc[0] / pc[2], pc[1] / pc[2]);
                let jp = kb.distort_with_jacobians(&x).unwrap();
                let e2 = px_err(pixel(case.k, jp.point), *img);
                assert!(
                    e2 <= PROJECTION_TOL_PX,
                    "{} {label} {i}: point {e2:e} px",
                    case.name
                );
                worst_px = worst_px.max(e).max(e2);
                if let (Some(r0), Some(r1)) =
                    (proj.jacobian.get(2 * i), proj.jacobian.get(2 * i + 1))
                {
                    // k1..k4 are columns 4..8
                    for jd in [&jr.d_coefficients, &jp.d_coefficients] {
                        let ours: Vec<[f64; 2]> = (0..4)
                            .map(|c| [case.k[0] * jd[(0, c)], case.k[1] * jd[(1, c)]])
                            .collect();
                        let theirs: Vec<[f64; 2]> =
                            (0..4).map(|c| [r0[4 + c], r1[4 + c]]).collect();
                        let e = jac_rel(&ours, &theirs);
                        assert!(
                            e <= JACOBIAN_REL_TOL,
                            "{} {label} {i}: d/dk rel {e:e}",
                            case.name
                        );
                        worst_jk = worst_jk.max(e);
                    }
                    if label == "pure" {
                        // rvec = tvec = 0: ∂pixel/∂t = K·∂x_d/∂ray (columns 11..14)
                        let ours: Vec<[f64; 2]> = (0..3)
                            .map(|c| [case.k[0] * jr.d_ray[(0, c)], case.k[1] * jr.d_ray[(1, c)]])
                            .collect();
                        let theirs: Vec<[f64; 2]> =
                            (0..3).map(|c| [r0[11 + c], r1[11 + c]]).collect();
                        let e = jac_rel(&ours, &theirs);
                        assert!(
                            e <= JACOBIAN_REL_TOL,
                            "{} pure {i}: d/dray rel {e:e}",
                            case.name
                        );
                        worst_jr = worst_jr.max(e);
                    }
                }
            }
        }
        println!(
            "{:18} projection {:.1e} px, d/dk {:.1e} rel, d/dray {:.1e} rel",
            case.name, worst_px, worst_jk, worst_jr
        );
    }
}

#[test]
fn fisheye_undistortion() {
    let o = UndistortOptions::default();
    for case in golden().fisheye {
        let kb = KannalaBrandt4::try_from_slice(&case.dist).unwrap();
        let f = case.k[0].max(case.k[1]);
        let u = &case.undistort;
        let (mut compared, mut ours_ok, mut ours_err) = (0, 0, 0);
        let mut worst = 0.0_f64;
        for ((px, cv), cv_res) in u
            .pixels
            .iter()
            .zip(&u.normalized)
            .zip(&u.opencv_residual_px)
        {
            let xd = Point2::new(
                (px[0] - case.k[2]) / case.k[0],
                (px[1] - case.k[3]) / case.k[1],
            );
            let ours = kb.undistort(&xd, &o);
            if *cv_res <= OPENCV_CONVERGED_PX {
                let p = ours
                    .unwrap_or_else(|e| panic!("{} {px:?}: {e}", case.name))
                    .point;
                // Compare as angles off the axis scaled by f (the normalised coordinates grow
                // like tan θ, which would weigh the rim by 1/cos²θ).
                let e = f * ((p.x - cv[0]).hypot(p.y - cv[1])) / (1.0 + p.x * p.x + p.y * p.y);
                assert!(
                    e <= UNDISTORT_TOL_PX,
                    "{} {px:?}: {e:e} px from OpenCV",
                    case.name
                );
                worst = worst.max(e);
                compared += 1;
            } else {
                match ours {
                    Ok(r) => {
                        let back = kb.distort(&r.point).unwrap();
                        let res = (back.x - xd.x).hypot(back.y - xd.y);
                        assert!(
                            res <= OBSCURA_RESIDUAL,
                            "{} {px:?}: residual {res:e}",
                            case.name
                        );
                        ours_ok += 1;
                    }
                    Err(_) => {
                        // Only beyond 90° (no normalised point) or beyond θ_d,max.
                        let rd = xd.x.hypot(xd.y);
                        let th = kb.undistort_angle(rd, &o);
                        assert!(
                            th.map_or(true, |t| t >= std::f64::consts::FRAC_PI_2),
                            "{} {px:?}: Err for a ray below 90°",
                            case.name
                        );
                        ours_err += 1;
                    }
                }
            }
        }
        assert!(
            compared > 50,
            "{}: only {compared} pixels compared",
            case.name
        );
        println!(
            "{:18} {compared} px agree with OpenCV to {worst:.1e} px; OpenCV unconverged at {} \
             (obscura converged at {ours_ok}, rejected {ours_err} at θ ≥ 90°)",
            case.name,
            ours_ok + ours_err
        );
    }
}
