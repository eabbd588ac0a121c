//! Regression tests for the failures the totality suites (`total_*.rs`) and the cargo-fuzz
//! targets (`core/fuzz`) found, one named test per finding, with the exact input.
//!
//! - `PhongModel::shade` with reflectances near `MAX`: k_d·cos + k_s·lobe overflowed to ∞ and a
//!   zero channel of the light turned it into 0·∞ = NaN, and a finite bound
//!   k_a·L_a + Σ(k_d + k_s)·L_i came out as ∞ (found while writing `phong_all_prop` of
//!   `total_shading`, which asserts both).
//! - `SplitMix64::uniform` left [lo, hi): bounds near ±`MAX` made hi − lo overflow (±∞ or NaN
//!   out), and a sum rounding up returned hi itself (found by `total_checks`, now `total_random`).
//! - `Homography2::try_inverse` of a regular homography whose entries span more than the f32
//!   exponent range returned a singular matrix (found by `total_transform`,
//!   `transform2_all_prop`, on a new random seed).

use obscura_core::linalg::{Point3, Vector3};
use obscura_core::random::SplitMix64;
use obscura_core::shading::{Light, PhongMaterial, PhongModel, Rgb};

fn huge_material_model<S: obscura_core::Real>() -> PhongModel<S, Rgb<S>, 1> {
    let m = PhongMaterial::try_new(
        Rgb::gray(S::ZERO),
        Rgb::gray(S::MAX),
        Rgb::gray(S::MAX),
        S::ZERO,
    )
    .unwrap_or_else(|e| panic!("valid material rejected: {e:?}"));
    let mut model = PhongModel::try_new(m, Rgb::gray(S::ZERO)).unwrap_or_else(|e| panic!("{e:?}"));
    let light = Light::try_directional(
        Vector3::new(S::ZERO, S::ZERO, S::ONE),
        Rgb::new(S::ZERO, S::HALF * S::HALF, S::ONE),
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    model
        .add_light(light)
        .unwrap_or_else(|l| panic!("model full: {l:?}"));
    model
}

fn phong_overflowing_weight<S: obscura_core::Real>() {
    let model = huge_material_model::<S>();
    let z = Vector3::new(S::ZERO, S::ZERO, S::ONE);
    let c = model
        .shade(&Point3::origin(), &z, &z)
        .unwrap_or_else(|e| panic!("{e:?}"));
    // Light (0, ¼, 1) × (k_d + k_s = 2·MAX) at normal incidence: (0, MAX/2, +∞).
    assert_eq!(c.r, S::ZERO, "0·(k_d + k_s) must be 0, got {c:?}");
    assert_eq!(c.g, S::MAX * S::HALF, "{c:?}");
    assert!(c.b == S::INFINITY, "{c:?}");
}

#[test]
fn phong_overflowing_weight_f32() {
    phong_overflowing_weight::<f32>();
}

#[test]
fn phong_overflowing_weight_f64() {
    phong_overflowing_weight::<f64>();
}

#[test]
fn splitmix_uniform_overflowing_width() {
    let mut r = SplitMix64::new(1);
    for _ in 0..100 {
        let x = r.uniform(-f64::MAX, f64::MAX);
        assert!(x.is_finite() && x < f64::MAX, "{x:e}");
    }
}

#[test]
fn splitmix_uniform_never_returns_hi() {
    // 1 + ε·u rounds to 1 + ε for u > ½.
    let mut r = SplitMix64::new(3);
    for _ in 0..100 {
        assert_eq!(r.uniform(1.0, 1.0 + f64::EPSILON), 1.0);
    }
}

/// The f32 homography of `total_transform` (`transform2_all_prop`) whose entries span 1e-7 to
/// 3.4e38: its inverse in unit-norm form lost entries to underflow and came back singular
/// (det 0) as if it were a valid homography; now `Err(Singular)`.
#[test]
fn homography_inverse_beyond_the_exponent_range() {
    use obscura_core::linalg::Matrix3;
    use obscura_core::{Error, Homography2, Transform2};
    let m = Matrix3::new(
        0.0_f32,
        1.609_217_6,
        1.192_092_9e-7,
        0.0,
        -1e30,
        -9.496_303,
        -f32::MAX,
        1.0,
        1.0,
    );
    let h = Homography2::try_from_matrix(&m).unwrap_or_else(|e| panic!("{e:?}"));
    match h.try_inverse() {
        Ok(inv) => {
            let d = inv.matrix().map(f64::from).determinant();
            assert!(d > 0.0, "inverse {inv:?} has det {d:e}");
        }
        Err(e) => assert_eq!(e, Error::Singular),
    }
}

/// `Plane3::through_points` of three exactly dependent points (r = p + q, every sum exact)
/// whose entries span ≈ 1360 binades: lifting the inputs for the triple products rounded the
/// entries of q and r pushed into the subnormal range independently, the rounded points were
/// no longer dependent and the kernel returned a spurious plane (1.39e-124, −1.17e-26,
/// −1.31e-25, −0) that does not contain p (found by `total_homog`, `f64_suite::plane3_joins_prop`,
/// on a random seed). The exact wedge is zero, so the answer is `Degenerate`.
#[test]
fn plane_through_dependent_points_spanning_the_exponent_range() {
    use obscura_core::{Error, Homog3, Plane3};
    let p = [0.0, -7.796792223396669e-101, 2.535500049736705e-101, 0.0];
    let q = [1.0, 1.4287342391028437e-101, 0.0, -f64::MAX];
    let r: [f64; 4] = core::array::from_fn(|i| p[i] + q[i]);
    // The sums are exact (checked against the differences), so r = p + q exactly.
    for i in 0..4 {
        assert_eq!(r[i] - q[i], p[i], "sum {i} not exact");
        assert_eq!(r[i] - p[i], q[i], "sum {i} not exact");
    }
    let h = |v: [f64; 4]| Homog3::new(v[0], v[1], v[2], v[3]);
    let (hp, hq, hr) = (h(p), h(q), h(r));
    let res = Plane3::through_points(&hp, &hq, &hr);
    let tol = 64.0 * f64::EPSILON;
    match res {
        Err(Error::Degenerate) => {}
        Ok(pl) => assert!(
            pl.contains(&hp, tol) && pl.contains(&hq, tol) && pl.contains(&hr, tol),
            "plane {pl:?} not through its points"
        ),
        Err(e) => panic!("unexpected error {e:?}"),
    }
    assert_eq!(res, Err(Error::Degenerate));
    assert_eq!(
        Plane3::through_points_conditioned(&hp, &hq, &hr).map(|c| c.value),
        res
    );
    // Dually, the planes with these coefficients meet in no single point.
    let pl = |v: [f64; 4]| Plane3::new(v[0], v[1], v[2], v[3]);
    assert_eq!(
        Plane3::meet3(&pl(p), &pl(q), &pl(r)),
        Err(Error::Degenerate)
    );
}
