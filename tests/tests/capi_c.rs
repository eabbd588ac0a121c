//! The C interface (`obscura-capi`) from C: the conformance program
//! `core/capi/examples/conformance.c` calls every function of `obscura.h` on the OpenCV golden
//! vectors (`obscura_checks::golden`), on extra cameras and points, and on edge cases (NULL,
//! NaN, ±∞, behind the camera, invalid cameras), and prints every result as the bits of its
//! numbers. This file generates its `cases.h`, compiles it
//!
//! - for the host with the system `cc`, linking the host static library that cargo builds for
//!   this package (feature `c-compiler`), and
//! - for the Cortex-M4F and the Cortex-M3 with `arm-none-eabi-gcc`, linking the
//!   `thumbv7em-none-eabihf` and `thumbv7m-none-eabi` static libraries, run under
//!   `qemu-system-arm` (feature `qemu`),
//!
//! and compares every record with what the Rust API (`obscura_core::Camera`) computes on the
//! host, bit for bit, in f64 and f32 — the Rust firmware's f32 and f64 results are the host's
//! bit for bit (`tests/firmware.rs`), so the C firmware gets the Rust firmware's numbers. The
//! golden projections are also compared with OpenCV's at the core's tolerances. The header
//! compiles as C99 and as C++ (a C++ program links and calls it), and the README's example
//! compiles and runs.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use obscura_checks::golden::{self, F32_BUDGET_ULPS, F64_TOL_PX, data::CASES};
use obscura_core::camera::distortion::{
    KannalaBrandt4, NoDistortion, OpenCv4, OpenCv5, OpenCv8, OpenCv12, UndistortOptions,
};
use obscura_core::linalg::{Point2, Point3};
use obscura_core::{Camera, Error, Pinhole};
use obscura_tests::firmware::{self, CHIPS, Chip};

// --- the cases -------------------------------------------------------------------------------

/// A camera of `cases.h` (f64; its f32 twin is the f32 rounding of every number).
#[derive(Clone, Copy, Debug)]
struct CameraCase {
    model: u32,
    size: (u32, u32),
    /// fx fy cx cy skew.
    pinhole: [f64; 5],
    distortion: [f64; 12],
}

/// An instruction-count case: a camera and ranges of the points and pixels.
struct CostCase {
    name: &'static str,
    camera: usize,
    points: std::ops::Range<usize>,
    pixels: std::ops::Range<usize>,
}

#[derive(Default)]
struct Cases {
    cameras: Vec<CameraCase>,
    /// (camera, point) to project.
    points: Vec<(usize, [f64; 3])>,
    /// (camera, pixel) to unproject.
    pixels: Vec<(usize, [f64; 2])>,
    costs: Vec<CostCase>,
    /// (point index, OpenCV's pixel) of the golden projections.
    golden_pixels: Vec<(usize, [f64; 2])>,
}

/// The lens model numbers of `obscura.h` (`obscura_model_code`).
const PINHOLE: u32 = 0;
const OPENCV4: u32 = 1;
const OPENCV5: u32 = 2;
const OPENCV8: u32 = 3;
const OPENCV12: u32 = 4;
const KB4: u32 = 5;

/// The cost cameras of `firmware-sim/src/ops.rs` (the Rust cost table's inputs): a VGA camera,
/// f = 500 px, principal point (319.5, 239.5), its eight camera-frame points and pixels, and
/// its OpenCV and fisheye lenses.
const COST_FOCAL_PX: f64 = 500.0;
const COST_PRINCIPAL: (f64, f64) = (319.5, 239.5);
const COST_POINTS: [[f64; 3]; 8] = [
    [0.05, -0.02, 1.0],
    [0.4, 0.29, 1.3],
    [-0.47, 0.15, 0.9],
    [1.5, -1.35, 3.5],
    [-2.4, -1.8, 3.9],
    [0.9, 1.1, 2.4],
    [-0.2, 0.6, 1.6],
    [0.002, 0.001, 0.8],
];
const COST_PIXELS: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [639.0, 0.0],
    [0.0, 479.0],
    [639.0, 479.0],
    [320.0, 240.0],
    [100.0, 400.0],
    [500.0, 100.0],
    [250.0, 300.0],
];
const COST_OPENCV_K: [f64; 12] = [
    -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
];
const COST_KB4_K: [f64; 4] = [0.05, -0.01, 0.002, -3e-4];

/// Points beyond the image of most lenses (outside the valid region of the strong ones),
/// behind the camera and overflowing, added to every camera so the statuses are compared too.
const FAR_POINTS: [[f64; 3]; 5] = [
    [3.0, 0.0, 1.0],
    [0.0, -6.0, 1.0],
    [0.2, 0.1, -1.0],
    [1e300, 1e300, 1e-300],
    [0.3, 0.2, 1e-30],
];
/// Pixels far outside the image (no preimage for some lenses).
const FAR_PIXELS: [[f64; 2]; 3] = [[-5000.0, 100.0], [1e6, 1e6], [320.0, -40000.0]];

fn cases() -> Cases {
    let mut c = Cases::default();
    for case in &CASES {
        let model = match case.model {
            golden::Model::OpenCv4 => OPENCV4,
            golden::Model::OpenCv5 => OPENCV5,
            golden::Model::OpenCv8 => OPENCV8,
            golden::Model::OpenCv12 => OPENCV12,
            golden::Model::KannalaBrandt4 => KB4,
        };
        let [fx, fy, cx, cy] = case.k;
        let mut distortion = [0.0; 12];
        distortion[..case.dist.len()].copy_from_slice(case.dist);
        let camera = c.cameras.len();
        c.cameras.push(CameraCase {
            model,
            // The image whose centre is the principal point.
            size: ((2.0 * cx + 1.0) as u32, (2.0 * cy + 1.0) as u32),
            pinhole: [fx, fy, cx, cy, 0.0],
            distortion,
        });
        for p in case.pure {
            c.golden_pixels.push((c.points.len(), p.pixel));
            c.points.push((camera, p.object));
        }
        c.points.extend(FAR_POINTS.map(|p| (camera, p)));
        for u in case.undistort {
            c.pixels.push((camera, u.pixel));
        }
        c.pixels.extend(FAR_PIXELS.map(|p| (camera, p)));
    }
    // A pinhole with skew and unequal focal lengths (every intrinsic reaches the core in its
    // place), with the cost points and pixels.
    let camera = c.cameras.len();
    c.cameras.push(CameraCase {
        model: PINHOLE,
        size: (640, 480),
        pinhole: [512.5, 498.25, 321.75, 238.5, 1.25],
        // Ignored by the pinhole, NaN included.
        distortion: [
            f64::NAN,
            0.3,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
    });
    c.points
        .extend(COST_POINTS.iter().chain(&FAR_POINTS).map(|&p| (camera, p)));
    c.pixels
        .extend(COST_PIXELS.iter().chain(&FAR_PIXELS).map(|&p| (camera, p)));
    // The cost cameras.
    for (name, model, n) in [
        ("opencv4", OPENCV4, 4),
        ("opencv5", OPENCV5, 5),
        ("opencv8", OPENCV8, 8),
        ("opencv12", OPENCV12, 12),
        ("kannala_brandt4", KB4, 4),
    ] {
        let mut distortion = [0.0; 12];
        let k: &[f64] = if model == KB4 {
            &COST_KB4_K
        } else {
            &COST_OPENCV_K[..n]
        };
        distortion[..k.len()].copy_from_slice(k);
        let camera = c.cameras.len();
        c.cameras.push(CameraCase {
            model,
            size: (640, 480),
            pinhole: [
                COST_FOCAL_PX,
                COST_FOCAL_PX,
                COST_PRINCIPAL.0,
                COST_PRINCIPAL.1,
                0.0,
            ],
            distortion,
        });
        let points = c.points.len()..c.points.len() + COST_POINTS.len();
        c.points.extend(COST_POINTS.map(|p| (camera, p)));
        let pixels = c.pixels.len()..c.pixels.len() + COST_PIXELS.len();
        c.pixels.extend(COST_PIXELS.map(|p| (camera, p)));
        c.costs.push(CostCase {
            name,
            camera,
            points,
            pixels,
        });
    }
    c
}

/// `cases.h`: the cases as C initialisers of the structs of `conformance.c`, every number as
/// its bits (f64 and its f32 rounding), so no C compiler's decimal conversion is involved.
fn cases_h(c: &Cases) -> String {
    let b64 = |v: &[f64]| {
        v.iter()
            .map(|x| format!("0x{:016x}ull", x.to_bits()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let b32 = |v: &[f64]| {
        v.iter()
            .map(|&x| format!("0x{:08x}u", (x as f32).to_bits()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = String::from("/* Generated by tests/tests/capi_c.rs; do not edit. */\n");
    s += "static const struct camera_case CAMERAS[] = {\n";
    for cam in &c.cameras {
        s += &format!(
            "  {{{}, {}, {}, {{{}}}, {{{}}}, {{{}}}, {{{}}}}},\n",
            cam.model,
            cam.size.0,
            cam.size.1,
            b64(&cam.pinhole),
            b64(&cam.distortion),
            b32(&cam.pinhole),
            b32(&cam.distortion)
        );
    }
    s += "};\nstatic const struct point_case POINTS[] = {\n";
    for (cam, p) in &c.points {
        s += &format!("  {{{cam}, {{{}}}, {{{}}}}},\n", b64(p), b32(p));
    }
    s += "};\nstatic const struct pixel_case PIXELS[] = {\n";
    for (cam, p) in &c.pixels {
        s += &format!("  {{{cam}, {{{}}}, {{{}}}}},\n", b64(p), b32(p));
    }
    s += "};\nstatic const struct cost_case COST_CASES[] = {\n";
    for k in &c.costs {
        s += &format!(
            "  {{\"{}\", {}, {}, {}, {}, {}}},\n",
            k.name,
            k.camera,
            k.points.start,
            k.points.len(),
            k.pixels.start,
            k.pixels.len()
        );
    }
    s += "};\n";
    s
}

// --- what the Rust API computes ---------------------------------------------------------------

/// The status number of a core error in `obscura.h` (written out here, independently of
/// `obscura-capi`'s own mapping).
fn code(e: Error) -> u32 {
    match e {
        Error::InvalidParameter => 2,
        Error::BehindCamera => 3,
        Error::OutsideValidRegion => 4,
        Error::NotConverged => 5,
        Error::NotFinite => 6,
        Error::AtInfinity => 7,
        Error::ZeroVector => 8,
        Error::Degenerate => 9,
        Error::Singular => 10,
        Error::IllConditioned => 11,
        Error::NotARotation => 12,
        Error::NotRepresentable => 13,
        Error::TooFewPoints => 14,
        Error::LengthMismatch => 15,
        _ => 17,
    }
}

/// Runs `$body` with `$c` bound to the core camera of `$cam` in scalar `$S` (the concrete
/// `Camera<S, OpenCv5<S>>` etc. a Rust program builds); `Err` when the core rejects it.
macro_rules! on_camera {
    ($S:ty, $cam:expr, |$c:ident| $body:expr) => {{
        let cam: &CameraCase = $cam;
        let k: [$S; 12] = cam.distortion.map(|v| v as $S);
        let [fx, fy, cx, cy, skew] = cam.pinhole.map(|v| v as $S);
        let first = |n: usize| k[..n].to_vec();
        if cam.size.0 == 0 || cam.size.1 == 0 {
            Err(Error::InvalidParameter)
        } else {
            match Pinhole::try_new(fx, fy, cx, cy, skew) {
                Err(e) => Err(e),
                Ok(pinhole) => match cam.model {
                    PINHOLE => {
                        let $c = Camera::new(pinhole, NoDistortion::<$S>::new());
                        $body
                    }
                    OPENCV4 => OpenCv4::try_from_slice(&first(4)).and_then(|d| {
                        let $c = Camera::new(pinhole, d);
                        $body
                    }),
                    OPENCV5 => OpenCv5::try_from_slice(&first(5)).and_then(|d| {
                        let $c = Camera::new(pinhole, d);
                        $body
                    }),
                    OPENCV8 => OpenCv8::try_from_slice(&first(8)).and_then(|d| {
                        let $c = Camera::new(pinhole, d);
                        $body
                    }),
                    OPENCV12 => OpenCv12::try_from_slice(&first(12)).and_then(|d| {
                        let $c = Camera::new(pinhole, d);
                        $body
                    }),
                    KB4 => KannalaBrandt4::try_from_slice(&first(4)).and_then(|d| {
                        let $c = Camera::new(pinhole, d);
                        $body
                    }),
                    _ => Err(Error::InvalidParameter),
                },
            }
        }
    }};
}

fn status<T>(r: &Result<T, Error>) -> u32 {
    r.as_ref().map_or_else(|&e| code(e), |_| 0)
}

fn hex64(v: &[f64]) -> String {
    v.iter().map(|x| format!("|{:016x}", x.to_bits())).collect()
}

fn hex32(v: &[f32]) -> String {
    v.iter().map(|x| format!("|{:08x}", x.to_bits())).collect()
}

fn project64(cam: &CameraCase, p: [f64; 3]) -> Result<[f64; 2], Error> {
    if !p.iter().all(|v| v.is_finite()) {
        return Err(Error::NotFinite);
    }
    on_camera!(f64, cam, |c| c
        .project(&Point3::new(p[0], p[1], p[2]))
        .map(|u| [u.x, u.y]))
}

fn project32(cam: &CameraCase, p: [f64; 3]) -> Result<[f32; 2], Error> {
    let p = p.map(|v| v as f32);
    if !p.iter().all(|v| v.is_finite()) {
        return Err(Error::NotFinite);
    }
    on_camera!(f32, cam, |c| c
        .project(&Point3::new(p[0], p[1], p[2]))
        .map(|u| [u.x, u.y]))
}

fn unproject64(cam: &CameraCase, p: [f64; 2]) -> Result<[f64; 3], Error> {
    if !p.iter().all(|v| v.is_finite()) {
        return Err(Error::NotFinite);
    }
    on_camera!(f64, cam, |c| c
        .unproject(&Point2::new(p[0], p[1]), &UndistortOptions::default())
        .map(|r| [r.x, r.y, r.z]))
}

fn unproject32(cam: &CameraCase, p: [f64; 2]) -> Result<[f32; 3], Error> {
    let p = p.map(|v| v as f32);
    if !p.iter().all(|v| v.is_finite()) {
        return Err(Error::NotFinite);
    }
    on_camera!(f32, cam, |c| c
        .unproject(&Point2::new(p[0], p[1]), &UndistortOptions::default())
        .map(|r| [r.x, r.y, r.z]))
}

/// The records the conformance program must print (without COST and CALIBRATION), computed
/// with the Rust API.
fn expected_records(c: &Cases) -> Vec<String> {
    let mut out = Vec::new();
    for (i, cam) in c.cameras.iter().enumerate() {
        let s64 = status(&on_camera!(f64, cam, |_c| Ok(())));
        let s32 = status(&on_camera!(f32, cam, |_c| Ok(())));
        out.push(format!("CHECK|{i}|{s64}|{s32}"));
    }
    for (i, &(cam, p)) in c.points.iter().enumerate() {
        let (r64, r32) = (project64(&c.cameras[cam], p), project32(&c.cameras[cam], p));
        out.push(format!(
            "PROJECT|{i}|{}{}|{}{}",
            status(&r64),
            hex64(&r64.unwrap_or([0.0; 2])),
            status(&r32),
            hex32(&r32.unwrap_or([0.0; 2]))
        ));
    }
    for (i, &(cam, p)) in c.pixels.iter().enumerate() {
        let (r64, r32) = (
            unproject64(&c.cameras[cam], p),
            unproject32(&c.cameras[cam], p),
        );
        out.push(format!(
            "UNPROJECT|{i}|{}{}|{}{}",
            status(&r64),
            hex64(&r64.unwrap_or([0.0; 3])),
            status(&r32),
            hex32(&r32.unwrap_or([0.0; 3]))
        ));
    }
    // The batch functions: one batch per camera, each point's record as the single call's,
    // and the first failure returned.
    for (cam, camera) in c.cameras.iter().enumerate() {
        let mut first = (0, 0);
        for (i, &(_, p)) in c.points.iter().enumerate().filter(|(_, (k, _))| *k == cam) {
            let (r64, r32) = (project64(camera, p), project32(camera, p));
            first = (
                if first.0 == 0 { status(&r64) } else { first.0 },
                if first.1 == 0 { status(&r32) } else { first.1 },
            );
            out.push(format!(
                "PROJECTN|{i}|{}{}|{}{}",
                status(&r64),
                hex64(&r64.unwrap_or([0.0; 2])),
                status(&r32),
                hex32(&r32.unwrap_or([0.0; 2]))
            ));
        }
        out.push(format!("BATCH|project|{cam}|{}|{}", first.0, first.1));
        let mut first = (0, 0);
        for (i, &(_, p)) in c.pixels.iter().enumerate().filter(|(_, (k, _))| *k == cam) {
            let (r64, r32) = (unproject64(camera, p), unproject32(camera, p));
            first = (
                if first.0 == 0 { status(&r64) } else { first.0 },
                if first.1 == 0 { status(&r32) } else { first.1 },
            );
            out.push(format!(
                "UNPROJECTN|{i}|{}{}|{}{}",
                status(&r64),
                hex64(&r64.unwrap_or([0.0; 3])),
                status(&r32),
                hex32(&r32.unwrap_or([0.0; 3]))
            ));
        }
        out.push(format!("BATCH|unproject|{cam}|{}|{}", first.0, first.1));
    }
    // The edge cases of conformance.c, in its order: (name, status, outputs untouched).
    let edges: &[(&str, u32, &str)] = &[
        ("check null camera", 1, "-"),
        ("check_f32 null camera", 1, "-"),
        ("project null camera", 1, "1"),
        ("project null xyz", 1, "1"),
        ("project null uv", 1, "-"),
        ("project_f32 null camera", 1, "1"),
        ("project_f32 null xyz", 1, "1"),
        ("project_f32 null uv", 1, "-"),
        ("unproject null camera", 1, "1"),
        ("unproject null uv", 1, "1"),
        ("unproject null ray", 1, "-"),
        ("unproject_f32 null camera", 1, "1"),
        ("unproject_f32 null uv", 1, "1"),
        ("unproject_f32 null ray", 1, "-"),
        ("project all null", 1, "-"),
        ("project_n null camera", 1, "-"),
        ("project_n null xyz", 1, "-"),
        ("project_n_f32 null uv", 1, "-"),
        ("unproject_n null ray", 1, "-"),
        ("unproject_n_f32 null uv", 1, "-"),
        ("project_n no points", 0, "-"),
        ("project behind", 3, "1"),
        ("project on plane", 3, "1"),
        ("project_f32 behind", 3, "1"),
        ("project_f32 on plane", 3, "1"),
        ("project nan x", 6, "1"),
        ("project_f32 nan x", 6, "1"),
        ("project inf x", 6, "1"),
        ("project_f32 -inf x", 6, "1"),
        ("project nan y", 6, "1"),
        ("project_f32 nan y", 6, "1"),
        ("project inf y", 6, "1"),
        ("project_f32 -inf y", 6, "1"),
        ("project nan z", 6, "1"),
        ("project_f32 nan z", 6, "1"),
        ("project inf z", 6, "1"),
        ("project_f32 -inf z", 6, "1"),
        ("unproject nan u", 6, "1"),
        ("unproject_f32 nan u", 6, "1"),
        ("unproject inf u", 6, "1"),
        ("unproject_f32 -inf u", 6, "1"),
        ("unproject nan v", 6, "1"),
        ("unproject_f32 nan v", 6, "1"),
        ("unproject inf v", 6, "1"),
        ("unproject_f32 -inf v", 6, "1"),
        ("camera fx zero", 2, "1"),
        ("camera fy negative", 2, "1"),
        ("camera fx nan", 2, "1"),
        ("camera cx inf", 2, "1"),
        ("check camera skew nan", 2, "-"),
        ("camera unknown model", 2, "1"),
        ("check camera width zero", 2, "-"),
        ("camera height zero", 2, "1"),
        ("camera k1 nan", 2, "1"),
        // A NaN in an entry the model does not use is ignored: success, outputs written.
        ("camera unused entry nan", 0, "0"),
        ("camera_f32 fx -inf", 2, "1"),
        ("check_f32 camera unknown model", 2, "-"),
        ("project in place", 0, "-"),
        ("unproject_f32 in place", 0, "-"),
    ];
    for (name, s, untouched) in edges {
        out.push(format!("EDGE|{name}|{s}|{untouched}"));
    }
    // In place: the first camera projects (0.1, −0.05, 1) and unprojects (100, 50) in f32.
    let first = &c.cameras[0];
    let (Ok(uv), Ok(ray)) = (
        project64(first, [0.1, -0.05, 1.0]),
        unproject32(first, [100.0, 50.0]),
    ) else {
        panic!("the first camera projects (0.1, -0.05, 1) and unprojects (100, 50)");
    };
    out.push(format!("INPLACE{}{}", hex64(&uv), hex32(&ray)));
    for value in (0..=17).chain([18, 1000, u32::MAX]) {
        let message = obscura_capi::status::message(value)
            .to_str()
            .expect("ASCII messages");
        out.push(format!("STR|{value}|{message}"));
    }
    out.push(format!("DONE|{}", out.len()));
    out
}

// --- comparing --------------------------------------------------------------------------------

/// Compares the program's records with the Rust API's, naming every difference.
fn compare(what: &str, stdout: &str, c: &Cases) {
    let measured = |l: &&str| {
        ["COST|", "COSTN|", "CALIBRATION|"]
            .iter()
            .any(|t| l.starts_with(t))
    };
    let got: Vec<&str> = stdout.lines().filter(|l| !measured(l)).collect();
    let mut want = expected_records(c);
    // DONE counts every record before it, the instruction counts included.
    want.pop();
    want.push(format!(
        "DONE|{}",
        want.len() + stdout.lines().filter(measured).count()
    ));
    let differences: Vec<String> = want
        .iter()
        .zip(&got)
        .filter(|(w, g)| w.as_str() != **g)
        .map(|(w, g)| format!("  C:    {g}\n  Rust: {w}"))
        .collect();
    assert!(
        differences.is_empty() && got.len() == want.len(),
        "{what}: {} of {} records differ from the Rust API ({} printed):\n{}\n--- output ---\n{}",
        differences.len(),
        want.len(),
        got.len(),
        differences
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n"),
        stdout.lines().rev().take(10).collect::<Vec<_>>().join("\n"),
    );
    // The statuses cover success and the lens' failures, not only one outcome.
    let statuses: std::collections::BTreeSet<&str> = got
        .iter()
        .filter(|l| l.starts_with("PROJECT|") || l.starts_with("UNPROJECT|"))
        .filter_map(|l| l.split('|').nth(2))
        .collect();
    for s in ["0", "3", "4", "6"] {
        assert!(
            statuses.contains(s),
            "{what}: no projection ended with status {s}"
        );
    }
}

/// The golden projections against OpenCV at the core's tolerances: |Δu| ≤ 1e-9 px in f64,
/// ≤ 4ε·f·(1 + |x|)² in f32 (`obscura_checks::golden`), read from the program's own output.
fn compare_with_opencv(what: &str, stdout: &str, c: &Cases) {
    let mut worst = (0.0_f64, 0.0_f64);
    for (index, opencv) in &c.golden_pixels {
        let prefix = format!("PROJECT|{index}|");
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&prefix))
            .unwrap_or_else(|| panic!("{what}: no record {prefix}"));
        let f: Vec<&str> = line.split('|').collect();
        assert_eq!((f[2], f[5]), ("0", "0"), "{what}: {line}");
        let u64_ = |s: &str| f64::from_bits(u64::from_str_radix(s, 16).expect("hex"));
        let u32_ = |s: &str| f64::from(f32::from_bits(u32::from_str_radix(s, 16).expect("hex")));
        let (cam, p) = c.points[*index];
        let camera = &c.cameras[cam];
        let focal = camera.pinhole[0].max(camera.pinhole[1]);
        let radius = (p[0] / p[2]).hypot(p[1] / p[2]);
        let f32_tol = F32_BUDGET_ULPS * f64::from(f32::EPSILON) * focal * (1.0 + radius).powi(2);
        let e64 = (u64_(f[3]) - opencv[0]).hypot(u64_(f[4]) - opencv[1]);
        let e32 = (u32_(f[6]) - opencv[0]).hypot(u32_(f[7]) - opencv[1]);
        assert!(
            e64 <= F64_TOL_PX,
            "{what}: {line}: {e64:e} px from OpenCV's {opencv:?}"
        );
        assert!(
            e32 <= f32_tol,
            "{what}: {line}: f32 {e32:e} px > {f32_tol:e} from OpenCV"
        );
        worst = (worst.0.max(e64 / F64_TOL_PX), worst.1.max(e32 / f32_tol));
    }
    println!(
        "{what}: {} golden projections within the core's tolerances of OpenCV (worst error/tolerance: f64 {:.1e}, f32 {:.1e})",
        c.golden_pixels.len(),
        worst.0,
        worst.1
    );
}

// --- building and running -----------------------------------------------------------------

fn workspace() -> PathBuf {
    firmware::workspace_root()
}

fn capi_dir() -> PathBuf {
    workspace().join("core/capi")
}

/// A fresh directory for this test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("capi_c")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the scratch directory can be created");
    dir
}

/// Runs `cmd`, failing the test with its output when it fails.
fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {cmd:?} (is it installed?): {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The host static library cargo built for this package's dev-dependency `obscura-capi`: next
/// to this test binary (`target/<profile>/deps/libobscura_capi-<hash>.a`), the newest if
/// several builds left one.
fn host_static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let deps = exe.parent().expect("the test binary is in a directory");
    std::fs::read_dir(deps)
        .expect("the deps directory is readable")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libobscura_capi-") && n.ends_with(".a"))
        })
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| panic!("no libobscura_capi-*.a in {}", deps.display()))
}

/// What a host program linking the static library needs besides it (std's system libraries:
/// `rustc --print native-static-libs` for x86_64-unknown-linux-gnu).
const HOST_LIBS: [&str; 6] = ["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl"];

/// The warnings every C compilation is held to.
const C_WARNINGS: [&str; 4] = ["-Wall", "-Wextra", "-Werror", "-pedantic"];

#[test]
#[cfg_attr(
    not(feature = "c-compiler"),
    ignore = "needs the system C compiler (cc): tests/run-all.sh runs this test (feature c-compiler)"
)]
fn the_c_program_on_the_host_gets_the_rust_apis_bits_and_the_documented_statuses() {
    let dir = scratch("host");
    let c = cases();
    std::fs::write(dir.join("cases.h"), cases_h(&c)).expect("cases.h is writable");
    let examples = capi_dir().join("examples");
    let exe = dir.join("conformance");
    run(
        Command::new("cc")
            .arg("-std=c99")
            .args(C_WARNINGS)
            .arg("-O1")
            .arg("-I")
            .arg(capi_dir())
            .arg("-I")
            .arg(&dir)
            .arg(examples.join("conformance.c"))
            .arg(examples.join("host_io.c"))
            .arg(host_static_library())
            .args(HOST_LIBS)
            .arg("-o")
            .arg(&exe),
        "cc conformance.c",
    );
    let stdout = run(&mut Command::new(&exe), "the conformance program");
    compare("host", &stdout, &c);
    compare_with_opencv("host", &stdout, &c);
}

#[test]
#[cfg_attr(
    not(feature = "c-compiler"),
    ignore = "needs the system C and C++ compilers: tests/run-all.sh runs this test (feature c-compiler)"
)]
fn the_header_is_c99_and_cxx_and_a_cxx_program_links_the_library() {
    let dir = scratch("header");
    let header = capi_dir().join("obscura.h");
    run(
        Command::new("cc")
            .args(["-std=c99", "-fsyntax-only", "-x", "c"])
            .args(C_WARNINGS)
            .arg(&header),
        "the header as C99",
    );
    run(
        Command::new("c++")
            .args(["-std=c++11", "-fsyntax-only", "-x", "c++"])
            .args(C_WARNINGS)
            .arg(&header),
        "the header as C++11",
    );
    // The extern "C" guards: a C++ program calls the functions and links.
    let source = dir.join("use.cpp");
    std::fs::write(
        &source,
        "#include \"obscura.h\"\n#include <cstdio>\n#include <cstring>\n\
         int main() {\n  obscura_camera cam = {};\n  double xyz[3] = {0.0, 0.0, 1.0};\n\
         double uv[2];\n  std::puts(obscura_status_str(obscura_camera_check(&cam)));\n\
         return obscura_project(&cam, xyz, uv) == OBSCURA_ERR_INVALID_ARGUMENT &&\n\
         std::strcmp(obscura_status_str(OBSCURA_ERR_NULL), \"a pointer argument is NULL\") == 0 ? 0 : 1;\n}\n",
    )
    .expect("use.cpp is writable");
    let exe = dir.join("use");
    run(
        Command::new("c++")
            .arg("-std=c++11")
            .args(C_WARNINGS)
            .arg("-I")
            .arg(capi_dir())
            .arg(&source)
            .arg(host_static_library())
            .args(HOST_LIBS)
            .arg("-o")
            .arg(&exe),
        "c++ use.cpp",
    );
    let out = run(&mut Command::new(&exe), "the C++ program");
    assert_eq!(out.trim(), "parameter out of its valid range");
}

#[test]
#[cfg_attr(
    not(feature = "c-compiler"),
    ignore = "needs the system C compiler (cc): tests/run-all.sh runs this test (feature c-compiler)"
)]
fn the_readme_example_is_the_compiled_one_and_runs() {
    let example = capi_dir().join("examples/project.c");
    let source = std::fs::read_to_string(&example).expect("examples/project.c");
    let readme = std::fs::read_to_string(capi_dir().join("README.md")).expect("README.md");
    assert!(
        readme.contains(&source),
        "core/capi/README.md must show core/capi/examples/project.c as it is"
    );
    let dir = scratch("example");
    let exe = dir.join("project");
    run(
        Command::new("cc")
            .arg("-std=c99")
            .args(C_WARNINGS)
            .arg("-I")
            .arg(capi_dir())
            .arg(&example)
            .arg(host_static_library())
            .args(HOST_LIBS)
            .arg("-o")
            .arg(&exe),
        "cc project.c",
    );
    let out = run(&mut Command::new(&exe), "the README example");
    assert!(out.contains("pixel") && out.contains("ray"), "{out}");
}

// --- the C firmware -----------------------------------------------------------------------------

/// One nested cargo build of the firmware static library at a time (the variants share the
/// output file).
static FIRMWARE_LIBRARY: Mutex<()> = Mutex::new(());

/// Builds the static library for `chip` (release, as the Rust firmware; extra cargo arguments
/// appended) and copies it to `dir`.
fn firmware_static_library(chip: Chip, extra: &[&str], dir: &Path) -> PathBuf {
    let _one_at_a_time = FIRMWARE_LIBRARY.lock().unwrap_or_else(|e| e.into_inner());
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(
        Command::new(cargo)
            .current_dir(workspace())
            // `rustc --crate-type staticlib`: without the rlib the dependencies need only the
            // bitcode for LTO, as for the Rust firmware, so its compiled core is reused.
            .args([
                "rustc",
                "--release",
                "-p",
                "obscura-capi",
                "--target",
                chip.target,
            ])
            .args(extra)
            .args(["--crate-type", "staticlib"])
            .env("CARGO_TARGET_DIR", firmware::firmware_target_dir())
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_ENCODED_RUSTFLAGS"),
        "cargo rustc -p obscura-capi --crate-type staticlib",
    );
    let built = firmware::firmware_target_dir()
        .join(chip.target)
        .join("release/libobscura_capi.a");
    let copy = dir.join("libobscura_capi.a");
    std::fs::copy(&built, &copy).unwrap_or_else(|e| panic!("{}: {e}", built.display()));
    copy
}

/// arm-none-eabi-gcc's flags for the chip: the same core, FPU and float ABI as the Rust target.
fn gcc_flags(chip: Chip) -> &'static [&'static str] {
    match chip.target {
        "thumbv7em-none-eabihf" => &[
            "-mcpu=cortex-m4",
            "-mthumb",
            "-mfloat-abi=hard",
            "-mfpu=fpv4-sp-d16",
        ],
        _ => &["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"],
    }
}

/// Compiles and links C firmware from `sources` (in `core/capi/examples`) with the start-up
/// code, semihosting and the static library `library`.
fn link_firmware(chip: Chip, sources: &[&str], defines: &[&str], library: &Path, exe: &Path) {
    let examples = capi_dir().join("examples");
    run(
        Command::new("arm-none-eabi-gcc")
            .arg("-std=c99")
            .args(C_WARNINGS)
            .args(["-O2", "-ffunction-sections", "-fdata-sections"])
            .args(gcc_flags(chip))
            .args(defines)
            .arg("-I")
            .arg(capi_dir())
            .arg("-I")
            .arg(exe.parent().expect("a directory"))
            .args(sources.iter().map(|s| examples.join(s)))
            .arg(examples.join("cortex_m/startup.c"))
            .arg(examples.join("cortex_m/semihosting.c"))
            .args(["-nostdlib", "-T"])
            .arg(examples.join("cortex_m/link.ld"))
            .args(["-Wl,--gc-sections", "-Wl,--no-warn-execstack"])
            .arg(library)
            .arg("-lgcc")
            .arg("-o")
            .arg(exe),
        "arm-none-eabi-gcc",
    );
}

/// The Rust firmware's count for `op` on `chip` with f32/libm, from the committed cost table.
fn rust_cost(op: &str, chip: Chip) -> Option<u64> {
    let path = workspace().join("calib-data/firmware/costs.json");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    json["operations"]
        .as_array()?
        .iter()
        .find(|o| o["op"] == op)?["instructions"][chip.name]["f32/libm"]
        .as_u64()
}

fn the_c_firmware_gets_the_rust_numbers_on(chip: Chip) {
    let dir = scratch(chip.name);
    let c = cases();
    std::fs::write(dir.join("cases.h"), cases_h(&c)).expect("cases.h is writable");

    // The conformance program, with instruction counts.
    let library = firmware_static_library(chip, &[], &dir);
    let exe = dir.join("conformance.elf");
    link_firmware(
        chip,
        &["conformance.c"],
        &["-DCONFORMANCE_COST"],
        &library,
        &exe,
    );
    let result = firmware::run(chip, &exe).expect("qemu-system-arm runs");
    assert!(
        result.status == Some(0) && !result.timed_out,
        "{}: the C firmware failed ({:?}):\n{}\n{}",
        chip.name,
        result.status,
        result.stdout,
        result.stderr
    );
    compare(chip.name, &result.stdout, &c);
    compare_with_opencv(chip.name, &result.stdout, &c);

    // Instructions per call, beside the Rust firmware's (its `project_*` / `undistort_*` of the
    // same camera on the same inputs, f32/libm).
    let costs = firmware::records(&result.stdout, "COST");
    let batch_costs = firmware::records(&result.stdout, "COSTN");
    assert_eq!(costs.len(), c.costs.len(), "{}: COST records", chip.name);
    assert_eq!(
        batch_costs.len(),
        c.costs.len(),
        "{}: COSTN records",
        chip.name
    );
    for (record, batch) in costs.iter().zip(&batch_costs) {
        let (name, project, unproject) = (record[0], record[1], record[2]);
        let project: u64 = project.parse().expect("a count");
        let unproject: u64 = unproject.parse().expect("a count");
        let rust_project = rust_cost(&format!("project_{name}"), chip);
        let rust_undistort = rust_cost(&format!("undistort_{name}"), chip);
        println!(
            "{} {name}: obscura_project_f32 {project} instructions (Rust Camera::project {}), \
             obscura_unproject_f32 {unproject} (Rust Camera::undistort_pixel {})",
            chip.name,
            rust_project.map_or("?".into(), |r| r.to_string()),
            rust_undistort.map_or("?".into(), |r| r.to_string()),
        );
        println!(
            "{} {name}: in batches, per point obscura_project_n_f32 {} and obscura_unproject_n_f32 {} instructions, plus {} per batch (the camera's validation)",
            chip.name, batch[1], batch[2], batch[3]
        );
        // The C call does the Rust call's work plus the camera's validation: never less.
        if let Some(r) = rust_project {
            assert!(project >= r, "{} {name}: C {project} < Rust {r}", chip.name);
        }
    }

    // The minimal firmware: runs, and its flash is the C figure of the memory table.
    let exe = dir.join("minimal.elf");
    link_firmware(chip, &["minimal.c"], &[], &library, &exe);
    let result = firmware::run(chip, &exe).expect("qemu-system-arm runs");
    assert_eq!(
        result.status,
        Some(0),
        "{}: minimal C firmware: {}",
        chip.name,
        result.stderr
    );
    let size = firmware::size(&exe).expect("llvm-size");
    println!(
        "{} minimal C firmware: flash {} bytes (.text {}, .rodata {}), static RAM {} bytes",
        chip.name,
        size.flash(),
        size.text,
        size.rodata,
        size.ram()
    );

    // The no-panic proof: with the `nopanic` panic handler, which calls a function defined
    // nowhere, the conformance program (every function of the header) still links. (Not run
    // again: the code is the same but for the unreachable handler.)
    let library = firmware_static_library(chip, &["--features", "nopanic"], &dir);
    link_firmware(
        chip,
        &["conformance.c"],
        &[],
        &library,
        &dir.join("nopanic.elf"),
    );

    // ... and the proof can fail: a program calling a function with a reachable panic
    // (feature `deliberate-panic`) does not link, for want of the handler's undefined symbol.
    // (One chip shows the method; the other would cost one more build for the same fact.)
    if chip != CHIPS[0] {
        return;
    }
    let library = firmware_static_library(chip, &["--features", "deliberate-panic"], &dir);
    std::fs::write(
        dir.join("deliberate.c"),
        "#include <stdint.h>\n#include <stddef.h>\nuint32_t obscura_capi_deliberate_panic(size_t);\n\
         volatile size_t index_ = 3;\nint main(void) { return (int)obscura_capi_deliberate_panic(index_); }\n",
    )
    .expect("deliberate.c is writable");
    let out = Command::new("arm-none-eabi-gcc")
        .args(gcc_flags(chip))
        .args([
            "-O2",
            "-ffunction-sections",
            "-fdata-sections",
            "-nostdlib",
            "-T",
        ])
        .arg(capi_dir().join("examples/cortex_m/link.ld"))
        .arg(dir.join("deliberate.c"))
        .arg(capi_dir().join("examples/cortex_m/startup.c"))
        .arg(capi_dir().join("examples/cortex_m/semihosting.c"))
        .args(["-Wl,--gc-sections", "-Wl,--no-warn-execstack"])
        .arg(&library)
        .arg("-lgcc")
        .arg("-o")
        .arg(dir.join("deliberate.elf"))
        .output()
        .expect("arm-none-eabi-gcc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("obscura_capi_reachable_panic"),
        "{}: a reachable panic must fail the link, naming the handler's symbol:\n{stderr}",
        chip.name
    );
}

#[test]
#[cfg_attr(
    not(feature = "qemu"),
    ignore = "needs qemu-system-arm and arm-none-eabi-gcc: tests/run-all.sh installs them and runs this test (feature qemu)"
)]
fn the_c_firmware_gets_the_rust_numbers_on_the_cortex_m4f() {
    the_c_firmware_gets_the_rust_numbers_on(CHIPS[0]);
}

#[test]
#[cfg_attr(
    not(feature = "qemu"),
    ignore = "needs qemu-system-arm and arm-none-eabi-gcc: tests/run-all.sh installs them and runs this test (feature qemu)"
)]
fn the_c_firmware_gets_the_rust_numbers_on_the_cortex_m3() {
    the_c_firmware_gets_the_rust_numbers_on(CHIPS[1]);
}
