//! The renderer's output does not depend on the number of threads: every value is a function of
//! the scene, the view and the pixel (noise keyed per pixel, gathers without accumulation order
//! effects).

mod render_support;

use obscura::render::Renderer;
use render_support::{scene, small_scene};

#[test]
fn same_images_with_one_and_two_threads() {
    // Every optional stage at once: point light with specular, defocus, vignetting, RGB with
    // chromatic aberration, bow, noise.
    let text = small_scene(
        r#"colour = "rgb"
bit_depth = 16
[camera.lens]
pixel_pitch = 5.0e-6
f_number = 1.4
focus_distance = 0.4
[camera.vignetting]
cos4 = true
polynomial = [-0.1, 0.0, 0.0]
[camera.chromatic_aberration]
red_scale = 1.002
blue_scale = 0.998"#,
        "dark = { diffuse = 0.1, specular = 0.4, exponent = 20.0 }\nlight = { diffuse = [0.8, 0.7, 0.6], specular = 0.4, exponent = 20.0 }\nbow = 0.002",
        r#"[lights]
ambient = 0.3
[[lights.point]]
position = [0.05, -0.05, 0.0]
intensity = 0.6
[sensor]
read_noise = 3.0
shot_noise = true
seed = 11"#,
    );
    let s = scene(&text);
    let plan = Renderer::new(&s).expect("renderer").plan().clone();
    assert!(plan.defocus.is_some() && plan.noise && plan.specular && plan.chromatic.is_some());
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| {
            let r = Renderer::new(&s).expect("renderer");
            r.render_view(0, &|_| {}).expect("render")
        })
    };
    let one = run(1);
    let two = run(2);
    let three = run(3);
    assert_eq!(one, two, "1 vs 2 threads");
    assert_eq!(one, three, "1 vs 3 threads");
    // Not trivially constant.
    let distinct: std::collections::BTreeSet<u16> = one.samples.iter().copied().collect();
    assert!(distinct.len() > 1000, "{} distinct values", distinct.len());
}
