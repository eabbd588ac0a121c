//! The safeguarded Newton solvers behind every undistortion: a 2-D Newton iteration with
//! backtracking that never leaves the valid region (OpenCV models), and a 1-D Newton iteration
//! safeguarded by bisection on a bracket (the fisheye's radial equation).
//!
//! Both stop on a *residual* test whose threshold never drops below the rounding floor of the
//! model evaluation, so the test can be met in f32 as well as in f64 (hard-cases DIST-3), and
//! both decrease their merit function monotonically, so they cannot cycle (DIST-2). A point is
//! returned only when the test is met; otherwise the caller gets [`Error::NotConverged`] or,
//! when the iteration was stopped by the boundary of the valid region,
//! [`Error::OutsideValidRegion`] (DIST-4).

use super::undistort::{UndistortOptions, Undistorted};
use crate::error::{Error, Result};
use crate::linalg::Point2;
use crate::math::{Real, c};

/// Rounding floor of the residual test, in units of ε times the *scale* of the evaluation
/// (the magnitude Σ|terms| of the model at x plus ‖J‖∞·|x|∞, the change of the model over one
/// ulp of x). A computed residual this small is at the resolution of the scalar type: no
/// further step can be trusted to improve it. Evaluations carry a few such units of rounding
/// noise, so the test is often *not* met exactly at the solution; the step test
/// ([`STEP_FLOOR_ULPS`]) and the stagnation test then end the iteration.
pub const ROUNDING_FLOOR_ULPS: f64 = 2.0;

/// Step test: once a Newton correction is below this many ulps of the iterate
/// (|s|∞ ≤ 4ε·|x|∞), the corrected point is as accurate as the precision resolves and the
/// iteration stops after taking that step (if it does not increase the residual). With
/// quadratic convergence this costs at most one step more than an ideal residual test, and it
/// is what makes the f32 result accurate to ≈ 1 ulp instead of to the tolerance of a looser
/// residual test (see the f32 error budget in the module docs).
pub const STEP_FLOOR_ULPS: f64 = 4.0;

/// When no step can reduce the residual any more (the iteration sits on the rounding noise
/// of the model), the point is accepted if its residual is within this many ε·scale; beyond
/// that the stall is reported as a failure. 64 covers evaluation errors of coefficient sets
/// whose terms cancel strongly, and is still 64·ε ≈ 1.4e-14 relative in f64.
pub const STAGNATION_FLOOR_ULPS: f64 = 64.0;

/// Sufficient-decrease (Armijo) constant of the backtracking line search on ‖F‖∞: a step of
/// length t along the Newton direction is accepted when it reduces the residual by at least a
/// fraction 10⁻⁴·t (along the Newton direction the residual falls as (1 − t)·‖F‖ to first
/// order, so every short enough step qualifies).
const ARMIJO: f64 = 1.0e-4;

/// Maximum halvings of the Newton step in one line search (t ≥ 2⁻⁴⁰ ≈ 1e-12).
const MAX_BACKTRACKS: u32 = 40;

/// A step that reduces the residual by less than this fraction is *slow*.
const SLOW_DECREASE: f64 = 1.0 / 16.0;

/// Consecutive slow steps after which either solver gives up as stalled, whatever its
/// iteration cap (for the 1-D solver: iterations that do not improve its best residual by
/// [`SLOW_DECREASE`]). Newton's method on a smooth map either converges quadratically or, next to a
/// fold or a pole, linearly with a rate well below 15/16 (measured: ≤ 15 steps in all); a run
/// of 64 steps that each gain less than 1/16 is a crawl along the region boundary or through
/// rounding noise (measured: an f32 rational model with a pole at r = 4e-11 gained nothing in
/// 10⁷ steps), which would otherwise last until a cap of up to `u32::MAX` steps. The iteration
/// then ends as at its cap (`OutsideValidRegion` against the boundary, `NotConverged`
/// otherwise); with caps up to 64 (the default is [`super::DEFAULT_MAX_ITERATIONS`]) it never
/// triggers.
const MAX_SLOW_STEPS: u32 = 64;

/// A forward model value with its Jacobian and the magnitude for the rounding floor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Evaluation<S> {
    /// distort(x).
    pub(crate) value: [S; 2],
    /// ∂distort/∂x, `jacobian[row][col]`.
    pub(crate) jacobian: [[S; 2]; 2],
    /// max over components of Σ|terms| of the evaluation (bounds its rounding error / ε).
    pub(crate) magnitude: S,
}

/// A distortion map as the 2-D solver sees it.
pub(crate) trait ForwardModel<S: Real> {
    /// Whether x is inside the (open) valid region.
    fn contains(&self, x: [S; 2]) -> bool;
    /// The model at a point inside the valid region.
    fn evaluate(&self, x: [S; 2]) -> Evaluation<S>;
}

#[inline]
fn max_abs2<S: Real>(v: [S; 2]) -> S {
    v[0].abs().max(v[1].abs())
}

/// ε·scale of an evaluation at x (see [`ROUNDING_FLOOR_ULPS`]).
#[inline]
fn rounding_scale<S: Real>(e: &Evaluation<S>, x: [S; 2]) -> S {
    let [[a, b], [cc, d]] = e.jacobian;
    let jnorm = (a.abs() + b.abs()).max(cc.abs() + d.abs());
    S::EPSILON * (e.magnitude + jnorm * max_abs2(x))
}

/// Solves distort(x) = `target` for x by Newton's method from `start` (inside the region),
/// with a backtracking line search that keeps every iterate inside the valid region and
/// decreases ‖distort(x) − target‖∞ monotonically.
///
/// # Errors
/// [`Error::OutsideValidRegion`] when the iteration stalls against the region boundary or
/// stops there at the cap (no preimage inside the region), [`Error::NotConverged`] otherwise
/// when the residual test is not met within `options.max_iterations` steps.
pub(crate) fn newton_2d<S: Real, M: ForwardModel<S>>(
    model: &M,
    target: [S; 2],
    start: [S; 2],
    options: &UndistortOptions<S>,
) -> Result<Undistorted<S>> {
    if !model.contains(start) {
        return Err(Error::OutsideValidRegion);
    }
    let tolerance = options.sanitized_tolerance();
    let floor = c::<S>(ROUNDING_FLOOR_ULPS);
    let step_floor = c::<S>(STEP_FLOOR_ULPS) * S::EPSILON;
    let stagnation = c::<S>(STAGNATION_FLOOR_ULPS);
    let armijo = c::<S>(ARMIJO);

    let mut x = start;
    let mut e = model.evaluate(x);
    let mut f = [e.value[0] - target[0], e.value[1] - target[1]];
    let mut residual = max_abs2(f);
    let mut boundary_limited = false;
    let mut iterations = 0;
    let mut slow_steps = 0;
    let slow = c::<S>(1.0 - SLOW_DECREASE);
    loop {
        let scale = rounding_scale(&e, x);
        if residual <= tolerance.max(floor * scale) {
            return Ok(done(x, iterations, residual));
        }
        if !residual.is_finite() {
            return Err(Error::NotFinite);
        }
        if iterations >= options.max_iterations {
            break;
        }
        iterations += 1;
        // Newton step s = −J⁻¹F by Cramer's rule. Inside the region det J > 0 (the region is
        // built that way); a non-positive or non-finite value means the iterate reached the
        // numerical edge of the region.
        let [[a, b], [cc, d]] = e.jacobian;
        let det = a * d - b * cc;
        if !(det > S::ZERO) || !det.is_finite() {
            return Err(Error::OutsideValidRegion);
        }
        let step = [-(d * f[0] - b * f[1]) / det, -(a * f[1] - cc * f[0]) / det];
        if !(step[0].is_finite() && step[1].is_finite()) {
            return Err(Error::OutsideValidRegion);
        }
        let small_step = max_abs2(step) <= step_floor * max_abs2(x);
        let in_noise = residual <= stagnation * scale;
        // Backtracking: halve until the trial point is inside and reduces the residual enough.
        // In the noise regime (a step at the resolution of x, or a residual already at the
        // stagnation floor) only the full step is tried: halving it cannot beat the noise.
        let mut t = S::ONE;
        let mut accepted = None;
        boundary_limited = false;
        for _ in 0..MAX_BACKTRACKS {
            let trial = [x[0] + t * step[0], x[1] + t * step[1]];
            if model.contains(trial) {
                let et = model.evaluate(trial);
                let ft = [et.value[0] - target[0], et.value[1] - target[1]];
                let rt = max_abs2(ft);
                if rt <= (S::ONE - armijo * t) * residual {
                    accepted = Some((trial, et, ft, rt));
                    break;
                }
                if small_step || in_noise {
                    break;
                }
            } else {
                boundary_limited = true;
            }
            t *= S::HALF;
        }
        match accepted {
            Some((xt, et, ft, rt)) => {
                // A long run of steps that gain almost nothing cannot lead anywhere (see
                // MAX_SLOW_STEPS): end it as the iteration cap would have.
                slow_steps = if rt > slow * residual {
                    slow_steps + 1
                } else {
                    0
                };
                x = xt;
                e = et;
                f = ft;
                residual = rt;
                if small_step {
                    // Converged to the resolution of x.
                    return Ok(done(x, iterations, residual));
                }
                if slow_steps >= MAX_SLOW_STEPS {
                    break;
                }
            }
            None => {
                // No step reduces the residual: the iterate is pressed against the region
                // boundary (the preimage, if any, lies outside), or it sits on the rounding
                // noise of the model (accept if the residual is that small), or the problem is
                // beyond the solver.
                if boundary_limited {
                    return Err(Error::OutsideValidRegion);
                }
                if residual <= tolerance.max(stagnation * scale) {
                    return Ok(done(x, iterations, residual));
                }
                return Err(Error::NotConverged);
            }
        }
    }
    Err(if boundary_limited {
        Error::OutsideValidRegion
    } else {
        Error::NotConverged
    })
}

#[inline]
fn done<S: Real>(x: [S; 2], iterations: u32, residual: S) -> Undistorted<S> {
    Undistorted {
        point: Point2::new(x[0], x[1]),
        iterations,
        residual,
    }
}

/// A scalar model value with its derivative and the magnitude for the rounding floor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Evaluation1<S> {
    /// f(θ).
    pub(crate) value: S,
    /// f′(θ).
    pub(crate) derivative: S,
    /// Σ|terms| of the evaluation of f.
    pub(crate) magnitude: S,
}

/// A converged root of the 1-D solver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Root1<S> {
    pub(crate) x: S,
    pub(crate) iterations: u32,
    pub(crate) residual: S,
}

/// Solves f(θ) = `target` for θ in the bracket [lo, hi] on which f is increasing with
/// f(lo) ≤ target ≤ f(hi): Newton steps from `start`, replaced by bisection whenever a step
/// would leave the current bracket, so the iterate can never leave [lo, hi] (never the root on
/// the far side of a fold, hard-cases FISH-2) and the bracket shrinks every step.
///
/// # Errors
/// [`Error::NotConverged`] if the residual test is not met within the cap.
pub(crate) fn bracketed_newton_1d<S: Real>(
    f: impl Fn(S) -> Evaluation1<S>,
    target: S,
    lo: S,
    hi: S,
    start: S,
    options: &UndistortOptions<S>,
) -> Result<Root1<S>> {
    let tolerance = options.sanitized_tolerance();
    let floor = c::<S>(ROUNDING_FLOOR_ULPS);
    let step_floor = c::<S>(STEP_FLOOR_ULPS) * S::EPSILON;
    let stagnation = c::<S>(STAGNATION_FLOOR_ULPS);
    let (mut lo, mut hi) = (lo, hi);
    let mut x = if start >= lo && start < hi {
        start
    } else {
        S::HALF * (lo + hi)
    };
    let mut best = Root1 {
        x,
        iterations: 0,
        residual: S::INFINITY,
    };
    let mut iterations = 0;
    let mut slow_steps = 0;
    let slow = c::<S>(1.0 - SLOW_DECREASE);
    loop {
        let e = f(x);
        let r = e.value - target;
        let ar = r.abs();
        // Iterations that do not improve the best residual by SLOW_DECREASE are slow; a run of
        // MAX_SLOW_STEPS of them ends the solve as the cap would (never with caps ≤ 64).
        slow_steps = if ar < slow * best.residual {
            0
        } else {
            slow_steps + 1
        };
        if !(ar >= best.residual) {
            best = Root1 {
                x,
                iterations,
                residual: ar,
            };
        }
        let scale = S::EPSILON * (e.magnitude + e.derivative.abs() * x.abs());
        if ar <= tolerance.max(floor * scale) {
            return Ok(Root1 {
                x,
                iterations,
                residual: ar,
            });
        }
        if iterations >= options.max_iterations || slow_steps >= MAX_SLOW_STEPS {
            return Err(Error::NotConverged);
        }
        iterations += 1;
        if r < S::ZERO {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - r / e.derivative;
        if newton > lo && newton < hi && (newton - x).abs() <= step_floor * x.abs() {
            // A correction at the resolution of θ: take it if it helps, and stop.
            let rn = (f(newton).value - target).abs();
            let (x, ar) = if rn <= ar { (newton, rn) } else { (x, ar) };
            return if ar <= tolerance.max(stagnation * scale) {
                Ok(Root1 {
                    x,
                    iterations,
                    residual: ar,
                })
            } else {
                Err(Error::NotConverged)
            };
        }
        let next = if newton > lo && newton < hi {
            newton
        } else {
            S::HALF * (lo + hi)
        };
        if !(next > lo && next < hi) {
            // The bracket holds adjacent floats: the best of them is as close as the
            // precision allows.
            return if best.residual <= tolerance.max(stagnation * scale) {
                Ok(Root1 { iterations, ..best })
            } else {
                Err(Error::NotConverged)
            };
        }
        x = next;
    }
}
