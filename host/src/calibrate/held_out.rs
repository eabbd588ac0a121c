//! The reprojection error of a view the camera was not fitted to: the camera stays fixed and
//! only the view's board pose (6 degrees of freedom) is fitted, so what remains is what the
//! camera gets wrong about this view.
//!
//! 1. **Initial pose.** Each corner's pixel is unprojected through the fixed camera to a ray
//!    d and turned into a virtual camera looking along the view's mean ray m (Q·m = ẑ, so a
//!    board seen 85° off the axis is near the virtual axis); rays d′ = Q·d with
//!    d′_z/‖d′‖ ≥ [`MIN_RAY_COS`] give normalised points (d′ₓ/d′_z, d′_y/d′_z). For a planar
//!    board, board (X, Y) ↦ normalised point is the homography H ∝ [r₁ r₂ t] (virtual
//!    camera_from_board, K = I), fitted by the core's normalised DLT. With λ = ±1/√(‖h₁‖‖h₂‖) (sign: t_z > 0, board in front) r₁ = λh₁, r₂ = λh₂,
//!    t = λh₃, and R is the rotation nearest to [r₁ r₂ r₁×r₂]; the pose in the camera is
//!    (Q⁻¹R, Q⁻¹t). This uses the ray model of any lens, so it also starts fisheye views (no
//!    pinhole assumption).
//! 2. **Refinement.** Levenberg–Marquardt on F(δ, Δt) = Σ w‖π(K, D, R·exp(δ)·P + t + Δt) − u‖²
//!    with the problem's analytic pose Jacobians (the V and g blocks of
//!    [`Problem::linearize`]): (V + λ·diag V)·x = −g, a step is accepted when it lowers F
//!    (λ ÷ [`LAMBDA_DOWN`]), rejected otherwise (λ × [`LAMBDA_UP`]); it stops when the
//!    relative decrease falls below [`POSE_COST_TOLERANCE`].
//!
//! The held-out RMS is √(F/N) over the N corners of positive weight (OpenCV's convention, as
//! [`super::Calibration::rms_px`]). The 6 pose parameters absorb part of the noise: for pure
//! noise of σ px per coordinate E[F/N] = σ²·(2N − 6)/N, ≈ 2σ²·0.94 for a 48-corner board; the
//! rest of the excess over the training RMS is the camera's error on this view.

use nalgebra::{DVector, Vector6};
use obscura_core::camera::distortion::{
    KannalaBrandt4, LensModel, OpenCv4, OpenCv5, OpenCv8, OpenCv12, UndistortOptions,
};
use obscura_core::fit::homography2;
use obscura_core::linalg::{Matrix3, Point2, Vector3};
use obscura_core::transform2::Transform2;
use obscura_core::{Rotation3, UnitQuaternion};

use super::lens::CalibrationLens;
use super::observations::{Observations, View};
use super::params::{Fixes, Layout};
use super::pose::Pose;
use super::problem::{Problem, State, Step};

/// Smallest cos θ of a corner's ray (θ off the virtual camera's axis) used for the initial
/// pose: cos 80°. Rays closer to 90° make the normalised point dₓ/d_z ill-conditioned (and
/// beyond 90° it does not exist); the refinement then uses every corner.
pub const MIN_RAY_COS: f64 = 0.173_648_177_666_930_4;
/// Fewest corners a homography needs.
pub const MIN_POSE_CORNERS: usize = 4;
/// Iteration cap of the pose refinement (it converges in ≈ 5–10 from the homography start).
pub const POSE_MAX_ITERATIONS: usize = 100;
/// Stop when an accepted step lowers F by less than this fraction of F: far below the
/// statistical resolution of a 6-parameter fit (its cost is determined to ≈ √(2/(2N − 6))).
pub const POSE_COST_TOLERANCE: f64 = 1e-12;
/// Initial Marquardt damping, relative to diag V.
pub const LAMBDA_INITIAL: f64 = 1e-3;
/// Damping divisor after an accepted step.
pub const LAMBDA_DOWN: f64 = 10.0;
/// Damping factor after a rejected step.
pub const LAMBDA_UP: f64 = 10.0;
/// Damping at which the refinement gives up improving (the step is then ≈ 1e-12 of the
/// gradient step: no decrease is representable).
pub const LAMBDA_MAX: f64 = 1e12;
/// Cost (px², relative to the pixel magnitudes) at which the view is fitted exactly: 1e-24
/// of Σ‖u‖² is rounding of the projection.
const EXACT_FIT: f64 = 1e-24;

/// One held-out view's error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldOutView {
    /// Σ w‖e‖² after the pose fit (px²).
    pub cost_px2: f64,
    /// Corners of positive weight.
    pub n_corners: usize,
    /// √(cost/N) (px).
    pub rms_px: f64,
    /// The fitted pose camera_from_board.
    pub pose: Pose,
}

/// Why a held-out view could not be evaluated.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HeldOutError {
    /// The camera's parameters do not make a camera.
    #[error("the fitted camera is invalid: {0}")]
    Camera(String),
    /// Too few corners have rays usable for the initial pose.
    #[error(
        "only {found} corners have rays within 80° of the view's mean ray (need \
         {MIN_POSE_CORNERS})"
    )]
    TooFewRays {
        /// Usable corners.
        found: usize,
    },
    /// No corner can be unprojected through the camera.
    #[error("no corner can be unprojected through the fitted camera: {0}")]
    Unproject(String),
    /// No pose from the homography.
    #[error("no initial pose: {0}")]
    InitialPose(String),
    /// A corner cannot be projected at the initial pose.
    #[error("corner {corner} cannot be projected at the initial pose: {reason}")]
    Projection {
        /// Board index of the corner.
        corner: usize,
        /// The core's reason.
        reason: String,
    },
    /// The model is not one the calibrator fits.
    #[error("no held-out evaluation for {0}")]
    Model(LensModel),
}

/// The error of `view` under the camera `intrinsics` of `model` (module docs).
///
/// # Errors
/// [`HeldOutError`]: an invalid camera, a view whose rays allow no initial pose, a corner that
/// cannot be projected at the initial pose.
///
/// ```
/// use obscura::calibrate::held_out::held_out_view;
/// use obscura::calibrate::synthetic::{Scene, SceneOptions};
/// use obscura_core::camera::distortion::LensModel;
/// let s = Scene::generate(&SceneOptions { views: 4, noise_px: 0.0, ..SceneOptions::default() }).unwrap();
/// let obs = &s.observations;
/// let e = held_out_view(LensModel::OpenCv5, &s.intrinsics, obs, &obs.views[2]).unwrap();
/// assert!(e.rms_px < 1e-8);
/// assert!((e.pose.translation - s.poses[2].translation).amax() < 1e-9);
/// ```
pub fn held_out_view(
    model: LensModel,
    intrinsics: &[f64],
    obs: &Observations,
    view: &View,
) -> Result<HeldOutView, HeldOutError> {
    match model {
        LensModel::OpenCv4 => fit::<OpenCv4<f64>, 4>(model, intrinsics, obs, view),
        LensModel::OpenCv5 => fit::<OpenCv5<f64>, 5>(model, intrinsics, obs, view),
        LensModel::OpenCv8 => fit::<OpenCv8<f64>, 8>(model, intrinsics, obs, view),
        LensModel::OpenCv12 => fit::<OpenCv12<f64>, 12>(model, intrinsics, obs, view),
        LensModel::KannalaBrandt4 => fit::<KannalaBrandt4<f64>, 4>(model, intrinsics, obs, view),
        other => Err(HeldOutError::Model(other)),
    }
}

fn fit<L: CalibrationLens<N>, const N: usize>(
    model: LensModel,
    intrinsics: &[f64],
    obs: &Observations,
    view: &View,
) -> Result<HeldOutView, HeldOutError> {
    let mut one = obs.clone();
    one.views = vec![view.clone()];
    let layout =
        Layout::new(model, &Fixes::default()).map_err(|e| HeldOutError::Camera(e.to_string()))?;
    let n_free = layout.n_free();
    let problem = Problem::<L, N>::new(&one, layout);
    let camera = problem
        .camera(intrinsics)
        .map_err(|e| HeldOutError::Camera(e.to_string()))?;
    let init = initial_pose(&camera, view)?;
    let mut state = State {
        intrinsics: intrinsics.to_vec(),
        poses: vec![init],
    };
    let mut normal = problem
        .linearize(&state)
        .map_err(|f| HeldOutError::Projection {
            corner: f.corner,
            reason: f.error.to_string(),
        })?;
    let scale: f64 = view
        .corners
        .iter()
        .map(|c| c.pixel[0] * c.pixel[0] + c.pixel[1] * c.pixel[1])
        .sum();
    let mut lambda = LAMBDA_INITIAL;
    for _ in 0..POSE_MAX_ITERATIONS {
        if normal.cost <= EXACT_FIT * scale {
            break;
        }
        let Some(block) = normal.views.first() else {
            break;
        };
        let mut a = block.v;
        for i in 0..6 {
            a[(i, i)] += lambda * block.v[(i, i)].max(f64::MIN_POSITIVE);
        }
        let Some(chol) = a.cholesky() else {
            lambda *= LAMBDA_UP;
            if lambda > LAMBDA_MAX {
                break;
            }
            continue;
        };
        let delta: Vector6<f64> = -chol.solve(&block.g);
        let step = Step {
            intrinsics: DVector::zeros(n_free),
            poses: vec![delta],
        };
        let trial = problem.apply(&state, &step);
        match problem.linearize(&trial) {
            Ok(t) if t.cost < normal.cost => {
                let decrease = normal.cost - t.cost;
                let converged = decrease <= POSE_COST_TOLERANCE * normal.cost;
                state = trial;
                normal = t;
                lambda = (lambda / LAMBDA_DOWN).max(f64::EPSILON);
                if converged {
                    break;
                }
            }
            _ => {
                lambda *= LAMBDA_UP;
                if lambda > LAMBDA_MAX {
                    break;
                }
            }
        }
    }
    let n_corners = view.n_used();
    let rms_px = if n_corners > 0 {
        (normal.cost / n_corners as f64).sqrt()
    } else {
        0.0
    };
    Ok(HeldOutView {
        cost_px2: normal.cost,
        n_corners,
        rms_px,
        pose: state.poses.first().copied().unwrap_or(init),
    })
}

/// The initial pose of a view from its unprojected rays (module docs, step 1).
fn initial_pose<L: CalibrationLens<N>, const N: usize>(
    camera: &obscura_core::camera::model::Camera<f64, L>,
    view: &View,
) -> Result<Pose, HeldOutError> {
    let mut first_error = None;
    let rays: Vec<(Point2<f64>, Vector3<f64>)> = view
        .corners
        .iter()
        .filter(|c| c.weight > 0.0)
        .filter_map(|c| {
            match camera.unproject(
                &Point2::new(c.pixel[0], c.pixel[1]),
                &UndistortOptions::default(),
            ) {
                Ok(ray) => Some((Point2::new(c.board_point.x, c.board_point.y), ray)),
                Err(e) => {
                    first_error.get_or_insert(e);
                    None
                }
            }
        })
        .collect();
    if rays.is_empty() {
        return Err(match first_error {
            Some(e) => HeldOutError::Unproject(e.to_string()),
            None => HeldOutError::TooFewRays { found: 0 },
        });
    }
    // The virtual camera Q looks along the mean ray m: Q·m = ẑ.
    let mean: Vector3<f64> = rays.iter().map(|(_, r)| r.normalize()).sum();
    let q = UnitQuaternion::from_rotation_arc(&mean, &Vector3::z())
        .map(|q| Rotation3::from_quaternion(&q))
        .map_err(|_| HeldOutError::TooFewRays { found: 0 })?;
    let (mut src, mut dst) = (
        Vec::with_capacity(rays.len()),
        Vec::with_capacity(rays.len()),
    );
    for (b, r) in &rays {
        let v = q.rotate(r);
        if v.z >= MIN_RAY_COS * v.norm() {
            src.push(*b);
            dst.push(Point2::new(v.x / v.z, v.y / v.z));
        }
    }
    if src.len() < MIN_POSE_CORNERS {
        return Err(HeldOutError::TooFewRays { found: src.len() });
    }
    let h = homography2(&src, &dst)
        .map_err(|e| HeldOutError::InitialPose(format!("homography: {e}")))?
        .transform
        .matrix();
    let virtual_pose = pose_from_normalised_homography(&h)?;
    // P_cam = Q⁻¹·(R′·P + t′).
    Ok(Pose {
        rotation: q.inverse().compose(&virtual_pose.rotation),
        translation: q.inverse_rotate(&virtual_pose.translation),
    })
}

/// The pose of H ∝ [r₁ r₂ t] (module docs, step 1): λ = ±1/√(‖h₁‖‖h₂‖) with the sign of
/// h₃,z (t_z > 0), defined for a board not seen edge-on (‖h₁‖‖h₂‖ > 0) and not through the
/// camera centre (h₃,z ≠ 0).
fn pose_from_normalised_homography(h: &Matrix3<f64>) -> Result<Pose, HeldOutError> {
    let (h1, h2, h3): (Vector3<f64>, Vector3<f64>, Vector3<f64>) = (
        h.column(0).into_owned(),
        h.column(1).into_owned(),
        h.column(2).into_owned(),
    );
    let scale = (h1.norm() * h2.norm()).sqrt();
    if !(scale > 0.0 && scale.is_finite()) || h3.z == 0.0 {
        return Err(HeldOutError::InitialPose(
            "degenerate homography (the board is seen edge-on)".into(),
        ));
    }
    let lambda = scale.recip().copysign(h3.z);
    let (r1, r2) = (h1 * lambda, h2 * lambda);
    let mut q = Matrix3::zeros();
    q.set_column(0, &r1);
    q.set_column(1, &r2);
    q.set_column(2, &r1.cross(&r2));
    let rotation = Rotation3::try_nearest_rotation(&q)
        .map_err(|e| HeldOutError::InitialPose(e.to_string()))?;
    Ok(Pose {
        rotation,
        translation: h3 * lambda,
    })
}
