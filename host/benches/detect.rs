//! `cargo bench -p obscura --bench detect`: Obscura's checkerboard detector beside OpenCV's
//! (`findChessboardCorners` + `cornerSubPix`, via `calib-data/detect/opencv_detect.py` and
//! `/usr/bin/python3`) in one run, single-threaded.
//!
//! * Speed: ms per image (detection + refinement, decoding excluded), median over repetitions,
//!   on the 13 OpenCV photos (640×480) and on synthetic renders.
//! * Accuracy: RMS error against the exact truth on synthetic renders (tests/support/synth.rs:
//!   the clean 1280×960 default scene with barrel distortion, blur σ ∈ {0.7, 1.5, 3}, noise
//!   1–3 DN, 640×480 scenes at many sub-pixel phases), and the RMS difference between the two
//!   detectors on the photos.
//!
//! Environment: `OBSCURA_BENCH_REPS` (default 15) repetitions per image for Obscura, a third of
//! that (at least 3) for OpenCV.

#[path = "../tests/support/synth.rs"]
#[allow(missing_docs)]
mod synth;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use obscura::detect::{BoardSize, Detector};
use obscura::imageio::{ImageF32, PngDepth, load_grey, save_png};
use obscura::stats::median;
use synth::{Scene, camera_homography, default_scene, error_stats, match_errors};

struct Case {
    group: String,
    path: PathBuf,
    image: ImageF32,
    truth: Option<Vec<[f64; 2]>>,
    ours: Option<Vec<[f64; 2]>>,
    ours_ms: f64,
    ours_min_ms: f64,
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument is ignored.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let reps: usize = std::env::var("OBSCURA_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15)
        .max(1);
    let out_dir = std::env::temp_dir().join(format!("obscura-bench-detect-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).expect("temp dir");
    let board = BoardSize::new(9, 6).expect("board");

    let mut cases: Vec<Case> = Vec::new();
    let mut photos: Vec<PathBuf> = std::fs::read_dir(root.join("calib-data/photos/opencv-right"))
        .expect("photos")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jpg"))
        .collect();
    photos.sort();
    for p in photos {
        let image = load_grey(&p).expect("photo").image;
        cases.push(Case {
            group: "photos 640x480".into(),
            path: p,
            image,
            truth: None,
            ours: None,
            ours_ms: 0.0,
            ours_min_ms: 0.0,
        });
    }
    let mut synthetic: Vec<(String, Scene)> = Vec::new();
    for v in 0..2 {
        synthetic.push(("clean 1280x960 barrel".into(), default_scene(v)));
        for blur in [0.7, 1.5, 3.0] {
            let mut s = default_scene(v);
            s.blur_sigma = blur;
            synthetic.push((format!("blur {blur} 1280x960"), s));
        }
        for noise in [1.0, 2.0, 3.0] {
            let mut s = default_scene(v);
            s.noise = noise;
            synthetic.push((format!("noise {noise} DN 1280x960"), s));
        }
    }
    for k in 0..6u32 {
        let (dx, dy) = (f64::from(k) * 0.173, f64::from(k) * 0.291);
        let hm = camera_homography(
            9,
            6,
            800.0,
            [319.5 + dx, 239.5 + dy],
            24.0,
            0.2,
            0.3,
            0.4 + 0.05 * f64::from(k),
            [0.0, 0.0],
        );
        let mut s = Scene::new(640, 480, 9, 6, hm);
        s.noise = 1.0;
        s.seed = u64::from(k);
        synthetic.push(("640x480 phases, 1 DN".into(), s));
    }
    for (k, (group, scene)) in synthetic.into_iter().enumerate() {
        let r = scene.render();
        let path = out_dir.join(format!("synthetic-{k:02}.png"));
        save_png(&path, &r.image, PngDepth::Eight).expect("write png");
        // Re-read so both detectors see the same 8-bit data.
        let image = load_grey(&path).expect("read png").image;
        cases.push(Case {
            group,
            path,
            image,
            truth: Some(r.truth),
            ours: None,
            ours_ms: 0.0,
            ours_min_ms: 0.0,
        });
    }

    // Obscura, one thread, buffers reused as in the CLI.
    let mut det = Detector::default();
    for c in &mut cases {
        let mut times = Vec::with_capacity(reps);
        let mut result = None;
        for _ in 0..reps {
            let t = Instant::now();
            let r = std::hint::black_box(det.detect(std::hint::black_box(&c.image), board));
            times.push(t.elapsed().as_secs_f64() * 1e3);
            result = Some(r);
        }
        c.ours_ms = median(&mut times);
        c.ours_min_ms = times.first().copied().unwrap_or(f64::NAN);
        c.ours = result
            .and_then(|r| r.ok())
            // Compared with OpenCV's whole boards corner by corner: full boards only.
            .filter(|b| b.is_full())
            .map(|b| b.corners.iter().map(|k| k.position).collect());
    }

    // OpenCV.
    let cv_json = out_dir.join("opencv.json");
    let cv_reps = (reps / 3).max(3);
    let status = Command::new("/usr/bin/python3")
        .arg(root.join("calib-data/detect/opencv_detect.py"))
        .args(["--board", "9x6", "--reps", &cv_reps.to_string(), "--out"])
        .arg(&cv_json)
        .args(cases.iter().map(|c| c.path.clone()))
        .status();
    let cv: Option<serde_json::Value> = match status {
        Ok(s) if s.success() => std::fs::read_to_string(&cv_json)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok()),
        other => {
            eprintln!("OpenCV comparison skipped: /usr/bin/python3 with cv2 failed ({other:?})");
            None
        }
    };
    let cv_entry = |p: &Path| -> Option<(Vec<[f64; 2]>, f64, f64)> {
        let images = cv.as_ref()?["images"].as_array()?;
        let e = images
            .iter()
            .find(|e| e["image"].as_str() == Some(&*p.display().to_string()))?;
        let ms = e["find_ms"].as_f64()? + e["subpix_ms"].as_f64()?;
        let min_ms = e["total_min_ms"].as_f64()?;
        if e["found"] != true {
            return Some((Vec::new(), ms, min_ms));
        }
        let pts = e["corners"]
            .as_array()?
            .iter()
            .filter_map(|q| Some([q[0].as_f64()?, q[1].as_f64()?]))
            .collect();
        Some((pts, ms, min_ms))
    };

    println!();
    println!(
        "Checkerboard 9x6: Obscura vs OpenCV {} (findChessboardCorners + cornerSubPix), one thread",
        cv.as_ref()
            .and_then(|v| v["cv2_version"].as_str())
            .unwrap_or("n/a")
    );
    println!(
        "{:<24} {:>4} {:>8} {:>8} {:>7} {:>8} {:>8} {:>7} {:>12} {:>12} {:>10}",
        "images",
        "n",
        "ours ms",
        "cv ms",
        "cv/ours",
        "ours min",
        "cv min",
        "ratio",
        "ours RMS px",
        "cv RMS px",
        "found o/cv"
    );
    let mut groups: Vec<String> = Vec::new();
    for c in &cases {
        if !groups.contains(&c.group) {
            groups.push(c.group.clone());
        }
    }
    for g in &groups {
        let sel: Vec<&Case> = cases.iter().filter(|c| &c.group == g).collect();
        let mut ours_ms: Vec<f64> = sel.iter().map(|c| c.ours_ms).collect();
        let mut cv_ms: Vec<f64> = sel
            .iter()
            .filter_map(|c| cv_entry(&c.path).map(|e| e.1))
            .collect();
        let mut ours_min: Vec<f64> = sel.iter().map(|c| c.ours_min_ms).collect();
        let mut cv_min: Vec<f64> = sel
            .iter()
            .filter_map(|c| cv_entry(&c.path).map(|e| e.2))
            .collect();
        let (mut ours_err, mut cv_err, mut diff) = (Vec::new(), Vec::new(), Vec::new());
        let (mut found_o, mut found_cv) = (0, 0);
        for c in &sel {
            let cvp = cv_entry(&c.path).map(|e| e.0).filter(|v| !v.is_empty());
            found_o += usize::from(c.ours.is_some());
            found_cv += usize::from(cvp.is_some());
            if let Some(t) = &c.truth {
                if let Some(o) = &c.ours {
                    ours_err.extend(o.iter().zip(t).map(|(p, q)| [p[0] - q[0], p[1] - q[1]]));
                }
                if let Some(e) = cvp.as_ref().and_then(|v| match_errors(t, v)) {
                    cv_err.extend(e);
                }
            } else if let (Some(o), Some(v)) = (&c.ours, &cvp)
                && let Some(e) = match_errors(o, v)
            {
                diff.extend(e);
            }
        }
        let om = median(&mut ours_ms);
        let cm = median(&mut cv_ms);
        let omin = median(&mut ours_min);
        let cmin = median(&mut cv_min);
        let rms = |e: &[[f64; 2]]| {
            if e.is_empty() {
                f64::NAN
            } else {
                error_stats(e).0
            }
        };
        let (o_rms, c_rms) = if sel.iter().any(|c| c.truth.is_some()) {
            (
                format!("{:.4}", rms(&ours_err)),
                format!("{:.4}", rms(&cv_err)),
            )
        } else {
            (format!("diff {:.3}", rms(&diff)), String::from("-"))
        };
        println!(
            "{g:<24} {:>4} {om:>8.2} {cm:>8.2} {:>7.1} {omin:>8.2} {cmin:>8.2} {:>7.1} {o_rms:>12} {c_rms:>12} {:>5}/{}",
            sel.len(),
            cm / om,
            cmin / omin,
            found_o,
            found_cv
        );
    }
    println!(
        "ms: median over images of the per-image median over repetitions ({reps} Obscura, {cv_reps} OpenCV);"
    );
    println!(
        "min: the same with the per-image fastest repetition (robust to other load on the machine)."
    );
    println!(
        "RMS: corner error against the exact truth; for the photos, RMS difference between the two detectors."
    );
    let _ = std::fs::remove_dir_all(&out_dir);
}
