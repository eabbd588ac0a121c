//! Structure-of-arrays lanes: the batch kernels work on [`LANES`] points at a time, each
//! quantity an array `[S; LANES]`, every operation a loop over the lanes with no branch, so
//! LLVM turns each loop into vector instructions (2 f64 per SSE2 register, 4 per AVX).

use crate::math::Real;

/// Points per chunk of the vectorised loops. 8 fills two AVX registers of f64 (four SSE2
/// registers, one AVX-512 register) and two of f32; the kernels' temporaries for 8 lanes still
/// fit the 16 vector registers of x86_64 without spilling most of them.
pub const LANES: usize = 8;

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
