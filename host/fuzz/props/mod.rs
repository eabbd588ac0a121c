//! The property each fuzz target of the parsers checks on one input, shared by the libFuzzer
//! targets (`fuzz_targets/*.rs`, bounded runs: `host/fuzz/run-bounded.sh SECONDS`) and by the
//! corpus replay of the test suite (`host/tests/fuzz_corpus_replay.rs`, every committed input
//! of `corpus/` and `seeds/` in every `cargo test`). Each function panics exactly when the
//! input is a finding.

use obscura::detect::BoardSize;

/// Obscura's camera JSON: any bytes give a camera or an error; a camera round-trips.
pub(crate) fn camera_json(data: &[u8]) {
    use obscura::formats::camera_json::{parse_camera, to_json};
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_camera(text)
    {
        assert_eq!(
            parse_camera(&to_json(&cam)).ok().as_ref(),
            Some(&cam),
            "camera round trip"
        );
    }
}

/// mrcal .cameramodel: any bytes give a camera or an error; a camera round-trips through
/// the writer.
pub(crate) fn cameramodel(data: &[u8]) {
    use obscura::formats::cameramodel::{parse_cameramodel, to_cameramodel};
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_cameramodel(text, "fuzz.cameramodel".as_ref())
        && let Ok(written) = to_cameramodel(&cam)
    {
        let again = parse_cameramodel(&written, "again.cameramodel".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&cam), ".cameramodel round trip");
    }
}

/// corners.json: any bytes give a corners file or a `CornersJsonError`; a file that parses
/// writes back to text that parses to the same value.
pub(crate) fn corners_json(data: &[u8]) {
    use obscura::formats::corners_json::{parse_corners, to_json};
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(file) = parse_corners(text, "fuzz.json".as_ref())
    {
        let again = parse_corners(&to_json(&file), "again.json".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&file), "corners.json round trip");
    }
}

/// corners.vnl: any bytes (and any board from the first two bytes) give corners or an error.
pub(crate) fn corners_vnl(data: &[u8]) {
    use obscura::formats::corners_vnl::parse_vnl;
    let (board, rest) = match data {
        [w, h, rest @ ..] => (
            BoardSize::new(usize::from(*w % 12), usize::from(*h % 12)).ok(),
            rest,
        ),
        _ => (None, data),
    };
    let board = board.unwrap_or_else(|| BoardSize::new(9, 6).expect("9x6 is a board"));
    if let Ok(text) = std::str::from_utf8(rest)
        && let Ok(file) = parse_vnl(text, "fuzz.vnl".as_ref(), board)
    {
        for img in &file.images {
            if let Some(c) = &img.corners {
                assert_eq!(c.len(), board.corner_count());
            }
        }
    }
}

/// Image decoding (PNG, JPEG, PGM): any bytes give a grey image within the size limit or an
/// error; never a panic or an allocation past the limit.
pub(crate) fn image_decode(data: &[u8]) {
    use obscura::imageio::{MAX_PIXELS, decode_grey};
    if let Ok(img) = decode_grey(data) {
        let px = img.image.width().checked_mul(img.image.height());
        assert!(
            px.and_then(|p| u64::try_from(p).ok())
                .is_some_and(|p| p <= MAX_PIXELS)
        );
    }
}

/// OpenCV YAML camera files: any bytes give a camera or an error; a camera round-trips
/// through the writer.
pub(crate) fn opencv_yaml(data: &[u8]) {
    use obscura::formats::opencv_yaml::{parse_opencv_yaml, to_yaml};
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_opencv_yaml(text, "fuzz.yaml".as_ref())
    {
        let again = parse_opencv_yaml(&to_yaml(&cam), "again.yaml".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&cam), "OpenCV YAML round trip");
    }
}

/// Scene TOML: any bytes give a scene or a `SceneError`, never a panic or a hang.
pub(crate) fn scene_toml(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = obscura::scene::parse_scene(text, "fuzz.toml".as_ref());
    }
}

/// A fuzz target's property: panics exactly on a finding.
pub(crate) type Property = fn(&[u8]);

/// Every target: (name, property), in the order `run-bounded.sh` runs them.
pub(crate) const TARGETS: [(&str, Property); 7] = [
    ("scene_toml", scene_toml),
    ("corners_json", corners_json),
    ("camera_json", camera_json),
    ("opencv_yaml", opencv_yaml),
    ("cameramodel", cameramodel),
    ("corners_vnl", corners_vnl),
    ("image_decode", image_decode),
];
