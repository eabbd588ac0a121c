//! The calibrator on the bundled scenes (calib-data/scenes/), rendered and detected as photos
//! would be, against the scenes' exact truth (issue 13's acceptance):
//! * `--model auto` picks the family of the scene's true lens model on every bundled scene
//!   (an OpenCV radial-tangential model for the OpenCV scenes, kb4 for the fisheye ones);
//! * on the fisheye scenes `wide-fisheye` and `fisheye-twin` (a twin of the real
//!   ros-fisheye-800 geometry with steep and close-up views), every leave-one-out subset and
//!   20 seeded random subsets of 8 and of 12 views converge with kb4, their intrinsics within
//!   3σ of the truth (σ of that subset's fit): with ≈ 500 comparisons per scene a Gaussian error
//!   exceeds 3σ in 0.27 % of them (≈ 1.4 expected), so at most [`MAX_BEYOND_3_SIGMA`] of them may,
//!   and none may exceed [`MAX_SIGMAS`] (4σ: 6e-5 each, 0.03 expected).

mod render_support;

use obscura::calibrate::model_choice::select_model;
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::detect::{BoardIndex, BoardSize, Detector};
use obscura::formats::truth_json::{TruthCamera, build};
use obscura::random::SplitMix64;
use obscura::render::Renderer;
use obscura::scene::load_scene;
use obscura_core::camera::distortion::LensModel;
use render_support::bundled;

/// The bound on |error| / σ of a subset's intrinsic against the truth.
const THREE_SIGMA: f64 = 3.0;
/// Fraction of the comparisons allowed beyond 3σ: 1 %, ≈ 4× the Gaussian 0.27 %.
const MAX_BEYOND_3_SIGMA: f64 = 0.01;
/// No comparison may exceed this many σ.
const MAX_SIGMAS: f64 = 4.0;
/// Random subsets of each size.
const SUBSETS: usize = 20;
/// The subset sizes of the issue.
const SUBSET_SIZES: [usize; 2] = [8, 12];

/// Every `.toml` scene bundled in calib-data/scenes, sorted.
fn scene_names() -> Vec<String> {
    let dir = bundled("default")
        .parent()
        .expect("scenes dir")
        .to_path_buf();
    let mut v: Vec<String> = std::fs::read_dir(&dir)
        .expect("scenes dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    v.sort();
    v
}

/// Renders and detects every view; the observations (full and partial boards, square 1) and
/// the truth camera.
fn observe(name: &str) -> (Observations, TruthCamera) {
    let scene = load_scene(&bundled(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let renderer = Renderer::new(&scene).expect("renderer");
    let truth = build(&scene, renderer.plan(), &[]).expect("truth");
    let board = BoardSize::new(scene.board.cols, scene.board.rows).expect("board");
    let mut obs = Observations::new(board, 1.0, truth.camera.image_size).expect("observations");
    let mut detector = Detector::default();
    for k in 0..scene.views.len() {
        let img = renderer
            .render_view(k, &|_| {})
            .unwrap_or_else(|e| panic!("{name} view {k}: {e}"))
            .to_grey();
        if let Ok(b) = detector.detect(&img, board) {
            let labelled: Vec<(BoardIndex, [f64; 2])> =
                b.iter().map(|(i, c)| (i, c.position)).collect();
            obs.push_view(format!("{name}/view_{k:03}"), &labelled)
                .expect("view");
        }
    }
    (obs, truth.camera)
}

/// The family of a lens model: OpenCV radial-tangential or Kannala–Brandt.
fn is_fisheye(model: LensModel) -> bool {
    model == LensModel::KannalaBrandt4
}

#[test]
fn model_auto_picks_the_true_family_on_every_bundled_scene() {
    let names = scene_names();
    assert!(names.len() >= 10, "{names:?}");
    let mut wrong = Vec::new();
    for name in &names {
        let (obs, truth) = observe(name);
        let truth_fisheye = truth.model == "kannala_brandt4";
        let sel = select_model(&obs, &CalibrationOptions::default(), &|_| {})
            .unwrap_or_else(|e| panic!("{name}: model auto failed: {e}"));
        let chosen = sel.calibration.model;
        eprintln!(
            "{name}: truth {} → {} ({} views)",
            truth.model,
            chosen.name(),
            obs.views.len()
        );
        if is_fisheye(chosen) != truth_fisheye {
            wrong.push(format!(
                "{name}: truth {}, chose {}",
                truth.model,
                chosen.name()
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

fn subset(obs: &Observations, keep: &[usize]) -> Observations {
    let mut s = obs.clone();
    s.views = keep.iter().map(|&k| obs.views[k].clone()).collect();
    s
}

/// Every leave-one-out subset and the random subsets: kb4 converges within 3σ of the truth.
fn subsets_converge_within_3_sigma(name: &str, seed: u64) {
    let (obs, truth) = observe(name);
    assert_eq!(truth.model, "kannala_brandt4", "{name}");
    let n = obs.views.len();
    let mut subsets: Vec<(String, Vec<usize>)> = (0..n)
        .map(|k| {
            (
                format!("without view {k}"),
                (0..n).filter(|&j| j != k).collect(),
            )
        })
        .collect();
    let mut rng = SplitMix64::new(seed);
    for size in SUBSET_SIZES {
        for s in 0..SUBSETS {
            let mut idx: Vec<usize> = (0..n).collect();
            for i in 0..size {
                let j = i + (rng.next_u64() % (n - i) as u64) as usize;
                idx.swap(i, j);
            }
            let mut keep = idx[..size].to_vec();
            keep.sort_unstable();
            subsets.push((format!("random {size}-view subset {s}"), keep));
        }
    }
    let options = CalibrationOptions {
        model: LensModel::KannalaBrandt4,
        ..CalibrationOptions::default()
    };
    let mut truth_raw = truth.intrinsics.to_vec();
    truth_raw.push(truth.skew);
    truth_raw.extend(&truth.distortion);
    let (mut worst, mut problems) = (0.0_f64, Vec::new());
    let (mut compared, mut beyond) = (0usize, Vec::new());
    for (label, keep) in &subsets {
        match calibrate(&subset(&obs, keep), &options) {
            Err(e) => problems.push(format!("{name} {label}: {e}")),
            Ok(cal) => {
                for (i, (&v, &s)) in cal.intrinsics.iter().zip(&cal.stddev).enumerate() {
                    if !(s > 0.0) {
                        continue; // fixed
                    }
                    let Some(&t) = truth_raw.get(i) else { continue };
                    let z = (v - t).abs() / s;
                    worst = worst.max(z);
                    compared += 1;
                    let line = format!(
                        "{name} {label}: {} = {v:.6} vs truth {t:.6}: {z:.2}σ (σ {s:.2e})",
                        cal.names[i]
                    );
                    if !(z <= MAX_SIGMAS) {
                        problems.push(line);
                    } else if z > THREE_SIGMA {
                        beyond.push(line);
                    }
                }
            }
        }
    }
    for b in &beyond {
        eprintln!("  beyond 3σ: {b}");
    }
    eprintln!(
        "{name}: {} subsets ({n} leave-one-out, {SUBSETS} each of {SUBSET_SIZES:?} views), {} \
         failures; {} of {compared} parameters beyond 3σ; worst |error|/σ {worst:.2}",
        subsets.len(),
        problems.len(),
        beyond.len()
    );
    if beyond.len() as f64 > MAX_BEYOND_3_SIGMA * compared as f64 {
        problems.push(format!(
            "{name}: {} of {compared} parameters beyond 3σ (at most {:.0} %)",
            beyond.len(),
            100.0 * MAX_BEYOND_3_SIGMA
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn wide_fisheye_subsets_converge_within_3_sigma_of_the_truth() {
    subsets_converge_within_3_sigma("wide-fisheye", 21);
}

#[test]
fn fisheye_twin_subsets_converge_within_3_sigma_of_the_truth() {
    subsets_converge_within_3_sigma("fisheye-twin", 22);
}
