//! The calibration least-squares problem: residuals of every corner and the normal equations
//! in the block form the solver exploits.
//!
//! For corner c of view k with weight w, the residual is e = √w·(π(K, D, R_k·P_c + t_k) − u_c)
//! (pixels). The unknowns are the free intrinsics θ (see [`Layout`]) and, per view, a local
//! rotation step δ_k (R_k ← R_k·exp(δ_k)) and a translation step Δt_k. The Jacobian has one
//! dense block column for θ and one 6-column block per view, so
//!
//! ```text
//! JᵀJ = ⎡ U    W₁  …  W_n ⎤     U = Σ J_θᵀJ_θ (n×n),  W_k = Σ_{c∈k} J_θᵀJ_k (n×6),
//!       ⎢ W₁ᵀ  V₁         ⎥     V_k = Σ_{c∈k} J_kᵀJ_k (6×6),
//!       ⎣ W_nᵀ       V_n  ⎦     g = Jᵀe (the half-gradient of the cost Σ‖e‖²).
//! ```
//!
//! Pose columns come from the core's ∂u/∂P_c: ∂u/∂δ = ∂u/∂P_c·(−R·\[P\]ₓ) (row-wise −(Rᵀa)×P), and
//! ∂u/∂t = ∂u/∂P_c; intrinsic columns from ∂u/∂(fx, fy, cx, cy, s) and ∂u/∂k through the layout.

use std::marker::PhantomData;

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};
use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Point3, Vector3};
use obscura_core::{Error, Pinhole};

use super::lens::CalibrationLens;
use super::observations::{CornerObservation, Observations};
use super::params::{Layout, MAX_INTRINSICS, N_PINHOLE};
use super::pose::Pose;

/// Rounding allowance per pixel coordinate, in units of ε·|u|: a residual below 4 ulps of
/// the pixel value is rounding noise of the projection (fx·x_d + cx and the chain before it).
pub const FLOOR_ULPS: f64 = 4.0;

/// The solver's variables: the raw intrinsic vector (see [`Layout`]) and one pose per view.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// `[fx, fy, cx, cy, skew, d₁ … d_N]`.
    pub intrinsics: Vec<f64>,
    /// camera_from_board of each view.
    pub poses: Vec<Pose>,
}

/// A step in the solver's coordinates: free intrinsics (layout order) and (δ, Δt) per view.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Free intrinsic step.
    pub intrinsics: DVector<f64>,
    /// Per view: (δ₀, δ₁, δ₂, Δt₀, Δt₁, Δt₂).
    pub poses: Vec<Vector6<f64>>,
}

/// One view's blocks of the normal equations.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewBlock {
    /// W_k (n×6).
    pub w: DMatrix<f64>,
    /// V_k (6×6).
    pub v: Matrix6<f64>,
    /// The view's part of g.
    pub g: Vector6<f64>,
    /// Σ‖e‖² over the view.
    pub cost: f64,
    /// Corners with positive weight.
    pub count: usize,
}

/// JᵀJ and Jᵀe in block form, with the cost Σ‖e‖².
#[derive(Clone, Debug, PartialEq)]
pub struct NormalEquations {
    /// U (n×n).
    pub u: DMatrix<f64>,
    /// The intrinsic part of g.
    pub g: DVector<f64>,
    /// One block per view.
    pub views: Vec<ViewBlock>,
    /// Σ w‖π − u‖² (px²).
    pub cost: f64,
    /// Number of scalar residuals (2 per corner with positive weight).
    pub residuals: usize,
    /// The cost at which residuals are rounding noise ([`FLOOR_ULPS`]).
    pub floor: f64,
    /// The weighted residuals √w·e, two per corner of positive weight, in view and corner
    /// order (for an accurate cost difference between two states).
    pub residual_vector: Vec<f64>,
}

impl NormalEquations {
    /// F(self) − F(other) computed term by term as Σ(eᵢ − e′ᵢ)(eᵢ + e′ᵢ): accurate to the
    /// rounding of the individual residuals, not of the two sums (which would lose the
    /// decrease below ≈ m·ε·F, m the number of terms). Falls back to the difference of the
    /// costs when the residual sets differ.
    #[must_use]
    pub fn cost_decrease_to(&self, other: &Self) -> f64 {
        if self.residual_vector.len() != other.residual_vector.len() {
            return self.cost - other.cost;
        }
        self.residual_vector
            .iter()
            .zip(&other.residual_vector)
            .map(|(a, b)| (a - b) * (a + b))
            .sum()
    }
}

/// A corner that could not be projected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProjectionFailure {
    /// The view.
    pub view: usize,
    /// The corner's board index (`usize::MAX` when the camera itself is invalid).
    pub corner: usize,
    /// The core's reason.
    pub error: Error,
}

/// The problem for lens type `L` with `N` coefficients.
#[derive(Clone, Debug)]
pub struct Problem<'a, L, const N: usize> {
    /// The data.
    pub obs: &'a Observations,
    /// The free parameters.
    pub layout: Layout,
    lens: PhantomData<L>,
}

impl<'a, L: CalibrationLens<N>, const N: usize> Problem<'a, L, N> {
    /// The problem of fitting `obs` with the free parameters of `layout`.
    #[must_use]
    pub fn new(obs: &'a Observations, layout: Layout) -> Self {
        Self {
            obs,
            layout,
            lens: PhantomData,
        }
    }

    /// The camera of a raw intrinsic vector.
    ///
    /// # Errors
    /// The core's error for invalid intrinsics (fx ≤ 0, …) or coefficients.
    pub fn camera(&self, intrinsics: &[f64]) -> Result<Camera<f64, L>, Error> {
        let p = |i: usize| intrinsics.get(i).copied().unwrap_or(f64::NAN);
        let pinhole = Pinhole::try_new(p(0), p(1), p(2), p(3), p(4))?;
        let mut k = [0.0; N];
        for (i, ki) in k.iter_mut().enumerate() {
            *ki = p(N_PINHOLE + i);
        }
        Ok(Camera::new(pinhole, L::from_coefficients(k)?))
    }

    fn failure(view: usize, corner: usize, error: Error) -> ProjectionFailure {
        ProjectionFailure {
            view,
            corner,
            error,
        }
    }

    /// The unweighted residual π − u of one corner.
    ///
    /// # Errors
    /// The core's projection error.
    #[inline]
    pub fn residual(
        camera: &Camera<f64, L>,
        pose: &Pose,
        corner: &CornerObservation,
    ) -> Result<[f64; 2], Error> {
        let p = camera.project(&pose.transform(&corner.board_point))?;
        Ok([p.x - corner.pixel[0], p.y - corner.pixel[1]])
    }

    /// The unweighted residuals of every corner of every view (weight 0 included), at `state`.
    ///
    /// # Errors
    /// [`ProjectionFailure`] for the first corner that cannot be projected.
    pub fn all_residuals(&self, state: &State) -> Result<Vec<Vec<[f64; 2]>>, ProjectionFailure> {
        let camera = self
            .camera(&state.intrinsics)
            .map_err(|e| Self::failure(0, usize::MAX, e))?;
        self.obs
            .views
            .iter()
            .zip(&state.poses)
            .enumerate()
            .map(|(k, (view, pose))| {
                view.corners
                    .iter()
                    .map(|c| {
                        Self::residual(&camera, pose, c).map_err(|e| Self::failure(k, c.index, e))
                    })
                    .collect()
            })
            .collect()
    }

    /// [`Self::all_residuals`] without stopping at a corner that cannot be projected: `None`
    /// for that corner (every corner, weight 0 included), and `None` overall only for an
    /// invalid camera.
    #[must_use]
    pub fn all_residuals_lenient(&self, state: &State) -> Option<Vec<Vec<Option<[f64; 2]>>>> {
        let camera = self.camera(&state.intrinsics).ok()?;
        Some(
            self.obs
                .views
                .iter()
                .zip(&state.poses)
                .map(|(view, pose)| {
                    view.corners
                        .iter()
                        .map(|c| Self::residual(&camera, pose, c).ok())
                        .collect()
                })
                .collect(),
        )
    }

    /// The cost Σ w‖π − u‖² at `state`.
    ///
    /// # Errors
    /// [`ProjectionFailure`] for the first corner of positive weight that cannot be projected.
    pub fn cost(&self, state: &State) -> Result<f64, ProjectionFailure> {
        let camera = self
            .camera(&state.intrinsics)
            .map_err(|e| Self::failure(0, usize::MAX, e))?;
        let mut cost = 0.0;
        for (k, (view, pose)) in self.obs.views.iter().zip(&state.poses).enumerate() {
            for c in view.corners.iter().filter(|c| c.weight > 0.0) {
                let e =
                    Self::residual(&camera, pose, c).map_err(|e| Self::failure(k, c.index, e))?;
                cost += c.weight * (e[0] * e[0] + e[1] * e[1]);
            }
        }
        Ok(cost)
    }

    /// The normal equations at `state` (module docs).
    ///
    /// # Errors
    /// [`ProjectionFailure`] for the first corner of positive weight that cannot be projected
    /// (behind the camera, outside the lens model's valid region) or an invalid camera.
    pub fn linearize(&self, state: &State) -> Result<NormalEquations, ProjectionFailure> {
        let camera = self
            .camera(&state.intrinsics)
            .map_err(|e| Self::failure(0, usize::MAX, e))?;
        let n = self.layout.n_free();
        let mut u = vec![0.0; n * n];
        let mut g = vec![0.0; n];
        let mut views = Vec::with_capacity(self.obs.views.len());
        let mut residual_vector = Vec::with_capacity(2 * self.obs.n_used());
        let (mut cost, mut residuals, mut floor) = (0.0, 0usize, 0.0);
        let mut ji = [[0.0_f64; MAX_INTRINSICS]; 2];
        for (k, (view, pose)) in self.obs.views.iter().zip(&state.poses).enumerate() {
            let mut w = vec![0.0; n * 6];
            let mut v = [[0.0_f64; 6]; 6];
            let mut gk = [0.0_f64; 6];
            let (mut view_cost, mut count) = (0.0, 0usize);
            let r = state_rotation(pose);
            for c in view.corners.iter().filter(|c| c.weight > 0.0) {
                let pc = pose.transform(&c.board_point);
                let j = camera
                    .project_with_jacobians::<N>(&pc)
                    .map_err(|e| Self::failure(k, c.index, e))?;
                let sw = c.weight.sqrt();
                let e = [sw * (j.pixel.x - c.pixel[0]), sw * (j.pixel.y - c.pixel[1])];
                let mut jp = [[0.0_f64; 6]; 2];
                for row in 0..2 {
                    // a = (∂u/∂P_c)_row · R; ∂u/∂δ = −a × P; ∂u/∂t = (∂u/∂P_c)_row.
                    let d = Vector3::new(
                        j.d_point[(row, 0)],
                        j.d_point[(row, 1)],
                        j.d_point[(row, 2)],
                    );
                    let a = r.transpose() * d;
                    let dr = -a.cross(&c.board_point.coords);
                    jp[row] = [
                        sw * dr.x,
                        sw * dr.y,
                        sw * dr.z,
                        sw * d.x,
                        sw * d.y,
                        sw * d.z,
                    ];
                    let mut pin = [0.0; N_PINHOLE];
                    for (q, pq) in pin.iter_mut().enumerate() {
                        *pq = sw * j.d_pinhole[(row, q)];
                    }
                    let mut dist = [0.0; N];
                    for (q, dq) in dist.iter_mut().enumerate() {
                        *dq = sw * j.d_distortion[(row, q)];
                    }
                    self.layout.jacobian_row(&pin, &dist, &mut ji[row]);
                }
                // Both rows at once: U += J₀ᵀJ₀ + J₁ᵀJ₁ (upper triangle), W += J_θᵀJ_k, V, g.
                let (j0, j1) = (&ji[0][..n], &ji[1][..n]);
                let (p0, p1) = (&jp[0], &jp[1]);
                for (a, (&a0, &a1)) in j0.iter().zip(j1).enumerate() {
                    let row_u = &mut u[a * n + a..(a + 1) * n];
                    for ((ub, &b0), &b1) in row_u.iter_mut().zip(&j0[a..]).zip(&j1[a..]) {
                        *ub += a0 * b0 + a1 * b1;
                    }
                    let row_w = &mut w[a * 6..(a + 1) * 6];
                    for ((wq, &q0), &q1) in row_w.iter_mut().zip(p0).zip(p1) {
                        *wq += a0 * q0 + a1 * q1;
                    }
                    g[a] += a0 * e[0] + a1 * e[1];
                }
                for p in 0..6 {
                    let (c0, c1) = (p0[p], p1[p]);
                    for q in p..6 {
                        v[p][q] += c0 * p0[q] + c1 * p1[q];
                    }
                    gk[p] += c0 * e[0] + c1 * e[1];
                }
                view_cost += e[0] * e[0] + e[1] * e[1];
                residual_vector.extend_from_slice(&e);
                let ulp = FLOOR_ULPS * f64::EPSILON;
                floor += c.weight
                    * ((ulp * c.pixel[0].abs()).powi(2) + (ulp * c.pixel[1].abs()).powi(2));
                count += 1;
            }
            cost += view_cost;
            residuals += 2 * count;
            let vm = Matrix6::from_fn(|p, q| if p <= q { v[p][q] } else { v[q][p] });
            views.push(ViewBlock {
                w: DMatrix::from_row_slice(n, 6, &w),
                v: vm,
                g: Vector6::from_column_slice(&gk),
                cost: view_cost,
                count,
            });
        }
        let u = DMatrix::from_fn(
            n,
            n,
            |a, b| {
                if a <= b { u[a * n + b] } else { u[b * n + a] }
            },
        );
        Ok(NormalEquations {
            u,
            g: DVector::from_vec(g),
            views,
            cost,
            residuals,
            floor,
            residual_vector,
        })
    }

    /// `state` moved by `step` (intrinsics through the layout, poses multiplicatively).
    #[must_use]
    pub fn apply(&self, state: &State, step: &Step) -> State {
        let mut intrinsics = state.intrinsics.clone();
        self.layout
            .apply(&mut intrinsics, step.intrinsics.as_slice());
        let poses = state
            .poses
            .iter()
            .zip(&step.poses)
            .map(|(p, d)| {
                p.updated(
                    &Vector3::new(d[0], d[1], d[2]),
                    &Vector3::new(d[3], d[4], d[5]),
                )
            })
            .collect();
        State { intrinsics, poses }
    }
}

#[inline]
fn state_rotation(pose: &Pose) -> nalgebra::Matrix3<f64> {
    *pose.rotation.matrix()
}

/// The board point of a corner in the camera frame (for reports).
#[must_use]
pub fn camera_point(pose: &Pose, corner: &CornerObservation) -> Point3<f64> {
    pose.transform(&corner.board_point)
}
