//! The large deterministic sweeps of the rotation hard cases, too big for the on-chip checks:
//! ROT-2 (10⁵ random log(exp(r)) with |r| log-uniform in [1e-12, 1]), ROT-3 (10⁴ just below
//! π), ROT-4 (10⁴ random rotations with trace in [−1, −1 + 1e-12]), ROT-8 (10⁶ compositions
//! with the renormalisation policy, and renormalize() against nalgebra's SVD polar factor).

use crate::support_rot3;

use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::random::SplitMix64;
use obscura_core::{Real, Rotation3, UnitQuaternion};
use support_rot3::{eps, m64, max_diff, svd_polar, tol, v64};

/// A unit vector from the generator (rejection from the cube).
fn unit(rng: &mut SplitMix64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let n2 = v.norm_squared();
        if (0.01..=1.0).contains(&n2) {
            return v / n2.sqrt();
        }
    }
}

fn to_s<S: Real>(v: &Vector3<f64>) -> Vector3<S> {
    v.map(S::from_f64)
}

/// max over `count` draws of |log(exp(r)) − r|/|r|, r = θ(draw)·n with the rounded r.
fn worst_log_exp<S: Real>(seed: u64, count: usize, theta: impl Fn(&mut SplitMix64) -> f64) -> f64 {
    let mut rng = SplitMix64::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..count {
        let t = theta(&mut rng);
        let r = to_s::<S>(&(unit(&mut rng) * t));
        let exact = v64(&r);
        let back = v64(&Rotation3::exp(&r).log());
        let e = (back - exact).norm() / exact.norm();
        assert!(e.is_finite(), "non-finite log at θ = {t:e}");
        worst = worst.max(e);
    }
    worst
}

fn rot2<S: Real>() {
    let worst = worst_log_exp::<S>(0x2020, 100_000, |rng| 10f64.powf(rng.uniform(-12.0, 0.0)));
    let limit = tol::<S>(1e-13, 2e-6);
    println!(
        "ROT-2 {}: worst rel error of log(exp(r)) over 1e5 r: {worst:e} (limit {limit:e})",
        S::NAME
    );
    assert!(worst <= limit);
}

fn rot3<S: Real>() {
    // f64: θ from π − 1e-4 down to π − 1e-15; f32: at least 1e-4 below π.
    let (k_lo, k_hi, limit) = if S::MANTISSA_DIGITS > 24 {
        (4.0, 15.0, 1e-12)
    } else {
        (1.0, 4.0, 2e-6)
    };
    let worst = worst_log_exp::<S>(0x3030, 10_000, |rng| {
        std::f64::consts::PI - 10f64.powf(-rng.uniform(k_lo, k_hi))
    });
    println!(
        "ROT-3 {}: worst rel error of log(exp(r)) just below π over 1e4 r: {worst:e} (limit {limit:e})",
        S::NAME
    );
    assert!(worst <= limit);
}

fn rot4<S: Real>() {
    let e = eps::<S>();
    let dmax = if S::MANTISSA_DIGITS > 24 { 1e-6 } else { 1e-3 };
    let mut rng = SplitMix64::new(0x4040);
    let (mut worst_norm, mut worst_matrix) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        let delta = dmax * rng.next_f64();
        let r = to_s::<S>(&(unit(&mut rng) * (std::f64::consts::PI - delta)));
        // Rodrigues near π is orthonormal only to ≈ 17ε, which alone puts R at ≈ 8ε from the
        // nearest rotation; the case is about the conversion, so the input is first brought to
        // the rounding floor (a rounded exact rotation, as in hard-cases).
        let rot = Rotation3::exp(&r).renormalize();
        let q = UnitQuaternion::from_rotation(&rot);
        worst_norm = worst_norm.max((q.norm().to_f64() - 1.0).abs());
        worst_matrix =
            worst_matrix.max(max_diff(&m64(q.to_rotation().matrix()), &m64(rot.matrix())));
    }
    println!(
        "ROT-4 {}: trace ≈ −1: |‖q‖ − 1| ≤ {:.2}ε, |R(q) − R| ≤ {:.2}ε",
        S::NAME,
        worst_norm / e,
        worst_matrix / e
    );
    assert!(worst_norm <= 2.0 * e);
    assert!(worst_matrix <= 8.0 * e);
}

/// ROT-8: 10⁶ products with the policy (renormalize every RENORMALIZE_INTERVAL products); the
/// defect at the end and the worst defect anywhere; renormalize() against the SVD polar factor
/// of its input at checkpoints; a drifted chain without renormalisation, projected at the end;
/// and the quaternion chain.
fn rot8<S: Real>() {
    let e = eps::<S>();
    let r = Vector3::new(
        S::from_f64(3.7e-3),
        S::from_f64(-1.1e-3),
        S::from_f64(2.3e-3),
    );
    let step = Rotation3::exp(&r);
    let qstep = UnitQuaternion::exp(&r);
    let (mut chain, mut q) = (Rotation3::identity(), UnitQuaternion::identity());
    let interval = Rotation3::<S>::RENORMALIZE_INTERVAL;
    let (mut worst_defect, mut worst_polar, mut worst_qnorm) = (0.0f64, 0.0f64, 0.0f64);
    let mut drifted = Rotation3::identity();
    for k in 1..=1_000_000usize {
        chain = chain * step;
        q = q * qstep;
        if k <= 100_000 {
            drifted = drifted * step;
        }
        if k % interval == 0 {
            // The drift peaks just before each renormalisation.
            worst_defect = worst_defect.max(chain.orthonormality_defect().to_f64());
            let before = chain;
            chain = chain.renormalize();
            if k % 65_536 == 0 {
                let reference = svd_polar(&m64(before.matrix()));
                worst_polar = worst_polar.max(max_diff(&m64(chain.matrix()), &reference));
            }
        }
        worst_qnorm = worst_qnorm.max((q.norm().to_f64() - 1.0).abs());
    }
    let final_defect = chain.orthonormality_defect().to_f64();
    let drift = drifted.orthonormality_defect().to_f64();
    let projected = drifted.renormalize();
    let polar_of_drifted = max_diff(&m64(projected.matrix()), &svd_polar(&m64(drifted.matrix())));
    println!(
        "ROT-8 {}: after 1e6 products with the policy ‖RᵀR − I‖_F = {final_defect:e} (worst between \
         renormalisations {worst_defect:e}); renormalize vs SVD polar {worst_polar:e}; 1e5 products \
         without: defect {drift:e}, renormalised vs SVD polar {polar_of_drifted:e}; quaternion chain \
         |‖q‖ − 1| ≤ {worst_qnorm:e}",
        S::NAME
    );
    // hard-cases ROT-8: ≤ 1e-6 (f32) / 1e-14 (f64) after the compositions with the policy (the
    // chain ends on a renormalisation, which leaves at most 8ε); between renormalisations the
    // defect stays below 8ε plus ≈ 1ε per product.
    let limit = tol::<S>(1e-14, 1e-6);
    assert_eq!(
        1_000_000 % interval,
        0,
        "the chain ends on a renormalisation"
    );
    assert!(final_defect <= limit);
    assert!(worst_defect <= (8.0 + 2.0 * interval as f64) * e);
    assert!(worst_polar <= limit);
    assert!(polar_of_drifted <= limit);
    assert!(projected.orthonormality_defect().to_f64() <= 8.0 * e);
    assert!(worst_qnorm <= 4.0 * e);
    // The accumulated rotation is still the power of the step (the policy corrects the shape,
    // not the rotation; each product contributes rounding-level angle errors).
    let exact = Rotation3::exp(&(r * S::from_f64(1e6)));
    let angle = chain.angle_to(&exact).to_f64();
    println!(
        "ROT-8 {}: angle between the chain and exp(1e6·r): {angle:e}",
        S::NAME
    );
    assert!(angle <= 1e6 * 8.0 * e);
}

/// ROT-8 from the other side: a badly drifted matrix (defect 1e-3 in f32, 1e-8 in f64) is
/// taken to the SVD polar factor by try_nearest_rotation and by try_from_matrix.
fn polar_of_noisy<S: Real>() {
    let mut rng = SplitMix64::new(0x8080);
    let amplitude = tol::<S>(1e-8, 1e-3);
    let mut worst = 0.0f64;
    for _ in 0..2_000 {
        let r = to_s::<S>(&(unit(&mut rng) * rng.uniform(0.0, 3.1)));
        let mut m = m64(Rotation3::exp(&r).matrix());
        for x in m.iter_mut() {
            *x += amplitude * rng.uniform(-1.0, 1.0);
        }
        let ms: Matrix3<S> = m.map(S::from_f64);
        let reference = svd_polar(&m64(&ms));
        let p = Rotation3::try_nearest_rotation(&ms).expect("a rotation");
        let v = Rotation3::try_from_matrix(&ms, S::from_f64(1.0)).expect("within tolerance");
        worst = worst
            .max(max_diff(&m64(p.matrix()), &reference))
            .max(max_diff(&m64(v.matrix()), &reference));
    }
    println!(
        "ROT-8 {}: projection of 2000 noisy matrices vs SVD polar: {worst:e}",
        S::NAME
    );
    assert!(worst <= tol::<S>(1e-14, 1e-6));
}

#[test]
fn rot2_f64() {
    rot2::<f64>();
}
#[test]
fn rot2_f32() {
    rot2::<f32>();
}
#[test]
fn rot3_f64() {
    rot3::<f64>();
}
#[test]
fn rot3_f32() {
    rot3::<f32>();
}
#[test]
fn rot4_f64() {
    rot4::<f64>();
}
#[test]
fn rot4_f32() {
    rot4::<f32>();
}
#[test]
fn rot8_f64() {
    rot8::<f64>();
}
#[test]
fn rot8_f32() {
    rot8::<f32>();
}
#[test]
fn rot8_projection_f64() {
    polar_of_noisy::<f64>();
}
#[test]
fn rot8_projection_f32() {
    polar_of_noisy::<f32>();
}
