//! Detector accuracy on synthetic renders with exact truth (hard-cases CORNER-1, CORNER-3),
//! and the hard scenes of the renderer to come: fisheye, strong perspective, glare, low light,
//! telephoto, 16-bit.
//!
//! Each scene is rendered by `support::synth` (16×16 area sampling), detected, and the corners
//! compared with the truth *by index*, so a test also fails if the order is wrong.

mod support;

use obscura::detect::{BoardSize, Detector, RefineStatus};
use support::synth::{self, Highlight, Lens, Scene, camera_homography};

/// Errors by index; panics with the detector's reason if the board is not found.
fn errors(scene: &Scene) -> Vec<[f64; 2]> {
    let r = scene.render();
    let b = BoardSize::new(scene.cols, scene.rows).unwrap();
    let found = Detector::default().detect(&r.image, b).unwrap_or_else(|e| {
        if let Some(dir) = std::env::var_os("OBSCURA_SAVE_FAILURES") {
            let path = std::path::Path::new(&dir).join(format!("fail-{}.png", scene.seed));
            let _ =
                obscura::imageio::save_png(&path, &r.image, obscura::imageio::PngDepth::Sixteen);
        }
        panic!("board not found: {e}")
    });
    for c in &found.corners {
        assert!(
            c.position.iter().all(|v| v.is_finite())
                && c.sigma.is_finite()
                && c.residual.is_finite()
        );
    }
    found
        .corners
        .iter()
        .zip(&r.truth)
        .map(|(c, t)| [c.position[0] - t[0], c.position[1] - t[1]])
        .collect()
}

/// Errors over the variants of the default scene with `f` applied.
fn condition(variants: u64, f: impl Fn(&mut Scene)) -> Vec<[f64; 2]> {
    let mut all = Vec::new();
    for v in 0..variants {
        let mut s = synth::default_scene(v);
        f(&mut s);
        all.extend(errors(&s));
    }
    all
}

fn report(name: &str, errs: &[[f64; 2]]) -> (f64, f64, f64, f64) {
    let (rms, mean, max, bias) = synth::error_stats(errs);
    let b = bias[0].hypot(bias[1]);
    println!(
        "{name:<28} n={:<4} rms={rms:.4} mean={mean:.4} max={max:.4} |bias|={b:.4}",
        errs.len()
    );
    (rms, mean, max, b)
}

/// Issue requirement: RMS ≤ 0.03 px on the clean default scene (1280×960, moderate barrel
/// distortion, sharp, noiseless, 8-bit); CORNER-1 bounds as well.
#[test]
fn clean_default_scene_rms_below_0_03() {
    let errs = condition(2, |_| {});
    let (rms, mean, max, bias) = report("clean", &errs);
    assert!(rms <= 0.03, "rms {rms}");
    assert!(
        mean <= 0.05 && max <= 0.1 && bias <= 0.02,
        "{mean} {max} {bias}"
    );
}

/// CORNER-1: blur σ ∈ {0.7, 1.5, 3}: mean ≤ 0.05, max ≤ 0.1, mean bias ≤ 0.02 px.
#[test]
fn blur_corner_1_bounds() {
    for sigma in [0.7, 1.5, 3.0] {
        let errs = condition(2, |s| s.blur_sigma = sigma);
        let (_, mean, max, bias) = report(&format!("blur {sigma}"), &errs);
        assert!(
            mean <= 0.05 && max <= 0.1 && bias <= 0.02,
            "blur {sigma}: {mean} {max} {bias}"
        );
    }
}

/// CORNER-1: noise 1–3 DN (8-bit), sharp and blurred: same bounds.
#[test]
fn noise_corner_1_bounds() {
    for (noise, blur) in [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (3.0, 1.5)] {
        let errs = condition(2, |s| {
            s.noise = noise;
            s.blur_sigma = blur;
        });
        let (_, mean, max, bias) = report(&format!("noise {noise} blur {blur}"), &errs);
        assert!(
            mean <= 0.05 && max <= 0.1 && bias <= 0.02,
            "noise {noise}: {mean} {max} {bias}"
        );
    }
}

/// Wide equidistant fisheye: strongly curved rows and shrinking squares towards the edge.
#[test]
fn fisheye_curved_rows() {
    let (w, h) = (1280, 960);
    let f = 300.0;
    let hm = camera_homography(9, 6, f, [639.5, 479.5], 3.6, 0.2, -0.25, 0.15, [0.3, 0.2]);
    let mut s = Scene::new(w, h, 9, 6, hm);
    s.lens = Lens::Equidistant { f };
    let t = s.truth();
    // The rows really are curved: the middle corner of row 0 is far off the chord.
    let (a, m, b) = (t[0], t[4], t[8]);
    let chord = [b[0] - a[0], b[1] - a[1]];
    let off =
        ((m[0] - a[0]) * chord[1] - (m[1] - a[1]) * chord[0]).abs() / chord[0].hypot(chord[1]);
    println!("fisheye: sagitta of row 0 = {off:.1} px");
    assert!(off > 15.0, "row 0 sagitta {off}");
    let errs = errors(&s);
    let (rms, _, max, _) = report("fisheye", &errs);
    assert!(rms <= 0.05 && max <= 0.15, "{rms} {max}");
}

/// CORNER-3: a board tilted 75°: corners ≈ 10 px apart along one axis. Found, order kept
/// (checked by index), no corner moved to a neighbour.
#[test]
fn strong_perspective_corner_3() {
    let hm = camera_homography(
        9,
        6,
        900.0,
        [319.5, 239.5],
        24.0,
        1.31,
        0.1,
        0.05,
        [0.0, 0.0],
    );
    let s = Scene::new(640, 480, 9, 6, hm);
    let t = s.truth();
    let min_spacing = (0..6)
        .flat_map(|i| (0..8).map(move |j| (i, j)))
        .map(|(i, j)| {
            let (p, q, r) = (
                t[i * 9 + j],
                t[i * 9 + j + 1],
                t[if i < 5 {
                    (i + 1) * 9 + j
                } else {
                    (i - 1) * 9 + j
                }],
            );
            (q[0] - p[0])
                .hypot(q[1] - p[1])
                .min((r[0] - p[0]).hypot(r[1] - p[1]))
        })
        .fold(f64::INFINITY, f64::min);
    println!("perspective: min spacing {min_spacing:.1} px");
    assert!(min_spacing < 12.0);
    let errs = errors(&s);
    let (rms, _, max, _) = report("tilt 75°", &errs);
    assert!(max < 0.5 * min_spacing);
    assert!(rms <= 0.1 && max <= 0.25, "{rms} {max}");
}

/// Glare: a bright additive highlight over part of the board saturates the light squares.
#[test]
fn glare_highlight() {
    let errs = condition(1, |s| {
        let t = s.truth();
        s.highlight = Some(Highlight {
            centre: t[22],
            radius: 110.0,
            amplitude: 130.0,
        });
    });
    let (rms, _, max, _) = report("glare", &errs);
    assert!(rms <= 0.05 && max <= 0.15, "{rms} {max}");
}

/// Strong glare: the light squares clip over a wide area and the contrast under the
/// highlight drops to ≈ 25 DN. Still found; errors grow (≈ 0.3 px at worst, partly flagged
/// `Saturated`) but never reach 0.5 px.
#[test]
fn strong_glare_no_error_beyond_half_a_pixel() {
    let errs = condition(1, |s| {
        let t = s.truth();
        s.highlight = Some(Highlight {
            centre: t[22],
            radius: 200.0,
            amplitude: 200.0,
        });
    });
    let (rms, _, max, _) = report("strong glare", &errs);
    assert!(rms <= 0.15 && max < 0.5, "{rms} {max}");
}

/// Low light: contrast ≈ 28 DN with 2 DN of noise.
#[test]
fn low_light() {
    let errs = condition(1, |s| {
        s.gain = 0.15;
        s.offset = 5.0;
        s.noise = 2.0;
    });
    let (rms, _, max, _) = report("low light", &errs);
    assert!(rms <= 0.1 && max <= 0.3, "{rms} {max}");
}

/// Telephoto close-up: ≈ 110 px squares, defocused (σ = 3).
#[test]
fn telephoto_large_squares_defocused() {
    let hm = camera_homography(
        9,
        6,
        4000.0,
        [639.5, 479.5],
        36.0,
        0.15,
        0.1,
        -0.2,
        [0.0, 0.0],
    );
    let mut s = Scene::new(1280, 960, 9, 6, hm);
    s.blur_sigma = 3.0;
    s.noise = 1.0;
    let errs = errors(&s);
    let (rms, _, max, _) = report("telephoto blur 3", &errs);
    assert!(rms <= 0.05 && max <= 0.1, "{rms} {max}");
}

/// A 16-bit render is found as accurately as an 8-bit one.
#[test]
fn sixteen_bit_render() {
    let errs = condition(1, |s| {
        s.bits = 16;
        s.noise = 1.0;
    });
    let (rms, _, _, _) = report("16-bit", &errs);
    assert!(rms <= 0.03, "{rms}");
}

/// CORNER-1 also asks for arbitrary sub-pixel offsets: 6 small renders whose board is
/// shifted by sub-pixel amounts, 54 corners each, sharp and blurred, compared by index.
#[test]
fn subpixel_phases() {
    let mut all = Vec::new();
    for k in 0..6u32 {
        let dx = f64::from(k) * 0.173;
        let dy = f64::from(k) * 0.291;
        let hm = camera_homography(
            9,
            6,
            800.0,
            [319.5 + dx, 239.5 + dy],
            24.0,
            0.2,
            0.3,
            0.4 + 0.05 * f64::from(k),
            [0.0, 0.0],
        );
        let mut s = Scene::new(640, 480, 9, 6, hm);
        // The whole board, margin included, is inside the image.
        for (u, v) in [(-1.6, -1.6), (9.6, -1.6), (-1.6, 6.6), (9.6, 6.6)] {
            let p = s.project(u, v);
            assert!(
                p[0] > 0.0 && p[1] > 0.0 && p[0] < 639.0 && p[1] < 479.0,
                "{p:?}"
            );
        }
        s.blur_sigma = if k % 2 == 0 { 0.0 } else { 1.0 };
        s.noise = 1.0;
        s.seed = u64::from(k);
        all.extend(errors(&s));
    }
    let (_, mean, max, bias) = report("sub-pixel phases 640x480", &all);
    assert!(
        mean <= 0.05 && max <= 0.1 && bias <= 0.02,
        "{mean} {max} {bias}"
    );
}

/// Statuses on the clean scene are all `Converged`.
#[test]
fn clean_scene_corners_all_converged() {
    let s = synth::default_scene(0);
    let r = s.render();
    let found = Detector::default()
        .detect(&r.image, BoardSize::new(9, 6).unwrap())
        .unwrap();
    assert!(
        found
            .corners
            .iter()
            .all(|c| c.status == RefineStatus::Converged)
    );
    assert!(found.max_residual() < 0.05, "{}", found.max_residual());
}

/// Axis-aligned, fronto-parallel boards (every edge along a pixel row or column: the worst
/// case for interpolation) at several sub-pixel phases.
#[test]
fn axis_aligned_boards() {
    let mut all = Vec::new();
    for k in 0..5u32 {
        let (dx, dy) = (f64::from(k) * 0.2 + 0.05, f64::from(k) * 0.13 + 0.31);
        let hm = [
            [34.0, 0.0, 150.0 + dx],
            [0.0, 34.0, 130.0 + dy],
            [0.0, 0.0, 1.0],
        ];
        let s = Scene::new(640, 480, 9, 6, hm);
        all.extend(errors(&s));
    }
    let (rms, mean, max, bias) = report("axis-aligned 34 px squares", &all);
    assert!(
        rms <= 0.03 && max <= 0.1 && bias <= 0.02,
        "{rms} {mean} {max} {bias}"
    );
}

/// The readings of a `cols × rows` truth grid that have `cols` corners per row: (order of
/// truth indices, first cell dark?, mirrored?).
fn readings(cols: usize, rows: usize, truth: &[[f64; 2]]) -> Vec<(Vec<usize>, bool, bool)> {
    let mut out = Vec::new();
    for transpose in [false, true] {
        // Truth grid is rows × cols; a reading with `cols` per row needs equal dims after the
        // transpose.
        let (gr, gc) = if transpose {
            (cols, rows)
        } else {
            (rows, cols)
        };
        if gr != rows || gc != cols {
            continue;
        }
        for fr in [false, true] {
            for fc in [false, true] {
                let map = |r: usize, c: usize| {
                    let (a, b) = if transpose { (c, r) } else { (r, c) };
                    let a = if fr { rows - 1 - a } else { a };
                    let b = if fc { cols - 1 - b } else { b };
                    a * cols + b
                };
                let order: Vec<usize> = (0..rows)
                    .flat_map(|r| (0..cols).map(move |c| (r, c)))
                    .map(|(r, c)| map(r, c))
                    .collect();
                let (k00, k11) = (map(0, 0), map(1, 1));
                let (i0, j0) = ((k00 / cols).min(k11 / cols), (k00 % cols).min(k11 % cols));
                let dark = (i0 + j0) % 2 == 0;
                let (p0, p1, p2) = (truth[map(0, 0)], truth[map(0, 1)], truth[map(1, 0)]);
                let cross = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
                out.push((order, dark, cross < 0.0));
            }
        }
    }
    out
}

/// Rules 1–4 of the documented order, checked against the truth for symmetric and asymmetric
/// boards in several orientations: the detected order is the reading that is not mirrored,
/// has a dark first cell, and (among those left) puts corner 0 nearest to pixel (0, 0).
#[test]
fn ordering_rules_on_symmetric_and_asymmetric_boards() {
    for (cols, rows) in [(9usize, 6usize), (8, 6), (7, 7), (8, 8), (6, 9)] {
        for roll in [0.3f64, 1.9, 3.4, 4.9] {
            let hm = camera_homography(
                cols,
                rows,
                700.0,
                [319.5, 239.5],
                20.0,
                0.15,
                -0.2,
                roll,
                [0.0, 0.0],
            );
            let s = Scene::new(640, 480, cols, rows, hm);
            let r = s.render();
            let found = Detector::default()
                .detect(&r.image, BoardSize::new(cols, rows).unwrap())
                .unwrap_or_else(|e| panic!("{cols}x{rows} roll {roll}: {e}"));
            let got: Vec<[f64; 2]> = found.corners.iter().map(|c| c.position).collect();
            let all = readings(cols, rows, &r.truth);
            let matching: Vec<&(Vec<usize>, bool, bool)> = all
                .iter()
                .filter(|(order, _, _)| {
                    order
                        .iter()
                        .zip(&got)
                        .all(|(&k, p)| (r.truth[k][0] - p[0]).hypot(r.truth[k][1] - p[1]) < 0.2)
                })
                .collect();
            assert_eq!(
                matching.len(),
                1,
                "{cols}x{rows} roll {roll}: not a reading of the grid"
            );
            let (order, dark, mirrored) = matching[0];
            assert!(!mirrored, "{cols}x{rows} roll {roll}: mirrored");
            assert!(*dark, "{cols}x{rows} roll {roll}: first cell not dark");
            let d0 = |o: &Vec<usize>| r.truth[o[0]][0].hypot(r.truth[o[0]][1]);
            for (o, dk, m) in &all {
                if *dk && !*m {
                    assert!(
                        d0(order) <= d0(o) + 1e-9,
                        "{cols}x{rows} roll {roll}: not the nearest corner 0"
                    );
                }
            }
            if (cols + rows) % 2 == 1 {
                // Colour alone decides: the reading is the truth's own order.
                assert_eq!(
                    order,
                    &(0..cols * rows).collect::<Vec<_>>(),
                    "{cols}x{rows} roll {roll}"
                );
            }
        }
    }
}
