//! Spherical linear interpolation of unit quaternions.

use crate::linalg::{Vector4, norm};
use crate::math::Real;
use crate::rotation::UnitQuaternion;
use crate::rotation::coefficients::sinc;

impl<S: Real> UnitQuaternion<S> {
    /// Spherical linear interpolation along the shorter arc: the rotation a fraction `t` of the
    /// way from `self` (t = 0) to `other` (t = 1), at constant angular speed.
    ///
    /// Method (hard-cases ROT-6):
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
    /// circle; a t so large that tΩ overflows gives a point of that circle at the angle `MAX`
    /// (no digit of such an angle is known). Domain: finite t; a NaN t propagates.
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
            let m = a + diff * t;
            if m.iter().all(|x| x.is_finite()) {
                m
            } else {
                scaled_lerp(&a, &b, t)
            }
        } else {
            let u = S::ONE - t;
            let (ua, ta) = (u * omega, t * omega);
            if ua.is_finite() && ta.is_finite() {
                let s = sinc(omega);
                let wa = u * sinc(ua) / s;
                let wb = t * sinc(ta) / s;
                a * wa + b * wb
            } else {
                // |t|·Ω overflows (a finite t beyond MAX/Ω): the angle along the circle has no
                // significant digit left, so take φ = ±MAX and the point at angle φ from a,
                // with weights from the angle-addition formula (cos φ − cos Ω·sin φ/sin Ω,
                // sin φ/sin Ω), which stay consistent (unit norm) for any φ.
                let phi = if ta.is_finite() {
                    ta
                } else {
                    S::MAX.copysign(t)
                };
                let (sp, cp) = phi.sin_cos();
                let (so, co) = omega.sin_cos();
                let wb = sp / so;
                a * (cp - co * wb) + b * wb
            }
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
        let mixed = if mixed.iter().all(|x| x.is_finite()) {
            mixed
        } else {
            scaled_lerp(&a, &b, t)
        };
        Self::new_unchecked(mixed.x, mixed.y, mixed.z, mixed.w).renormalize()
    }
}

/// (1 − t)·a + t·b divided by |t| (> 1 here): the direction of the linear interpolation for a
/// |t| so large that a + t(b − a) overflows (finite: each weight is at most 2 in magnitude).
#[inline]
fn scaled_lerp<S: Real>(a: &Vector4<S>, b: &Vector4<S>, t: S) -> Vector4<S> {
    let m = t.abs().max(S::ONE);
    a * ((S::ONE - t) / m) + b * (t / m)
}
