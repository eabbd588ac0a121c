//! The anti-aliasing is exact enough that rendered corner positions carry no sampling bias.
//!
//! 1. The area coverage is exact: analytic cases, additivity over any split of a footprint, and
//!    the checker's periodicity hold to rounding.
//! 2. Its one approximation — a pixel's footprint on the board taken as the quadrilateral
//!    through its four corners' board points, from `f32` rays — is measured against a
//!    reference that subdivides each pixel 8×8 and maps the 81 sub-corners with exact `f64`
//!    rays from the core's unprojection: the coverage differs by < 1e-3 of a pixel near the
//!    corners of the distorted default scene and of the fisheye scene (measured: 5.5e-4 and
//!    6.1e-4 px; the curvature of a pixel's footprint under strong distortion). An error δ
//!    in a pixel's coverage moves the edge through it by δ px, so the rendered corners are
//!    unbiased to < 1e-3 px, an order of magnitude below the 0.01 px asked for.
//! 3. End to end on a pinhole camera, where the footprint is exact: edge positions recovered
//!    from the rendered 16-bit pixels equal the projection to 1e-4 px.

mod render_support;

use obscura::random::SplitMix64;
use obscura::render::coverage::{Cells, Class, coverage};
use obscura::render::raymap::RayMap;
use obscura::render::surface::{PlaneMap, SurfaceMap};
use obscura::scene::load_scene;
use obscura_core::linalg::Point2;
use render_support::{MATTE, bundled, render, scene, small_scene};

fn cells() -> Cells {
    // 9×6 inner corners, 1 cm squares, 5 mm margin.
    Cells::new(9, 6, 0.01, 0.005)
}

fn square(x: f64, y: f64, side: f64) -> [[f64; 2]; 4] {
    [[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
}

#[test]
fn coverage_is_exact_on_analytic_cases() {
    let c = cells();
    // Inside square (0, 0) (dark) and (1, 0) (light).
    assert_eq!(coverage(&square(0.002, 0.002, 0.001), &c).dark, 1.0);
    assert_eq!(coverage(&square(0.012, 0.002, 0.001), &c).light, 1.0);
    // Straddling the edge x = 0.01 with 0.3 of its width on the left: 0.3 dark, 0.7 light.
    let cov = coverage(&square(0.0097, 0.004, 0.001), &c);
    assert!(
        (cov.dark - 0.3).abs() < 1e-12 && (cov.light - 0.7).abs() < 1e-12,
        "{cov:?}"
    );
    // A diamond centred on the inner corner (0.01, 0.01): half dark, half light.
    let d = 0.0007;
    let diamond = [
        [0.01 - d, 0.01],
        [0.01, 0.01 - d],
        [0.01 + d, 0.01],
        [0.01, 0.01 + d],
    ];
    let cov = coverage(&diamond, &c);
    assert!((cov.dark - 0.5).abs() < 1e-12, "{cov:?}");
    // A square centred on the corner but off-centre in y by a quarter: the dark quadrants
    // (lower-left, upper-right) cover (0.5·0.75 + 0.5·0.25) = 0.5 as well; shifted in x and y
    // by (0.2, 0.1): dark = 0.7·0.6 + 0.3·0.4 = 0.54.
    let s = 0.001;
    let cov = coverage(&square(0.01 - 0.7 * s, 0.01 - 0.6 * s, s), &c);
    assert!((cov.dark - 0.54).abs() < 1e-12, "{cov:?}");
    // Across the board's outline at x = −s − m = −0.015: 0.4 margin (light), 0.6 background.
    let cov = coverage(&square(-0.0156, 0.004, 0.001), &c);
    assert!(
        (cov.light - 0.4).abs() < 1e-12 && (cov.background - 0.6).abs() < 1e-12,
        "{cov:?}"
    );
    // The classes of the cells.
    assert_eq!(c.class(0.005, 0.005), Class::Dark);
    assert_eq!(c.class(-0.005, -0.005), Class::Dark); // the corner square outside corner 0
    assert_eq!(c.class(0.015, 0.005), Class::Light);
    assert_eq!(c.class(-0.012, 0.0), Class::Light); // margin
    assert_eq!(c.class(-0.02, 0.0), Class::Background);
}

fn area(q: &[[f64; 2]; 4]) -> f64 {
    let mut a = 0.0;
    for i in 0..4 {
        let (p, r) = (q[i], q[(i + 1) % 4]);
        a += p[0] * r[1] - r[0] * p[1];
    }
    0.5 * a.abs()
}

#[test]
fn coverage_is_additive_and_periodic() {
    let c = cells();
    let mut rng = SplitMix64::new(7);
    for _ in 0..5000 {
        // A random convex quad (a jittered parallelogram) about a point of the checker.
        let (x, y) = (
            -0.012 + 0.11 * rng.next_f64(),
            -0.012 + 0.08 * rng.next_f64(),
        );
        let s = 0.0005 + 0.004 * rng.next_f64();
        let (a, b) = (rng.next_f64() * std::f64::consts::TAU, 0.3 + rng.next_f64());
        let u = [s * a.cos(), s * a.sin()];
        let v = [-s * b * (a + 1.2).sin(), s * b * (a + 1.2).cos()];
        let q = [
            [x, y],
            [x + u[0], y + u[1]],
            [x + u[0] + v[0], y + u[1] + v[1]],
            [x + v[0], y + v[1]],
        ];
        let whole = coverage(&q, &c);
        assert!((whole.dark + whole.light + whole.background - 1.0).abs() < 1e-12);
        // Split along a diagonal into two triangles (quads with a repeated vertex).
        let t1 = [q[0], q[1], q[2], q[2]];
        let t2 = [q[0], q[2], q[3], q[3]];
        let (c1, c2) = (coverage(&t1, &c), coverage(&t2, &c));
        let (a1, a2) = (area(&t1), area(&t2));
        let dark = (c1.dark * a1 + c2.dark * a2) / (a1 + a2);
        assert!((dark - whole.dark).abs() < 1e-9, "{dark} vs {}", whole.dark);
        // Two squares over in x and y (inside the checker) the pattern repeats.
        if x > 0.0 && x + 0.02 + 0.012 < 0.09 && y > 0.0 && y + 0.02 + 0.012 < 0.06 {
            let shifted = q.map(|p| [p[0] + 0.02, p[1] + 0.02]);
            assert!((coverage(&shifted, &c).dark - whole.dark).abs() < 1e-9);
        }
    }
}

/// Coverage of pixel (x, y) from 8×8 sub-pixels mapped with exact f64 rays.
fn reference_dark(
    cam: &obscura::scene::SceneCamera,
    plane: &PlaneMap,
    c: &Cells,
    x: usize,
    y: usize,
) -> f64 {
    const N: usize = 8;
    let mut pts = [[[f64::NAN; 2]; N + 1]; N + 1];
    for (j, row) in pts.iter_mut().enumerate() {
        for (i, p) in row.iter_mut().enumerate() {
            let px = Point2::new(
                x as f64 - 0.5 + i as f64 / N as f64,
                y as f64 - 0.5 + j as f64 / N as f64,
            );
            let r = cam.ray(&px).expect("ray");
            let (u, v) = plane.hit([r.x, r.y, r.z]).expect("hit");
            *p = [u, v];
        }
    }
    let mut dark = 0.0;
    for j in 0..N {
        for i in 0..N {
            let q = [pts[j][i], pts[j][i + 1], pts[j + 1][i + 1], pts[j + 1][i]];
            dark += coverage(&q, c).dark;
        }
    }
    dark / (N * N) as f64
}

#[test]
fn the_footprint_approximation_is_below_1e_3_px_near_corners() {
    for name in ["default", "wide-fisheye"] {
        let s = load_scene(&bundled(name)).expect("scene");
        let cam = s.camera.camera;
        let (w, h) = (s.camera.width, s.camera.height);
        let c = Cells::of(&s.board);
        // A map of the rays of a window of the image only would do; the full map is what the
        // renderer uses.
        let rays = RayMap::build(&cam, w, h);
        let mut worst: f64 = 0.0;
        let mut n = 0;
        for k in [0usize, 3, 8] {
            let pose = s.views[k];
            let plane = PlaneMap::new(&pose);
            let seen = obscura::scene::observe(&cam, w, h, &s.board, &pose);
            for idx in [0usize, 4, 22, 31, 49, 53] {
                let p = seen.pixels[idx].expect("corner");
                let (cx, cy) = (p.x.round() as usize, p.y.round() as usize);
                for y in cy - 2..=cy + 2 {
                    for x in cx - 2..=cx + 2 {
                        let corner = |i: usize, j: usize| {
                            let r = rays.row(j)[i];
                            let (u, v) = plane
                                .hit([f64::from(r[0]), f64::from(r[1]), f64::from(r[2])])
                                .expect("hit");
                            [u, v]
                        };
                        let q = [
                            corner(x, y),
                            corner(x + 1, y),
                            corner(x + 1, y + 1),
                            corner(x, y + 1),
                        ];
                        let fast = coverage(&q, &c).dark;
                        let exact = reference_dark(&cam, &plane, &c, x, y);
                        worst = worst.max((fast - exact).abs());
                        n += 1;
                    }
                }
            }
        }
        eprintln!(
            "{name}: footprint approximation, max coverage error {worst:.2e} px over {n} pixels"
        );
        assert!(worst < 1e-3, "{name}: {worst}");
    }
}

#[test]
fn pinhole_edges_are_rendered_exactly_where_projected() {
    // Fronto-parallel board, pinhole: a pixel crossed by the vertical edge at x_e has coverage
    // x_e − (x − ½) of the right-hand colour, so x_e is read back from its value.
    let (dark, light) = (0.1 * 65535.0, 0.8 * 65535.0);
    let w = 320usize;
    // Edges at x = 87.5 + 24 j + δ with the board shifted by a sub-pixel amount: move it.
    for shift in [0.0_f64, 0.1234e-3, 0.3e-3, 0.41e-3] {
        let text = small_scene("bit_depth = 16", MATTE, "").replace(
            "tvec = [-0.09, -0.06, 0.5]",
            &format!("tvec = [{:?}, -0.06, 0.5]", -0.09 + shift),
        );
        let s = scene(&text);
        let img = render(&s, 0).channel(0);
        // Edge j = 3 between square (2, 1) (light, left) and (3, 1) (dark, right), in pixel
        // row 107 (square row 1 spans y ∈ [95.5, 119.5]).
        let xe: f64 = 87.5 + 24.0 * 3.0 + 400.0 * shift / 0.5;
        let x = (xe + 0.5).floor() as usize; // the pixel containing the edge
        let v = f64::from(img[107 * w + x]);
        // Left part light, right part dark: v = light·(x_e − (x − ½)) + dark·((x + ½) − x_e).
        let frac_left = (v - dark) / (light - dark);
        let recovered = x as f64 - 0.5 + frac_left;
        assert!(
            (recovered - xe).abs() < 1e-4,
            "shift {shift}: edge {recovered} vs {xe}"
        );
    }
}
