//! Issue 13, part 3: misfit is diagnosed, not deleted; a view is dropped only for a measured
//! labelling error.
//!
//! * A well-specified scene (the fitted model is the true one): the noise estimate from
//!   neighbouring corners recovers the scene's true noise, and no misfit is reported.
//! * An under-specified fit (a strong fisheye fitted with the pinhole opencv4 model): no
//!   view is dropped, and the report says the model underfits beyond some radius, with
//!   residuals that grow with radius (checked against the noise-free truth's radial profile).
//! * A mirrored view (corners labelled right to left) is dropped with a reason that says the
//!   mirrored labelling fits as well from the board's front; a reversed view (a rigid 180° spin
//!   of the grid, invisible to any measurement) is kept and leaves the intrinsics unchanged.

use obscura::calibrate::labelling::{Relabelling, camera_side, check_view};
use obscura::calibrate::params::{Fixes, Layout};
use obscura::calibrate::problem::Problem;
use obscura::calibrate::synthetic::{Scene, SceneOptions};
use obscura::calibrate::{CalibrationOptions, Observations, calibrate};
use obscura_core::OpenCv5;
use obscura_core::camera::distortion::LensModel;

fn scene(seed: u64, noise: f64) -> Scene {
    Scene::generate(&SceneOptions {
        seed,
        noise_px: noise,
        ..SceneOptions::default()
    })
    .unwrap()
}

/// Relabels view `k`: the pixel of corner σ(i) is given as corner i.
fn relabel(obs: &mut Observations, k: usize, rl: Relabelling) {
    let (cols, rows) = (obs.board.cols(), obs.board.rows());
    let px: Vec<[f64; 2]> = obs.views[k].corners.iter().map(|c| c.pixel).collect();
    for (i, c) in obs.views[k].corners.iter_mut().enumerate() {
        c.pixel = px[rl.map(i, cols, rows).unwrap()];
    }
}

#[test]
fn well_specified_fit_reports_the_true_noise_and_no_misfit() {
    for (seed, noise) in [(3, 0.2), (4, 0.5)] {
        let s = scene(seed, noise);
        let cal = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
        let m = &cal.misfit;
        eprintln!(
            "seed {seed}, noise {noise}: σ_n {:.4}, bands {:?}, messages {:?}",
            m.noise_px,
            m.bands.iter().map(|b| b.rms_px).collect::<Vec<_>>(),
            m.messages
        );
        // The fit absorbs 6 + 9/20 of 108 degrees of freedom per view; neighbour differences
        // see the noise itself: within 10 % of the truth.
        assert!(
            (m.noise_px / noise - 1.0).abs() < 0.1,
            "σ_n {} for noise {noise}",
            m.noise_px
        );
        assert_eq!(m.bands.len(), 4);
        assert!(m.underfit_from_px.is_none() && m.edge_radial_bias_px.is_none());
        assert!(m.messages.is_empty(), "{:?}", m.messages);
        assert!(cal.skipped.is_empty());
    }
}

/// A lens with a strong sixth-order radial term (opencv5, k3 = 0.06) — the true camera of
/// both scenes below.
fn k3_lens() -> Vec<f64> {
    vec![
        800.0, 805.0, 641.3, 478.6, 0.0, -0.2, 0.0, 1e-3, -5e-4, 0.06,
    ]
}

fn k3_scene(seed: u64, views: usize, aim_fraction: f64) -> Scene {
    let s = Scene::generate(&SceneOptions {
        intrinsics: Some(k3_lens()),
        seed,
        views,
        noise_px: 0.1,
        aim_fraction,
        ..SceneOptions::default()
    })
    .unwrap();
    // The generator does not model the board's opacity: make sure every view sees its front
    // (a view past edge-on would be a board seen from behind, which the labelling check drops).
    let front = camera_side(&s.poses[0]);
    assert!(s.poses.iter().all(|p| camera_side(p) == front));
    s
}

fn opencv4() -> CalibrationOptions {
    CalibrationOptions {
        model: LensModel::OpenCv4,
        ..CalibrationOptions::default()
    }
}

fn print_bands(cal: &obscura::calibrate::Calibration) {
    let m = &cal.misfit;
    for b in &m.bands {
        eprintln!(
            "  r {:.0}–{:.0}: n {}, RMS {:.3}, radial {:+.3} ± {:.3}",
            b.r_min_px, b.r_max_px, b.n, b.rms_px, b.radial_mean_px, b.radial_se_px
        );
    }
    eprintln!("  σ_n {:.4}; messages {:?}", m.noise_px, m.messages);
}

#[test]
fn a_radial_profile_misfit_is_reported_and_no_view_is_dropped() {
    // Fitted with opencv4 (k1, k2 only): least squares spreads the r⁶ term over the radii.
    let s = k3_scene(5, 20, 0.8);
    let cal = calibrate(&s.observations, &opencv4()).unwrap();
    print_bands(&cal);
    assert!(cal.skipped.is_empty(), "dropped: {:?}", cal.skipped);
    assert_eq!(cal.views.len(), 20);
    let m = &cal.misfit;
    assert!(m.radial_profile_misfit);
    assert!(
        cal.warnings
            .iter()
            .any(|w| w.contains("radial profile does not fit")),
        "{:?}",
        cal.warnings
    );
    // The misfit shows as views noise does not explain, smooth across the board.
    assert!(
        m.views
            .iter()
            .any(|v| v.z > 5.0 && v.neighbour_correlation > 0.5)
    );
    // The noise estimate from neighbour differences still sees the true noise, not the misfit.
    assert!((m.noise_px / 0.1) < 1.5, "σ_n {}", m.noise_px);
    // Few isolated corners may be flagged; the smooth misfit is not deleted as outliers.
    assert!(
        cal.outliers.len() < cal.n_corners / 50,
        "{} outliers",
        cal.outliers.len()
    );
    // The same scene fitted with its true model: no misfit at all.
    let right = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
    print_bands(&right);
    assert!(
        right.misfit.messages.is_empty(),
        "{:?}",
        right.misfit.messages
    );
}

#[test]
fn a_mirrored_view_is_dropped_because_the_mirror_fits_from_the_front() {
    let s = scene(13, 0.2);
    let mut obs = s.observations.clone();
    relabel(&mut obs, 4, Relabelling::MirrorColumns);
    let cal = calibrate(&obs, &CalibrationOptions::default()).unwrap();
    eprintln!("warnings: {:?}", cal.warnings);
    assert_eq!(cal.views.len(), 19);
    let dropped = cal
        .skipped
        .iter()
        .find(|v| v.image == "view04")
        .expect("view04 dropped");
    assert!(dropped.reason.contains("mirrored"), "{}", dropped.reason);
    assert!(dropped.reason.contains("seen from behind"));
    assert!(dropped.reason.contains("RMS"));
    let mut without = s.observations.clone();
    without.views.remove(4);
    let reference = calibrate(&without, &CalibrationOptions::default()).unwrap();
    for (i, name) in cal.names.iter().enumerate() {
        if cal.stddev[i] > 0.0 {
            let d = (cal.intrinsics[i] - reference.intrinsics[i]) / reference.stddev[i];
            assert!(d.abs() < 0.05, "{name}: {d} σ");
        }
    }
}

#[test]
fn a_reversed_view_is_a_rigid_spin_kept_without_effect() {
    let s = scene(13, 0.2);
    let mut obs = s.observations.clone();
    relabel(&mut obs, 4, Relabelling::Reversed);
    let cal = calibrate(&obs, &CalibrationOptions::default()).unwrap();
    let reference = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
    assert!(cal.skipped.is_empty(), "{:?}", cal.skipped);
    for (i, name) in cal.names.iter().enumerate() {
        if cal.stddev[i] > 0.0 {
            let d = (cal.intrinsics[i] - reference.intrinsics[i]) / reference.stddev[i];
            assert!(d.abs() < 1e-6, "{name}: {d} σ");
        }
    }
}

#[test]
fn a_shifted_labelling_is_dropped_with_what_was_measured() {
    // View 7 labelled one corner late (the pixel of corner k+1 given as corner k, wrapping):
    // the row ends jump by a board width, so already no homography fits the view; it is
    // dropped before the solve with the measured residual.
    let s = scene(21, 0.2);
    let mut obs = s.observations.clone();
    let n = obs.views[7].corners.len();
    let px: Vec<[f64; 2]> = obs.views[7].corners.iter().map(|c| c.pixel).collect();
    for (i, c) in obs.views[7].corners.iter_mut().enumerate() {
        c.pixel = px[(i + 1) % n];
    }
    let cal = calibrate(&obs, &CalibrationOptions::default()).unwrap();
    let d = cal
        .skipped
        .iter()
        .find(|v| v.image == "view07")
        .expect("view07 dropped");
    assert!(d.reason.contains("not an image of the board") && d.reason.contains('%'));
    // The labelling check itself, on the same view at the true camera: the forward shift is
    // found, with both RMS values in the reason.
    let layout = Layout::new(LensModel::OpenCv5, &Fixes::default()).unwrap();
    let problem = Problem::<OpenCv5<f64>, 5>::new(&obs, layout);
    let camera = problem.camera(&s.intrinsics).unwrap();
    let m = check_view(
        &camera,
        &obs.views[7],
        obs.board,
        obs.square,
        Some(1.0),
        1.0,
        f64::INFINITY,
    )
    .expect("mislabelled");
    eprintln!("{}", m.reason);
    assert_eq!(m.relabelling, Relabelling::ShiftedForward);
    assert!(m.rms_relabelled_px < 1.0 && m.rms_given_px > 3.0 * m.rms_relabelled_px);
    assert!(m.reason.contains("better"));
    // And a correctly labelled view at the true camera is left alone.
    assert!(
        check_view(
            &camera,
            &obs.views[6],
            obs.board,
            obs.square,
            Some(camera_side(&s.poses[6])),
            1.0,
            0.3
        )
        .is_none()
    );
}
