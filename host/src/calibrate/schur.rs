//! Solving the block normal equations by the Schur complement onto the intrinsics, in
//! Jacobi-scaled coordinates.
//!
//! **Scaling.** With D = diag(d_j), d_j = √(max over iterations of (JᵀJ)_jj) (Marquardt's
//! scaling, made monotone as in MINPACK so that a column cannot shrink the damping of its
//! parameter away), the scaled system A_s = D⁻¹AD⁻¹ has a unit diagonal. This is what keeps a
//! telephoto problem solvable in f64 (hard-cases LM-1: cond(JᵀJ) 5.6e15 raw, 3.2e9 scaled).
//! A parameter whose column is exactly zero gets d_j = 1 (its scaled diagonal stays 0; damping
//! alone keeps the system regular and the covariance reports it as unobservable).
//!
//! **Damped step.** (A_s + λI)x = −g_s, δ = D⁻¹x, eliminated view by view:
//!
//! ```text
//! Ṽ_k = V_k,s + λI,   Y_k = W_k,s·Ṽ_k⁻¹,
//! S   = U_s + λI − Σ_k Y_k·W_k,sᵀ,    S·x_θ = −g_θ,s + Σ_k Y_k·g_k,s,
//! x_k = Ṽ_k⁻¹·(−g_k,s − W_k,sᵀ·x_θ).
//! ```
//!
//! Each Ṽ_k (6×6) and S (n×n) is factored by Cholesky; a failed factorisation (indefinite to
//! working precision) is reported, and the solver raises λ — it never yields NaN
//! (hard-cases LM-2).

use nalgebra::{Cholesky, DMatrix, DVector, Matrix6, MatrixXx6, Vector6};

use super::problem::{NormalEquations, Step};

/// The diagonal scaling D.
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    /// d_j of the free intrinsics.
    pub intrinsics: DVector<f64>,
    /// d_j of each view's (δ, Δt).
    pub poses: Vec<Vector6<f64>>,
}

/// Why a factorisation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SolveFailure {
    /// The damped pose block of this view is not positive definite.
    #[error("the pose block of view {0} is not positive definite")]
    PoseBlock(usize),
    /// The reduced (Schur) intrinsic matrix is not positive definite.
    #[error("the reduced intrinsic matrix is not positive definite")]
    Reduced,
    /// A non-finite value appeared.
    #[error("non-finite value in the normal equations")]
    NotFinite,
}

#[inline]
fn scale_of(diag: f64) -> f64 {
    if diag > 0.0 && diag.is_finite() {
        diag.sqrt()
    } else {
        1.0
    }
}

impl Scaling {
    /// D from the diagonal of `normal`.
    #[must_use]
    pub fn new(normal: &NormalEquations) -> Self {
        Self {
            intrinsics: normal.u.diagonal().map(scale_of),
            poses: normal
                .views
                .iter()
                .map(|b| b.v.diagonal().map(scale_of))
                .collect(),
        }
    }

    /// d_j ← max(d_j, √A_jj).
    pub fn update(&mut self, normal: &NormalEquations) {
        for (d, a) in self.intrinsics.iter_mut().zip(normal.u.diagonal().iter()) {
            if *a > 0.0 && a.is_finite() {
                *d = d.max(a.sqrt());
            }
        }
        for (dv, b) in self.poses.iter_mut().zip(&normal.views) {
            for (d, a) in dv.iter_mut().zip(b.v.diagonal().iter()) {
                if *a > 0.0 && a.is_finite() {
                    *d = d.max(a.sqrt());
                }
            }
        }
    }
}

/// The scaled blocks of one view.
struct ScaledView {
    w: DMatrix<f64>,
    v: Matrix6<f64>,
    g: Vector6<f64>,
}

fn scaled_views(normal: &NormalEquations, d: &Scaling) -> Vec<ScaledView> {
    let n = normal.u.nrows();
    normal
        .views
        .iter()
        .zip(&d.poses)
        .map(|(b, dp)| ScaledView {
            w: DMatrix::from_fn(n, 6, |i, q| b.w[(i, q)] / (d.intrinsics[i] * dp[q])),
            v: Matrix6::from_fn(|p, q| b.v[(p, q)] / (dp[p] * dp[q])),
            g: Vector6::from_fn(|p, _| b.g[p] / dp[p]),
        })
        .collect()
}

/// The damped, scaled step (module docs), returned in unscaled coordinates.
///
/// # Errors
/// [`SolveFailure`] when a factorisation fails or a value is not finite.
pub fn solve_damped(
    normal: &NormalEquations,
    scaling: &Scaling,
    lambda: f64,
) -> Result<Step, SolveFailure> {
    let n = normal.u.nrows();
    let di = &scaling.intrinsics;
    let mut s = DMatrix::from_fn(n, n, |a, b| normal.u[(a, b)] / (di[a] * di[b]));
    let mut rhs = DVector::from_fn(n, |a, _| -normal.g[a] / di[a]);
    for a in 0..n {
        s[(a, a)] += lambda;
    }
    let views = scaled_views(normal, scaling);
    let mut factors = Vec::with_capacity(views.len());
    for (k, sv) in views.iter().enumerate() {
        let mut vd = sv.v;
        for p in 0..6 {
            vd[(p, p)] += lambda;
        }
        let chol = Cholesky::new(vd).ok_or(SolveFailure::PoseBlock(k))?;
        // Y = W·Ṽ⁻¹, as (Ṽ⁻¹·Wᵀ)ᵀ.
        let y = chol.solve(&sv.w.transpose()).transpose();
        s -= &y * sv.w.transpose();
        rhs += &y * sv.g;
        factors.push(chol);
    }
    if !s.iter().all(|x| x.is_finite()) || !rhs.iter().all(|x| x.is_finite()) {
        return Err(SolveFailure::NotFinite);
    }
    let x_theta = if n > 0 {
        // Symmetrise against rounding in the subtraction before factoring.
        let st = s.transpose();
        s = (s + st) * 0.5;
        Cholesky::new(s).ok_or(SolveFailure::Reduced)?.solve(&rhs)
    } else {
        DVector::zeros(0)
    };
    let mut poses = Vec::with_capacity(views.len());
    for ((sv, chol), dp) in views.iter().zip(&factors).zip(&scaling.poses) {
        let r = -sv.g - sv.w.transpose() * &x_theta;
        let x: Vector6<f64> = chol.solve(&r);
        poses.push(Vector6::from_fn(|p, _| x[p] / dp[p]));
    }
    let intrinsics = DVector::from_fn(n, |a, _| x_theta[a] / di[a]);
    if !intrinsics.iter().all(|x| x.is_finite())
        || !poses.iter().all(|p| p.iter().all(|x| x.is_finite()))
    {
        return Err(SolveFailure::NotFinite);
    }
    Ok(Step { intrinsics, poses })
}

/// The undamped system reduced onto the intrinsics, in scaled coordinates: S_s, with the
/// pieces the covariance needs (per view: Ṽ_k⁻¹ and Y_k = W_k,s·V_k,s⁻¹).
pub struct Reduced {
    /// S_s = U_s − Σ W_k,s·V_k,s⁻¹·W_k,sᵀ (n×n, symmetric).
    pub s: DMatrix<f64>,
    /// V_k,s⁻¹ per view.
    pub v_inv: Vec<Matrix6<f64>>,
    /// Y_k = W_k,s·V_k,s⁻¹ per view (n×6).
    pub y: Vec<MatrixXx6<f64>>,
}

/// The undamped reduced system (for the covariance and the rank analysis).
///
/// # Errors
/// [`SolveFailure::PoseBlock`] when a view's pose is not determined by its corners (its
/// V_k is singular); [`SolveFailure::NotFinite`].
pub fn reduce_undamped(
    normal: &NormalEquations,
    scaling: &Scaling,
) -> Result<Reduced, SolveFailure> {
    let n = normal.u.nrows();
    let di = &scaling.intrinsics;
    let mut s = DMatrix::from_fn(n, n, |a, b| normal.u[(a, b)] / (di[a] * di[b]));
    let views = scaled_views(normal, scaling);
    let mut v_inv = Vec::with_capacity(views.len());
    let mut ys = Vec::with_capacity(views.len());
    for (k, sv) in views.iter().enumerate() {
        let chol = Cholesky::new(sv.v).ok_or(SolveFailure::PoseBlock(k))?;
        let vi = chol.inverse();
        let y = &sv.w * vi;
        s -= &y * sv.w.transpose();
        v_inv.push(vi);
        ys.push(y);
    }
    let st = s.transpose();
    s = (s + st) * 0.5;
    if !s.iter().all(|x| x.is_finite()) {
        return Err(SolveFailure::NotFinite);
    }
    Ok(Reduced { s, v_inv, y: ys })
}
