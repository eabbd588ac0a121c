//! Checked narrowing: [`TryNarrow`] for each of the 10 (wider → narrower) pairs of classes.
//!
//! Each step drops some degrees of freedom and succeeds when the dropped part is within `tol`
//! of its value in the narrower class (dimensionless, relative to the part that is kept):
//!
//! | step                    | condition                                                      |
//! |-------------------------|----------------------------------------------------------------|
//! | Homography → Affine     | with H scaled to h₂₂ = 1: \|h₂₀\|, \|h₂₁\| ≤ tol (per unit length) |
//! | Affine → Similarity     | A = sR + [[u, v], [v, −u]] with \|u\|, \|v\| ≤ tol·s            |
//! | Similarity → Rigid      | \|s − 1\| ≤ tol                                                 |
//! | Rigid → Translation     | \|sin θ\| ≤ tol and 1 − cos θ ≤ tol                             |
//!
//! The kept part is the closest member of the narrower class: for Affine → Similarity the
//! Frobenius-nearest sR (p = (a₀₀ + a₁₁)/2, q = (a₁₀ − a₀₁)/2, s = √(p² + q²)), otherwise the
//! parameters that remain. Longer steps (Homography → Rigid, …) chain these with the same `tol`.
//!
//! ```
//! use obscura_core::{Error, Rigid2, Rotation2, Similarity2};
//! use obscura_core::transform2::TryNarrow;
//! use obscura_core::linalg::Vector2;
//! let s = Similarity2::try_new(1.0 + 1e-12_f64, Rotation2::from_angle(0.2), Vector2::new(1.0, 2.0)).unwrap();
//! let r: Rigid2<f64> = s.try_narrow(1e-9).unwrap();
//! assert!((r.rotation.angle() - 0.2).abs() < 1e-15);
//! let s2 = Similarity2::try_new(2.0_f64, Rotation2::identity(), Vector2::zeros()).unwrap();
//! assert_eq!(TryNarrow::<f64, Rigid2<f64>>::try_narrow(&s2, 1e-9), Err(Error::NotRepresentable));
//! ```

use crate::error::{Error, Result};
use crate::linalg::{Matrix2, Vector2};
use crate::math::Real;
use crate::rotation::Rotation2;
use crate::transform2::{Affine2, Homography2, Rigid2, Similarity2, Transform2, Translation2};

/// Conversion to a narrower class of the hierarchy when `self` is within `tol` of it (see the
/// module docs for what `tol` bounds in each step).
pub trait TryNarrow<S: Real, T> {
    /// The closest transform of the narrower class.
    ///
    /// # Errors
    /// [`Error::NotRepresentable`] if the dropped part exceeds `tol`;
    /// [`Error::InvalidParameter`] if `tol` is negative or NaN; the errors of the narrower
    /// class's checked constructor if its invariants fail ([`Error::IllConditioned`] for an
    /// affine part too ill-conditioned for an [`Affine2`], [`Error::NotFinite`] on overflow).
    fn try_narrow(&self, tol: S) -> Result<T>;
}

#[inline]
fn check_tol<S: Real>(tol: S) -> Result<()> {
    if tol >= S::ZERO {
        Ok(())
    } else {
        Err(Error::InvalidParameter)
    }
}

impl<S: Real> TryNarrow<S, Affine2<S>> for Homography2<S> {
    fn try_narrow(&self, tol: S) -> Result<Affine2<S>> {
        check_tol(tol)?;
        let h = self.matrix();
        let w = h[(2, 2)];
        // |h20|, |h21| ≤ tol·|h22| is the scaled condition without dividing first.
        if !(w != S::ZERO && h[(2, 0)].abs() <= tol * w.abs() && h[(2, 1)].abs() <= tol * w.abs()) {
            return Err(Error::NotRepresentable);
        }
        let a = Matrix2::new(h[(0, 0)] / w, h[(0, 1)] / w, h[(1, 0)] / w, h[(1, 1)] / w);
        let t = Vector2::new(h[(0, 2)] / w, h[(1, 2)] / w);
        Affine2::try_new(a, t)
    }
}

impl<S: Real> TryNarrow<S, Similarity2<S>> for Affine2<S> {
    fn try_narrow(&self, tol: S) -> Result<Similarity2<S>> {
        check_tol(tol)?;
        let a = self.linear();
        let p = (a[(0, 0)] + a[(1, 1)]) * S::HALF;
        let q = (a[(1, 0)] - a[(0, 1)]) * S::HALF;
        let u = (a[(0, 0)] - a[(1, 1)]) * S::HALF;
        let v = (a[(0, 1)] + a[(1, 0)]) * S::HALF;
        let s = p.hypot(q);
        if !(u.abs() <= tol * s && v.abs() <= tol * s) {
            return Err(Error::NotRepresentable);
        }
        let r = Rotation2::try_from_cos_sin(p, q).map_err(|_| Error::NotRepresentable)?;
        Similarity2::try_new(s, r, self.translation()).map_err(|e| match e {
            Error::InvalidParameter => Error::NotRepresentable,
            other => other,
        })
    }
}

impl<S: Real> TryNarrow<S, Rigid2<S>> for Similarity2<S> {
    fn try_narrow(&self, tol: S) -> Result<Rigid2<S>> {
        check_tol(tol)?;
        if !((self.scale() - S::ONE).abs() <= tol) {
            return Err(Error::NotRepresentable);
        }
        Ok(Rigid2::new(self.rotation(), self.translation()))
    }
}

impl<S: Real> TryNarrow<S, Translation2<S>> for Rigid2<S> {
    fn try_narrow(&self, tol: S) -> Result<Translation2<S>> {
        check_tol(tol)?;
        let r = self.rotation;
        // 1 − cos θ is exact for cos θ ∈ [1/2, 1] (Sterbenz).
        if !(r.sin().abs() <= tol && S::ONE - r.cos() <= tol) {
            return Err(Error::NotRepresentable);
        }
        Ok(Translation2::from_vector(self.translation))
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
    Similarity2 => Rigid2 => Translation2;
    Affine2 => Similarity2 => Rigid2;
    Affine2 => Rigid2 => Translation2;
    Homography2 => Affine2 => Similarity2;
    Homography2 => Similarity2 => Rigid2;
    Homography2 => Rigid2 => Translation2;
}
