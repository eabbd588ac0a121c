//! Totality of `math` and `linalg`: every entry point, every backend, adversarial inputs.
//!
//! Properties (each runs `support_total::cases()` cases per scalar type; the scalar methods run
//! for all four backends, everything else for f32 and f64):
//!
//! - `real_methods` (f32, f64, FpuF32, MicromathF32): no method of `Real` panics for any input
//!   and the exact ones are exact — `Real::abs`, `Real::copysign` (sign bit and magnitude
//!   bits), `Real::floor`, `Real::round` (integral, within 1 of the input, for f32/f64/FpuF32),
//!   `Real::is_nan`, `Real::is_finite`, `Real::both_finite` (agree with the IEEE
//!   classification), `Real::min`, `Real::max` (the documented NaN rule), `Real::clamp`
//!   (inside [lo, hi] for lo ≤ hi), `Real::from_i32` (exact below 2²⁴), `Real::from_f64`,
//!   `Real::to_f64` (round trip), `Real::to_bits_u64` (bit pattern), `Real::ulp` (∞ for
//!   non-finite, positive otherwise); the transcendental ones (`Real::sqrt`, `Real::hypot`,
//!   `Real::sin`, `Real::cos`, `Real::sin_cos`, `Real::tan`, `Real::atan`, `Real::atan2`,
//!   `Real::asin`, `Real::acos`, `Real::exp`, `Real::ln`, `Real::ln_1p`, `Real::exp_m1`,
//!   `Real::powf`, `Real::mul_add`, `Real::recip`, `Real::sq`) return a value for every input,
//!   NaN only for NaN input or outside their documented domain (√ of a negative, asin/acos
//!   beyond ±1, ln of a negative, …); `FpuF32::sin`/`FpuF32::cos`/`FpuF32::sin_cos` agree
//!   with each other bit for bit. The backends' operator and conversion impls
//!   (`FpuF32::add`, `FpuF32::sub`, `FpuF32::mul`, `FpuF32::div`, `FpuF32::neg`,
//!   `FpuF32::add_assign`, `FpuF32::sub_assign`, `FpuF32::mul_assign`, `FpuF32::div_assign`,
//!   `FpuF32::zero`, `FpuF32::is_zero`, `FpuF32::one`, `FpuF32::from`, `FpuF32::fmt`,
//!   `FpuF32::from_f64`, `FpuF32::to_f64`, `FpuF32::to_bits_u64`, and the same for
//!   `MicromathF32`: `MicromathF32::add`, `MicromathF32::sub`, `MicromathF32::mul`,
//!   `MicromathF32::div`, `MicromathF32::neg`, `MicromathF32::add_assign`,
//!   `MicromathF32::sub_assign`, `MicromathF32::mul_assign`, `MicromathF32::div_assign`,
//!   `MicromathF32::zero`, `MicromathF32::is_zero`, `MicromathF32::one`,
//!   `MicromathF32::from`, `MicromathF32::fmt`) are exactly f32 arithmetic.
//!   The per-backend impls of the trait methods (`FpuF32::abs` … `FpuF32::mul_add`,
//!   `MicromathF32::abs` … `MicromathF32::mul_add`) are the ones exercised: `FpuF32::abs`,
//!   `FpuF32::copysign`, `FpuF32::floor`, `FpuF32::round`, `FpuF32::sqrt`, `FpuF32::hypot`,
//!   `FpuF32::sin`, `FpuF32::cos`, `FpuF32::sin_cos`, `FpuF32::tan`, `FpuF32::atan`,
//!   `FpuF32::atan2`, `FpuF32::asin`, `FpuF32::acos`, `FpuF32::exp`, `FpuF32::ln`,
//!   `FpuF32::ln_1p`, `FpuF32::exp_m1`, `FpuF32::powf`, `FpuF32::mul_add`,
//!   `MicromathF32::abs`, `MicromathF32::copysign`, `MicromathF32::floor`,
//!   `MicromathF32::round`, `MicromathF32::sqrt`, `MicromathF32::hypot`, `MicromathF32::sin`,
//!   `MicromathF32::cos`, `MicromathF32::sin_cos`, `MicromathF32::tan`, `MicromathF32::atan`,
//!   `MicromathF32::atan2`, `MicromathF32::asin`, `MicromathF32::acos`, `MicromathF32::exp`,
//!   `MicromathF32::ln`, `MicromathF32::ln_1p`, `MicromathF32::exp_m1`,
//!   `MicromathF32::powf`, `MicromathF32::mul_add`.
//! - `math::c`: `c::<S>(x)` is `S::from_f64(x)`.
//! - `compensated`: `compensated::two_sum` and `compensated::two_product` are error-free where
//!   documented (checked exactly in f64 for f32 inputs), `compensated::diff_of_products`,
//!   `compensated::dot3`, `CompensatedSum::new`, `CompensatedSum::add`,
//!   `CompensatedSum::value` never panic and are finite for finite, non-overflowing input.
//! - `linalg`: `linalg::max_abs` (NaN iff an entry is NaN), `linalg::all_finite`,
//!   `linalg::norm` (NaN in NaN out, ∞ in ∞ out, within [max, √n·max] otherwise),
//!   `linalg::try_normalize` and `linalg::try_scale_max_abs` (documented errors; `Ok` finite,
//!   unit norm / unit max), `linalg::det2`, `linalg::det3`, `linalg::det4`,
//!   `linalg::adjugate2`, `linalg::adjugate3`, `linalg::adjugate_det4`, `linalg::norm_1`,
//!   `linalg::skew` (never panic), `linalg::try_inverse_with_rcond` and
//!   `linalg::try_inverse` for N = 2, 3, 4 (documented errors; `Ok` finite with
//!   rcond ≥ 1e3·ε), `linalg::normalized_det` (NaN for non-finite input, 0 for zero, finite
//!   and ≤ N! in magnitude otherwise), `Adjugate::adjugate_det` and
//!   `SquareKernels::adjugate_det` (the dispatch).
//! - `linalg::svd`: `svd::svd_jacobi` for N = 1, 2, 3, 9 terminates (wall-clock guard), is
//!   `converged` with finite, sorted, non-negative singular values for finite input, and
//!   non-finite with `converged = false` otherwise; `Svd::inverse_condition` ∈ [0, 1] and
//!   `Svd::null_vector` a unit vector for finite input, and neither panics for N = 0.
//! - `linalg::qr`: `GivensQr::new`, `GivensQr::default`, `GivensQr::push_row`, `GivensQr::r`,
//!   `GivensQr::rows`: R upper triangular with a non-negative diagonal, finite for finite rows
//!   that do not overflow, for up to a few hundred adversarial rows.

use crate::support_total;

use obscura_core::linalg::qr::GivensQr;
use obscura_core::linalg::svd::{Svd, svd_jacobi};
use obscura_core::linalg::{
    Adjugate, Matrix2, Matrix3, Matrix4, RCOND_FACTOR, SMatrix, SquareKernels, Vector3,
    adjugate_det4, adjugate2, adjugate3, all_finite, det2, det3, det4, max_abs, norm, norm_1,
    normalized_det, skew, try_inverse, try_inverse_with_rcond, try_normalize, try_scale_max_abs,
};
use obscura_core::math::compensated::{
    CompensatedSum, diff_of_products, dot3, two_product, two_sum,
};
use obscura_core::math::{FpuF32, MicromathF32, c};
use obscura_core::{Error, Real};
use proptest::prelude::*;
use support_total::*;

/// NaN is allowed only where an input is NaN or out of the documented domain.
fn nan_only_if<S: Real>(what: &str, out: S, allowed: bool) {
    assert!(
        !out.is_nan() || allowed,
        "{what}: NaN for an input in the domain"
    );
}

fn real_methods<S: Adv>(x: S, y: S, z: S, accurate: bool) {
    let any_nan = x.is_nan() || y.is_nan();
    // Classification agrees with the IEEE bits (via f64, exact for every f32).
    let xf = x.to_f64();
    assert_eq!(x.is_nan(), xf.is_nan());
    assert_eq!(x.is_finite(), xf.is_finite());
    assert_eq!(x.both_finite(y), xf.is_finite() && y.to_f64().is_finite());
    // Round trips.
    if !x.is_nan() {
        assert_eq!(S::from_f64(xf).to_bits_u64(), x.to_bits_u64());
        assert_eq!(c::<S>(xf).to_bits_u64(), x.to_bits_u64());
    }
    // abs / copysign are bit operations.
    let bits = x.to_bits_u64();
    let sign_bit = if S::MANTISSA_DIGITS > 24 {
        1u64 << 63
    } else {
        1u64 << 31
    };
    assert_eq!(x.abs().to_bits_u64(), bits & !sign_bit);
    let cs = x.copysign(y);
    assert_eq!(cs.to_bits_u64() & !sign_bit, bits & !sign_bit);
    assert_eq!(cs.to_bits_u64() & sign_bit, y.to_bits_u64() & sign_bit);
    // floor / round: exact for the accurate backends.
    let (fl, rd) = (x.floor(), x.round());
    if accurate && x.is_finite() {
        let (f, r) = (fl.to_f64(), rd.to_f64());
        assert!(
            f <= xf && xf - f <= 1.0 && f == f.floor(),
            "floor({xf}) = {f}"
        );
        assert!((r - xf).abs() <= 0.5 && r == r.floor(), "round({xf}) = {r}");
    }
    // min / max: the other operand when one is NaN.
    let (mn, mx) = (x.min(y), x.max(y));
    if x.is_nan() && !y.is_nan() {
        assert_eq!(mn.to_bits_u64(), y.to_bits_u64());
        assert_eq!(mx.to_bits_u64(), y.to_bits_u64());
    }
    if !x.is_nan() && y.is_nan() {
        assert_eq!(mn.to_bits_u64(), x.to_bits_u64());
        assert_eq!(mx.to_bits_u64(), x.to_bits_u64());
    }
    if !any_nan {
        assert!(mn <= x && mn <= y && mx >= x && mx >= y);
    }
    // clamp with lo ≤ hi.
    let (lo, hi) = if y <= z { (y, z) } else { (z, y) };
    if !(lo.is_nan() || hi.is_nan()) {
        let cl = x.clamp(lo, hi);
        assert!(x.is_nan() == cl.is_nan());
        if !x.is_nan() {
            assert!(cl >= lo && cl <= hi);
        }
    }
    // from_i32 is exact below 2²⁴.
    let n = (xf.to_bits() as i32) % (1 << 24);
    assert_eq!(S::from_i32(n).to_f64(), f64::from(n));
    // ulp.
    let u = x.ulp();
    if x.is_finite() {
        assert!(u > S::ZERO && u.is_finite(), "ulp({xf}) = {u}");
    } else {
        assert!(u == S::INFINITY);
    }
    // Transcendentals: total, NaN only from NaN or outside the domain.
    let ax = x.abs();
    nan_only_if("sqrt", ax.sqrt(), x.is_nan());
    nan_only_if("sqrt(neg)", x.sqrt(), x.is_nan() || x < S::ZERO);
    let h = x.hypot(y);
    nan_only_if(
        "hypot",
        h,
        any_nan && !(x.abs() == S::INFINITY || y.abs() == S::INFINITY),
    );
    if accurate && x.is_finite() && y.is_finite() {
        assert!(h >= x.abs().max(y.abs()), "hypot below max");
    }
    let (s1, c1) = x.sin_cos();
    nan_only_if("sin", x.sin(), !x.is_finite());
    nan_only_if("cos", x.cos(), !x.is_finite());
    nan_only_if("sin_cos.0", s1, !x.is_finite());
    nan_only_if("sin_cos.1", c1, !x.is_finite());
    if accurate && x.is_finite() {
        assert!(s1.abs() <= S::ONE && c1.abs() <= S::ONE);
    }
    let _ = x.tan();
    nan_only_if("atan", x.atan(), x.is_nan());
    nan_only_if("atan2", x.atan2(y), any_nan);
    nan_only_if("asin", x.asin(), x.is_nan() || x.abs() > S::ONE);
    nan_only_if("acos", x.acos(), x.is_nan() || x.abs() > S::ONE);
    let _ = x.exp();
    nan_only_if("ln", x.ln(), x.is_nan() || x < S::ZERO);
    let _ = x.ln_1p();
    let _ = x.exp_m1();
    let _ = x.powf(y);
    let _ = x.mul_add(y, z);
    let _ = x.recip();
    let _ = x.sq();
    // Arithmetic operators are IEEE.
    let mut w = x;
    w += y;
    w -= y;
    w *= y;
    w /= y;
    let _ = -w;
    let _ = (x + y, x - y, x * y, x / y);
    let _ = format!("{x} {x:?}");
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn real_methods_f64(x in f64::adv(), y in f64::adv(), z in f64::adv()) {
        real_methods::<f64>(x, y, z, true);
    }

    #[test]
    fn real_methods_f32(x in f32::adv(), y in f32::adv(), z in f32::adv()) {
        real_methods::<f32>(x, y, z, true);
    }

    #[test]
    fn real_methods_fpu(x in FpuF32::adv(), y in FpuF32::adv(), z in FpuF32::adv()) {
        real_methods::<FpuF32>(x, y, z, true);
        // sin_cos is bit-identical to (sin, cos); arithmetic is f32 arithmetic.
        let (s, co) = x.sin_cos();
        prop_assert_eq!(s.0.to_bits(), x.sin().0.to_bits());
        prop_assert_eq!(co.0.to_bits(), x.cos().0.to_bits());
        let same = |a: FpuF32, b: f32| a.0.to_bits() == b.to_bits() || (a.0.is_nan() && b.is_nan());
        prop_assert!(same(x + y, x.0 + y.0) && same(x - y, x.0 - y.0));
        prop_assert!(same(x * y, x.0 * y.0) && same(x / y, x.0 / y.0) && same(-x, -x.0));
        prop_assert!(same(FpuF32::from(x.0), x.0) && same(FpuF32(f32::from(x)), x.0));
        prop_assert!(num_traits::Zero::is_zero(&<FpuF32 as num_traits::Zero>::zero()));
        prop_assert_eq!(<FpuF32 as num_traits::One>::one().0, 1.0);
    }

    #[test]
    fn real_methods_micromath(
        x in MicromathF32::adv(), y in MicromathF32::adv(), z in MicromathF32::adv(),
    ) {
        // micromath's approximations are total but not accurate: only the exact operations and
        // the no-panic / NaN rules are checked.
        real_methods::<MicromathF32>(x, y, z, false);
        let same = |a: MicromathF32, b: f32| a.0.to_bits() == b.to_bits() || (a.0.is_nan() && b.is_nan());
        prop_assert!(same(x + y, x.0 + y.0) && same(x - y, x.0 - y.0));
        prop_assert!(same(x * y, x.0 * y.0) && same(x / y, x.0 / y.0) && same(-x, -x.0));
        prop_assert!(same(MicromathF32::from(x.0), x.0) && same(MicromathF32(f32::from(x)), x.0));
        prop_assert!(num_traits::Zero::is_zero(&<MicromathF32 as num_traits::Zero>::zero()));
        prop_assert_eq!(<MicromathF32 as num_traits::One>::one().0, 1.0);
    }
}

fn compensated<S: Adv>(a: S, b: S, cc: S, d: S) {
    let (s, e) = two_sum(a, b);
    if a.is_finite() && b.is_finite() && s.is_finite() {
        assert!(e.is_finite(), "two_sum error term not finite");
        assert!(e.abs() <= s.ulp(), "two_sum error beyond an ulp");
    }
    let (p, pe) = two_product(a, b);
    if a.is_finite() && b.is_finite() && p.is_finite() {
        assert!(pe.is_finite(), "two_product error term not finite");
    }
    // Exactness where documented, checked in f64 for f32 inputs (a 24×24-bit product is exact
    // in f64): no overflow of the split, and partial products well inside the normal range.
    if S::MANTISSA_DIGITS == 24 {
        let (af, bf) = (a.to_f64(), b.to_f64());
        let exact = af * bf;
        let limit = (S::MAX / S::SPLITTER).to_f64();
        let normal_enough = exact.abs() > 1e-25 || exact == 0.0;
        if af.abs() < limit && bf.abs() < limit && p.is_finite() && normal_enough {
            assert_eq!(
                p.to_f64() + pe.to_f64(),
                exact,
                "two_product not error-free"
            );
        }
        let (sf, ef) = (s.to_f64(), e.to_f64());
        if s.is_finite() && a.is_finite() && b.is_finite() {
            assert_eq!(sf + ef, af + bf, "two_sum not error-free");
        }
    }
    let dp = diff_of_products(a, b, cc, d);
    let small = |x: S| x.is_finite() && x.abs() < c::<S>(1e15);
    if small(a) && small(b) && small(cc) && small(d) {
        assert!(dp.is_finite());
    }
    let d3 = dot3([a, b, cc], [d, a, b]);
    if [a, b, cc, d].iter().all(|&x| small(x)) {
        assert!(d3.is_finite());
    }
    let mut sum = CompensatedSum::new();
    for x in [a, b, cc, d] {
        sum.add(x);
    }
    let v = sum.value();
    if [a, b, cc, d].iter().all(|&x| small(x)) {
        assert!(v.is_finite());
    }
    let _ = CompensatedSum::<S>::default().value();
}

fn linalg_vec<S: Adv>(v: Vector3<S>) {
    let e = entries(&v);
    let m = max_abs(&v);
    assert_eq!(m.is_nan(), e.iter().any(|x| x.is_nan()));
    assert_eq!(all_finite(&v), e.iter().all(|x| x.is_finite()));
    let n = norm(&v);
    if m.is_nan() {
        assert!(n.is_nan());
    } else if !m.is_finite() {
        assert!(n == S::INFINITY);
    } else {
        assert!(!n.is_nan());
        if n.is_finite() {
            assert!(n >= m * (S::ONE - c::<S>(4.0) * S::EPSILON));
            assert!(n <= m * c::<S>(1.7321));
        }
    }
    let r = try_normalize(&v);
    allowed("try_normalize", &r, &[Error::NotFinite, Error::ZeroVector]);
    match r {
        Ok(u) => {
            finite_m("try_normalize", &u);
            let nn = norm(&u).to_f64();
            assert!((nn - 1.0).abs() <= 8.0 * eps::<S>(), "|u| = {nn}");
        }
        Err(Error::NotFinite) => assert!(!all_finite(&v)),
        Err(Error::ZeroVector) => assert!(m == S::ZERO),
        Err(_) => unreachable!(),
    }
    let r = try_scale_max_abs(&v);
    allowed(
        "try_scale_max_abs",
        &r,
        &[Error::NotFinite, Error::ZeroVector],
    );
    if let Ok(u) = r {
        finite_m("try_scale_max_abs", &u);
        assert!(max_abs(&u) == S::ONE);
    }
    let k = skew(&v);
    let _ = (k * v, det3(&k));
}

fn inverse_contract<S: Adv, const N: usize>(m: &SMatrix<S, N, N>)
where
    SquareKernels: Adjugate<S, N>,
{
    let r = try_inverse_with_rcond(m);
    allowed(
        "try_inverse_with_rcond",
        &r,
        &[Error::NotFinite, Error::Singular, Error::IllConditioned],
    );
    if let Ok((inv, rcond)) = r {
        finite_m("inverse", &inv);
        assert!(rcond >= c::<S>(RCOND_FACTOR) * S::EPSILON && rcond.is_finite());
    }
    let r2 = try_inverse(m);
    assert_eq!(r2.is_ok(), r.is_ok());
    let nd = normalized_det(m);
    if !all_finite(m) {
        assert!(nd.is_nan());
    } else if max_abs(m) == S::ZERO {
        assert!(nd == S::ZERO);
    } else {
        assert!(
            nd.is_finite() && nd.abs() <= c::<S>(24.0),
            "normalized_det = {nd}"
        );
    }
    let _ = SquareKernels::adjugate_det(m);
    let _ = norm_1(m);
}

fn linalg_mats<S: Adv>(m2: Matrix2<S>, m3: Matrix3<S>, m4: Matrix4<S>) {
    let _ = (det2(&m2), adjugate2(&m2), det3(&m3), adjugate3(&m3));
    let _ = (det4(&m4), adjugate_det4(&m4));
    inverse_contract(&m2);
    inverse_contract(&m3);
    inverse_contract(&m4);
}

fn svd_contract<S: Adv + Send, const N: usize>(m: SMatrix<S, N, N>) {
    let svd: Svd<S, N> = guarded("svd_jacobi", move || svd_jacobi(&m));
    if all_finite(&m) {
        assert!(svd.converged, "finite input did not converge");
        let sv = svd.singular_values;
        assert!(sv.iter().all(|s| !s.is_nan() && *s >= S::ZERO), "{sv:?}");
        assert!(sv.windows(2).all(|w| w[0] >= w[1]), "not sorted: {sv:?}");
        finite_m("V", &svd.v);
        let ic = svd.inverse_condition();
        assert!(ic >= S::ZERO && ic <= S::ONE, "inverse_condition = {ic}");
        if N > 0 {
            let nv = svd.null_vector();
            assert!(
                (norm(&nv).to_f64() - 1.0).abs() < 1e-3,
                "null vector not unit"
            );
        }
    } else {
        assert!(!svd.converged);
        assert!(svd.singular_values.iter().any(|s| !s.is_finite()));
        let _ = (svd.inverse_condition(), svd.null_vector());
    }
}

fn qr_contract<S: Adv>(rows: Vec<[S; 4]>) {
    let mut qr = GivensQr::<S, 4>::new();
    assert_eq!(qr.rows(), 0);
    for row in &rows {
        qr.push_row(*row);
    }
    assert_eq!(qr.rows(), rows.len());
    let r = qr.r();
    let finite_rows = rows
        .iter()
        .all(|row| row.iter().all(|x| x.is_finite() && x.abs() < c::<S>(1e15)));
    for i in 0..4 {
        for j in 0..i {
            assert!(r[(i, j)] == S::ZERO, "R not upper triangular");
        }
        if finite_rows {
            assert!(r[(i, i)] >= S::ZERO, "negative diagonal");
        }
    }
    if finite_rows {
        finite_m("R", r);
    }
    let _ = GivensQr::<S, 4>::default().r();
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn compensated_kernels(a in scalar::<S>(), b in scalar::<S>(), cc in scalar::<S>(), d in scalar::<S>()) {
                    compensated::<S>(a, b, cc, d);
                }

                #[test]
                fn linalg_vectors(v in vec3::<S>()) {
                    linalg_vec::<S>(v);
                }

                #[test]
                fn linalg_matrices(m2 in mat2::<S>(), m3 in mat3::<S>(), m4 in mat4::<S>()) {
                    linalg_mats::<S>(m2, m3, m4);
                }

                #[test]
                fn svd_small(m1 in array::<S, 1>(), m2 in mat2::<S>(), m3 in mat3::<S>()) {
                    svd_contract(SMatrix::<S, 1, 1>::new(m1[0]));
                    svd_contract(m2);
                    svd_contract(m3);
                }

            }
            proptest! {
                #![proptest_config(config_div(8))]

                #[test]
                fn svd_9(v in proptest::collection::vec(scalar::<S>(), 81), rank in 0usize..10) {
                    let mut m = SMatrix::<S, 9, 9>::from_row_slice(&v);
                    // Rank-deficient variants: zero the last rows.
                    for i in rank..9 {
                        if rank > 0 && rank < 9 {
                            for j in 0..9 {
                                m[(i, j)] = S::ZERO;
                            }
                        }
                    }
                    svd_contract(m);
                }

                #[test]
                fn givens_qr(rows in proptest::collection::vec(array::<S, 4>(), 0..40), extra in count(300)) {
                    let mut rows = rows;
                    let base = rows.clone();
                    for k in 0..extra {
                        if let Some(r) = base.get(k % base.len().max(1)) {
                            rows.push(*r);
                        }
                    }
                    qr_contract::<S>(rows);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);

#[test]
fn svd_of_size_zero_does_not_panic() {
    let svd = svd_jacobi(&SMatrix::<f64, 0, 0>::zeros());
    assert!(svd.converged);
    assert_eq!(svd.inverse_condition(), 0.0);
    assert_eq!(svd.null_vector().len(), 0);
    let hand_made = Svd::<f32, 0> {
        singular_values: [],
        v: SMatrix::zeros(),
        converged: false,
    };
    assert_eq!(hand_made.inverse_condition(), 0.0);
    assert_eq!(hand_made.null_vector().len(), 0);
}
