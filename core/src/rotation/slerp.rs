//! Spherical linear interpolation of unit quaternions.

use crate::linalg::{Vector4, norm};
use crate::math::Real;
use crate::rotation::UnitQuaternion;
use crate::rotation::coefficients::sinc;

impl<S: Real> UnitQuaternion<S> {
    /// Spherical linear interpolation along the shorter arc: the rotation a fraction `t` of the
    /// way from `self` (t = 0) to `other` (t = 1), at constant angular speed.
    ///
    /// Method (HARD-CASES ROT-6):
    /// - **double cover**: `other` is negated when the 4D dot product is negative, so the path
    ///   is the shorter one and slerp(q, −q, t) = q;
    /// - the half-angle Ω between the two unit 4-vectors is 2·atan2(‖b − a‖, ‖b + a‖) (no
    ///   acos of a dot that rounded above 1);
    /// - the weights sin((1 − t)Ω)/sin Ω and sin(tΩ)/sin Ω are written
    ///   (1 − t)·sinc((1 − t)Ω)/sinc Ω and t·sinc(tΩ)/sinc Ω (no division by sin Ω → 0);
    /// - for Ω ≤ √ε, where slerp and nlerp agree to far below ε, it falls back to the
    ///   normalised linear interpolation a + t(b − a), which returns a bit for bit when b = a
    ///   up to the final renormalisation.
    ///
    /// The result is renormalised. `t` outside [0, 1] extrapolates along the same great
    /// circle. Domain: finite t; a NaN t propagates.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let a = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, 0.2));
    /// let b = UnitQuaternion::exp(&Vector3::new(0.0, 0.0, 1.0));
    /// let m = a.slerp(&b, 0.25);
    /// assert!((m.log() - Vector3::new(0.0, 0.0, 0.4)).amax() < 1e-15);
    /// // Antipodal representations of the identity interpolate to the identity.
    /// let i = UnitQuaternion::<f64>::identity();
    /// assert_eq!(i.slerp(&-i, 0.5).angle(), 0.0);
    /// ```
    #[must_use]
    pub fn slerp(&self, other: &Self, t: S) -> Self {
        let a = Vector4::new(self.w(), self.x(), self.y(), self.z());
        let b = Vector4::new(other.w(), other.x(), other.y(), other.z());
        let b = if a.dot(&b) < S::ZERO { -b } else { b };
        let diff = b - a;
        let omega = S::TWO * norm(&diff).atan2(norm(&(b + a)));
        let mixed = if omega <= S::EPSILON.sqrt() {
            a + diff * t
        } else {
            let u = S::ONE - t;
            let s = sinc(omega);
            let wa = u * sinc(u * omega) / s;
            let wb = t * sinc(t * omega) / s;
            a * wa + b * wb
        };
        Self::new_unchecked(mixed.x, mixed.y, mixed.z, mixed.w).renormalize()
    }

    /// Normalised linear interpolation along the shorter arc: (a + t(b − a))/‖…‖ with the sign
    /// of b chosen as in [`UnitQuaternion::slerp`]. Cheaper than slerp and the same path, but
    /// not at constant speed (the error in angle grows as Ω³).
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let a = UnitQuaternion::<f64>::identity();
    /// let b = UnitQuaternion::exp(&Vector3::new(1e-3, 0.0, 0.0));
    /// assert!((a.nlerp(&b, 0.5).angle() - 5e-4).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn nlerp(&self, other: &Self, t: S) -> Self {
        let a = Vector4::new(self.w(), self.x(), self.y(), self.z());
        let b = Vector4::new(other.w(), other.x(), other.y(), other.z());
        let b = if a.dot(&b) < S::ZERO { -b } else { b };
        let mixed = a + (b - a) * t;
        Self::new_unchecked(mixed.x, mixed.y, mixed.z, mixed.w).renormalize()
    }
}
