//! [`rigid2`] and [`similarity2`]: closed-form least squares for x ↦ Rx + t and x ↦ sRx + t.
//!
//! With centred points aᵢ = srcᵢ − c_src and bᵢ = dstᵢ − c_dst, and the plane read as ℂ, the
//! similarity problem min Σ|bᵢ − z·aᵢ|² over z = s·e^{iθ} ∈ ℂ is linear least squares with the
//! solution z = Σ conj(aᵢ)bᵢ / Σ|aᵢ|² = (D + iC)/Σ|aᵢ|², where D = Σ aᵢ·bᵢ and
//! C = Σ aᵢ × bᵢ. This is Umeyama's closed form specialised to 2D (where a proper rotation is
//! just the phase of z, and the reflection case cannot arise). The rigid problem has the
//! same optimal rotation, θ = atan2(C, D) (2D Procrustes); it is formed as (D, C)/‖(D, C)‖
//! without evaluating atan2, sin or cos. The translation follows as t = c_dst − sR·c_src.
//!
//! The sums run on aᵢ/kₐ and bᵢ/k_b (kₐ, k_b the extents of the centred sets), so no product
//! overflows or underflows, and with compensated summation.

use crate::error::{Error, Result};
use crate::fit::points::{Spread, check_pairs};
use crate::fit::{Fit2, residuals};
use crate::linalg::{Point2, Vector2};
use crate::math::Real;
use crate::math::compensated::CompensatedSum;
use crate::rotation::Rotation2;
use crate::transform2::{Rigid2, Similarity2};

/// The centred, scaled sums of both estimators.
struct Sums<S: Real> {
    src: Spread<S>,
    dst: Spread<S>,
    /// Σ aᵢ·bᵢ / (kₐk_b).
    dot: S,
    /// Σ aᵢ × bᵢ / (kₐk_b).
    cross: S,
    /// Σ |aᵢ|² / kₐ².
    src_sq: S,
}

fn sums<S: Real>(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<Sums<S>> {
    check_pairs(src, dst, 2)?;
    let (s, d) = (Spread::of(src), Spread::of(dst));
    if s.is_coincident() || d.is_coincident() {
        return Err(Error::Degenerate);
    }
    let (mut dot, mut cross, mut sq) = (
        CompensatedSum::new(),
        CompensatedSum::new(),
        CompensatedSum::new(),
    );
    for (p, q) in src.iter().zip(dst) {
        let a = s.normalize(p);
        let b = d.normalize(q);
        dot.add(a.x * b.x);
        dot.add(a.y * b.y);
        cross.add(a.x * b.y);
        cross.add(-(a.y * b.x));
        sq.add(a.x * a.x);
        sq.add(a.y * a.y);
    }
    Ok(Sums {
        src: s,
        dst: d,
        dot: dot.value(),
        cross: cross.value(),
        src_sq: sq.value(),
    })
}

/// The rotation of atan2(C, D); [`Error::Degenerate`] when C = D = 0 (the data fix no angle).
fn rotation<S: Real>(sums: &Sums<S>) -> Result<Rotation2<S>> {
    Rotation2::try_from_cos_sin(sums.dot, sums.cross).map_err(|_| Error::Degenerate)
}

/// The rigid transform minimising Σ‖Rsrcᵢ + t − dstᵢ‖² (2D Procrustes, closed form).
///
/// # Errors
/// [`Error::LengthMismatch`]; [`Error::TooFewPoints`] below 2; [`Error::NotFinite`];
/// [`Error::Degenerate`] if either point set is coincident
/// ([`crate::fit::thresholds::COINCIDENT_FACTOR`]) or the cross-covariance vanishes.
///
/// ```
/// use obscura_core::fit::rigid2;
/// use obscura_core::linalg::Point2;
/// let src = [Point2::new(0.0_f64, 0.0), Point2::new(2.0, 0.0)];
/// let dst = [Point2::new(1.0, 1.0), Point2::new(1.0, 3.0)];
/// let fit = rigid2(&src, &dst).unwrap();
/// assert!((fit.transform.rotation.angle() - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert!((fit.transform.translation - obscura_core::linalg::Vector2::new(1.0, 1.0)).norm() < 1e-15);
/// ```
pub fn rigid2<S: Real>(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<Fit2<S, Rigid2<S>>> {
    let sums = sums(src, dst)?;
    let r = rotation(&sums)?;
    let t = sums.dst.centroid.coords - r.rotate(&sums.src.centroid.coords);
    if !(t.x.is_finite() && t.y.is_finite()) {
        return Err(Error::NotFinite);
    }
    let transform = Rigid2::new(r, t);
    Ok(Fit2 {
        transform,
        residuals: residuals(&transform, src, dst)?,
    })
}

/// The similarity minimising Σ‖sRsrcᵢ + t − dstᵢ‖² (Umeyama in 2D, closed form):
/// s = ‖(D, C)‖/Σ|aᵢ|², θ = atan2(C, D).
///
/// # Errors
/// As [`rigid2`]; [`Error::NotFinite`] if the scale overflows (or 1/s does).
///
/// ```
/// use obscura_core::fit::similarity2;
/// use obscura_core::linalg::Point2;
/// let src = [Point2::new(0.0_f32, 0.0), Point2::new(1.0, 0.0), Point2::new(1.0, 1.0)];
/// let dst = [Point2::new(5.0, 5.0), Point2::new(5.0, 8.0), Point2::new(2.0, 8.0)];
/// let fit = similarity2(&src, &dst).unwrap();
/// assert!((fit.transform.scale() - 3.0).abs() < 1e-6);
/// assert!(fit.residuals.max < 1e-5);
/// ```
pub fn similarity2<S: Real>(
    src: &[Point2<S>],
    dst: &[Point2<S>],
) -> Result<Fit2<S, Similarity2<S>>> {
    let sums = sums(src, dst)?;
    let r = rotation(&sums)?;
    // s = ‖(D, C)‖·k_b/(Σ|a|²·kₐ), all factors positive.
    let scale = sums.dot.hypot(sums.cross) / sums.src_sq * (sums.dst.extent / sums.src.extent);
    let t: Vector2<S> = sums.dst.centroid.coords - r.rotate(&sums.src.centroid.coords) * scale;
    let transform = Similarity2::try_new(scale, r, t).map_err(|e| match e {
        Error::InvalidParameter => Error::NotFinite,
        other => other,
    })?;
    Ok(Fit2 {
        transform,
        residuals: residuals(&transform, src, dst)?,
    })
}

/// [`similarity2`] for the minimal case of two correspondences (exactly determined).
///
/// # Errors
/// As [`similarity2`]; two equal source points (or two equal destination points) are
/// [`Error::Degenerate`].
///
/// ```
/// use obscura_core::fit::similarity2_from_2;
/// use obscura_core::linalg::Point2;
/// let fit = similarity2_from_2(
///     &[Point2::new(0.0_f64, 0.0), Point2::new(1.0, 0.0)],
///     &[Point2::new(0.0, 0.0), Point2::new(0.0, 2.0)],
/// ).unwrap();
/// assert!((fit.transform.scale() - 2.0).abs() < 1e-15);
/// ```
pub fn similarity2_from_2<S: Real>(
    src: &[Point2<S>; 2],
    dst: &[Point2<S>; 2],
) -> Result<Fit2<S, Similarity2<S>>> {
    similarity2(src, dst)
}
