//! Helpers shared by the `render_*` tests: small inline scenes and rendering shortcuts.
#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

use obscura::render::{RenderedView, Renderer};
use obscura::scene::{Scene, parse_scene};

/// The workspace root (host/..).
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A bundled scene file.
pub fn bundled(name: &str) -> PathBuf {
    workspace()
        .join("calib-data/scenes")
        .join(format!("{name}.toml"))
}

/// The bundled scene names.
pub const BUNDLED: [&str; 6] = [
    "default",
    "wide-fisheye",
    "telephoto",
    "defocus",
    "glare",
    "noisy-lowlight",
];

/// Parses scene text (panics with the error message: tests only).
pub fn scene(text: &str) -> Scene {
    match parse_scene(text, Path::new("test.toml")) {
        Ok(s) => s,
        Err(e) => panic!("scene does not parse: {e}\n{text}"),
    }
}

/// Renders view `k` of `scene`.
pub fn render(scene: &Scene, k: usize) -> RenderedView {
    let r = Renderer::new(scene).expect("renderer");
    r.render_view(k, &|_| {}).expect("render")
}

/// A 320×240 pinhole camera looking at a 7×5 board 0.5 m away, fronto-parallel, centred, with
/// ambient light only: the base of the effect tests. `extra` is appended (more tables), and
/// `camera_extra` / `board_extra` lines go into those tables.
pub fn small_scene(camera_extra: &str, board_extra: &str, extra: &str) -> String {
    format!(
        r#"
[camera]
image_size = [320, 240]
fx = 400.0
fy = 400.0
cx = 159.5
cy = 119.5
model = "pinhole"
{camera_extra}

[board]
inner_corners = [7, 5]
square_size = 0.03
margin = 0.02
{board_extra}

[background]
radiance = 0.2

[[views.pose]]
rvec = [0.0, 0.0, 0.0]
tvec = [-0.09, -0.06, 0.5]

{extra}
"#
    )
}

/// Default materials for [`small_scene`]'s board.
pub const MATTE: &str = "dark = { diffuse = 0.1 }\nlight = { diffuse = 0.8 }";
