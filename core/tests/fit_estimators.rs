//! The estimators of `obscura_core::fit`, each for f32 and f64: exact recovery of a random
//! transform of the class from noise-free correspondences (minimal and over-determined),
//! invariance to point order, degenerate inputs rejected with the right error, residual
//! diagnostics against an independent f64 evaluation, and least-squares optimality on noisy
//! data against independent references (closed forms, normal equations solved in f64 by
//! nalgebra's LU, perturbation of the optimum).

use crate::support_xform2;

use nalgebra::{Matrix3, Point2, SMatrix, SVector, Vector2};
use obscura_core::fit::{self, Residuals};
use obscura_core::{
    Affine2, Error, Homography2, Real, Rigid2, Similarity2, Transform2, Translation2,
};
use proptest::prelude::*;
use support_xform2::*;

/// One estimator under test.
trait Estimator<S: Real> {
    type T: Sample<S>;
    const MIN: usize;
    /// Whether sampled source sets may be moved away from the origin (not for homographies,
    /// whose sampled perspective row is sized for [−1, 1]²).
    const OFFSET: bool;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error>;
}

struct TranslationEst;
struct RigidEst;
struct SimilarityEst;
struct AffineEst;
struct HomographyEst;

impl<S: Real> Estimator<S> for TranslationEst {
    type T = Translation2<S>;
    const MIN: usize = 1;
    const OFFSET: bool = true;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error> {
        fit::translation2(src, dst).map(|f| (f.transform, f.residuals))
    }
}
impl<S: Real> Estimator<S> for RigidEst {
    type T = Rigid2<S>;
    const MIN: usize = 2;
    const OFFSET: bool = true;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error> {
        fit::rigid2(src, dst).map(|f| (f.transform, f.residuals))
    }
}
impl<S: Real> Estimator<S> for SimilarityEst {
    type T = Similarity2<S>;
    const MIN: usize = 2;
    const OFFSET: bool = true;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error> {
        fit::similarity2(src, dst).map(|f| (f.transform, f.residuals))
    }
}
impl<S: Real> Estimator<S> for AffineEst {
    type T = Affine2<S>;
    const MIN: usize = 3;
    const OFFSET: bool = true;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error> {
        fit::affine2(src, dst).map(|f| (f.transform, f.residuals))
    }
}
impl<S: Real> Estimator<S> for HomographyEst {
    type T = Homography2<S>;
    const MIN: usize = 4;
    const OFFSET: bool = false;
    fn fit(src: &[Point2<S>], dst: &[Point2<S>]) -> Result<(Self::T, Residuals<S>), Error> {
        fit::homography2(src, dst).map(|f| (f.transform, f.residuals))
    }
}

/// Up to 12 well-spread points: the corners of a square (jittered by ≤ 0.25), then free points
/// of [−1, 1]²; moved to `offset` and scaled by `spread` where the estimator allows it.
fn cloud<S: Real, E: Estimator<S>>(
    jitter: &[f64; 24],
    offset: (f64, f64),
    spread: f64,
) -> Vec<Point2<f64>> {
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut pts: Vec<Point2<f64>> = (0..12)
        .map(|i| {
            let (jx, jy) = (jitter[2 * i], jitter[2 * i + 1]);
            if i < 4 {
                Point2::new(
                    corners[i].0 * 0.8 + 0.25 * jx,
                    corners[i].1 * 0.8 + 0.25 * jy,
                )
            } else {
                Point2::new(jx, jy)
            }
        })
        .collect();
    if E::OFFSET {
        for p in &mut pts {
            *p = Point2::new(offset.0 + spread * p.x, offset.1 + spread * p.y);
        }
    }
    pts
}

fn to_s<S: Real>(pts: &[Point2<f64>]) -> Vec<Point2<S>> {
    pts.iter().map(|p| pt::<S>(p.x, p.y)).collect()
}

/// The largest |coordinate| of a set (scale of absolute tolerances).
fn magnitude(pts: &[Point2<f64>]) -> f64 {
    pts.iter()
        .fold(1.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
}

/// Noise-free recovery from the first `n` points, and invariance to their order.
fn recovery<S: Real, E: Estimator<S>>(
    u: &[f64; 8],
    jitter: &[f64; 24],
    n: usize,
    offset: (f64, f64),
    spread: f64,
) -> Result<(), TestCaseError> {
    let truth = E::T::sample_matrix(u);
    let src64: Vec<_> = cloud::<S, E>(jitter, offset, spread)
        .into_iter()
        .take(n)
        .collect();
    let dst64: Vec<_> = src64.iter().map(|p| apply64(&truth, p)).collect();
    let (src, dst) = (to_s::<S>(&src64), to_s::<S>(&dst64));
    let (t, r) = E::fit(&src, &dst).map_err(|e| TestCaseError::fail(format!("n = {n}: {e:?}")))?;
    let scale = magnitude(&src64).max(magnitude(&dst64));
    // Input rounding of ≈ ε·scale on spread-sized baselines, amplified by cond ≤ 4.
    let k = 2048.0 * scale / spread.min(1.0);
    prop_assert!(
        map_distance(&m64(&t.matrix()), &truth) <= tol::<S>(k, 1.0),
        "n = {}: {:e}",
        n,
        map_distance(&m64(&t.matrix()), &truth)
    );
    prop_assert!(
        r.max.to_f64() <= tol::<S>(k, scale),
        "max residual {:e}",
        r.max.to_f64()
    );
    prop_assert!(r.rms <= r.max && r.count == n);
    // Order: reversed and rotated by one.
    let mut rev_s = src.clone();
    let mut rev_d = dst.clone();
    rev_s.reverse();
    rev_d.reverse();
    rev_s.rotate_left(1);
    rev_d.rotate_left(1);
    let (t2, _) = E::fit(&rev_s, &rev_d).unwrap();
    prop_assert!(map_distance(&m64(&t2.matrix()), &m64(&t.matrix())) <= tol::<S>(k, 1.0));
    Ok(())
}

/// Reported residuals against an independent f64 evaluation of the returned transform.
fn diagnostics<S: Real, E: Estimator<S>>(
    u: &[f64; 8],
    jitter: &[f64; 24],
    noise: &[f64; 24],
) -> Result<(), TestCaseError> {
    let truth = E::T::sample_matrix(u);
    let src64 = cloud::<S, E>(jitter, (0.0, 0.0), 1.0);
    let dst64: Vec<_> = src64
        .iter()
        .enumerate()
        .map(|(i, p)| {
            apply64(&truth, p) + Vector2::new(0.02 * noise[2 * i], 0.02 * noise[2 * i + 1])
        })
        .collect();
    let (src, dst) = (to_s::<S>(&src64), to_s::<S>(&dst64));
    let (t, r) = E::fit(&src, &dst).unwrap();
    let m = m64(&t.matrix());
    let d: Vec<f64> = src
        .iter()
        .zip(&dst)
        .map(|(p, q)| (apply64(&m, &p64(p)) - p64(q)).norm())
        .collect();
    let max = d.iter().cloned().fold(0.0, f64::max);
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    let t_abs = tol::<S>(256.0, magnitude(&dst64));
    prop_assert!(
        (r.max.to_f64() - max).abs() <= t_abs,
        "max {:e} vs {:e}",
        r.max.to_f64(),
        max
    );
    prop_assert!(
        (r.rms.to_f64() - rms).abs() <= t_abs,
        "rms {:e} vs {:e}",
        r.rms.to_f64(),
        rms
    );
    // The residuals of a least-squares fit to data with noise ≤ 0.02 per axis stay near it.
    prop_assert!(rms <= 0.06);
    // The public `residuals` function agrees with the fit's.
    let again = fit::residuals(&t, &src, &dst).unwrap();
    prop_assert_eq!(again, r);
    Ok(())
}

fn degenerate<S: Real, E: Estimator<S>>(
    u: &[f64; 8],
    jitter: &[f64; 24],
) -> Result<(), TestCaseError> {
    let truth = E::T::sample_matrix(u);
    let src64 = cloud::<S, E>(jitter, (0.0, 0.0), 1.0);
    let dst64: Vec<_> = src64.iter().map(|p| apply64(&truth, p)).collect();
    let (src, dst) = (to_s::<S>(&src64), to_s::<S>(&dst64));
    prop_assert_eq!(
        E::fit(&src[..5], &dst[..6]).err(),
        Some(Error::LengthMismatch)
    );
    prop_assert_eq!(
        E::fit(&src[..E::MIN - 1], &dst[..E::MIN - 1]).err(),
        Some(Error::TooFewPoints)
    );
    let mut bad = dst.clone();
    bad[2].y = S::NAN;
    prop_assert_eq!(E::fit(&src, &bad).err(), Some(Error::NotFinite));
    bad[2].y = S::INFINITY;
    prop_assert_eq!(E::fit(&src, &bad).err(), Some(Error::NotFinite));
    Ok(())
}

macro_rules! estimator_suite {
    ($name:ident, $s:ty, $e:ty) => {
        mod $name {
            use super::*;
            type S = $s;
            type E = $e;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(64))]
                #[test]
                fn recovers_noise_free_transforms(
                    u in params(),
                    jitter in proptest::array::uniform24(-1.0f64..1.0),
                    extra in 0usize..3,
                    offset in (-20.0f64..20.0, -20.0f64..20.0),
                    spread in 0.5f64..5.0,
                ) {
                    let min = <E as Estimator<S>>::MIN;
                    let n = [min, min + 1, 12][extra];
                    recovery::<S, E>(&u, &jitter, n, offset, spread)?;
                }
                #[test]
                fn residual_diagnostics_are_correct(
                    u in params(),
                    jitter in proptest::array::uniform24(-1.0f64..1.0),
                    noise in proptest::array::uniform24(-1.0f64..1.0),
                ) {
                    diagnostics::<S, E>(&u, &jitter, &noise)?;
                }
                #[test]
                fn bad_inputs_are_rejected(u in params(), jitter in proptest::array::uniform24(-1.0f64..1.0)) {
                    degenerate::<S, E>(&u, &jitter)?;
                }
            }
        }
    };
}

estimator_suite!(translation_f32, f32, TranslationEst);
estimator_suite!(translation_f64, f64, TranslationEst);
estimator_suite!(rigid_f32, f32, RigidEst);
estimator_suite!(rigid_f64, f64, RigidEst);
estimator_suite!(similarity_f32, f32, SimilarityEst);
estimator_suite!(similarity_f64, f64, SimilarityEst);
estimator_suite!(affine_f32, f32, AffineEst);
estimator_suite!(affine_f64, f64, AffineEst);
estimator_suite!(homography_f32, f32, HomographyEst);
estimator_suite!(homography_f64, f64, HomographyEst);

/// Noisy correspondences for the optimality tests: a fixed similarity-ish map plus noise.
fn noisy(seed: u64, n: usize) -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
    let mut rng = obscura_core::random::SplitMix64::new(seed);
    let src: Vec<_> = (0..n)
        .map(|_| Point2::new(rng.uniform(-3.0, 7.0), rng.uniform(1.0, 4.0)))
        .collect();
    let dst = src
        .iter()
        .map(|p| {
            Point2::new(
                1.3 * p.x - 0.4 * p.y + 2.0 + rng.uniform(-0.05, 0.05),
                0.5 * p.x + 1.1 * p.y - 1.0 + rng.uniform(-0.05, 0.05),
            )
        })
        .collect();
    (src, dst)
}

fn cost(m: &Matrix3<f64>, src: &[Point2<f64>], dst: &[Point2<f64>]) -> f64 {
    src.iter()
        .zip(dst)
        .map(|(p, q)| (apply64(m, p) - q).norm_squared())
        .sum()
}

fn affine_m(a: f64, b: f64, c: f64, d: f64, tx: f64, ty: f64) -> Matrix3<f64> {
    Matrix3::new(a, b, tx, c, d, ty, 0.0, 0.0, 1.0)
}

/// Each least-squares estimate is the minimum of its cost: independent references in f64.
fn optimality<S: Real>(seed: u64) {
    let (src64, dst64) = noisy(seed, 30);
    let (src, dst) = (to_s::<S>(&src64), to_s::<S>(&dst64));
    // Inputs are rounded to S; compare against references computed from the rounded inputs.
    let (src64, dst64): (Vec<_>, Vec<_>) =
        (src.iter().map(p64).collect(), dst.iter().map(p64).collect());
    let rel = 512.0 * eps::<S>();

    // Translation: the mean of the differences.
    let t = fit::translation2(&src, &dst)
        .unwrap()
        .transform
        .vector
        .map(|x| x.to_f64());
    let mean = src64
        .iter()
        .zip(&dst64)
        .map(|(p, q)| q - p)
        .sum::<Vector2<f64>>()
        / 30.0;
    assert!((t - mean).norm() <= rel * 10.0, "translation {t} vs {mean}");

    // Affine: normal equations of the 6 parameters, solved by nalgebra's LU in f64.
    let mut ata = SMatrix::<f64, 3, 3>::zeros();
    let mut atb = SMatrix::<f64, 3, 2>::zeros();
    for (p, q) in src64.iter().zip(&dst64) {
        let row = SVector::<f64, 3>::new(p.x, p.y, 1.0);
        ata += row * row.transpose();
        atb += row * nalgebra::RowVector2::new(q.x, q.y);
    }
    let x = ata.lu().solve(&atb).unwrap();
    let reference = affine_m(
        x[(0, 0)],
        x[(1, 0)],
        x[(0, 1)],
        x[(1, 1)],
        x[(2, 0)],
        x[(2, 1)],
    );
    let a = fit::affine2(&src, &dst).unwrap().transform;
    let got = m64(&a.matrix());
    assert!(
        (got - reference).abs().max() <= rel * 100.0,
        "affine {got} vs {reference}"
    );

    // Rigid and similarity: perturbing any parameter of the estimate raises the cost.
    let perturbed_min =
        |m: &Matrix3<f64>, params: &dyn Fn(&[f64; 4]) -> Matrix3<f64>, p0: [f64; 4]| {
            let c0 = cost(m, &src64, &dst64);
            for k in 0..4 {
                for h in [-1e-3, 1e-3] {
                    let mut p = p0;
                    p[k] += h;
                    let c = cost(&params(&p), &src64, &dst64);
                    assert!(c >= c0 * (1.0 - rel), "parameter {k} by {h}: {c} < {c0}");
                }
            }
        };
    let r = fit::rigid2(&src, &dst).unwrap().transform;
    let rigid = |p: &[f64; 4]| {
        let (s, c) = p[0].sin_cos();
        affine_m(c, -s, s, c, p[1], p[2])
    };
    let p0 = [
        r.rotation.angle().to_f64(),
        r.translation.x.to_f64(),
        r.translation.y.to_f64(),
        0.0,
    ];
    perturbed_min(&m64(&r.matrix()), &rigid, p0);
    let s = fit::similarity2(&src, &dst).unwrap().transform;
    let sim = |p: &[f64; 4]| {
        let (sn, c) = p[0].sin_cos();
        let k = p[3];
        affine_m(k * c, -k * sn, k * sn, k * c, p[1], p[2])
    };
    let p0 = [
        s.rotation().angle().to_f64(),
        s.translation().x.to_f64(),
        s.translation().y.to_f64(),
        s.scale().to_f64(),
    ];
    perturbed_min(&m64(&s.matrix()), &sim, p0);
    // Umeyama closed form in f64, written independently: z = Σ conj(a)b / Σ|a|².
    let cs = src64.iter().map(|p| p.coords).sum::<Vector2<f64>>() / 30.0;
    let cd = dst64.iter().map(|p| p.coords).sum::<Vector2<f64>>() / 30.0;
    let (mut re, mut im, mut den) = (0.0, 0.0, 0.0);
    for (p, q) in src64.iter().zip(&dst64) {
        let (a, b) = (p.coords - cs, q.coords - cd);
        re += a.x * b.x + a.y * b.y;
        im += a.x * b.y - a.y * b.x;
        den += a.norm_squared();
    }
    assert!((s.scale().to_f64() - re.hypot(im) / den).abs() <= rel * 4.0);
    assert!((s.rotation().angle().to_f64() - im.atan2(re)).abs() <= rel * 4.0);
}

#[test]
fn least_squares_optimality_f32() {
    for seed in 1..20 {
        optimality::<f32>(seed);
    }
}

#[test]
fn least_squares_optimality_f64() {
    for seed in 1..20 {
        optimality::<f64>(seed);
    }
}

fn degenerate_configurations<S: Real>() {
    let p = |x: f64, y: f64| pt::<S>(x, y);
    let same = vec![p(3.0, 4.0); 5];
    let spread: Vec<_> = (0..5)
        .map(|i| p(f64::from(i), f64::from(i * i % 3)))
        .collect();
    for (a, b) in [(&same, &spread), (&spread, &same)] {
        assert_eq!(fit::rigid2(a, b).err(), Some(Error::Degenerate));
        assert_eq!(fit::similarity2(a, b).err(), Some(Error::Degenerate));
        assert_eq!(fit::affine2(a, b).err(), Some(Error::Degenerate));
        assert_eq!(fit::homography2(a, b).err(), Some(Error::Degenerate));
    }
    // Translation is never degenerate.
    assert!(fit::translation2(&same, &spread).is_ok());
    // Collinear sets (on a line of slope 0.7 through (1, 2)).
    let line: Vec<_> = (0..6)
        .map(|i| p(1.0 + f64::from(i), 2.0 + 0.7 * f64::from(i)))
        .collect();
    let other: Vec<_> = (0..6)
        .map(|i| p(f64::from(i), f64::from(i * i % 5)))
        .collect();
    assert_eq!(fit::affine2(&line, &other).err(), Some(Error::Degenerate));
    assert_eq!(fit::affine2(&other, &line).err(), Some(Error::Degenerate));
    assert_eq!(
        fit::homography2(&line, &other).err(),
        Some(Error::Degenerate)
    );
    assert_eq!(
        fit::homography2(&other, &line).err(),
        Some(Error::Degenerate)
    );
    // Rigid and similarity fit collinear sets (two distinct points suffice).
    assert!(fit::similarity2(&line, &line).is_ok());
    // Four points with a repeated one, and with three collinear.
    let square = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
    let quad = [p(0.0, 0.0), p(2.0, 0.0), p(1.5, 1.0), p(0.5, 1.0)];
    let repeated = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)];
    let three = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(0.0, 1.0)];
    assert_eq!(
        fit::homography2_from_4(&repeated, &quad).err(),
        Some(Error::Degenerate)
    );
    assert_eq!(
        fit::homography2_from_4(&three, &quad).err(),
        Some(Error::Degenerate)
    );
    assert_eq!(
        fit::homography2_from_4(&square, &three).err(),
        Some(Error::Degenerate)
    );
    assert_eq!(
        fit::affine2_from_3(
            &[square[0], square[1], square[1]],
            &[quad[0], quad[1], quad[2]]
        )
        .err(),
        Some(Error::Degenerate)
    );
    assert_eq!(
        fit::similarity2_from_2(&[square[1], square[1]], &[quad[0], quad[1]]).err(),
        Some(Error::Degenerate)
    );
    // The fixed-array entry points are the slice functions.
    assert_eq!(
        fit::homography2_from_4(&square, &quad),
        fit::homography2(&square, &quad)
    );
    assert_eq!(
        fit::affine2_from_3(
            &[square[0], square[1], square[2]],
            &[quad[0], quad[1], quad[2]]
        ),
        fit::affine2(&square[..3], &quad[..3])
    );
    assert_eq!(
        fit::similarity2_from_2(&[square[0], square[2]], &[quad[0], quad[2]]),
        fit::similarity2(&[square[0], square[2]], &[quad[0], quad[2]])
    );
    // Empty input.
    assert_eq!(
        fit::translation2::<S>(&[], &[]).err(),
        Some(Error::TooFewPoints)
    );
    assert_eq!(
        fit::residuals(&Translation2::<S>::identity(), &[], &[]).err(),
        Some(Error::TooFewPoints)
    );
}

#[test]
fn degenerate_configurations_f32() {
    degenerate_configurations::<f32>();
}

#[test]
fn degenerate_configurations_f64() {
    degenerate_configurations::<f64>();
}

/// A source point that the fitted homography sends to infinity has residual +∞ (not NaN).
#[test]
fn residual_at_infinity_is_infinite() {
    let h = Homography2::<f64>::try_from_matrix(&Matrix3::new(
        1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0,
    ))
    .unwrap();
    let src = [Point2::new(-1.0, 0.0), Point2::new(0.0, 0.0)];
    let dst = [Point2::new(0.0, 0.0), Point2::new(0.0, 0.0)];
    let r = fit::residuals(&h, &src, &dst).unwrap();
    assert_eq!(r.max, f64::INFINITY);
    assert_eq!(r.rms, f64::INFINITY);
}

/// Large, far-from-origin inputs in f32 do not overflow the sums (centred and scaled first).
#[test]
fn huge_coordinates_f32() {
    let src: Vec<Point2<f32>> = (0..8)
        .map(|i| Point2::new(1e30 + 1e28 * i as f32, -1e30 + 3e27 * (i * i) as f32))
        .collect();
    let dst: Vec<Point2<f32>> = src
        .iter()
        .map(|p| Point2::new(2.0 * p.x, 2.0 * p.y))
        .collect();
    let f = fit::similarity2(&src, &dst).unwrap();
    assert!((f.transform.scale() - 2.0).abs() < 1e-5);
    let a = fit::affine2(&src, &dst).unwrap();
    assert!((a.transform.linear()[(0, 0)] - 2.0).abs() < 1e-4);
}
