//! Zhang's initialisation: board-to-image homographies, closed-form intrinsics and the pose of
//! each view (Zhang 2000, "A flexible new technique for camera calibration", §3.1 and
//! Appendix C).
//!
//! **Intrinsics.** With B = K⁻ᵀK⁻¹ (symmetric, b = (B₁₁, B₁₂, B₂₂, B₁₃, B₂₃, B₃₃)), each
//! homography H = [h₁ h₂ h₃] gives the two linear constraints h₁ᵀBh₂ = 0 and
//! h₁ᵀBh₁ − h₂ᵀBh₂ = 0, rows v₁₂ᵀ and (v₁₁ − v₂₂)ᵀ of V·b = 0. Before that:
//! * pixels are normalised, x ↦ (x − c)/s with c the image centre and s = max(w, h)/2, so the
//!   entries of V are O(1) (hard-cases ZHANG-2: unnormalised, σ₅/σ₁ is only 2.8e-4 for good
//!   views), and each H is scaled to unit Frobenius norm (the rows are quadratic in H, so its
//!   sign and scale drop out: ZHANG-3);
//! * known constraints reduce b to b = P·c: skew zero (B₁₂ = 0), a fixed aspect ratio
//!   a = fy/fx (B₂₂ = B₁₁/a², with zero skew), a fixed principal point (moved to the origin,
//!   then B₁₃ = B₂₃ = 0);
//! * the columns of V·P are scaled to unit norm, and c is the right singular vector of the
//!   smallest singular value (QR of V·P, then Jacobi SVD of R: VᵀV is never formed).
//!
//! **Rank test (ZHANG-1).** Views of parallel planes (fronto-parallel, or rotated only about
//! the optical axis) share the images of the circular points and give only two independent
//! constraints in all. The null space is then more than one-dimensional: σ_{m−1}/σ₁ below
//! [`RANK_TOLERANCE`] is [`ZhangError::DegenerateViews`], never a NaN K.
//!
//! **K from B.** B is positive definite up to sign (sign fixed by B₁₁ > 0); its Cholesky factor
//! B = UᵀU (U upper triangular) is K⁻¹ up to scale, so K = U⁻¹/(U⁻¹)₃₃. A pivot that is not
//! positive (noise on nearly parallel views, ZHANG-2) is [`ZhangError::NotPositiveDefinite`].
//!
//! **Pose (HOMOG-4).** M = K⁻¹H = [m₁ m₂ m₃], λ = ±1/√(‖m₁‖‖m₂‖) with the sign that puts the
//! board in front (t_z = λ·m₃,z > 0), r₁ = λm₁, r₂ = λm₂, R = the rotation nearest to
//! [r₁ r₂ r₁×r₂] (polar factor UVᵀ; its determinant is ‖r₁×r₂‖² > 0, so UVᵀ is a rotation),
//! t = λm₃. H and −H give bit-identical poses.

use obscura_core::fit::homography2;
use obscura_core::linalg::qr::GivensQr;
use obscura_core::linalg::svd::svd_jacobi;
use obscura_core::linalg::{Matrix3, Point2, SVector, Vector3};
use obscura_core::{Rotation3, Transform2};

use super::observations::View;
use super::pose::Pose;

/// σ_{m−1}/σ₁ of the column-normalised system below which the null space of V·P is taken to
/// be more than one-dimensional (hard-cases ZHANG-1). Noise-free parallel views give ≈ 1e-16;
/// a well-posed set ≥ 1e-3.
pub const RANK_TOLERANCE: f64 = 1e-10;
/// Relative size below which a Cholesky pivot of B counts as not positive: a pivot of
/// 1e-12 of its diagonal entry is far inside the rounding of B for any K worth returning.
pub const PIVOT_TOLERANCE: f64 = 1e-12;
/// The widest aspect ratio fy/fx (and its inverse) accepted from the closed form; beyond it
/// the estimate is noise (nearly parallel views), reported as [`ZhangError::IllConditioned`].
pub const MAX_ASPECT: f64 = 10.0;

/// Why Zhang's method has no answer.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ZhangError {
    /// Fewer homographies than the constraints need.
    #[error("{found} view(s) give {rows} constraints; {needed} unknowns need {min_views} views")]
    TooFewViews {
        /// Views given.
        found: usize,
        /// Constraints (2 per view).
        rows: usize,
        /// Unknowns of B after the constraints, minus 1 (scale).
        needed: usize,
        /// Views needed.
        min_views: usize,
    },
    /// The views do not determine B: parallel planes (σ_{m−1}/σ₁ below [`RANK_TOLERANCE`]).
    #[error(
        "the views constrain the intrinsics only in {rank} independent ways \
         (σ ratio {ratio:.1e}): the boards are parallel to each other"
    )]
    DegenerateViews {
        /// σ_{m−1}/σ₁.
        ratio: f64,
        /// Numerical rank of V·P.
        rank: usize,
    },
    /// B is not positive definite (noise on nearly degenerate views).
    #[error("the closed-form B = K⁻ᵀK⁻¹ is not positive definite")]
    NotPositiveDefinite,
    /// A K came out, but an implausible one.
    #[error("the closed-form intrinsics are implausible (aspect ratio fy/fx = {aspect:.3})")]
    IllConditioned {
        /// fy/fx.
        aspect: f64,
    },
    /// A homography could not be fitted or a value overflowed.
    #[error("homography or closed form not finite")]
    NotFinite,
    /// The homography puts the board plane through the camera centre.
    #[error("the homography maps the board plane through the camera centre")]
    DegeneratePose,
}

/// Constraints known before the closed form.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZhangOptions {
    /// Estimate the skew (else B₁₂ = 0, γ = 0).
    pub free_skew: bool,
    /// A known principal point (pixels).
    pub principal_point: Option<[f64; 2]>,
    /// A known aspect ratio fy/fx (imposed only with zero skew).
    pub aspect: Option<f64>,
}

/// The closed-form intrinsics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZhangIntrinsics {
    /// (fx, fy, cx, cy, skew) in pixels.
    pub pinhole: [f64; 5],
    /// σ_{m−1}/σ₁ of the column-normalised V·P: the inverse condition of the solve (≥ 1e-3 for
    /// well-spread tilts; near [`RANK_TOLERANCE`] for nearly parallel views).
    pub inverse_condition: f64,
    /// Number of unknowns m of the reduced system.
    pub unknowns: usize,
}

/// The homography board (x, y) → pixel of a view (normalised DLT, corners of positive weight).
///
/// # Errors
/// The core's DLT errors (too few, collinear or non-finite points).
pub fn view_homography(view: &View) -> obscura_core::Result<Matrix3<f64>> {
    view_homography_fit(view).map(|(h, _)| h)
}

/// [`view_homography`] with the fit's relative residual: the RMS residual of the homography
/// divided by the RMS distance of the corners from their centroid (the board's extent in the
/// image). Lens distortion leaves a few per cent; a view whose corners are not an image of
/// the board (scrambled, another pattern) leaves tens of per cent.
///
/// # Errors
/// As [`view_homography`].
pub fn view_homography_fit(view: &View) -> obscura_core::Result<(Matrix3<f64>, f64)> {
    let (src, dst): (Vec<Point2<f64>>, Vec<Point2<f64>>) = view
        .corners
        .iter()
        .filter(|c| c.weight > 0.0)
        .map(|c| {
            (
                Point2::new(c.board_point.x, c.board_point.y),
                Point2::new(c.pixel[0], c.pixel[1]),
            )
        })
        .unzip();
    let fit = homography2(&src, &dst)?;
    let n = dst.len().max(1) as f64;
    let (mx, my) = (
        dst.iter().map(|p| p.x).sum::<f64>() / n,
        dst.iter().map(|p| p.y).sum::<f64>() / n,
    );
    let extent = (dst
        .iter()
        .map(|p| (p.x - mx).powi(2) + (p.y - my).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let relative = if extent > 0.0 {
        fit.residuals.rms / extent
    } else {
        f64::INFINITY
    };
    Ok((fit.transform.matrix(), relative))
}

/// v_ij of Zhang's paper for columns i, j of H.
fn v(h: &Matrix3<f64>, i: usize, j: usize) -> [f64; 6] {
    let (a, b) = (h.column(i), h.column(j));
    [
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[1] * b[1],
        a[2] * b[0] + a[0] * b[2],
        a[2] * b[1] + a[1] * b[2],
        a[2] * b[2],
    ]
}

/// The two constraint rows of one (normalised) homography.
fn rows_of(h: &Matrix3<f64>) -> [[f64; 6]; 2] {
    let v12 = v(h, 0, 1);
    let v11 = v(h, 0, 0);
    let v22 = v(h, 1, 1);
    let mut d = [0.0; 6];
    for (k, dk) in d.iter_mut().enumerate() {
        *dk = v11[k] - v22[k];
    }
    [v12, d]
}

/// The null vector c of (V·P) with columns normalised, as b = P·c, and σ_{m−1}/σ₁.
fn reduced_null_vector<const M: usize>(
    rows: &[[f64; 6]],
    basis: &[[f64; 6]; M],
) -> Result<([f64; 6], f64), ZhangError> {
    // Columns of V·P.
    let project = |r: &[f64; 6]| -> [f64; M] {
        let mut out = [0.0; M];
        for (o, p) in out.iter_mut().zip(basis) {
            *o = r.iter().zip(p).map(|(a, b)| a * b).sum();
        }
        out
    };
    let mut col_norm = [0.0_f64; M];
    for r in rows {
        for (n, x) in col_norm.iter_mut().zip(project(r)) {
            *n += x * x;
        }
    }
    let col_norm = col_norm.map(|n| if n > 0.0 { n.sqrt() } else { 1.0 });
    let mut qr = GivensQr::<f64, M>::new();
    for r in rows {
        let mut row = project(r);
        for (x, n) in row.iter_mut().zip(&col_norm) {
            *x /= n;
        }
        qr.push_row(row);
    }
    if !qr.r().iter().all(|x| x.is_finite()) {
        return Err(ZhangError::NotFinite);
    }
    let svd = svd_jacobi(qr.r());
    if !svd.converged {
        return Err(ZhangError::NotFinite);
    }
    let s = svd.singular_values;
    let s1 = s[0];
    let ratio = if M >= 2 && s1 > 0.0 {
        s[M - 2] / s1
    } else {
        0.0
    };
    if !(ratio >= RANK_TOLERANCE) {
        let rank = s
            .iter()
            .filter(|&&x| x > RANK_TOLERANCE * s1)
            .count()
            .min(M - 1);
        return Err(ZhangError::DegenerateViews { ratio, rank });
    }
    let y: SVector<f64, M> = svd.null_vector();
    let mut b = [0.0; 6];
    for ((p, &yk), n) in basis.iter().zip(y.iter()).zip(&col_norm) {
        for (bi, pi) in b.iter_mut().zip(p) {
            *bi += pi * yk / n;
        }
    }
    Ok((b, ratio))
}

/// Unit vector e_k of R⁶.
const fn e(k: usize) -> [f64; 6] {
    let mut v = [0.0; 6];
    v[k] = 1.0;
    v
}

/// K (fx, fy, cx, cy, skew) from b by the Cholesky factor of B.
fn k_from_b(b: [f64; 6]) -> Result<[f64; 5], ZhangError> {
    let sign = if b[0] < 0.0 { -1.0 } else { 1.0 };
    let [b11, b12, b22, b13, b23, b33] = b.map(|x| sign * x);
    let pivot = |p: f64, diag: f64| -> Result<f64, ZhangError> {
        if p > PIVOT_TOLERANCE * diag.abs() && p.is_finite() {
            Ok(p.sqrt())
        } else {
            Err(ZhangError::NotPositiveDefinite)
        }
    };
    let u11 = pivot(b11, b11)?;
    let (u12, u13) = (b12 / u11, b13 / u11);
    let u22 = pivot(b22 - u12 * u12, b22)?;
    let u23 = (b23 - u12 * u13) / u22;
    let u33 = pivot(b33 - u13 * u13 - u23 * u23, b33)?;
    let fx = u33 / u11;
    let fy = u33 / u22;
    let skew = -u12 * u33 / (u11 * u22);
    let cx = (u12 * u23 - u13 * u22) / (u11 * u22);
    let cy = -u23 / u22;
    let k = [fx, fy, cx, cy, skew];
    if !k.iter().all(|x| x.is_finite()) {
        return Err(ZhangError::NotFinite);
    }
    Ok(k)
}

/// Zhang's closed-form intrinsics from board-to-pixel homographies (module docs).
///
/// # Errors
/// [`ZhangError::TooFewViews`] when 2·views < m − 1 (m the unknowns of B after the
/// constraints: 6, 5 with zero skew, 4 with a fixed aspect too, 3 with a fixed principal point
/// and zero skew, …); [`ZhangError::DegenerateViews`] for parallel views;
/// [`ZhangError::NotPositiveDefinite`], [`ZhangError::IllConditioned`],
/// [`ZhangError::NotFinite`].
///
/// ```
/// use obscura::calibrate::zhang::{intrinsics, ZhangOptions};
/// use obscura_core::linalg::{Matrix3, Vector3};
/// use obscura_core::Rotation3;
/// // H = K·[r1 r2 t] for three tilted views of a plane.
/// let k = Matrix3::new(800.0, 0.0, 640.0, 0.0, 810.0, 480.0, 0.0, 0.0, 1.0);
/// let hs: Vec<Matrix3<f64>> = [[0.4, 0.0, 0.1], [0.0, 0.5, -0.2], [-0.3, 0.3, 0.0]]
///     .iter()
///     .map(|r| {
///         let rot = *Rotation3::exp(&Vector3::new(r[0], r[1], r[2])).matrix();
///         let mut m = rot;
///         m.set_column(2, &Vector3::new(0.1, -0.05, 1.0));
///         k * m
///     })
///     .collect();
/// let z = intrinsics(&hs, [1280, 960], &ZhangOptions::default()).unwrap();
/// assert!((z.pinhole[0] - 800.0).abs() < 1e-8 && (z.pinhole[3] - 480.0).abs() < 1e-8);
/// ```
pub fn intrinsics(
    homographies: &[Matrix3<f64>],
    image_size: [usize; 2],
    options: &ZhangOptions,
) -> Result<ZhangIntrinsics, ZhangError> {
    let c = [
        (image_size[0] as f64 - 1.0) * 0.5,
        (image_size[1] as f64 - 1.0) * 0.5,
    ];
    let s = (image_size[0].max(image_size[1]) as f64 * 0.5).max(1.0);
    // Pixel normalisation N, then (with a known principal point) the shift T moving it to 0.
    let pp_n = options
        .principal_point
        .map(|p| [(p[0] - c[0]) / s, (p[1] - c[1]) / s]);
    let shift = pp_n.unwrap_or([0.0, 0.0]);
    let n = Matrix3::new(
        1.0 / s,
        0.0,
        -c[0] / s - shift[0],
        0.0,
        1.0 / s,
        -c[1] / s - shift[1],
        0.0,
        0.0,
        1.0,
    );
    let mut rows = Vec::with_capacity(2 * homographies.len());
    for h in homographies {
        let hn = n * h;
        let norm = hn.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ZhangError::NotFinite);
        }
        rows.extend(rows_of(&(hn / norm)));
    }
    let zero_skew = !options.free_skew;
    let aspect = options.aspect.filter(|_| zero_skew);
    let pp = options.principal_point.is_some();
    let tied = |a: f64| {
        let mut v = e(0);
        v[2] = 1.0 / (a * a);
        v
    };
    let too_few = |m: usize| ZhangError::TooFewViews {
        found: homographies.len(),
        rows: rows.len(),
        needed: m - 1,
        min_views: (m - 1).div_ceil(2),
    };
    let (b, ratio, m) = match (zero_skew, aspect, pp) {
        (false, _, false) => solve(&rows, &[e(0), e(1), e(2), e(3), e(4), e(5)], too_few)?,
        (false, _, true) => solve(&rows, &[e(0), e(1), e(2), e(5)], too_few)?,
        (true, None, false) => solve(&rows, &[e(0), e(2), e(3), e(4), e(5)], too_few)?,
        (true, Some(a), false) => solve(&rows, &[tied(a), e(3), e(4), e(5)], too_few)?,
        (true, None, true) => solve(&rows, &[e(0), e(2), e(5)], too_few)?,
        (true, Some(a), true) => solve(&rows, &[tied(a), e(5)], too_few)?,
    };
    let [fx, fy, cx, cy, skew] = k_from_b(b)?;
    let aspect_ratio = fy / fx;
    if !(1.0 / MAX_ASPECT..=MAX_ASPECT).contains(&aspect_ratio) {
        return Err(ZhangError::IllConditioned {
            aspect: aspect_ratio,
        });
    }
    // K_pixel = N⁻¹·K_normalised.
    let pinhole = [
        fx * s,
        fy * s,
        (cx + shift[0]) * s + c[0],
        (cy + shift[1]) * s + c[1],
        skew * s,
    ];
    if !pinhole.iter().all(|x| x.is_finite()) {
        return Err(ZhangError::NotFinite);
    }
    Ok(ZhangIntrinsics {
        pinhole,
        inverse_condition: ratio,
        unknowns: m,
    })
}

fn solve<const M: usize>(
    rows: &[[f64; 6]],
    basis: &[[f64; 6]; M],
    too_few: impl Fn(usize) -> ZhangError,
) -> Result<([f64; 6], f64, usize), ZhangError> {
    if rows.len() + 1 < M {
        return Err(too_few(M));
    }
    let (b, ratio) = reduced_null_vector(rows, basis)?;
    Ok((b, ratio, M))
}

/// The pose of a view from its homography and K (module docs, HOMOG-4).
///
/// # Errors
/// [`ZhangError::NotFinite`] for a singular K or non-finite values;
/// [`ZhangError::DegeneratePose`] when the board plane passes through the camera centre or the
/// rotation cannot be formed.
///
/// ```
/// use obscura::calibrate::zhang::pose_from_homography;
/// use obscura_core::linalg::{Matrix3, Vector3};
/// use obscura_core::Rotation3;
/// let k = Matrix3::new(800.0, 0.0, 640.0, 0.0, 800.0, 480.0, 0.0, 0.0, 1.0);
/// let r = Rotation3::exp(&Vector3::new(0.3, -0.2, 0.1));
/// let t = Vector3::new(0.1, 0.2, 2.0);
/// let mut m = *r.matrix();
/// m.set_column(2, &t);
/// let h = k * m;
/// let a = pose_from_homography(&k, &h).unwrap();
/// let b = pose_from_homography(&k, &(-h * 1e-6)).unwrap();
/// assert!(a.rotation.angle_to(&r) < 1e-12 && (a.translation - t).amax() < 1e-12);
/// assert!(b.rotation.angle_to(&r) < 1e-12 && (b.translation - t).amax() < 1e-12);
/// ```
pub fn pose_from_homography(k: &Matrix3<f64>, h: &Matrix3<f64>) -> Result<Pose, ZhangError> {
    let k_inv = k.try_inverse().ok_or(ZhangError::NotFinite)?;
    let m = k_inv * h;
    if !m.iter().all(|x| x.is_finite()) {
        return Err(ZhangError::NotFinite);
    }
    let (m1, m2, m3): (Vector3<f64>, Vector3<f64>, Vector3<f64>) = (
        m.column(0).into_owned(),
        m.column(1).into_owned(),
        m.column(2).into_owned(),
    );
    let scale = (m1.norm() * m2.norm()).sqrt();
    if !(scale > 0.0 && scale.is_finite()) || m3.z == 0.0 {
        return Err(ZhangError::DegeneratePose);
    }
    let lambda = if m3.z > 0.0 {
        1.0 / scale
    } else {
        -1.0 / scale
    };
    let (r1, r2) = (m1 * lambda, m2 * lambda);
    let mut q = Matrix3::zeros();
    q.set_column(0, &r1);
    q.set_column(1, &r2);
    q.set_column(2, &r1.cross(&r2));
    let rotation = Rotation3::try_nearest_rotation(&q).map_err(|_| ZhangError::DegeneratePose)?;
    Ok(Pose {
        rotation,
        translation: m3 * lambda,
    })
}
