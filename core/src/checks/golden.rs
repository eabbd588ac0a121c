//! Shared checks: group `golden` (see the module docs of [`crate::checks`]).

use crate::checks::Checker;
use crate::math::Real;

/// Runs every check of this group.
pub fn run<S: Real>(c: &mut Checker<'_>) {
    let _ = c;
}
