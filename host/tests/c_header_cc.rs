//! `obscura calibrate --c-header`: the initialisers compile against the C interface's
//! `core/capi/obscura.h` with the system `cc` (test gate `c-compiler`), and the values a C
//! program reads from them are the calibrated camera's bit for bit (f64) and its nearest f32.

use std::path::Path;
use std::process::Command;

use obscura::formats::camera_json::parse_camera;

#[test]
fn c_initialisers_compile_and_hold_the_camera_bit_for_bit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let tmp = tempfile::tempdir().unwrap();
    let (json, header) = (tmp.path().join("c.json"), tmp.path().join("right-cam.h"));
    let out = Command::new(env!("CARGO_BIN_EXE_obscura"))
        .current_dir(&root)
        .args([
            "calibrate",
            "--corners",
            "calib-data/calibrate/right_corners.json",
            "--square",
            "1",
        ])
        .arg("--out")
        .arg(&json)
        .arg("--c-header")
        .arg(&header)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let camera = parse_camera(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let main = tmp.path().join("main.c");
    std::fs::write(
        &main,
        "#include <stdio.h>\n#include \"right-cam.h\"\nint main(void) {\n\
         const obscura_camera *c = &right_cam_camera; const obscura_camera_f32 *f = &right_cam_camera_f32;\n\
         printf(\"%u %u %u\\n\", (unsigned)c->model, (unsigned)c->width, (unsigned)c->height);\n\
         printf(\"%a %a %a %a %a\\n\", c->fx, c->fy, c->cx, c->cy, c->skew);\n\
         for (int i = 0; i < 12; i++) { printf(\"%a \", c->distortion[i]); }\n printf(\"\\n\");\n\
         printf(\"%a %a\\n\", (double)f->fx, (double)f->distortion[0]);\n return 0; }\n",
    )
    .unwrap();
    let exe = tmp.path().join("main");
    let cc = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(&main)
        .arg("-I")
        .arg(tmp.path())
        .arg("-I")
        .arg(root.join("core/capi"))
        .output()
        .unwrap_or_else(|e| panic!("cannot run cc (a C compiler is required): {e}"));
    assert!(
        cc.status.success(),
        "{}",
        String::from_utf8_lossy(&cc.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    let text = String::from_utf8(run.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // %a is exact: parse the hex floats back.
    let hex = |s: &str| -> f64 {
        let s = s.trim();
        let (neg, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
        let s = s.strip_prefix("0x").unwrap();
        let (mant, exp) = s.split_once('p').unwrap();
        let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
        let mut v = i64::from_str_radix(int, 16).unwrap() as f64;
        for (k, ch) in frac.chars().enumerate() {
            v += f64::from(ch.to_digit(16).unwrap()) * 16f64.powi(-(k as i32 + 1));
        }
        let v = v * 2f64.powi(exp.parse().unwrap());
        if neg { -v } else { v }
    };
    let [w, h] = camera.image_size;
    assert_eq!(lines[0], format!("2 {w} {h}"), "model opencv5 = 2");
    let k: Vec<f64> = lines[1].split_whitespace().map(hex).collect();
    assert_eq!(k, camera.pinhole.to_vec());
    let d: Vec<f64> = lines[2].split_whitespace().map(hex).collect();
    assert_eq!(&d[..camera.distortion.len()], camera.distortion.as_slice());
    assert!(d[camera.distortion.len()..].iter().all(|&x| x == 0.0));
    let f: Vec<f64> = lines[3].split_whitespace().map(hex).collect();
    assert_eq!(f[0], f64::from(camera.pinhole[0] as f32));
    assert_eq!(f[1], f64::from(camera.distortion[0] as f32));
}
