//! Rotations against OpenCV's own `cv2.Rodrigues` (fixture: calib-data/opencv/make_rodrigues.py):
//! exp (vector → matrix) everywhere; its 3×9 Jacobian and log (matrix → vector) where OpenCV is
//! itself accurate. OpenCV's log takes acos((tr − 1)/2), whose relative error grows as ε/θ²
//! (≈ 1e-8 at θ = 1e-4; exactly 0 returned below 1e-5; the axis may flip within 1e-5 of π —
//! hard-cases ROT-2/3), and its Jacobian formula has the same (1 − cos θ)/θ² cancellation. The
//! comparison with OpenCV is therefore restricted to θ ∈ [1e-2, π − 1e-2], where those errors
//! are below 2e-12; everywhere, Obscura's log is checked against the exact rotation vector the
//! matrix was made from (its Jacobian is checked against 50-digit references in
//! rotation3_props.rs and the ROT checks).

use obscura_core::Rotation3;
use obscura_core::linalg::Vector3;
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_str().expect("float string").parse().expect("float")
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

#[test]
fn exp_and_log_agree_with_cv2_rodrigues() {
    let doc: Value = serde_json::from_str(include_str!(
        "../../calib-data/opencv/rodrigues_golden.json"
    ))
    .expect("JSON");
    let cases = doc["cases"].as_array().expect("cases");
    assert!(cases.len() >= 200);
    let (mut exp_err, mut jac_err, mut log_err, mut log_err_where_opencv_fails) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut opencv_inaccurate = 0;
    for case in cases {
        let r = vec3(&case["rvec"]);
        let theta = f(&case["angle"]);
        let rot = Rotation3::exp(&r);
        let m = rot.matrix();
        let want: Vec<f64> = case["matrix"].as_array().unwrap().iter().map(f).collect();
        for i in 0..3 {
            for j in 0..3 {
                exp_err = exp_err.max((m[(i, j)] - want[3 * i + j]).abs());
            }
        }
        let accurate_in_opencv = theta > 1e-2 && theta < std::f64::consts::PI - 1e-2;
        // OpenCV's 3×9 Jacobian: row k = ∂(R row-major)/∂r_k. Ours: column k of ∂(R e_j)/∂r
        // gives ∂R_ij/∂r_k for i = 0..3.
        let jac = case["jacobian"].as_array().unwrap();
        for j in (0..3).filter(|_| accurate_in_opencv) {
            let mut e = Vector3::zeros();
            e[j] = 1.0;
            let d = Rotation3::exp_jacobian(&r, &e);
            for k in 0..3 {
                for i in 0..3 {
                    jac_err = jac_err.max((d[(i, k)] - f(&jac[k][3 * i + j])).abs());
                }
            }
        }
        let ours = rot.log();
        let theirs = vec3(&case["rvec_from_matrix"]);
        if accurate_in_opencv {
            log_err = log_err.max((ours - theirs).norm() / theta);
        } else {
            opencv_inaccurate += 1;
        }
        // Obscura against the exact vector the matrix came from, everywhere.
        let rel = if theta > 0.0 {
            (ours - r).norm() / theta
        } else {
            ours.norm()
        };
        log_err_where_opencv_fails = log_err_where_opencv_fails.max(rel);
    }
    println!(
        "exp: max |R − R_cv| = {exp_err:.2e}; Jacobian: max diff {jac_err:.2e}; log vs cv2 (where accurate): max rel {log_err:.2e}; \
         log vs the true vector (all cases; {opencv_inaccurate} where cv2 is inaccurate): max rel {log_err_where_opencv_fails:.2e}"
    );
    assert!(exp_err <= 4.0 * f64::EPSILON, "{exp_err:e}");
    assert!(jac_err <= 1e-12, "{jac_err:e}");
    assert!(log_err <= 1e-11, "{log_err:e}");
    assert!(opencv_inaccurate >= 10);
    assert!(
        log_err_where_opencv_fails <= 1e-13,
        "{log_err_where_opencv_fails:e}"
    );
}
