//! `obscura undistort` against OpenCV (`calib-data/undistort/cv2_undistort.py` through
//! `/usr/bin/python3` and cv2; test gate `python-opencv`): for the camera `obscura calibrate`
//! recovers from the bundled photos, and for a fisheye, the source position of every output
//! pixel agrees with `cv2.initUndistortRectifyMap` (`cv2.fisheye`'s) to 1e-3 px; bilinear
//! images agree with `cv2.remap` to within the two samplers' rounding; and the board's rows and
//! columns, detected in the undistorted photos, are at least as straight as in OpenCV's.

use std::path::{Path, PathBuf};
use std::process::Command;

use image::DynamicImage;
use obscura::detect::{BoardSize, Detector};
use obscura::formats::camera_json::{CameraFile, parse_camera};
use obscura::imageio::ImageF32;
use obscura::scene::SceneCamera;
use obscura::undistort::{Interpolation, OutputToSource, Projection, Target, resample};
use obscura_core::camera::distortion::LensModel;
use obscura_core::remap::SourceMapping;

const PYTHON: &str = "/usr/bin/python3";

/// Largest distance (px) between Obscura's and OpenCV's source position of a pixel: OpenCV
/// stores its map in float32 (ulp 6e-5 at 640 px) and iterates nothing (both evaluate the lens
/// forward), so anything above 1e-3 px is a real difference.
const MAP_TOLERANCE_PX: f64 = 1e-3;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn obscura(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("run obscura");
    assert!(
        out.status.success(),
        "obscura {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn k_matrix(c: &CameraFile) -> Vec<f64> {
    let [fx, fy, cx, cy, skew] = c.pinhole;
    vec![fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
}

fn target_of(c: &CameraFile) -> Target {
    let [fx, fy, cx, cy, _] = c.pinhole;
    Target {
        projection: if c.model == LensModel::Pinhole {
            Projection::Pinhole
        } else {
            Projection::Equidistant
        },
        width: c.image_size[0],
        height: c.image_size[1],
        fx,
        fy,
        cx,
        cy,
    }
}

/// Runs the cv2 script; returns (mapx, mapy) read back.
fn cv2(
    dir: &Path,
    camera: &CameraFile,
    new_camera: &CameraFile,
    images: &[PathBuf],
) -> (Vec<f32>, Vec<f32>) {
    let spec = serde_json::json!({
        "model": camera.model.name(),
        "K": k_matrix(camera),
        "D": camera.distortion,
        "newK": k_matrix(new_camera),
        "size": new_camera.image_size,
        "images": images,
    });
    let spec_path = dir.join("spec.json");
    std::fs::write(&spec_path, spec.to_string()).unwrap();
    let out = Command::new(PYTHON)
        .arg(workspace().join("calib-data/undistort/cv2_undistort.py"))
        .arg(&spec_path)
        .arg(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {PYTHON} (python3 with cv2 is required): {e}"));
    assert!(
        out.status.success(),
        "cv2_undistort.py failed (is python3-opencv installed?): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |name: &str| -> Vec<f32> {
        std::fs::read(dir.join(name))
            .unwrap()
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    };
    (read("mapx.f32"), read("mapy.f32"))
}

/// Worst distance between the mapping's and OpenCV's source positions, over pixels both map.
fn worst_map_difference(mapping: &OutputToSource, mapx: &[f32], mapy: &[f32]) -> (f64, usize) {
    let (w, h) = (mapping.target.width, mapping.target.height);
    let (mut worst, mut compared) = (0.0_f64, 0);
    for y in 0..h {
        for x in 0..w {
            let Ok(p) = mapping.source_pixel(x as f64, y as f64) else {
                continue;
            };
            let (u, v) = (f64::from(mapx[y * w + x]), f64::from(mapy[y * w + x]));
            worst = worst.max((p.x - u).hypot(p.y - v));
            compared += 1;
        }
    }
    (worst, compared)
}

fn grey(img: &DynamicImage) -> ImageF32 {
    let g = img.to_luma8();
    ImageF32::from_fn(g.width() as usize, g.height() as usize, |x, y| {
        f32::from(g.get_pixel(x as u32, y as u32).0[0]) / 255.0
    })
}

/// RMS distance (px) of the detected corners of each board row and column to its total
/// least-squares line, over every image where the full 9×6 board is found; and the count.
fn straightness(images: &[DynamicImage]) -> (f64, usize) {
    let board = BoardSize::new(9, 6).unwrap();
    let mut det = Detector::default();
    let (mut sum, mut n, mut boards) = (0.0, 0usize, 0);
    for img in images {
        let Ok(b) = det.detect(&grey(img), board) else {
            continue;
        };
        if !b.is_full() {
            continue;
        }
        boards += 1;
        let at = |r: usize, c: usize| b.corners[r * 9 + c].position;
        let lines: Vec<Vec<[f64; 2]>> = (0..6)
            .map(|r| (0..9).map(|c| at(r, c)).collect())
            .chain((0..9).map(|c| (0..6).map(|r| at(r, c)).collect()))
            .collect();
        for pts in lines {
            let m = pts.len() as f64;
            let (mx, my) = (
                pts.iter().map(|p| p[0]).sum::<f64>() / m,
                pts.iter().map(|p| p[1]).sum::<f64>() / m,
            );
            let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
            for p in &pts {
                let (dx, dy) = (p[0] - mx, p[1] - my);
                sxx += dx * dx;
                sxy += dx * dy;
                syy += dy * dy;
            }
            // The smallest eigenvalue of the scatter matrix is the sum of squared distances.
            let tr = sxx + syy;
            let det2 = ((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt();
            sum += (tr - det2) / 2.0;
            n += pts.len();
        }
    }
    ((sum / n.max(1) as f64).sqrt(), boards)
}

#[test]
fn undistortion_agrees_with_opencv_and_straightens_the_bundled_photos() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    // The camera, as a user gets it: calibrate on the bundled photos' corners, then undistort.
    let cam_path = dir.join("camera.json");
    obscura(&[
        "calibrate",
        "--corners",
        "calib-data/calibrate/right_corners.json",
        "--square",
        "1",
        "--model",
        "opencv5",
        "--out",
        &s(&cam_path),
    ]);
    let und = dir.join("undistorted");
    obscura(&[
        "undistort",
        "calib-data/photos/opencv-right",
        "--camera",
        &s(&cam_path),
        "--out",
        &s(&und),
        "--quiet",
    ]);
    let camera = parse_camera(&std::fs::read_to_string(&cam_path).unwrap()).unwrap();
    let new_camera =
        parse_camera(&std::fs::read_to_string(und.join("undistorted_camera.json")).unwrap())
            .unwrap();
    assert_eq!(new_camera.model, LensModel::Pinhole);
    // The sources as PNG, so both sides sample the same decoded pixels.
    let photos: Vec<PathBuf> = {
        let mut v: Vec<PathBuf> =
            std::fs::read_dir(workspace().join("calib-data/photos/opencv-right"))
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "jpg"))
                .collect();
        v.sort();
        v
    };
    assert_eq!(photos.len(), 13);
    let src_dir = dir.join("src");
    std::fs::create_dir(&src_dir).unwrap();
    let sources: Vec<(PathBuf, DynamicImage)> = photos
        .iter()
        .map(|p| {
            let img = image::open(p).unwrap();
            let png = src_dir.join(p.file_stem().unwrap()).with_extension("png");
            img.save(&png).unwrap();
            (png, img)
        })
        .collect();
    let cv_dir = dir.join("cv2");
    std::fs::create_dir(&cv_dir).unwrap();
    let paths: Vec<PathBuf> = sources.iter().map(|(p, _)| p.clone()).collect();
    let (mapx, mapy) = cv2(&cv_dir, &camera, &new_camera, &paths);
    let mapping = OutputToSource {
        camera: SceneCamera::new(camera.pinhole().unwrap(), camera.distortion().unwrap()),
        target: target_of(&new_camera),
        row_offset: 0.0,
    };
    let (worst, compared) = worst_map_difference(&mapping, &mapx, &mapy);
    println!("opencv5 map: worst difference to OpenCV {worst:.2e} px over {compared} pixels");
    assert_eq!(compared, 640 * 480);
    assert!(worst <= MAP_TOLERANCE_PX, "{worst} px");
    // Images: the core's sampler (1/256 px) against OpenCV's (1/32 px, fixed-point weights).
    let mut ours = Vec::new();
    let mut theirs = Vec::new();
    let (mut big, mut total, mut sum_abs) = (0usize, 0usize, 0u64);
    for (png, img) in &sources {
        let o = resample(img, &mapping, Interpolation::Bilinear).unwrap();
        let c = image::open(cv_dir.join(png.file_name().unwrap())).unwrap();
        for (a, b) in o.to_luma8().as_raw().iter().zip(c.to_luma8().as_raw()) {
            let d = a.abs_diff(*b);
            sum_abs += u64::from(d);
            big += usize::from(d > 2);
            total += 1;
        }
        ours.push(o);
        theirs.push(c);
    }
    let mean = sum_abs as f64 / total as f64;
    let share = big as f64 / total as f64;
    println!(
        "images: mean |difference| {mean:.3} grey levels, {:.4} % of pixels differ by > 2",
        share * 100.0
    );
    assert!(mean < 0.5 && share < 0.005, "mean {mean}, share {share}");
    // Straightness of the board's rows and columns.
    let distorted: Vec<DynamicImage> = sources.iter().map(|(_, i)| i.clone()).collect();
    let (before, n0) = straightness(&distorted);
    let (after, n1) = straightness(&ours);
    let (cv_after, n2) = straightness(&theirs);
    println!(
        "straightness (RMS distance of corners to their row/column line): distorted {before:.3} px \
         ({n0} boards), Obscura {after:.3} px ({n1}), OpenCV {cv_after:.3} px ({n2})"
    );
    assert!(n0 >= 12 && n1 >= 12 && n2 >= 12, "{n0} {n1} {n2}");
    assert!(after < before / 3.0, "{after} vs distorted {before}");
    assert!(
        after <= cv_after * 1.05 + 0.002,
        "Obscura {after} vs OpenCV {cv_after}"
    );
}

#[test]
fn fisheye_maps_agree_with_cv_fisheye() {
    let tmp = tempfile::tempdir().unwrap();
    let camera = CameraFile {
        model: LensModel::KannalaBrandt4,
        image_size: [640, 480],
        pinhole: [250.0, 251.0, 321.3, 238.6, 0.0],
        distortion: vec![0.05, -0.01, 0.002, -3e-4],
        stddev: None,
        rms_px: None,
    };
    // A pinhole view of 100° horizontally (cv2.fisheye maps only to a pinhole).
    let half = 50.0_f64.to_radians();
    let f = 319.5 / half.tan();
    let new_camera = CameraFile {
        model: LensModel::Pinhole,
        image_size: [640, 480],
        pinhole: [f, f, 319.5, 239.5, 0.0],
        distortion: vec![],
        stddev: None,
        rms_px: None,
    };
    let (mapx, mapy) = cv2(tmp.path(), &camera, &new_camera, &[]);
    let mapping = OutputToSource {
        camera: SceneCamera::new(camera.pinhole().unwrap(), camera.distortion().unwrap()),
        target: target_of(&new_camera),
        row_offset: 0.0,
    };
    let (worst, compared) = worst_map_difference(&mapping, &mapx, &mapy);
    println!("kb4 map: worst difference to cv2.fisheye {worst:.2e} px over {compared} pixels");
    assert_eq!(compared, 640 * 480);
    assert!(worst <= MAP_TOLERANCE_PX, "{worst} px");
}
