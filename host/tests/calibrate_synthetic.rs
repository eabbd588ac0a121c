//! Accuracy of `calibrate` on synthetic scenes with known truth.

use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, calibrate};

#[test]
fn smoke() {
    let scene = Scene::generate(&SceneOptions::default()).unwrap();
    let t = std::time::Instant::now();
    let cal = calibrate(&scene.observations, &CalibrationOptions::default()).unwrap();
    eprintln!("{:?}", t.elapsed());
    eprintln!("truth {:?}", scene.intrinsics);
    eprintln!("est   {:?}", cal.intrinsics);
    eprintln!("std   {:?}", cal.stddev);
    eprintln!("rms {} sigma {} lm {:?} runs {} warn {:?}", cal.rms_px, cal.sigma_px, cal.solver.lm, cal.solver.runs, cal.warnings);
    eprintln!("zhang {:?}", cal.solver.zhang);
}

#[test]
fn progress_trace() {
    let scene = Scene::generate(&SceneOptions::default()).unwrap();
    let _ = obscura::calibrate::calibrate_with_progress(&scene.observations, &CalibrationOptions::default(), |p| {
        if let obscura::calibrate::Progress::Iteration(it) = p {
            eprintln!("{:3} {:.17e} {:.3e} {} {:.2e}", it.iteration, it.cost, it.lambda, it.accepted, it.relative_step);
        } else {
            eprintln!("{p:?}");
        }
    })
    .unwrap();
}
