//! Issue 13, part 1 on real photos: kb4 calibration of `../shared/datasets/ros-fisheye-800`
//! (24 grey 800×503 photos of an 8×6 board; Obscura's detector finds 23) converges from every
//! leave-one-out subset and from seeded random subsets of 8 and 12 views, with no
//! initialisation error, to OpenCV's camera (`fisheye::calibrate` on OpenCV's corners,
//! datasets README: fx 289.599, cx 399.678, cy 273.887). No view of the full set is dropped:
//! the detector orders them correctly (its ordering tests), so a drop would be a false alarm.
//!
//! Built with the test gate `real-photos` (host/Cargo.toml); the suite fails in one line when
//! the folder is absent. Run with `--nocapture` for the spread of fx, cx across the subsets beside the mean σ.

mod support;

use std::sync::OnceLock;
use std::time::Instant;

use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::detect::{BoardSize, Detector};
use obscura::imageio::load_grey;
use obscura::random::SplitMix64;
use obscura_core::camera::distortion::LensModel;

/// OpenCV's `fisheye::calibrate` on its own corners (datasets README).
const OPENCV_FX: f64 = 289.599;
const OPENCV_CX: f64 = 399.678;
const OPENCV_CY: f64 = 273.887;
/// fx within 3 % of OpenCV's for 12 views or more, 5 % for 8: the subsets' own least-squares
/// minima spread that far (measured: sd 1.6 % over 8-view subsets, ≈ 5× their σ of ≈ 0.35 %;
/// `every_subset_reaches_its_global_minimum` shows these are the minima, not stuck starts).
const FX_TOLERANCE: f64 = 0.03;
/// The same for 8-view subsets.
const FX_TOLERANCE_8: f64 = 0.05;
/// cx, cy within 10 px of OpenCV's (σ(cx) ≈ 1–2 px on 8 views).
const PP_TOLERANCE_PX: f64 = 10.0;
/// Random subsets of each size.
const SUBSETS: usize = 20;

fn observations() -> &'static Observations {
    static OBS: OnceLock<Observations> = OnceLock::new();
    OBS.get_or_init(|| {
        let dir = support::datasets::require(support::datasets::ROS_FISHEYE_800);
        let board = BoardSize::new(8, 6).unwrap();
        let mut det = Detector::default();
        let mut obs: Option<Observations> = None;
        for p in support::datasets::images(&dir) {
            let img = load_grey(&p).unwrap().image;
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let o = obs.get_or_insert_with(|| {
                Observations::new(board, 1.0, [img.width(), img.height()]).unwrap()
            });
            if let Ok(found) = det.detect(&img, board) {
                let px: Vec<[f64; 2]> = found.corners.iter().map(|c| c.position).collect();
                o.push_full_view(name, &px).unwrap();
            }
        }
        let obs = obs.unwrap();
        assert!(
            obs.views.len() >= 23,
            "only {} boards found",
            obs.views.len()
        );
        obs
    })
}

fn subset(obs: &Observations, keep: &[usize]) -> Observations {
    let mut s = obs.clone();
    s.views = keep.iter().map(|&k| obs.views[k].clone()).collect();
    s
}

fn kb4() -> CalibrationOptions {
    CalibrationOptions {
        model: LensModel::KannalaBrandt4,
        ..CalibrationOptions::default()
    }
}

/// Calibrates each subset; asserts convergence to OpenCV's camera; returns (fx, cx, σfx, σcx).
fn run_subsets(label: &str, subsets: &[Vec<usize>], fx_tolerance: f64) -> Vec<[f64; 4]> {
    let obs = observations();
    let mut out = Vec::new();
    let t = Instant::now();
    for keep in subsets {
        let s = subset(obs, keep);
        let cal = calibrate(&s, &kb4()).unwrap_or_else(|e| panic!("{label} {keep:?}: {e}"));
        let ok = cal.solver.lm.status.converged()
            && (cal.fx() / OPENCV_FX - 1.0).abs() < fx_tolerance
            && (cal.cx() - OPENCV_CX).abs() < PP_TOLERANCE_PX
            && (cal.cy() - OPENCV_CY).abs() < PP_TOLERANCE_PX;
        assert!(
            ok,
            "{label} {keep:?}: fx {:.2}±{:.2} cx {:.2}±{:.2} cy {:.2} rms {:.3} status {:?} cost {:.3}; warnings {:?}",
            cal.fx(),
            cal.stddev_of("fx").unwrap(),
            cal.cx(),
            cal.stddev_of("cx").unwrap(),
            cal.cy(),
            cal.rms_px,
            cal.solver.lm.status,
            cal.solver.lm.final_cost,
            cal.warnings
        );
        out.push([
            cal.fx(),
            cal.cx(),
            cal.stddev_of("fx").unwrap(),
            cal.stddev_of("cx").unwrap(),
        ]);
    }
    let n = out.len() as f64;
    let mean = |i: usize| out.iter().map(|r| r[i]).sum::<f64>() / n;
    let sd = |i: usize| {
        let m = mean(i);
        (out.iter().map(|r| (r[i] - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt()
    };
    let range = |i: usize| {
        let lo = out.iter().map(|r| r[i]).fold(f64::INFINITY, f64::min);
        let hi = out.iter().map(|r| r[i]).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let (flo, fhi) = range(0);
    let (clo, chi) = range(1);
    eprintln!(
        "{label}: {} of {} converged ({:.1} ms per fit); fx {flo:.2}..{fhi:.2} (mean {:.2}, \
         spread sd {:.3}, mean σ {:.3}); cx {clo:.2}..{chi:.2} (mean {:.2}, spread sd {:.3}, \
         mean σ {:.3})",
        out.len(),
        subsets.len(),
        t.elapsed().as_secs_f64() * 1e3 / n,
        mean(0),
        sd(0),
        mean(2),
        mean(1),
        sd(1),
        mean(3)
    );
    out
}

fn random_subsets(n_views: usize, size: usize, seed: u64) -> Vec<Vec<usize>> {
    let mut rng = SplitMix64::new(seed);
    (0..SUBSETS)
        .map(|_| {
            let mut idx: Vec<usize> = (0..n_views).collect();
            // Partial Fisher–Yates.
            for i in 0..size {
                let j = i + (rng.next_u64() % (n_views - i) as u64) as usize;
                idx.swap(i, j);
            }
            let mut s = idx[..size].to_vec();
            s.sort_unstable();
            s
        })
        .collect()
}

#[test]
fn full_set_converges_to_opencv_and_drops_no_view() {
    let obs = observations();
    let t = Instant::now();
    let cal = calibrate(obs, &kb4()).unwrap();
    eprintln!(
        "full set ({} views): fx {:.3} ± {:.3}, fy {:.3}, cx {:.3} ± {:.3}, cy {:.3} ± {:.3}, k {:?}, RMS {:.3} px, {:.1} ms",
        obs.views.len(),
        cal.fx(),
        cal.stddev_of("fx").unwrap(),
        cal.fy(),
        cal.cx(),
        cal.stddev_of("cx").unwrap(),
        cal.cy(),
        cal.stddev_of("cy").unwrap(),
        cal.distortion(),
        cal.rms_px,
        t.elapsed().as_secs_f64() * 1e3
    );
    for w in &cal.warnings {
        eprintln!("  warning: {w}");
    }
    assert!(cal.skipped.is_empty(), "views dropped: {:?}", cal.skipped);
    assert_eq!(cal.views.len(), obs.views.len());
    assert!((cal.fx() / OPENCV_FX - 1.0).abs() < 0.01, "fx {}", cal.fx());
    assert!((cal.cx() - OPENCV_CX).abs() < 3.0 && (cal.cy() - OPENCV_CY).abs() < 3.0);
}

#[test]
fn every_leave_one_out_subset_converges() {
    let n = observations().views.len();
    let subsets: Vec<Vec<usize>> = (0..n)
        .map(|out| (0..n).filter(|&k| k != out).collect())
        .collect();
    run_subsets("leave-one-out", &subsets, FX_TOLERANCE);
}

#[test]
fn random_subsets_of_8_and_12_views_converge() {
    let n = observations().views.len();
    run_subsets(
        "random 8-view subsets",
        &random_subsets(n, 8, 8),
        FX_TOLERANCE_8,
    );
    run_subsets(
        "random 12-view subsets",
        &random_subsets(n, 12, 12),
        FX_TOLERANCE,
    );
}

/// The start is not what limits the subsets: each subset's plain least-squares fit (no
/// outlier rounds, so both runs minimise the same cost) reaches the same cost as a fit started
/// from the full set's solution (the known answer, an independent start), to 1e-9 relative.
#[test]
fn every_subset_reaches_its_global_minimum() {
    use obscura::calibrate::lm::{LmOptions, levenberg_marquardt};
    use obscura::calibrate::params::{Fixes, Layout};
    use obscura::calibrate::pose::Pose;
    use obscura::calibrate::problem::{Problem, State};
    use obscura_core::KannalaBrandt4;
    use obscura_core::linalg::Vector3;
    let obs = observations();
    let plain = CalibrationOptions::plain_least_squares(LensModel::KannalaBrandt4);
    let full = calibrate(obs, &plain).unwrap();
    let n = obs.views.len();
    for keep in random_subsets(n, 12, 12)
        .iter()
        .chain(random_subsets(n, 8, 8).iter())
    {
        let s = subset(obs, keep);
        let ours = calibrate(&s, &plain).unwrap_or_else(|e| panic!("{keep:?}: {e}"));
        let layout = Layout::new(LensModel::KannalaBrandt4, &Fixes::default()).unwrap();
        let problem = Problem::<KannalaBrandt4<f64>, 4>::new(&s, layout);
        let poses = keep
            .iter()
            .map(|&k| {
                let v = &full.views[k];
                Pose::from_rvec_tvec(
                    &Vector3::new(v.rvec[0], v.rvec[1], v.rvec[2]),
                    &Vector3::new(v.tvec[0], v.tvec[1], v.tvec[2]),
                )
            })
            .collect();
        let start = State {
            intrinsics: full.intrinsics.clone(),
            poses,
        };
        let known = levenberg_marquardt(&problem, start, &LmOptions::default(), |_| {}).unwrap();
        let (a, b) = (ours.solver.lm.final_cost, known.report.final_cost);
        assert!(
            (a - b).abs() <= 1e-9 * b,
            "{keep:?}: cost {a} from the generic start, {b} from the full-set solution (fx {} vs {})",
            ours.fx(),
            known.state.intrinsics[0]
        );
    }
}

/// A pinhole-based model on the fisheye: Zhang's closed form is misled by the distortion
/// (principal point 64 px off centre, measured), the generic pinhole start is used instead,
/// and the fit lands with the principal point near the lens's (the closed form's start led to
/// cx ≈ 448 and a cost 2.6× higher, measured before the plausibility rule).
#[test]
fn opencv5_on_the_fisheye_uses_the_generic_start_and_finds_the_centre() {
    use obscura::calibrate::init::{BaseProjection, StartMethod};
    let obs = observations();
    let cal = calibrate(obs, &CalibrationOptions::default()).unwrap();
    eprintln!(
        "opencv5 on fisheye-800: fx {:.2} cx {:.2} cy {:.2} RMS {:.3}; start {:?}",
        cal.fx(),
        cal.cx(),
        cal.cy(),
        cal.rms_px,
        cal.solver.init
    );
    assert_eq!(
        cal.solver.init.method,
        StartMethod::Generic(BaseProjection::Perspective)
    );
    assert!(
        cal.solver
            .init
            .zhang_not_used
            .as_deref()
            .is_some_and(|w| w.contains("principal point"))
    );
    assert!((cal.cx() - OPENCV_CX).abs() < 20.0 && (cal.cy() - OPENCV_CY).abs() < 20.0);
    assert!(
        cal.warnings
            .iter()
            .any(|w| w.contains("Zhang's closed form not used"))
    );
}
