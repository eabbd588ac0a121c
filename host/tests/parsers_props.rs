//! Property tests of every parser of the `obscura` package: a valid file mutated in any way —
//! truncated, bytes flipped, lines dropped or repeated, a number replaced by a huge, tiny,
//! non-finite or ill-typed value — is either read (and then writes back to a file that reads
//! to the same value) or rejected with an error that names the file; never a panic.
//!
//! The same parsers are fuzzed by `host/fuzz` (coverage-guided, run by `run-bounded.sh`);
//! these tests run in a plain `cargo test`.

mod support;

use std::path::Path;

use obscura::detect::{BoardCorners, BoardIndex, BoardSize, Corner, NotFound, RefineStatus};
use obscura::formats::camera_json::{self, CameraFile};
use obscura::formats::cameramodel::parse_cameramodel;
use obscura::formats::cameramodel::to_cameramodel;
use obscura::formats::corners_json::{
    ABSENT_RESIDUAL, ABSENT_SIGMA_PX, ABSENT_STATUS, CornersFile, ImageEntry, parse_corners,
    to_json,
};
use obscura::formats::corners_vnl::{parse_vnl, to_vnl};
use obscura::formats::opencv_yaml::parse_opencv_yaml;
use obscura::formats::opencv_yaml::to_yaml;
use obscura::scene::parse_scene;
use obscura_core::camera::distortion::LensModel;
use proptest::prelude::*;
use proptest::sample::Index;

/// Values that break naive parsers: huge, tiny, non-finite, negative, wrong types.
const NASTY: &[&str] = &[
    "1e308",
    "1e999",
    "-1e999",
    "1e-320",
    "-0",
    "0",
    "-1",
    "NaN",
    "nan",
    "inf",
    "-inf",
    ".nan",
    ".inf",
    "18446744073709551616",
    "99999999999999999999999999999",
    "4294967297",
    "\"text\"",
    "'text'",
    "true",
    "null",
    "None",
    "[]",
    "{}",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
    "-",
    "",
];

/// One edit of a file.
#[derive(Clone, Debug)]
enum Mutation {
    /// Cut the file at a byte.
    Truncate(Index),
    /// Replace a byte.
    Flip(Index, u8),
    /// Remove a run of bytes.
    Delete(Index, usize),
    /// Replace the n-th number of the file by a nasty value.
    Number(Index, usize),
    /// Drop a line.
    DropLine(Index),
    /// Repeat a line.
    RepeatLine(Index),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<Index>().prop_map(Mutation::Truncate),
        (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (any::<Index>(), 1usize..64).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (any::<Index>(), 0..NASTY.len()).prop_map(|(i, k)| Mutation::Number(i, k)),
        (any::<Index>(), 0..NASTY.len()).prop_map(|(i, k)| Mutation::Number(i, k)),
        any::<Index>().prop_map(Mutation::DropLine),
        any::<Index>().prop_map(Mutation::RepeatLine),
    ]
}

/// Byte ranges of the numbers in `text` (a digit, or `-`/`.` before a digit, and what follows).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'.') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let prev_ok = i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && prev_ok {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &str, muts: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in muts {
        if bytes.is_empty() {
            break;
        }
        match m {
            Mutation::Truncate(i) => bytes.truncate(i.index(bytes.len())),
            Mutation::Flip(i, v) => {
                let k = i.index(bytes.len());
                bytes[k] = *v;
            }
            Mutation::Delete(i, n) => {
                let k = i.index(bytes.len());
                let end = (k + n).min(bytes.len());
                bytes.drain(k..end);
            }
            Mutation::Number(i, k) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let nums = numbers(&s);
                if !nums.is_empty() {
                    let (a, b) = nums[i.index(nums.len())];
                    bytes = format!("{}{}{}", &s[..a], NASTY[*k], &s[b..]).into_bytes();
                }
            }
            Mutation::DropLine(i) | Mutation::RepeatLine(i) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<&str> = s.split_inclusive('\n').collect();
                let k = i.index(lines.len());
                if matches!(m, Mutation::DropLine(_)) {
                    lines.remove(k);
                } else {
                    lines.insert(k, lines[k]);
                }
                bytes = lines.concat().into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec(mutation(), 1..4)
}

fn read(rel: &str) -> String {
    let p = support::workspace().join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn camera() -> CameraFile {
    CameraFile {
        model: LensModel::OpenCv5,
        image_size: [640, 480],
        pinhole: [537.8, 537.2, 327.2, 249.1, 0.0],
        distortion: vec![-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597],
        stddev: Some((
            [0.5, 0.5, 0.4, 0.3, 0.0],
            vec![1e-3, 4e-3, 1e-4, 1e-4, 5e-3],
        )),
        rms_px: Some(0.1586),
    }
}

fn board() -> BoardSize {
    BoardSize::new(9, 6).unwrap()
}

/// An error message must start with the file name (the brief: name the file, the field, the
/// problem).
fn names_file(msg: &str, file: &str) -> Result<(), TestCaseError> {
    prop_assert!(msg.starts_with(file), "error does not name {file}: {msg}");
    prop_assert!(msg.len() > file.len() + 2, "error without a problem: {msg}");
    Ok(())
}

/// The status names of `corners.json`.
const STATUS_NAMES: &[&str] = &[
    "ok",
    "asymmetric",
    "saturated",
    "near_border",
    "low_contrast",
    "not_converged",
];

/// Image size of the generated corners files.
const SIZE: [usize; 2] = [640, 480];

/// One generated board: which of the W·H corners are present (at least one), and for each a
/// position in `[0, size − 0.5]` (non-negative, so that a `corners.vnl` row of it is a
/// detection), σ, residual and status.
fn board_entry(
    board: BoardSize,
) -> impl Strategy<Value = Result<Vec<(BoardIndex, Corner)>, NotFound>> {
    let n = board.corner_count();
    let corner = (
        0.0..=(SIZE[0] as f64 - 0.5),
        0.0..=(SIZE[1] as f64 - 0.5),
        0.0..2.0f64,
        0.0..1.0f64,
        0..STATUS_NAMES.len(),
    );
    prop_oneof![
        1 => Just(Err(NotFound::NoBoard)),
        6 => (prop::collection::vec(any::<bool>(), n), prop::collection::vec(corner, n)).prop_map(
            move |(keep, corners)| {
                let mut out: Vec<(BoardIndex, Corner)> = keep
                    .iter()
                    .zip(corners)
                    .enumerate()
                    .filter(|(_, (k, _))| **k)
                    .map(|(i, (_, (x, y, sigma, residual, st)))| {
                        (
                            BoardIndex { row: i / board.cols(), col: i % board.cols() },
                            Corner {
                                position: [x, y],
                                sigma,
                                residual,
                                status: RefineStatus::from_name(STATUS_NAMES[st]).unwrap(),
                            },
                        )
                    })
                    .collect();
                if out.is_empty() {
                    out.push((
                        BoardIndex { row: 0, col: 0 },
                        Corner { position: [1.0, 2.0], sigma: 0.1, residual: 0.0, status: RefineStatus::Converged },
                    ));
                }
                Ok(out)
            }
        ),
    ]
}

/// A corners file of full and partial boards on a board of 2–6 × 2–5 corners.
fn corners_file() -> impl Strategy<Value = CornersFile> {
    (2usize..=6, 2usize..=5)
        .prop_flat_map(|(w, h)| {
            let board = BoardSize::new(w, h).unwrap();
            (Just(board), prop::collection::vec(board_entry(board), 1..5))
        })
        .prop_map(|(board, entries)| CornersFile {
            board,
            images: entries
                .into_iter()
                .enumerate()
                .map(|(k, e)| ImageEntry {
                    image: format!("view_{k:03}.png"),
                    image_size: Some(SIZE),
                    outcome: e.map(|c| BoardCorners::labelled(board, c).unwrap()),
                })
                .collect(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn partial_boards_round_trip_through_corners_json(file in corners_file()) {
        let text = to_json(&file);
        let back = parse_corners(&text, Path::new("p.json"));
        prop_assert_eq!(back.as_ref().ok(), Some(&file), "{:?}\n{}", back.as_ref().err(), text);
        for e in &file.images {
            if let Ok(b) = &e.outcome {
                // "partial" is written exactly for partial boards.
                let block = text.split(&format!("\"{}\"", e.image)).nth(1).unwrap_or("");
                let block = block.split("\"image\"").next().unwrap_or("");
                prop_assert_eq!(block.contains("\"partial\": true"), !b.is_full());
            }
        }
    }

    #[test]
    fn partial_boards_round_trip_through_corners_vnl(file in corners_file()) {
        let text = to_vnl(&file).unwrap();
        let n = file.board.corner_count();
        let rows = text.lines().skip(1).count();
        let expected_rows: usize = file.images.iter().map(|e| if e.outcome.is_ok() { n } else { 1 }).sum();
        prop_assert_eq!(rows, expected_rows);
        let back = parse_vnl(&text, Path::new("p.vnl"), file.board)
            .unwrap()
            .to_corners_file(file.board, Some(SIZE));
        prop_assert_eq!(back.images.len(), file.images.len());
        for (a, b) in file.images.iter().zip(&back.images) {
            prop_assert_eq!(&a.image, &b.image);
            match (&a.outcome, &b.outcome) {
                (Ok(x), Ok(y)) => {
                    // Positions and indices exactly; a vnlog has no σ, residual or status.
                    prop_assert_eq!(&x.indices, &y.indices);
                    for (p, q) in x.corners.iter().zip(&y.corners) {
                        prop_assert_eq!(p.position, q.position);
                        prop_assert_eq!((q.sigma, q.residual, q.status), (ABSENT_SIGMA_PX, ABSENT_RESIDUAL, ABSENT_STATUS));
                    }
                }
                (Err(_), Err(NotFound::NoBoard)) => {}
                (x, y) => prop_assert!(false, "{:?} read back as {:?}", x, y),
            }
        }
    }

    #[test]
    fn partial_corners_json_mutated(file in corners_file(), muts in mutations()) {
        let text = apply(&to_json(&file), &muts);
        match parse_corners(&text, Path::new("c.json")) {
            Ok(f) => {
                for e in &f.images {
                    if let Ok(b) = &e.outcome {
                        prop_assert_eq!(b.corners.len(), b.indices.len());
                        prop_assert!(b.indices.windows(2).all(|w| w[0] < w[1]));
                        prop_assert!(b.indices.iter().all(|k| k.row < f.board.rows() && k.col < f.board.cols()));
                    }
                }
                prop_assert_eq!(parse_corners(&to_json(&f), Path::new("again")).ok(), Some(f));
            }
            Err(e) => names_file(&e.to_string(), "c.json")?,
        }
    }

    #[test]
    fn scene_toml_mutated(muts in mutations()) {
        let text = apply(&read("calib-data/scenes/default.toml"), &muts);
        if let Err(e) = parse_scene(&text, Path::new("s.toml")) {
            names_file(&e.to_string(), "s.toml")?;
        }
    }

    #[test]
    fn corners_json_mutated(muts in mutations()) {
        let text = apply(&read("calib-data/calibrate/right_corners.json"), &muts);
        match parse_corners(&text, Path::new("c.json")) {
            Ok(f) => prop_assert_eq!(parse_corners(&to_json(&f), Path::new("again")).ok(), Some(f)),
            Err(e) => names_file(&e.to_string(), "c.json")?,
        }
    }

    #[test]
    fn camera_json_mutated(muts in mutations()) {
        let text = apply(&camera_json::to_json(&camera()), &muts);
        match camera_json::parse_camera(&text) {
            Ok(c) => prop_assert_eq!(camera_json::parse_camera(&camera_json::to_json(&c)).ok(), Some(c)),
            // The camera parser has no file name (callers add it); it names the field.
            Err(e) => prop_assert!(e.to_string().starts_with("camera file: "), "{}", e),
        }
    }

    #[test]
    fn opencv_yaml_mutated(muts in mutations(), reference in any::<bool>()) {
        let valid = if reference { read("calib-data/io/opencv_opencv5.yaml") } else { to_yaml(&camera()) };
        let text = apply(&valid, &muts);
        match parse_opencv_yaml(&text, Path::new("k.yaml")) {
            Ok(c) => prop_assert_eq!(parse_opencv_yaml(&to_yaml(&c), Path::new("again")).ok(), Some(c)),
            Err(e) => names_file(&e.to_string(), "k.yaml")?,
        }
    }

    #[test]
    fn cameramodel_mutated(muts in mutations(), reference in any::<bool>()) {
        let valid = if reference {
            read("calib-data/io/mrcal_opencv8.cameramodel")
        } else {
            to_cameramodel(&camera()).unwrap()
        };
        let text = apply(&valid, &muts);
        match parse_cameramodel(&text, Path::new("m.cameramodel")) {
            Ok(c) => {
                if let Ok(w) = to_cameramodel(&c) {
                    prop_assert_eq!(parse_cameramodel(&w, Path::new("again")).ok(), Some(c));
                }
            }
            Err(e) => names_file(&e.to_string(), "m.cameramodel")?,
        }
    }

    #[test]
    fn corners_vnl_mutated(muts in mutations()) {
        let file = parse_corners(&read("calib-data/calibrate/right_corners.json"), Path::new("c")).unwrap();
        let text = apply(&to_vnl(&file).unwrap(), &muts);
        match parse_vnl(&text, Path::new("c.vnl"), board()) {
            Ok(v) => {
                for img in &v.images {
                    if let Some(c) = &img.corners {
                        prop_assert_eq!(c.len(), 54);
                    }
                }
            }
            Err(e) => names_file(&e.to_string(), "c.vnl")?,
        }
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,300}") {
        let p = Path::new("x");
        let _ = parse_scene(&text, p);
        let _ = parse_corners(&text, p);
        let _ = camera_json::parse_camera(&text);
        let _ = parse_opencv_yaml(&text, p);
        let _ = parse_cameramodel(&text, p);
        let _ = parse_vnl(&text, p, board());
    }

    #[test]
    fn image_bytes_mutated(muts in mutations(), kind in 0..6usize) {
        let img = obscura::imageio::ImageF32::from_fn(24, 16, |x, y| ((x / 4 + y / 4) % 2) as f32);
        let other = |format: image::ImageFormat| {
            let grey = image::GrayImage::from_fn(24, 16, |x, y| image::Luma([((x / 4 + y / 4) % 2 * 255) as u8]));
            let mut out = std::io::Cursor::new(Vec::new());
            image::DynamicImage::ImageLuma8(grey).write_to(&mut out, format).unwrap();
            out.into_inner()
        };
        let bytes = match kind {
            0 => obscura::imageio::encode_png(&img, obscura::imageio::PngDepth::Sixteen).unwrap(),
            1 => std::fs::read(support::workspace().join("calib-data/photos/opencv-right/right01.jpg")).unwrap(),
            2 => other(image::ImageFormat::Tiff),
            3 => other(image::ImageFormat::Bmp),
            4 => std::fs::read(support::workspace().join("calib-data/imageio/board-16bit.pgm")).unwrap(),
            _ => std::fs::read(support::workspace().join("calib-data/imageio/board.pbm")).unwrap(),
        };
        // Images are binary: only the byte-level edits apply.
        let mut b = bytes;
        for m in &muts {
            if b.is_empty() {
                break;
            }
            match m {
                Mutation::Truncate(i) => b.truncate(i.index(b.len())),
                Mutation::Flip(i, v) => {
                    let k = i.index(b.len());
                    b[k] = *v;
                }
                Mutation::Delete(i, n) => {
                    let k = i.index(b.len());
                    let e = (k + n).min(b.len());
                    b.drain(k..e);
                }
                // A header field set to all ones: absurd dimensions, lengths and counts.
                Mutation::Number(i, _) => {
                    let k = i.index(b.len().min(64));
                    b[k] = 0xff;
                }
                Mutation::DropLine(_) | Mutation::RepeatLine(_) => {}
            }
        }
        if let Ok(img) = obscura::imageio::decode_grey(&b) {
            prop_assert!(img.image.width() > 0 && img.image.height() > 0);
        }
    }
}

/// The readers on the files the reference tools wrote (calib-data/io/make_reference_files.py):
/// the numbers mrcal and OpenCV wrote are read exactly.
#[test]
fn reference_files_read_exactly() {
    let dir = support::workspace().join("calib-data/io");
    let k = [537.8123, 537.2514, 327.2156, 249.1087, 0.0];
    let d5 = vec![-0.2961, 0.1432, -5.9e-4, 4.5e-4, -0.0597];
    let y =
        obscura::formats::opencv_yaml::read_opencv_yaml(&dir.join("opencv_opencv5.yaml")).unwrap();
    assert_eq!(
        (y.model, y.image_size, y.pinhole),
        (LensModel::OpenCv5, [640, 480], k)
    );
    for (a, b) in y.distortion.iter().zip(&d5) {
        assert!((a - b).abs() <= 1e-15 * b.abs().max(1.0), "{a} vs {b}");
    }
    assert_eq!(y.rms_px, Some(0.1586));
    let m = obscura::formats::cameramodel::read_cameramodel(&dir.join("mrcal_opencv5.cameramodel"))
        .unwrap();
    assert_eq!(
        (m.model, m.image_size, m.pinhole, m.distortion),
        (LensModel::OpenCv5, [640, 480], k, d5)
    );
    let m8 =
        obscura::formats::cameramodel::read_cameramodel(&dir.join("mrcal_opencv8.cameramodel"))
            .unwrap();
    assert_eq!(m8.model, LensModel::OpenCv8);
    assert_eq!(m8.distortion.len(), 8);
}

/// Specific bad files give the documented message: file, line, field, problem.
#[test]
fn readers_name_file_line_and_field() {
    let p = Path::new("cam.yaml");
    let yaml = to_yaml(&camera());
    let e =
        parse_opencv_yaml(&yaml.replace("image_width: 640", "image_width: -640"), p).unwrap_err();
    assert_eq!(
        e.to_string(),
        "cam.yaml:3: image_width: expected a positive integer, found \"-640\""
    );
    let e = parse_opencv_yaml(&yaml.replace("   dt: d\n", ""), p).unwrap_err();
    assert!(
        e.to_string()
            .contains("camera_matrix: matrix field dt missing"),
        "{e}"
    );
    let e = parse_opencv_yaml(&format!("{yaml}image_width: 3\n"), p).unwrap_err();
    assert!(
        e.to_string()
            .contains("image_width: given twice (first on line 3)"),
        "{e}"
    );

    let m = Path::new("m.cameramodel");
    let model = to_cameramodel(&camera()).unwrap();
    let e = parse_cameramodel(&model.replace("OPENCV5", "SPLINED_STEREOGRAPHIC"), m).unwrap_err();
    assert!(
        e.to_string().starts_with("m.cameramodel:3: lensmodel: "),
        "{e}"
    );
    let e = parse_cameramodel(
        &model.replace("'imagersize': [ 640, 480 ]", "'imagersize': [ 640 ]"),
        m,
    )
    .unwrap_err();
    assert!(
        e.to_string().starts_with("m.cameramodel:5: imagersize: "),
        "{e}"
    );
    let deep = format!("{{'x': {}1{}}}", "[".repeat(10_000), "]".repeat(10_000));
    let e = parse_cameramodel(&deep, m).unwrap_err();
    assert!(e.to_string().contains("nested deeper than"), "{e}");

    let v = Path::new("c.vnl");
    let b = BoardSize::new(2, 2).unwrap();
    let e = parse_vnl("# filename x y weight\na 1 1 1\na 2 1 1\na 1 2 1\n", v, b).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("c.vnl:2: filename: image \"a\" has 3 rows"),
        "{e}"
    );
    let e = parse_vnl("# filename x y weight\na - - -\nb - - -\na - - -\n", v, b).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("c.vnl:4: filename: image \"a\" appears again"),
        "{e}"
    );
    let e = parse_vnl("a 1 1 1 1\n", v, b).unwrap_err();
    assert_eq!(
        e.to_string(),
        "c.vnl:1: 5 fields, expected 4 (filename x y level)"
    );
    // mrcal's rules: level ℓ → weight 2^−ℓ; `-` or negative → not detected.
    let ok = parse_vnl(
        "# filename x y level\na 1 1 0\na 2 1 1\na 1 2 -\na -1 2 0\n",
        v,
        b,
    )
    .unwrap();
    let c = ok.images[0].corners.as_ref().unwrap();
    assert_eq!(c[0], Some(([1.0, 1.0], 1.0)));
    assert_eq!(c[1], Some(([2.0, 1.0], 0.5)));
    assert_eq!((c[2], c[3]), (None, None));
}
