//! Checked narrowing of 3D transforms to a more specific class: the crate's
//! [`TryNarrow`](crate::transform2::TryNarrow) trait (shared with the 2D hierarchy) for each
//! of the 10 (wider → narrower) pairs.
//!
//! Each step drops some degrees of freedom and succeeds when the dropped part is within `tol`
//! of its value in the narrower class (dimensionless, relative to the part that is kept), with
//! the same conditions as in 2D:
//!
//! | step                    | condition                                                        |
//! |-------------------------|------------------------------------------------------------------|
//! | Projective → Affine     | with H scaled to h₃₃ = 1: \|h₃₀\|, \|h₃₁\|, \|h₃₂\| ≤ tol (per unit length) |
//! | Affine → Similarity     | ‖A − sR‖_F ≤ tol·s, sR the Frobenius-nearest scaled rotation     |
//! | Similarity → Rigid      | \|s − 1\| ≤ tol                                                   |
//! | Rigid → Translation     | \|sin θ\| ≤ tol and 1 − cos θ ≤ tol (θ the rotation angle)        |
//!
//! The kept part is the closest member of the narrower class: for Affine → Similarity, R is the
//! polar factor of A (the nearest rotation) and s = tr(RᵀA)/3 (= the mean singular value);
//! otherwise the parameters that remain. Longer steps (Projective → Rigid, …) chain these with
//! the same `tol`. Projective → Affine divides by h₃₃ — the one place where h₃₃ is a divisor,
//! and only after it is known to dominate the perspective row.
//!
//! ```
//! use obscura_core::{Affine3, Error, Rigid3, Rotation3, Translation3, TryNarrow};
//! use obscura_core::linalg::Vector3;
//! let rigid = Rigid3::new(Rotation3::exp(&Vector3::new(1e-12, 0.0, 0.0)), Vector3::new(1.0, 2.0, 3.0));
//! let back: Rigid3<f64> = Affine3::from(rigid).try_narrow(1e-9)?;
//! assert!(back.rotation.angle_to(&rigid.rotation) < 1e-15);
//! let t: Translation3<f64> = rigid.try_narrow(1e-9)?;
//! assert_eq!(t.vector, rigid.translation);
//! assert_eq!(TryNarrow::<f64, Translation3<f64>>::try_narrow(&rigid, 1e-15), Err(Error::NotRepresentable));
//! # Ok::<(), obscura_core::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::linalg::norm;
use crate::math::{Real, c};
use crate::rotation::Rotation3;
use crate::transform2::TryNarrow;
use crate::transform3::{Affine3, Projective3, Rigid3, Similarity3, Translation3};

/// `Err(InvalidParameter)` for a negative or NaN tolerance.
#[inline]
fn check_tol<S: Real>(tol: S) -> Result<()> {
    if tol >= S::ZERO {
        Ok(())
    } else {
        Err(Error::InvalidParameter)
    }
}

impl<S: Real> TryNarrow<S, Affine3<S>> for Projective3<S> {
    fn try_narrow(&self, tol: S) -> Result<Affine3<S>> {
        check_tol(tol)?;
        let h = self.as_matrix();
        let w = h[(3, 3)];
        // |h₃ⱼ| ≤ tol·|h₃₃| is the scaled condition without dividing first.
        let bound = tol * w.abs();
        if !(w != S::ZERO && (0..3).all(|j| h[(3, j)].abs() <= bound)) {
            return Err(Error::NotRepresentable);
        }
        let linear = h.fixed_view::<3, 3>(0, 0).map(|x| x / w);
        let translation = h.fixed_view::<3, 1>(0, 3).map(|x| x / w);
        Affine3::try_new(linear, translation)
    }
}

impl<S: Real> TryNarrow<S, Similarity3<S>> for Affine3<S> {
    fn try_narrow(&self, tol: S) -> Result<Similarity3<S>> {
        check_tol(tol)?;
        let a = self.linear();
        // A reflection (det A < 0) has no rotation factor: not a similarity.
        let r = Rotation3::try_nearest_rotation(a).map_err(|e| match e {
            Error::NotARotation | Error::Singular => Error::NotRepresentable,
            other => other,
        })?;
        let scale = r.matrix().dot(a) / c::<S>(3.0);
        if !(norm(&(a - r.matrix() * scale)) <= tol * scale) {
            return Err(Error::NotRepresentable);
        }
        Similarity3::try_new(scale, r, *self.translation()).map_err(|e| match e {
            Error::InvalidParameter => Error::NotRepresentable,
            other => other,
        })
    }
}

impl<S: Real> TryNarrow<S, Rigid3<S>> for Similarity3<S> {
    fn try_narrow(&self, tol: S) -> Result<Rigid3<S>> {
        check_tol(tol)?;
        if !((self.scale() - S::ONE).abs() <= tol) {
            return Err(Error::NotRepresentable);
        }
        Ok(Rigid3::new(*self.rotation(), *self.translation()))
    }
}

impl<S: Real> TryNarrow<S, Translation3<S>> for Rigid3<S> {
    fn try_narrow(&self, tol: S) -> Result<Translation3<S>> {
        check_tol(tol)?;
        let theta = self.rotation.angle();
        // 1 − cos θ = 2 sin²(θ/2), without cancellation.
        let half = (theta * S::HALF).sin();
        if !(theta.sin().abs() <= tol && S::TWO * half * half <= tol) {
            return Err(Error::NotRepresentable);
        }
        Ok(Translation3::from_vector(self.translation))
    }
}

/// Multi-step narrowings through the intermediate class.
macro_rules! narrow_via {
    ($($from:ident => $via:ident => $to:ident;)*) => {$(
        impl<S: Real> TryNarrow<S, $to<S>> for $from<S> {
            #[doc = concat!("Through [`", stringify!($via), "`], with the same `tol` in each step.")]
            fn try_narrow(&self, tol: S) -> Result<$to<S>> {
                let via: $via<S> = self.try_narrow(tol)?;
                via.try_narrow(tol)
            }
        }
    )*};
}

narrow_via! {
    Similarity3 => Rigid3 => Translation3;
    Affine3 => Similarity3 => Rigid3;
    Affine3 => Rigid3 => Translation3;
    Projective3 => Affine3 => Similarity3;
    Projective3 => Similarity3 => Rigid3;
    Projective3 => Rigid3 => Translation3;
}
