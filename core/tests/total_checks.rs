//! Totality of the remaining small entry points: the shared check machinery (`checks`, feature
//! `checks`), the transform classes, the error messages and the conversions between scalar
//! backends and matrices, in f32 and f64 where a scalar is involved.
//!
//! Contract: every check group terminates without panic and passes for f32 and f64, run alone or
//! through `checks::run_all`, with the same outcomes and digests both ways and on a second run
//! (determinism, which the firmware comparison relies on); the `Checker` records exactly what
//! its docs say (a NaN measurement fails `Checker::le`, `Checker::bits_eq` compares bit
//! patterns, NaN payloads included); the counters saturate instead of overflowing; `Digest` is
//! FNV-1a over the little-endian bits (checked against an independent implementation);
//! `SplitMix64` matches the published reference outputs, `SplitMix64::next_f64` is in [0, 1) and
//! `SplitMix64::uniform` in [lo, hi) for any finite lo < hi, also for bounds near ±`MAX` whose
//! width overflows; the class lattice is consistent (join = max, commutative, associative,
//! idempotent; degrees of freedom and invariants monotone); every error has a distinct message;
//! the conversions are exact.
//!
//! Entry points (properties in parentheses):
//!
//! - `checks` (`groups_pass`, `groups_match_run_all`): `checks::run_all`, `dist::run`,
//!   `f32_cases::run`, `fish::run`, `fpu::run`, `golden::run`, `homo::run`, `homog_fit::run`,
//!   `phong::run`, `proj::run`, `rot::run`, `xform2::run`, `xform3::run`, `Report::outcome`,
//!   `Report::digest`, `checks::tol`, `checks::eps`.
//! - `Checker` (`checker_records`, `counters_saturate`): `Checker::new`, `Checker::le`,
//!   `Checker::holds`, `Checker::bits_eq`, `Checker::digest`, `Checker::summary`,
//!   `Summary::add_assign`, `Digest::new`, `Digest::default`, `Digest::add`, `Digest::hash`,
//!   `Digest::count`.
//! - `SplitMix64` (`splitmix_reference`, `splitmix_ranges`): `SplitMix64::new`,
//!   `SplitMix64::next_u64`, `SplitMix64::next_f64`, `SplitMix64::uniform`.
//! - `TransformClass` (`class_lattice`): `TransformClass::join`, `TransformClass::dof_2d`,
//!   `TransformClass::dof_3d`, `TransformClass::invariants`.
//! - `Error` (`error_messages`): `Error::fmt`.
//! - conversions (`conversions`): `Matrix3::from` (rotation → matrix), `f32::from` (`FpuF32`
//!   and `MicromathF32` → f32), `MicromathF32::from_f64`, `MicromathF32::to_f64`,
//!   `MicromathF32::to_bits_u64`.

mod support_total;

use obscura_core::checks::{
    Checker, Digest, Outcome, Report, SplitMix64, Summary, dist, eps, f32_cases, fish, fpu, golden,
    homo, homog_fit, phong, proj, rot, run_all, tol, xform2, xform3,
};
use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::{Error, Real, Rotation3, TransformClass};
use proptest::prelude::*;
use support_total::*;

/// Everything a report receives, in order.
#[derive(Default, Debug, PartialEq)]
struct Log {
    outcomes: Vec<(String, String, bool, u64, u64)>,
    digests: Vec<(String, String, u64, u32)>,
}

impl Report for Log {
    fn outcome(&mut self, o: &Outcome) {
        self.outcomes.push((
            o.group.into(),
            o.name.into(),
            o.passed,
            o.measured.to_bits(),
            o.limit.to_bits(),
        ));
    }
    fn digest(&mut self, group: &'static str, name: &'static str, hash: u64, count: u32) {
        self.digests.push((group.into(), name.into(), hash, count));
    }
}

type Group = (&'static str, fn(&mut Checker<'_>));

fn groups<S: Real>() -> [Group; 12] {
    [
        ("HOMO", homo::run::<S>),
        ("ROT", rot::run::<S>),
        ("XFORM2", xform2::run::<S>),
        ("XFORM3", xform3::run::<S>),
        ("HOMOG", homog_fit::run::<S>),
        ("PROJ", proj::run::<S>),
        ("DIST", dist::run::<S>),
        ("FISH", fish::run::<S>),
        ("F32", f32_cases::run::<S>),
        ("PHONG", phong::run::<S>),
        ("FPU", fpu::run::<S>),
        ("GOLDEN", golden::run::<S>),
    ]
}

fn groups_pass<S: Real>() {
    let mut all = Log::default();
    let summary = run_all::<S>(&mut all);
    let failed: Vec<_> = all.outcomes.iter().filter(|o| !o.2).collect();
    assert!(
        failed.is_empty(),
        "{} failed checks: {failed:?}",
        failed.len()
    );
    assert_eq!(summary.failed, 0);
    assert_eq!(summary.passed as usize, all.outcomes.len());
    assert!(summary.passed > 100, "only {} checks ran", summary.passed);
    let mut again = Log::default();
    assert_eq!(run_all::<S>(&mut again), summary);
    assert_eq!(again, all, "a second run differs (outcomes or digests)");
    assert!(tol::<S>(1.0, 2.0) == if S::MANTISSA_DIGITS > 24 { 1.0 } else { 2.0 });
    assert_eq!(eps::<S>(), S::EPSILON.to_f64());
}

fn groups_match_run_all<S: Real>() {
    let mut all = Log::default();
    let total = run_all::<S>(&mut all);
    let mut each = Log::default();
    let mut sum = Summary::default();
    for (name, run) in groups::<S>() {
        let mut c = Checker::new(&mut each, name);
        run(&mut c);
        let s = c.summary();
        // The FPU group checks the f32 hardware paths only.
        let expected_empty = name == "FPU" && S::MANTISSA_DIGITS > 24;
        assert_eq!(s.passed == 0, expected_empty, "group {name}: {s:?}");
        sum += s;
    }
    assert_eq!(sum, total);
    assert_eq!(each, all, "groups run one by one differ from run_all");
}

/// FNV-1a of the little-endian bytes of each value's bits, written independently.
fn fnv(values: &[u64]) -> u64 {
    let mut h: u64 = 14_695_981_039_346_656_037;
    for v in values {
        for b in v.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(1_099_511_628_211);
        }
    }
    h
}

fn checker_records<S: Adv>(measured: f64, limit: f64, a: S, b: S, flags: Vec<bool>) {
    let mut log = Log::default();
    let mut c = Checker::new(&mut log, "G");
    assert_eq!(c.le("le", measured, limit), measured <= limit);
    assert_eq!(c.bits_eq("bits", a, b), a.to_bits_u64() == b.to_bits_u64());
    assert!(
        c.bits_eq("self", a, a),
        "a value differs from itself bitwise: {a:?}"
    );
    for f in &flags {
        assert_eq!(c.holds("h", *f), *f);
    }
    let mut d = Digest::new();
    assert_eq!(d.hash(), Digest::default().hash());
    assert_eq!(d.count(), 0);
    let vals = [a, b, a];
    for v in vals {
        d.add(v);
    }
    c.digest("d", &d);
    let s = c.summary();
    let passes = usize::from(measured <= limit)
        + usize::from(a.to_bits_u64() == b.to_bits_u64())
        + 1
        + flags.iter().filter(|f| **f).count();
    assert_eq!(s.passed as usize, passes);
    assert_eq!((s.passed + s.failed) as usize, 3 + flags.len());
    assert_eq!(d.count(), 3);
    assert_eq!(d.hash(), fnv(&vals.map(|v| v.to_bits_u64())));
    assert_eq!(log.digests, vec![("G".into(), "d".into(), d.hash(), 3)]);
    assert_eq!(log.outcomes.len(), 3 + flags.len());
    let first = &log.outcomes[0];
    assert_eq!(
        (first.2, first.3, first.4),
        (measured <= limit, measured.to_bits(), limit.to_bits())
    );
}

fn counters_saturate(p: u32, f: u32, q: u32, g: u32) {
    let mut s = Summary {
        passed: p,
        failed: f,
    };
    s += Summary {
        passed: q,
        failed: g,
    };
    assert_eq!(s.passed, p.saturating_add(q));
    assert_eq!(s.failed, f.saturating_add(g));
}

fn splitmix_ranges(seed: u64, lo: f64, hi: f64) {
    let mut r = SplitMix64::new(seed);
    let mut twin = SplitMix64::new(seed);
    for _ in 0..8 {
        let u = r.next_f64();
        assert!((0.0..1.0).contains(&u), "next_f64 = {u}");
        assert_eq!(u, (twin.next_u64() >> 11) as f64 / 9_007_199_254_740_992.0);
    }
    for _ in 0..8 {
        let x = r.uniform(lo, hi);
        if lo.is_finite() && hi.is_finite() {
            if lo < hi {
                assert!(x >= lo && x < hi, "uniform({lo:e}, {hi:e}) = {x:e}");
            } else if lo == hi {
                assert_eq!(x, lo);
            }
        }
    }
}

const CLASSES: [TransformClass; 5] = [
    TransformClass::Translation,
    TransformClass::Rigid,
    TransformClass::Similarity,
    TransformClass::Affine,
    TransformClass::Projective,
];

fn class_lattice() {
    for (i, a) in CLASSES.iter().enumerate() {
        assert_eq!(a.join(*a), *a);
        for (j, b) in CLASSES.iter().enumerate() {
            let ab = a.join(*b);
            assert_eq!(ab, *a.max(b));
            assert_eq!(ab, b.join(*a));
            for c in CLASSES {
                assert_eq!(ab.join(c), a.join(b.join(c)));
            }
            if i <= j {
                assert!(a.dof_2d() <= b.dof_2d() && a.dof_3d() <= b.dof_3d());
                let (ia, ib) = (a.invariants(), b.invariants());
                // A more general class preserves no more.
                assert!(ia.orientation || !ib.orientation);
                assert!(ia.lengths || !ib.lengths);
                assert!(ia.angles || !ib.angles);
                assert!(ia.parallelism || !ib.parallelism);
                assert!(ia.straight_lines && ib.straight_lines);
            }
        }
    }
    assert_eq!(CLASSES.map(|c| c.dof_2d()), [2, 3, 4, 6, 8]);
    assert_eq!(CLASSES.map(|c| c.dof_3d()), [3, 6, 7, 12, 15]);
}

fn error_messages() {
    let all = [
        Error::NotFinite,
        Error::AtInfinity,
        Error::ZeroVector,
        Error::Degenerate,
        Error::Singular,
        Error::IllConditioned,
        Error::NotARotation,
        Error::NotRepresentable,
        Error::TooFewPoints,
        Error::LengthMismatch,
        Error::InvalidParameter,
        Error::BehindCamera,
        Error::OutsideValidRegion,
        Error::NotConverged,
    ];
    let msgs: Vec<String> = all.iter().map(|e| e.to_string()).collect();
    for (e, m) in all.iter().zip(&msgs) {
        assert!(m.len() > 10 && !m.ends_with('.'), "{e:?}: {m:?}");
        assert_eq!(
            msgs.iter().filter(|x| *x == m).count(),
            1,
            "duplicate message {m:?}"
        );
    }
    let e: &dyn std::error::Error = &Error::Singular;
    assert_eq!(e.to_string(), "matrix is singular");
}

fn conversions<S: Adv>(x: f32, y: f64, r: Vector3<S>) {
    assert_eq!(f32::from(FpuF32(x)).to_bits(), x.to_bits());
    assert_eq!(f32::from(MicromathF32(x)).to_bits(), x.to_bits());
    let m = MicromathF32::from_f64(y);
    assert_eq!(m.0.to_bits(), (y as f32).to_bits(), "from_f64({y:e})");
    assert_eq!(MicromathF32(x).to_f64().to_bits(), f64::from(x).to_bits());
    assert_eq!(MicromathF32(x).to_bits_u64(), u64::from(x.to_bits()));
    if let Ok(rot) = Rotation3::try_exp(&r) {
        let mat: Matrix3<S> = rot.into();
        assert!(
            mat.iter()
                .zip(rot.matrix().iter())
                .all(|(a, b)| a.to_bits_u64() == b.to_bits_u64())
        );
    }
}

#[test]
fn groups_pass_f32() {
    groups_pass::<f32>();
}

#[test]
fn groups_pass_f64() {
    groups_pass::<f64>();
}

#[test]
fn groups_match_run_all_f32() {
    groups_match_run_all::<f32>();
}

#[test]
fn groups_match_run_all_f64() {
    groups_match_run_all::<f64>();
}

/// The published first outputs of SplitMix64 from seed 0 (Vigna's reference `splitmix64.c`).
#[test]
fn splitmix_reference() {
    let mut r = SplitMix64::new(0);
    assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
    assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    assert_eq!(r.next_u64(), 0x06c4_5d18_8009_454f);
}

#[test]
fn splitmix_uniform_extremes() {
    let mut r = SplitMix64::new(7);
    for (lo, hi) in [
        (-f64::MAX, f64::MAX),
        (1.0, 2.0),
        (-1.0, 1.0),
        (0.0, f64::from_bits(1)),
    ] {
        for _ in 0..1000 {
            let x = r.uniform(lo, hi);
            assert!(x >= lo && x < hi, "uniform({lo:e}, {hi:e}) = {x:e}");
        }
    }
    // A sum that rounds up to hi: 1 + ε·u rounds to 1 + ε for u > ½, which the correction
    // replaces by 1, the only float in [1, 1 + ε).
    let mut g = SplitMix64::new(0);
    for _ in 0..64 {
        let x = g.uniform(1.0, 1.0 + f64::EPSILON);
        assert!(x == 1.0, "uniform(1, 1 + ε) = {x:e}");
    }
}

#[test]
fn class_lattice_all() {
    class_lattice();
}

#[test]
fn error_messages_all() {
    error_messages();
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn checker_records_prop(
                    measured in f64::adv(), limit in f64::adv(), a in S::adv(), b in S::adv(),
                    flags in proptest::collection::vec(any::<bool>(), 0..6),
                ) {
                    checker_records::<S>(measured, limit, a, b, flags);
                }

                #[test]
                fn conversions_prop(x in f32::adv(), y in f64::adv(), r in vec3::<S>()) {
                    conversions::<S>(x, y, r);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);

proptest! {
    #![proptest_config(config())]

    #[test]
    fn counters_saturate_prop(p in any::<u32>(), f in any::<u32>(), q in any::<u32>(), g in any::<u32>()) {
        counters_saturate(p, f, q, g);
    }

    #[test]
    fn splitmix_ranges_prop(seed in any::<u64>(), lo in f64::adv(), hi in f64::adv()) {
        splitmix_ranges(seed, lo, hi);
        splitmix_ranges(seed, hi, lo);
    }
}
