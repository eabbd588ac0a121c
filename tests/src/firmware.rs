//! Building the firmware, running it under `qemu-system-arm`, and parsing its output.
//!
//! See the `obscura-firmware-sim` crate docs for the line protocol.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An emulated chip and the Rust target that runs on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chip {
    /// Short name for tables: "M4F", "M3".
    pub name: &'static str,
    /// Rust target triple.
    pub target: &'static str,
    /// QEMU `-machine`.
    pub machine: &'static str,
    /// QEMU `-cpu`.
    pub cpu: &'static str,
}

/// Cortex-M4 with single-precision FPU (MPS2 AN386).
pub const M4F: Chip = Chip {
    name: "M4F",
    target: "thumbv7em-none-eabihf",
    machine: "mps2-an386",
    cpu: "cortex-m4",
};

/// Cortex-M3 without FPU (MPS2 AN385).
pub const M3: Chip = Chip {
    name: "M3",
    target: "thumbv7m-none-eabi",
    machine: "mps2-an385",
    cpu: "cortex-m3",
};

/// Both chips.
pub const CHIPS: [Chip; 2] = [M4F, M3];

/// A firmware run must finish within this wall-clock time; anything longer is a hang.
pub const RUN_TIMEOUT: Duration = Duration::from_secs(300);

/// The workspace root.
#[must_use]
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
}

/// The target directory for firmware builds, separate from the host's so a nested cargo
/// invocation from a test never waits on the outer build's lock.
#[must_use]
pub fn firmware_target_dir() -> PathBuf {
    workspace_root().join("target").join("firmware")
}

/// Builds every firmware binary for `chip` in release mode (extra cargo arguments appended)
/// and returns the directory holding the binaries.
///
/// # Errors
/// The cargo error output when the build fails.
pub fn build(chip: Chip, extra: &[&str]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "build",
            "--release",
            "-p",
            "obscura-firmware-sim",
            "--target",
            chip.target,
        ])
        .args(extra)
        .env("CARGO_TARGET_DIR", firmware_target_dir())
        // The outer `cargo test` may set flags meant for the host.
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    Ok(firmware_target_dir().join(chip.target).join("release"))
}

/// What a firmware run produced.
#[derive(Debug)]
pub struct Run {
    /// Exit status (QEMU propagates the semihosting exit: 0 success, 1 failure).
    pub status: Option<i32>,
    /// Everything the firmware printed.
    pub stdout: String,
    /// QEMU's own messages.
    pub stderr: String,
    /// Whether the run was killed by [`RUN_TIMEOUT`].
    pub timed_out: bool,
}

impl Run {
    /// `true` for a successful exit that printed a final `SUMMARY|n|0` with n > 0.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.status == Some(0)
            && !self.timed_out
            && summary(&self.stdout).is_some_and(|(p, f)| p > 0 && f == 0)
    }
}

/// Runs `binary` on `chip` under QEMU with deterministic instruction counting, reading all of
/// its output (never through a pipe that closes early, which leaves QEMU spinning).
///
/// # Errors
/// When QEMU cannot be started.
pub fn run(chip: Chip, binary: &Path) -> Result<Run, String> {
    let mut child = Command::new("qemu-system-arm")
        .args(["-machine", chip.machine, "-cpu", chip.cpu, "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-icount", "shift=10,align=off,sleep=off"])
        .arg("-kernel")
        .arg(binary)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start qemu-system-arm (is it installed?): {e}"))?;
    let mut stdout_pipe = child.stdout.take().ok_or("no stdout pipe")?;
    let mut stderr_pipe = child.stderr.take().ok_or("no stderr pipe")?;
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stdout_pipe, &mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr_pipe, &mut s);
        s
    });
    let start = Instant::now();
    let mut timed_out = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status.code(),
            Ok(None) if start.elapsed() > RUN_TIMEOUT => {
                let _ = child.kill();
                timed_out = true;
                break child.wait().ok().and_then(|s| s.code());
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => return Err(format!("waiting for qemu: {e}")),
        }
    };
    let stdout = out_reader.join().unwrap_or_default();
    let stderr = err_reader.join().unwrap_or_default();
    Ok(Run {
        status,
        stdout,
        stderr,
        timed_out,
    })
}

/// The `(passed, failed)` of the last `SUMMARY` line.
#[must_use]
pub fn summary(output: &str) -> Option<(u32, u32)> {
    let line = output.lines().rev().find(|l| l.starts_with("SUMMARY|"))?;
    let mut f = line.split('|').skip(1);
    Some((f.next()?.parse().ok()?, f.next()?.parse().ok()?))
}

/// The records of one kind (`"CHECK"`, `"DIGEST"`, `"COST"`), each as its fields after the tag.
#[must_use]
pub fn records<'a>(output: &'a str, tag: &str) -> Vec<Vec<&'a str>> {
    output
        .lines()
        .filter_map(|l| {
            let mut fields = l.split('|');
            (fields.next() == Some(tag)).then(|| fields.collect())
        })
        .collect()
}
