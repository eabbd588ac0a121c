//! `FpuF32` on the host: bit-identical to `f32`/libm for everything except the sine and cosine,
//! and the sine and cosine within the proven bound `FpuF32::SIN_COS_MAX_ULP`.
//!
//! The sweeps here are dense deterministic samples sized for a debug build (a few seconds);
//! the exhaustive run over every f32 in [0, 2¹⁵] is `cargo run --release -p obscura-core
//! --example fpu_exhaustive` (about a minute), whose result the module docs of the backend
//! report. References: libm's f64 `sin`/`cos` (within 1 f64 ulp = 2⁻²⁹ f32 ulp); the mpmath table
//! of the `FPU` checks is run on every backend by `core/checks/tests/fpu_sin_cos_table.rs`.

use obscura_core::Real;
use obscura_core::math::FpuF32;
use proptest::prelude::*;

/// ulp of the f32 binade containing the exact value `v` (2⁻¹⁴⁹ below 2⁻¹²⁶).
fn ulp32(v: f64) -> f64 {
    let e = ((v.abs().to_bits() >> 52) & 0x7ff) as i32 - 1023;
    2f64.powi(e.max(-126) - 23)
}

/// |got − reference| in f32 ulp of the reference (∞ for NaN).
fn ulp_error(got: f32, reference: f64) -> f64 {
    if got.is_nan() {
        return f64::INFINITY;
    }
    (f64::from(got) - reference).abs() / ulp32(reference)
}

/// Same bits, or both NaN.
fn same(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[derive(Default)]
struct Sweep {
    count: u64,
    max_err: f64,
    worst_x: f32,
    correctly_rounded: u64,
}

impl Sweep {
    /// Checks sin, cos and sin_cos at `x` (and the symmetry at −x) against libm's f64.
    fn visit(&mut self, x: f32) {
        let fx = FpuF32(x);
        let (s, c) = fx.sin_cos();
        assert_eq!(
            s.0.to_bits(),
            fx.sin().0.to_bits(),
            "sin_cos vs sin at {x:e}"
        );
        assert_eq!(
            c.0.to_bits(),
            fx.cos().0.to_bits(),
            "sin_cos vs cos at {x:e}"
        );
        let (sn, cn) = (-fx).sin_cos();
        assert_eq!(sn.0.to_bits(), (-s.0).to_bits(), "sin odd at {x:e}");
        assert_eq!(cn.0.to_bits(), c.0.to_bits(), "cos even at {x:e}");
        let xd = f64::from(x);
        let (rs, rc) = (libm::sin(xd), libm::cos(xd));
        for (got, reference) in [(s.0, rs), (c.0, rc)] {
            let e = ulp_error(got, reference);
            if e > self.max_err {
                self.max_err = e;
                self.worst_x = x;
            }
            self.correctly_rounded += u64::from(got == reference as f32);
            self.count += 1;
        }
    }

    fn assert_within_bound(&self, what: &str) {
        assert!(
            self.max_err <= FpuF32::SIN_COS_MAX_ULP,
            "{what}: {:.4} ulp at x = {:e} exceeds the bound {}",
            self.max_err,
            self.worst_x,
            FpuF32::SIN_COS_MAX_ULP
        );
    }

    fn correctly_rounded_fraction(&self) -> f64 {
        self.correctly_rounded as f64 / self.count.max(1) as f64
    }
}

/// Every f32 within `radius` representable steps of `x` (positive x).
fn window(x: f32, radius: u32) -> impl Iterator<Item = f32> {
    let b = x.to_bits();
    (b.saturating_sub(radius)..=b.saturating_add(radius)).map(f32::from_bits)
}

/// The f32 nearest k·π/2 (the reduced argument of its quadrant is tiny), from f64.
fn nearest_multiple(k: u32) -> f32 {
    (f64::from(k) * std::f64::consts::FRAC_PI_2) as f32
}

#[test]
fn kernel_interval_dense_sample_within_bound() {
    let mut sweep = Sweep::default();
    let end = FpuF32::KERNEL_LIMIT.to_bits();
    // Every 257th f32 of [0, π/4] (≈ 4.1·10⁶ inputs, every binade and mantissa pattern class).
    for bits in (0..=end).step_by(257) {
        sweep.visit(f32::from_bits(bits));
    }
    // Every f32 around the places where the analysis is tightest or the branch changes: the
    // tiny threshold, π/6 (sin crosses ½: the ulp halves), π/4 (the largest tail), and the
    // worst inputs of the exhaustive run.
    let worst = [0x3f43_72b0, 0x3f47_b58f].map(f32::from_bits);
    for centre in [
        FpuF32::TINY,
        core::f32::consts::FRAC_PI_6,
        FpuF32::KERNEL_LIMIT,
        worst[0],
        worst[1],
    ] {
        for x in window(centre, 4096) {
            if x <= FpuF32::KERNEL_LIMIT {
                sweep.visit(x);
            }
        }
    }
    sweep.assert_within_bound("kernel interval");
    // Exhaustively: 99.60 % (sin) and 99.96 % (cos) correctly rounded; libm 99.99 %, 99.98 %.
    assert!(sweep.correctly_rounded_fraction() > 0.99);
}

#[test]
fn reduction_range_dense_sample_within_bound() {
    let mut sweep = Sweep::default();
    let lo = FpuF32::KERNEL_LIMIT.to_bits() + 1;
    let hi = FpuF32::REDUCTION_LIMIT.to_bits();
    // Every 251st f32 of (π/4, 2¹⁵] (≈ 5.2·10⁵ inputs).
    for bits in (lo..=hi).step_by(251) {
        sweep.visit(f32::from_bits(bits));
    }
    // Around the first multiples of π/2, the closest approach (x = 252.898…, k = 161) and the
    // top of the range: where the reduced argument is tiny or the quadrant index largest.
    let mut centres: Vec<f32> = (1..=64).map(nearest_multiple).collect();
    centres.extend([
        nearest_multiple(161),
        nearest_multiple(1425),
        nearest_multiple(20860),
        FpuF32::REDUCTION_LIMIT,
        // The worst inputs of the exhaustive run.
        f32::from_bits(0x4691_381a),
        f32::from_bits(0x3f4a_1758),
    ]);
    for c in centres {
        for x in window(c, 256) {
            if x > FpuF32::KERNEL_LIMIT && x <= FpuF32::REDUCTION_LIMIT {
                sweep.visit(x);
            }
        }
    }
    sweep.assert_within_bound("reduction range");
    // Exhaustively: 98.87 % (sin) and 98.74 % (cos) correctly rounded.
    assert!(sweep.correctly_rounded_fraction() > 0.98);
}

#[test]
fn beyond_the_limit_libm_fallback_within_one_ulp() {
    let mut rng = obscura_core::random::SplitMix64::new(7);
    for _ in 0..20_000 {
        // Uniform bit patterns of finite f32 above 2^15.
        let lo = FpuF32::REDUCTION_LIMIT.to_bits() + 1;
        let bits = lo + (rng.next_u64() % u64::from(0x7f80_0000 - lo)) as u32;
        let x = f32::from_bits(bits);
        let (s, c) = FpuF32(x).sin_cos();
        assert_eq!(s.0.to_bits(), libm::sinf(x).to_bits());
        assert_eq!(c.0.to_bits(), libm::cosf(x).to_bits());
        assert!(ulp_error(s.0, libm::sin(f64::from(x))) <= 1.0, "sin {x:e}");
        assert!(ulp_error(c.0, libm::cos(f64::from(x))) <= 1.0, "cos {x:e}");
    }
}

#[test]
fn special_values() {
    let sc = |x: f32| FpuF32(x).sin_cos();
    assert_eq!(sc(0.0).0.0.to_bits(), 0.0f32.to_bits());
    assert_eq!(sc(-0.0).0.0.to_bits(), (-0.0f32).to_bits(), "sin(-0) = -0");
    assert_eq!(FpuF32(-0.0).sin().0.to_bits(), (-0.0f32).to_bits());
    assert_eq!(sc(0.0).1.0, 1.0);
    assert_eq!(sc(-0.0).1.0, 1.0);
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = sc(x);
        assert!(s.0.is_nan() && c.0.is_nan());
        assert!(FpuF32(x).sin().0.is_nan() && FpuF32(x).cos().0.is_nan());
    }
    for bits in [1u32, 2, 0x0040_0000, 0x007f_ffff, 0x0080_0000] {
        let x = f32::from_bits(bits);
        assert_eq!(FpuF32(x).sin().0, x, "sin of a tiny x is x");
        assert_eq!(FpuF32(-x).sin().0, -x);
        assert_eq!(FpuF32(x).cos().0, 1.0);
    }
    assert!(FpuF32(-1.0).sqrt().0.is_nan());
    assert_eq!(FpuF32(-0.0).sqrt().0.to_bits(), (-0.0f32).to_bits());
    assert_eq!(FpuF32(f32::INFINITY).sqrt().0, f32::INFINITY);
}

fn any_f32() -> impl Strategy<Value = f32> {
    any::<u32>().prop_map(f32::from_bits)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    #[test]
    fn arithmetic_is_f32_arithmetic(a in any_f32(), b in any_f32()) {
        let (x, y) = (FpuF32(a), FpuF32(b));
        prop_assert!(same((x + y).0, a + b));
        prop_assert!(same((x - y).0, a - b));
        prop_assert!(same((x * y).0, a * b));
        prop_assert!(same((x / y).0, a / b));
        prop_assert!(same((-x).0, -a));
        let mut z = x;
        z += y;
        z *= y;
        z -= y;
        z /= y;
        prop_assert!(same(z.0, (((a + b) * b) - b) / b));
        prop_assert_eq!(x.partial_cmp(&y), a.partial_cmp(&b));
    }

    #[test]
    fn functions_other_than_sin_cos_and_hypot_are_libm_bit_for_bit(a in any_f32(), b in any_f32(), c in any_f32()) {
        let (x, y, z) = (FpuF32(a), FpuF32(b), FpuF32(c));
        prop_assert!(same(x.sqrt().0, libm::sqrtf(a)));
        prop_assert!(same(x.mul_add(y, z).0, libm::fmaf(a, b, c)));
        prop_assert!(same(x.atan2(y).0, libm::atan2f(a, b)));
        prop_assert!(same(x.atan().0, libm::atanf(a)));
        prop_assert!(same(x.asin().0, libm::asinf(a)));
        prop_assert!(same(x.acos().0, libm::acosf(a)));
        prop_assert!(same(x.tan().0, libm::tanf(a)));
        prop_assert!(same(x.exp().0, libm::expf(a)));
        prop_assert!(same(x.ln().0, libm::logf(a)));
        prop_assert!(same(x.ln_1p().0, libm::log1pf(a)));
        prop_assert!(same(x.exp_m1().0, libm::expm1f(a)));
        prop_assert!(same(x.powf(y).0, libm::powf(a, b)));
        prop_assert!(same(x.floor().0, libm::floorf(a)));
        prop_assert!(same(x.round().0, libm::roundf(a)));
        prop_assert_eq!(x.abs().0.to_bits(), a.abs().to_bits());
        prop_assert_eq!(x.copysign(y).0.to_bits(), a.copysign(b).to_bits());
        // Everything the trait derives agrees with the f32 backend too.
        prop_assert_eq!(x.to_bits_u64(), Real::to_bits_u64(a));
        prop_assert!(same(FpuF32::from_f64(f64::from(a)).0, a));
        prop_assert!(same(x.ulp().0, Real::ulp(a)));
        prop_assert!(same(x.min(y).0, Real::min(a, b)));
        prop_assert!(same(x.max(y).0, Real::max(a, b)));
    }

    /// hypot: within its proven bound of the exact √(a² + b²) (computed in f64, where it is
    /// exact to 2⁻⁵³ relative and then compared with the f32 result's ulp), and IEEE's special
    /// values.
    #[test]
    fn hypot_within_its_proven_bound(a in any_f32(), b in any_f32()) {
        let h = FpuF32(a).hypot(FpuF32(b)).0;
        let reference = libm::hypot(f64::from(a), f64::from(b));
        if a.is_infinite() || b.is_infinite() {
            prop_assert_eq!(h, f32::INFINITY);
        } else if a.is_nan() || b.is_nan() {
            prop_assert!(h.is_nan());
        } else if reference > f64::from(f32::MAX) {
            // The true result overflows f32 unless it rounds down to MAX.
            prop_assert!(h == f32::INFINITY || h == f32::MAX);
        } else {
            let err_ulp = (f64::from(h) - reference).abs() / f64::from(Real::ulp(reference as f32));
            prop_assert!(err_ulp <= FpuF32::HYPOT_MAX_ULP, "hypot({a:e}, {b:e}) = {h:e}, exact {reference:e}: {err_ulp} ulp");
        }
    }

    #[test]
    fn sin_cos_within_bound_on_the_reduction_range(x in -32768.0f32..=32768.0) {
        let (s, c) = FpuF32(x).sin_cos();
        let xd = f64::from(x);
        prop_assert!(ulp_error(s.0, libm::sin(xd)) <= FpuF32::SIN_COS_MAX_ULP);
        prop_assert!(ulp_error(c.0, libm::cos(xd)) <= FpuF32::SIN_COS_MAX_ULP);
    }

    #[test]
    fn sin_cos_within_bound_for_any_bits(bits in 0u32..=FpuF32::REDUCTION_LIMIT.to_bits(), neg in any::<bool>()) {
        let x = if neg { -f32::from_bits(bits) } else { f32::from_bits(bits) };
        let (s, c) = FpuF32(x).sin_cos();
        let xd = f64::from(x);
        prop_assert!(ulp_error(s.0, libm::sin(xd)) <= FpuF32::SIN_COS_MAX_ULP);
        prop_assert!(ulp_error(c.0, libm::cos(xd)) <= FpuF32::SIN_COS_MAX_ULP);
    }
}

#[test]
fn name_and_constants() {
    assert_eq!(FpuF32::NAME, "f32/fpu");
    assert_eq!(FpuF32::EPSILON.0, f32::EPSILON);
    assert_eq!(FpuF32::PI.0, core::f32::consts::PI);
    assert_eq!(format!("{}", FpuF32(1.5)), "1.5");
    assert_eq!(f32::from(FpuF32::from(2.5f32)), 2.5);
}

/// hypot over a dense deterministic sweep (every scale of the exponent range, every ratio
/// b/a in a fine grid including the subnormal range): the measured worst error stays within
/// the proven bound, and the speedup costs less than half an ulp on average.
#[test]
fn hypot_dense_sweep_error() {
    let mut rng = obscura_core::random::SplitMix64::new(99);
    let (mut worst, mut sum, mut n) = (0.0_f64, 0.0_f64, 0u64);
    for e in -149..128 {
        for _ in 0..400 {
            let a = (rng.uniform(1.0, 2.0) * 2f64.powi(e)) as f32;
            let b = (rng.uniform(0.0, 1.0)
                * f64::from(a)
                * if rng.next_u64().is_multiple_of(4) {
                    1e-10
                } else {
                    1.0
                }) as f32;
            let h = FpuF32(a).hypot(FpuF32(b)).0;
            let exact = libm::hypot(f64::from(a), f64::from(b));
            if !h.is_finite() || exact > f64::from(f32::MAX) || exact < f64::from(f32::MIN_POSITIVE)
            {
                continue;
            }
            let err = (f64::from(h) - exact).abs() / f64::from(Real::ulp(exact as f32));
            worst = worst.max(err);
            sum += err;
            n += 1;
        }
    }
    println!(
        "FpuF32::hypot over {n} normal results: max {worst:.3} ulp, mean {:.3} ulp",
        sum / n as f64
    );
    assert!(worst <= FpuF32::HYPOT_MAX_ULP, "{worst}");
    assert!(n > 90_000);
}

/// Independent facts about the constants (not from the script): the first parts are the f32
/// roundings core uses, and the three parts carry π/2 far beyond f64 precision.
#[test]
fn constants_agree_with_core() {
    use core::f32::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4};
    assert_eq!(FpuF32::FRAC_PI_2_PARTS[0].to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(FpuF32::TWO_OVER_PI.to_bits(), FRAC_2_PI.to_bits());
    assert_eq!(FpuF32::KERNEL_LIMIT.to_bits(), FRAC_PI_4.to_bits());
    assert!(f64::from(FpuF32::KERNEL_LIMIT) > std::f64::consts::FRAC_PI_4);
    // C1 + C2 + C3 is π/2 to f64 precision (c1 + c2 is exact in f64; adding c3 rounds once,
    // and FRAC_PI_2 is within half an ulp of π/2), while C1 + C2 alone is not.
    let [c1, c2, c3] = FpuF32::FRAC_PI_2_PARTS.map(f64::from);
    assert!((c1 + c2 + c3 - std::f64::consts::FRAC_PI_2).abs() <= f64::EPSILON);
    assert!((c1 + c2 - std::f64::consts::FRAC_PI_2).abs() > 4.0 * f64::EPSILON);
    // The parts decrease by at least 2^24 each (each is the rounding of the remainder).
    assert!(c2.abs() <= c1 * 2f64.powi(-24) && c3.abs() <= c2.abs() * 2f64.powi(-24));
}
