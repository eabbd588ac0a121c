//! The physical limit of the batch kernels: ns per point of the batch and the per-point API for
//! each model, the floating-point operations per point of each kernel, the machine's measured
//! peak for that mix of operations, and the fraction of it each kernel reaches.
//!
//! Run: `cargo bench -p obscura-core --bench batch` (≈ 30 s). Writes the table to
//! `$CARGO_TARGET_DIR/bench-results/batch-limit.md` (default `target/`); the committed copy is
//! `calib-data/bench/batch-limit.md`.
//!
//! **Peak.** Eight independent chains of `a = a·b + c` (a separate multiply and add: the
//! portable x86_64 target has no FMA, so the kernels cannot use one either) on `[f64; 8]` lanes,
//! the loop the vectoriser turns into packed multiplies and adds with no dependency stall: the
//! highest rate of +, −, × the core's code can reach on this machine. Division has its own
//! unit, so it is measured apart (`a = b / a`, eight chains), and each kernel's time is
//! compared with the time its adds/multiplies *and* divisions would take at those peaks. The
//! peaks are measured again right before each row (the machine is shared: its speed changes
//! from minute to minute), and each row's fraction uses its own.
//!
//! **Memory.** Out of cache (10⁶ points: 24 MB in, 16 + 1 MB out) the limit is the memory
//! system, not the arithmetic: the `stream` row times the cheapest loop with the same traffic
//! (read a point, write a pixel and a status byte) over 10⁶ points, and the opencv5 batch is
//! timed on the same 10⁶ points beside it.

use std::hint::black_box;
use std::time::Instant;

use obscura_core::camera::batch::{BatchDistortion, BatchSummary, PointStatus};
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::{
    Camera, KannalaBrandt4, NoDistortion, OpenCv5, OpenCv8, Pinhole, Rigid3, UndistortOptions,
};

/// (+ − ×, ÷ and √) per point of each kernel, counted from its source (module docs of
/// `obscura_core::camera::batch`): R·P + t 18, X/Z and Y/Z 2 and one reciprocal, K 6.
const FLOPS_PINHOLE: (f64, f64) = (26.0, 1.0);
/// As pinhole, + D 27.
const FLOPS_OPENCV5: (f64, f64) = (53.0, 1.0);
/// As pinhole, + the rational and prism terms 42 and their division.
const FLOPS_OPENCV8: (f64, f64) = (68.0, 2.0);
/// R·P + t 18, K 6, ρ² 3 and √, the ray-form arctangent 32 (band tests 4, t 1, Estrin 23,
/// w + w·t·P 3, offset 1) and its division, θ² and P(θ²) 9, θ·P 1 and the division by ρ,
/// the scale 2, the fast test's U·Z² 2 (no 1/Z: the ray form does not normalise).
const FLOPS_KB4: (f64, f64) = (73.0, 3.0);
/// K⁻¹ 5 and 2 ÷, the start 40, three Newton steps of ≈ 66 and 2 ÷.
const FLOPS_UNDISTORT_OPENCV5: (f64, f64) = (3.0 * 66.0 + 40.0, 3.0 * 2.0 + 2.0);
/// K⁻¹ 5 and 2 ÷, |x_d| 3 and √, the start 36, r 1, one evaluation of the residual (the
/// arctangent 30 and its ÷, θ_d(θ) and the test 18), x = (r/|x_d|)·x_d 2 and ÷, finiteness 3:
/// from the fitted start this lens meets 1e-6 px at the first test, so no Newton step (≈ 30 and
/// one ÷ each) is taken.
const FLOPS_UNDISTORT_KB4: (f64, f64) = (98.0, 5.0);

/// Points per timed pass (fits in L2 with its outputs: 8192·(24 + 16 + 1) bytes).
const N: usize = 8192;
/// Timed passes per measurement; the median of [`REPS`] measurements is reported.
const PASSES: usize = 200;
const REPS: usize = 7;
/// Operations of the peak kernels per timed call.
const PEAK_ITERS: usize = 2_000_000;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median ns per call of `f`, over `PASSES` calls per measurement.
fn ns_per(mut f: impl FnMut(), per_call: usize) -> f64 {
    f();
    let v = (0..REPS)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..PASSES {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / (PASSES * per_call) as f64
        })
        .collect();
    median(v)
}

/// Peak of packed multiply + add, in operations per ns (one multiply and one add per lane and
/// iteration, eight lanes, eight independent chains).
#[inline(always)]
fn peak_mul_add() -> f64 {
    let mut a = [[1.0f64; 8]; 8];
    let b = black_box([0.999_999_9f64; 8]);
    let c = black_box([1e-7f64; 8]);
    let t = Instant::now();
    for _ in 0..PEAK_ITERS {
        for ch in &mut a {
            for i in 0..8 {
                ch[i] = ch[i] * b[i] + c[i];
            }
        }
    }
    let s = t.elapsed().as_secs_f64();
    black_box(a);
    (PEAK_ITERS * 8 * 8 * 2) as f64 / (s * 1e9)
}

/// Peak of packed division, in divisions per ns (eight lanes, eight independent chains).
#[inline(always)]
fn peak_div() -> f64 {
    let mut a = [[1.5f64; 8]; 8];
    let b = black_box([1.000_000_1f64; 8]);
    let iters = PEAK_ITERS / 4;
    let t = Instant::now();
    for _ in 0..iters {
        for ch in &mut a {
            for i in 0..8 {
                ch[i] = b[i] / ch[i];
            }
        }
    }
    let s = t.elapsed().as_secs_f64();
    black_box(a);
    (iters * 8 * 8) as f64 / (s * 1e9)
}

/// Both peaks at `width`, medians of 3.
fn peaks(width: Width) -> (f64, f64) {
    (
        median((0..3).map(|_| width.peak_mul_add()).collect()),
        median((0..3).map(|_| width.peak_div()).collect()),
    )
}

/// The instruction sets the rows are measured for: the portable build (x86_64: SSE2, 2 f64 per
/// instruction) and the widest build this CPU runs (AVX-512 F/VL/DQ/BW, 8 f64; else AVX2, 4),
/// the same code compiled for it by the `#[target_feature]` wrappers of [`wide`], entered
/// after runtime detection — as `host/benches/xcheck.rs` does. The peaks are measured at each
/// width, so each row's fraction compares the kernel with the machine at the same width.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Width {
    Portable,
    Avx2,
    Avx512,
}

impl Width {
    /// The widest build this CPU runs.
    fn widest() -> Width {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512bw")
            {
                return Width::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Width::Avx2;
            }
        }
        Width::Portable
    }

    fn name(self) -> &'static str {
        match self {
            Width::Portable => "portable",
            Width::Avx2 => "AVX2",
            Width::Avx512 => "AVX-512",
        }
    }
}

/// Dispatch of `Width`'s methods to the wrappers (a width other than `Portable` is only ever
/// the one `Width::widest` detected, so the CPU has its features).
macro_rules! dispatch {
    ($self:expr, $name:ident ( $($arg:expr),* )) => {
        match $self {
            Width::Portable => $name($($arg),*),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Width::widest` detected the features on this CPU (the only
            // precondition of a `#[target_feature]` function).
            #[allow(unsafe_code)]
            Width::Avx2 => unsafe { wide::avx2::$name($($arg),*) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            #[allow(unsafe_code)]
            Width::Avx512 => unsafe { wide::avx512::$name($($arg),*) },
            #[cfg(not(target_arch = "x86_64"))]
            _ => $name($($arg),*),
        }
    };
}

impl Width {
    fn peak_mul_add(self) -> f64 {
        dispatch!(self, peak_mul_add())
    }
    fn peak_div(self) -> f64 {
        dispatch!(self, peak_div())
    }
    fn project<D: BatchDistortion<f64, M>, const M: usize>(
        self,
        cam: &Camera<f64, D>,
        pose: &Rigid3<f64>,
        pts: &[Point3<f64>],
        px: &mut [Point2<f64>],
        st: &mut [PointStatus],
    ) -> BatchSummary {
        dispatch!(self, project(cam, pose, pts, px, st))
    }
    fn undistort<D: BatchDistortion<f64, M>, const M: usize>(
        self,
        cam: &Camera<f64, D>,
        pixels: &[Point2<f64>],
        out: &mut [Point2<f64>],
        st: &mut [PointStatus],
        o: &UndistortOptions<f64>,
    ) -> BatchSummary {
        dispatch!(self, undistort(cam, pixels, out, st, o))
    }
}

/// The batch projection, inlined into each width's wrapper.
#[inline(always)]
fn project<D: BatchDistortion<f64, M>, const M: usize>(
    cam: &Camera<f64, D>,
    pose: &Rigid3<f64>,
    pts: &[Point3<f64>],
    px: &mut [Point2<f64>],
    st: &mut [PointStatus],
) -> BatchSummary {
    cam.project_world_points(pose, pts, px, st)
        .expect("lengths")
}

/// The batch undistortion, inlined into each width's wrapper.
#[inline(always)]
fn undistort<D: BatchDistortion<f64, M>, const M: usize>(
    cam: &Camera<f64, D>,
    pixels: &[Point2<f64>],
    out: &mut [Point2<f64>],
    st: &mut [PointStatus],
    o: &UndistortOptions<f64>,
) -> BatchSummary {
    cam.undistort_pixels(pixels, out, st, o).expect("lengths")
}

/// The wrappers compiled for AVX2 and AVX-512 (see [`Width`]).
#[cfg(target_arch = "x86_64")]
mod wide {
    macro_rules! wrappers {
        ($module:ident, $features:literal) => {
            pub(crate) mod $module {
                use super::super::*;

                #[target_feature(enable = $features)]
                pub(crate) fn peak_mul_add() -> f64 {
                    super::super::peak_mul_add()
                }
                #[target_feature(enable = $features)]
                pub(crate) fn peak_div() -> f64 {
                    super::super::peak_div()
                }
                #[target_feature(enable = $features)]
                pub(crate) fn project<D: BatchDistortion<f64, M>, const M: usize>(
                    cam: &Camera<f64, D>,
                    pose: &Rigid3<f64>,
                    pts: &[Point3<f64>],
                    px: &mut [Point2<f64>],
                    st: &mut [PointStatus],
                ) -> BatchSummary {
                    super::super::project(cam, pose, pts, px, st)
                }
                #[target_feature(enable = $features)]
                pub(crate) fn undistort<D: BatchDistortion<f64, M>, const M: usize>(
                    cam: &Camera<f64, D>,
                    pixels: &[Point2<f64>],
                    out: &mut [Point2<f64>],
                    st: &mut [PointStatus],
                    o: &UndistortOptions<f64>,
                ) -> BatchSummary {
                    super::super::undistort(cam, pixels, out, st, o)
                }
            }
        };
    }
    wrappers!(avx2, "avx2");
    wrappers!(avx512, "avx512f,avx512vl,avx512dq,avx512bw");
}

/// Out-of-cache rows: the traffic floor and the opencv5 batch on [`N_BIG`] points
/// (ns per point).
const N_BIG: usize = 1_000_000;

fn memory_rows(width: Width, o5: OpenCv5<f64>) -> (f64, f64) {
    let (small, pose) = scene();
    let pts: Vec<Point3<f64>> = small.iter().cycle().take(N_BIG).copied().collect();
    let mut px = vec![Point2::new(1.0, 1.0); N_BIG];
    let mut st = vec![PointStatus::Other; N_BIG];
    let reps = 11;
    let time = |f: &mut dyn FnMut()| {
        f();
        median(
            (0..reps)
                .map(|_| {
                    let t = Instant::now();
                    f();
                    t.elapsed().as_secs_f64() * 1e9 / N_BIG as f64
                })
                .collect(),
        )
    };
    let stream = time(&mut || {
        for ((p, o), s) in black_box(&pts).iter().zip(px.iter_mut()).zip(st.iter_mut()) {
            o.x = p.x + p.z;
            o.y = p.y + p.z;
            *s = if p.z > 0.0 {
                PointStatus::Valid
            } else {
                PointStatus::Other
            };
        }
    });
    let cam = Camera::new(pinhole(), o5);
    let batch = time(&mut || {
        width.project(&cam, &pose, black_box(&pts), &mut px, &mut st);
    });
    (stream, batch)
}

fn pinhole() -> Pinhole<f64> {
    Pinhole::try_new(800.0, 805.0, 641.3, 478.6, 0.0).expect("pinhole")
}

fn scene() -> (Vec<Point3<f64>>, Rigid3<f64>) {
    let side = (N as f64).sqrt().ceil() as usize;
    let pts = (0..N)
        .map(|k| {
            let (i, j) = ((k / side) as f64, (k % side) as f64);
            let s = 1.0 / side as f64;
            Point3::new(-0.55 + 1.1 * j * s, -0.4 + 0.8 * i * s, 0.1 * j * s)
        })
        .collect();
    let pose = Rigid3::from_rvec_tvec(
        &Vector3::new(0.05, -0.1, 0.02),
        &Vector3::new(0.0, 0.0, 1.0),
    );
    (pts, pose)
}

struct Row {
    case: String,
    /// Measured peaks just before the row: (add/mul per ns, div per ns).
    peak: (f64, f64),
    per_point_ns: f64,
    batch_ns: f64,
    /// (+ − ×, ÷ and √) per point of the batch kernel.
    flops: (f64, f64),
}

fn projection_row<D: BatchDistortion<f64, M>, const M: usize>(
    width: Width,
    name: &str,
    d: D,
    flops: (f64, f64),
) -> Row {
    let cam = Camera::new(pinhole(), d);
    let (pts, pose) = scene();
    let mut px = vec![Point2::origin(); N];
    let mut st = vec![PointStatus::Valid; N];
    let per_point_ns = ns_per(
        || {
            for (o, p) in px.iter_mut().zip(&pts) {
                *o = cam
                    .project_world(&pose, black_box(p))
                    .unwrap_or(Point2::new(f64::NAN, f64::NAN));
            }
        },
        N,
    );
    let batch_ns = ns_per(
        || {
            let s = width.project(&cam, &pose, black_box(&pts), &mut px, &mut st);
            assert_eq!(s.invalid, 0);
        },
        N,
    );
    Row {
        peak: peaks(width),
        case: format!("world → pixel, {name} ({})", width.name()),
        per_point_ns,
        batch_ns,
        flops,
    }
}

fn undistortion_row<D: BatchDistortion<f64, M>, const M: usize>(
    width: Width,
    name: &str,
    d: D,
    flops: (f64, f64),
) -> Row {
    let cam = Camera::new(pinhole(), d);
    let (pts, pose) = scene();
    let mut px = vec![Point2::origin(); N];
    let mut st = vec![PointStatus::Valid; N];
    cam.project_world_points(&pose, &pts, &mut px, &mut st)
        .expect("lengths");
    let o = UndistortOptions::from_pixels(1e-6, 805.0).expect("options");
    let mut und = vec![Point2::origin(); N];
    let per_point_ns = ns_per(
        || {
            for (u, p) in und.iter_mut().zip(&px) {
                *u = cam
                    .undistort_pixel(black_box(p), &o)
                    .map_or(Point2::new(f64::NAN, f64::NAN), |x| x.point);
            }
        },
        N,
    );
    let mut per_point_calls = 0;
    let batch_ns = ns_per(
        || {
            let s = width.undistort(&cam, black_box(&px), &mut und, &mut st, &o);
            per_point_calls = s.per_point;
        },
        N,
    );
    Row {
        peak: peaks(width),
        case: format!(
            "undistortion at 1e-6 px, {name} ({}; {per_point_calls} of {N} per point)",
            width.name()
        ),
        per_point_ns,
        batch_ns,
        flops,
    }
}

fn main() {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let widest = Width::widest();
    let widths: Vec<Width> = if widest == Width::Portable {
        vec![Width::Portable]
    } else {
        vec![Width::Portable, widest]
    };
    let (peak, peak_d) = peaks(Width::Portable);
    let (peak_w, peak_wd) = peaks(widest);

    let o5 = OpenCv5::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01]).expect("lens");
    let o8 = OpenCv8::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01, 0.02, -0.01, 0.005]).expect("lens");
    let kb = KannalaBrandt4::try_new([0.05, -0.01, 0.002, -3e-4]).expect("lens");
    // Flop counts from the kernels' source (module docs of obscura_core::camera::batch).
    let mut rows = Vec::new();
    for &w in &widths {
        rows.push(projection_row(
            w,
            "pinhole",
            NoDistortion::new(),
            FLOPS_PINHOLE,
        ));
        rows.push(projection_row(w, "opencv5", o5, FLOPS_OPENCV5));
        rows.push(projection_row(w, "opencv8", o8, FLOPS_OPENCV8));
        rows.push(projection_row(w, "kannala_brandt4", kb, FLOPS_KB4));
    }
    for &w in &widths {
        rows.push(undistortion_row(w, "opencv5", o5, FLOPS_UNDISTORT_OPENCV5));
        rows.push(undistortion_row(
            w,
            "kannala_brandt4",
            kb,
            FLOPS_UNDISTORT_KB4,
        ));
    }
    let (stream, big) = memory_rows(widest, o5);

    let widest_name = widest.name();
    let mut md = format!(
        "Batch kernels against the machine's peak; {cpu}, one thread, f64, {N} points per pass \
         (in cache), median of {REPS}.\n\n\
         Measured peak at the start: portable {peak:.2} add/multiply per ns (packed, 8 \
         independent chains), {peak_d:.3} divisions per ns; {widest_name} {peak_w:.2} and \
         {peak_wd:.3}; each row's own peaks (at its width) are in its last column.\n\n\
         | kernel | per-point API (ns/pt) | batch (ns/pt) | speed-up | + − × per pt | ÷ √ per pt | time at peak (ns/pt) | fraction of peak | peaks (±×/ns, ÷/ns) |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---|\n"
    );
    println!(
        "{cpu}: peak portable {peak:.2} add/mul per ns, {peak_d:.3} div per ns; {widest_name} \
         {peak_w:.2}, {peak_wd:.3}"
    );
    for r in &rows {
        let at_peak = r.flops.0 / r.peak.0 + r.flops.1 / r.peak.1;
        let line = format!(
            "| {} | {:.2} | {:.2} | {:.1}× | {:.0} | {:.0} | {:.2} | {:.0} % | {:.1}, {:.2} |\n",
            r.case,
            r.per_point_ns,
            r.batch_ns,
            r.per_point_ns / r.batch_ns,
            r.flops.0,
            r.flops.1,
            at_peak,
            100.0 * at_peak / r.batch_ns,
            r.peak.0,
            r.peak.1
        );
        print!("{line}");
        md.push_str(&line);
    }
    let mem = format!(
        "\nOut of cache, {N_BIG} points (24 MB in, 17 MB out): the cheapest loop with the same \
         memory traffic takes {stream:.2} ns/pt, the opencv5 batch ({widest_name}) {big:.2} ns/pt \
         ({:.0} % of its time is the traffic floor).\n",
        100.0 * stream / big
    );
    print!("{mem}");
    md.push_str(&mem);
    md.push_str(
        "\nRegenerate: `cargo bench -p obscura-core --bench batch` (writes \
         `target/bench-results/batch-limit.md`).\n",
    );
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), Into::into);
    let out = target.join("bench-results");
    if std::fs::create_dir_all(&out).is_ok() {
        let _ = std::fs::write(out.join("batch-limit.md"), md);
        println!("written: {}", out.join("batch-limit.md").display());
    }
}
