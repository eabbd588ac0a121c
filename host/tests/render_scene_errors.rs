//! Bad scenes get a clear error naming the file, the field and the problem — never a panic,
//! never an empty image set.

mod render_support;

use obscura::random::SplitMix64;
use std::path::Path;

use obscura::scene::{SceneErrorKind, parse_scene};
use render_support::{BUNDLED, MATTE, bundled, small_scene};

fn base() -> String {
    small_scene("", MATTE, "")
}

/// Parses `text`, expecting an error of `kind` at `field` whose message contains `needle`.
fn expect_error(text: &str, kind: SceneErrorKind, field: &str, needle: &str) {
    match parse_scene(text, Path::new("bad.toml")) {
        Ok(_) => panic!("accepted a bad scene (expected {kind:?} at {field}):\n{text}"),
        Err(e) => {
            let msg = e.to_string();
            assert_eq!(e.kind, kind, "{msg}");
            assert_eq!(e.field, field, "{msg}");
            assert!(msg.starts_with("bad.toml"), "{msg}");
            assert!(msg.contains(needle), "{msg:?} does not mention {needle:?}");
        }
    }
}

#[test]
fn the_base_scene_is_valid() {
    assert!(parse_scene(&base(), Path::new("ok.toml")).is_ok());
}

#[test]
fn unknown_keys_are_named() {
    let text = base().replace("fx = 400.0", "fx = 400.0\nfocal = 3.0");
    expect_error(
        &text,
        SceneErrorKind::UnknownField,
        "camera.focal",
        "unknown field `focal`",
    );
    let text = base().replace("margin = 0.02", "margin = 0.02\ncolor = \"red\"");
    expect_error(
        &text,
        SceneErrorKind::UnknownField,
        "board.color",
        "unknown field",
    );
    let text = format!("{}\n[extra]\nx = 1\n", base());
    expect_error(
        &text,
        SceneErrorKind::UnknownField,
        "extra",
        "unknown field `extra`",
    );
}

#[test]
fn missing_values_are_named() {
    let text = base().replace("fy = 400.0\n", "");
    expect_error(
        &text,
        SceneErrorKind::MissingField,
        "camera.fy",
        "missing field `fy`",
    );
    let text = base().replace("square_size = 0.03\n", "");
    expect_error(
        &text,
        SceneErrorKind::MissingField,
        "board.square_size",
        "missing field",
    );
    let text = base().replace("rvec = [0.0, 0.0, 0.0]\n", "");
    expect_error(
        &text,
        SceneErrorKind::MissingField,
        "views.pose[0].rvec",
        "missing field `rvec`",
    );
    let i = base().find("[[views.pose]]").expect("views");
    expect_error(
        &base()[..i],
        SceneErrorKind::MissingField,
        "views",
        "missing field `views`",
    );
}

#[test]
fn wrong_types_are_named_with_their_position() {
    let text = base().replace("fx = 400.0", "fx = \"wide\"");
    match parse_scene(&text, Path::new("bad.toml")) {
        Err(e) => {
            assert_eq!(e.kind, SceneErrorKind::WrongType);
            assert_eq!(e.field, "camera.fx");
            assert_eq!(e.position.map(|p| p.0), Some(4), "{e}");
            assert!(e.to_string().starts_with("bad.toml:4:"), "{e}");
        }
        Ok(_) => panic!("accepted a string focal length"),
    }
    let text = base().replace("inner_corners = [7, 5]", "inner_corners = [7, 5, 3]");
    expect_error(
        &text,
        SceneErrorKind::WrongType,
        "board.inner_corners",
        "invalid length",
    );
    let text = base().replace(
        "model = \"pinhole\"",
        "model = \"pinhole\"\ncolour = \"sepia\"",
    );
    expect_error(
        &text,
        SceneErrorKind::WrongType,
        "camera.colour",
        "unknown variant `sepia`",
    );
    let text = base().replace("dark = { diffuse = 0.1 }", "dark = { diffuse = \"black\" }");
    expect_error(
        &text,
        SceneErrorKind::WrongType,
        "board.dark.diffuse",
        "a number or an [r, g, b] array",
    );
}

#[test]
fn syntax_errors_give_a_line() {
    let text = base().replace("fx = 400.0", "fx = = 400.0");
    match parse_scene(&text, Path::new("bad.toml")) {
        Err(e) => {
            assert_eq!(e.kind, SceneErrorKind::Syntax, "{e}");
            assert_eq!(e.position.map(|p| p.0), Some(4), "{e}");
        }
        Ok(_) => panic!("accepted bad TOML"),
    }
}

#[test]
fn out_of_range_values_are_named() {
    let cases: &[(&str, &str, &str, &str)] = &[
        ("fx = 400.0", "fx = -400.0", "camera.fx", "must be positive"),
        ("fy = 400.0", "fy = nan", "camera.fy", "must be positive"),
        ("cx = 159.5", "cx = inf", "camera.cx", "must be finite"),
        (
            "image_size = [320, 240]",
            "image_size = [320, 0]",
            "camera.image_size[1]",
            "at least 8",
        ),
        (
            "model = \"pinhole\"",
            "model = \"opencv6\"",
            "camera.model",
            "unknown lens model \"opencv6\"",
        ),
        (
            "model = \"pinhole\"",
            "model = \"opencv5\"\ndistortion = [0.1]",
            "camera.distortion",
            "has 5 coefficients, got 1",
        ),
        (
            "model = \"pinhole\"",
            "model = \"pinhole\"\nbit_depth = 12",
            "camera.bit_depth",
            "8 or 16",
        ),
        (
            "model = \"pinhole\"",
            "model = \"pinhole\"\nexposure = 0.0",
            "camera.exposure",
            "positive",
        ),
        (
            "square_size = 0.03",
            "square_size = -0.03",
            "board.square_size",
            "positive",
        ),
        ("margin = 0.02", "margin = -0.01", "board.margin", "≥ 0"),
        (
            "inner_corners = [7, 5]",
            "inner_corners = [1, 5]",
            "board.inner_corners",
            "",
        ),
        (
            "inner_corners = [7, 5]",
            "inner_corners = [-7, 5]",
            "board.inner_corners",
            "positive integers",
        ),
        (
            "dark = { diffuse = 0.1 }",
            "dark = { diffuse = 1.5 }",
            "board.dark.diffuse",
            "[0, 1]",
        ),
        (
            "dark = { diffuse = 0.1 }",
            "dark = { diffuse = 0.1, exponent = -2.0 }",
            "board.dark.exponent",
            "≥ 0",
        ),
        (
            "dark = { diffuse = 0.1 }",
            "dark = { diffuse = [0.1, 0.1, 0.1] }",
            "board.dark.diffuse",
            "needs camera.colour = \"rgb\"",
        ),
        (
            "margin = 0.02",
            "margin = 0.02\nbow = 0.05",
            "board.bow",
            "not a slight bow",
        ),
        (
            "radiance = 0.2",
            "radiance = -0.2",
            "background.radiance",
            "≥ 0",
        ),
    ];
    for &(from, to, field, needle) in cases {
        let text = base().replace(from, to);
        assert_ne!(text, base(), "{from} not in the base scene");
        expect_error(&text, SceneErrorKind::InvalidValue, field, needle);
    }
}

#[test]
fn focus_distance_shorter_than_the_focal_length_is_refused() {
    // fx·pitch = 400 px × 1 mm = 0.4 m; focusing at 0.3 m is impossible.
    let text = small_scene(
        "[camera.lens]\npixel_pitch = 1.0e-3\nf_number = 2.0\nfocus_distance = 0.3",
        MATTE,
        "",
    );
    expect_error(
        &text,
        SceneErrorKind::InvalidValue,
        "camera.lens.focus_distance",
        "not longer than the focal length",
    );
    let text = small_scene(
        "[camera.lens]\npixel_pitch = 5.0e-6\nf_number = 0.0\nfocus_distance = 0.3",
        MATTE,
        "",
    );
    expect_error(
        &text,
        SceneErrorKind::InvalidValue,
        "camera.lens.f_number",
        "positive",
    );
}

#[test]
fn a_view_without_the_board_is_named() {
    let mut text = base();
    for k in 1..9 {
        let t = if k == 7 {
            "tvec = [5.0, 0.0, 0.5]"
        } else {
            "tvec = [-0.09, -0.06, 0.5]"
        };
        text.push_str(&format!("\n[[views.pose]]\nrvec = [0.0, 0.0, 0.0]\n{t}\n"));
    }
    expect_error(
        &text,
        SceneErrorKind::NotVisible,
        "views.pose[7]",
        "board not visible in view 7",
    );
    // Behind the camera.
    let text = base().replace("tvec = [-0.09, -0.06, 0.5]", "tvec = [-0.09, -0.06, -0.5]");
    expect_error(
        &text,
        SceneErrorKind::NotVisible,
        "views.pose[0]",
        "board not visible in view 0",
    );
    // Seen from the back (turned half a turn about its vertical axis).
    let text = base().replace("rvec = [0.0, 0.0, 0.0]", "rvec = [0.0, 3.1, 0.0]");
    expect_error(
        &text,
        SceneErrorKind::NotVisible,
        "views.pose[0]",
        "back of the board",
    );
}

#[test]
fn view_sets_must_be_one_form_and_not_empty() {
    let generator =
        "\n[views.generate]\ncount = 3\ndistance = [0.5, 0.6]\ntilt_deg = [0.0, 10.0]\n";
    let both = format!("{}{generator}", base());
    expect_error(&both, SceneErrorKind::InvalidValue, "views", "not both");
    let i = base().find("[[views.pose]]").expect("views");
    let empty = format!("{}[views]\n", &base()[..i]);
    expect_error(&empty, SceneErrorKind::MissingField, "views", "no views");
    let empty_list = format!("{}[views]\npose = []\n", &base()[..i]);
    expect_error(
        &empty_list,
        SceneErrorKind::MissingField,
        "views.pose",
        "renders nothing",
    );
    let zero = format!(
        "{}{}",
        &base()[..i],
        generator.replace("count = 3", "count = 0")
    );
    expect_error(
        &zero,
        SceneErrorKind::InvalidValue,
        "views.generate.count",
        "≥ 1",
    );
    let bad_range = format!(
        "{}{}",
        &base()[..i],
        generator.replace("distance = [0.5, 0.6]", "distance = [0.6, 0.5]")
    );
    expect_error(
        &bad_range,
        SceneErrorKind::InvalidValue,
        "views.generate.distance",
        "max ≥ min",
    );
    let steep = format!(
        "{}{}",
        &base()[..i],
        generator.replace("tilt_deg = [0.0, 10.0]", "tilt_deg = [0.0, 89.0]")
    );
    expect_error(
        &steep,
        SceneErrorKind::InvalidValue,
        "views.generate.tilt_deg[1]",
        "at most 85",
    );
}

#[test]
fn a_board_that_cannot_fit_is_refused_by_the_generator() {
    let i = base().find("[[views.pose]]").expect("views");
    let text = format!(
        "{}[views.generate]\ncount = 4\ndistance = [0.05, 0.06]\ntilt_deg = [0.0, 10.0]\n",
        &base()[..i]
    );
    expect_error(
        &text,
        SceneErrorKind::Unplaceable,
        "views.generate",
        "do not fit",
    );
}

#[test]
fn the_resource_guard_refuses_absurd_scenes_before_allocating() {
    let huge = base().replace("image_size = [320, 240]", "image_size = [100000, 100000]");
    expect_error(
        &huge,
        SceneErrorKind::TooLarge,
        "camera.image_size[0]",
        "limit of 16384",
    );
    let big = base().replace("image_size = [320, 240]", "image_size = [16000, 16000]");
    expect_error(
        &big,
        SceneErrorKind::TooLarge,
        "camera.image_size",
        "limit of 40000000",
    );
    let i = base().find("[[views.pose]]").expect("views");
    let many = format!(
        "{}[views.generate]\ncount = 1000000\ndistance = [0.5, 0.6]\ntilt_deg = [0.0, 10.0]\n",
        &base()[..i]
    );
    expect_error(
        &many,
        SceneErrorKind::TooLarge,
        "views.generate.count",
        "limit of 1000",
    );
    let mut lights = String::from("[lights]\n");
    for _ in 0..9 {
        lights.push_str("[[lights.point]]\nposition = [0.0, 0.0, 0.0]\nintensity = 0.1\n");
    }
    let text = small_scene("", MATTE, &lights);
    expect_error(&text, SceneErrorKind::TooLarge, "lights", "at most 8");
}

#[test]
fn unreadable_files_are_io_errors() {
    let e = obscura::scene::load_scene(Path::new("/nonexistent/scene.toml")).expect_err("no file");
    assert_eq!(e.kind, SceneErrorKind::Io);
    assert!(
        e.to_string()
            .starts_with("/nonexistent/scene.toml: cannot read"),
        "{e}"
    );
}

/// A uniform index in 0..n (0 for n = 0) from the workspace's seeded generator.
fn below(rng: &mut SplitMix64, n: usize) -> usize {
    (rng.next_u64() % n.max(1) as u64) as usize
}

#[test]
fn garbage_never_panics() {
    let mut rng = SplitMix64::new(42);
    // Random bytes.
    for _ in 0..300 {
        let len = below(&mut rng, 400);
        let bytes: Vec<u8> = (0..len).map(|_| (rng.next_u64() >> 56) as u8).collect();
        let text = String::from_utf8_lossy(&bytes);
        assert!(parse_scene(&text, Path::new("fuzz.toml")).is_err());
    }
    // Mutations of valid scenes: deleted spans, duplicated lines, numbers replaced by extreme
    // values. Each either parses into a checked scene or gives an error; never a panic.
    let extremes = [
        "0", "-0.0", "1e308", "-1e308", "nan", "inf", "-inf", "1e-320", "-1", "3", "\"x\"", "[]",
        "[1, 2]", "true",
    ];
    let mut sources = vec![
        base(),
        small_scene(
            "bit_depth = 16\ncolour = \"rgb\"",
            MATTE,
            "[lights]\nambient = 0.5\n[[lights.point]]\nposition = [0.1, 0.0, 0.0]\nintensity = 0.3",
        ),
    ];
    for name in ["default", "defocus", "glare"] {
        sources.push(std::fs::read_to_string(bundled(name)).expect("bundled"));
    }
    let mut accepted = 0;
    for _ in 0..400 {
        let src = &sources[below(&mut rng, sources.len())];
        let mut text = src.clone();
        match below(&mut rng, 3) {
            0 => {
                let a = below(&mut rng, text.len());
                let b = (a + below(&mut rng, 40)).min(text.len());
                if text.is_char_boundary(a) && text.is_char_boundary(b) {
                    text.replace_range(a..b, "");
                }
            }
            1 => {
                let lines: Vec<&str> = text.lines().collect();
                let l = lines[below(&mut rng, lines.len())].to_owned();
                text.push('\n');
                text.push_str(&l);
            }
            _ => {
                // Replace one number (a run of digits, dots, signs, e).
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|(i, c)| {
                        c.is_ascii_digit()
                            && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric())
                    })
                    .map(|(i, _)| i)
                    .collect();
                if let Some(&a) = starts.get(below(&mut rng, starts.len())) {
                    let len = text[a..]
                        .find(|c: char| {
                            !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+')
                        })
                        .unwrap_or(0);
                    text.replace_range(a..a + len, extremes[below(&mut rng, extremes.len())]);
                }
            }
        }
        if let Ok(scene) = parse_scene(&text, Path::new("fuzz.toml")) {
            accepted += 1;
            assert!(
                !scene.views.is_empty(),
                "a scene was accepted with no views"
            );
        }
    }
    assert!(
        accepted > 0,
        "no mutation survived (the mutations are too destructive to test much)"
    );
}

#[test]
fn bundled_scenes_are_valid() {
    for name in BUNDLED {
        let s = obscura::scene::load_scene(&bundled(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(!s.views.is_empty());
    }
}
