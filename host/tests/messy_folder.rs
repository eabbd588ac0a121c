//! A messy folder, end to end: real board photos (calib-data/photos, OpenCV's 9×6 board) mixed
//! with every kind of file a camera, a person or a script leaves behind. `obscura calibrate
//! DIR` must calibrate from the usable images, report each unusable one with its reason, and
//! exit 0; with too few usable images it must exit with code 5 and say how many it needs and
//! how many it found.
//!
//! The folder, built fresh in a temporary directory:
//! | file | what it is | expected |
//! |------|------------|----------|
//! | right01..right12.jpg | the real photos (12 of 13) | used |
//! | sixteen_bit.png | right13 as a 16-bit grey PNG | used |
//! | right03_copy.jpg | a byte copy of right03.jpg | skipped: duplicate of right03.jpg |
//! | truncated.jpg | the first 40 % of right14.jpg | skipped: unreadable |
//! | corrupt_chunk.png | a PNG whose IDAT chunk is overwritten | skipped: unreadable |
//! | empty.jpg | zero bytes | skipped: unreadable (empty file) |
//! | notes.png | text with an image extension | skipped: unreadable |
//! | no_board.png | a smooth textured image without a board | skipped: no board |
//! | partial_board.png | right02 painted grey from x = 250: cut inside the image, not by its border | skipped: partial board |
//! | wrong_board.png | a rendered 7×5 board | skipped: not a 9x6 board |

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use obscura::detect::{BoardSize, Detector, NotFound};
use obscura::imageio::{ImageF32, PngDepth, load_grey, save_png};
use obscura::random::SplitMix64;
use support::synth::{Scene, camera_homography};

fn obscura() -> Command {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
}

fn photo(name: &str) -> PathBuf {
    support::workspace()
        .join("calib-data/photos/opencv-right")
        .join(name)
}

/// A 640×480 render of a `cols`×`rows` board, filling much of the image.
fn board_image(width: usize, height: usize, cols: usize, rows: usize) -> ImageF32 {
    let f = width as f64 * 1.3;
    let pp = [(width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0];
    let h = camera_homography(cols, rows, f, pp, 13.0, 0.2, -0.15, 0.1, [0.0, 0.0]);
    Scene::new(width, height, cols, rows, h).render().image
}

/// A smooth image with blobs: texture, but no checkerboard.
fn no_board_image() -> ImageF32 {
    let mut rng = SplitMix64::new(7);
    let blobs: Vec<[f64; 3]> = (0..12)
        .map(|_| {
            [
                rng.next_f64_open() * 640.0,
                rng.next_f64_open() * 480.0,
                20.0 + 60.0 * rng.next_f64_open(),
            ]
        })
        .collect();
    ImageF32::from_fn(640, 480, |x, y| {
        let mut v = 0.3 + 0.3 * (x as f64 / 640.0);
        for b in &blobs {
            let d2 = (x as f64 - b[0]).powi(2) + (y as f64 - b[1]).powi(2);
            v += 0.25 * (-d2 / (2.0 * b[2] * b[2])).exp();
        }
        v.min(1.0) as f32
    })
}

/// Builds the folder of the module docs; returns (dir guard, the usable image names).
fn messy_folder() -> (tempfile::TempDir, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut usable = Vec::new();
    for k in [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12] {
        let name = format!("right{k:02}.jpg");
        std::fs::copy(photo(&name), d.join(&name)).unwrap();
        usable.push(name);
    }
    // 16-bit grey PNG of a photo that is not otherwise in the folder.
    let grey = load_grey(&photo("right13.jpg")).unwrap();
    save_png(&d.join("sixteen_bit.png"), &grey.image, PngDepth::Sixteen).unwrap();
    usable.push("sixteen_bit.png".into());
    std::fs::copy(photo("right03.jpg"), d.join("right03_copy.jpg")).unwrap();
    let jpeg = std::fs::read(photo("right14.jpg")).unwrap();
    std::fs::write(d.join("truncated.jpg"), &jpeg[..jpeg.len() * 2 / 5]).unwrap();
    // A PNG whose first IDAT chunk has its compressed data overwritten (CRC now wrong too).
    let mut png = obscura::imageio::encode_png(&grey.image, PngDepth::Eight).unwrap();
    let idat = png.windows(4).position(|w| w == b"IDAT").unwrap();
    for b in &mut png[idat + 4 + 2..idat + 4 + 600] {
        *b ^= 0x5a;
    }
    std::fs::write(d.join("corrupt_chunk.png"), &png).unwrap();
    std::fs::write(d.join("empty.jpg"), b"").unwrap();
    std::fs::write(
        d.join("notes.png"),
        b"calibration session 3: remember the lens cap\n",
    )
    .unwrap();
    save_png(&d.join("no_board.png"), &no_board_image(), PngDepth::Eight).unwrap();
    let two = load_grey(&photo("right02.jpg")).unwrap().image;
    let partial = ImageF32::from_fn(
        640,
        480,
        |x, y| if x < 250 { two.get(x, y).unwrap() } else { 0.5 },
    );
    save_png(&d.join("partial_board.png"), &partial, PngDepth::Eight).unwrap();
    save_png(
        &d.join("wrong_board.png"),
        &board_image(640, 480, 7, 5),
        PngDepth::Eight,
    )
    .unwrap();
    (dir, usable)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The `calibrate: skipping FILE: REASON` line of a file.
fn skip_line<'a>(err: &'a str, file: &str) -> &'a str {
    err.lines()
        .find(|l| l.starts_with("calibrate: skipping") && l.contains(&format!("/{file}:")))
        .unwrap_or_else(|| panic!("no skipping line for {file} in:\n{err}"))
}

#[test]
fn messy_folder_calibrates_from_the_usable_images_and_reports_the_rest() {
    let (dir, usable) = messy_folder();
    let out_dir = tempfile::tempdir().unwrap();
    let camera = out_dir.path().join("camera.json");
    let run = obscura()
        .args([
            "calibrate",
            "--board",
            "9x6",
            "--square",
            "0.025",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&camera)
        .arg(dir.path())
        .output()
        .unwrap();
    let err = stderr(&run);
    // The report as the tool prints it (shown with --nocapture).
    println!("{err}");
    assert_eq!(run.status.code(), Some(0), "{err}");
    assert!(
        err.contains(&format!("calibrate: {} of 20 images usable", usable.len())),
        "{err}"
    );
    let expectations = [
        ("right03_copy.jpg", "duplicate of"),
        ("truncated.jpg", "unreadable: truncated JPEG"),
        ("corrupt_chunk.png", "unreadable"),
        ("empty.jpg", "unreadable: empty file"),
        ("notes.png", "unreadable"),
        ("no_board.png", "no board"),
        ("partial_board.png", "partial board"),
        ("wrong_board.png", ""),
    ];
    for (file, reason) in expectations {
        let line = skip_line(&err, file);
        assert!(line.contains(reason), "{file}: {line}");
    }
    assert!(skip_line(&err, "right03_copy.jpg").ends_with("/right03.jpg (identical content)"));
    let wrong = skip_line(&err, "wrong_board.png");
    assert!(
        wrong.contains("wrong board size")
            || wrong.contains("no board")
            || wrong.contains("partial"),
        "{wrong}"
    );
    for name in &usable {
        assert!(
            !err.contains(&format!("skipping {}", dir.path().join(name).display())),
            "{name} skipped:\n{err}"
        );
    }
    // The camera: written, and a sane calibration of the 640×480 camera (OpenCV's result on
    // all 13 photos is fx ≈ fy ≈ 537 px, principal point ≈ (327, 249)).
    let cam =
        obscura::formats::camera_json::parse_camera(&std::fs::read_to_string(&camera).unwrap())
            .unwrap();
    assert_eq!(cam.image_size, [640, 480]);
    let [fx, fy, cx, cy, _] = cam.pinhole;
    assert!(
        (fx - 537.0).abs() < 10.0 && (fy - 537.0).abs() < 10.0,
        "{fx} {fy}"
    );
    assert!(
        (cx - 327.0).abs() < 10.0 && (cy - 249.0).abs() < 10.0,
        "{cx} {cy}"
    );
    // No temporary file left beside the output.
    let names: Vec<_> = std::fs::read_dir(out_dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn too_few_usable_images_exit_5_saying_how_many_are_needed_and_found() {
    let (dir, _) = messy_folder();
    let d = dir.path();
    let args: Vec<PathBuf> = [
        "right01.jpg",
        "right02.jpg",
        "truncated.jpg",
        "corrupt_chunk.png",
        "empty.jpg",
        "notes.png",
        "no_board.png",
        "partial_board.png",
        "wrong_board.png",
    ]
    .iter()
    .map(|n| d.join(n))
    .collect();
    let run = obscura()
        .args(["calibrate", "--board", "9x6", "--square", "1"])
        .args(&args)
        .output()
        .unwrap();
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(5), "{err}");
    assert!(
        err.contains("too few usable views: found 2, need at least 3"),
        "{err}"
    );
    assert!(err.contains("calibrate: 2 of 9 images usable"), "{err}");
    for f in [
        "truncated.jpg",
        "empty.jpg",
        "no_board.png",
        "partial_board.png",
    ] {
        skip_line(&err, f);
    }

    let two: Vec<PathBuf> = [
        d.join("right01.jpg"),
        d.join("right02.jpg"),
        d.join("notes.png"),
    ]
    .to_vec();
    let run = obscura()
        .args(["calibrate", "--board", "9x6", "--square", "1"])
        .args(&two)
        .output()
        .unwrap();
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(5), "{err}");
    assert!(
        err.contains("too few usable views: found 2, need at least 3"),
        "{err}"
    );
    assert!(skip_line(&err, "notes.png").contains("unreadable"), "{err}");
}

/// The detector does not report a board of another size as the board asked for, at any image
/// size (it once did above 1024 px, where it searches a reduced image). A smaller board whose
/// outer squares are cut by the image border may be reported as a *partial* view of the
/// larger one (the border hides whether it continues; its labelling is a valid one, see
/// `obscura::detect`'s partial boards), never as a full board.
#[test]
fn a_board_of_the_wrong_size_is_not_found_at_any_resolution() {
    let nine_by_six = BoardSize::new(9, 6).unwrap();
    for (w, h) in [(640, 480), (1280, 960), (2048, 1536)] {
        for (cols, rows) in [(7, 5), (10, 7), (8, 6), (9, 5)] {
            let img = board_image(w, h, cols, rows);
            let got = Detector::default().detect(&img, nine_by_six);
            assert!(
                matches!(
                    &got,
                    Err(NotFound::WrongBoardSize { .. }
                        | NotFound::PartialBoard { .. }
                        | NotFound::NoBoard)
                ) || matches!(&got, Ok(b) if !b.is_full()),
                "{w}x{h}, {cols}x{rows} board searched as 9x6: {:?}",
                got.map(|b| b.corners.len())
            );
        }
        // … while the right board is found at that size.
        let right = Detector::default().detect(&board_image(w, h, 9, 6), nine_by_six);
        assert!(right.is_ok(), "{w}x{h} 9x6: {right:?}");
    }
}

/// Every output is refused when it exists (exit 6, nothing written), replaced with --force.
#[test]
fn existing_outputs_are_kept_unless_forced() {
    let out = tempfile::tempdir().unwrap();
    let cam = out.path().join("camera.json");
    std::fs::write(&cam, "keep me").unwrap();
    let corners = support::workspace().join("calib-data/calibrate/right_corners.json");
    let base = |extra: &[&str]| {
        let mut c = obscura();
        c.args([
            "calibrate",
            "--board",
            "9x6",
            "--square",
            "1",
            "--quiet",
            "--corners",
        ])
        .arg(&corners)
        .arg("--out")
        .arg(&cam)
        .args(extra);
        c.output().unwrap()
    };
    let run = base(&[]);
    assert_eq!(run.status.code(), Some(6), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("already exists (use --force"),
        "{}",
        stderr(&run)
    );
    assert_eq!(std::fs::read_to_string(&cam).unwrap(), "keep me");
    let run = base(&["--force"]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(
        std::fs::read_to_string(&cam)
            .unwrap()
            .contains("obscura-camera")
    );

    // detect --out, the same rule.
    let cj = out.path().join("corners.json");
    std::fs::write(&cj, "keep").unwrap();
    let run = obscura()
        .args(["detect", "--board", "9x6", "--quiet", "--out"])
        .arg(&cj)
        .arg(photo("right01.jpg"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(6));
    assert_eq!(std::fs::read_to_string(&cj).unwrap(), "keep");
    let run = obscura()
        .args(["detect", "--board", "9x6", "--quiet", "--force", "--out"])
        .arg(&cj)
        .arg(photo("right01.jpg"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0));
}

/// The documented exit codes, one run each (the table in obscura::exit_code and `--help`).
#[test]
fn exit_codes_are_as_documented() {
    let code = |args: &[&str]| obscura().args(args).output().unwrap().status.code();
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).display().to_string();
    // 2: usage.
    assert_eq!(
        code(&["calibrate", "--square", "1", "--board", "9by6", "x.jpg"]),
        Some(2)
    );
    assert_eq!(
        code(&[
            "calibrate",
            "--square",
            "1",
            "--board",
            "9x6",
            "--model",
            "fisheye9",
            "x.jpg"
        ]),
        Some(2)
    );
    // 3: bad input file.
    std::fs::write(d("bad.json"), "{").unwrap();
    assert_eq!(
        code(&["calibrate", "--square", "1", "--corners", &d("bad.json")]),
        Some(3)
    );
    std::fs::write(d("bad.toml"), "[camera]\nfx = -1\n").unwrap();
    assert_eq!(code(&["render", &d("bad.toml"), "--out", &d("r")]), Some(3));
    // 4: no board in any image.
    save_png(
        &dir.path().join("plain.png"),
        &no_board_image(),
        PngDepth::Eight,
    )
    .unwrap();
    assert_eq!(
        code(&["detect", "--board", "9x6", "--quiet", &d("plain.png")]),
        Some(4)
    );
    // 0: a board in at least one.
    assert_eq!(
        code(&[
            "detect",
            "--board",
            "9x6",
            "--quiet",
            &d("plain.png"),
            &photo("right01.jpg").display().to_string()
        ]),
        Some(0)
    );
    // 5: insufficient data.
    assert_eq!(
        code(&[
            "calibrate",
            "--square",
            "1",
            "--board",
            "9x6",
            "--quiet",
            &photo("right01.jpg").display().to_string()
        ]),
        Some(5)
    );
    // --help documents them.
    let help = String::from_utf8(obscura().arg("--help").output().unwrap().stdout).unwrap();
    for line in [
        "0  success",
        "2  usage error",
        "3  bad input",
        "4  no board",
        "5  insufficient data",
        "6  an output file exists",
    ] {
        assert!(help.contains(line), "--help lacks {line:?}:\n{help}");
    }
}

/// Resource bounds: an image whose header claims 100 000 × 100 000 pixels, and a scene asking
/// for 10⁹ views, are refused at once with a message, before anything large is allocated.
#[test]
fn absurd_sizes_are_refused_before_allocation() {
    // A valid PNG signature and IHDR of 100000×100000 8-bit grey, nothing else.
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(100_000u32.to_be_bytes());
    ihdr.extend(100_000u32.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    // A tiny IDAT (an empty zlib stream) and IEND: the decoder reads the header up to here.
    for (kind, data) in [
        (&b"IDAT"[..], &b"\x78\x9c\x03\x00\x00\x00\x00\x01"[..]),
        (b"IEND", b""),
    ] {
        let mut chunk = kind.to_vec();
        chunk.extend(data);
        png.extend((data.len() as u32).to_be_bytes());
        png.extend(&chunk);
        png.extend(crc32(&chunk).to_be_bytes());
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("huge.png");
    std::fs::write(&p, &png).unwrap();
    let e = load_grey(&p).unwrap_err();
    assert!(
        e.to_string()
            .contains("100000x100000 pixels is larger than the limit"),
        "{e}"
    );

    let scene =
        std::fs::read_to_string(support::workspace().join("calib-data/scenes/default.toml"))
            .unwrap();
    let start = scene.find("count").expect("default.toml has a view count");
    let end = start + scene[start..].find('\n').unwrap();
    let huge = format!("{}count = 1000000000{}", &scene[..start], &scene[end..]);
    let t0 = std::time::Instant::now();
    let e = obscura::scene::parse_scene(&huge, Path::new("huge.toml")).unwrap_err();
    assert!(e.to_string().starts_with("huge.toml"), "{e}");
    assert!(e.to_string().contains("1000000000"), "{e}");
    assert!(t0.elapsed().as_secs() < 5);
}

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of a PNG chunk's type and data.
fn crc32(bytes: &[u8]) -> u32 {
    const POLY: u32 = 0xEDB8_8320;
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 { (c >> 1) ^ POLY } else { c >> 1 };
        }
    }
    !c
}
