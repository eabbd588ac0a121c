//! Totality of the remaining small entry points: the transform classes, the error messages and
//! the conversions between scalar backends and matrices, in f32 and f64 where a scalar is
//! involved.
//!
//! Contract: the class lattice is consistent (join = max, commutative, associative,
//! idempotent; degrees of freedom and invariants monotone); every error has a distinct message;
//! the conversions are exact.
//!
//! Entry points (properties in parentheses):
//!
//! - `TransformClass` (`class_lattice`): `TransformClass::join`, `TransformClass::dof_2d`,
//!   `TransformClass::dof_3d`, `TransformClass::invariants`.
//! - `Error` (`error_messages`): `Error::fmt`.
//! - conversions (`conversions`): `Matrix3::from` (rotation → matrix), `f32::from` (`FpuF32`
//!   and `MicromathF32` → f32), `MicromathF32::from_f64`, `MicromathF32::to_f64`,
//!   `MicromathF32::to_bits_u64`.

use crate::support_total;

use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::math::{FpuF32, MicromathF32};
use obscura_core::{Error, Real, Rotation3, TransformClass};
use proptest::prelude::*;
use support_total::*;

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
                fn conversions_prop(x in f32::adv(), y in f64::adv(), r in vec3::<S>()) {
                    conversions::<S>(x, y, r);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
