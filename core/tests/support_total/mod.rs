//! Shared machinery of the totality suites (`core/tests/total_*.rs`): adversarial scalar
//! strategies for every backend, composite generators (points, vectors, matrices, coefficient
//! sets, point sets), the contract assertions (documented error variants, finiteness of `Ok`
//! values) and a wall-clock guard for the iterative entry points.
//!
//! **Adversarial scalars.** [`Adv::adv`] draws, with fixed weights, from
//!
//! - the special values 0, −0, ±`MIN_POSITIVE`, the smallest and largest subnormals, ±`MAX`,
//!   ±∞, NaN, ±1, ±ε, ±½, 1 ± 1 ulp, π, π/2, 2π and their negatives;
//! - signed powers of two over the whole exponent range (subnormal to `MAX`'s binade);
//! - uniformly random bit patterns (every NaN payload, subnormal and huge value is reachable);
//! - ordinary values in [−10, 10] and [−1e6, 1e6];
//! - ordinary values scaled by a random power of two (huge and tiny magnitudes with ordinary
//!   significands).
//!
//! [`Adv::ordinary`] draws only values in [−10, 10], so that composite generators can mix
//! well-formed inputs (which reach the `Ok` paths) with adversarial ones (which reach every
//! error path and every overflow).
//!
//! **Cases.** Every property runs [`cases`] cases: 2000 by default, `OBSCURA_TOTAL_CASES=N` in
//! the environment overrides (e.g. 50 000 for a long local run).

#![allow(dead_code, unreachable_pub)]

use std::sync::mpsc;
use std::time::Duration;

use obscura_core::linalg::{Matrix2, Matrix3, Matrix4, Point2, Point3, Vector2, Vector3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::{Error, Real};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Default number of cases per property.
pub const DEFAULT_CASES: u32 = 2000;

/// The number of cases per property: `OBSCURA_TOTAL_CASES` or [`DEFAULT_CASES`].
pub fn cases() -> u32 {
    std::env::var("OBSCURA_TOTAL_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

/// The proptest configuration of the suites: [`cases`] cases, no regression files written
/// next to the sources (every failure found is turned into a named test in
/// `total_regressions.rs` instead), shrinking bounded so that a failure is reported quickly.
/// The default proptest seed of the totality suites (any fixed value; this one is the date the
/// suites were made deterministic, 2026-12-13).
pub const DEFAULT_SEED: u64 = 20_261_213;

pub fn config() -> Config {
    Config {
        cases: cases(),
        // A fixed seed by default, so a CI run is reproducible; OBSCURA_TOTAL_SEED=N explores
        // another part of the input space (the fuzz targets explore at random).
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("OBSCURA_TOTAL_SEED")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(DEFAULT_SEED),
        ),
        failure_persistence: None,
        max_shrink_iters: std::env::var("OBSCURA_TOTAL_SHRINK")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(1024),
        ..Config::default()
    }
}

/// [`config`] with a fraction of the cases, for the properties whose single case costs a
/// model construction plus hundreds of evaluations (fits of a few hundred points).
pub fn config_div(div: u32) -> Config {
    Config {
        cases: (cases() / div).max(16),
        ..config()
    }
}

/// A scalar under test with its adversarial strategies.
pub trait Adv: Real {
    /// The adversarial mix of the module docs.
    fn adv() -> BoxedStrategy<Self>;
    /// Ordinary values in [lo, hi] (finite, normal or zero).
    fn range(lo: f64, hi: f64) -> BoxedStrategy<Self>;
    /// Ordinary values in [−10, 10].
    fn ordinary() -> BoxedStrategy<Self> {
        Self::range(-10.0, 10.0)
    }
    /// A finite value of any magnitude (no NaN, no ∞): adversarial draws mapped to finite.
    fn finite() -> BoxedStrategy<Self> {
        Self::adv()
            .prop_map(|x| if x.is_finite() { x } else { Self::ONE })
            .boxed()
    }
    /// A power of two 2ᵏ, k uniform over the whole exponent range of the type (subnormals
    /// included).
    fn pow2() -> BoxedStrategy<Self>;
}

fn specials_f64() -> Vec<f64> {
    let min_sub = f64::from_bits(1);
    let max_sub = f64::from_bits((1u64 << 52) - 1);
    let one_up = f64::from_bits(1.0f64.to_bits() + 1);
    let one_down = f64::from_bits(1.0f64.to_bits() - 1);
    let mut v = vec![
        0.0,
        f64::MIN_POSITIVE,
        min_sub,
        max_sub,
        f64::MAX,
        f64::INFINITY,
        1.0,
        f64::EPSILON,
        0.5,
        one_up,
        one_down,
        core::f64::consts::PI,
        core::f64::consts::FRAC_PI_2,
        2.0 * core::f64::consts::PI,
        2.0,
        1e-300,
        1e300,
    ];
    let neg: Vec<f64> = v.iter().map(|x| -x).collect();
    v.extend(neg);
    v.push(f64::NAN);
    v.push(-f64::NAN);
    v
}

fn specials_f32() -> Vec<f32> {
    let min_sub = f32::from_bits(1);
    let max_sub = f32::from_bits((1u32 << 23) - 1);
    let one_up = f32::from_bits(1.0f32.to_bits() + 1);
    let one_down = f32::from_bits(1.0f32.to_bits() - 1);
    let mut v = vec![
        0.0,
        f32::MIN_POSITIVE,
        min_sub,
        max_sub,
        f32::MAX,
        f32::INFINITY,
        1.0,
        f32::EPSILON,
        0.5,
        one_up,
        one_down,
        core::f32::consts::PI,
        core::f32::consts::FRAC_PI_2,
        2.0 * core::f32::consts::PI,
        2.0,
        1e-30,
        1e30,
    ];
    let neg: Vec<f32> = v.iter().map(|x| -x).collect();
    v.extend(neg);
    v.push(f32::NAN);
    v.push(-f32::NAN);
    v
}

/// 2ᵏ as an f64 for k ∈ [−1074, 1023].
fn pow2_f64(k: i32) -> f64 {
    if k >= -1022 {
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (k + 1074))
    }
}

/// 2ᵏ as an f32 for k ∈ [−149, 127].
fn pow2_f32(k: i32) -> f32 {
    if k >= -126 {
        f32::from_bits(((k + 127) as u32) << 23)
    } else {
        f32::from_bits(1u32 << (k + 149))
    }
}

fn adv_f64() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => proptest::sample::select(specials_f64()),
        2 => (-1074i32..=1023, any::<bool>())
            .prop_map(|(k, neg)| if neg { -pow2_f64(k) } else { pow2_f64(k) }),
        2 => any::<u64>().prop_map(f64::from_bits),
        3 => -10.0f64..10.0,
        1 => -1e6f64..1e6,
        1 => (-10.0f64..10.0, -1074i32..=1023).prop_map(|(x, k)| x * pow2_f64(k)),
    ]
    .boxed()
}

fn adv_f32() -> BoxedStrategy<f32> {
    prop_oneof![
        3 => proptest::sample::select(specials_f32()),
        2 => (-149i32..=127, any::<bool>())
            .prop_map(|(k, neg)| if neg { -pow2_f32(k) } else { pow2_f32(k) }),
        2 => any::<u32>().prop_map(f32::from_bits),
        3 => -10.0f32..10.0,
        1 => -1e6f32..1e6,
        1 => (-10.0f32..10.0, -149i32..=127).prop_map(|(x, k)| x * pow2_f32(k)),
    ]
    .boxed()
}

impl Adv for f64 {
    fn adv() -> BoxedStrategy<Self> {
        adv_f64()
    }
    fn range(lo: f64, hi: f64) -> BoxedStrategy<Self> {
        (lo..=hi).boxed()
    }
    fn pow2() -> BoxedStrategy<Self> {
        (-1074i32..=1023).prop_map(pow2_f64).boxed()
    }
}

impl Adv for f32 {
    fn adv() -> BoxedStrategy<Self> {
        adv_f32()
    }
    fn range(lo: f64, hi: f64) -> BoxedStrategy<Self> {
        ((lo as f32)..=(hi as f32)).boxed()
    }
    fn pow2() -> BoxedStrategy<Self> {
        (-149i32..=127).prop_map(pow2_f32).boxed()
    }
}

impl Adv for FpuF32 {
    fn adv() -> BoxedStrategy<Self> {
        adv_f32().prop_map(FpuF32).boxed()
    }
    fn range(lo: f64, hi: f64) -> BoxedStrategy<Self> {
        f32::range(lo, hi).prop_map(FpuF32).boxed()
    }
    fn pow2() -> BoxedStrategy<Self> {
        f32::pow2().prop_map(FpuF32).boxed()
    }
}

impl Adv for MicromathF32 {
    fn adv() -> BoxedStrategy<Self> {
        adv_f32().prop_map(MicromathF32).boxed()
    }
    fn range(lo: f64, hi: f64) -> BoxedStrategy<Self> {
        f32::range(lo, hi).prop_map(MicromathF32).boxed()
    }
    fn pow2() -> BoxedStrategy<Self> {
        f32::pow2().prop_map(MicromathF32).boxed()
    }
}

/// A scalar that is adversarial half of the time and ordinary otherwise.
pub fn scalar<S: Adv>() -> BoxedStrategy<S> {
    prop_oneof![S::adv(), S::ordinary()].boxed()
}

/// `n` scalars, each independently [`scalar`].
pub fn scalars<S: Adv, const N: usize>() -> BoxedStrategy<[S; N]> {
    proptest::collection::vec(scalar::<S>(), N)
        .prop_map(|v| {
            let mut a = [S::ZERO; N];
            for (d, s) in a.iter_mut().zip(v) {
                *d = s;
            }
            a
        })
        .boxed()
}

/// `N` values: all adversarial, all ordinary, or all ordinary and scaled by one power of two
/// (a huge or tiny vector with ordinary ratios), or all ordinary with one component replaced by
/// an adversarial value.
pub fn array<S: Adv, const N: usize>() -> BoxedStrategy<[S; N]> {
    let adv = proptest::collection::vec(S::adv(), N);
    let ord = proptest::collection::vec(S::ordinary(), N);
    let scaled = (proptest::collection::vec(S::ordinary(), N), S::pow2())
        .prop_map(|(v, k)| v.into_iter().map(|x| x * k).collect::<Vec<S>>());
    let one_bad = (
        proptest::collection::vec(S::ordinary(), N),
        0..N.max(1),
        S::adv(),
    )
        .prop_map(|(mut v, i, x)| {
            if let Some(slot) = v.get_mut(i) {
                *slot = x;
            }
            v
        });
    let small_int = proptest::collection::vec((-3i32..=3).prop_map(S::from_i32), N);
    prop_oneof![2 => adv, 3 => ord, 2 => scaled, 2 => one_bad, 1 => small_int]
        .prop_map(|v| {
            let mut a = [S::ZERO; N];
            for (d, s) in a.iter_mut().zip(v) {
                *d = s;
            }
            a
        })
        .boxed()
}

/// A 2-vector from [`array`].
pub fn vec2<S: Adv>() -> BoxedStrategy<Vector2<S>> {
    array::<S, 2>()
        .prop_map(|[x, y]| Vector2::new(x, y))
        .boxed()
}

/// A 3-vector from [`array`].
pub fn vec3<S: Adv>() -> BoxedStrategy<Vector3<S>> {
    array::<S, 3>()
        .prop_map(|[x, y, z]| Vector3::new(x, y, z))
        .boxed()
}

/// A 2D point from [`array`].
pub fn pt2<S: Adv>() -> BoxedStrategy<Point2<S>> {
    array::<S, 2>().prop_map(|[x, y]| Point2::new(x, y)).boxed()
}

/// A 3D point from [`array`].
pub fn pt3<S: Adv>() -> BoxedStrategy<Point3<S>> {
    array::<S, 3>()
        .prop_map(|[x, y, z]| Point3::new(x, y, z))
        .boxed()
}

/// A 3D point in front of a camera: ordinary X, Y and a positive Z of any magnitude, or any
/// [`pt3`].
pub fn camera_point<S: Adv>() -> BoxedStrategy<Point3<S>> {
    prop_oneof![
        2 => pt3::<S>(),
        3 => (S::range(-3.0, 3.0), S::range(-3.0, 3.0), S::range(0.05, 10.0))
            .prop_map(|(x, y, z)| Point3::new(x, y, z)),
        1 => (S::ordinary(), S::ordinary(), S::adv()).prop_map(|(x, y, z)| Point3::new(x, y, z.abs())),
    ]
    .boxed()
}

/// A square matrix of `R·C` entries (row-major) from one of: adversarial entries, ordinary
/// entries, an ordinary matrix with an exactly dependent row (singular: a zero row, a repeated
/// row, or rows of small integers with row 0 = row 1 + row 2), the same perturbed by one ulp in
/// one entry (nearly singular), or an ordinary matrix scaled by a power of two.
pub fn square<S: Adv, const N: usize>() -> BoxedStrategy<Vec<S>> {
    let n2 = N * N;
    let adv = proptest::collection::vec(S::adv(), n2);
    let ord = proptest::collection::vec(S::ordinary(), n2);
    let ints = proptest::collection::vec((-4i32..=4).prop_map(S::from_i32), n2);
    let singular = (ints.clone(), 0u8..3).prop_map(move |(mut v, kind)| {
        if N >= 2 {
            match kind {
                0 => {
                    for j in 0..N {
                        v[j] = S::ZERO;
                    }
                }
                1 => {
                    for j in 0..N {
                        v[j] = v[N + j];
                    }
                }
                _ => {
                    for j in 0..N {
                        let mut acc = S::ZERO;
                        for i in 1..N {
                            acc += v[i * N + j];
                        }
                        v[j] = acc;
                    }
                }
            }
        }
        v
    });
    let nearly = (singular.clone(), 0..n2, any::<bool>()).prop_map(|(mut v, i, up)| {
        let x = v[i];
        let bump = if x == S::ZERO {
            S::EPSILON
        } else {
            x.abs() * S::EPSILON
        };
        v[i] = if up { x + bump } else { x - bump };
        v
    });
    let scaled = (ord.clone(), S::pow2()).prop_map(|(v, k)| v.into_iter().map(|x| x * k).collect());
    let near_identity = (
        proptest::collection::vec(S::range(-1e-3, 1e-3), n2),
        S::pow2(),
    )
        .prop_map(move |(mut v, k)| {
            for i in 0..N {
                v[i * N + i] += S::ONE;
            }
            let _ = k;
            v
        });
    let graded =
        (ord.clone(), proptest::collection::vec(S::pow2(), N)).prop_map(move |(mut v, ks)| {
            for i in 0..N {
                for j in 0..N {
                    v[i * N + j] *= ks[i];
                }
            }
            v
        });
    prop_oneof![
        2 => adv,
        3 => ord,
        2 => singular,
        2 => nearly,
        2 => scaled,
        1 => near_identity,
        1 => graded,
    ]
    .boxed()
}

/// A 2×2 matrix from [`square`].
pub fn mat2<S: Adv>() -> BoxedStrategy<Matrix2<S>> {
    square::<S, 2>()
        .prop_map(|v| Matrix2::from_row_slice(&v))
        .boxed()
}

/// A 3×3 matrix from [`square`].
pub fn mat3<S: Adv>() -> BoxedStrategy<Matrix3<S>> {
    square::<S, 3>()
        .prop_map(|v| Matrix3::from_row_slice(&v))
        .boxed()
}

/// A 4×4 matrix from [`square`].
pub fn mat4<S: Adv>() -> BoxedStrategy<Matrix4<S>> {
    square::<S, 4>()
        .prop_map(|v| Matrix4::from_row_slice(&v))
        .boxed()
}

/// The number of points of a point set: mostly a handful (0 to 12), sometimes up to `max`.
pub fn count(max: usize) -> BoxedStrategy<usize> {
    prop_oneof![8 => 0usize..=12, 1 => 0usize..=max].boxed()
}

/// A set of 2D points: independent [`pt2`] draws, ordinary points, one point repeated,
/// collinear points p + tᵢd (exactly collinear for small-integer p, d, t), nearly collinear
/// points, an ordinary set scaled by a power of two and translated far from the origin, or an
/// ordinary set with duplicates.
pub fn point_set<S: Adv>(max: usize) -> BoxedStrategy<Vec<Point2<S>>> {
    let any_pts = count(max).prop_flat_map(|n| proptest::collection::vec(pt2::<S>(), n));
    let ord_pt = (S::ordinary(), S::ordinary()).prop_map(|(x, y)| Point2::new(x, y));
    let ord = count(max).prop_flat_map(move |n| proptest::collection::vec(ord_pt.clone(), n));
    let repeated = (count(max), pt2::<S>()).prop_map(|(n, p)| vec![p; n]);
    let int = || (-5i32..=5).prop_map(S::from_i32);
    let collinear =
        (count(max), int(), int(), int(), int()).prop_flat_map(move |(n, px, py, dx, dy)| {
            proptest::collection::vec(-8i32..=8, n).prop_map(move |ts| {
                ts.into_iter()
                    .map(|t| {
                        let t = S::from_i32(t);
                        Point2::new(px + t * dx, py + t * dy)
                    })
                    .collect::<Vec<_>>()
            })
        });
    let nearly =
        (collinear.clone(), S::range(-1e-6, 1e-6), 0usize..12).prop_map(|(mut v, e, i)| {
            let len = v.len();
            if let Some(p) = v.get_mut(i % len.max(1)) {
                p.y += e;
            }
            v
        });
    let far = (ord.clone(), S::pow2(), S::adv()).prop_map(|(v, k, off)| {
        v.into_iter()
            .map(|p| Point2::new(p.x * k + off, p.y * k + off))
            .collect::<Vec<_>>()
    });
    let dup = ord.clone().prop_map(|mut v| {
        let w = v.clone();
        v.extend(w);
        v
    });
    prop_oneof![
        2 => any_pts,
        3 => ord,
        1 => repeated,
        2 => collinear,
        1 => nearly,
        2 => far,
        1 => dup,
    ]
    .boxed()
}

/// Two point sets for an estimator: an ordinary `src` with `dst` its image under an ordinary
/// affine map or an ordinary homography (to reach the `Ok` paths), independent sets (mostly
/// errors), or equal lengths of unrelated adversarial sets.
/// A pair of point sets, source and destination.
pub type PointPairs<S> = (Vec<Point2<S>>, Vec<Point2<S>>);

pub fn correspondences<S: Adv>(max: usize) -> BoxedStrategy<PointPairs<S>> {
    let independent = (point_set::<S>(max), point_set::<S>(max));
    let mapped =
        (point_set::<S>(max), array::<S, 9>(), any::<bool>()).prop_map(|(src, h, affine)| {
            let [a, b, c, d, e, f, g, hh, i] = h;
            let (g, hh, i) = if affine {
                (S::ZERO, S::ZERO, S::ONE)
            } else {
                (g, hh, i)
            };
            let dst = src
                .iter()
                .map(|p| {
                    let w = g * p.x + hh * p.y + i;
                    Point2::new((a * p.x + b * p.y + c) / w, (d * p.x + e * p.y + f) / w)
                })
                .collect::<Vec<_>>();
            (src, dst)
        });
    let same_len = point_set::<S>(max).prop_flat_map(|src| {
        let n = src.len();
        (Just(src), proptest::collection::vec(pt2::<S>(), n))
    });
    let noisy = (mapped.clone(), S::range(-1e-3, 1e-3)).prop_map(|((src, mut dst), e)| {
        for (k, p) in dst.iter_mut().enumerate() {
            let s = if k % 2 == 0 { e } else { -e };
            p.x += s;
        }
        (src, dst)
    });
    prop_oneof![1 => independent, 3 => mapped, 2 => same_len, 1 => noisy].boxed()
}

/// Asserts that `result` is `Ok` or one of the `allowed` errors.
#[track_caller]
pub fn allowed<T: core::fmt::Debug>(what: &str, result: &Result<T, Error>, allowed: &[Error]) {
    if let Err(e) = result {
        assert!(
            allowed.contains(e),
            "{what}: undocumented error {e:?} (documented: {allowed:?})"
        );
    }
}

/// `true` when every value is finite.
pub fn all_finite<S: Real>(v: impl IntoIterator<Item = S>) -> bool {
    v.into_iter().all(|x| x.is_finite())
}

/// Asserts that every value is finite.
#[track_caller]
pub fn finite<S: Real>(what: &str, v: impl IntoIterator<Item = S> + Clone) {
    let vals: Vec<S> = v.into_iter().collect();
    assert!(
        all_finite(vals.iter().copied()),
        "{what}: non-finite value in {vals:?}"
    );
}

/// Every entry of a matrix or vector.
pub fn entries<S: Real, R: nalgebra::Dim, C: nalgebra::Dim, St>(
    m: &nalgebra::Matrix<S, R, C, St>,
) -> Vec<S>
where
    St: nalgebra::RawStorage<S, R, C>,
{
    m.iter().copied().collect()
}

/// Asserts that every entry of a matrix or vector is finite.
#[track_caller]
pub fn finite_m<S: Real, R: nalgebra::Dim, C: nalgebra::Dim, St>(
    what: &str,
    m: &nalgebra::Matrix<S, R, C, St>,
) where
    St: nalgebra::RawStorage<S, R, C>,
{
    assert!(
        m.iter().all(|x| x.is_finite()),
        "{what}: non-finite entry in {:?}",
        m.iter().collect::<Vec<_>>()
    );
}

/// Wall-clock budget of one guarded call (debug build, shared machine): far above any bounded
/// computation of the crate (the slowest, an undistortion with a cap of u32::MAX iterations
/// that diverges, is bounded by its own stall tests in microseconds).
pub const GUARD: Duration = Duration::from_secs(20);

/// [`GUARD`], or `OBSCURA_TOTAL_GUARD_SECS` seconds.
pub fn guard() -> Duration {
    std::env::var("OBSCURA_TOTAL_GUARD_SECS")
        .ok()
        .and_then(|v| v.parse().ok())
        .map_or(GUARD, Duration::from_secs)
}

/// Runs `f` on another thread and fails if it does not return within [`GUARD`]: the
/// termination check of the iterative entry points. A panic inside `f` is re-raised here (so
/// proptest reports it with the input).
#[track_caller]
pub fn guarded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        let out = f();
        let _ = tx.send(());
        out
    });
    let limit = guard();
    match rx.recv_timeout(limit) {
        Ok(()) => match handle.join() {
            Ok(v) => v,
            Err(p) => std::panic::resume_unwind(p),
        },
        Err(mpsc::RecvTimeoutError::Disconnected) => match handle.join() {
            Ok(v) => v,
            Err(p) => std::panic::resume_unwind(p),
        },
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("{what}: did not return within {limit:?} (non-terminating?)")
        }
    }
}

/// ‖v‖∞ of a slice as f64.
pub fn max_abs64<S: Real>(v: &[S]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.to_f64().abs()))
}

/// ε of `S` as an f64.
pub fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}
