//! The exp Jacobian ∂(R(r)p)/∂r, the right Jacobian and its inverse against 50-digit
//! references (the first by numerical differentiation in mpmath, independent of the closed
//! form), for θ ∈ {0, 1e-9, 1e-4, 0.5, 2, 3, π − 1e-6, 5}.

use super::data::{JACOBIAN_F32, JACOBIAN_F64};
use super::{rel_frobenius, table, vec3};
use crate::{Checker, eps};
use obscura_core::math::Real;
use obscura_core::rotation::Rotation3;

/// Relative Frobenius error limit in units of ε: the closed forms carry no cancellation, so
/// a few ε (times the θ of |r| for the rounding of θ itself, which is ≤ 5 here).
const JACOBIAN_LIMIT: f64 = 16.0;

/// Runs the Jacobian checks.
pub(super) fn run<S: Real>(c: &mut Checker<'_>) {
    let limit = JACOBIAN_LIMIT * eps::<S>();
    for case in table::<S, _>(JACOBIAN_F64, JACOBIAN_F32) {
        let r = vec3::<S>(case.r);
        let p = vec3::<S>(case.p);
        c.le(
            case.names[0],
            rel_frobenius(&Rotation3::exp_jacobian(&r, &p), case.d_rotate),
            limit,
        );
        c.le(
            case.names[1],
            rel_frobenius(&Rotation3::right_jacobian(&r), case.jr),
            limit,
        );
        let inv = Rotation3::try_right_jacobian_inverse(&r)
            .map_or(f64::INFINITY, |m| rel_frobenius(&m, case.jr_inv));
        c.le(case.names[2], inv, limit);
    }
}
