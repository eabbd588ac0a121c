//! Accuracy of `calibrate` on synthetic scenes with known truth: 1280×960, f ≈ 800, moderate
//! barrel distortion, 20 views of a 9×6 board spread over the image, seeded Gaussian noise
//! (obscura::calibrate::synthetic).
//!
//! Expectations checked:
//! * parameter errors within the solver's own 3σ (fx, fy, cx, cy of every scene);
//! * the σ is calibrated: over 16 scenes (0.1–0.5 px noise) the normalised errors
//!   z = (estimate − truth)/σ of all nine free intrinsics have an RMS within [0.75, 1.25] and
//!   at most 2 % beyond 3;
//! * RMS ≈ noise·√2·√(1 − p/2N): the expected value of Σ‖e‖² at the least-squares optimum is
//!   σ²(2N − p) for N corners, p parameters and per-coordinate noise σ, and RMS² = Σ‖e‖²/N
//!   (OpenCV's convention); each scene within 6 % (the relative spread of Σ‖e‖² is
//!   √(2/(2N − p)) ≈ 3 %, 1.5 % on the RMS), the mean over scenes within 2 %.

use obscura::calibrate::params::{Fix, Fixes};
use obscura::calibrate::synthetic::{Scene, SceneOptions, default_intrinsics};
use obscura::calibrate::{Calibration, CalibrationOptions, calibrate};
use obscura_core::camera::distortion::LensModel;

fn scene(seed: u64, noise: f64) -> Scene {
    Scene::generate(&SceneOptions {
        seed,
        noise_px: noise,
        ..SceneOptions::default()
    })
    .unwrap()
}

/// z = (estimate − truth)/σ of each free raw parameter.
fn z_scores(cal: &Calibration, truth: &[f64]) -> Vec<(&'static str, f64)> {
    cal.names
        .iter()
        .enumerate()
        .filter(|(_, n)| cal.free.contains(n))
        .map(|(i, n)| (*n, (cal.intrinsics[i] - truth[i]) / cal.stddev[i]))
        .collect()
}

fn expected_rms(noise: f64, cal: &Calibration) -> f64 {
    let (n, p) = (cal.n_corners as f64, cal.n_parameters as f64);
    noise * 2f64.sqrt() * (1.0 - p / (2.0 * n)).sqrt()
}

#[test]
fn default_scene_within_three_sigma() {
    let s = scene(1, 0.2);
    let cal = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
    for (name, z) in z_scores(&cal, &s.intrinsics) {
        eprintln!("{name:>4}: z = {z:+.3}");
        if ["fx", "fy", "cx", "cy"].contains(&name) {
            assert!(z.abs() <= 3.0, "{name}: {z}");
        }
    }
    let e = expected_rms(0.2, &cal);
    eprintln!(
        "RMS {:.5} px, expected {e:.5} px; warnings {:?}",
        cal.rms_px, cal.warnings
    );
    assert!((cal.rms_px / e - 1.0).abs() < 0.06);
    assert!(cal.outliers.is_empty() && cal.warnings.is_empty());
    assert!(cal.solver.lm.status.converged());
    // The poses are recovered too (to their own σ, loosely).
    for (v, truth) in cal.views.iter().zip(&s.poses) {
        let t = truth.tvec();
        for k in 0..3 {
            assert!((v.tvec[k] - t[k]).abs() < 4.0 * v.stddev[3 + k] + 1e-9);
        }
    }
}

#[test]
fn sigma_is_calibrated_over_seeds() {
    let mut all = Vec::new();
    let (mut ratio_sum, mut n) = (0.0, 0.0);
    for seed in 0..16_u64 {
        let noise = 0.1 + 0.4 * (seed as f64) / 15.0;
        let s = scene(100 + seed, noise);
        let cal = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
        let z = z_scores(&cal, &s.intrinsics);
        let ratio = cal.rms_px / expected_rms(noise, &cal);
        eprintln!(
            "seed {seed:2} noise {noise:.3}: RMS/expected {ratio:.4}, z {:?}",
            z.iter()
                .map(|(_, v)| (v * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
        assert!((ratio - 1.0).abs() < 0.06, "RMS ratio {ratio}");
        ratio_sum += ratio;
        n += 1.0;
        for (name, v) in &z {
            if ["fx", "fy", "cx", "cy"].contains(name) {
                assert!(v.abs() <= 3.5, "seed {seed}: {name} z = {v}");
            }
        }
        all.extend(z.into_iter().map(|(_, v)| v));
    }
    let rms_z = (all.iter().map(|z| z * z).sum::<f64>() / all.len() as f64).sqrt();
    let beyond = all.iter().filter(|z| z.abs() > 3.0).count();
    eprintln!(
        "{} normalised errors: RMS {rms_z:.3}, {beyond} beyond 3σ; mean RMS ratio {:.4}",
        all.len(),
        ratio_sum / n
    );
    assert!(
        (0.75..=1.25).contains(&rms_z),
        "σ not calibrated: RMS(z) = {rms_z}"
    );
    assert!(beyond as f64 <= 0.02 * all.len() as f64);
    assert!((ratio_sum / n - 1.0).abs() < 0.02);
}

/// Noise-free data: every model recovers its camera (the cost reaches the rounding floor).
#[test]
fn noise_free_every_model() {
    for model in [
        LensModel::OpenCv4,
        LensModel::OpenCv5,
        LensModel::OpenCv8,
        LensModel::OpenCv12,
        LensModel::KannalaBrandt4,
    ] {
        let s = Scene::generate(&SceneOptions {
            model,
            noise_px: 0.0,
            seed: 7,
            ..SceneOptions::default()
        })
        .unwrap();
        let options = CalibrationOptions {
            model,
            ..CalibrationOptions::default()
        };
        let cal = calibrate(&s.observations, &options).unwrap();
        let worst = cal
            .intrinsics
            .iter()
            .zip(&s.intrinsics)
            .take(4)
            .map(|(a, b)| ((a - b) / b).abs())
            .fold(0.0, f64::max);
        let dist = cal
            .distortion()
            .iter()
            .zip(&s.intrinsics[5..])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{model}: RMS {:.2e} px, worst relative pinhole error {worst:.2e}, worst coefficient \
             error {dist:.2e}, {:?} after {} iterations",
            cal.rms_px, cal.solver.lm.status, cal.solver.total_iterations
        );
        assert!(cal.rms_px < 1e-8, "{model}");
        assert!(worst < 1e-8, "{model}");
        assert!(dist < 1e-6, "{model}");
    }
}

/// Each fix option holds its parameter and, when the truth satisfies it, recovers the rest.
#[test]
fn fix_options() {
    let mut truth = default_intrinsics(LensModel::OpenCv5);
    truth[1] = truth[0]; // fy = fx
    truth[2] = 639.5; // principal point at the image centre ((w − 1)/2, (h − 1)/2)
    truth[3] = 479.5;
    truth[7] = 0.0; // p1 = p2 = 0
    truth[8] = 0.0;
    truth[9] = 0.0; // k3 = 0
    let s = Scene::generate(&SceneOptions {
        intrinsics: Some(truth.clone()),
        noise_px: 0.0,
        seed: 3,
        ..SceneOptions::default()
    })
    .unwrap();
    let cases: [(&[Fix], &[usize]); 5] = [
        (&[Fix::Aspect], &[]),
        (&[Fix::PrincipalPoint], &[2, 3]),
        (&[Fix::ZeroTangential], &[7, 8]),
        (&[Fix::K(3)], &[9]),
        (
            &[
                Fix::Aspect,
                Fix::PrincipalPoint,
                Fix::ZeroTangential,
                Fix::K(2),
                Fix::K(3),
            ],
            &[2, 3, 6, 7, 8, 9],
        ),
    ];
    for (fixes, held) in cases {
        let options = CalibrationOptions {
            fixes: Fixes {
                fixes: fixes.to_vec(),
                ..Fixes::default()
            },
            ..CalibrationOptions::default()
        };
        let cal = calibrate(&s.observations, &options).unwrap();
        for &i in held {
            assert_eq!(
                cal.stddev[i], 0.0,
                "{fixes:?}: {} is not fixed",
                cal.names[i]
            );
            assert!(!cal.free.contains(&cal.names[i]));
        }
        if fixes.contains(&Fix::Aspect) {
            assert_eq!(cal.fx(), cal.fy());
        }
        let all_true = fixes.iter().all(|f| *f != Fix::K(2));
        if all_true {
            let worst = cal
                .intrinsics
                .iter()
                .zip(&truth)
                .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
                .fold(0.0, f64::max);
            eprintln!("{fixes:?}: worst error {worst:.2e}, RMS {:.2e}", cal.rms_px);
            assert!(worst < 1e-8 && cal.rms_px < 1e-8, "{fixes:?}");
        } else {
            // k2 held at 0 while the truth has k2 = 0.08: a biased but finite fit.
            assert_eq!(cal.value_of("k2"), Some(0.0));
            assert!(cal.rms_px > 1e-3 && cal.rms_px.is_finite());
        }
    }
}

/// A freed skew is estimated (noise-free data with a skew of 0.8 px).
#[test]
fn free_skew() {
    let mut truth = default_intrinsics(LensModel::OpenCv5);
    truth[4] = 0.8;
    let s = Scene::generate(&SceneOptions {
        intrinsics: Some(truth.clone()),
        noise_px: 0.0,
        seed: 5,
        ..SceneOptions::default()
    })
    .unwrap();
    let mut options = CalibrationOptions::default();
    let fixed = calibrate(&s.observations, &options).unwrap();
    assert_eq!(fixed.skew(), 0.0);
    options.fixes.free_skew = true;
    let cal = calibrate(&s.observations, &options).unwrap();
    eprintln!(
        "skew {} (truth 0.8), RMS {:.2e} (skew fixed: {:.2e})",
        cal.skew(),
        cal.rms_px,
        fixed.rms_px
    );
    assert!((cal.skew() - 0.8).abs() < 1e-7 && cal.rms_px < 1e-8 && fixed.rms_px > 1e-3);
}

/// Poor coverage is reported, naming where.
#[test]
fn coverage_warning_names_the_empty_zones() {
    let s = Scene::generate(&SceneOptions {
        views: 8,
        aim_fraction: 0.0,
        distance: [0.9, 1.1],
        noise_px: 0.1,
        ..SceneOptions::default()
    })
    .unwrap();
    let cal = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
    let w = cal
        .warnings
        .iter()
        .find(|w| w.contains("cover"))
        .expect("a coverage warning");
    eprintln!("{w}");
    assert!(w.contains("top-left") && w.contains("bottom-right"));
    assert!(cal.coverage.fraction < 0.5);
}
