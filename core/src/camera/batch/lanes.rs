//! Structure-of-arrays lanes: the batch kernels work on [`LANES`] points at a time, each
//! quantity an array `[S; LANES]`, every operation a loop over the lanes with no branch, so
//! LLVM turns each loop into vector instructions (2 f64 per SSE2 register, 4 per AVX, 8 per
//! AVX-512).

use crate::math::Real;

/// Points per chunk of the vectorised loops. 16 fills two AVX-512 registers of f64 (four AVX,
/// eight SSE2) per quantity, so every step of a chunk is at least two independent vector
/// operations, which the out-of-order core overlaps: the Newton iterations are long dependency
/// chains, and with 8 lanes (one AVX-512 register) the kb4 undistortion ran 1.6× and the
/// opencv5 one 1.45× slower at AVX-512 on the development machine (AVX2 and SSE2 no slower with
/// 16).
pub const LANES: usize = 16;

/// One quantity for every lane of a chunk.
pub type Lane<S> = [S; LANES];

/// A per-lane flag.
pub type Mask = [bool; LANES];

/// The lane array with every element `v`.
#[inline(always)]
pub(crate) fn splat<S: Real>(v: S) -> Lane<S> {
    [v; LANES]
}

/// `if m { a } else { b }` lane by lane (compiles to a blend, not a branch).
#[inline(always)]
pub(crate) fn select<S: Real>(m: &Mask, a: &Lane<S>, b: &Lane<S>) -> Lane<S> {
    let mut r = *b;
    for i in 0..LANES {
        r[i] = if m[i] { a[i] } else { b[i] };
    }
    r
}

/// Whether every lane is set (one branch per chunk).
#[inline(always)]
pub(crate) fn all(m: &Mask) -> bool {
    m.iter().fold(true, |a, &b| a & b)
}
