//! The pose of a set of points seen by a fixed camera, fitted to their pixels: the report's
//! held-back views (whole pose) and the rotation alignment of [`super::Alignment`]
//! (rotation only).

use nalgebra::{DMatrix, DVector, Vector3};
use obscura_core::linalg::Point3;

use crate::calibrate::pose::Pose;
use crate::scene::SceneCamera;

/// Gauss–Newton iterations of the pose fit (converges in 3–5 from a homography start, or from
/// the identity for the alignment's rotation of a fraction of a degree).
const POSE_ITERATIONS: usize = 20;
/// Central-difference step of the pose Jacobian (rad, and m × the pose's distance scale).
const POSE_STEP: f64 = 1e-7;

/// Damped Gauss–Newton on a pose with numeric (central-difference) derivatives: the first
/// `dof` of (rotation δ, translation δ) are free (3: rotation only; 6: the whole pose).
/// Returns `None` if the start cannot be evaluated.
#[must_use]
pub fn fit_pose(
    residuals: &dyn Fn(&Pose) -> Option<DVector<f64>>,
    start: Pose,
    dof: usize,
) -> Option<Pose> {
    let mut pose = start;
    let mut r = residuals(&pose)?;
    let mut lambda = 1e-6;
    let split = |d: &[f64]| {
        (
            Vector3::new(d[0], d[1], d[2]),
            Vector3::new(d[3], d[4], d[5]),
        )
    };
    for _ in 0..POSE_ITERATIONS {
        let scale = pose.translation.norm().max(1e-3);
        let mut jac = DMatrix::zeros(r.len(), dof);
        for k in 0..dof {
            let h = if k < 3 { POSE_STEP } else { POSE_STEP * scale };
            let mut d = [0.0; 6];
            d[k] = h;
            let (a, b) = split(&d);
            let rp = residuals(&pose.updated(&a, &b))?;
            let rm = residuals(&pose.updated(&-a, &-b))?;
            jac.set_column(k, &((rp - rm) / (2.0 * h)));
        }
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for k in 0..dof {
                a[(k, k)] *= 1.0 + lambda;
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 10.0;
                continue;
            };
            let mut d = [0.0; 6];
            d[..dof].copy_from_slice(step.as_slice());
            let (da, db) = split(&d);
            let trial = pose.updated(&da, &db);
            if let Some(rt) = residuals(&trial)
                && rt.norm_squared() <= r.norm_squared()
            {
                let small = r.norm_squared() - rt.norm_squared() <= 1e-14 * r.norm_squared();
                pose = trial;
                r = rt;
                lambda = (lambda * 0.1).max(1e-12);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Some(pose)
}

/// Reprojection residuals (px) of board points under `pose` and `cam`; `None` if any fails.
#[must_use]
pub fn pose_residuals(
    cam: &SceneCamera,
    pose: &Pose,
    points: &[Point3<f64>],
    pixels: &[[f64; 2]],
) -> Option<DVector<f64>> {
    let mut r = DVector::zeros(2 * points.len());
    for (i, (p, q)) in points.iter().zip(pixels).enumerate() {
        let x = cam.project(&pose.transform(p)).ok()?;
        r[2 * i] = x.x - q[0];
        r[2 * i + 1] = x.y - q[1];
    }
    r.iter().all(|v| v.is_finite()).then_some(r)
}
