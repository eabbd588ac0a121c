//! Property suite of the thin lens, for f32 and f64 (hard-cases F32-1 and the thin-lens
//! identities).
//!
//! The lens equation 1/f = 1/o + 1/i is checked exactly on the host: multiplied through by
//! f·o·i it reads E = f·(o + i) − o·i = 0, and for the computed i, E = (f − o)·(i − i*)
//! exactly, so |E| / (|o − f|·|i|) is the relative error of i against the exact solution i*
//! of the binary inputs; E is formed from error-free products and summed exactly. The other references are closed forms
//! in double-double and exact identities (zero blur at the focus distance, monotonicity, the
//! circle of confusion at the depth-of-field limits, the hyperfocal distance).

use crate::support_optics;

use obscura_core::camera::thin_lens::{FarLimit, ThinLens};
use obscura_core::{Error, Real};
use proptest::prelude::*;
use support_optics::{Dd, Worst, fsum, two_prod};

fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

/// F32-1 tolerance for the image distance.
fn image_tol<S: Real>() -> f64 {
    if S::MANTISSA_DIGITS > 24 {
        5.0e-16
    } else {
        3.0e-7
    }
}

/// |f·(o + i) − o·i| / (|o − f|·|i|), with E = f·o + f·i − o·i summed exactly from the exact
/// products (error-free products, Shewchuk summation): the relative error of i.
fn lens_equation_error(f: f64, o: f64, i: f64) -> f64 {
    let (fo, fi, oi) = (two_prod(f, o), two_prod(f, i), two_prod(o, i));
    let e = fsum(&[fo.hi, fo.lo, fi.hi, fi.lo, -oi.hi, -oi.lo]);
    let gap = fsum(&[o, -f]).abs();
    e.abs() / (gap * i.abs())
}

/// The `S` value of `x` as f64 (the exact binary input the lens sees).
fn in_s<S: Real>(x: f64) -> f64 {
    S::from_f64(x).to_f64()
}

/// An object distance relative to f: far beyond, just beyond, just inside, far inside.
fn ratio() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-6.0..6.0f64).prop_map(|e| 1.0 + 10f64.powf(e)),
        (-6.0..-0.0001f64).prop_map(|e| 1.0 - 10f64.powf(e)),
    ]
}

fn image_distance_identity<S: Real>(f: f64, r: f64) -> Result<f64, TestCaseError> {
    let f = in_s::<S>(f);
    let o = in_s::<S>(f * r);
    if o == f || !(o > 0.0) {
        return Ok(0.0);
    }
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::from_f64(2.8)).expect("lens");
    let i = lens
        .image_distance(S::from_f64(o))
        .expect("o != f")
        .to_f64();
    prop_assert_eq!(i > 0.0, o > f, "real image iff o > f");
    let e = lens_equation_error(f, o, i);
    prop_assert!(e <= image_tol::<S>(), "rel {e:e} at f {f}, o {o}");
    Ok(e)
}

/// object_distance inverts image_distance; the magnification is −i/o (double-double).
fn conjugates<S: Real>(f: f64, r: f64) -> Result<(), TestCaseError> {
    let (f, o) = (in_s::<S>(f), in_s::<S>(f * r));
    if o == f {
        return Ok(());
    }
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::ONE).expect("lens");
    let i = lens.image_distance(S::from_f64(o)).expect("i");
    if i > S::ZERO {
        let back = lens.object_distance(i).expect("o").to_f64();
        // i carries 2 roundings; o' = f·i/(i − f) amplifies them by |o − f|/f.
        let limit = 4.0 * eps::<S>() * (1.0 + (o - f).abs() / f);
        prop_assert!(((back - o) / o).abs() <= limit, "{back} vs {o}");
    }
    let m = lens.magnification(S::from_f64(o)).expect("m").to_f64();
    let exact = Dd::from(f).div(Dd::from(f).sub(Dd::from(o))).value();
    prop_assert!(
        ((m - exact) / exact).abs() <= 2.0 * eps::<S>(),
        "{m} vs {exact}"
    );
    Ok(())
}

/// c = A·|Z − o|/Z·f/(o − f) in double-double.
fn coc_reference(f: f64, n: f64, o: f64, z: f64) -> f64 {
    let a = Dd::from(f).div(Dd::from(n));
    let defocus = Dd::from(z).sub(Dd::from(o));
    let defocus = if defocus.hi < 0.0 {
        defocus.neg()
    } else {
        defocus
    };
    a.mul(defocus)
        .div(Dd::from(z))
        .mul(Dd::from(f))
        .div(Dd::from(o).sub(Dd::from(f)))
        .value()
}

/// Circle of confusion: the closed form, zero at the focus, decreasing before it and
/// increasing beyond it.
fn circle_of_confusion<S: Real>(
    f: f64,
    n: f64,
    r: f64,
    z1: f64,
    z2: f64,
) -> Result<(), TestCaseError> {
    let (f, n) = (in_s::<S>(f), in_s::<S>(n));
    let o = in_s::<S>(f * r);
    if !(o > f) {
        return Ok(());
    }
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::from_f64(n)).expect("lens");
    let os = S::from_f64(o);
    prop_assert_eq!(lens.circle_of_confusion(os, os), Ok(S::ZERO));
    let (za, zb) = (in_s::<S>(o * z1.min(z2)), in_s::<S>(o * z1.max(z2)));
    let ca = lens.circle_of_confusion(S::from_f64(za), os).expect("c");
    let cb = lens.circle_of_confusion(S::from_f64(zb), os).expect("c");
    prop_assert!(ca >= S::ZERO && cb >= S::ZERO);
    if zb <= o {
        prop_assert!(ca >= cb, "not decreasing before the focus: {ca} < {cb}");
    }
    if za >= o {
        prop_assert!(ca <= cb, "not increasing beyond the focus: {ca} > {cb}");
    }
    for (z, c) in [(za, ca), (zb, cb)] {
        let reference = coc_reference(f, n, o, z);
        if reference > 0.0 && reference < S::MAX.to_f64() {
            let rel = ((c.to_f64() - reference) / reference).abs();
            prop_assert!(rel <= 8.0 * eps::<S>(), "rel {rel:e}");
        }
    }
    Ok(())
}

/// Depth of field: near ≤ o ≤ far, the circle of confusion at each finite limit equals the
/// acceptable one (to the limit's conditioning), focusing at H gives an infinite far limit
/// and a near limit of H/2.
fn depth_of_field<S: Real>(f: f64, n: f64, r: f64, coc_rel: f64) -> Result<(), TestCaseError> {
    let (f, n) = (in_s::<S>(f), in_s::<S>(n));
    let o = in_s::<S>(f * r);
    let coc = in_s::<S>(f * coc_rel);
    if !(o > f) {
        return Ok(());
    }
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::from_f64(n)).expect("lens");
    let (os, cs) = (S::from_f64(o), S::from_f64(coc));
    let dof = lens.depth_of_field(os, cs).expect("dof");
    prop_assert!(dof.near <= os && dof.near > S::ZERO);
    prop_assert!(dof.contains(os));
    let h = lens.hyperfocal_distance(cs).expect("H");
    if os >= h {
        prop_assert_eq!(dof.far, FarLimit::Infinite);
    }
    let at_limit = |z: S| -> f64 {
        let c = lens.circle_of_confusion(z, os).expect("c").to_f64();
        (c - coc).abs() / coc
    };
    // d ln c / d ln Z = −o/(o − Z) near the focus: the tolerance carries it.
    let cond = |z: f64| 1.0 + o / (o - z).abs().max(f64::MIN_POSITIVE);
    let near = dof.near.to_f64();
    if near < o {
        prop_assert!(
            at_limit(dof.near) <= 16.0 * eps::<S>() * cond(near),
            "near {near}"
        );
    }
    match dof.far {
        FarLimit::Finite(far) => {
            prop_assert!(far >= os && os < h);
            let fd = far.to_f64();
            if fd > o {
                prop_assert!(
                    at_limit(far) <= 16.0 * eps::<S>() * cond(fd) * (1.0 + fd / o),
                    "far {fd}"
                );
            }
        }
        FarLimit::Infinite => {}
    }
    // Focused at the hyperfocal distance: infinite far limit, near limit H/2.
    let at_h = lens.depth_of_field(h, cs).expect("dof at H");
    prop_assert_eq!(at_h.far, FarLimit::Infinite);
    let rel = ((at_h.near.to_f64() - h.to_f64() / 2.0) / (h.to_f64() / 2.0)).abs();
    prop_assert!(rel <= 8.0 * eps::<S>(), "near at H: rel {rel:e}");
    // H against double-double f²/(N·c) + f.
    let hd = Dd::from(f)
        .mul(Dd::from(f))
        .div(Dd::from(n).mul(Dd::from(coc)))
        .add(Dd::from(f))
        .value();
    prop_assert!(((h.to_f64() - hd) / hd).abs() <= 4.0 * eps::<S>());
    Ok(())
}

/// Invalid inputs are the documented errors.
fn errors<S: Real>(f: f64, bad: f64) -> Result<(), TestCaseError> {
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::from_f64(4.0)).expect("lens");
    let fs = lens.focal_length();
    prop_assert_eq!(lens.image_distance(fs), Err(Error::AtInfinity));
    prop_assert_eq!(lens.magnification(fs), Err(Error::AtInfinity));
    prop_assert_eq!(lens.object_distance(fs), Err(Error::AtInfinity));
    let b = S::from_f64(bad);
    if !(b > S::ZERO) {
        prop_assert_eq!(lens.image_distance(b), Err(Error::InvalidParameter));
        prop_assert!(lens.circle_of_confusion(b, fs * S::TWO).is_err());
        prop_assert!(ThinLens::<S>::try_new(b, S::ONE).is_err());
        prop_assert!(ThinLens::<S>::try_new(S::ONE, b).is_err());
        prop_assert!(lens.hyperfocal_distance(b).is_err());
        prop_assert!(lens.blur_radius_px(fs * S::TWO, fs * S::TWO, b).is_err());
    }
    // A focus distance at or inside f has no defocus model.
    prop_assert!(lens.depth_of_field(fs, S::ONE).is_err());
    prop_assert!(lens.circle_of_confusion(fs, fs * S::HALF).is_err());
    prop_assert_eq!(lens.image_distance(S::INFINITY), Ok(fs));
    Ok(())
}

/// The blur radius in pixels is c/(2·pitch).
fn blur_radius<S: Real>(f: f64, r: f64, z: f64, pitch: f64) -> Result<(), TestCaseError> {
    let f = in_s::<S>(f);
    let o = in_s::<S>(f * r);
    if !(o > f) {
        return Ok(());
    }
    let lens = ThinLens::<S>::try_new(S::from_f64(f), S::from_f64(2.0)).expect("lens");
    let (os, zs, ps) = (S::from_f64(o), S::from_f64(o * z), S::from_f64(pitch));
    let c = lens.circle_of_confusion(zs, os).expect("c").to_f64();
    let px = lens.blur_radius_px(zs, os, ps).expect("px").to_f64();
    let expect = c / (2.0 * ps.to_f64());
    prop_assert!((px - expect).abs() <= 2.0 * eps::<S>() * expect);
    Ok(())
}

macro_rules! thin_lens_suite {
    ($m:ident, $S:ty) => {
        mod $m {
            use super::*;

            type S = $S;

            proptest! {
                #![proptest_config(ProptestConfig { cases: 2048, failure_persistence: None, ..ProptestConfig::default() })]

                #[test]
                fn lens_equation_holds(f in 1.0e-3..1.0e3f64, r in ratio()) {
                    image_distance_identity::<S>(f, r)?;
                }

                #[test]
                fn conjugates_and_magnification(f in 1.0e-3..1.0e3f64, r in ratio()) {
                    conjugates::<S>(f, r)?;
                }

                #[test]
                fn circle_of_confusion_shape(
                    f in 1.0e-3..1.0f64,
                    n in 1.0..22.0f64,
                    r in 1.01..1.0e4f64,
                    z1 in 1.0e-3..1.0e3f64,
                    z2 in 1.0e-3..1.0e3f64,
                ) {
                    circle_of_confusion::<S>(f, n, r, z1, z2)?;
                }

                #[test]
                fn depth_of_field_limits(
                    f in 1.0e-3..1.0f64,
                    n in 1.0..22.0f64,
                    r in prop_oneof![1.01..100.0f64, 100.0..1.0e6f64],
                    coc_rel in 1.0e-5..1.0e-2f64,
                ) {
                    depth_of_field::<S>(f, n, r, coc_rel)?;
                }

                #[test]
                fn invalid_inputs(
                    f in 1.0e-3..1.0e3f64,
                    bad in prop_oneof![Just(0.0), Just(-0.0), Just(f64::NAN), Just(f64::NEG_INFINITY), -1.0e3..1.0e3f64],
                ) {
                    errors::<S>(f, bad)?;
                }

                #[test]
                fn blur_radius_in_pixels(f in 1.0e-3..1.0f64, r in 1.01..1.0e3f64, z in 0.01..100.0f64, pitch in 1.0e-7..1.0e-4f64) {
                    blur_radius::<S>(f, r, z, pitch)?;
                }
            }

            /// F32-1: objects k ulp from f (k = ±1..±2000), reported.
            #[test]
            fn image_distance_ulps_from_f() {
                let mut worst = Worst::new(format!("{} F32-1 image distance k ulp from f: max rel err", stringify!($S)), image_tol::<S>());
                for f in [0.035, 0.05, 1.0, 3.7, 1234.5] {
                    let fs = <S as Real>::from_f64(f);
                    let lens = ThinLens::try_new(fs, 2.0 as S).expect("lens");
                    for k in (1..=2000).chain([1 << 20]) {
                        for sign in [1.0 as S, -1.0] {
                            let o = fs + sign * (k as S) * fs.ulp();
                            let i = lens.image_distance(o).expect("o != f");
                            let e = lens_equation_error(fs.to_f64(), o.to_f64(), i.to_f64());
                            worst.add(e, (f, k, sign));
                        }
                    }
                }
            }
        }
    };
}

thin_lens_suite!(f32_suite, f32);
thin_lens_suite!(f64_suite, f64);
