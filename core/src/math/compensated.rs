//! Error-free transformations and the compensated kernels built on them.
//!
//! These use only `+ − ×` and comparisons, so they are exact for every backend and cost the same
//! on a chip without a fused multiply-add as on one with it (Veltkamp/Dekker splitting instead of
//! `fma`; on the Cortex-M4F libm's `fmaf` computes in software f64 and is far slower).
//!
//! Valid domain: the splitting in [`two_product`] overflows for |a| or |b| above ≈ `MAX / SPLITTER`
//! (≈ 8e34 for f32, 1e300 for f64); the kernels detect that and fall back to plain arithmetic,
//! which is then as good as the inputs allow (the products are near overflow anyway).

use super::Real;

/// Knuth's TwoSum: `(s, e)` with `s = fl(a + b)` and `s + e = a + b` exactly (no overflow).
#[inline]
#[must_use]
pub fn two_sum<S: Real>(a: S, b: S) -> (S, S) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// Veltkamp's split of `a` into `hi + lo` with each half fitting in ⌈p/2⌉ bits.
#[inline]
fn split<S: Real>(a: S) -> (S, S) {
    let t = S::SPLITTER * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

/// Dekker's TwoProduct: `(p, e)` with `p = fl(a·b)` and `p + e = a·b` exactly, barring overflow
/// and underflow of the partial products. When the split would overflow, `e = 0`.
#[inline]
#[must_use]
pub fn two_product<S: Real>(a: S, b: S) -> (S, S) {
    let p = a * b;
    let limit = S::MAX / S::SPLITTER;
    if !(a.abs() < limit && b.abs() < limit && p.is_finite()) {
        return (p, S::ZERO);
    }
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = al * bl - (((p - ah * bh) - al * bh) - ah * bl);
    (p, e)
}

/// `a·d − b·c` with an error of at most ≈ 1.5 ulp of the result, however much the two products
/// cancel (Kahan's algorithm, with an error-free product instead of a fused multiply-add).
///
/// The plain expression has a relative error of up to ε·(|ad| + |bc|)/|ad − bc|, unbounded as the
/// products approach each other (nearly parallel lines, nearly collinear points).
#[inline]
#[must_use]
pub fn diff_of_products<S: Real>(a: S, d: S, b: S, c: S) -> S {
    let (p, ep) = two_product(a, d);
    let (q, eq) = two_product(b, c);
    // p − q is exact by Sterbenz when the products are within a factor 2 (the cancelling case);
    // otherwise there is nothing to cancel and one rounding is harmless.
    (p - q) + (ep - eq)
}

/// Compensated dot product of two 3-vectors (Ogita–Rump–Oishi Dot2): as accurate as if computed
/// in twice the working precision, then rounded.
#[inline]
#[must_use]
pub fn dot3<S: Real>(a: [S; 3], b: [S; 3]) -> S {
    let (p0, e0) = two_product(a[0], b[0]);
    let (p1, e1) = two_product(a[1], b[1]);
    let (p2, e2) = two_product(a[2], b[2]);
    let (s1, f1) = two_sum(p0, p1);
    let (s2, f2) = two_sum(s1, p2);
    s2 + (e0 + e1 + e2 + f1 + f2)
}

/// Compensated (Neumaier) summation accumulator: the error of a long sum stays at a few ulp of
/// the result instead of growing with the number of terms.
#[derive(Clone, Copy, Debug, Default)]
pub struct CompensatedSum<S> {
    sum: S,
    compensation: S,
}

impl<S: Real> CompensatedSum<S> {
    /// An empty sum.
    #[must_use]
    pub fn new() -> Self {
        Self {
            sum: S::ZERO,
            compensation: S::ZERO,
        }
    }

    /// Adds one term.
    #[inline]
    pub fn add(&mut self, x: S) {
        let (s, e) = two_sum(self.sum, x);
        self.sum = s;
        self.compensation += e;
    }

    /// The current value of the sum.
    #[inline]
    #[must_use]
    pub fn value(&self) -> S {
        self.sum + self.compensation
    }
}
