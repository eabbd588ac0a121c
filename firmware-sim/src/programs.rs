//! The firmware programs, independent of the platform: each writes protocol lines (see the crate
//! docs) to a [`core::fmt::Write`] and returns whether it passed.

use core::fmt::Write;
use obscura_core::Real;
use obscura_core::checks::{Outcome, Report, Summary, run_all};

/// A [`Report`] that writes `CHECK` and `DIGEST` lines. Write errors are ignored: the console
/// is the only place they could be reported.
struct LineReport<'w, W: Write> {
    out: &'w mut W,
    scalar: &'static str,
}

impl<W: Write> Report for LineReport<'_, W> {
    fn outcome(&mut self, o: &Outcome) {
        let verdict = if o.passed { "PASS" } else { "FAIL" };
        let _ = writeln!(
            self.out,
            "CHECK|{verdict}|{}|{}|{}|{:e}|{:e}",
            self.scalar, o.group, o.name, o.measured, o.limit
        );
    }

    fn digest(&mut self, group: &'static str, name: &'static str, hash: u64, count: u32) {
        let _ = writeln!(
            self.out,
            "DIGEST|{}|{group}|{name}|{hash:016x}|{count}",
            self.scalar
        );
    }
}

fn run_for<S: Real, W: Write>(out: &mut W) -> Summary {
    let mut report = LineReport {
        out,
        scalar: S::NAME,
    };
    run_all::<S>(&mut report)
}

/// Runs every shared check group of `obscura_core::checks` for `f32` and `f64` and writes the
/// `SUMMARY` line. Returns `true` when nothing failed.
pub fn run_checks<W: Write>(out: &mut W) -> bool {
    let mut total = run_for::<f32, W>(out);
    total += run_for::<f64, W>(out);
    let _ = writeln!(out, "SUMMARY|{}|{}", total.passed, total.failed);
    total.failed == 0 && total.passed > 0
}

/// Instruction counts of the hot operations for every scalar backend available on the chip
/// (`COST` lines; see [`crate::cost`]).
pub fn run_cost<W: Write>(out: &mut W, meter: &crate::cost::Meter) -> bool {
    let _ = writeln!(
        out,
        "CALIBRATION|milliticks_per_instruction|{}",
        meter.milliticks_per_instruction()
    );
    crate::ops::measure_all::<f32, W>(out, meter);
    crate::ops::measure_all::<obscura_core::math::FpuF32, W>(out, meter);
    crate::ops::measure_all::<obscura_core::math::MicromathF32, W>(out, meter);
    crate::ops::measure_all::<f64, W>(out, meter);
    let _ = writeln!(out, "SUMMARY|1|0");
    true
}
