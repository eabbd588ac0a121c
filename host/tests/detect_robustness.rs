//! Images without a board, partial boards, wrong sizes, unreadable files, degenerate images,
//! and the refinement hard cases CORNER-2 (saturated acute corners) and CORNER-4 (flat
//! patches, image border).

mod support;

use obscura::cli::detect::detect_file;
use obscura::detect::{BoardSize, Detector, NotFound, RefineSettings, RefineStatus, refine_corner};
use obscura::imageio::{ImageF32, PngDepth, load_grey, save_png};
use obscura::random::SplitMix64;
use support::synth::Scene;

fn b96() -> BoardSize {
    BoardSize::new(9, 6).unwrap()
}

fn photo(n: usize) -> ImageF32 {
    load_grey(&support::photos()[n]).unwrap().image
}

#[test]
fn degenerate_images_do_not_panic() {
    let mut det = Detector::default();
    for (w, h) in [(0, 0), (1, 1), (1, 100), (7, 7), (8, 8), (9, 300), (300, 9)] {
        assert_eq!(
            det.detect(&ImageF32::filled(w, h, 0.5), b96()),
            Err(NotFound::NoBoard),
            "{w}x{h}"
        );
    }
}

#[test]
fn huge_blank_image_is_no_board() {
    let img = ImageF32::filled(6000, 4000, 0.3);
    assert_eq!(
        Detector::default().detect(&img, b96()),
        Err(NotFound::NoBoard)
    );
}

#[test]
fn noise_image_has_no_board() {
    let mut rng = SplitMix64::new(7);
    let img = ImageF32::from_fn(640, 480, |_, _| rng.next_f64_open() as f32);
    let r = Detector::default().detect(&img, b96());
    assert!(r.is_err(), "{r:?}");
}

#[test]
fn non_finite_samples_give_finite_output() {
    let mut img = photo(0);
    for (k, v) in img.data_mut().iter_mut().enumerate() {
        if k % 997 == 0 {
            *v = f32::NAN;
        } else if k % 1999 == 0 {
            *v = f32::INFINITY;
        }
    }
    if let Ok(b) = Detector::default().detect(&img, b96()) {
        for c in &b.corners {
            assert!(
                c.position.iter().all(|v| v.is_finite())
                    && c.sigma.is_finite()
                    && c.residual.is_finite()
            );
        }
    }
    let all_nan = ImageF32::filled(64, 64, f32::NAN);
    assert_eq!(
        Detector::default().detect(&all_nan, b96()),
        Err(NotFound::NoBoard)
    );
}

/// A photo cut by the image border: the visible part of the board is found, every corner of
/// the full detection left of the cut is recalled at the same position, and the labels are one
/// rigid motion of the board grid (a quarter turn k and a shift) away from the full board's.
#[test]
fn partial_board_cut_by_the_border_is_found_with_consistent_indices() {
    let img = photo(0); // right01: board spans x ≈ 75–450
    let full = Detector::default().detect(&img, b96()).unwrap();
    let cut = 260usize;
    let crop = ImageF32::from_fn(cut, 480, |x, y| img.get(x, y).unwrap());
    let part = Detector::default().detect(&crop, b96()).unwrap();
    assert!(!part.is_full());
    // Corners of the full board well inside the crop (a refinement window from the cut).
    let visible: Vec<_> = full
        .iter()
        .filter(|(_, c)| c.position[0] < cut as f64 - 12.0)
        .collect();
    assert!(
        visible.len() >= 12 && visible.len() < 54,
        "{}",
        visible.len()
    );
    // Each partial corner is a full-board corner; collect the index pairs.
    let mut pairs = Vec::new();
    for (k, c) in part.iter() {
        let (fk, fc) = full
            .iter()
            .min_by(|a, b| {
                let d = |q: &obscura::detect::Corner| {
                    (q.position[0] - c.position[0]).hypot(q.position[1] - c.position[1])
                };
                d(a.1).total_cmp(&d(b.1))
            })
            .unwrap();
        let d = (fc.position[0] - c.position[0]).hypot(fc.position[1] - c.position[1]);
        assert!(
            d < 0.05,
            "partial corner {k:?} is {d:.3} px from the full board's {fk:?}"
        );
        pairs.push((k, fk));
    }
    for (fk, _) in &visible {
        assert!(
            pairs.iter().any(|(_, f)| f == fk),
            "visible corner {fk:?} not recalled"
        );
    }
    // One rigid grid motion: f = R_k · p + t for every pair.
    let rigid = (0..4).any(|q| {
        let rot = |r: i64, c: i64| match q {
            0 => (r, c),
            1 => (c, -r),
            2 => (-r, -c),
            _ => (-c, r),
        };
        let (p0, f0) = pairs[0];
        let r0 = rot(p0.row as i64, p0.col as i64);
        let t = (f0.row as i64 - r0.0, f0.col as i64 - r0.1);
        pairs.iter().all(|(p, f)| {
            let r = rot(p.row as i64, p.col as i64);
            (r.0 + t.0, r.1 + t.1) == (f.row as i64, f.col as i64)
        })
    });
    assert!(
        rigid,
        "labels are not a rigid motion of the full board's: {pairs:?}"
    );
}

/// A board cut inside the image (its right half painted grey) is not explained by the image
/// border: it is a smaller board or an occluded one, and is reported as partial, not found.
#[test]
fn partial_board_not_at_the_border_is_reported_with_the_count() {
    let img = photo(0);
    let crop = ImageF32::from_fn(
        640,
        480,
        |x, y| {
            if x < 260 { img.get(x, y).unwrap() } else { 0.5 }
        },
    );
    match Detector::default().detect(&crop, b96()) {
        Err(NotFound::PartialBoard { found, expected }) => {
            assert_eq!(expected, 54);
            assert!((12..54).contains(&found), "{found}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn wrong_board_size_is_reported() {
    let img = photo(2);
    let r = Detector::default().detect(&img, BoardSize::new(7, 5).unwrap());
    assert!(matches!(r, Err(NotFound::WrongBoardSize { .. })), "{r:?}");
    // A larger board than the one in view: only part of it can be found.
    let r = Detector::default().detect(&img, BoardSize::new(10, 7).unwrap());
    assert!(
        matches!(
            r,
            Err(NotFound::PartialBoard {
                found: 54,
                expected: 70
            })
        ),
        "{r:?}"
    );
}

#[test]
fn unreadable_files_are_reported_with_the_decoder_message() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    let text = dir.path().join("notes.jpg");
    std::fs::write(&text, b"this is not an image\n").unwrap();
    let jpg = std::fs::read(&support::photos()[0]).unwrap();
    let truncated = dir.path().join("truncated.jpg");
    std::fs::write(&truncated, &jpg[..jpg.len() / 3]).unwrap();
    let missing = dir.path().join("missing.png");
    let mut det = Detector::default();
    for (path, needle) in [
        (&empty, "empty"),
        (&text, "format"),
        (&missing, "No such file"),
    ] {
        let e = detect_file(&mut det, path, b96());
        match &e.outcome {
            Err(NotFound::Unreadable(m)) => assert!(m.contains(needle), "{}: {m}", path.display()),
            other => panic!("{}: {other:?}", path.display()),
        }
        assert_eq!(e.image_size, None);
    }
    // A truncated JPEG either fails to decode or decodes a partial image: never a panic, and
    // never a complete board.
    let e = detect_file(&mut det, &truncated, b96());
    assert!(e.outcome.is_err());
}

/// 16-bit and colour PNGs of a photo give the same corners as the 8-bit grey JPEG.
#[test]
fn sixteen_bit_and_colour_png() {
    let dir = tempfile::tempdir().unwrap();
    let img = photo(3);
    let mut det = Detector::default();
    let reference = det.detect(&img, b96()).unwrap();
    let p16 = dir.path().join("p16.png");
    save_png(&p16, &img, PngDepth::Sixteen).unwrap();
    let loaded = load_grey(&p16).unwrap();
    assert_eq!((loaded.bit_depth, loaded.channels), (16, 1));
    let rgb = dir.path().join("rgb.png");
    let buf: Vec<u8> = img
        .data()
        .iter()
        .flat_map(|&v| [(v * 255.0).round() as u8; 3])
        .collect();
    image::save_buffer(&rgb, &buf, 640, 480, image::ExtendedColorType::Rgb8).unwrap();
    for path in [&p16, &rgb] {
        let e = detect_file(&mut det, path, b96());
        let found = e
            .outcome
            .unwrap_or_else(|r| panic!("{}: {r}", path.display()));
        for (a, b) in found.corners.iter().zip(&reference.corners) {
            let d = (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1]);
            assert!(d < 1e-3, "{}: {d}", path.display());
        }
    }
}

/// CORNER-4: flat and edge-only windows are refused with the initial position, finite.
#[test]
fn corner_4_flat_edge_and_border() {
    let s = RefineSettings::default();
    let flat = ImageF32::filled(64, 64, 0.5);
    let c = refine_corner(&flat, [31.3, 30.8], 20.0, &s);
    assert_eq!(c.status, RefineStatus::LowContrast);
    assert_eq!(c.position, [31.3, 30.8]);
    let edge = ImageF32::from_fn(64, 64, |x, _| if x < 32 { 0.2 } else { 0.8 });
    let c = refine_corner(&edge, [31.5, 30.0], 20.0, &s);
    assert!(!c.status.is_refined(), "{c:?}");
    let faint = ImageF32::from_fn(
        64,
        64,
        |x, y| if (x < 32) == (y < 32) { 0.5 } else { 0.501 },
    );
    let c = refine_corner(&faint, [31.5, 31.5], 20.0, &s);
    assert_eq!(c.status, RefineStatus::LowContrast);
    // A corner at y = 499.52 in a 500-px image (opencv #25138): flagged, in range, no panic.
    let img = ImageF32::from_fn(
        640,
        500,
        |x, y| if (x < 320) == (y < 499) { 0.2 } else { 0.8 },
    );
    for init in [
        [319.5, 499.52],
        [-0.5, -0.5],
        [639.5, 250.0],
        [1e30, 1.0],
        [f64::NAN, 3.0],
    ] {
        let c = refine_corner(&img, init, 30.0, &s);
        assert!(!c.status.is_refined(), "{init:?}: {c:?}");
        let [x, y] = c.position;
        assert!(
            (-0.5..=639.5).contains(&x) && (-0.5..=499.5).contains(&y),
            "{init:?}: {c:?}"
        );
    }
    // Three pixels from the border the window shrinks but the corner is still refined.
    let img = ImageF32::from_fn(64, 64, |x, y| {
        if (x as f64 > 5.3) == (y as f64 > 31.6) {
            0.8
        } else {
            0.2
        }
    });
    let c = refine_corner(&img, [5.0, 32.0], 30.0, &s);
    assert!(c.status.is_refined(), "{c:?}");
}

/// Renders one sheared board whose corners have `angle` (rad) between the edges, blurred and
/// with the white clipped (light 230 on a 30..230 range clipped at 170).
fn saturated_acute(angle: f64, blur: f64) -> Scene {
    let sq = 40.0;
    let hm = [
        [sq, sq * angle.cos(), 160.0],
        [0.0, sq * angle.sin(), 120.0],
        [0.0, 0.0, 1.0],
    ];
    let mut s = Scene::new(640, 480, 5, 4, hm);
    s.dark = 30.0;
    s.light = 230.0;
    s.background = 30.0;
    s.gain = 255.0 / 170.0;
    s.blur_sigma = blur;
    s
}

/// CORNER-2: a saturated acute corner is either accurate (≤ 0.1 px) or flagged; never a
/// silent error > 0.5 px — from the detector and from direct refinement started 1 px off.
#[test]
fn corner_2_saturated_acute_corners() {
    for (deg, blur) in [(40.0f64, 1.5), (25.0, 2.5)] {
        let s = saturated_acute(deg.to_radians(), blur);
        let r = s.render();
        let spacing = 40.0 * (deg.to_radians() / 2.0).sin() * 2.0; // shorter diagonal-free side bound
        let spacing = spacing.min(40.0 * deg.to_radians().sin());
        let mut worst = 0.0f64;
        for t in &r.truth {
            let c = refine_corner(
                &r.image,
                [t[0] + 0.7, t[1] - 0.7],
                spacing,
                &RefineSettings::default(),
            );
            let e = (c.position[0] - t[0]).hypot(c.position[1] - t[1]);
            if c.status == RefineStatus::Converged {
                assert!(e <= 0.1, "{deg}°: error {e} px not flagged ({c:?})");
                worst = worst.max(e);
            }
            assert!(c.status != RefineStatus::Converged || e <= 0.5);
        }
        println!("{deg}° blur {blur} clipped: worst unflagged error {worst:.3} px");
        if let Ok(found) = Detector::default().detect(&r.image, BoardSize::new(5, 4).unwrap()) {
            for (c, t) in found.corners.iter().zip(&r.truth) {
                let e = (c.position[0] - t[0]).hypot(c.position[1] - t[1]);
                assert!(
                    c.status != RefineStatus::Converged || e <= 0.1,
                    "{deg}°: {e}"
                );
            }
        }
    }
}

/// Two 9×6 boards side by side in one image: the detector reports one of them whole, every
/// corner on that board (never a grid mixing the two), in the order of its truth (9 + 6 is odd,
/// so the labelling is unique).
#[test]
fn two_boards_in_one_image_give_one_whole_board() {
    use support::synth::camera_homography;
    let (w, h) = (960usize, 480usize);
    let left = Scene::new(
        w,
        h,
        9,
        6,
        camera_homography(
            9,
            6,
            600.0,
            [239.5, 239.5],
            22.0,
            0.3,
            -0.2,
            0.05,
            [0.0, 0.0],
        ),
    )
    .render();
    let right = Scene::new(
        w,
        h,
        9,
        6,
        camera_homography(
            9,
            6,
            600.0,
            [719.5, 239.5],
            24.0,
            -0.25,
            0.3,
            -0.1,
            [0.0, 0.0],
        ),
    )
    .render();
    let img = ImageF32::from_fn(w, h, |x, y| {
        if x < w / 2 {
            left.image.get(x, y).unwrap()
        } else {
            right.image.get(x, y).unwrap()
        }
    });
    let found = Detector::default().detect(&img, b96()).unwrap();
    assert!(found.is_full());
    let max_err = |truth: &[[f64; 2]]| {
        found
            .iter()
            .map(|(k, c)| {
                let t = truth[k.linear(b96())];
                (t[0] - c.position[0]).hypot(t[1] - c.position[1])
            })
            .fold(0.0, f64::max)
    };
    let (el, er) = (max_err(&left.truth), max_err(&right.truth));
    assert!(
        el < 0.1 || er < 0.1,
        "max error vs left board {el:.3}, vs right {er:.3}"
    );
}

/// A mirrored print (the image flipped left to right): the corners are the same planar grid,
/// labelled without mirroring on screen (board x turned to y is clockwise), so the view's
/// pose stays a rotation and the labelling is valid for one camera.
#[test]
fn mirrored_print_is_labelled_as_a_rotation() {
    let img = photo(1);
    let (w, h) = (img.width(), img.height());
    let flipped = ImageF32::from_fn(w, h, |x, y| img.get(w - 1 - x, y).unwrap());
    let b = Detector::default().detect(&flipped, b96()).unwrap();
    assert!(b.is_full());
    let at = |r: usize, c: usize| b.corners[r * 9 + c].position;
    let mut hand = 0.0;
    for r in 0..5 {
        for c in 0..8 {
            let (p, q, s) = (at(r, c), at(r, c + 1), at(r + 1, c));
            let (ex, ey) = ([q[0] - p[0], q[1] - p[1]], [s[0] - p[0], s[1] - p[1]]);
            let cross = ex[0] * ey[1] - ex[1] * ey[0];
            assert!(cross > 0.0, "cell ({r}, {c}) mirrored");
            hand += cross;
        }
    }
    assert!(hand > 0.0);
    // The same corners as the original photo's, mirrored: a geometric check of the positions.
    let orig = Detector::default().detect(&img, b96()).unwrap();
    for c in &b.corners {
        let m = [(w - 1) as f64 - c.position[0], c.position[1]];
        let d = orig
            .corners
            .iter()
            .map(|o| (o.position[0] - m[0]).hypot(o.position[1] - m[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 0.05,
            "mirrored corner {:?} is {d:.3} px from any original corner",
            c.position
        );
    }
}

/// An X-junction through `c` whose two edges have directions `angles` (rad), dark 0.2 and
/// bright 0.8, area-sampled by 16 × 16 sub-pixels per pixel (the reference: exact to
/// ≈ 1/256 of a pixel's area along the edges, symmetric about `c`).
fn supersampled_junction(w: usize, h: usize, c: [f64; 2], angles: [f64; 2]) -> ImageF32 {
    const SUB: usize = 16;
    let n = angles.map(|a| [-a.sin(), a.cos()]);
    ImageF32::from_fn(w, h, |x, y| {
        let mut bright = 0usize;
        for sy in 0..SUB {
            for sx in 0..SUB {
                let px = x as f64 - 0.5 + (sx as f64 + 0.5) / SUB as f64 - c[0];
                let py = y as f64 - 0.5 + (sy as f64 + 0.5) / SUB as f64 - c[1];
                let s0 = n[0][0] * px + n[0][1] * py > 0.0;
                let s1 = n[1][0] * px + n[1][1] * py > 0.0;
                bright += usize::from(s0 == s1);
            }
        }
        (0.2 + 0.6 * bright as f64 / (SUB * SUB) as f64) as f32
    })
}

/// Near the image border the window is clipped (module `detect::refine`, "Near the
/// border"): a corner at least `BORDER_REACH_PX` from each border is refined to within
/// `CLIPPED_ERROR_BOUND_PX` of the truth, on every side of the image and for edges at
/// several angles to the border; more than the start's 1 px pull nearer it is not refined
/// (never a wrong position).
#[test]
fn corner_near_the_border_is_refined_in_a_clipped_window() {
    use obscura::detect::BORDER_REACH_PX;
    /// Error bound (px) of a clipped window on a clean corner: measured ≤ 0.082 px here (the
    /// replicated smoothing beyond the border biases the outer samples slightly), a fifth of
    /// the 0.5 px that would confuse a corner with its neighbour's basin.
    const CLIPPED_ERROR_BOUND_PX: f64 = 0.1;
    let s = RefineSettings::default();
    let (w, h) = (48usize, 40usize);
    let mut worst: f64 = 0.0;
    for angles in [[0.0, 90.0], [20.0, 105.0], [-35.0, 40.0], [60.0, 160.0]] {
        let angles = angles.map(f64::to_radians);
        for d in [BORDER_REACH_PX + 0.05, 4.0, 4.6, 5.5, 6.5] {
            // Distance d from the left, top, right and bottom image edge (at −0.5, size − 0.5).
            for c in [
                [d - 0.5, 19.3],
                [23.7, d - 0.5],
                [w as f64 - 0.5 - d, 20.2],
                [24.4, h as f64 - 0.5 - d],
            ] {
                let img = supersampled_junction(w, h, c, angles);
                let init = [c[0] + 0.3, c[1] - 0.2];
                let out = refine_corner(&img, init, 24.0, &s);
                let err = (out.position[0] - c[0]).hypot(out.position[1] - c[1]);
                assert_eq!(
                    out.status,
                    RefineStatus::Converged,
                    "{c:?} {angles:?}: {out:?}"
                );
                assert!(
                    err <= CLIPPED_ERROR_BOUND_PX,
                    "{c:?} {angles:?}: error {err:.4} px"
                );
                worst = worst.max(err);
            }
        }
        // Nearer than the reach by more than the start's inward pull (1 px): not refined, the
        // start returned. (Between the two, a corner may be refined, accurately.)
        for c in [[BORDER_REACH_PX - 1.5 - 0.5, 19.3], [23.7, h as f64 - 1.5]] {
            let img = supersampled_junction(w, h, c, angles);
            let out = refine_corner(&img, c, 24.0, &s);
            assert!(!out.status.is_refined(), "{c:?}: {out:?}");
            assert_eq!(out.position, c);
        }
    }
    eprintln!("clipped windows: worst error {worst:.4} px");
    // An edge alone near the border (no second edge through the window): not a corner.
    let edge = ImageF32::from_fn(w, h, |x, _| if x < 24 { 0.2 } else { 0.8 });
    let out = refine_corner(&edge, [23.5, 3.6], 24.0, &s);
    assert!(!out.status.is_refined(), "{out:?}");
}
