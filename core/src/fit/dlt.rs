//! [`homography2`]: the normalised direct linear transform (Hartley 1997).
//!
//! 1. Hartley normalisation of each set: T moves the centroid to the origin and scales the
//!    mean distance from it to √2, so every entry of the design matrix is O(1) (hard-cases
//!    HOMOG-1: cond(A) = σ₁/σ₈ drops from 3.5e6 to 3.5 for the reference board far from the
//!    origin).
//! 2. Each correspondence p ↦ q (normalised) contributes the two rows
//!    [pₓ, p_y, 1, 0, 0, 0, −qₓpₓ, −qₓp_y, −qₓ] and [0, 0, 0, pₓ, p_y, 1, −q_ypₓ, −q_yp_y, −q_y]
//!    of A·h = 0, h the row-major entries of Hₙ. They stream into a Givens QR (9×9 R, the
//!    same singular values and right singular vectors as A; AᵀA is never formed).
//! 3. h is the right singular vector of the smallest singular value of R (one-sided Jacobi SVD,
//!    accurate for small singular values, with a stopping rule for the exactly rank-8 system of
//!    four correspondences). σ₈/σ₁ measures how well it is determined.
//! 4. H = T_dst⁻¹·Hₙ·T_src, with T_dst⁻¹ taken up to scale as [[1, 0, k·cₓ], [0, 1, k·c_y],
//!    [0, 0, k]] (no reciprocal), then stored by [`Homography2::try_from_matrix`]: Frobenius
//!    norm 1, det > 0, never divided by h₂₂ (hard-cases HOMOG-3).

use crate::error::{Error, Result};
use crate::fit::HomographyFit;
use crate::fit::points::{check_pairs, count};
use crate::fit::residuals;
use crate::fit::thresholds::{
    COINCIDENT_FACTOR, DLT_MIN_INVERSE_CONDITION, DLT_MIN_NORMALIZED_DET, MINIMAL_COLLINEAR,
    precision_floor,
};
use crate::linalg::qr::GivensQr;
use crate::linalg::svd::svd_jacobi;
use crate::linalg::{Matrix3, Point2, Vector2, all_finite, normalized_det};
use crate::math::compensated::{CompensatedSum, diff_of_products};
use crate::math::{Real, c};
use crate::transform2::Homography2;

/// √2, the mean distance from the centroid after Hartley normalisation.
const SQRT_2: f64 = core::f64::consts::SQRT_2;

/// Hartley normalisation of a point set: p ↦ k·(p − c).
#[derive(Clone, Copy, Debug)]
struct Hartley<S: Real> {
    centroid: Point2<S>,
    /// √2 / mean‖pᵢ − c‖.
    scale: S,
}

impl<S: Real> Hartley<S> {
    /// # Errors
    /// [`Error::Degenerate`] for a coincident set; [`Error::NotFinite`] if k overflows.
    fn of(points: &[Point2<S>]) -> Result<Self> {
        let (mut sx, mut sy) = (CompensatedSum::new(), CompensatedSum::new());
        let mut magnitude = S::ZERO;
        for p in points {
            sx.add(p.x);
            sy.add(p.y);
            magnitude = magnitude.max(p.x.abs()).max(p.y.abs());
        }
        let n = count::<S>(points.len());
        let centroid = Point2::new(sx.value() / n, sy.value() / n);
        let mut dist = CompensatedSum::new();
        for p in points {
            dist.add((p.x - centroid.x).hypot(p.y - centroid.y));
        }
        let mean = dist.value() / n;
        if !(mean > c::<S>(COINCIDENT_FACTOR) * S::EPSILON * magnitude) {
            return Err(Error::Degenerate);
        }
        let scale = c::<S>(SQRT_2) / mean;
        if !scale.is_finite() {
            return Err(Error::NotFinite);
        }
        Ok(Self { centroid, scale })
    }

    #[inline]
    fn apply(&self, p: &Point2<S>) -> Vector2<S> {
        (p - self.centroid) * self.scale
    }
}

/// Some three of the four normalised points are collinear (HOMOG-2 minimal test).
fn any_three_collinear<S: Real>(h: &Hartley<S>, points: &[Point2<S>]) -> bool {
    let mut q = [Vector2::zeros(); 4];
    for (qi, p) in q.iter_mut().zip(points) {
        *qi = h.apply(p);
    }
    // scale² = (√2)² = 2 in normalised coordinates.
    let limit = precision_floor::<S>(MINIMAL_COLLINEAR) * S::TWO;
    const TRIPLES: [[usize; 3]; 4] = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    TRIPLES.iter().any(|&[i, j, k]| {
        let (u, v) = (q[j] - q[i], q[k] - q[i]);
        !(diff_of_products(u.x, v.y, u.y, v.x).abs() > limit)
    })
}

/// The homography minimising the algebraic error of the normalised DLT (module docs).
///
/// # Errors
/// [`Error::LengthMismatch`]; [`Error::TooFewPoints`] below 4; [`Error::NotFinite`];
/// [`Error::Degenerate`] for a coincident set, for four points of which three are collinear
/// (either side, [`crate::fit::thresholds::MINIMAL_COLLINEAR`]), for σ₈/σ₁ at or below
/// [`DLT_MIN_INVERSE_CONDITION`] (a collinear or otherwise under-determined set), or for a
/// singular normalised Hₙ ([`DLT_MIN_NORMALIZED_DET`]); both bounds raised to the precision
/// floor of `S` ([`precision_floor`]). [`Error::NotConverged`] if the SVD does not converge
/// (not observed for finite input).
///
/// ```
/// use obscura_core::fit::homography2;
/// use obscura_core::linalg::{Matrix3, Point2};
/// use obscura_core::{Homography2, Transform2};
/// let truth = Homography2::try_from_matrix(&Matrix3::new(
///     2.0_f64, 0.1, 5.0,
///     -0.2, 1.5, 3.0,
///     1e-3, 2e-3, 1.0,
/// )).unwrap();
/// let src = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0), (5.0, 3.0)]
///     .map(|(x, y)| Point2::new(x, y));
/// let dst = src.map(|p| truth.try_apply_point(&p).unwrap());
/// let fit = homography2(&src, &dst).unwrap();
/// assert!(fit.residuals.max < 1e-12);
/// assert!((fit.transform.matrix() - truth.matrix()).abs().max() < 1e-13);
/// ```
pub fn homography2<S: Real>(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<HomographyFit<S>> {
    let n = check_pairs(src, dst, 4)?;
    let (ts, td) = (Hartley::of(src)?, Hartley::of(dst)?);
    if n == 4 && (any_three_collinear(&ts, src) || any_three_collinear(&td, dst)) {
        return Err(Error::Degenerate);
    }
    let mut qr = GivensQr::<S, 9>::new();
    let (z, o) = (S::ZERO, S::ONE);
    for (p, q) in src.iter().zip(dst) {
        let (p, q) = (ts.apply(p), td.apply(q));
        qr.push_row([p.x, p.y, o, z, z, z, -q.x * p.x, -q.x * p.y, -q.x]);
        qr.push_row([z, z, z, p.x, p.y, o, -q.y * p.x, -q.y * p.y, -q.y]);
    }
    if !all_finite(qr.r()) {
        return Err(Error::NotFinite);
    }
    let svd = svd_jacobi(qr.r());
    if !svd.converged {
        return Err(Error::NotConverged);
    }
    let sigma = svd.singular_values;
    let (s1, s8, s9) = (sigma[0], sigma[7], sigma[8]);
    if !(s8 > precision_floor::<S>(DLT_MIN_INVERSE_CONDITION) * s1) {
        return Err(Error::Degenerate);
    }
    let h = svd.null_vector();
    let hn = Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
    if !(normalized_det(&hn).abs() > precision_floor::<S>(DLT_MIN_NORMALIZED_DET)) {
        return Err(Error::Degenerate);
    }
    let (ks, cs) = (ts.scale, ts.centroid);
    let t_src = Matrix3::new(ks, z, -ks * cs.x, z, ks, -ks * cs.y, z, z, o);
    let (kd, cd) = (td.scale, td.centroid);
    let t_dst_inv = Matrix3::new(o, z, kd * cd.x, z, o, kd * cd.y, z, z, kd);
    let transform =
        Homography2::try_from_matrix(&(t_dst_inv * hn * t_src)).map_err(|e| match e {
            Error::NotFinite => Error::NotFinite,
            _ => Error::Degenerate,
        })?;
    Ok(HomographyFit {
        transform,
        residuals: residuals(&transform, src, dst)?,
        inverse_condition: s8 / s1,
        residual_ratio: s9 / s1,
    })
}

/// [`homography2`] for the minimal case of four correspondences (exactly determined): the
/// same normalised DLT, with the three-of-four collinearity test on both sets.
///
/// # Errors
/// As [`homography2`].
///
/// ```
/// use obscura_core::{Error, fit::homography2_from_4};
/// use obscura_core::linalg::Point2;
/// let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Point2::new(x, y));
/// let quad = [(0.0, 0.0), (2.0, 0.0), (1.5, 1.0), (0.5, 1.0)].map(|(x, y)| Point2::new(x, y));
/// let fit = homography2_from_4(&square, &quad).unwrap();
/// assert!(fit.residuals.max < 1e-14);
/// // Three collinear source points: (0, 0), (1, 0), (2, 1e-10) (hard-cases HOMOG-2).
/// let bad = [(0.0, 0.0), (1.0, 0.0), (2.0, 1e-10), (0.0, 1.0)].map(|(x, y)| Point2::new(x, y));
/// assert_eq!(homography2_from_4(&bad, &quad).err(), Some(Error::Degenerate));
/// ```
pub fn homography2_from_4<S: Real>(
    src: &[Point2<S>; 4],
    dst: &[Point2<S>; 4],
) -> Result<HomographyFit<S>> {
    homography2(src, dst)
}
