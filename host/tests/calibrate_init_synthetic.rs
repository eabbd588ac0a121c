//! Issue 13, part 1 on a synthetic twin of the real fisheye geometry (`ros-fisheye-800`:
//! 800×503, f ≈ 290, KB4 k ≈ −0.03, −0.02, an 8×6 board close to the lens, steep and at the
//! edge of the view), with known truth: Zhang's closed form is not a usable start on many of
//! its subsets (B not positive definite, or a principal point far off), and the generic start
//! converges to the truth on every leave-one-out subset and on seeded random subsets.

use std::time::Instant;

use obscura::calibrate::init::{BaseProjection, generic_start};
use obscura::calibrate::labelling::camera_side;
use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::zhang::{ZhangOptions, intrinsics, view_homography};
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura::random::SplitMix64;
use obscura_core::camera::distortion::LensModel;

/// The truth: OpenCV's fisheye-800 camera (datasets README).
fn truth() -> Vec<f64> {
    vec![
        289.6, 288.6, 399.7, 273.9, 0.0, -0.0306, -0.0215, 0.0043, 0.0004,
    ]
}

fn twin() -> Scene {
    let s = Scene::generate(&SceneOptions {
        model: LensModel::KannalaBrandt4,
        intrinsics: Some(truth()),
        image_size: [800, 503],
        board: [8, 6],
        square: 0.02,
        views: 16,
        noise_px: 0.2,
        seed: 800,
        distance: [0.12, 0.3],
        tilt_deg: [20.0, 45.0],
        spin_deg: 30.0,
        margin_px: 4.0,
        // The image corners of this lens are beyond 90° off axis (no pixel to aim at); board
        // centres up to ≈ 60° off axis, corners beyond 75°.
        aim_fraction: 0.65,
        poses: None,
    })
    .unwrap();
    front_views_only(s)
}

/// The scene without the views the generator placed past edge-on (the camera behind the board
/// plane): the generator does not model opacity, but a real board cannot be seen from behind,
/// and the labelling check rightly drops such a view as mirrored.
fn front_views_only(mut s: Scene) -> Scene {
    let n_front = s.poses.iter().filter(|p| camera_side(p) > 0.0).count();
    let front = if 2 * n_front >= s.poses.len() {
        1.0
    } else {
        -1.0
    };
    let keep: Vec<bool> = s.poses.iter().map(|p| camera_side(p) == front).collect();
    let mut k = 0;
    s.observations.views.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    let mut k = 0;
    s.poses.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    assert!(s.poses.len() >= 12, "{} front views", s.poses.len());
    s
}

fn subset(obs: &Observations, keep: &[usize]) -> Observations {
    let mut s = obs.clone();
    s.views = keep.iter().map(|&k| obs.views[k].clone()).collect();
    s
}

/// Largest |estimate − truth|/σ over the free intrinsics.
fn worst_z(cal: &obscura::calibrate::Calibration, truth: &[f64]) -> f64 {
    cal.intrinsics
        .iter()
        .zip(truth)
        .zip(&cal.stddev)
        .filter(|(_, s)| **s > 0.0)
        .map(|((a, b), s)| ((a - b) / s).abs())
        .fold(0.0, f64::max)
}

/// Whether Zhang's closed form gives a usable pinhole start: Ok, principal point within 50 px
/// of the truth and fx within 20 %.
fn zhang_usable(obs: &Observations) -> bool {
    let hs: Vec<_> = obs
        .views
        .iter()
        .map(|v| view_homography(v).unwrap())
        .collect();
    match intrinsics(&hs, obs.image_size, &ZhangOptions::default()) {
        Ok(z) => {
            let t = truth();
            (z.pinhole[2] - t[2]).hypot(z.pinhole[3] - t[3]) < 50.0
                && (z.pinhole[0] / t[0] - 1.0).abs() < 0.2
        }
        Err(_) => false,
    }
}

#[test]
fn every_subset_of_the_fisheye_twin_converges_to_the_truth() {
    let s = twin();
    let obs = &s.observations;
    let t = truth();
    let n = obs.views.len();
    let mut subsets: Vec<Vec<usize>> = (0..n)
        .map(|out| (0..n).filter(|&k| k != out).collect())
        .collect();
    let mut rng = SplitMix64::new(88);
    for size in [6, 8] {
        for _ in 0..15 {
            let mut idx: Vec<usize> = (0..n).collect();
            for i in 0..size {
                let j = i + (rng.next_u64() % (n - i) as u64) as usize;
                idx.swap(i, j);
            }
            let mut keep = idx[..size].to_vec();
            keep.sort_unstable();
            subsets.push(keep);
        }
    }
    let start = Instant::now();
    let (mut zhang_bad, mut within3, mut checks, mut worst) = (0, 0, 0, 0.0_f64);
    let mut failures = Vec::new();
    for keep in &subsets {
        let sub = subset(obs, keep);
        if !zhang_usable(&sub) {
            zhang_bad += 1;
        }
        let cal = calibrate(
            &sub,
            &CalibrationOptions {
                model: LensModel::KannalaBrandt4,
                ..CalibrationOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("{keep:?}: {e}"));
        assert!(cal.solver.lm.status.converged(), "{keep:?}");
        assert!(cal.skipped.is_empty(), "{keep:?}: {:?}", cal.skipped);
        let z = worst_z(&cal, &t);
        worst = worst.max(z);
        for ((a, b), sd) in cal.intrinsics.iter().zip(&t).zip(&cal.stddev) {
            if *sd > 0.0 {
                checks += 1;
                within3 += usize::from(((a - b) / sd).abs() <= 3.0);
            }
        }
        // The core parameters within 3σ of the truth, every coefficient within 4σ
        // (P(|z| > 4) = 6e-5 per coefficient).
        let core_ok = (0..4).all(|i| ((cal.intrinsics[i] - t[i]) / cal.stddev[i]).abs() <= 3.0);
        if !(core_ok && z <= 4.0) {
            failures.push(format!(
                "{keep:?}: fx {:.2} cx {:.2} cy {:.2} (worst {z:.2} σ), RMS {:.3}",
                cal.fx(),
                cal.cx(),
                cal.cy(),
                cal.rms_px
            ));
        }
    }
    eprintln!(
        "{} views; {} subsets ({} leave-one-out, 15 of 6 views, 15 of 8): Zhang unusable on {zhang_bad}; \
         all converged, {within3} of {checks} parameters within 3σ, worst {worst:.2} σ; \
         {:.1} ms per fit",
        n,
        subsets.len(),
        n,
        start.elapsed().as_secs_f64() * 1e3 / subsets.len() as f64
    );
    assert!(
        failures.is_empty(),
        "{} subsets off the truth:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // The scene is one where the pinhole closed form is not a start.
    assert!(
        zhang_bad > 0,
        "Zhang usable on every subset: the scene is too easy"
    );
}

#[test]
fn the_generic_start_costs_a_few_milliseconds_on_20_views() {
    let s = Scene::generate(&SceneOptions {
        model: LensModel::KannalaBrandt4,
        intrinsics: Some(truth()),
        image_size: [800, 503],
        board: [8, 6],
        square: 0.02,
        views: 20,
        seed: 801,
        distance: [0.12, 0.3],
        tilt_deg: [20.0, 45.0],
        margin_px: 4.0,
        aim_fraction: 0.8,
        ..SceneOptions::default()
    })
    .unwrap();
    let s = front_views_only(s);
    let obs = &s.observations;
    let centre = [399.5, 251.0];
    let reps = 20;
    let t = Instant::now();
    let mut f = 0.0;
    for _ in 0..reps {
        let g = generic_start(
            &obs.views,
            obs.image_size,
            BaseProjection::Equidistant,
            None,
            centre,
        )
        .unwrap();
        f = g.pinhole[0];
    }
    let ms = t.elapsed().as_secs_f64() * 1e3 / f64::from(reps);
    eprintln!("generic start on 20 views: {ms:.2} ms (focal {f:.1}, truth 289.6)");
    // The search lands near the truth: the equidistant base is KB4 at k = 0, and this lens's
    // k1 = −0.03, k2 = −0.02 compress θ_d by ≈ 10–15 % at 60–80° off axis, where the views
    // are, so the best equidistant focal is that much shorter (the pre-solve frees k1 next).
    assert!((f / 289.6 - 1.0).abs() < 0.2, "focal {f}");
    // Release builds: a few ms (the bound leaves room for a loaded machine).
    if !cfg!(debug_assertions) {
        assert!(ms < 20.0, "{ms} ms");
    }
}
