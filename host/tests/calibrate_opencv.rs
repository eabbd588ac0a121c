//! Agreement with OpenCV's calibrateCamera on the same corners (the 13 OpenCV sample photos,
//! corners from `obscura detect`, fixtures written by calib-data/calibrate/opencv_calibrate.py
//! with cv2 4.6): same model, same flags, corners rounded to f32 as OpenCV stores them.

mod calibrate_common;

use calibrate_common::{floats, json, observations_f32, rel};
use obscura::calibrate::lens::parse_model;
use obscura::calibrate::{Calibration, CalibrationOptions, Fix, calibrate};
use obscura_core::Pinhole;
use obscura_core::camera::distortion::{AnyDistortion, UndistortOptions};
use obscura_core::linalg::Point2;
use serde_json::Value;

/// The parameters OpenCV returned: (fx, fy, cx, cy, distortion).
fn opencv_params(f: &Value) -> [f64; 4] {
    let k = f["camera_matrix"].as_array().unwrap();
    let at = |r: usize, c: usize| k[r][c].as_f64().unwrap();
    [at(0, 0), at(1, 1), at(0, 2), at(1, 2)]
}

/// Largest pixel distance between the two cameras over a 33×25 grid of the image: each grid
/// pixel is unprojected with OpenCV's camera and projected with ours.
fn max_projection_difference(cal: &Calibration, f: &Value) -> f64 {
    let [fx, fy, cx, cy] = opencv_params(f);
    let theirs = (
        Pinhole::try_new(fx, fy, cx, cy, 0.0).unwrap(),
        AnyDistortion::try_new(cal.model, &floats(&f["distortion"])).unwrap(),
    );
    let ours = (
        Pinhole::try_new(cal.fx(), cal.fy(), cal.cx(), cal.cy(), cal.skew()).unwrap(),
        AnyDistortion::try_new(cal.model, cal.distortion()).unwrap(),
    );
    let [w, h] = cal.image_size.map(|v| v as f64);
    let mut worst = 0.0_f64;
    for i in 0..25 {
        for j in 0..33 {
            let u = Point2::new(-0.5 + w * j as f64 / 32.0, -0.5 + h * i as f64 / 24.0);
            let xd = theirs.0.normalized_from_pixel(&u).unwrap();
            let Ok(x) = theirs.1.undistort(&xd, &UndistortOptions::default()) else {
                continue;
            };
            let back = ours
                .0
                .pixel_from_normalized(&ours.1.distort(&x.point).unwrap())
                .unwrap();
            worst = worst.max((back - u).norm());
        }
    }
    worst
}

fn run(fixture: &str, fixes: &[Fix]) -> (Calibration, Value) {
    let f = json(fixture);
    let obs = observations_f32(f["corners"].as_str().unwrap());
    let model = parse_model(f["model"].as_str().unwrap()).unwrap();
    let mut options = CalibrationOptions::plain_least_squares(model);
    options.fixes.fixes = fixes.to_vec();
    let cal = calibrate(&obs, &options).unwrap();
    (cal, f)
}

/// Asserts agreement of intrinsics, distortion, poses and RMS to `tol` relative; prints them.
///
/// fx, fy, cx, cy are compared relative to their values. A distortion coefficient is compared
/// relative to the larger of its value and its standard deviation: a coefficient within a
/// fraction of σ of zero (p2 = −2.0e-5 ± 1.9e-4 with a fixed aspect ratio) is located by both
/// solvers only to ≈ 1e-7 σ — the floating-point floor of the gradient in that weak direction
/// (each solution's own Gauss–Newton step predicts a distance of 2e-7 σ for ours and 7e-7 σ
/// for OpenCV's) — which is 1e-6 of a value 10× smaller than σ.
fn check(name: &str, cal: &Calibration, f: &Value, tol: f64) -> f64 {
    let theirs = opencv_params(f);
    let ours = [cal.fx(), cal.fy(), cal.cx(), cal.cy()];
    let mut worst = 0.0_f64;
    for (k, (a, b)) in ["fx", "fy", "cx", "cy"].iter().zip(ours.iter().zip(theirs)) {
        let r = rel(*a, b);
        eprintln!("{name}: {k:>4} obscura {a:.12} opencv {b:.12} rel {r:.2e}");
        worst = worst.max(r);
    }
    let dist = floats(&f["distortion"]);
    for (((k, a), b), sd) in cal.names[5..]
        .iter()
        .zip(cal.distortion())
        .zip(&dist)
        .zip(cal.distortion_stddev())
    {
        let r = rel(*a, *b);
        let scale = b.abs().max(*sd);
        let r_scaled = if scale > 0.0 {
            (a - b).abs() / scale
        } else {
            (a - b).abs()
        };
        eprintln!(
            "{name}: {k:>4} obscura {a:.12e} opencv {b:.12e} rel {r:.2e} (rel to max(|v|, σ) \
             {r_scaled:.2e})"
        );
        worst = worst.max(r_scaled);
    }
    let rms = f["rms_px"].as_f64().unwrap();
    eprintln!("{name}: RMS obscura {:.12} opencv {rms:.12}", cal.rms_px);
    assert!(
        rel(cal.rms_px, rms) < 1e-9,
        "{name}: RMS {} vs {rms}",
        cal.rms_px
    );
    let (mut pose_worst, rv, tv) = (0.0_f64, &f["rvecs"], &f["tvecs"]);
    for (k, v) in cal.views.iter().enumerate() {
        let (r, t) = (floats(&rv[k]), floats(&tv[k]));
        let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        let tn = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        for i in 0..3 {
            pose_worst = pose_worst
                .max((v.rvec[i] - r[i]).abs() / rn)
                .max((v.tvec[i] - t[i]).abs() / tn);
        }
    }
    let px = max_projection_difference(cal, f);
    eprintln!(
        "{name}: worst relative difference {worst:.2e} (limit {tol:.0e}); poses {pose_worst:.2e}; \
         max projection difference over the image {px:.2e} px"
    );
    assert!(worst <= tol, "{name}: {worst:.2e} > {tol:.0e}");
    assert!(pose_worst <= tol, "{name}: poses {pose_worst:.2e}");
    px
}

#[test]
fn opencv5_default_flags() {
    let (cal, f) = run("opencv_right_opencv5.json", &[]);
    let px = check("opencv5", &cal, &f, 1e-6);
    assert!(px < 1e-5);
    // Standard deviations: 4.6 divides by N − p instead of 2N − p (REFERENCES).
    let std = floats(&f["std_intrinsics"]);
    let n = cal.n_corners as f64;
    let p = cal.n_parameters as f64;
    let ratio = ((2.0 * n - p) / (n - p)).sqrt();
    let opencv_order = ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"];
    for (k, name) in opencv_order.iter().enumerate() {
        let ours = cal.stddev_of(name).unwrap();
        let r = rel(ours * ratio, std[k]);
        eprintln!(
            "stddev {name}: obscura {ours:.6e} × {ratio:.6} vs opencv 4.6 {:.6e}: rel {r:.1e}",
            std[k]
        );
        assert!(r < 1e-4, "stddev {name}");
    }
}

#[test]
fn opencv5_fix_principal_point() {
    let (cal, f) = run("opencv_right_opencv5_fix_pp.json", &[Fix::PrincipalPoint]);
    check("opencv5 fix pp", &cal, &f, 1e-6);
    assert_eq!((cal.cx(), cal.cy()), (319.5, 239.5));
}

#[test]
fn opencv5_fix_aspect() {
    let (cal, f) = run("opencv_right_opencv5_fix_aspect.json", &[Fix::Aspect]);
    check("opencv5 fix aspect", &cal, &f, 1e-6);
    assert_eq!(cal.fx(), cal.fy());
}

#[test]
fn opencv5_zero_tangential_fix_k3() {
    let (cal, f) = run(
        "opencv_right_opencv5_fix_tangential_k3.json",
        &[Fix::ZeroTangential, Fix::K(3)],
    );
    check("opencv5 zero tangential, fix k3", &cal, &f, 1e-6);
    assert_eq!(&cal.distortion()[2..], &[0.0, 0.0, 0.0]);
}

#[test]
fn opencv4() {
    let (cal, f) = run("opencv_right_opencv4.json", &[]);
    check("opencv4", &cal, &f, 1e-6);
}

#[test]
fn opencv8_agrees_in_pixels() {
    // The rational model is not identifiable on these photos (REFERENCES): compare the cost
    // and the projections, not the coefficients.
    let (cal, f) = run("opencv_right_opencv8.json", &[]);
    let rms = f["rms_px"].as_f64().unwrap();
    let px = max_projection_difference(&cal, &f);
    eprintln!(
        "opencv8: RMS obscura {:.12} opencv {rms:.12}; coefficients {:?} vs {:?}; max projection \
         difference {px:.2e} px",
        cal.rms_px,
        cal.distortion(),
        floats(&f["distortion"])
    );
    assert!(
        cal.rms_px <= rms * (1.0 + 1e-9),
        "obscura's optimum is not worse"
    );
}

#[test]
fn opencv_corners_same_answer_and_explained_differences() {
    // Our solver on OpenCV's own corners (findChessboardCorners + cornerSubPix) agrees with
    // OpenCV on them ...
    let (cal_b, f) = run("opencv_right_opencv5_cvcorners.json", &[]);
    check("opencv5 on OpenCV's corners", &cal_b, &f, 1e-6);
    // ... and the change from our corners is what the corner differences explain: one
    // Gauss–Newton step from the solution on our corners, with OpenCV's corners as the data,
    // predicts the solution on OpenCV's corners to second order.
    use obscura::calibrate::params::{Fixes, Layout};
    use obscura::calibrate::pose::Pose;
    use obscura::calibrate::problem::{Problem, State};
    use obscura::calibrate::schur::{Scaling, solve_damped};
    use obscura_core::OpenCv5;
    use obscura_core::linalg::Vector3;
    let (cal_a, _) = run("opencv_right_opencv5.json", &[]);
    let obs_b = observations_f32(f["corners"].as_str().unwrap());
    let layout = Layout::new(cal_a.model, &Fixes::default()).unwrap();
    let state_a = State {
        intrinsics: cal_a.intrinsics.clone(),
        poses: cal_a
            .views
            .iter()
            .map(|v| Pose::from_rvec_tvec(&Vector3::from(v.rvec), &Vector3::from(v.tvec)))
            .collect(),
    };
    let problem = Problem::<OpenCv5<f64>, 5>::new(&obs_b, layout);
    let normal = problem.linearize(&state_a).unwrap();
    let step = solve_damped(&normal, &Scaling::new(&normal), 1e-15).unwrap();
    let predicted = problem.apply(&state_a, &step);
    let mut worst: f64 = 0.0;
    for (i, name) in cal_a.names.iter().enumerate() {
        let (a, b, p) = (
            cal_a.intrinsics[i],
            cal_b.intrinsics[i],
            predicted.intrinsics[i],
        );
        let sd = cal_a.stddev[i];
        if sd == 0.0 {
            continue;
        }
        let change = (b - a) / sd;
        let unexplained = (b - p) / sd;
        eprintln!(
            "{name:>4}: ours {a:.9} → OpenCV corners {b:.9}: change {change:+.4} σ, \
             predicted from the corner differences {:+.4} σ, unexplained {unexplained:+.2e} σ",
            (p - a) / sd
        );
        worst = worst.max(unexplained.abs());
    }
    // Second-order terms leave ≈ 0.016 σ; the changes themselves are up to 1.6 σ.
    assert!(
        worst < 0.05,
        "changes not explained by the corner differences: {worst:.3} σ"
    );
}

#[test]
fn kb4_matches_cv_fisheye() {
    let (cal, f) = run("opencv_right_kb4.json", &[]);
    check("kb4 (cv::fisheye)", &cal, &f, 1e-6);
}
