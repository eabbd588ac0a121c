//! Levenberg–Marquardt over the intrinsics and all poses, on the block structure of
//! [`super::problem`] with the Schur-complement solve of [`super::schur`].
//!
//! One iteration, at cost F = Σ‖e‖² with half-gradient g and JᵀJ = A:
//! 1. solve (A_s + λI)x = −g_s in Jacobi-scaled coordinates (δ = D⁻¹x); a failed Cholesky
//!    multiplies λ by ν (ν doubles) and retries;
//! 2. the predicted decrease of the linear model is L = −gᵀδ + λ‖Dδ‖² (≥ 0, exact for the
//!    solved system), the actual one ΔF = F − F(x ⊕ δ), summed term by term as
//!    Σ(eᵢ − e′ᵢ)(eᵢ + e′ᵢ) so that it stays accurate when it is far below the rounding of F
//!    itself (otherwise the last steps are accepted or rejected by rounding noise); a step
//!    whose corners cannot all be projected (behind the camera, outside the lens's valid
//!    region) counts as a failure;
//! 3. ρ = ΔF/L > 0 accepts the step, and λ ← λ·max(1/3, 1 − (2ρ − 1)³), ν = 2 (Nielsen 1999);
//!    otherwise λ ← λ·ν, ν ← 2ν. λ stays in [[`LAMBDA_MIN`], [`LAMBDA_MAX`]] (LM-4).
//!
//! Rotations are updated multiplicatively, R ← R·exp(δ) (LM-3), so a pose near θ = π moves
//! exactly like one near 0.
//!
//! Termination ([`LmStatus`]), tested in this order:
//! * **ZeroResidual**: F ≤ the rounding floor (4 ulps per pixel coordinate) — also at the
//!   start, so a zero-residual problem returns after 0 iterations (LM-4);
//! * **SmallStep**: an accepted step moved no residual by more than [`STEP_TOLERANCE`]·‖e‖
//!   through any single parameter (max_j |d_j·δ_j| ≤ tol·√F): the parameters are converged
//!   far below their statistical uncertainty (their σ is ≥ ‖e‖/(d_j·√m));
//! * **SmallDecrease**: the damped step predicts a decrease L ≤ [`COST_TOLERANCE`]·F and so
//!   does the undamped Gauss–Newton step (λ = [`LAMBDA_MIN`]), L_GN = −gᵀδ_GN ≤ tol·F. As
//!   L_GN = δᵀJᵀJδ is σ² times the squared Mahalanobis length of the remaining step, with
//!   σ² = F/(m − p), the parameters are then within √(tol·(m − p)) standard deviations of the
//!   minimum (≈ 4e-5 σ for 1300 degrees of freedom) — a coordinate-free test, reached before
//!   the cost stops resolving the steps. That last Gauss–Newton step is then taken without a
//!   cost test (its decrease is below the cost's rounding, ≈ 1e-14·F; it is skipped if it
//!   would move a residual by more than [`POLISH_MAX_STEP`]·‖e‖), which puts the parameters
//!   at the minimum up to second-order terms and the rounding of the gradient (measured
//!   ≈ 1e-7 σ in weakly determined directions);
//! * **PrecisionLimit**: a negligible step (as for SmallStep) that does not decrease the cost,
//!   or λ at [`LAMBDA_MAX`] without an acceptable step: the cost cannot be decreased in
//!   floating point; the last accepted state is returned;
//! * **MaxIterations**: the iteration cap.

use super::problem::{NormalEquations, ProjectionFailure, State, Step};
use super::schur::{Scaling, solve_damped};

/// Smallest damping (LM-4).
pub const LAMBDA_MIN: f64 = 1e-15;
/// Largest damping (LM-4): at 1e15 a unit-diagonal system's step is ≤ 1e-15 of the gradient.
pub const LAMBDA_MAX: f64 = 1e15;
/// Initial damping, relative to the unit diagonal of the scaled system (Marquardt's τ).
pub const LAMBDA_INITIAL: f64 = 1e-3;
/// Step test: max_j |d_j δ_j| ≤ 1e-10·‖e‖.
pub const STEP_TOLERANCE: f64 = 1e-10;
/// Predicted-decrease test: L ≤ 1e-12·F (module docs): above the resolution of the cost
/// (≈ 1e-14·F, the rounding of the residuals), so the test is reachable, and at most
/// √(1e-12·(m − p)) ≈ 4e-5 standard deviations from the minimum before the final step.
pub const COST_TOLERANCE: f64 = 1e-12;
/// The final Gauss–Newton step is applied only if it moves no residual by more than 1e-2·‖e‖
/// through one parameter: a longer step in a direction the cost does not see (a
/// rank-deficient problem) is not taken.
pub const POLISH_MAX_STEP: f64 = 1e-2;
/// The final step is kept if the cost does not grow by more than 1e-12 relative (rounding).
pub const POLISH_COST_SLACK: f64 = 1e-12;
/// Default iteration cap.
pub const DEFAULT_MAX_ITERATIONS: usize = 200;

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LmStatus {
    /// The cost is at the rounding floor.
    ZeroResidual,
    /// The last step was negligible.
    SmallStep,
    /// The last decrease was negligible.
    SmallDecrease,
    /// No step decreases the cost any further in floating point.
    PrecisionLimit,
    /// The iteration cap was reached.
    MaxIterations,
}

impl LmStatus {
    /// Whether the status means convergence (every status but `MaxIterations`).
    #[must_use]
    pub fn converged(self) -> bool {
        !matches!(self, Self::MaxIterations)
    }

    /// A stable lower-case name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::ZeroResidual => "zero_residual",
            Self::SmallStep => "small_step",
            Self::SmallDecrease => "small_decrease",
            Self::PrecisionLimit => "precision_limit",
            Self::MaxIterations => "max_iterations",
        }
    }
}

/// Options of the iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmOptions {
    /// Iteration cap (accepted or not).
    pub max_iterations: usize,
    /// Initial λ.
    pub initial_lambda: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            max_iterations: DEFAULT_MAX_ITERATIONS,
            initial_lambda: LAMBDA_INITIAL,
        }
    }
}

/// What the iteration did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmReport {
    /// Why it stopped.
    pub status: LmStatus,
    /// Iterations (each solves the damped system at least once).
    pub iterations: usize,
    /// Steps rejected (cost increase, unprojectable corners or failed factorisations).
    pub rejected: usize,
    /// Failed Cholesky factorisations among them.
    pub factorization_failures: usize,
    /// Cost at the start (px²).
    pub initial_cost: f64,
    /// Cost at the end (px²).
    pub final_cost: f64,
    /// λ at the end.
    pub lambda: f64,
}

/// One iteration's summary, for progress output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmProgress {
    /// Iteration number (1-based).
    pub iteration: usize,
    /// Cost after the iteration.
    pub cost: f64,
    /// λ after the iteration.
    pub lambda: f64,
    /// Whether the step was accepted.
    pub accepted: bool,
    /// max_j |d_j δ_j|/‖e‖ of the step tried (the quantity of the SmallStep test; `NaN` when
    /// the damped system could not be factored).
    pub relative_step: f64,
}

/// A least-squares problem with the block structure the solver exploits.
pub trait BlockLeastSquares {
    /// The normal equations at `state`.
    ///
    /// # Errors
    /// [`ProjectionFailure`] when `state` cannot be evaluated.
    fn linearize(&self, state: &State) -> Result<NormalEquations, ProjectionFailure>;
    /// `state` moved by `step`.
    fn apply(&self, state: &State, step: &Step) -> State;
}

impl<L: super::lens::CalibrationLens<N>, const N: usize> BlockLeastSquares
    for super::problem::Problem<'_, L, N>
{
    fn linearize(&self, state: &State) -> Result<NormalEquations, ProjectionFailure> {
        super::problem::Problem::linearize(self, state)
    }
    fn apply(&self, state: &State, step: &Step) -> State {
        super::problem::Problem::apply(self, state, step)
    }
}

/// The result: the final state, its normal equations (undamped, for the covariance) and the
/// report.
#[derive(Clone, Debug)]
pub struct LmOutcome {
    /// The final state.
    pub state: State,
    /// The normal equations at it.
    pub normal: NormalEquations,
    /// The report.
    pub report: LmReport,
}

/// −gᵀδ + λ‖Dδ‖²: the decrease predicted by the linear model for the step δ solving the
/// damped system.
fn predicted_decrease(
    normal: &NormalEquations,
    scaling: &Scaling,
    step: &Step,
    lambda: f64,
) -> f64 {
    let mut gd = normal.g.dot(&step.intrinsics);
    let mut dd = step
        .intrinsics
        .iter()
        .zip(scaling.intrinsics.iter())
        .map(|(x, d)| (x * d) * (x * d))
        .sum::<f64>();
    for ((b, s), dp) in normal.views.iter().zip(&step.poses).zip(&scaling.poses) {
        gd += b.g.dot(s);
        dd += s
            .iter()
            .zip(dp.iter())
            .map(|(x, d)| (x * d) * (x * d))
            .sum::<f64>();
    }
    -gd + lambda * dd
}

/// The (practically) undamped step, λ = [`LAMBDA_MIN`], and −gᵀδ_GN, the decrease the
/// Gauss–Newton model predicts for it (σ² times the squared Mahalanobis length of the step).
fn gauss_newton_step(normal: &NormalEquations, scaling: &Scaling) -> Option<(Step, f64)> {
    let step = solve_damped(normal, scaling, LAMBDA_MIN).ok()?;
    let predicted = predicted_decrease(normal, scaling, &step, LAMBDA_MIN);
    Some((step, predicted))
}

/// max_j |d_j δ_j|.
fn scaled_step_max(scaling: &Scaling, step: &Step) -> f64 {
    let mut m = step
        .intrinsics
        .iter()
        .zip(scaling.intrinsics.iter())
        .map(|(x, d)| (x * d).abs())
        .fold(0.0, f64::max);
    for (s, dp) in step.poses.iter().zip(&scaling.poses) {
        m = s
            .iter()
            .zip(dp.iter())
            .map(|(x, d)| (x * d).abs())
            .fold(m, f64::max);
    }
    m
}

/// Runs Levenberg–Marquardt from `initial` (module docs).
///
/// # Errors
/// [`ProjectionFailure`] if the initial state cannot be evaluated (later failures are
/// rejected steps).
pub fn levenberg_marquardt<P: BlockLeastSquares>(
    problem: &P,
    initial: State,
    options: &LmOptions,
    mut progress: impl FnMut(&LmProgress),
) -> Result<LmOutcome, ProjectionFailure> {
    let mut state = initial;
    let mut normal = problem.linearize(&state)?;
    let initial_cost = normal.cost;
    let mut scaling = Scaling::new(&normal);
    let mut lambda = options.initial_lambda.clamp(LAMBDA_MIN, LAMBDA_MAX);
    let mut nu = 2.0;
    let (mut rejected, mut factorization_failures) = (0, 0);
    let mut iterations = 0;
    let finish = |status, state, normal: NormalEquations, iterations, rejected, ff, lambda| {
        let final_cost = normal.cost;
        LmOutcome {
            state,
            normal,
            report: LmReport {
                status,
                iterations,
                rejected,
                factorization_failures: ff,
                initial_cost,
                final_cost,
                lambda,
            },
        }
    };
    if normal.cost <= normal.floor {
        return Ok(finish(
            LmStatus::ZeroResidual,
            state,
            normal,
            0,
            0,
            0,
            lambda,
        ));
    }
    while iterations < options.max_iterations {
        iterations += 1;
        let raise = |lambda: &mut f64, nu: &mut f64| {
            *lambda = (*lambda * *nu).min(LAMBDA_MAX);
            *nu *= 2.0;
        };
        let step = match solve_damped(&normal, &scaling, lambda) {
            Ok(s) => s,
            Err(_) => {
                factorization_failures += 1;
                rejected += 1;
                if lambda >= LAMBDA_MAX {
                    return Ok(finish(
                        LmStatus::PrecisionLimit,
                        state,
                        normal,
                        iterations,
                        rejected,
                        factorization_failures,
                        lambda,
                    ));
                }
                raise(&mut lambda, &mut nu);
                progress(&LmProgress {
                    iteration: iterations,
                    cost: normal.cost,
                    lambda,
                    accepted: false,
                    relative_step: f64::NAN,
                });
                continue;
            }
        };
        let predicted = predicted_decrease(&normal, &scaling, &step, lambda);
        if predicted <= COST_TOLERANCE * normal.cost
            && let Some((gn, predicted_gn)) = gauss_newton_step(&normal, &scaling)
            && predicted_gn <= COST_TOLERANCE * normal.cost
            && scaled_step_max(&scaling, &gn) <= POLISH_MAX_STEP * normal.cost.sqrt()
        {
            // Polish: the step is below what the cost can verify; the quadratic model is
            // exact to second order in it.
            let trial = problem.apply(&state, &gn);
            if let Ok(new) = problem.linearize(&trial)
                && new.cost <= normal.cost * (1.0 + POLISH_COST_SLACK)
            {
                state = trial;
                normal = new;
            }
            return Ok(finish(
                LmStatus::SmallDecrease,
                state,
                normal,
                iterations,
                rejected,
                factorization_failures,
                lambda,
            ));
        }
        let relative_step = scaled_step_max(&scaling, &step) / normal.cost.sqrt();
        let small_step = relative_step <= STEP_TOLERANCE;
        let trial = problem.apply(&state, &step);
        let evaluated = problem.linearize(&trial).ok();
        let accepted = match evaluated {
            Some(new) if new.cost.is_finite() && predicted > 0.0 => {
                let actual = normal.cost_decrease_to(&new);
                let rho = actual / predicted;
                if rho > 0.0 {
                    lambda = (lambda * (1.0 / 3.0_f64).max(1.0 - (2.0 * rho - 1.0).powi(3)))
                        .clamp(LAMBDA_MIN, LAMBDA_MAX);
                    nu = 2.0;
                    state = trial;
                    normal = new;
                    scaling.update(&normal);
                    progress(&LmProgress {
                        iteration: iterations,
                        cost: normal.cost,
                        lambda,
                        accepted: true,
                        relative_step,
                    });
                    let status = if normal.cost <= normal.floor {
                        Some(LmStatus::ZeroResidual)
                    } else if small_step {
                        Some(LmStatus::SmallStep)
                    } else {
                        None
                    };
                    if let Some(status) = status {
                        return Ok(finish(
                            status,
                            state,
                            normal,
                            iterations,
                            rejected,
                            factorization_failures,
                            lambda,
                        ));
                    }
                    true
                } else {
                    false
                }
            }
            _ => false,
        };
        if !accepted {
            rejected += 1;
            // A negligible step that does not decrease the cost: rounding noise.
            if lambda >= LAMBDA_MAX || small_step {
                return Ok(finish(
                    LmStatus::PrecisionLimit,
                    state,
                    normal,
                    iterations,
                    rejected,
                    factorization_failures,
                    lambda,
                ));
            }
            raise(&mut lambda, &mut nu);
            progress(&LmProgress {
                iteration: iterations,
                cost: normal.cost,
                lambda,
                accepted: false,
                relative_step,
            });
        }
    }
    Ok(finish(
        LmStatus::MaxIterations,
        state,
        normal,
        iterations,
        rejected,
        factorization_failures,
        lambda,
    ))
}
