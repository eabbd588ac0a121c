//! One name per lens model (issue 18, item 4): the core's table is the only registry. A scene,
//! a camera file and the command line accept the canonical name and its aliases alike, and
//! every output writes the canonical name.

use std::path::Path;

use obscura::calibrate::lens::parse_model;
use obscura::scene::parse_scene;
use obscura_core::camera::distortion::LensModel;

const WIDE_FISHEYE: &str = include_str!("../../calib-data/scenes/wide-fisheye.toml");

#[test]
fn a_scene_may_name_the_fisheye_model_by_its_alias() {
    let canonical = parse_scene(WIDE_FISHEYE, Path::new("wide-fisheye.toml")).unwrap();
    let text = WIDE_FISHEYE.replace("model = \"kannala_brandt4\"", "model = \"kb4\"");
    assert_ne!(text, WIDE_FISHEYE, "the scene names the model as expected");
    let alias = parse_scene(&text, Path::new("wide-fisheye.toml")).expect("kb4 is accepted");
    assert!(alias == canonical, "the alias means the same scene");
}

#[test]
fn the_command_line_accepts_every_name_of_the_table() {
    for m in LensModel::ALL.into_iter().filter(|m| m.n_distortion() > 0) {
        for name in std::iter::once(m.name())
            .chain(m.aliases().iter().copied())
            .chain(m.mrcal_name())
        {
            assert_eq!(parse_model(name).unwrap(), m, "{name}");
        }
    }
    let err = parse_model("fisheye").unwrap_err().to_string();
    assert!(err.contains("kannala_brandt4 (or kb4)"), "{err}");
}
