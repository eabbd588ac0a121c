//! Shared helpers of the homogeneous-primitive tests: an independent high-precision reference
//! (double-double arithmetic built on std's fused multiply-add, so it shares no code with the
//! crate's Dekker-split compensated kernels), conversions and proptest strategies.
//!
//! Every scalar of the crate (f32, f64) converts exactly to f64, so one f64-based reference
//! serves both precisions: for f32 inputs it is exact for products and as good as exact for
//! every expression used here; for f64 inputs it carries ≈ 106 bits.

#![allow(dead_code)]

use obscura_core::Real;
use proptest::prelude::*;

/// An unevaluated sum hi + lo with |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    pub(crate) hi: f64,
    pub(crate) lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    pub(crate) const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    pub(crate) fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// a·b exactly (FMA residual), barring over/underflow.
    pub(crate) fn prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    pub(crate) fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (s, e) = fast_two_sum(s, e + f);
        Dd { hi: s, lo: e }
    }

    pub(crate) fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    pub(crate) fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    pub(crate) fn mul(self, b: f64) -> Dd {
        let p = Dd::prod(self.hi, b);
        let (s, e) = fast_two_sum(p.hi, p.lo + self.lo * b);
        Dd { hi: s, lo: e }
    }

    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub(crate) fn abs(self) -> f64 {
        self.to_f64().abs()
    }
}

/// a·d − b·c to ≈ 106 bits.
pub(crate) fn det2(a: f64, d: f64, b: f64, c: f64) -> Dd {
    Dd::prod(a, d).sub(Dd::prod(b, c))
}

/// Σ aᵢbᵢ to ≈ 106 bits (relative to the largest term).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> Dd {
    a.iter()
        .zip(b)
        .fold(Dd::ZERO, |s, (&x, &y)| s.add(Dd::prod(x, y)))
}

/// Σ |aᵢbᵢ|.
pub(crate) fn abs_dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x * y).abs()).sum()
}

/// u × v in double-double.
pub(crate) fn cross(u: [f64; 3], v: [f64; 3]) -> [Dd; 3] {
    [
        det2(u[1], v[2], u[2], v[1]),
        det2(u[2], v[0], u[0], v[2]),
        det2(u[0], v[1], u[1], v[0]),
    ]
}

/// The componentwise bound Σ|products| of u × v.
pub(crate) fn cross_bound(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [
        (u[1] * v[2]).abs() + (u[2] * v[1]).abs(),
        (u[2] * v[0]).abs() + (u[0] * v[2]).abs(),
        (u[0] * v[1]).abs() + (u[1] * v[0]).abs(),
    ]
}

/// Determinant of the 3×3 matrix with rows a, b, c, to ≈ 104 bits (six triple products).
pub(crate) fn det3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Dd {
    let t = |x: f64, y: f64, z: f64| Dd::prod(x, y).mul(z);
    t(a[0], b[1], c[2])
        .sub(t(a[0], b[2], c[1]))
        .add(t(a[1], b[2], c[0]))
        .sub(t(a[1], b[0], c[2]))
        .add(t(a[2], b[0], c[1]))
        .sub(t(a[2], b[1], c[0]))
}

/// Permanent of |M| (Σ of the magnitudes of the six triple products).
pub(crate) fn perm3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let t = |x: f64, y: f64, z: f64| (x * y * z).abs();
    t(a[0], b[1], c[2])
        + t(a[0], b[2], c[1])
        + t(a[1], b[2], c[0])
        + t(a[1], b[0], c[2])
        + t(a[2], b[0], c[1])
        + t(a[2], b[1], c[0])
}

/// The generalised cross product of three 4-vectors (π with π·p = π·q = π·r = 0), the sign of
/// `Plane3::through_points`: π_k = (−1)^(k+1)·det of the columns other than k... written out so
/// that finite points give the normal (q − p) × (r − p).
pub(crate) fn wedge3(p: [f64; 4], q: [f64; 4], r: [f64; 4]) -> ([Dd; 4], [f64; 4]) {
    let cols = |v: [f64; 4], i: usize, j: usize, k: usize| [v[i], v[j], v[k]];
    // Columns (x, y, z, w) = (0, 1, 2, 3). Orientation fixed by the finite-point case.
    let minors = [
        det3(cols(p, 1, 2, 3), cols(q, 1, 2, 3), cols(r, 1, 2, 3)),
        det3(cols(p, 0, 2, 3), cols(q, 0, 2, 3), cols(r, 0, 2, 3)).neg(),
        det3(cols(p, 0, 1, 3), cols(q, 0, 1, 3), cols(r, 0, 1, 3)),
        det3(cols(p, 0, 1, 2), cols(q, 0, 1, 2), cols(r, 0, 1, 2)).neg(),
    ];
    let bounds = [
        perm3(cols(p, 1, 2, 3), cols(q, 1, 2, 3), cols(r, 1, 2, 3)),
        perm3(cols(p, 0, 2, 3), cols(q, 0, 2, 3), cols(r, 0, 2, 3)),
        perm3(cols(p, 0, 1, 3), cols(q, 0, 1, 3), cols(r, 0, 1, 3)),
        perm3(cols(p, 0, 1, 2), cols(q, 0, 1, 2), cols(r, 0, 1, 2)),
    ];
    (minors, bounds)
}

/// Euclidean norm in f64 (inputs of moderate size).
pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Sine of the angle between two vectors, computed in f64 through the 2×2 minors in
/// double-double: ‖u ∧ v‖ / (‖u‖‖v‖).
pub(crate) fn sine(u: &[f64], v: &[f64]) -> f64 {
    let mut s = 0.0;
    for i in 0..u.len() {
        for j in i + 1..u.len() {
            s += det2(u[i], v[j], u[j], v[i]).to_f64().powi(2);
        }
    }
    s.sqrt() / (norm(u) * norm(v))
}

/// The scalar as f64 (exact).
pub(crate) fn f<S: Real>(x: S) -> f64 {
    x.to_f64()
}

/// The f64 as the scalar (rounded).
pub(crate) fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// ε of the scalar type as f64.
pub(crate) fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

/// ulp of the scalar type at |x| (x given as f64), as f64.
pub(crate) fn ulp<S: Real>(x: f64) -> f64 {
    S::from_f64(x).ulp().to_f64()
}

/// Rounds an f64 array to the scalar type and back (the exact values the code sees).
pub(crate) fn round<S: Real, const N: usize>(v: [f64; N]) -> [f64; N] {
    v.map(|x| S::from_f64(x).to_f64())
}

/// `true` when every non-zero entry of `b` is the same power of two times the entry of `a`
/// (and zeros match): `b = 2ᵏ·a` exactly.
pub(crate) fn is_pow2_multiple(a: &[f64], b: &[f64]) -> bool {
    let mut ratio = None;
    for (&x, &y) in a.iter().zip(b) {
        if x == 0.0 || y == 0.0 {
            if x != y {
                return false;
            }
            continue;
        }
        let r = y / x;
        // A power of two has a zero mantissa field.
        if r <= 0.0 || r.to_bits() & ((1_u64 << 52) - 1) != 0 {
            return false;
        }
        match ratio {
            None => ratio = Some(r),
            Some(q) if q == r => {}
            Some(_) => return false,
        }
    }
    true
}

/// 2ᵏ as f64, exact (subnormal below 2⁻¹⁰²², 0 below 2⁻¹⁰⁷⁴, ∞ above 2¹⁰²³).
pub(crate) fn pow2(k: i32) -> f64 {
    if k > 1023 {
        f64::INFINITY
    } else if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else if k >= -1074 {
        f64::from_bits(1_u64 << (k + 1074))
    } else {
        0.0
    }
}

/// A coordinate in [−range, range] with a random magnitude spread over a few decades, never
/// tiny enough to make products underflow (well-conditioned, moderate dynamic range).
pub(crate) fn coord(range: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -range..range,
        1 => (-1.0_f64..1.0, -3_i32..=0).prop_map(move |(m, e)| m * range * 10f64.powi(e)),
        1 => prop::sample::select(vec![0.0, 1.0, -1.0, 2.0, 0.5]),
    ]
}

/// A homogeneous 3-vector with entries in [−100, 100], not all tiny.
pub(crate) fn vec3() -> impl Strategy<Value = [f64; 3]> {
    [coord(100.0), coord(100.0), coord(100.0)].prop_filter("not near zero", |v| norm(v) > 1e-2)
}

/// A homogeneous 4-vector with entries in [−100, 100], not all tiny.
pub(crate) fn vec4() -> impl Strategy<Value = [f64; 4]> {
    [coord(100.0), coord(100.0), coord(100.0), coord(100.0)]
        .prop_filter("not near zero", |v| norm(v) > 1e-2)
}

/// A finite homogeneous 2D point with w ∈ ±[0.1, 10].
pub(crate) fn finite_point2() -> impl Strategy<Value = [f64; 3]> {
    (coord(100.0), coord(100.0), 0.1_f64..10.0, any::<bool>())
        .prop_map(|(x, y, w, neg)| [x, y, if neg { -w } else { w }])
}

/// A finite Euclidean 3D point.
pub(crate) fn point3() -> impl Strategy<Value = [f64; 3]> {
    [coord(100.0), coord(100.0), coord(100.0)]
}

/// A finite homogeneous 3D point with w ∈ ±[0.1, 10].
pub(crate) fn finite_point3() -> impl Strategy<Value = [f64; 4]> {
    (point3(), 0.1_f64..10.0, any::<bool>())
        .prop_map(|([x, y, z], w, neg)| [x, y, z, if neg { -w } else { w }])
}

/// Power-of-two exponents that keep inputs with entries up to 2⁷ and down to 2⁻²⁰ normal and
/// finite in the scalar type after scaling: ±100 for f32, ±900 for f64.
pub(crate) fn pow2_exponent<S: Real>() -> impl Strategy<Value = i32> {
    let k = if S::MANTISSA_DIGITS > 24 { 900 } else { 100 };
    prop_oneof![Just(k), Just(-k), -k..=k]
}

/// A coordinate that stays exact under the power-of-two scalings of [`pow2_exponent`]: zero or
/// ±m·2ᵉ with m ∈ [1, 2) on a 20-bit grid (exact in f32) and e ∈ [−20, 6].
pub(crate) fn scalable_coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        6 => (1_u32..(1 << 20), -20_i32..=6, any::<bool>()).prop_map(|(m, e, neg)| {
            let v = (1.0 + f64::from(m) / f64::from(1_u32 << 20)) * pow2(e);
            if neg { -v } else { v }
        }),
    ]
}

/// A 3-vector of [`scalable_coord`]s, not all zero.
pub(crate) fn scalable_vec3() -> impl Strategy<Value = [f64; 3]> {
    [scalable_coord(), scalable_coord(), scalable_coord()]
        .prop_filter("non-zero", |v| v.iter().any(|&x| x != 0.0))
}

/// A 4-vector of [`scalable_coord`]s, not all zero.
pub(crate) fn scalable_vec4() -> impl Strategy<Value = [f64; 4]> {
    [
        scalable_coord(),
        scalable_coord(),
        scalable_coord(),
        scalable_coord(),
    ]
    .prop_filter("non-zero", |v| v.iter().any(|&x| x != 0.0))
}

/// The proptest configuration of the homog suites: proptest's default number of cases (256,
/// or `PROPTEST_CASES`), no failure files (the failing input is printed; add it to a
/// deterministic test if it matters).
pub(crate) fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}
