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

use obscura_core::camera::batch::{BatchDistortion, PointStatus};
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::{
    Camera, KannalaBrandt4, NoDistortion, OpenCv5, OpenCv8, Pinhole, Rigid3, UndistortOptions,
};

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

/// Both peaks, medians of 3.
fn peaks() -> (f64, f64) {
    (
        median((0..3).map(|_| peak_mul_add()).collect()),
        median((0..3).map(|_| peak_div()).collect()),
    )
}

/// Out-of-cache rows: the traffic floor and the opencv5 batch on [`N_BIG`] points
/// (ns per point).
const N_BIG: usize = 1_000_000;

fn memory_rows(o5: OpenCv5<f64>) -> (f64, f64) {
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
        cam.project_world_points(&pose, black_box(&pts), &mut px, &mut st)
            .expect("lengths");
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
            let s = cam
                .project_world_points(&pose, black_box(&pts), &mut px, &mut st)
                .expect("lengths");
            assert_eq!(s.invalid, 0);
        },
        N,
    );
    Row {
        peak: peaks(),
        case: format!("world → pixel, {name}"),
        per_point_ns,
        batch_ns,
        flops,
    }
}

fn undistortion_row<D: BatchDistortion<f64, M>, const M: usize>(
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
            let s = cam
                .undistort_pixels(black_box(&px), &mut und, &mut st, &o)
                .expect("lengths");
            per_point_calls = s.per_point;
        },
        N,
    );
    Row {
        peak: peaks(),
        case: format!("undistortion at 1e-6 px, {name} ({per_point_calls} of {N} per point)"),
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
    let (peak, peak_d) = peaks();

    let o5 = OpenCv5::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01]).expect("lens");
    let o8 = OpenCv8::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01, 0.02, -0.01, 0.005]).expect("lens");
    let kb = KannalaBrandt4::try_new([0.05, -0.01, 0.002, -3e-4]).expect("lens");
    // Flop counts from the kernels' source (module docs of obscura_core::camera::batch).
    let rows = vec![
        projection_row("pinhole", NoDistortion::new(), (26.0, 1.0)),
        projection_row("opencv5", o5, (53.0, 1.0)),
        projection_row("opencv8", o8, (68.0, 2.0)),
        projection_row("kannala_brandt4", kb, (81.0, 4.0)),
        undistortion_row("opencv5", o5, (3.0 * 66.0 + 40.0, 3.0 * 2.0 + 2.0)),
        undistortion_row("kannala_brandt4", kb, (3.0 * 58.0 + 40.0, 3.0 * 5.0 + 3.0)),
    ];
    let (stream, big) = memory_rows(o5);

    let mut md = format!(
        "Batch kernels against the machine's peak; {cpu}, one thread, f64, {N} points per pass \
         (in cache), median of {REPS}.\n\n\
         Measured peak at the start: {peak:.2} add/multiply per ns (packed, 8 independent \
         chains), {peak_d:.3} divisions per ns; each row's own peaks are in its last column.\n\n\
         | kernel | per-point API (ns/pt) | batch (ns/pt) | speed-up | + − × per pt | ÷ √ per pt | time at peak (ns/pt) | fraction of peak | peaks (±×/ns, ÷/ns) |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---|\n"
    );
    println!("{cpu}: peak {peak:.2} add/mul per ns, {peak_d:.3} div per ns");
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
         memory traffic takes {stream:.2} ns/pt, the opencv5 batch {big:.2} ns/pt ({:.0} % of \
         its time is the traffic floor).\n",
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
