//! The firmware programs, independent of the platform: each writes protocol lines (see the crate
//! docs) to a [`core::fmt::Write`] and returns whether it passed.

use core::fmt::Write;
use obscura_checks::{Outcome, Report, Summary, run_all};
use obscura_core::Real;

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

/// Runs every shared check group of `obscura_checks` for `f32` and `f64` and writes the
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

/// A [`Report`] that keeps nothing: the shared checks without any formatting, for the stack
/// measurement of `run_all` itself.
struct Discard;

impl Report for Discard {
    fn outcome(&mut self, _outcome: &Outcome) {}
}

/// Stack measurement on the chip: a function that runs its argument and returns the bytes of
/// stack it used (`platform::stack::high_water`).
pub type StackMeter = fn(&mut dyn FnMut()) -> Option<usize>;

/// The chip's stack visitor: one `STACK` line per operation, the deepest over its inputs.
struct StackVisitor<'a, W: Write> {
    out: &'a mut W,
    meter: StackMeter,
    scalar: &'static str,
}

impl<W: Write> crate::ops::Visitor for StackVisitor<'_, W> {
    fn visit<I: Copy, R>(
        &mut self,
        op: &'static str,
        _unit: crate::ops::ErrorUnit,
        inputs: &[I],
        run: impl Fn(I) -> R,
        _flat: impl Fn(&R) -> Option<crate::ops::Flat>,
    ) {
        let mut deepest = Some(0_usize);
        for &x in inputs {
            let used = (self.meter)(&mut || {
                core::hint::black_box(run(core::hint::black_box(x)));
            });
            deepest = match (deepest, used) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
        }
        write_stack(self.out, op, self.scalar, deepest);
    }
}

fn write_stack<W: Write>(out: &mut W, entry: &str, scalar: &str, bytes: Option<usize>) {
    let _ = match bytes {
        Some(b) => writeln!(out, "STACK|{entry}|{scalar}|{b}"),
        None => writeln!(out, "STACK|{entry}|{scalar}|overflow"),
    };
}

/// `STACK` lines for every operation of the cost table in `S`, and for the shared checks if
/// `checks` (they are written for f32 and f64; other backends fail their tolerances). `false`
/// if a measurement overflowed the painted region or a check failed.
fn stack_for<S: Real, W: Write>(out: &mut W, meter: StackMeter, checks: bool) -> bool {
    let mut v = StackVisitor {
        out,
        meter,
        scalar: S::NAME,
    };
    crate::ops::visit_all::<S, _>(&mut v);
    if !checks {
        return true;
    }
    let mut summary = Summary::default();
    let used = meter(&mut || summary = run_all::<S>(&mut Discard));
    write_stack(v.out, "checks_run_all", S::NAME, used);
    used.is_some() && summary.failed == 0
}

/// The worst-case stack of every operation of the cost table (`STACK|operation|scalar|bytes`,
/// the deepest over the operation's inputs) for every scalar backend, of the shared checks
/// (`checks_run_all`, f32 and f64) and of the minimal firmware's whole work
/// (`minimal_program`, [`project_and_undistort`]).
pub fn run_stack<W: Write>(out: &mut W, meter: StackMeter) -> bool {
    let mut ok = stack_for::<f32, W>(out, meter, true);
    ok &= stack_for::<obscura_core::math::FpuF32, W>(out, meter, false);
    ok &= stack_for::<obscura_core::math::MicromathF32, W>(out, meter, false);
    ok &= stack_for::<f64, W>(out, meter, true);
    let mut minimal_ok = false;
    let used = meter(&mut || minimal_ok = project_and_undistort());
    write_stack(out, "minimal_program", <f32 as Real>::NAME, used);
    ok &= minimal_ok && used.is_some();
    let _ = writeln!(out, "SUMMARY|{}|{}", u32::from(ok), u32::from(!ok));
    ok
}

/// Runs every operation of the cost table once per input, with opaque inputs and results,
/// and counts the calls that failed (the `full` and `nopanic` firmware).
struct RunVisitor {
    failures: u32,
}

impl crate::ops::Visitor for RunVisitor {
    fn visit<I: Copy, R>(
        &mut self,
        _op: &'static str,
        _unit: crate::ops::ErrorUnit,
        inputs: &[I],
        run: impl Fn(I) -> R,
        flat: impl Fn(&R) -> Option<crate::ops::Flat>,
    ) {
        for &x in inputs {
            let r = core::hint::black_box(run(core::hint::black_box(x)));
            if flat(&r).is_none() {
                self.failures += 1;
            }
        }
    }
}

/// Every operation of the cost table for the three f32 backends (and `f64` if `with_f64`):
/// `true` when every call succeeded. Nothing is printed.
pub fn run_everything(with_f64: bool) -> bool {
    let mut v = RunVisitor { failures: 0 };
    crate::ops::visit_all::<f32, _>(&mut v);
    crate::ops::visit_all::<obscura_core::math::FpuF32, _>(&mut v);
    crate::ops::visit_all::<obscura_core::math::MicromathF32, _>(&mut v);
    if with_f64 {
        crate::ops::visit_all::<f64, _>(&mut v);
    }
    v.failures == 0
}

/// The minimal firmware's work: an OpenCV 5-coefficient camera in f32 (libm) projects a few
/// points and undistorts their pixels back; `true` when every round trip is within 1e-3 px.
/// Nothing is printed and nothing is formatted.
pub fn project_and_undistort() -> bool {
    use core::hint::black_box;
    use obscura_core::camera::model::Camera;
    use obscura_core::linalg::Point3;
    use obscura_core::{OpenCv5, Pinhole, UndistortOptions};

    /// Round-trip tolerance, pixels: far above the f32 budget (≈ 5e-4 px at the VGA corner),
    /// far below anything that would mean a wrong solution.
    const ROUND_TRIP_PX: f32 = 1e-3;
    let Ok(pinhole) = Pinhole::try_new(
        black_box(500.0_f32),
        black_box(500.0),
        black_box(319.5),
        black_box(239.5),
        0.0,
    ) else {
        return false;
    };
    let Ok(lens) = OpenCv5::try_new(black_box([-0.28_f32, 0.07, 5e-4, -3e-4, -0.01])) else {
        return false;
    };
    let cam = Camera::new(pinhole, lens);
    let options = UndistortOptions::default();
    let points = black_box([
        Point3::new(0.05_f32, -0.02, 1.0),
        Point3::new(0.4, 0.29, 1.3),
        Point3::new(-0.47, 0.15, 0.9),
        Point3::new(1.5, -1.35, 3.5),
    ]);
    points.iter().all(|p| {
        let Ok(px) = cam.project(p) else {
            return false;
        };
        let Ok(u) = cam.undistort_pixel(&px, &options) else {
            return false;
        };
        let (ex, ey) = (u.point.x - p.x / p.z, u.point.y - p.y / p.z);
        // |Δx|·f compared without a square root: (f·|Δx|)² ≤ tol².
        let f = pinhole.fx();
        (ex * ex + ey * ey) * f * f <= ROUND_TRIP_PX * ROUND_TRIP_PX
    })
}
