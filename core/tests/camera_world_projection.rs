//! The full pipeline world → pose → camera → distorted → pixel against OpenCV's own
//! `cv2.projectPoints` (pixels and every Jacobian column it returns), and the pose Jacobians
//! against central differences at rotation angles from 0 to just below π.

use obscura_core::linalg::{Point3, Vector3};
use obscura_core::{Camera, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole};
use serde_json::Value;

fn golden() -> Value {
    let text = include_str!("../../calib-data/opencv/distortion_golden.json");
    serde_json::from_str(text).expect("golden JSON parses")
}

/// The fixture stores floats as strings (exact round trip) or numbers.
fn f(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().expect("float string"),
        Value::Number(n) => n.as_f64().expect("float"),
        _ => panic!("not a number: {v}"),
    }
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

macro_rules! check_model {
    ($case:expr, $n:literal, $ty:ident) => {{
        let case = $case;
        let k: Vec<f64> = case["K"].as_array().unwrap().iter().map(f).collect();
        let d: Vec<f64> = case["dist"].as_array().unwrap().iter().map(f).collect();
        let cam = Camera::new(
            Pinhole::try_new(k[0], k[1], k[2], k[3], 0.0).unwrap(),
            $ty::try_new(<[f64; $n]>::try_from(d.as_slice()).unwrap()).unwrap(),
        );
        let g = &case["general"];
        let (rvec, tvec) = (vec3(&g["rvec"]), vec3(&g["tvec"]));
        let objects = g["object_points"].as_array().unwrap();
        let images = g["image_points"].as_array().unwrap();
        let jac = g["jacobian"].as_array().unwrap();
        let (mut worst_px, mut worst_j) = (0.0_f64, 0.0_f64);
        for (i, (o, im)) in objects.iter().zip(images).enumerate() {
            let p = Point3::from(vec3(o));
            let j = cam.project_world_with_jacobians::<$n>(&rvec, &tvec, &p).unwrap();
            worst_px = worst_px.max((j.pixel.x - f(&im[0])).abs()).max((j.pixel.y - f(&im[1])).abs());
            if 2 * i + 1 >= jac.len() {
                continue;
            }
            // OpenCV's columns: rvec(3) tvec(3) fx fy cx cy k…
            for row in 0..2 {
                let want: Vec<f64> = jac[2 * i + row].as_array().unwrap().iter().map(f).collect();
                let mut got = Vec::new();
                got.extend((0..3).map(|c| j.d_rvec[(row, c)]));
                got.extend((0..3).map(|c| j.d_tvec[(row, c)]));
                got.extend((0..4).map(|c| j.d_pinhole[(row, c)]));
                got.extend((0..$n).map(|c| j.d_distortion[(row, c)]));
                let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for (a, b) in got.iter().zip(&want) {
                    worst_j = worst_j.max((a - b).abs() / scale);
                }
            }
        }
        println!("{}: max pixel difference {worst_px:.2e} px, max Jacobian difference {worst_j:.2e} (relative to the row's largest entry)", case["name"]);
        assert!(worst_px <= 1e-9, "{worst_px}");
        assert!(worst_j <= 1e-6, "{worst_j}");
    }};
}

#[test]
fn world_projection_matches_opencv_project_points() {
    let g = golden();
    let mut seen = 0;
    for case in g["opencv"].as_array().unwrap() {
        match case["model"].as_str().unwrap() {
            "opencv4" => check_model!(case, 4, OpenCv4),
            "opencv5" => check_model!(case, 5, OpenCv5),
            "opencv8" => check_model!(case, 8, OpenCv8),
            "opencv12" => check_model!(case, 12, OpenCv12),
            other => panic!("unexpected model {other}"),
        }
        seen += 1;
    }
    assert_eq!(seen, 4, "one general case per OpenCV model");
}

#[test]
fn pose_jacobians_match_central_differences_from_zero_to_near_pi() {
    let cam = Camera::new(
        Pinhole::try_new(810.0, 790.0, 641.5, 479.25, 1.5).unwrap(),
        OpenCv5::try_new([-0.28, 0.07, 5e-4, -3e-4, -0.01]).unwrap(),
    );
    let axis = Vector3::new(0.3, -0.5, 0.81).normalize();
    let p = Point3::new(0.05, -0.03, 0.02);
    for theta in [0.0, 1e-9, 1e-4, 0.5, 3.0, std::f64::consts::PI - 1e-6] {
        // Rotations about `axis` by θ, seen from 1.5 m; near π the camera looks at the back of
        // the rotated set, which is fine for a point cloud near the axis.
        let r = axis * theta;
        let t = Vector3::new(0.01, 0.02, 1.5);
        let j = cam.project_world_with_jacobians::<5>(&r, &t, &p).unwrap();
        let h = 1e-6;
        for k in 0..3 {
            let (mut ra, mut rb) = (r, r);
            ra[k] += h;
            rb[k] -= h;
            let a = cam
                .project_world_with_jacobians::<5>(&ra, &t, &p)
                .unwrap()
                .pixel;
            let b = cam
                .project_world_with_jacobians::<5>(&rb, &t, &p)
                .unwrap()
                .pixel;
            let fd = (a - b) / (2.0 * h);
            let scale = j.d_rvec.abs().max().max(1e-9);
            let err = (j.d_rvec[(0, k)] - fd.x)
                .abs()
                .max((j.d_rvec[(1, k)] - fd.y).abs())
                / scale;
            assert!(err < 1e-6, "θ = {theta}: column {k} relative error {err:e}");
            // The local (right-perturbation) Jacobian: R·exp(δ) with δ along axis k.
            let mut d = Vector3::zeros();
            d[k] = h;
            let rot = obscura_core::Rotation3::exp(&r);
            let plus = obscura_core::Rigid3::new(rot.compose(&obscura_core::Rotation3::exp(&d)), t);
            let minus =
                obscura_core::Rigid3::new(rot.compose(&obscura_core::Rotation3::exp(&-d)), t);
            let fd = (cam.project_world(&plus, &p).unwrap()
                - cam.project_world(&minus, &p).unwrap())
                / (2.0 * h);
            let scale = j.d_local_rotation.abs().max().max(1e-9);
            let err = (j.d_local_rotation[(0, k)] - fd.x)
                .abs()
                .max((j.d_local_rotation[(1, k)] - fd.y).abs())
                / scale;
            assert!(
                err < 1e-6,
                "θ = {theta}: local column {k} relative error {err:e}"
            );
        }
        // World-point columns.
        for k in 0..3 {
            let (mut pa, mut pb) = (p, p);
            pa[k] += h;
            pb[k] -= h;
            let a = cam
                .project_world_with_jacobians::<5>(&r, &t, &pa)
                .unwrap()
                .pixel;
            let b = cam
                .project_world_with_jacobians::<5>(&r, &t, &pb)
                .unwrap()
                .pixel;
            let fd = (a - b) / (2.0 * h);
            let scale = j.d_world_point.abs().max();
            let err = (j.d_world_point[(0, k)] - fd.x)
                .abs()
                .max((j.d_world_point[(1, k)] - fd.y).abs())
                / scale;
            assert!(
                err < 1e-6,
                "θ = {theta}: point column {k} relative error {err:e}"
            );
        }
    }
}

#[test]
fn fisheye_world_projection_matches_opencv_fisheye_project_points() {
    let g = golden();
    let mut seen = 0;
    for case in g["fisheye"].as_array().unwrap() {
        let k: Vec<f64> = case["K"].as_array().unwrap().iter().map(f).collect();
        let d: Vec<f64> = case["dist"].as_array().unwrap().iter().map(f).collect();
        let cam = Camera::new(
            Pinhole::try_new(k[0], k[1], k[2], k[3], 0.0).unwrap(),
            obscura_core::KannalaBrandt4::try_new([d[0], d[1], d[2], d[3]]).unwrap(),
        );
        let gen_case = &case["general"];
        let (rvec, tvec) = (vec3(&gen_case["rvec"]), vec3(&gen_case["tvec"]));
        let jac = gen_case["jacobian"].as_array().unwrap();
        let (mut worst_px, mut worst_j) = (0.0_f64, 0.0_f64);
        for (i, (o, im)) in gen_case["object_points"]
            .as_array()
            .unwrap()
            .iter()
            .zip(gen_case["image_points"].as_array().unwrap())
            .enumerate()
        {
            let j = cam
                .project_world_with_jacobians::<4>(&rvec, &tvec, &Point3::from(vec3(o)))
                .unwrap();
            worst_px = worst_px
                .max((j.pixel.x - f(&im[0])).abs())
                .max((j.pixel.y - f(&im[1])).abs());
            if 2 * i + 1 >= jac.len() {
                continue;
            }
            // cv::fisheye columns: fx fy cx cy k1 k2 k3 k4 rvec(3) tvec(3) alpha.
            for row in 0..2 {
                let want: Vec<f64> = jac[2 * i + row].as_array().unwrap().iter().map(f).collect();
                let mut got = Vec::new();
                got.extend((0..4).map(|c| j.d_pinhole[(row, c)]));
                got.extend((0..4).map(|c| j.d_distortion[(row, c)]));
                got.extend((0..3).map(|c| j.d_rvec[(row, c)]));
                got.extend((0..3).map(|c| j.d_tvec[(row, c)]));
                let scale = want.iter().take(14).fold(0.0_f64, |m, v| m.max(v.abs()));
                for (a, b) in got.iter().zip(want.iter().take(14)) {
                    worst_j = worst_j.max((a - b).abs() / scale);
                }
            }
        }
        println!(
            "{}: max pixel difference {worst_px:.2e} px, max Jacobian difference {worst_j:.2e}",
            case["name"]
        );
        assert!(worst_px <= 1e-9, "{worst_px}");
        assert!(worst_j <= 1e-6, "{worst_j}");
        seen += 1;
    }
    assert_eq!(seen, 2);
}
