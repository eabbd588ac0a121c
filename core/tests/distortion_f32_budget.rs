//! The f32 error budget of the distortion models (stated in the docs of
//! `obscura_core::camera::distortion`): the worst pixel error of f32 `distort` and `undistort`
//! against the same computation in f64, over a 161 × 121 grid of pixels covering the whole
//! image, for a 640×480 camera (f = 500 px) and a 4000×3000 camera (f = 3000 px), with
//! typical, strong and rational wide-angle OpenCV lenses and a fisheye.
//!
//! Errors are pixel errors of an ideal pinhole image: f·|x_f32 − x_f64| (f·|x_d,f32 − x_d,f64|
//! for distort), both starting from the f32 rounding of the exact f64 input, so the figures
//! include the quantisation of the input. Run with `--nocapture` to print the table.
//!
//! The asserted bound is per pixel: error ≤ BUDGET_ULPS · ε_f32 · f · (1 + |x|)², where |x| is
//! the normalised radius: the inputs and outputs carry ulp(|x|) ≈ ε|x| each and the lens terms
//! grow like |x|² relative to them.

use obscura_core::Real;
use obscura_core::camera::distortion::{
    Distortion, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, UndistortOptions,
};
use obscura_core::linalg::Point2;

/// Per-pixel bound in units of ε_f32·f·(1 + |x|)².
const BUDGET_ULPS: f64 = 4.0;
/// Grid of pixels over the image.
const GRID: (u32, u32) = (161, 121);

struct Camera {
    name: &'static str,
    size: (f64, f64),
    f: f64,
}

const CAMERAS: [Camera; 2] = [
    Camera {
        name: "640x480 f=500",
        size: (640.0, 480.0),
        f: 500.0,
    },
    Camera {
        name: "4000x3000 f=3000",
        size: (4000.0, 3000.0),
        f: 3000.0,
    },
];

#[derive(Default)]
struct Figures {
    distort_max: f64,
    undistort_max: f64,
    distort_rms: f64,
    undistort_rms: f64,
    /// Largest error / (ε·f·(1 + |x|)²).
    worst_ulps: f64,
    n: u32,
}

fn measure<const N: usize, D32: Distortion<f32, N>, D64: Distortion<f64, N>>(
    cam: &Camera,
    d32: &D32,
    d64: &D64,
) -> Figures {
    let o32 = UndistortOptions::<f32>::default();
    let o64 = UndistortOptions::<f64>::default();
    let (cx, cy) = ((cam.size.0 - 1.0) / 2.0, (cam.size.1 - 1.0) / 2.0);
    let eps = f64::from(f32::EPSILON);
    let mut fig = Figures::default();
    let (mut sd, mut su) = (0.0, 0.0);
    for i in 0..GRID.0 {
        for j in 0..GRID.1 {
            let u = (cam.size.0 - 1.0) * f64::from(i) / f64::from(GRID.0 - 1);
            let v = (cam.size.1 - 1.0) * f64::from(j) / f64::from(GRID.1 - 1);
            let xd64 = Point2::new((u - cx) / cam.f, (v - cy) / cam.f);
            let x64 = d64.undistort(&xd64, &o64).unwrap().point;
            let radius = x64.x.hypot(x64.y);
            let bound = BUDGET_ULPS * eps * cam.f * (1.0 + radius).powi(2);

            let x32 = Point2::new(x64.x as f32, x64.y as f32);
            let xd32 = d32.distort(&x32).unwrap();
            let xd_ref = d64.distort(&x64).unwrap();
            let ed = cam.f * (f64::from(xd32.x) - xd_ref.x).hypot(f64::from(xd32.y) - xd_ref.y);
            assert!(
                ed <= bound,
                "{} ({u}, {v}): distort {ed:e} px > {bound:e}",
                cam.name
            );

            let xd_in = Point2::new(xd64.x as f32, xd64.y as f32);
            let und = d32.undistort(&xd_in, &o32).unwrap().point;
            let eu = cam.f * (f64::from(und.x) - x64.x).hypot(f64::from(und.y) - x64.y);
            assert!(
                eu <= bound,
                "{} ({u}, {v}): undistort {eu:e} px > {bound:e}",
                cam.name
            );

            fig.worst_ulps = fig.worst_ulps.max(ed.max(eu) / (bound / BUDGET_ULPS));
            fig.distort_max = fig.distort_max.max(ed);
            fig.undistort_max = fig.undistort_max.max(eu);
            sd += ed * ed;
            su += eu * eu;
            fig.n += 1;
        }
    }
    fig.distort_rms = (sd / f64::from(fig.n)).sqrt();
    fig.undistort_rms = (su / f64::from(fig.n)).sqrt();
    fig
}

fn report<const N: usize, D32: Distortion<f32, N>, D64: Distortion<f64, N>>(
    lens: &str,
    d32: &D32,
    d64: &D64,
) {
    for cam in &CAMERAS {
        let f = measure(cam, d32, d64);
        println!(
            "| {:18} | {:9} | {:.1e} (rms {:.1e}) | {:.1e} (rms {:.1e}) | {:.2} |",
            cam.name,
            lens,
            f.distort_max,
            f.distort_rms,
            f.undistort_max,
            f.undistort_rms,
            f.worst_ulps
        );
    }
}

fn pair<S: Real>(k: &[f64]) -> Vec<S> {
    k.iter().map(|&v| S::from_f64(v)).collect()
}

/// k1 = −0.28, k2 = 0.07, p1 = 5e-4, p2 = −3e-4 (hard-cases DIST-3).
const TYPICAL: [f64; 4] = [-0.28, 0.07, 5e-4, -3e-4];
/// A strong barrel lens (valid to r = 1.65, r_d,max = 0.966 > the image corner at 0.83).
const STRONG: [f64; 5] = [-0.42, 0.18, 1e-3, -8e-4, -0.03];
/// A rational wide-angle lens (the image corner of 640×480 at f = 500 is 66° off-axis).
const RATIONAL: [f64; 8] = [1.2, 0.3, 1e-4, -2e-4, 0.005, 1.6, 0.6, 0.02];
/// A fisheye lens used at moderate angles.
const FISHEYE: [f64; 4] = [0.05, -0.01, 0.002, -3e-4];

#[test]
fn f32_error_budget() {
    println!(
        "| camera             | lens      | distort, max px (rms) | undistort, max px (rms) | \
         max / (ε·f·(1+|x|)²) |"
    );
    // Coefficients are rounded to f32 once; the f64 model uses the same values exactly.
    let t32 = OpenCv4::try_from_slice(&pair::<f32>(&TYPICAL)).unwrap();
    let t64 = OpenCv4::try_from_slice(
        &pair::<f32>(&TYPICAL)
            .iter()
            .map(|&v| f64::from(v))
            .collect::<Vec<_>>(),
    )
    .unwrap();
    report("typical", &t32, &t64);
    let s32 = OpenCv5::try_from_slice(&pair::<f32>(&STRONG)).unwrap();
    let s64 = OpenCv5::try_from_slice(
        &pair::<f32>(&STRONG)
            .iter()
            .map(|&v| f64::from(v))
            .collect::<Vec<_>>(),
    )
    .unwrap();
    report("strong", &s32, &s64);
    let r32 = OpenCv8::try_from_slice(&pair::<f32>(&RATIONAL)).unwrap();
    let r64 = OpenCv8::try_from_slice(
        &pair::<f32>(&RATIONAL)
            .iter()
            .map(|&v| f64::from(v))
            .collect::<Vec<_>>(),
    )
    .unwrap();
    report("rational", &r32, &r64);
    let f32m = KannalaBrandt4::try_from_slice(&pair::<f32>(&FISHEYE)).unwrap();
    let f64m = KannalaBrandt4::try_from_slice(
        &pair::<f32>(&FISHEYE)
            .iter()
            .map(|&v| f64::from(v))
            .collect::<Vec<_>>(),
    )
    .unwrap();
    report("fisheye", &f32m, &f64m);
}
