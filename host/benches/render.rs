//! `cargo bench -p obscura --bench render`: render throughput per effect plan.
//!
//! The default scene's camera and views (1280×960, 20 views), rendered with each optional
//! effect alone and with all of them together, on all cores (the default rayon pool; the
//! machine this was written for has 2). For each plan: the one-off scene setup (the ray map(s)
//! and vignetting map), the render time per view (median over repetitions of the whole view
//! set; radiance to quantised code values, PNG encoding excluded) as Mpixel/s, and the cost
//! relative to the plain plan — an effect's cost shows only in the plans that use it. PNG
//! encoding is timed separately at the end.
//!
//! The plain pinhole plan (no distortion, no effects) must reach ≥ 50 Mpixel/s at 1280×960 on
//! two cores; the bench reports whether it does.
//!
//! Environment: `OBSCURA_BENCH_REPS` (default 5) repetitions of each view set.

use std::time::Instant;

use obscura::render::Renderer;
use obscura::scene::parse_scene;
use obscura::stats::median;

struct Plan {
    name: &'static str,
    text: String,
}

fn main() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let default = std::fs::read_to_string(root.join("calib-data/scenes/default.toml"))
        .expect("calib-data/scenes/default.toml");
    let reps: usize = std::env::var("OBSCURA_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5)
        .max(1);

    let pinhole = default.replace(
        "model = \"opencv5\"                 # k1 k2 p1 p2 k3 (OpenCV order)\ndistortion = [-0.28, 0.07, 5.0e-4, -3.0e-4, 0.0]",
        "model = \"pinhole\"",
    );
    assert_ne!(
        pinhole, default,
        "the bench edits the default scene's camera lines"
    );
    let lens = "[camera.lens]\npixel_pitch = 5.0e-6\nf_number = 1.0\nfocus_distance = 0.4\n";
    let vignetting = "[camera.vignetting]\ncos4 = true\npolynomial = [-0.15, 0.02, 0.0]\n";
    let chromatic =
        "[camera.chromatic_aberration]\nred_scale = 1.0008\nblue_scale = 0.9992\nred_k1 = 0.002\n";
    let in_camera =
        |t: &str, extra: &str| t.replace("gain = 1.0\n", &format!("gain = 1.0\n{extra}"));
    let point = "[lights]\nambient = 0.35\n[[lights.point]]\nposition = [0.1, -0.2, 0.0]\nintensity = 0.6\n";
    let with_point = |t: &str| {
        let i = t.find("[lights]").expect("lights");
        let j = t.find("[views.generate]").expect("views");
        format!("{}{point}\n{}", &t[..i], &t[j..])
    };
    let specular = |t: &str| {
        with_point(t)
            .replace(
                "dark = { diffuse = 0.06 }",
                "dark = { diffuse = 0.06, specular = 0.3, exponent = 30.0 }",
            )
            .replace(
                "light = { diffuse = 0.85 }",
                "light = { diffuse = 0.6, specular = 0.3, exponent = 30.0 }",
            )
    };
    let noise = |t: &str| format!("{t}\n[sensor]\nread_noise = 5.0\nshot_noise = true\nseed = 3\n");
    let bow = |t: &str| t.replace("margin = 0.03 ", "margin = 0.03\nbow = 0.003 ");
    let rgb = |t: &str| t.replace("colour = \"mono\"", "colour = \"rgb\"");
    let sixteen = |t: &str| t.replace("bit_depth = 8", "bit_depth = 16");

    let plans = vec![
        Plan {
            name: "pinhole, no effects",
            text: pinhole.clone(),
        },
        Plan {
            name: "opencv5 (default scene)",
            text: default.clone(),
        },
        Plan {
            name: "+ 16-bit",
            text: sixteen(&default),
        },
        Plan {
            name: "+ vignetting",
            text: in_camera(&default, vignetting),
        },
        Plan {
            name: "+ point light (per-pixel)",
            text: with_point(&default),
        },
        Plan {
            name: "+ specular",
            text: specular(&default),
        },
        Plan {
            name: "+ bow",
            text: bow(&default),
        },
        Plan {
            name: "+ defocus",
            text: in_camera(&default, lens),
        },
        Plan {
            name: "+ noise",
            text: noise(&default),
        },
        Plan {
            name: "rgb",
            text: rgb(&default),
        },
        Plan {
            name: "rgb + chromatic aberration",
            text: in_camera(&rgb(&default), chromatic),
        },
        Plan {
            name: "all together (rgb)",
            text: noise(&bow(&sixteen(&specular(&in_camera(
                &rgb(&default),
                &format!("{lens}{vignetting}{chromatic}"),
            ))))),
        },
    ];

    let threads = rayon::current_num_threads();
    println!("render throughput, 1280x960, {threads} threads, {reps} repetitions of each view set");
    println!(
        "{:<28} {:>9} {:>8} {:>10} {:>8}  plan",
        "scene", "setup ms", "ms/view", "Mpixel/s", "x plain"
    );
    let mut plain_mpx = f64::NAN;
    let mut pinhole_mpx = f64::NAN;
    let mut last = None;
    for p in &plans {
        let scene = parse_scene(&p.text, "bench.toml".as_ref())
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        let t0 = Instant::now();
        let r = Renderer::new(&scene).expect("renderer");
        let setup = t0.elapsed().as_secs_f64() * 1e3;
        let n = scene.views.len();
        let mut per_view = Vec::with_capacity(reps);
        let mut view = None;
        for _ in 0..reps {
            let t = Instant::now();
            for k in 0..n {
                view = Some(std::hint::black_box(
                    r.render_view(k, &|_| {}).expect("render"),
                ));
            }
            per_view.push(t.elapsed().as_secs_f64() / n as f64);
        }
        let s = median(&mut per_view);
        let mpx = (scene.camera.width * scene.camera.height) as f64 / s / 1e6;
        if p.name.starts_with("pinhole") {
            pinhole_mpx = mpx;
        }
        if p.name.starts_with("opencv5") {
            plain_mpx = mpx;
        }
        println!(
            "{:<28} {:>9.1} {:>8.2} {:>10.1} {:>8.2}  {}",
            p.name,
            setup,
            s * 1e3,
            mpx,
            plain_mpx / mpx,
            r.plan().label()
        );
        last = view;
    }
    if let Some(v) = last {
        let mut times = Vec::new();
        let mut bytes = 0;
        for _ in 0..reps {
            let t = Instant::now();
            bytes = v.encode_png().expect("png").len();
            times.push(t.elapsed().as_secs_f64());
        }
        println!(
            "PNG encoding (16-bit RGB, one thread): {:.1} ms per view, {} KiB",
            median(&mut times) * 1e3,
            bytes / 1024
        );
    }
    let ok = pinhole_mpx >= 50.0;
    println!(
        "plain pinhole plan: {pinhole_mpx:.1} Mpixel/s ({} the 50 Mpixel/s target on {threads} threads)",
        if ok { "meets" } else { "MISSES" }
    );
}
