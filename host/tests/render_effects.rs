//! Each effect is there when the scene calls for it — with the size the physics predicts — and
//! absent otherwise: a scene that carries an unused effect's parameters renders bit for bit as
//! the scene without them, and the plan says the stage is skipped.
//!
//! The base scene (render_support::small_scene) is a 320×240 pinhole camera (f = 400 px) facing
//! a 7×5 board of 30 mm squares 0.5 m away: squares are 24 px, vertical edges at
//! x = 87.5 + 24·j, horizontal ones at y = 71.5 + 24·i.

mod render_support;

use obscura::render::{Renderer, Stage};
use obscura::scene::Scene;
use render_support::{MATTE, render, scene, small_scene};

fn plan_runs(s: &Scene, stage: Stage) -> bool {
    Renderer::new(s).expect("renderer").plan().runs(stage)
}

fn assert_identical(a: &str, b: &str, what: &str) {
    let (sa, sb) = (scene(a), scene(b));
    assert_eq!(render(&sa, 0), render(&sb, 0), "{what}: images differ");
}

/// Codes as f64, one channel.
fn plane(s: &Scene, ch: usize) -> Vec<f64> {
    render(s, 0)
        .channel(ch)
        .iter()
        .map(|&v| f64::from(v))
        .collect()
}

const W: usize = 320;

// ---------------------------------------------------------------- shading through the core

#[test]
fn uniform_shading_is_the_phong_closed_form_with_exposure_and_gain() {
    // Fronto-parallel board, light straight from the camera: n·l = 1, so a square's radiance is
    // k_d·(L_a + L), and its code round(k_d (L_a + L)·exposure·gain·65535).
    let text = small_scene(
        "bit_depth = 16\nexposure = 0.8\ngain = 1.25",
        MATTE,
        "[lights]\nambient = 0.25\n[[lights.directional]]\ntowards_light = [0.0, 0.0, -1.0]\nintensity = 0.5",
    );
    let s = scene(&text);
    assert!(!Renderer::new(&s).expect("r").plan().per_pixel_shading);
    let img = plane(&s, 0);
    let code = |kd: f64| (kd * (0.25 + 0.5) * 0.8 * 1.25 * 65535.0_f64).round();
    // Pixel (99, 83) is inside square (0, 0) (dark), (123, 83) inside square (1, 0) (light).
    assert_eq!(img[83 * W + 99], code(0.1));
    assert_eq!(img[83 * W + 123], code(0.8));
    // Background: unshaded radiance 0.2.
    assert_eq!(img[5 * W + 5], (0.2 * 0.8 * 1.25 * 65535.0_f64).round());
}

#[test]
fn point_light_shades_each_pixel_at_its_footprint_centre() {
    // A point light 0.3 m left of the camera: cos_i varies across the board, so shading is per
    // pixel; a pixel inside a square is k_d·(L_a + L·cos_i) at the centre of its footprint,
    // P = ((x − cx)·Z/f, (y − cy)·Z/f, Z).
    let text = small_scene(
        "bit_depth = 16",
        MATTE,
        "[lights]\nambient = 0.1\n[[lights.point]]\nposition = [-0.3, 0.0, 0.0]\nintensity = 0.8",
    );
    let s = scene(&text);
    let r = Renderer::new(&s).expect("r");
    assert!(r.plan().per_pixel_shading && !r.plan().specular);
    let img = plane(&s, 0);
    let mut checked = 0;
    for (x, y, kd) in [
        (99usize, 83usize, 0.1),
        (123, 83, 0.8),
        (171, 155, 0.1),
        (195, 155, 0.8),
    ] {
        let p = [
            (x as f64 - 159.5) * 0.5 / 400.0,
            (y as f64 - 119.5) * 0.5 / 400.0,
            0.5,
        ];
        let l = [-0.3 - p[0], -p[1], -p[2]];
        let len = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        let cos_i = -l[2] / len; // n = (0, 0, −1)
        let expected = kd * (0.1 + 0.8 * cos_i) * 65535.0;
        let got = img[y * W + x];
        assert!(
            (got - expected).abs() <= 0.5 + 1e-6 * expected,
            "({x}, {y}): {got} vs {expected}"
        );
        checked += 1;
    }
    assert_eq!(checked, 4);
}

// ---------------------------------------------------------------- specular

fn glossy(ks: &str, lights: &str) -> String {
    small_scene(
        "bit_depth = 16",
        &format!("dark = {{ diffuse = 0.1{ks} }}\nlight = {{ diffuse = 0.8{ks} }}"),
        lights,
    )
}

const LAMP: &str =
    "[lights]\nambient = 0.2\n[[lights.point]]\nposition = [0.05, -0.04, 0.0]\nintensity = 0.5";

#[test]
fn specular_raises_the_predicted_pixels_by_ks_times_the_light() {
    // The mirror image of the lamp L = (0.05, −0.04, 0) in the board plane z = 0.5 is
    // (0.05, −0.04, 1.0); the highlight's centre is where the line from the camera to it meets
    // the board, (0.025, −0.02, 0.5), i.e. pixel (179.5, 103.5). There the lobe is 1 and the
    // specular term adds k_s·L; with exponent 2000 it is < 1e-9 beyond 30 px.
    let with = scene(&glossy(", specular = 0.3, exponent = 2000.0", LAMP));
    let without = scene(&glossy("", LAMP));
    assert!(plan_runs(&with, Stage::Specular));
    assert!(!plan_runs(&without, Stage::Specular));
    let (a, b) = (plane(&with, 0), plane(&without, 0));
    let diff: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let (imax, dmax) =
        diff.iter().enumerate().fold(
            (0, f64::MIN),
            |best, (i, &d)| if d > best.1 { (i, d) } else { best },
        );
    let (x, y) = ((imax % W) as f64, (imax / W) as f64);
    assert!(
        (x - 179.5).abs() <= 1.0 && (y - 103.5).abs() <= 1.0,
        "peak at ({x}, {y})"
    );
    let predicted = 0.3 * 0.5 * 65535.0;
    assert!(
        dmax <= predicted + 1.0 && dmax >= 0.97 * predicted,
        "peak {dmax} vs {predicted}"
    );
    for (i, d) in diff.iter().enumerate() {
        let (px, py) = ((i % W) as f64, (i / W) as f64);
        if (px - 179.5).hypot(py - 103.5) > 30.0 {
            assert_eq!(*d, 0.0, "specular far from the highlight at ({px}, {py})");
        }
        assert!(*d >= 0.0);
    }
}

#[test]
fn unused_specular_parameters_change_nothing() {
    // k_s = 0 with an exponent: identical to no specular keys.
    assert_identical(
        &glossy(", specular = 0.0, exponent = 50.0", LAMP),
        &glossy("", LAMP),
        "k_s = 0",
    );
    // k_s > 0 but no light (ambient only): no specular term, uniform shading.
    let ambient_only = "[lights]\nambient = 0.7";
    let s = scene(&glossy(", specular = 0.4, exponent = 50.0", ambient_only));
    assert!(!plan_runs(&s, Stage::Specular));
    assert!(!Renderer::new(&s).expect("r").plan().per_pixel_shading);
    assert_identical(
        &glossy(", specular = 0.4, exponent = 50.0", ambient_only),
        &glossy("", ambient_only),
        "k_s without a light",
    );
}

// ---------------------------------------------------------------- defocus

/// Brute-force disc blur of `sharp` at pixel (x, y): the mean of the sample-and-hold image over
/// a 96×96 grid of points inside the disc of radius `r` (an independent reference for the
/// renderer's row-integral gather).
fn disc_mean(sharp: &[f64], x: usize, y: usize, r: f64) -> f64 {
    const N: usize = 96;
    let (mut sum, mut n) = (0.0, 0usize);
    for j in 0..N {
        let dy = -r + 2.0 * r * (j as f64 + 0.5) / N as f64;
        for i in 0..N {
            let dx = -r + 2.0 * r * (i as f64 + 0.5) / N as f64;
            if dx * dx + dy * dy > r * r {
                continue;
            }
            let sx = (x as f64 + dx).round() as usize;
            let sy = (y as f64 + dy).round() as usize;
            sum += sharp[sy * W + sx];
            n += 1;
        }
    }
    sum / n as f64
}

/// The radius in [0.7 R, 1.3 R] (0.5 % steps) whose brute-force disc blur of `sharp` best fits
/// the rendered `blurred` along the row profile `y`, `xs`.
fn fitted_radius(
    sharp: &[f64],
    blurred: &[f64],
    y: usize,
    xs: std::ops::Range<usize>,
    r: f64,
) -> f64 {
    let mut best = (f64::INFINITY, r);
    for k in 0..=120 {
        let rr = r * (0.7 + 0.005 * k as f64);
        let err: f64 = xs
            .clone()
            .map(|x| (disc_mean(sharp, x, y, rr) - blurred[y * W + x]).powi(2))
            .sum();
        if err < best.0 {
            best = (err, rr);
        }
    }
    best.1
}

/// Thin-lens blur radius in pixels, from the closed form: c = A·|Z − o|/Z·f/(o − f),
/// A = f/N, f = fx·p; radius = c/(2p).
fn coc_radius_px(z: f64, o: f64, n: f64, p: f64) -> f64 {
    let f = 400.0 * p;
    (f / n) * ((z - o).abs() / z) * (f / (o - f)) / (2.0 * p)
}

fn lens(pitch: f64, n: f64, focus: f64) -> String {
    format!(
        "bit_depth = 16\n[camera.lens]\npixel_pitch = {pitch:?}\nf_number = {n:?}\nfocus_distance = {focus:?}"
    )
}

#[test]
fn defocus_widens_edges_by_the_predicted_circle_of_confusion() {
    // Board at Z = 0.5 m, focus at 0.4 m, 32 mm f/1 lens (80 µm pixels): radius 3.48 px.
    let (p, n, o) = (80.0e-6, 1.0, 0.4);
    let r = coc_radius_px(0.5, o, n, p);
    assert!((r - 3.48).abs() < 0.01, "{r}");
    let with = small_scene(
        &lens(p, n, o),
        MATTE,
        "[background]\nradiance = 0.2\ndistance = 0.5",
    )
    .replace("[background]\nradiance = 0.2\n\n", "");
    let s = scene(&with);
    assert!(plan_runs(&s, Stage::Defocus));
    let sharp = plane(&scene(&small_scene("bit_depth = 16", MATTE, "")), 0);
    let blurred = plane(&s, 0);
    // A vertical edge (x = 159.5) in the middle of square row 1, and a horizontal one
    // (y = 119.5) in the middle of square column 3.
    let fit = fitted_radius(&sharp, &blurred, 107, 152..168, r);
    assert!(
        (fit / r - 1.0).abs() < 0.03,
        "vertical edge: fitted {fit} px vs predicted {r} px"
    );
    // The profile really is wider than the sharp one: pixels strictly between the two levels
    // (5 % of the contrast in from each).
    let (lo, hi) = (0.1 * 65535.0, 0.8 * 65535.0);
    let width = |img: &[f64]| {
        (152..168)
            .filter(|&x| {
                let v = img[107 * W + x];
                v > lo + 0.05 * (hi - lo) && v < hi - 0.05 * (hi - lo)
            })
            .count()
    };
    assert!(
        width(&sharp) <= 2 && width(&blurred) >= 6,
        "{} vs {}",
        width(&blurred),
        width(&sharp)
    );
}

#[test]
fn defocus_radius_follows_the_depth_across_a_tilted_board() {
    // The board turned 30° about its vertical axis: depth falls from left to right, and so
    // (beyond the focus distance) does the blur. Each edge's fitted radius matches the
    // predicted radius at that edge's depth.
    let (p, n, o) = (80.0e-6, 1.0, 0.35);
    let angle: f64 = 30f64.to_radians();
    // Board centre (0.09, 0.06) on the optical axis at 0.5 m, rotated about the board's y axis.
    let (c, sn) = (angle.cos(), angle.sin());
    let t = [-(c * 0.09), -0.06, 0.5 + sn * 0.09];
    let text = format!(
        "{}\n[background]\nradiance = 0.2\ndistance = 0.5\n",
        small_scene(&lens(p, n, o), MATTE, "")
            .replace("[background]\nradiance = 0.2\n", "")
            .replace(
                "rvec = [0.0, 0.0, 0.0]\ntvec = [-0.09, -0.06, 0.5]",
                &format!(
                    "rvec = [0.0, {angle:?}, 0.0]\ntvec = [{:?}, {:?}, {:?}]",
                    t[0], t[1], t[2]
                ),
            )
    );
    let s = scene(&text);
    let sharp_text = text.replace(&lens(p, n, o), "bit_depth = 16");
    let sharp = plane(&scene(&sharp_text), 0);
    let blurred = plane(&s, 0);
    let pose = s.views[0];
    // Vertical edges between squares at board x = j·s, middle of square row 1 (board y = 0.045).
    let mut radii = Vec::new();
    for j in [1usize, 5] {
        let pb = obscura_core::linalg::Point3::new(j as f64 * 0.03, 0.045, 0.0);
        let pc = pose.transform_point(&pb);
        let (u, v) = (159.5 + 400.0 * pc.x / pc.z, 119.5 + 400.0 * pc.y / pc.z);
        let r = coc_radius_px(pc.z, o, n, p);
        let (x0, y) = (u.round() as usize, v.round() as usize);
        let fit = fitted_radius(&sharp, &blurred, y, x0 - 7..x0 + 8, r);
        assert!(
            (fit / r - 1.0).abs() < 0.05,
            "edge {j} at depth {}: fitted {fit} vs {r}",
            pc.z
        );
        radii.push(r);
    }
    assert!(radii[0] > radii[1] * 1.3, "{radii:?}");
}

#[test]
fn no_defocus_pass_within_the_depth_of_field() {
    // Focused exactly on the fronto-parallel board: every circle of confusion on it is 0.
    let in_focus = small_scene(&lens(5.0e-6, 2.0, 0.5), MATTE, "");
    let s = scene(&in_focus);
    assert!(!plan_runs(&s, Stage::Defocus));
    assert_identical(
        &in_focus,
        &small_scene("bit_depth = 16", MATTE, ""),
        "focused lens",
    );
    // A tilted board with a small aperture: blur < 0.1 px everywhere on it.
    let tilted = |extra: &str| {
        small_scene(extra, MATTE, "").replace("rvec = [0.0, 0.0, 0.0]", "rvec = [0.0, 0.3, 0.0]")
    };
    let small_aperture = tilted(&lens(5.0e-6, 16.0, 0.5));
    let s = scene(&small_aperture);
    let plan = Renderer::new(&s).expect("r").plan().clone();
    assert!(!plan.runs(Stage::Defocus), "{}", plan.explain());
    assert!(plan.view_max_radius_px[0] > 0.0 && plan.view_max_radius_px[0] < 0.1);
    assert_identical(
        &small_aperture,
        &tilted("bit_depth = 16"),
        "within depth of field",
    );
}

// ---------------------------------------------------------------- noise

fn noisy(sensor: &str) -> String {
    small_scene("bit_depth = 16", MATTE, &format!("[sensor]\n{sensor}"))
}

/// Mean and variance of `img` over the pixels where `clean` equals `level`, away from edges
/// (the 3×3 neighbourhood in `clean` is uniform).
fn stats_where(img: &[f64], clean: &[f64], level: f64) -> (f64, f64, usize) {
    let h = img.len() / W;
    let mut v = Vec::new();
    for y in 1..h - 1 {
        for x in 1..W - 1 {
            let uniform = (0..9).all(|k| clean[(y + k / 3 - 1) * W + x + k % 3 - 1] == level);
            if uniform {
                v.push(img[y * W + x]);
            }
        }
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var, v.len())
}

#[test]
fn noise_has_the_configured_variance() {
    // 16-bit, full well 20000 e⁻: g = 65535/20000 DN per electron. Background radiance 0.2 →
    // 4000 e⁻, light squares 0.8 → 16000 e⁻. Variance g²·(e·[shot] + σ_r²) + 1/12.
    let fw = 20000.0;
    let g = 65535.0 / fw;
    let clean = plane(&scene(&small_scene("bit_depth = 16", MATTE, "")), 0);
    for (sensor, shot, read) in [
        (
            "full_well = 20000.0\nread_noise = 30.0\nshot_noise = true\nseed = 5",
            true,
            30.0,
        ),
        (
            "full_well = 20000.0\nshot_noise = true\nseed = 6",
            true,
            0.0,
        ),
        (
            "full_well = 20000.0\nread_noise = 80.0\nseed = 7",
            false,
            80.0,
        ),
    ] {
        let s = scene(&noisy(sensor));
        assert!(plan_runs(&s, Stage::Noise));
        let img = plane(&s, 0);
        for radiance in [0.2, 0.8] {
            let level = (radiance * 65535.0_f64).round();
            let (mean, var, n) = stats_where(&img, &clean, level);
            let e = radiance * fw;
            let predicted = g * g * (if shot { e } else { 0.0 } + read * read) + 1.0 / 12.0;
            // Standard error of a sample variance: var·√(2/n); allow 5 of them.
            let tol = 5.0 * predicted * (2.0 / n as f64).sqrt();
            assert!(n > 2000, "{n} pixels");
            assert!(
                (var - predicted).abs() <= tol,
                "{sensor}: L = {radiance}: var {var} vs {predicted} ± {tol}"
            );
            let mean_tol = 5.0 * (predicted / n as f64).sqrt() + 0.5;
            assert!((mean - level).abs() <= mean_tol, "mean {mean} vs {level}");
        }
    }
}

#[test]
fn poisson_deviates_have_mean_and_variance_lambda() {
    use obscura::render::noise::PixelRng;
    for lambda in [0.5, 4.0, 25.0, 200.0] {
        let n = 200_000u64;
        let xs: Vec<f64> = (0..n)
            .map(|i| PixelRng::new(3, 1, 0, i).poisson(lambda))
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let se = (lambda / n as f64).sqrt();
        assert!(
            (mean - lambda).abs() < 5.0 * se,
            "λ = {lambda}: mean {mean}"
        );
        assert!(
            (var / lambda - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt() + 0.01,
            "λ = {lambda}: var {var}"
        );
    }
}

#[test]
fn zero_noise_parameters_change_nothing() {
    let quiet = noisy("full_well = 5000.0\nread_noise = 0.0\nshot_noise = false\nseed = 3");
    assert!(!plan_runs(&scene(&quiet), Stage::Noise));
    assert_identical(
        &quiet,
        &small_scene("bit_depth = 16", MATTE, ""),
        "zero noise",
    );
}

// ---------------------------------------------------------------- vignetting

#[test]
fn vignetting_scales_pixels_by_cos4_times_the_polynomial() {
    let v = small_scene(
        "bit_depth = 16\n[camera.vignetting]\ncos4 = true\npolynomial = [-0.2, 0.05, 0.0]",
        MATTE,
        "",
    );
    let s = scene(&v);
    assert!(plan_runs(&s, Stage::Vignetting));
    let (a, b) = (
        plane(&s, 0),
        plane(&scene(&small_scene("bit_depth = 16", MATTE, "")), 0),
    );
    let half_diag = 0.5 * 320f64.hypot(240.0);
    let mut checked = 0;
    for (i, (&va, &vb)) in a.iter().zip(&b).enumerate() {
        if vb < 10000.0 {
            continue;
        }
        let (x, y) = ((i % W) as f64 - 159.5, (i / W) as f64 - 119.5);
        let cos = 1.0 / (1.0 + (x * x + y * y) / (400.0 * 400.0)).sqrt();
        let rho2 = (x * x + y * y) / (half_diag * half_diag);
        let factor = cos.powi(4) * (1.0 - 0.2 * rho2 + 0.05 * rho2 * rho2);
        assert!(
            (va - (vb * factor)).abs() <= 1.0 + 2e-5 * vb,
            "({x}, {y}): {va} vs {}",
            vb * factor
        );
        checked += 1;
    }
    assert!(checked > 20000, "{checked}");
}

#[test]
fn unit_vignetting_changes_nothing() {
    let v = small_scene(
        "bit_depth = 16\n[camera.vignetting]\ncos4 = false\npolynomial = [0.0, 0.0, 0.0]",
        MATTE,
        "",
    );
    assert!(!plan_runs(&scene(&v), Stage::Vignetting));
    assert_identical(
        &v,
        &small_scene("bit_depth = 16", MATTE, ""),
        "unit vignetting",
    );
}

// ---------------------------------------------------------------- chromatic aberration

const RGB_BOARD: &str =
    "dark = { diffuse = [0.1, 0.12, 0.14] }\nlight = { diffuse = [0.8, 0.7, 0.6] }";

#[test]
fn chromatic_aberration_renders_each_channel_through_its_own_camera() {
    let ca = small_scene(
        "bit_depth = 16\ncolour = \"rgb\"\n[camera.chromatic_aberration]\nred_scale = 1.01\nblue_scale = 0.99",
        RGB_BOARD,
        "",
    );
    let s = scene(&ca);
    assert!(plan_runs(&s, Stage::Chromatic));
    let rgb = render(&s, 0);
    // Each channel equals a monochrome render with that channel's focal length and colours.
    for (ch, scale, dark, light) in [
        (0usize, 1.01, 0.1, 0.8),
        (1, 1.0, 0.12, 0.7),
        (2, 0.99, 0.14, 0.6),
    ] {
        let f = 400.0 * scale;
        let mono = small_scene(
            "bit_depth = 16",
            &format!("dark = {{ diffuse = {dark} }}\nlight = {{ diffuse = {light} }}"),
            "",
        )
        .replace("fx = 400.0\nfy = 400.0", &format!("fx = {f:?}\nfy = {f:?}"));
        assert_eq!(
            rgb.channel(ch),
            render(&scene(&mono), 0).samples,
            "channel {ch}"
        );
    }
    assert_ne!(rgb.channel(0), rgb.channel(1));
    // The truth records each channel's corners: the red ones 1 % farther from the centre.
    let r = Renderer::new(&s).expect("r");
    let truth =
        obscura::formats::truth_json::build(&s, r.plan(), &["a.png".to_owned()]).expect("truth");
    let chans = truth.views[0]
        .channel_corners
        .as_ref()
        .expect("channel corners");
    let (red, green) = (&chans[0].corners, &truth.views[0].corners);
    for (rc, gc) in red.iter().zip(green) {
        let (rc, gc) = (rc.expect("red"), gc.expect("green"));
        assert!(((rc[0] - 159.5) - 1.01 * (gc[0] - 159.5)).abs() < 1e-9);
    }
}

#[test]
fn unused_chromatic_aberration_changes_nothing() {
    let rgb = |extra: &str| {
        small_scene(
            &format!("bit_depth = 16\ncolour = \"rgb\"\n{extra}"),
            RGB_BOARD,
            "",
        )
    };
    let identity =
        rgb("[camera.chromatic_aberration]\nred_scale = 1.0\nblue_scale = 1.0\nred_k1 = 0.0");
    assert!(!plan_runs(&scene(&identity), Stage::Chromatic));
    assert_identical(&identity, &rgb(""), "identity chromatic aberration");
    // Monochrome camera: no per-channel work at all.
    let mono_ca = small_scene(
        "bit_depth = 16\n[camera.chromatic_aberration]\nred_scale = 1.01",
        MATTE,
        "",
    );
    assert!(!plan_runs(&scene(&mono_ca), Stage::Chromatic));
    assert_identical(
        &mono_ca,
        &small_scene("bit_depth = 16", MATTE, ""),
        "monochrome with CA",
    );
}

// ---------------------------------------------------------------- bow

#[test]
fn a_bowed_board_moves_the_corners_as_the_paraboloid_says() {
    let bow = 0.004;
    let bowed = small_scene("bit_depth = 16", &format!("{MATTE}\nbow = {bow}"), "");
    let s = scene(&bowed);
    let r = Renderer::new(&s).expect("r");
    assert!(r.plan().bowed);
    let truth =
        obscura::formats::truth_json::build(&s, r.plan(), &["a.png".to_owned()]).expect("truth");
    // Corner (row i, col j) at (0.03 j, 0.03 i, bow·ρ²/ρ_max²) projected by the pinhole.
    let rho_max2 = (0.09f64 + 0.03 + 0.02).powi(2) + (0.06f64 + 0.03 + 0.02).powi(2);
    for (k, c) in truth.views[0].corners.iter().enumerate() {
        let (i, j) = ((k / 7) as f64, (k % 7) as f64);
        let (x, y) = (0.03 * j, 0.03 * i);
        let z = bow * ((x - 0.09).powi(2) + (y - 0.06).powi(2)) / rho_max2;
        let (xc, yc, zc) = (x - 0.09, y - 0.06, 0.5 + z);
        let c = c.expect("corner");
        assert!(
            (c[0] - (159.5 + 400.0 * xc / zc)).abs() < 1e-9
                && (c[1] - (119.5 + 400.0 * yc / zc)).abs() < 1e-9
        );
    }
    // The image differs from the flat board's, and the project's detector reads the bowed
    // corners from it at the truth.
    let img = render(&s, 0);
    assert_ne!(
        img,
        render(&scene(&small_scene("bit_depth = 16", MATTE, "")), 0)
    );
    let board = obscura::detect::BoardSize::new(7, 5).expect("board");
    let found = obscura::detect::Detector::default()
        .detect(&img.to_grey(), board)
        .expect("detected");
    let rms = (found
        .corners
        .iter()
        .zip(&truth.views[0].corners)
        .map(|(f, t)| {
            let t = t.expect("t");
            (f.position[0] - t[0]).powi(2) + (f.position[1] - t[1]).powi(2)
        })
        .sum::<f64>()
        / 35.0)
        .sqrt();
    assert!(rms < 0.05, "detector vs bowed truth: {rms} px RMS");
}

#[test]
fn zero_bow_changes_nothing() {
    let flat = small_scene("", &format!("{MATTE}\nbow = 0.0"), "");
    assert!(!Renderer::new(&scene(&flat)).expect("r").plan().bowed);
    assert_identical(&flat, &small_scene("", MATTE, ""), "bow = 0");
}
