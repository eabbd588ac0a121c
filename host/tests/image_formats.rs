//! Every image format the loader reads, from real files: PNG (8/16-bit, grey and RGB), PNM
//! (PBM P1/P4, PGM P2/P5 8 and 16-bit, PPM P3/P6 8 and 16-bit), TIFF (8/16-bit, grey and RGB)
//! and BMP, written into a temporary directory from one synthetic render — the PNM files byte
//! by byte from the format's definition, the others with the `image` crate's encoders.
//!
//! Checked: the decoded samples against the code values written (8-bit `v/255`, 16-bit
//! `v/65535`, PNM scaled by its maxval, colour through the BT.601 luma weights), and
//! `obscura detect` finding the whole board in every file, with bit-identical corners for
//! files that decode to identical samples and within 0.1 px of the render's exact truth.

mod support;

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::process::Command;

use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, Rgb};
use obscura::formats::corners_json::read_corners;
use obscura::imageio::load_grey;
use support::synth::{Scene, camera_homography};

const W: usize = 8;
const H: usize = 5;
const WIDTH: usize = 400;
const HEIGHT: usize = 300;
/// A PBM pixel is black (bit 1) below this 8-bit code: half-way between the render's dark (30)
/// and light (220) squares.
const PBM_THRESHOLD: u8 = 125;
/// Largest difference between a decoded sample and its code value over full scale: the f32
/// rounding of the loader's scaling and luma sum, far below one 16-bit step (1.5e-5).
const SAMPLE_TOL: f64 = 1e-6;
/// Detected corners vs the render's exact truth on this sharp, noiseless board (the detector's
/// accuracy on clean renders is ≈ 0.01 px).
const TRUTH_TOL_PX: f64 = 0.1;
/// The same for the binarised (PBM) board, whose edges are quantised to whole pixels.
const PBM_TRUTH_TOL_PX: f64 = 0.75;
/// Corners of files whose samples differ only by f32 rounding (≤ 1e-6 of full scale).
const ROUNDING_TOL_PX: f64 = 1e-3;

/// The render's 8-bit code values and its truth (row-major inner corners).
fn render() -> (Vec<u8>, Vec<[f64; 2]>) {
    let hm = camera_homography(
        W,
        H,
        500.0,
        [199.5, 149.5],
        16.0,
        0.2,
        0.15,
        0.1,
        [0.0, 0.0],
    );
    let r = Scene::new(WIDTH, HEIGHT, W, H, hm).render();
    let codes = r
        .image
        .data()
        .iter()
        .map(|&v| (f64::from(v) * 255.0).round() as u8)
        .collect();
    (codes, r.truth)
}

/// What a file holds, and what the loader must report.
struct Written {
    name: &'static str,
    bit_depth: u8,
    channels: u8,
    /// Samples that are exactly the 8-bit grey codes (up to f32 rounding); false for PBM.
    same_pixels: bool,
}

fn encode(img: DynamicImage, format: ImageFormat) -> Vec<u8> {
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, format).unwrap();
    out.into_inner()
}

/// ASCII samples, at most 70 characters a line (the PNM definition's limit).
fn ascii(samples: impl Iterator<Item = String>) -> String {
    let mut s = String::new();
    let mut line = 0;
    for v in samples {
        if line + v.len() + 1 > 70 {
            s.push('\n');
            line = 0;
        } else if line > 0 {
            s.push(' ');
            line += 1;
        }
        line += v.len();
        s.push_str(&v);
    }
    s.push('\n');
    s
}

/// Packed PBM rows: 1 = black, most significant bit first, each row padded to a byte.
fn pbm_packed(bits: &[bool]) -> Vec<u8> {
    let mut out = Vec::new();
    for row in bits.chunks(WIDTH) {
        for byte in row.chunks(8) {
            let mut b = 0u8;
            for (k, &black) in byte.iter().enumerate() {
                if black {
                    b |= 0x80 >> k;
                }
            }
            out.push(b);
        }
    }
    out
}

/// Writes every kind of file of the same render into `dir`.
fn write_all(dir: &Path, codes: &[u8]) -> Vec<Written> {
    let (w, h) = (WIDTH as u32, HEIGHT as u32);
    let wide: Vec<u16> = codes.iter().map(|&c| u16::from(c) * 257).collect();
    let grey8 = ImageBuffer::<Luma<u8>, _>::from_raw(w, h, codes.to_vec()).unwrap();
    let grey16 = ImageBuffer::<Luma<u16>, _>::from_raw(w, h, wide.clone()).unwrap();
    let rgb8 =
        ImageBuffer::<Rgb<u8>, _>::from_raw(w, h, codes.iter().flat_map(|&c| [c, c, c]).collect())
            .unwrap();
    let rgb16 =
        ImageBuffer::<Rgb<u16>, _>::from_raw(w, h, wide.iter().flat_map(|&c| [c, c, c]).collect())
            .unwrap();
    let black: Vec<bool> = codes.iter().map(|&c| c < PBM_THRESHOLD).collect();
    let header = |magic: &str, maxval: Option<u32>| match maxval {
        Some(m) => {
            format!("{magic}\n# written by host/tests/image_formats.rs\n{WIDTH} {HEIGHT}\n{m}\n")
        }
        None => format!("{magic}\n# written by host/tests/image_formats.rs\n{WIDTH} {HEIGHT}\n"),
    };
    let be16 = |v: &[u16]| v.iter().flat_map(|s| s.to_be_bytes()).collect::<Vec<u8>>();
    let files: Vec<(&'static str, Vec<u8>, u8, u8, bool)> = vec![
        (
            "grey8.png",
            encode(DynamicImage::ImageLuma8(grey8.clone()), ImageFormat::Png),
            8,
            1,
            true,
        ),
        (
            "grey16.png",
            encode(DynamicImage::ImageLuma16(grey16.clone()), ImageFormat::Png),
            16,
            1,
            true,
        ),
        (
            "rgb8.png",
            encode(DynamicImage::ImageRgb8(rgb8.clone()), ImageFormat::Png),
            8,
            3,
            true,
        ),
        (
            "p5.pgm",
            [header("P5", Some(255)).into_bytes(), codes.to_vec()].concat(),
            8,
            1,
            true,
        ),
        (
            "p2.pgm",
            [
                header("P2", Some(255)),
                ascii(codes.iter().map(u8::to_string)),
            ]
            .concat()
            .into_bytes(),
            8,
            1,
            true,
        ),
        (
            "p5-16.pgm",
            [header("P5", Some(65535)).into_bytes(), be16(&wide)].concat(),
            16,
            1,
            true,
        ),
        (
            "p2-16.pgm",
            [
                header("P2", Some(65535)),
                ascii(wide.iter().map(u16::to_string)),
            ]
            .concat()
            .into_bytes(),
            16,
            1,
            true,
        ),
        (
            "p6.ppm",
            [
                header("P6", Some(255)).into_bytes(),
                codes.iter().flat_map(|&c| [c, c, c]).collect(),
            ]
            .concat(),
            8,
            3,
            true,
        ),
        (
            "p6-16.ppm",
            [
                header("P6", Some(65535)).into_bytes(),
                be16(&wide.iter().flat_map(|&c| [c, c, c]).collect::<Vec<_>>()),
            ]
            .concat(),
            16,
            3,
            true,
        ),
        (
            "p3.ppm",
            [
                header("P3", Some(255)),
                ascii(codes.iter().flat_map(|&c| [c, c, c]).map(|c| c.to_string())),
            ]
            .concat()
            .into_bytes(),
            8,
            3,
            true,
        ),
        (
            "p4.pbm",
            [header("P4", None).into_bytes(), pbm_packed(&black)].concat(),
            8,
            1,
            false,
        ),
        (
            "p1.pbm",
            [
                header("P1", None),
                ascii(black.iter().map(|&b| if b { "1" } else { "0" }.to_owned())),
            ]
            .concat()
            .into_bytes(),
            8,
            1,
            false,
        ),
        (
            "grey8.tif",
            encode(DynamicImage::ImageLuma8(grey8.clone()), ImageFormat::Tiff),
            8,
            1,
            true,
        ),
        (
            "grey16.tif",
            encode(DynamicImage::ImageLuma16(grey16), ImageFormat::Tiff),
            16,
            1,
            true,
        ),
        (
            "rgb8.tif",
            encode(DynamicImage::ImageRgb8(rgb8.clone()), ImageFormat::Tiff),
            8,
            3,
            true,
        ),
        (
            "rgb16.tif",
            encode(DynamicImage::ImageRgb16(rgb16), ImageFormat::Tiff),
            16,
            3,
            true,
        ),
        (
            "rgb24.bmp",
            encode(DynamicImage::ImageRgb8(rgb8), ImageFormat::Bmp),
            8,
            3,
            true,
        ),
    ];
    files
        .into_iter()
        .map(|(name, bytes, bit_depth, channels, same_pixels)| {
            std::fs::write(dir.join(name), bytes).unwrap();
            Written {
                name,
                bit_depth,
                channels,
                same_pixels,
            }
        })
        .collect()
}

#[test]
fn every_format_decodes_to_the_code_values_written() {
    let dir = tempfile::tempdir().unwrap();
    let (codes, _) = render();
    for f in write_all(dir.path(), &codes) {
        let loaded = load_grey(&dir.path().join(f.name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (loaded.image.width(), loaded.image.height()),
            (WIDTH, HEIGHT),
            "{}",
            f.name
        );
        assert_eq!(
            (loaded.bit_depth, loaded.channels),
            (f.bit_depth, f.channels),
            "{}",
            f.name
        );
        let data = loaded.image.data();
        for (k, (&v, &c)) in data.iter().zip(&codes).enumerate() {
            let expected = if f.same_pixels {
                f64::from(c) / 255.0
            } else if c < PBM_THRESHOLD {
                0.0
            } else {
                1.0
            };
            assert!(
                (f64::from(v) - expected).abs() <= SAMPLE_TOL,
                "{} pixel {k}: {v} vs {expected}",
                f.name
            );
        }
    }
}

fn decode(bytes: &[u8]) -> Vec<f64> {
    let img = obscura::imageio::decode_grey(bytes)
        .unwrap_or_else(|e| panic!("{e}"))
        .image;
    img.data().iter().map(|&v| f64::from(v)).collect()
}

fn assert_close(got: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), expected.len(), "{what}");
    for (g, e) in got.iter().zip(expected) {
        assert!((g - e).abs() <= tol, "{what}: {got:?} vs {expected:?}");
    }
}

#[test]
fn bit_depth_scaling_and_colour_conversion() {
    // 16-bit samples keep their low byte: v/65535, not (v >> 8)/255.
    let v16 = [0u16, 1, 4660, 65534, 65535];
    let pgm = [
        b"P5 5 1 65535\n".to_vec(),
        v16.iter().flat_map(|v| v.to_be_bytes()).collect(),
    ]
    .concat();
    let expected: Vec<f64> = v16.iter().map(|&v| f64::from(v) / 65535.0).collect();
    assert_close(&decode(&pgm), &expected, 1e-7, "16-bit PGM");
    let png16 = encode(
        DynamicImage::ImageLuma16(ImageBuffer::from_raw(5, 1, v16.to_vec()).unwrap()),
        ImageFormat::Png,
    );
    assert_close(&decode(&png16), &expected, 1e-7, "16-bit PNG");
    let tif16 = encode(
        DynamicImage::ImageLuma16(ImageBuffer::from_raw(5, 1, v16.to_vec()).unwrap()),
        ImageFormat::Tiff,
    );
    assert_close(&decode(&tif16), &expected, 1e-7, "16-bit TIFF");
    // A 12-bit PGM (maxval 4095): full scale at 4095; the decoder rescales to 16 bits, so
    // within one 16-bit step.
    let twelve = decode(b"P2\n3 1\n4095\n0 2048 4095\n");
    assert_close(
        &twelve,
        &[0.0, 2048.0 / 4095.0, 1.0],
        1.0 / 65535.0,
        "12-bit PGM",
    );
    // PBM: bit 1 is black.
    assert_close(&decode(b"P1\n3 1\n1 0 1\n"), &[0.0, 1.0, 0.0], 0.0, "P1");
    assert_close(&decode(b"P4\n3 1\n\xA0"), &[0.0, 1.0, 0.0], 0.0, "P4");
    // Colour: BT.601 luma of the code values, 0.299 R + 0.587 G + 0.114 B.
    let rgb = [[255u8, 0, 0], [0, 255, 0], [0, 0, 255], [200, 100, 50]];
    let luma: Vec<f64> = rgb
        .iter()
        .map(|p| {
            (0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2])) / 255.0
        })
        .collect();
    let ppm = [b"P6 4 1 255\n".to_vec(), rgb.concat()].concat();
    assert_close(&decode(&ppm), &luma, SAMPLE_TOL, "P6");
    assert_close(
        &decode(
            format!(
                "P3 4 1 255 {}",
                rgb.concat()
                    .iter()
                    .map(u8::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            )
            .as_bytes(),
        ),
        &luma,
        SAMPLE_TOL,
        "P3",
    );
    let buf = ImageBuffer::<Rgb<u8>, _>::from_raw(4, 1, rgb.concat()).unwrap();
    for format in [ImageFormat::Tiff, ImageFormat::Bmp, ImageFormat::Png] {
        let bytes = encode(DynamicImage::ImageRgb8(buf.clone()), format);
        assert_close(&decode(&bytes), &luma, SAMPLE_TOL, &format!("{format:?}"));
    }
    let wide: Vec<u16> = rgb.concat().iter().map(|&c| u16::from(c) * 257).collect();
    let bytes = encode(
        DynamicImage::ImageRgb16(ImageBuffer::from_raw(4, 1, wide).unwrap()),
        ImageFormat::Tiff,
    );
    assert_close(&decode(&bytes), &luma, SAMPLE_TOL, "16-bit RGB TIFF");
    // Broken files of the new formats are errors, not panics or grey images.
    for bad in [
        &b"P5 4 4 255\n\x00\x01"[..],
        b"P2 2 1 255\n 7 300\n",
        b"P5 2 1 0\n\x00\x00",
        b"BM\x00\x00",
        b"II*\x00\x08\x00\x00\x00",
    ] {
        assert!(
            obscura::imageio::decode_grey(bad).is_err(),
            "{:?}",
            String::from_utf8_lossy(bad)
        );
    }
}

fn obscura() -> Command {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
}

fn max_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max)
}

#[test]
fn detect_finds_the_same_corners_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let images = dir.path().join("images");
    std::fs::create_dir(&images).unwrap();
    let (codes, truth) = render();
    let written = write_all(&images, &codes);
    let out = dir.path().join("corners.json");
    let run = obscura()
        .arg("detect")
        .arg(&images)
        .args(["--board", &format!("{W}x{H}"), "--jobs", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "found in {} of {} images",
            written.len(),
            written.len()
        )),
        "{stderr}"
    );
    let file = read_corners(&out).unwrap();
    let corners_of = |name: &str| -> Vec<[f64; 2]> {
        let path: PathBuf = images.join(name);
        let e = file
            .images
            .iter()
            .find(|e| e.image == path.display().to_string())
            .unwrap_or_else(|| panic!("{name} missing"));
        let b = e.outcome.as_ref().unwrap_or_else(|r| panic!("{name}: {r}"));
        assert!(b.is_full(), "{name}: {} corners", b.corners.len());
        b.corners.iter().map(|c| c.position).collect()
    };
    let reference = corners_of("grey8.png");
    assert!(max_distance(&reference, &truth) <= TRUTH_TOL_PX);
    for f in &written {
        let c = corners_of(f.name);
        if !f.same_pixels {
            assert!(
                max_distance(&c, &truth) <= PBM_TRUTH_TOL_PX,
                "{}: {} px from the truth",
                f.name,
                max_distance(&c, &truth)
            );
            continue;
        }
        assert!(max_distance(&c, &truth) <= TRUTH_TOL_PX, "{}", f.name);
        if f.bit_depth == 8 && f.channels == 1 {
            // The same samples, bit for bit: the same corners, bit for bit.
            assert_eq!(c, reference, "{}", f.name);
        } else {
            let d = max_distance(&c, &reference);
            assert!(d <= ROUNDING_TOL_PX, "{}: {d} px from grey8.png", f.name);
        }
    }
    // Files of one sample layout decode identically, whatever the format.
    for group in [
        &["grey16.png", "p5-16.pgm", "p2-16.pgm", "grey16.tif"][..],
        &["rgb8.png", "p6.ppm", "p3.ppm", "rgb8.tif", "rgb24.bmp"],
        &["p6-16.ppm", "rgb16.tif"],
        &["p4.pbm", "p1.pbm"],
    ] {
        let first = corners_of(group[0]);
        for name in &group[1..] {
            assert_eq!(corners_of(name), first, "{name} vs {}", group[0]);
        }
    }
}
