//! The batch kernels' branch-free arctangent against the libm backend: within
//! `ATAN_MAX_ULPS` ulps over 10⁶ arguments spread log-uniformly on 40 decades, both signs,
//! plus the special values, in f64 and f32.

use obscura_core::Real;
use obscura_core::camera::batch::{ATAN_MAX_ULPS, LANES, atan_lanes, atan_ratio_select};
use obscura_core::random::SplitMix64;

fn worst_ulps<S: Real>(seed: u64) -> f64 {
    let mut g = SplitMix64::new(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..(1_000_000 / LANES) {
        let mut x = [S::ZERO; LANES];
        for v in &mut x {
            let m = 10f64.powf(g.uniform(-20.0, 20.0));
            *v = S::from_f64(if g.next_f64() < 0.5 { -m } else { m });
        }
        let a = atan_lanes(&x);
        for (ai, xi) in a.iter().zip(&x) {
            let r = xi.atan();
            let d = (ai.to_f64() - r.to_f64()).abs() / r.ulp().to_f64();
            worst = worst.max(d);
        }
    }
    worst
}

#[test]
fn f64_within_the_stated_bound() {
    let w = worst_ulps::<f64>(1);
    assert!(w <= ATAN_MAX_ULPS, "{w} ulp");
}

#[test]
fn f32_within_the_stated_bound() {
    let w = worst_ulps::<f32>(2);
    assert!(w <= ATAN_MAX_ULPS, "{w} ulp");
}

#[test]
fn special_values() {
    let mut x = [0.5; LANES];
    x[..8].copy_from_slice(&[
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1.0,
        -1.0,
        1e-310,
    ]);
    let a = atan_lanes(&x);
    assert_eq!(a[0].to_bits(), 0.0f64.to_bits());
    assert_eq!(a[1].to_bits(), (-0.0f64).to_bits());
    assert_eq!(a[2], core::f64::consts::FRAC_PI_2);
    assert_eq!(a[3], -core::f64::consts::FRAC_PI_2);
    assert!(a[4].is_nan());
    assert!((a[5] - core::f64::consts::FRAC_PI_4).abs() <= f64::EPSILON);
    assert!((a[6] + core::f64::consts::FRAC_PI_4).abs() <= f64::EPSILON);
    assert_eq!(a[7], 1e-310);
}

/// `atan_ratio_select(ρ, z)` against the backend's atan2(ρ, z) (the angle of the exact ratio):
/// ρ and z each log-uniform on 30 decades, so the ratio covers 60 decades and every band.
fn worst_ratio_ulps<S: Real>(seed: u64) -> f64 {
    let mut g = SplitMix64::new(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..1_000_000 {
        let rho = S::from_f64(10f64.powf(g.uniform(-15.0, 15.0)));
        let z = S::from_f64(10f64.powf(g.uniform(-15.0, 15.0)));
        let r = rho.atan2(z);
        let a = atan_ratio_select(rho, z);
        worst = worst.max((a.to_f64() - r.to_f64()).abs() / r.ulp().to_f64());
    }
    worst
}

#[test]
fn ratio_form_f64_within_the_stated_bound() {
    let w = worst_ratio_ulps::<f64>(3);
    assert!(w <= ATAN_MAX_ULPS, "{w} ulp");
}

#[test]
fn ratio_form_f32_within_the_stated_bound() {
    let w = worst_ratio_ulps::<f32>(4);
    assert!(w <= ATAN_MAX_ULPS, "{w} ulp");
}

#[test]
fn ratio_form_special_values() {
    // On the axis, at 45°, at 90° (z → 0⁺): 0, π/4, π/2.
    assert_eq!(atan_ratio_select(0.0_f64, 1.0).to_bits(), 0.0f64.to_bits());
    assert!((atan_ratio_select(2.0_f64, 2.0) - core::f64::consts::FRAC_PI_4).abs() <= f64::EPSILON);
    assert_eq!(
        atan_ratio_select(1.0_f64, f64::MIN_POSITIVE),
        core::f64::consts::FRAC_PI_2
    );
    assert!(atan_ratio_select(f64::NAN, 1.0).is_nan());
}
