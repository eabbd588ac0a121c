//! `obscura render` end to end: images and truth.json written, `--explain` and `--dry-run`,
//! `--views`, and bad scenes failing with a message that names the field.

mod render_support;

use std::process::Command;

use obscura::formats::truth_json::read_truth;
use render_support::{MATTE, small_scene};

fn obscura() -> Command {
    Command::new(env!("CARGO_BIN_EXE_obscura"))
}

fn write_scene(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).expect("write scene");
    p
}

#[test]
fn renders_images_and_truth() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut text = small_scene("", MATTE, "");
    text.push_str("\n[[views.pose]]\nrvec = [0.1, -0.2, 0.0]\ntvec = [-0.09, -0.06, 0.6]\n");
    let scene = write_scene(dir.path(), &text);
    let out = dir.path().join("out");
    let o = obscura()
        .args([
            "render",
            scene.to_str().expect("utf8"),
            "--out",
            out.to_str().expect("utf8"),
            "--explain",
        ])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("effect plan of") && stdout.contains("skip  defocus"),
        "{stdout}"
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("[2/2] view_001.png: 35/35 corners visible"),
        "{stderr}"
    );
    let truth = read_truth(&out.join("truth.json")).expect("truth");
    assert_eq!(truth.views.len(), 2);
    for v in &truth.views {
        let img = obscura::imageio::load_grey(&out.join(&v.image)).expect("png");
        assert_eq!(
            (img.image.width(), img.image.height(), img.bit_depth),
            (320, 240, 8)
        );
    }
    assert!(
        truth
            .effect_plan
            .iter()
            .any(|s| s.stage == "noise" && !s.run)
    );

    // --views: only view 1.
    let out2 = dir.path().join("out2");
    let o = obscura()
        .args([
            "render",
            scene.to_str().expect("utf8"),
            "--out",
            out2.to_str().expect("utf8"),
            "--views",
            "1",
            "--quiet",
            "--jobs",
            "1",
        ])
        .output()
        .expect("run");
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let t2 = read_truth(&out2.join("truth.json")).expect("truth");
    assert_eq!(t2.views.len(), 1);
    assert_eq!(t2.views[0], truth.views[1]);
    assert_eq!(
        std::fs::read(out2.join("view_001.png")).expect("png"),
        std::fs::read(out.join("view_001.png")).expect("png"),
        "the same image with 1 thread and with all"
    );
    assert!(!out2.join("view_000.png").exists());
}

#[test]
fn dry_run_writes_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let scene = write_scene(dir.path(), &small_scene("", MATTE, ""));
    let out = dir.path().join("out");
    let o = obscura()
        .args([
            "render",
            scene.to_str().expect("utf8"),
            "--out",
            out.to_str().expect("utf8"),
            "--dry-run",
        ])
        .output()
        .expect("run");
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("run   quantise"));
    assert!(!out.exists());
}

#[test]
fn bad_scenes_and_arguments_fail_with_a_message() {
    let dir = tempfile::tempdir().expect("tmp");
    let scene = write_scene(
        dir.path(),
        &small_scene("", MATTE, "").replace("fx = 400.0", "fx = -1.0"),
    );
    let o = obscura()
        .args([
            "render",
            scene.to_str().expect("utf8"),
            "--out",
            dir.path().join("o").to_str().expect("utf8"),
        ])
        .output()
        .expect("run");
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("scene.toml: camera.fx: must be positive and finite, got -1"),
        "{err}"
    );
    let good = write_scene(dir.path(), &small_scene("", MATTE, ""));
    let o = obscura()
        .args([
            "render",
            good.to_str().expect("utf8"),
            "--out",
            dir.path().join("o").to_str().expect("utf8"),
            "--views",
            "3",
        ])
        .output()
        .expect("run");
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("view 3 does not exist"));
    let o = obscura()
        .args(["render", good.to_str().expect("utf8")])
        .output()
        .expect("run");
    assert!(!o.status.success(), "--out is required without --dry-run");
}
