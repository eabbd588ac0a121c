//! [`Rigid3`]: x ↦ Rx + t.

use crate::error::{Error, Result};
use crate::homog::{Homog3, Plane3};
use crate::linalg::{Matrix4, Point3, Vector3, all_finite};
use crate::math::Real;
use crate::rotation::Rotation3;
use crate::transform_class::TransformClass;
use crate::transform3::Transform3;
use crate::transform3::common::{affine_homog, affine_matrix, finite_point};

/// A rigid (proper Euclidean) transform of 3-space, x ↦ Rx + t (6 DOF).
///
/// As a pose, `cam_from_world` maps world coordinates to camera coordinates; OpenCV's
/// (rvec, tvec) are exactly such a pose ([`Rigid3::from_rvec_tvec`]).
///
/// **Large coordinates in f32.** ulp(1e6) = 0.0625 in f32, so world points at 1e6 m are
/// quantised to centimetres before any geometry runs (hard-cases XFORM-1, F32-4). Keep f32
/// coordinates local: subtract a reference point (in f64, on the host) and build the transform
/// for the local frame, `local_from_world = Translation(−origin)`, applying the rest to the
/// small local coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid3<S: Real> {
    /// R.
    pub rotation: Rotation3<S>,
    /// t.
    pub translation: Vector3<S>,
}

impl<S: Real> Default for Rigid3<S> {
    /// The identity.
    fn default() -> Self {
        Self::identity()
    }
}

impl<S: Real> Rigid3<S> {
    /// x ↦ Rx + t.
    ///
    /// ```
    /// use obscura_core::{Rigid3, Rotation3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let r = Rotation3::exp(&Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2));
    /// let t = Rigid3::new(r, Vector3::new(1.0, 0.0, 0.0));
    /// let p = t.transform_point(&Point3::new(1.0, 0.0, 0.0));
    /// assert!((p - Point3::new(1.0, 1.0, 0.0)).amax() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub const fn new(rotation: Rotation3<S>, translation: Vector3<S>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The identity.
    ///
    /// ```
    /// use obscura_core::Rigid3;
    /// use obscura_core::linalg::Point3;
    /// let p = Point3::new(1.0, 2.0, 3.0);
    /// assert_eq!(Rigid3::<f64>::identity().transform_point(&p), p);
    /// ```
    #[inline]
    #[must_use]
    pub fn identity() -> Self {
        Self::new(Rotation3::identity(), Vector3::zeros())
    }

    /// The pose of OpenCV's `solvePnP`/`calibrateCamera` output: R = exp(rvec) (Rodrigues),
    /// t = tvec, mapping object (world) coordinates to camera coordinates.
    ///
    /// Domain: finite rvec and tvec (see [`Rotation3::exp`]); use
    /// [`Rigid3::try_from_rvec_tvec`] for unvalidated input.
    ///
    /// ```
    /// use obscura_core::Rigid3;
    /// use obscura_core::linalg::Vector3;
    /// let rvec = Vector3::new(0.1, -0.2, 0.3);
    /// let pose = Rigid3::from_rvec_tvec(&rvec, &Vector3::new(0.0, 0.0, 2.0));
    /// assert!((pose.rvec() - rvec).amax() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn from_rvec_tvec(rvec: &Vector3<S>, tvec: &Vector3<S>) -> Self {
        Self::new(Rotation3::exp(rvec), *tvec)
    }

    /// [`Rigid3::from_rvec_tvec`] for unvalidated input.
    ///
    /// # Errors
    /// [`Error::NotFinite`] if a component of rvec or tvec is NaN or ±∞.
    ///
    /// ```
    /// use obscura_core::{Error, Rigid3};
    /// use obscura_core::linalg::Vector3;
    /// let bad = Vector3::new(f64::INFINITY, 0.0, 0.0);
    /// assert_eq!(Rigid3::try_from_rvec_tvec(&Vector3::zeros(), &bad), Err(Error::NotFinite));
    /// ```
    pub fn try_from_rvec_tvec(rvec: &Vector3<S>, tvec: &Vector3<S>) -> Result<Self> {
        if !all_finite(tvec) {
            return Err(Error::NotFinite);
        }
        Ok(Self::new(Rotation3::try_exp(rvec)?, *tvec))
    }

    /// The rotation vector of R (OpenCV's rvec), |rvec| ∈ [0, π]; see [`Rotation3::log`].
    #[inline]
    #[must_use]
    pub fn rvec(&self) -> Vector3<S> {
        self.rotation.log()
    }

    /// The translation t (OpenCV's tvec).
    #[inline]
    #[must_use]
    pub fn tvec(&self) -> Vector3<S> {
        self.translation
    }

    /// The inverse [Rᵀ | −Rᵀt]. The rotation block is bitwise Rᵀ (hard-cases XFORM-1); never
    /// fails.
    ///
    /// ```
    /// use obscura_core::{Rigid3, Rotation3};
    /// use obscura_core::linalg::{Point3, Vector3};
    /// let t = Rigid3::new(Rotation3::exp(&Vector3::new(0.0, 0.0, 0.3)), Vector3::new(1e6, 2e6, 50.0f32));
    /// let inv = t.inverse();
    /// assert_eq!(*inv.rotation.matrix(), t.rotation.matrix().transpose());
    /// let p = Point3::new(1e6 + 0.5, 2e6 + 0.25, 50.0);
    /// let back = inv.transform_point(&t.transform_point(&p));
    /// assert!((back - p).amax() <= 0.25); // 2 ulp of 2e6 in f32
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        let r_inv = self.rotation.inverse();
        Self::new(r_inv, -r_inv.rotate(&self.translation))
    }

    /// `self ∘ rhs`: (R₁R₂, R₁t₂ + t₁).
    #[inline]
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        Self::new(
            self.rotation.compose(&rhs.rotation),
            self.rotation.rotate(&rhs.translation) + self.translation,
        )
    }

    /// Rp + t.
    #[inline]
    #[must_use]
    pub fn transform_point(&self, p: &Point3<S>) -> Point3<S> {
        Point3::from(self.rotation.rotate(&p.coords) + self.translation)
    }

    /// Rv (free vectors are not translated).
    #[inline]
    #[must_use]
    pub fn transform_vector(&self, v: &Vector3<S>) -> Vector3<S> {
        self.rotation.rotate(v)
    }

    /// Rᵀ(p − t), the inverse applied without forming it (p − t first, which is exact by
    /// Sterbenz when p is near t — the round trip of a point near a large translation).
    #[inline]
    #[must_use]
    pub fn inverse_transform_point(&self, p: &Point3<S>) -> Point3<S> {
        Point3::from(self.rotation.inverse_rotate(&(p.coords - self.translation)))
    }

    /// The same transform with the rotation renormalised (see the policy of [`Rotation3`]).
    #[inline]
    #[must_use]
    pub fn renormalize(&self) -> Self {
        Self::new(self.rotation.renormalize(), self.translation)
    }
}

impl<S: Real> Transform3<S> for Rigid3<S> {
    const CLASS: TransformClass = TransformClass::Rigid;

    #[inline]
    fn identity() -> Self {
        Self::identity()
    }

    #[inline]
    fn matrix(&self) -> Matrix4<S> {
        affine_matrix(self.rotation.matrix(), &self.translation)
    }

    #[inline]
    fn compose(&self, rhs: &Self) -> Self {
        Self::compose(self, rhs)
    }

    /// [`Rigid3::inverse`], checked: [`Error::NotFinite`] when the inverse translation −Rᵀt is
    /// not finite (|t| within a factor √3 of the overflow threshold, or a non-finite t or R in
    /// the public fields), never any other error.
    #[inline]
    fn try_inverse(&self) -> Result<Self> {
        let inv = self.inverse();
        if all_finite(&inv.translation) {
            Ok(inv)
        } else {
            Err(Error::NotFinite)
        }
    }

    #[inline]
    fn apply_homog(&self, p: &Homog3<S>) -> Homog3<S> {
        affine_homog(self.rotation.matrix(), &self.translation, p)
    }

    /// Rp + t; [`Error::NotFinite`] on overflow or non-finite input.
    #[inline]
    fn try_apply_point(&self, p: &Point3<S>) -> Result<Point3<S>> {
        finite_point(self.transform_point(p))
    }

    /// H⁻ᵀ = [R 0; −tᵀR 1]: (n, d) ↦ (Rn, d − t·Rn). Exact orientation: π'·(Hx̃) = π·x̃.
    #[inline]
    fn apply_plane(&self, p: &Plane3<S>) -> Plane3<S> {
        let c = &p.coords;
        let n = self.rotation.rotate(&Vector3::new(c.x, c.y, c.z));
        Plane3::new(n.x, n.y, n.z, c.w - self.translation.dot(&n))
    }
}

impl<S: Real> From<Rotation3<S>> for Rigid3<S> {
    /// The rotation about the origin (t = 0).
    #[inline]
    fn from(r: Rotation3<S>) -> Self {
        Self::new(r, Vector3::zeros())
    }
}
