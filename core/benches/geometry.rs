//! What geometric accuracy costs: the hot operations of the core (line meet, transforming a
//! point, composing, rotation exp/log, the homography fit) for every scalar backend, each as ns
//! per call beside its error against the f64 result of the same operation.
//!
//! Run: `cargo bench -p obscura-core --bench geometry` (`OBSCURA_BENCH_QUICK=1` for a smoke
//! run). Results: the printed table and `target/bench-results/geometry.json`.

mod support;

use obscura_core::linalg::{Point2, Point3, Vector2, Vector3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::random::SplitMix64;
use obscura_core::{
    Homography2, Line2, Real, Rigid2, Rigid3, Rotation2, Rotation3, Transform2, fit,
};
use support::{ErrorStats, Suite};

const N_INPUTS: usize = 1024;

fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// Pairs of lines: half generic, half nearly parallel (1e-4 … 1e-9 rad apart), the regime where
/// the compensated meet pays off.
fn line_pairs() -> Vec<([f64; 3], [f64; 3])> {
    let mut rng = SplitMix64::new(1);
    (0..N_INPUTS)
        .map(|i| {
            let t = rng.uniform(0.0, 3.1);
            let d = if i % 2 == 0 {
                rng.uniform(0.2, 1.5)
            } else {
                10f64.powf(-rng.uniform(4.0, 9.0))
            };
            let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            ([t.cos(), t.sin(), a], [(t + d).cos(), (t + d).sin(), b])
        })
        .collect()
}

/// Relative error of a homogeneous point against the f64 one, up to scale: the sine of the
/// angle between them.
fn homog_angle(p: [f64; 3], q: [f64; 3]) -> f64 {
    let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let c = [
        p[1] * q[2] - p[2] * q[1],
        p[2] * q[0] - p[0] * q[2],
        p[0] * q[1] - p[1] * q[0],
    ];
    n(c) / (n(p) * n(q))
}

fn meet_rows<S: Real>(suite: &mut Suite, pairs: &[([f64; 3], [f64; 3])]) {
    let lines: Vec<(Line2<S>, Line2<S>)> = pairs
        .iter()
        .map(|(l, m)| {
            (
                Line2::new(s(l[0]), s(l[1]), s(l[2])),
                Line2::new(s(m[0]), s(m[1]), s(m[2])),
            )
        })
        .collect();
    // The reference is the f64 compensated meet of the *same* rounded inputs.
    let reference = |(l, m): &(Line2<S>, Line2<S>)| {
        let l64 = Line2::new(
            l.coords.x.to_f64(),
            l.coords.y.to_f64(),
            l.coords.z.to_f64(),
        );
        let m64 = Line2::new(
            m.coords.x.to_f64(),
            m.coords.y.to_f64(),
            m.coords.z.to_f64(),
        );
        l64.meet(&m64)
            .ok()
            .map(|p| [p.coords.x, p.coords.y, p.coords.z])
    };
    for (name, plain) in [("meet (compensated)", false), ("meet_plain", true)] {
        let run = |(l, m): &(Line2<S>, Line2<S>)| if plain { l.meet_plain(m) } else { l.meet(m) };
        let errors = lines.iter().filter_map(|pair| {
            let r = reference(pair)?;
            Some(run(pair).map_or(f64::INFINITY, |p| {
                homog_angle(
                    [
                        p.coords.x.to_f64(),
                        p.coords.y.to_f64(),
                        p.coords.z.to_f64(),
                    ],
                    r,
                )
            }))
        });
        let stats = ErrorStats::of(errors);
        suite.bench("line2", name, S::NAME, &lines, run, Some(stats), "rad");
    }
}

fn rigid2_rows<S: Real>(suite: &mut Suite) {
    let mut rng = SplitMix64::new(2);
    let t64: Vec<(f64, [f64; 2], [f64; 2])> = (0..N_INPUTS)
        .map(|_| {
            (
                rng.uniform(-3.1, 3.1),
                [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)],
                [rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0)],
            )
        })
        .collect();
    let make = |a: f64, t: [f64; 2]| {
        Rigid2::new(
            Rotation2::<S>::from_angle(s(a)),
            Vector2::new(s(t[0]), s(t[1])),
        )
    };
    let inputs: Vec<(Rigid2<S>, Point2<S>)> = t64
        .iter()
        .map(|(a, t, p)| (make(*a, *t), Point2::new(s(p[0]), s(p[1]))))
        .collect();
    let errors = t64.iter().zip(&inputs).map(|((a, t, p), (r, q))| {
        let r64 = Rigid2::new(Rotation2::from_angle(*a), Vector2::new(t[0], t[1]));
        let want = r64.transform_point(&Point2::new(p[0], p[1]));
        let got = r.transform_point(q);
        (got.x.to_f64() - want.x).hypot(got.y.to_f64() - want.y)
    });
    let stats = ErrorStats::of(errors);
    suite.bench(
        "rigid2",
        "transform_point",
        S::NAME,
        &inputs,
        |(r, p)| r.transform_point(p),
        Some(stats),
        "abs",
    );
    let pairs: Vec<(Rigid2<S>, Rigid2<S>)> = inputs.windows(2).map(|w| (w[0].0, w[1].0)).collect();
    suite.bench(
        "rigid2",
        "compose",
        S::NAME,
        &pairs,
        |(a, b)| a.compose(b),
        None,
        "",
    );
}

/// A 9×6 board (30 mm squares) and its image under a fixed homography.
fn board() -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
    let h = [
        [1.9, 0.12, 310.0],
        [-0.08, 2.05, 205.0],
        [1.2e-4, -0.9e-4, 1.0],
    ];
    let src: Vec<Point2<f64>> = (0..54)
        .map(|k| Point2::new(30.0 * (k % 9) as f64, 30.0 * (k / 9) as f64))
        .collect();
    let dst = src
        .iter()
        .map(|p| {
            let w = h[2][0] * p.x + h[2][1] * p.y + h[2][2];
            Point2::new(
                (h[0][0] * p.x + h[0][1] * p.y + h[0][2]) / w,
                (h[1][0] * p.x + h[1][1] * p.y + h[1][2]) / w,
            )
        })
        .collect();
    (src, dst)
}

fn homography_rows<S: Real>(suite: &mut Suite) {
    let (src64, dst64) = board();
    let src: Vec<Point2<S>> = src64.iter().map(|p| Point2::new(s(p.x), s(p.y))).collect();
    let dst: Vec<Point2<S>> = dst64.iter().map(|p| Point2::new(s(p.x), s(p.y))).collect();
    // Error: the largest reprojection error of the fitted H over the board, in pixels.
    let fitted = fit::homography2(&src, &dst).ok();
    let err = fitted.map(|f| {
        let m = f.transform.matrix();
        let h = |r: usize, c: usize| m[(r, c)].to_f64();
        ErrorStats::of(src64.iter().zip(&dst64).map(|(p, q)| {
            let w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
            let u = (h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w;
            let v = (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w;
            (u - q.x).hypot(v - q.y)
        }))
    });
    suite.bench(
        "homography2",
        "fit (normalised DLT, 54 points)",
        S::NAME,
        &[()],
        |()| fit::homography2(&src, &dst),
        err,
        "px",
    );
    if let Some(f) = fitted {
        let h: Homography2<S> = f.transform;
        suite.bench(
            "homography2",
            "try_apply_point",
            S::NAME,
            &src,
            |p| h.try_apply_point(p),
            None,
            "",
        );
    }
}

fn rotation_rows<S: Real>(suite: &mut Suite) {
    let mut rng = SplitMix64::new(3);
    // |r| log-uniform in [1e-6, 3.1]: small angles and near-π included.
    let r64: Vec<[f64; 3]> = (0..N_INPUTS)
        .map(|_| {
            let theta = 10f64.powf(rng.uniform(-6.0, 0.49));
            let (a, b) = (
                rng.uniform(0.0, std::f64::consts::TAU),
                rng.uniform(-1.0, 1.0),
            );
            let k = (1.0 - b * b).sqrt();
            [theta * k * a.cos(), theta * k * a.sin(), theta * b]
        })
        .collect();
    let rs: Vec<Vector3<S>> = r64
        .iter()
        .map(|r| Vector3::new(s(r[0]), s(r[1]), s(r[2])))
        .collect();
    let exp_err = r64.iter().zip(&rs).map(|(r, rs)| {
        let want = *Rotation3::exp(&Vector3::new(r[0], r[1], r[2])).matrix();
        let got = *Rotation3::exp(rs).matrix();
        (0..9)
            .map(|i| (got[i].to_f64() - want[i]).abs())
            .fold(0.0, f64::max)
    });
    let stats = ErrorStats::of(exp_err);
    suite.bench(
        "rotation3",
        "exp",
        S::NAME,
        &rs,
        |r| Rotation3::exp(r),
        Some(stats),
        "abs",
    );
    let rots: Vec<Rotation3<S>> = rs.iter().map(Rotation3::exp).collect();
    let log_err = r64.iter().zip(&rots).map(|(r, rot)| {
        let got = rot.log();
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let d = [
            got.x.to_f64() - r[0],
            got.y.to_f64() - r[1],
            got.z.to_f64() - r[2],
        ];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / n
    });
    let stats = ErrorStats::of(log_err);
    suite.bench(
        "rotation3",
        "log",
        S::NAME,
        &rots,
        |r| r.log(),
        Some(stats),
        "rel",
    );
    let poses: Vec<(Rigid3<S>, Point3<S>)> = rots
        .iter()
        .zip(&rs)
        .map(|(r, t)| {
            (
                Rigid3 {
                    rotation: *r,
                    translation: *t * s::<S>(10.0),
                },
                Point3::new(t.y, t.z, t.x),
            )
        })
        .collect();
    let pt_err = poses.iter().map(|(t, p)| {
        let m = t.rotation.matrix();
        let tr = t.translation;
        let m64 = |i: usize, j: usize| m[(i, j)].to_f64();
        let p64 = [p.x.to_f64(), p.y.to_f64(), p.z.to_f64()];
        let got = t.transform_point(p);
        (0..3)
            .map(|i| {
                let want =
                    m64(i, 0) * p64[0] + m64(i, 1) * p64[1] + m64(i, 2) * p64[2] + tr[i].to_f64();
                (got[i].to_f64() - want).abs()
            })
            .fold(0.0, f64::max)
    });
    let stats = ErrorStats::of(pt_err);
    suite.bench(
        "rigid3",
        "transform_point",
        S::NAME,
        &poses,
        |(t, p)| t.transform_point(p),
        Some(stats),
        "abs",
    );
    let pairs: Vec<(Rigid3<S>, Rigid3<S>)> = poses.windows(2).map(|w| (w[0].0, w[1].0)).collect();
    suite.bench(
        "rigid3",
        "compose",
        S::NAME,
        &pairs,
        |(a, b)| a.compose(b),
        None,
        "",
    );
}

macro_rules! all_rows {
    ($suite:ident, $pairs:ident, $($s:ty),*) => {$(
        meet_rows::<$s>(&mut $suite, &$pairs);
        rigid2_rows::<$s>(&mut $suite);
        homography_rows::<$s>(&mut $suite);
        rotation_rows::<$s>(&mut $suite);
    )*};
}

fn main() {
    let mut suite = Suite::new("geometry");
    let pairs = line_pairs();
    all_rows!(suite, pairs, f64, f32, FpuF32, MicromathF32);
    suite.finish();
}
