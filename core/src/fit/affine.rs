//! [`affine2`]: least-squares x ↦ Ax + t by QR (never normal equations).
//!
//! With centred, scaled points aᵢ = (srcᵢ − c_src)/kₐ and bᵢ = (dstᵢ − c_dst)/k_b, the optimal
//! translation is t = c_dst − A·c_src and the scaled linear part M = k_a/k_b·Aᵀ solves
//! min ‖X·M − Y‖_F with the rows aᵢᵀ of X and bᵢᵀ of Y. The rows [aᵢᵀ bᵢᵀ] stream into a
//! Givens QR of the n×4 matrix [X Y]; its triangular factor [[R₁₁, R₁₂], [0, R₂₂]] gives
//! M = R₁₁⁻¹R₁₂ by back substitution, with the condition of R₁₁ (the square root of that of
//! the scatter matrix XᵀX, which is never formed) as the collinearity test.

use crate::error::{Error, Result};
use crate::fit::points::{Spread, check_pairs};
use crate::fit::{Fit2, residuals};
use crate::linalg::qr::GivensQr;
use crate::linalg::{Matrix2, Point2, all_finite, try_inverse_with_rcond};
use crate::math::Real;
use crate::transform2::Affine2;

/// The affine map minimising Σ‖Asrcᵢ + t − dstᵢ‖².
///
/// # Errors
/// [`Error::LengthMismatch`]; [`Error::TooFewPoints`] below 3; [`Error::NotFinite`];
/// [`Error::Degenerate`] if `src` is coincident or collinear (rcond₁(R₁₁) below
/// [`crate::linalg::RCOND_FACTOR`]·ε, the test of [`Affine2::try_new`]), or if the best A
/// is not a valid [`Affine2`] (collinear or coincident `dst`).
///
/// ```
/// use obscura_core::fit::affine2;
/// use obscura_core::linalg::Point2;
/// let src = [Point2::new(0.0_f64, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0), Point2::new(1.0, 1.0)];
/// // x ↦ (2x + y + 1, 3y − 1)
/// let dst = src.map(|p| Point2::new(2.0 * p.x + p.y + 1.0, 3.0 * p.y - 1.0));
/// let fit = affine2(&src, &dst).unwrap();
/// let a = fit.transform.linear();
/// assert!((a[(0, 0)] - 2.0).abs() < 1e-14 && (a[(0, 1)] - 1.0).abs() < 1e-14);
/// assert!(fit.residuals.max < 1e-14);
/// ```
pub fn affine2<S: Real>(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<Fit2<S, Affine2<S>>> {
    check_pairs(src, dst, 3)?;
    let (s, d) = (Spread::of(src), Spread::of(dst));
    if s.is_coincident() || d.is_coincident() {
        return Err(Error::Degenerate);
    }
    let mut qr = GivensQr::<S, 4>::new();
    for (p, q) in src.iter().zip(dst) {
        let (a, b) = (s.normalize(p), d.normalize(q));
        qr.push_row([a.x, a.y, b.x, b.y]);
    }
    let r = qr.r();
    let r11 = Matrix2::new(r[(0, 0)], r[(0, 1)], S::ZERO, r[(1, 1)]);
    if !all_finite(r) {
        return Err(Error::NotFinite);
    }
    // Collinear (or rank-deficient) src: R₁₁ singular or too ill-conditioned to solve with.
    try_inverse_with_rcond(&r11).map_err(|e| match e {
        Error::NotFinite => Error::NotFinite,
        _ => Error::Degenerate,
    })?;
    // Back substitution for the two right-hand sides (columns of R₁₂): M = R₁₁⁻¹R₁₂.
    let m1 = [r[(1, 2)] / r[(1, 1)], r[(1, 3)] / r[(1, 1)]];
    let m0 = [
        (r[(0, 2)] - r[(0, 1)] * m1[0]) / r[(0, 0)],
        (r[(0, 3)] - r[(0, 1)] * m1[1]) / r[(0, 0)],
    ];
    // bₓ ≈ m0[0]·aₓ + m1[0]·a_y and b_y ≈ m0[1]·aₓ + m1[1]·a_y, so A_scaled = Mᵀ.
    let ratio = d.extent / s.extent;
    let a = Matrix2::new(m0[0], m1[0], m0[1], m1[1]) * ratio;
    let t = d.centroid.coords - a * s.centroid.coords;
    let transform = Affine2::try_new(a, t).map_err(|e| match e {
        Error::NotFinite => Error::NotFinite,
        _ => Error::Degenerate,
    })?;
    Ok(Fit2 {
        transform,
        residuals: residuals(&transform, src, dst)?,
    })
}

/// [`affine2`] for the minimal case of three correspondences (exactly determined).
///
/// # Errors
/// As [`affine2`]; three collinear source points, or two equal ones, are
/// [`Error::Degenerate`].
///
/// ```
/// use obscura_core::{Error, fit::affine2_from_3};
/// use obscura_core::linalg::Point2;
/// let collinear = [Point2::new(0.0_f32, 0.0), Point2::new(1.0, 1.0), Point2::new(2.0, 2.0)];
/// let dst = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)];
/// assert_eq!(affine2_from_3(&collinear, &dst).err(), Some(Error::Degenerate));
/// ```
pub fn affine2_from_3<S: Real>(
    src: &[Point2<S>; 3],
    dst: &[Point2<S>; 3],
) -> Result<Fit2<S, Affine2<S>>> {
    affine2(src, dst)
}
