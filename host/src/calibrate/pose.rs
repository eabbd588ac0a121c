//! [`Pose`]: a board pose camera_from_board, stored as a rotation matrix (updated
//! multiplicatively by the solver, R ← R·exp(δ), so no parametrisation singularity at θ = π —
//! hard-cases LM-3) and a translation, with OpenCV's rvec/tvec view of it.

use obscura_core::Rotation3;
use obscura_core::linalg::{Point3, Vector3};

/// camera_from_board: P_c = R·P_b + t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// R.
    pub rotation: Rotation3<f64>,
    /// t.
    pub translation: Vector3<f64>,
}

impl Pose {
    /// The pose of OpenCV's rvec/tvec: R = exp(rvec).
    ///
    /// ```
    /// use obscura::calibrate::pose::Pose;
    /// use obscura_core::linalg::Vector3;
    /// let p = Pose::from_rvec_tvec(&Vector3::new(0.1, 0.2, 0.3), &Vector3::new(0.0, 0.0, 1.0));
    /// assert!((p.rvec() - Vector3::new(0.1, 0.2, 0.3)).amax() < 1e-15);
    /// ```
    #[must_use]
    pub fn from_rvec_tvec(rvec: &Vector3<f64>, tvec: &Vector3<f64>) -> Self {
        Self {
            rotation: Rotation3::exp(rvec),
            translation: *tvec,
        }
    }

    /// OpenCV's rvec (rotation vector, |rvec| ∈ [0, π]).
    #[must_use]
    pub fn rvec(&self) -> Vector3<f64> {
        self.rotation.log()
    }

    /// OpenCV's tvec.
    #[must_use]
    pub fn tvec(&self) -> Vector3<f64> {
        self.translation
    }

    /// The camera-frame point of a board point.
    #[inline]
    #[must_use]
    pub fn transform(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(self.rotation.rotate(&p.coords) + self.translation)
    }

    /// The pose after the local step (δ, Δt): R·exp(δ), t + Δt.
    #[must_use]
    pub fn updated(&self, delta_rotation: &Vector3<f64>, delta_translation: &Vector3<f64>) -> Self {
        Self {
            rotation: self
                .rotation
                .compose(&Rotation3::exp(delta_rotation))
                .renormalize(),
            translation: self.translation + delta_translation,
        }
    }

    /// The board's normal (its z axis) in the camera frame: the third column of R.
    #[must_use]
    pub fn normal(&self) -> Vector3<f64> {
        self.rotation.matrix().column(2).into_owned()
    }
}
