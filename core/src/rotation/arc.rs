//! The shortest rotation taking one direction to another ([`UnitQuaternion::from_rotation_arc`],
//! [`Rotation3::rotation_between`]).

use crate::error::{Error, Result};
use crate::linalg::{Vector3, norm, try_normalize};
use crate::math::Real;
use crate::rotation::{Rotation3, UnitQuaternion};

/// A unit vector orthogonal to the unit vector `a`: a × e_k normalised, with e_k the basis
/// vector along a's smallest component (so |a × e_k| ≥ √(2/3)).
fn orthogonal_unit<S: Real>(a: &Vector3<S>) -> Result<Vector3<S>> {
    let (ax, ay, az) = (a.x.abs(), a.y.abs(), a.z.abs());
    let e = if ax <= ay && ax <= az {
        Vector3::new(S::ONE, S::ZERO, S::ZERO)
    } else if ay <= az {
        Vector3::new(S::ZERO, S::ONE, S::ZERO)
    } else {
        Vector3::new(S::ZERO, S::ZERO, S::ONE)
    };
    try_normalize(&a.cross(&e))
}

impl<S: Real> UnitQuaternion<S> {
    /// The shortest rotation taking the direction of `a` to the direction of `b` (neither need
    /// be unit).
    ///
    /// Method: with â, b̂ the unit vectors and the bisector h = â + b̂,
    /// q = (‖h‖/2, â × h/‖h‖) — cos and sin of half the angle, both from well-conditioned
    /// quantities (â + b̂ is computed without cancellation error when â ≈ −b̂, by Sterbenz), so
    /// nearly antiparallel inputs keep an accurate axis. Exactly antiparallel inputs (h = 0)
    /// have no unique shortest rotation; the half-turn about an axis orthogonal to a is
    /// returned (hard-cases ROT-7: glam's `from_rotation_arc`, Eigen's `setFromTwoVectors`).
    /// Equal directions give the identity exactly.
    ///
    /// # Errors
    /// [`Error::ZeroVector`] if a or b is zero, [`Error::NotFinite`] for a non-finite component.
    ///
    /// ```
    /// use obscura_core::UnitQuaternion;
    /// use obscura_core::linalg::Vector3;
    /// let (a, b) = (Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, -1.0, 0.0));
    /// let q = UnitQuaternion::from_rotation_arc(&a, &b)?;
    /// assert!((q.rotate(&a) - b).amax() <= 4.0 * f64::EPSILON);
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn from_rotation_arc(a: &Vector3<S>, b: &Vector3<S>) -> Result<Self> {
        let a = try_normalize(a)?;
        let b = try_normalize(b)?;
        if a == b {
            return Ok(Self::identity());
        }
        let h = a + b;
        let q = match try_normalize(&h) {
            Ok(h_unit) => {
                let v = a.cross(&h_unit);
                Self::new_unchecked(norm(&h) * S::HALF, v.x, v.y, v.z)
            }
            Err(Error::ZeroVector) => {
                let u = orthogonal_unit(&a)?;
                Self::new_unchecked(S::ZERO, u.x, u.y, u.z)
            }
            Err(e) => return Err(e),
        };
        Ok(q.renormalize())
    }
}

impl<S: Real> Rotation3<S> {
    /// The shortest rotation taking the direction of `a` to that of `b`; see
    /// [`UnitQuaternion::from_rotation_arc`] for the method and the antiparallel case.
    ///
    /// # Errors
    /// [`Error::ZeroVector`] if a or b is zero, [`Error::NotFinite`] for a non-finite component.
    ///
    /// ```
    /// use obscura_core::Rotation3;
    /// use obscura_core::linalg::Vector3;
    /// let (a, b) = (Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 2.0));
    /// let r = Rotation3::rotation_between(&a, &b)?;
    /// assert!((r.rotate(&a) - Vector3::new(0.0, 0.0, 1.0)).amax() < 1e-15);
    /// assert!(Rotation3::rotation_between(&a, &Vector3::zeros()).is_err());
    /// # Ok::<(), obscura_core::Error>(())
    /// ```
    pub fn rotation_between(a: &Vector3<S>, b: &Vector3<S>) -> Result<Self> {
        UnitQuaternion::from_rotation_arc(a, b).map(|q| q.to_rotation())
    }
}
