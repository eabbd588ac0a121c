//! # obscura-checks
//!
//! Example sets and hard cases of [`obscura_core`], written once and run everywhere.
//!
//! Each group is a plain function `run::<S>(&mut Checker)` over fixed data tables (inputs and
//! independently computed references), generic over the scalar. Host tests run every group for
//! `f32` and `f64` and fail on any failed check; the firmware runs the same functions on the
//! emulated Cortex-M4F and Cortex-M3 and reports through semihosting or defmt. Nothing here
//! allocates or prints: results go to a caller-supplied [`Report`]. `#![no_std]`, no allocator,
//! no panics, like the core.
//!
//! Besides pass/fail checks, a group can emit *digests*: an FNV-1a hash of the exact bit patterns
//! of a sequence of results. Pure-Rust f32 arithmetic is bit-identical on x86_64 and on the
//! chips, so the host computes the same digests and compares them with the firmware's, bit for
//! bit.
//!
//! ## Data tables
//!
//! A group's tables live in `<group>/data.rs` (the group's `pub mod data`): `const` items written
//! by a Python generator under `calib-data/` (mpmath, or OpenCV's output for `GOLDEN`), never
//! edited by hand. Each file's header names its generator and the command that regenerates it.
//!
//! ## Features
//!
//! | feature | default | effect                                                               |
//! |---------|---------|----------------------------------------------------------------------|
//! | `libm`  | yes     | the core's accurate backend (f32, f64, `FpuF32`); without it no `FPU` |

#![no_std]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]
#![warn(missing_docs)]

pub mod dist;
pub mod f32_cases;
pub mod fish;
pub mod fpu;
pub mod golden;
pub mod homo;
pub mod homog_fit;
pub mod phong;
pub mod proj;
pub mod rot;
pub mod xform2;
pub mod xform3;

use obscura_core::math::Real;

/// The groups, in the order [`run_all`] runs them: (name, runner for `S`).
macro_rules! groups {
    ($s:ty) => {
        [
            ("HOMO", homo::run::<$s> as fn(&mut Checker<'_>)),
            ("ROT", rot::run::<$s>),
            ("XFORM2", xform2::run::<$s>),
            ("XFORM3", xform3::run::<$s>),
            ("HOMOG", homog_fit::run::<$s>),
            ("PROJ", proj::run::<$s>),
            ("DIST", dist::run::<$s>),
            ("FISH", fish::run::<$s>),
            ("F32", f32_cases::run::<$s>),
            ("PHONG", phong::run::<$s>),
            ("FPU", fpu::run::<$s>),
            ("GOLDEN", golden::run::<$s>),
        ]
    };
}

/// Runs every group for the scalar `S` and returns the totals.
pub fn run_all<S: Real>(report: &mut dyn Report) -> Summary {
    let mut total = Summary::default();
    for (group, run) in groups!(S) {
        let mut checker = Checker::new(report, group);
        run(&mut checker);
        total += checker.summary();
    }
    total
}

/// The outcome of one check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Group of the check, e.g. `"ROT"`.
    pub group: &'static str,
    /// Name of the check, e.g. `"ROT-1 exp(1e-9 n)"`.
    pub name: &'static str,
    /// Whether it passed.
    pub passed: bool,
    /// The measured quantity (an error, usually), for the log.
    pub measured: f64,
    /// The limit it was compared against.
    pub limit: f64,
}

/// Where checks send their results.
pub trait Report {
    /// One check's outcome.
    fn outcome(&mut self, outcome: &Outcome);
    /// A digest of the bit patterns of a named sequence of results.
    fn digest(&mut self, group: &'static str, name: &'static str, hash: u64, count: u32) {
        let _ = (group, name, hash, count);
    }
}

/// Counts of passed and failed checks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Checks that passed.
    pub passed: u32,
    /// Checks that failed.
    pub failed: u32,
}

impl core::ops::AddAssign for Summary {
    fn add_assign(&mut self, rhs: Self) {
        // Saturating: a count that cannot grow further stays at u32::MAX instead of wrapping
        // (or panicking in a debug build).
        self.passed = self.passed.saturating_add(rhs.passed);
        self.failed = self.failed.saturating_add(rhs.failed);
    }
}

/// The handle a group uses to record checks.
pub struct Checker<'a> {
    report: &'a mut dyn Report,
    group: &'static str,
    summary: Summary,
}

impl<'a> Checker<'a> {
    /// A checker for `group` reporting to `report`.
    pub fn new(report: &'a mut dyn Report, group: &'static str) -> Self {
        Self {
            report,
            group,
            summary: Summary::default(),
        }
    }

    /// Counts so far.
    #[must_use]
    pub fn summary(&self) -> Summary {
        self.summary
    }

    /// Records `measured ≤ limit` (a NaN measurement fails).
    pub fn le(&mut self, name: &'static str, measured: f64, limit: f64) -> bool {
        let passed = measured <= limit;
        self.record(name, passed, measured, limit)
    }

    /// Records a boolean property (measured 1 for true, 0 for false; limit 1).
    pub fn holds(&mut self, name: &'static str, property: bool) -> bool {
        self.record(name, property, if property { 1.0 } else { 0.0 }, 1.0)
    }

    /// Records that two scalars are bit-identical.
    pub fn bits_eq<S: Real>(&mut self, name: &'static str, got: S, expected: S) -> bool {
        let passed = got.to_bits_u64() == expected.to_bits_u64();
        self.record(name, passed, got.to_f64(), expected.to_f64())
    }

    fn record(&mut self, name: &'static str, passed: bool, measured: f64, limit: f64) -> bool {
        if passed {
            self.summary.passed = self.summary.passed.saturating_add(1);
        } else {
            self.summary.failed = self.summary.failed.saturating_add(1);
        }
        self.report.outcome(&Outcome {
            group: self.group,
            name,
            passed,
            measured,
            limit,
        });
        passed
    }

    /// Emits a finished digest.
    pub fn digest(&mut self, name: &'static str, digest: &Digest) {
        self.report
            .digest(self.group, name, digest.hash, digest.count);
    }
}

/// FNV-1a over the bit patterns of scalars.
#[derive(Clone, Copy, Debug)]
pub struct Digest {
    hash: u64,
    count: u32,
}

impl Default for Digest {
    fn default() -> Self {
        Self::new()
    }
}

impl Digest {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    /// An empty digest.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            hash: Self::OFFSET,
            count: 0,
        }
    }

    /// Adds the exact bit pattern of one scalar.
    pub fn add<S: Real>(&mut self, x: S) {
        for byte in x.to_bits_u64().to_le_bytes() {
            self.hash ^= u64::from(byte);
            self.hash = self.hash.wrapping_mul(Self::PRIME);
        }
        self.count = self.count.saturating_add(1);
    }

    /// The hash so far.
    #[must_use]
    pub const fn hash(&self) -> u64 {
        self.hash
    }

    /// Number of scalars added.
    #[must_use]
    pub const fn count(&self) -> u32 {
        self.count
    }
}

/// The tolerance for the scalar type: `f64_tol` for 53-bit types, `f32_tol` for 24-bit ones.
#[must_use]
pub fn tol<S: Real>(f64_tol: f64, f32_tol: f64) -> f64 {
    if S::MANTISSA_DIGITS > 24 {
        f64_tol
    } else {
        f32_tol
    }
}

/// Machine epsilon of `S` as an f64.
#[must_use]
pub fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}
