//! hard-cases HOMOG-4, ZHANG-1..3 and LM-1..4 for the calibrator, plus the degenerate inputs
//! of the issue (fewer than 3 views, too many unknowns) and injected outliers.

use obscura::calibrate::covariance::covariance;
use obscura::calibrate::lm::{LAMBDA_MAX, LAMBDA_MIN, LmOptions, LmStatus, levenberg_marquardt};
use obscura::calibrate::params::{Fix, Fixes, Layout};
use obscura::calibrate::pose::Pose;
use obscura::calibrate::problem::{Problem, State};
use obscura::calibrate::synthetic::{Scene, SceneOptions, default_intrinsics};
use obscura::calibrate::zhang::{
    RANK_TOLERANCE, ZhangError, ZhangOptions, intrinsics, pose_from_homography, view_homography,
};
use obscura::calibrate::{CalibrateError, CalibrationOptions, Observations, calibrate};
use obscura::detect::BoardSize;
use obscura::random::{SplitMix64, standard_normal};
use obscura_core::camera::distortion::LensModel;
use obscura_core::linalg::{Matrix3, Vector3};
use obscura_core::{OpenCv4, OpenCv5, Rotation3};

fn board() -> BoardSize {
    BoardSize::new(9, 6).unwrap()
}

/// H = K·[r1 r2 t] of a pose.
fn homography_of(k: &Matrix3<f64>, pose: &Pose) -> Matrix3<f64> {
    let mut m = *pose.rotation.matrix();
    m.set_column(2, &pose.translation);
    k * m
}

fn k_matrix(p: &[f64]) -> Matrix3<f64> {
    Matrix3::new(p[0], p[4], p[2], 0.0, p[1], p[3], 0.0, 0.0, 1.0)
}

/// Poses of a 9×6 board (40 mm) whose centre is at `centre` (camera frame) with rotations `r`.
fn poses_at(rotations: &[Rotation3<f64>], centres: &[Vector3<f64>]) -> Vec<Pose> {
    let c = Vector3::new(4.0 * 0.04, 2.5 * 0.04, 0.0);
    rotations
        .iter()
        .zip(centres)
        .map(|(r, p)| Pose {
            rotation: *r,
            translation: p - r.rotate(&c),
        })
        .collect()
}

fn scene_with(
    poses: Vec<Pose>,
    noise: f64,
    model: LensModel,
    intrinsics: Option<Vec<f64>>,
) -> Scene {
    Scene::generate(&SceneOptions {
        model,
        intrinsics,
        poses: Some(poses),
        noise_px: noise,
        ..SceneOptions::default()
    })
    .unwrap()
}

// ---------------------------------------------------------------------------------------
// HOMOG-4

#[test]
fn homog4_pose_from_homography() {
    let k = k_matrix(&default_intrinsics(LensModel::OpenCv5));
    let mut rng = SplitMix64::new(11);
    let mut worst: [f64; 3] = [0.0; 3];
    for _ in 0..200 {
        let r = Rotation3::exp(&Vector3::new(
            rng.uniform(-1.2, 1.2),
            rng.uniform(-1.2, 1.2),
            rng.uniform(-3.1, 3.1),
        ));
        let t = Vector3::new(
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(0.3, 3.0),
        );
        let truth = Pose {
            rotation: r,
            translation: t,
        };
        let h = homography_of(&k, &truth) * rng.uniform(1e-6, 1e3);
        let a = pose_from_homography(&k, &h).unwrap();
        let b = pose_from_homography(&k, &(-h)).unwrap();
        assert_eq!(a, b, "pose(H) == pose(−H), bit for bit");
        assert!(a.translation.z > 0.0);
        let m = a.rotation.matrix();
        assert!(m.determinant() > 0.0);
        worst[0] = worst[0].max((m.transpose() * m - Matrix3::identity()).norm());
        worst[1] = worst[1].max(a.rotation.angle_to(&r));
        worst[2] = worst[2].max((a.translation - t).amax() / t.norm());
    }
    eprintln!(
        "HOMOG-4: ‖RᵀR − I‖ ≤ {:.1e}, R error ≤ {:.1e} rad, t error ≤ {:.1e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst[0] <= 1e-12 && worst[1] <= 1e-10 && worst[2] <= 1e-10);
}

// ---------------------------------------------------------------------------------------
// ZHANG-1: parallel views

fn fronto_parallel(spins: &[f64]) -> Vec<Pose> {
    let rotations: Vec<_> = spins
        .iter()
        .map(|&s| Rotation3::exp(&Vector3::new(0.0, 0.0, s)))
        .collect();
    let centres: Vec<_> = (0..spins.len())
        .map(|i| {
            Vector3::new(
                -0.15 + 0.1 * i as f64,
                0.05 * (i % 2) as f64,
                0.6 + 0.1 * i as f64,
            )
        })
        .collect();
    poses_at(&rotations, &centres)
}

fn parallel_tilted(spins: &[f64]) -> Vec<Pose> {
    let tilt = Rotation3::exp(&Vector3::new(0.5, 0.2, 0.0));
    let rotations: Vec<_> = spins
        .iter()
        .map(|&s| tilt.compose(&Rotation3::exp(&Vector3::new(0.0, 0.0, s))))
        .collect();
    let centres: Vec<_> = (0..spins.len())
        .map(|i| {
            Vector3::new(
                -0.1 + 0.08 * i as f64,
                -0.05 + 0.04 * i as f64,
                0.7 + 0.05 * i as f64,
            )
        })
        .collect();
    poses_at(&rotations, &centres)
}

#[test]
fn zhang1_parallel_views_are_an_error() {
    let spins = [0.0, 0.3, -0.4, 1.2, 2.0];
    for (name, poses) in [
        ("fronto-parallel", fronto_parallel(&spins)),
        ("parallel, tilted", parallel_tilted(&spins)),
    ] {
        // The closed form on exact homographies: the rank test.
        let pin = default_intrinsics(LensModel::OpenCv5);
        let k = k_matrix(&pin);
        let hs: Vec<_> = poses.iter().map(|p| homography_of(&k, p)).collect();
        for free_skew in [false, true] {
            let r = intrinsics(
                &hs,
                [1280, 960],
                &ZhangOptions {
                    free_skew,
                    ..ZhangOptions::default()
                },
            );
            match r {
                Err(ZhangError::DegenerateViews { ratio, rank }) => {
                    eprintln!(
                        "ZHANG-1 {name} (free skew {free_skew}): σ ratio {ratio:.1e}, rank {rank}"
                    );
                    assert!(ratio < RANK_TOLERANCE);
                }
                other => panic!("{name}: expected DegenerateViews, got {other:?}"),
            }
        }
        // The whole pipeline, noise-free and with noise: an explicit error naming the problem.
        for noise in [0.0, 0.2] {
            let s = scene_with(poses.clone(), noise, LensModel::OpenCv5, None);
            match calibrate(&s.observations, &CalibrationOptions::default()) {
                Err(e @ CalibrateError::DegenerateViews { .. }) => {
                    let m = e.to_string();
                    eprintln!("  {name}, noise {noise}: {m}");
                    assert!(m.contains("parallel"));
                }
                other => panic!("{name}, noise {noise}: expected DegenerateViews, got {other:?}"),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// ZHANG-2: nearly parallel views with noise never give NaN

#[test]
fn zhang2_near_degenerate_tilts_never_nan() {
    let pin = default_intrinsics(LensModel::OpenCv5);
    let k = k_matrix(&pin);
    let mut rng = SplitMix64::new(2);
    let (mut errors, mut results) = (0, 0);
    for trial in 0..1000 {
        let tilt_deg: f64 = if trial % 2 == 0 { 2.0 } else { 5.0 };
        let noise = if trial % 4 < 2 { 1e-3 } else { 3e-3 };
        let hs: Vec<Matrix3<f64>> = (0..3)
            .map(|i| {
                let phi = rng.uniform(0.0, std::f64::consts::TAU);
                let r = Rotation3::exp(
                    &(Vector3::new(phi.cos(), phi.sin(), 0.0) * tilt_deg.to_radians()),
                );
                let p = Pose {
                    rotation: r,
                    translation: Vector3::new(0.05 * i as f64, 0.0, 0.7),
                };
                let h = homography_of(&k, &p);
                let h = h / h.norm();
                h.map(|x| x * (1.0 + noise * standard_normal(&mut rng)))
            })
            .collect();
        match intrinsics(&hs, [1280, 960], &ZhangOptions::default()) {
            Ok(z) => {
                results += 1;
                assert!(
                    z.pinhole.iter().all(|v| v.is_finite())
                        && z.pinhole[0] > 0.0
                        && z.pinhole[1] > 0.0
                );
                assert!(z.inverse_condition.is_finite() && z.inverse_condition > 0.0);
            }
            Err(
                ZhangError::NotPositiveDefinite
                | ZhangError::IllConditioned { .. }
                | ZhangError::DegenerateViews { .. },
            ) => errors += 1,
            Err(e) => panic!("unexpected {e:?}"),
        }
    }
    eprintln!("ZHANG-2: 1000 trials: {results} finite K, {errors} explicit errors, 0 NaN");
    // The full pipeline on ~2° tilts with 0.2 px noise: an error or a warning, never NaN.
    let rotations: Vec<_> = (0..5)
        .map(|i| {
            let phi = 1.3 * i as f64;
            Rotation3::exp(&(Vector3::new(phi.cos(), phi.sin(), 0.0) * 2f64.to_radians()))
        })
        .collect();
    let centres: Vec<_> = (0..5)
        .map(|i| Vector3::new(-0.1 + 0.05 * i as f64, 0.0, 0.7))
        .collect();
    let s = scene_with(
        poses_at(&rotations, &centres),
        0.2,
        LensModel::OpenCv5,
        None,
    );
    match calibrate(&s.observations, &CalibrationOptions::default()) {
        Ok(cal) => {
            eprintln!("  2° tilts: warnings {:?}", cal.warnings);
            assert!(cal.intrinsics.iter().all(|v| v.is_finite()));
            assert!(
                cal.warnings
                    .iter()
                    .any(|w| w.contains("poorly determined") || w.contains("coupled"))
            );
        }
        Err(e) => eprintln!("  2° tilts: {e}"),
    }
}

// ---------------------------------------------------------------------------------------
// ZHANG-3: sign and scale invariance, too few views

#[test]
fn zhang3_sign_scale_and_view_counts() {
    let s = Scene::generate(&SceneOptions {
        views: 4,
        noise_px: 0.0,
        ..SceneOptions::default()
    })
    .unwrap();
    let k = k_matrix(&default_intrinsics(LensModel::OpenCv5));
    let hs: Vec<_> = s.poses.iter().map(|p| homography_of(&k, p)).collect();
    let base = intrinsics(&hs, [1280, 960], &ZhangOptions::default()).unwrap();
    let flipped: Vec<_> = hs
        .iter()
        .enumerate()
        .map(|(i, h)| if i % 2 == 0 { -h } else { *h })
        .collect();
    let scaled: Vec<_> = hs.iter().map(|h| h * 1e-6).collect();
    for (name, set) in [("sign flips", flipped), ("scaled by 1e-6", scaled)] {
        let z = intrinsics(&set, [1280, 960], &ZhangOptions::default()).unwrap();
        let worst = z
            .pinhole
            .iter()
            .zip(&base.pinhole)
            .take(4)
            .map(|(a, b)| ((a - b) / b).abs())
            .fold(0.0, f64::max);
        eprintln!("ZHANG-3 {name}: K differs by {worst:.1e} relative");
        assert!(worst <= 1e-12);
    }
    // Exact K from exact homographies.
    for (a, b) in base
        .pinhole
        .iter()
        .zip(&default_intrinsics(LensModel::OpenCv5))
        .take(4)
    {
        assert!(((a - b) / b).abs() < 1e-9);
    }
    // 2 views: solved with γ = 0; with a free skew it is an error.
    let two = &hs[..2];
    let z2 = intrinsics(two, [1280, 960], &ZhangOptions::default()).unwrap();
    assert_eq!(z2.pinhole[4], 0.0);
    assert!(((z2.pinhole[0] - 800.0) / 800.0).abs() < 1e-9);
    assert!(matches!(
        intrinsics(
            two,
            [1280, 960],
            &ZhangOptions {
                free_skew: true,
                ..ZhangOptions::default()
            }
        ),
        Err(ZhangError::TooFewViews { .. })
    ));
    // 1 view: an error unless the principal point is known.
    let one = &hs[..1];
    assert!(matches!(
        intrinsics(one, [1280, 960], &ZhangOptions::default()),
        Err(ZhangError::TooFewViews { .. })
    ));
    let pp = ZhangOptions {
        principal_point: Some([641.3, 478.6]),
        ..ZhangOptions::default()
    };
    let z1 = intrinsics(one, [1280, 960], &pp).unwrap();
    eprintln!(
        "ZHANG-3 one view, known principal point: fx {} fy {}",
        z1.pinhole[0], z1.pinhole[1]
    );
    assert!(
        ((z1.pinhole[0] - 800.0) / 800.0).abs() < 1e-8
            && ((z1.pinhole[1] - 805.0) / 805.0).abs() < 1e-8
    );
    // The homographies fitted from the views' corners give the same K.
    let fitted: Vec<_> = s
        .observations
        .views
        .iter()
        .map(|v| view_homography(v).unwrap())
        .collect();
    let zf = intrinsics(&fitted, [1280, 960], &ZhangOptions::default()).unwrap();
    assert!(zf.pinhole.iter().all(|v| v.is_finite()));
}

// ---------------------------------------------------------------------------------------
// LM-1: telephoto

fn telephoto_scene(noise: f64, tilt: [f64; 2]) -> (Scene, Vec<f64>) {
    let truth = vec![20000.0, 20000.0, 2000.0, 1500.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let s = Scene::generate(&SceneOptions {
        model: LensModel::OpenCv4,
        intrinsics: Some(truth.clone()),
        image_size: [4000, 3000],
        square: 0.03,
        views: 4,
        noise_px: noise,
        distance: [9.5, 10.5],
        tilt_deg: tilt,
        aim_fraction: 0.5,
        seed: 21,
        ..SceneOptions::default()
    })
    .unwrap();
    (s, truth)
}

fn pinhole_only() -> Fixes {
    Fixes {
        fixes: vec![Fix::K(1), Fix::K(2), Fix::ZeroTangential],
        ..Fixes::default()
    }
}

#[test]
fn lm1_telephoto() {
    let (s, truth) = telephoto_scene(0.0, [20.0, 40.0]);
    let layout = Layout::new(LensModel::OpenCv4, &pinhole_only()).unwrap();
    assert_eq!(layout.free_names(), ["fx", "fy", "cx", "cy"]);
    let problem = Problem::<OpenCv4<f64>, 4>::new(&s.observations, layout);
    let mut start = truth.clone();
    start[0] *= 0.9;
    start[1] *= 0.9;
    let poses = s
        .poses
        .iter()
        .map(|p| Pose {
            rotation: p.rotation,
            translation: Vector3::new(p.translation.x, p.translation.y, 0.9 * p.translation.z),
        })
        .collect();
    let out = levenberg_marquardt(
        &problem,
        State {
            intrinsics: start,
            poses,
        },
        &LmOptions::default(),
        |_| {},
    )
    .unwrap();
    let fx_err = ((out.state.intrinsics[0] - truth[0]) / truth[0]).abs();
    let cov = covariance(&out.normal).unwrap();
    let corr = (0..4)
        .map(|k| cov.corr_with_tz(0, k).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "LM-1: {:?} after {} iterations; fx error {fx_err:.1e} relative; final cost {:.1e} px²; |corr(fx, t_z)| {corr:.7}",
        out.report.status, out.report.iterations, out.report.final_cost
    );
    assert!(out.report.status.converged());
    assert!(fx_err <= 1e-6);
    assert!(out.report.final_cost <= 1e-20);
    assert!(corr >= 0.9999);
    // The raw normal matrix is near-singular; Jacobi scaling is what makes it solvable.
    let n = 4 + 6 * 4;
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
    a.view_mut((0, 0), (4, 4)).copy_from(&out.normal.u);
    for (k, b) in out.normal.views.iter().enumerate() {
        a.view_mut((0, 4 + 6 * k), (4, 6)).copy_from(&b.w);
        a.view_mut((4 + 6 * k, 0), (6, 4))
            .copy_from(&b.w.transpose());
        a.view_mut((4 + 6 * k, 4 + 6 * k), (6, 6)).copy_from(&b.v);
    }
    let cond = |m: &nalgebra::DMatrix<f64>| {
        let e = m.clone().symmetric_eigenvalues();
        e.max() / e.min()
    };
    let d = a.diagonal().map(|x| 1.0 / x.sqrt());
    let scaled = nalgebra::DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[i] * d[j]);
    eprintln!(
        "LM-1: cond(JᵀJ) raw {:.1e}, Jacobi-scaled {:.1e}",
        cond(&a),
        cond(&scaled)
    );

    // The full pipeline from Zhang's start on the same data; with 0.1 px noise the coupling is
    // reported.
    let options = CalibrationOptions {
        model: LensModel::OpenCv4,
        fixes: pinhole_only(),
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&s.observations, &options).unwrap();
    assert!(((cal.fx() - truth[0]) / truth[0]).abs() <= 1e-6);
    let (noisy, _) = telephoto_scene(0.1, [20.0, 40.0]);
    let cal = calibrate(&noisy.observations, &options).unwrap();
    eprintln!(
        "LM-1 with 0.1 px noise: fx {:.1} ± {:.1} px ({:.2} %), |corr(fx, t_z)| {:.6}; warnings {:?}",
        cal.fx(),
        cal.stddev[0],
        100.0 * cal.stddev[0] / cal.fx(),
        cal.max_corr_fx_tz,
        cal.warnings
    );
    assert!(((cal.fx() - truth[0]) / cal.stddev[0]).abs() < 3.0);
    assert!(cal.max_corr_fx_tz >= 0.9999);
    assert!(cal.warnings.iter().any(|w| w.contains("coupled")));
}

// ---------------------------------------------------------------------------------------
// LM-2: unobservable parameters

#[test]
fn lm2_k3_unobservable_with_small_radii() {
    let s = Scene::generate(&SceneOptions {
        square: 0.004,
        views: 10,
        aim_fraction: 0.02,
        distance: [0.6, 0.7],
        noise_px: 0.05,
        seed: 4,
        ..SceneOptions::default()
    })
    .unwrap();
    let pin = &s.intrinsics;
    let r_max = s
        .clean
        .iter()
        .flatten()
        .map(|p| ((p[0] - pin[2]) / pin[0]).hypot((p[1] - pin[3]) / pin[1]))
        .fold(0.0, f64::max);
    eprintln!("LM-2: all corners within r = {r_max:.4}");
    assert!(r_max < 0.05);
    // Default: the unobservable coefficients are fixed and reported.
    let cal = calibrate(&s.observations, &CalibrationOptions::default()).unwrap();
    eprintln!(
        "  default: free {:?}; warnings {:?}",
        cal.free, cal.warnings
    );
    assert!(!cal.free.contains(&"k3"));
    assert!(
        cal.warnings
            .iter()
            .any(|w| w.contains("k3 is not observable"))
    );
    assert!(
        cal.intrinsics
            .iter()
            .chain(&cal.stddev)
            .all(|v| v.is_finite())
    );
    // Forced to estimate it: finite parameters and a non-increasing cost (or an explicit error).
    let options = CalibrationOptions {
        fix_unobservable: false,
        ..CalibrationOptions::default()
    };
    match calibrate(&s.observations, &options) {
        Ok(cal) => {
            eprintln!(
                "  kept free: k3 = {:.3e} ± {:.3e}, cost {:.6e} → {:.6e}, warnings {:?}",
                cal.distortion()[4],
                cal.distortion_stddev()[4],
                cal.solver.lm.initial_cost,
                cal.solver.lm.final_cost,
                cal.warnings
            );
            assert!(
                cal.intrinsics
                    .iter()
                    .chain(&cal.stddev)
                    .all(|v| v.is_finite())
            );
            assert!(cal.solver.lm.final_cost <= cal.solver.lm.initial_cost);
        }
        Err(e) => eprintln!("  kept free: {e}"),
    }
}

// ---------------------------------------------------------------------------------------
// LM-3: a pose near θ = π

#[test]
fn lm3_rotation_near_pi() {
    // View 0 at θ = 0.5 about an axis almost in the board plane; relabelling its corners by
    // the board's 180° symmetry (corner k ↔ N − 1 − k) describes the same images with the pose
    // R·Rz(π), whose angle is π − 1e-3.
    let c = (5e-4_f64).sin() / 0.25_f64.sin();
    let axis = Vector3::new((1.0 - c * c).sqrt() * 0.6, (1.0 - c * c).sqrt() * 0.8, c);
    let r_a = Rotation3::exp(&(axis * 0.5));
    let centre = Vector3::new(4.0 * 0.04, 2.5 * 0.04, 0.0);
    let pose_a = Pose {
        rotation: r_a,
        translation: Vector3::new(0.05, -0.02, 0.65) - r_a.rotate(&centre),
    };
    let rz_pi = Rotation3::exp(&Vector3::new(0.0, 0.0, std::f64::consts::PI));
    let pose_b = Pose {
        rotation: r_a.compose(&rz_pi),
        translation: pose_a.translation + r_a.rotate(&(centre * 2.0)),
    };
    assert!((pose_a.rotation.angle() - 0.5).abs() < 1e-12);
    assert!((pose_b.rotation.angle() - (std::f64::consts::PI - 1e-3)).abs() < 1e-9);
    let base = Scene::generate(&SceneOptions {
        views: 9,
        seed: 8,
        noise_px: 0.2,
        ..SceneOptions::default()
    })
    .unwrap();
    let mut poses = vec![pose_a];
    poses.extend_from_slice(&base.poses[1..]);
    let s = Scene::generate(&SceneOptions {
        poses: Some(poses),
        seed: 8,
        noise_px: 0.2,
        ..SceneOptions::default()
    })
    .unwrap();
    let obs_a = s.observations.clone();
    let mut obs_b = s.observations.clone();
    let n = obs_b.board.corner_count();
    let px: Vec<[f64; 2]> = obs_a.views[0]
        .corners
        .iter()
        .rev()
        .map(|c| c.pixel)
        .collect();
    obs_b.views[0].corners = Observations::new(obs_b.board, obs_b.square, obs_b.image_size)
        .map(|mut o| {
            o.push_full_view("view00", &px).unwrap();
            o.views.remove(0).corners
        })
        .unwrap();
    assert_eq!(obs_b.views[0].corners.len(), n);
    // Identical perturbations: intrinsics scaled, distortion zeroed, every pose moved by the
    // same physical rotation and translation.
    let layout = Layout::new(LensModel::OpenCv5, &Fixes::default()).unwrap();
    let mut start = s.intrinsics.clone();
    start[0] *= 1.03;
    start[1] *= 0.98;
    start[2] += 5.0;
    start[3] -= 4.0;
    for k in &mut start[5..] {
        *k = 0.0;
    }
    let delta = Vector3::new(0.02, -0.015, 0.01);
    let shift = Vector3::new(0.003, -0.002, 0.01);
    let perturb = |p: &Pose| Pose {
        rotation: p.rotation.compose(&Rotation3::exp(&delta)),
        translation: p.translation + shift,
    };
    let poses_a: Vec<Pose> = s.poses.iter().map(perturb).collect();
    let mut poses_b = poses_a.clone();
    let pa = poses_a[0];
    poses_b[0] = Pose {
        rotation: pa.rotation.compose(&rz_pi),
        translation: pa.translation + pa.rotation.rotate(&(centre * 2.0)),
    };
    let run = |obs: &Observations, poses: Vec<Pose>| {
        let problem = Problem::<OpenCv5<f64>, 5>::new(obs, layout.clone());
        levenberg_marquardt(
            &problem,
            State {
                intrinsics: start.clone(),
                poses,
            },
            &LmOptions::default(),
            |_| {},
        )
        .unwrap()
    };
    let a = run(&obs_a, poses_a);
    let b = run(&obs_b, poses_b);
    let rel_cost = ((a.report.final_cost - b.report.final_cost) / a.report.final_cost).abs();
    let worst = a
        .state
        .intrinsics
        .iter()
        .zip(&b.state.intrinsics)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1e-3))
        .fold(0.0, f64::max);
    eprintln!(
        "LM-3: final costs {:.15e} ({:?}, {} it.) and {:.15e} ({:?}, {} it.): relative difference {rel_cost:.1e}; \
         intrinsics differ by {worst:.1e}; final angle of the relabelled view {:.9}",
        a.report.final_cost,
        a.report.status,
        a.report.iterations,
        b.report.final_cost,
        b.report.status,
        b.report.iterations,
        b.state.poses[0].rotation.angle()
    );
    assert!(rel_cost <= 1e-12);
    assert!(worst <= 1e-7);
    assert!(b.state.poses[0].rotation.angle() > 3.0);
}

// ---------------------------------------------------------------------------------------
// LM-4: termination, damping bounds, covariance

#[test]
fn lm4_termination_and_covariance() {
    let s = Scene::generate(&SceneOptions {
        views: 6,
        noise_px: 0.0,
        seed: 9,
        ..SceneOptions::default()
    })
    .unwrap();
    let layout = Layout::new(LensModel::OpenCv5, &Fixes::default()).unwrap();
    let problem = Problem::<OpenCv5<f64>, 5>::new(&s.observations, layout.clone());
    // Zero residual at the start: converged at once.
    let truth = State {
        intrinsics: s.intrinsics.clone(),
        poses: s.poses.clone(),
    };
    let out = levenberg_marquardt(&problem, truth.clone(), &LmOptions::default(), |_| {}).unwrap();
    eprintln!(
        "LM-4 zero start: {:?} after {} iterations, cost {:.1e}",
        out.report.status, out.report.iterations, out.report.final_cost
    );
    assert_eq!(out.report.status, LmStatus::ZeroResidual);
    assert_eq!(out.report.iterations, 0);
    // Iteration cap: a status, not a loop.
    let mut start = truth.clone();
    start.intrinsics[0] *= 1.2;
    start.intrinsics[5] = 0.0;
    let capped = levenberg_marquardt(
        &problem,
        start.clone(),
        &LmOptions {
            max_iterations: 2,
            ..LmOptions::default()
        },
        |_| {},
    )
    .unwrap();
    assert_eq!(capped.report.status, LmStatus::MaxIterations);
    assert_eq!(capped.report.iterations, 2);
    assert!(capped.report.final_cost <= capped.report.initial_cost);
    // λ stays within [1e-15, 1e15] whatever it meets, including a restart at the optimum of
    // noisy data (every step is rounding noise).
    let noisy = Scene::generate(&SceneOptions {
        views: 6,
        noise_px: 0.3,
        seed: 9,
        ..SceneOptions::default()
    })
    .unwrap();
    let problem = Problem::<OpenCv5<f64>, 5>::new(&noisy.observations, layout.clone());
    let first = levenberg_marquardt(&problem, start, &LmOptions::default(), |_| {}).unwrap();
    let mut lambdas = Vec::new();
    let again = levenberg_marquardt(
        &problem,
        first.state.clone(),
        &LmOptions {
            initial_lambda: 1e30,
            ..LmOptions::default()
        },
        |p| lambdas.push(p.lambda),
    )
    .unwrap();
    eprintln!(
        "LM-4 restart at the optimum: {:?} after {} iterations",
        again.report.status, again.report.iterations
    );
    assert!(again.report.status.converged());
    assert!(again.report.final_cost <= first.report.final_cost * (1.0 + 1e-12));
    assert!(
        lambdas
            .iter()
            .chain([&first.report.lambda, &again.report.lambda])
            .all(|l| (LAMBDA_MIN..=LAMBDA_MAX).contains(l))
    );
    // Covariance with m ≤ n is an error, not a negative variance.
    let mut normal = first.normal.clone();
    normal.residuals = layout.n_free() + 6 * normal.views.len();
    assert!(covariance(&normal).is_err());
}

// ---------------------------------------------------------------------------------------
// Degenerate inputs of the issue

#[test]
fn fewer_than_three_views_is_an_error() {
    let s = Scene::generate(&SceneOptions {
        views: 2,
        ..SceneOptions::default()
    })
    .unwrap();
    match calibrate(&s.observations, &CalibrationOptions::default()) {
        Err(
            e @ CalibrateError::TooFewViews {
                found: 2,
                needed: 3,
            },
        ) => eprintln!("{e}"),
        other => panic!("{other:?}"),
    }
    // Views that cannot be used do not count.
    let mut s = Scene::generate(&SceneOptions {
        views: 3,
        ..SceneOptions::default()
    })
    .unwrap();
    for c in s.observations.views[2].corners.iter_mut().skip(3) {
        c.weight = 0.0;
    }
    match calibrate(&s.observations, &CalibrationOptions::default()) {
        Err(CalibrateError::TooFewViews {
            found: 2,
            needed: 3,
        }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn too_many_unknowns_is_an_error() {
    // 3 views × 4 corners = 24 equations for 16 intrinsics (opencv12) + 18 pose parameters.
    let mut s = Scene::generate(&SceneOptions {
        views: 3,
        ..SceneOptions::default()
    })
    .unwrap();
    for v in &mut s.observations.views {
        for (i, c) in v.corners.iter_mut().enumerate() {
            if ![0, 8, 45, 53].contains(&i) {
                c.weight = 0.0;
            }
        }
    }
    let options = CalibrationOptions {
        model: LensModel::OpenCv12,
        ..CalibrationOptions::default()
    };
    match calibrate(&s.observations, &options) {
        Err(
            e @ CalibrateError::TooManyUnknowns {
                unknowns: 34,
                equations: 24,
                ..
            },
        ) => eprintln!("{e}"),
        other => panic!("{other:?}"),
    }
    let _ = board();
}

// ---------------------------------------------------------------------------------------
// Outliers

#[test]
fn injected_outliers_are_found_and_dropped() {
    let clean = Scene::generate(&SceneOptions {
        seed: 12,
        noise_px: 0.2,
        ..SceneOptions::default()
    })
    .unwrap();
    let reference = calibrate(&clean.observations, &CalibrationOptions::default()).unwrap();
    assert!(reference.outliers.is_empty());
    let mut dirty = clean.observations.clone();
    let injected = [
        (0, 5, [4.0, -3.0]),
        (3, 20, [-6.0, 2.0]),
        (7, 53, [2.5, 2.5]),
        (11, 0, [0.0, 9.0]),
        (15, 30, [-3.0, -3.0]),
    ];
    for &(v, c, d) in &injected {
        let p = &mut dirty.views[v].corners[c].pixel;
        p[0] += d[0];
        p[1] += d[1];
    }
    let cal = calibrate(&dirty, &CalibrationOptions::default()).unwrap();
    let found: Vec<(usize, usize)> = cal.outliers.iter().map(|o| (o.view, o.corner)).collect();
    eprintln!(
        "outliers found: {:?}",
        cal.outliers
            .iter()
            .map(|o| (
                o.image.as_str(),
                o.corner,
                (o.residual_px * 100.0).round() / 100.0
            ))
            .collect::<Vec<_>>()
    );
    for &(v, c, _) in &injected {
        assert!(found.contains(&(v, c)), "view {v} corner {c} not found");
    }
    assert!(found.len() <= injected.len() + 1, "false positives");
    // Without the outliers, the result is the clean one up to the dropped corners: well within σ.
    let worst = cal
        .intrinsics
        .iter()
        .zip(&reference.intrinsics)
        .zip(&reference.stddev)
        .filter(|(_, s)| **s > 0.0)
        .map(|((a, b), s)| ((a - b) / s).abs())
        .fold(0.0, f64::max);
    let plain = calibrate(
        &dirty,
        &CalibrationOptions::plain_least_squares(LensModel::OpenCv5),
    )
    .unwrap();
    let worst_plain = plain
        .intrinsics
        .iter()
        .zip(&reference.intrinsics)
        .zip(&reference.stddev)
        .filter(|(_, s)| **s > 0.0)
        .map(|((a, b), s)| ((a - b) / s).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "robust result within {worst:.3} σ of the clean one (plain least squares: {worst_plain:.3} σ); RMS {:.4} vs {:.4}",
        cal.rms_px, reference.rms_px
    );
    assert!(worst < 0.2);
    assert!(cal.warnings.iter().any(|w| w.contains("outlier")));
}

#[test]
fn a_mis_ordered_view_is_dropped() {
    // View 4's corners in a scrambled order (a mirrored order would not do: a planar board
    // mirrored is the same board seen from behind, a valid pose): no pose explains it; the view
    // is dropped with a warning, the others calibrate as without it.
    let s = Scene::generate(&SceneOptions {
        seed: 13,
        noise_px: 0.2,
        ..SceneOptions::default()
    })
    .unwrap();
    let mut obs = s.observations.clone();
    let px: Vec<[f64; 2]> = obs.views[4].corners.iter().map(|c| c.pixel).collect();
    let n = px.len();
    for (k, c) in obs.views[4].corners.iter_mut().enumerate() {
        c.pixel = px[(k * 23 + 7) % n];
    }
    let cal = calibrate(&obs, &CalibrationOptions::default()).unwrap();
    eprintln!("warnings: {:?}", cal.warnings);
    assert_eq!(cal.views.len(), 19);
    assert!(cal.skipped.iter().any(|v| v.image == "view04"));
    assert!(
        cal.warnings
            .iter()
            .any(|w| w.contains("view04 not used") && w.contains("not an image of the board"))
    );
    let mut without = s.observations.clone();
    without.views.remove(4);
    let reference = calibrate(&without, &CalibrationOptions::default()).unwrap();
    for (i, name) in cal.names.iter().enumerate() {
        if cal.stddev[i] > 0.0 {
            let d = (cal.intrinsics[i] - reference.intrinsics[i]) / reference.stddev[i];
            assert!(
                d.abs() < 0.05,
                "{name}: {d} σ from the calibration without the view"
            );
        }
    }
}
