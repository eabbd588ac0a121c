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
    build_profile(chip, Profile::Release, extra)
}

/// A build profile of the firmware.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// The workspace's `release` profile: opt-level 3, thin LTO, one codegen unit.
    Release,
    /// `release` at opt-level "s", as a profile of its own (`firmware-size`, defined on the
    /// command line with `--config`), so its binaries do not overwrite the release ones.
    Size,
    /// `release` at opt-level "z" (`firmware-min-size`).
    MinSize,
}

impl Profile {
    /// The cargo profile name (the output directory under the target triple).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Size => "firmware-size",
            Self::MinSize => "firmware-min-size",
        }
    }

    /// opt-level as written in the tables.
    #[must_use]
    pub const fn opt_level(self) -> &'static str {
        match self {
            Self::Release => "3",
            Self::Size => "s",
            Self::MinSize => "z",
        }
    }

    /// The cargo arguments that select (and, for the custom ones, define) the profile.
    fn args(self) -> Vec<String> {
        match self {
            Self::Release => vec!["--release".into()],
            Self::Size | Self::MinSize => vec![
                "--config".into(),
                format!("profile.{}.inherits=\"release\"", self.name()),
                "--config".into(),
                format!("profile.{}.opt-level=\"{}\"", self.name(), self.opt_level()),
                "--profile".into(),
                self.name().into(),
            ],
        }
    }
}

/// Builds the firmware for `chip` with `profile` (extra cargo arguments appended, e.g.
/// `--bin`, `--features`) and returns the directory holding the binaries.
///
/// # Errors
/// The cargo error output when the build fails.
pub fn build_profile(chip: Chip, profile: Profile, extra: &[&str]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "build",
            "-p",
            "obscura-firmware-sim",
            "--target",
            chip.target,
        ])
        .args(profile.args())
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
    Ok(firmware_target_dir().join(chip.target).join(profile.name()))
}

/// The directory of the LLVM tools of the active toolchain (`rustup component add
/// llvm-tools`): `llvm-size`, `llvm-objdump`, `llvm-nm`.
///
/// # Errors
/// When `rustc` cannot be run or the tools are not installed.
pub fn llvm_tools_dir() -> Result<PathBuf, String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .current_dir(workspace_root())
        .args(["--print", "sysroot"])
        .output()
        .map_err(|e| format!("cannot run rustc: {e}"))?;
    let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_owned();
    let host = rustc_host()?;
    let dir = Path::new(&sysroot)
        .join("lib/rustlib")
        .join(host)
        .join("bin");
    if dir.join("llvm-size").exists() {
        Ok(dir)
    } else {
        Err(format!(
            "{} has no llvm-size: run `rustup component add llvm-tools`",
            dir.display()
        ))
    }
}

fn rustc_host() -> Result<String, String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .current_dir(workspace_root())
        .arg("-vV")
        .output()
        .map_err(|e| format!("cannot run rustc: {e}"))?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
        .ok_or_else(|| "rustc -vV names no host".into())
}

/// Section sizes of a firmware binary (`llvm-size -A`), bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Size {
    /// `.vector_table`.
    pub vector_table: u64,
    /// `.text`.
    pub text: u64,
    /// `.rodata`.
    pub rodata: u64,
    /// `.data` (initialised RAM, stored in flash too).
    pub data: u64,
    /// `.bss` and `.uninit` (zeroed or uninitialised RAM).
    pub bss: u64,
}

impl Size {
    /// Flash: vector table + text + rodata + the load image of data.
    #[must_use]
    pub const fn flash(&self) -> u64 {
        self.vector_table + self.text + self.rodata + self.data
    }

    /// Static RAM: data + bss + uninit (the stack comes on top).
    #[must_use]
    pub const fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

/// The section sizes of `binary`, measured with `llvm-size -A`.
///
/// # Errors
/// When llvm-size is missing or fails.
pub fn size(binary: &Path) -> Result<Size, String> {
    let out = Command::new(llvm_tools_dir()?.join("llvm-size"))
        .arg("-A")
        .arg(binary)
        .output()
        .map_err(|e| format!("cannot run llvm-size: {e}"))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let mut s = Size::default();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let mut f = line.split_whitespace();
        let (Some(name), Some(bytes)) = (f.next(), f.next().and_then(|b| b.parse::<u64>().ok()))
        else {
            continue;
        };
        match name {
            ".vector_table" => s.vector_table += bytes,
            ".text" => s.text += bytes,
            ".rodata" => s.rodata += bytes,
            ".data" => s.data += bytes,
            ".bss" | ".uninit" => s.bss += bytes,
            _ => {}
        }
    }
    Ok(s)
}

/// A readable form of a legacy-mangled Rust symbol (`_ZN…E`): its path, without the hash;
/// other symbols are returned unchanged.
#[must_use]
pub fn demangle(symbol: &str) -> String {
    let Some(mut rest) = symbol.strip_prefix("_ZN") else {
        return symbol.to_owned();
    };
    let mut parts = Vec::new();
    while let Some(len_end) = rest.find(|c: char| !c.is_ascii_digit()) {
        let Ok(len) = rest[..len_end].parse::<usize>() else {
            break;
        };
        let Some(part) = rest.get(len_end..len_end + len) else {
            break;
        };
        parts.push(part);
        rest = &rest[len_end + len..];
    }
    if parts
        .last()
        .is_some_and(|p| p.len() == 17 && p.starts_with('h'))
    {
        parts.pop();
    }
    let mut out = parts.join("::");
    for (from, to) in [
        ("$LT$", "<"),
        ("$GT$", ">"),
        ("$u20$", " "),
        ("$C$", ","),
        ("$RF$", "&"),
        ("$BP$", "*"),
        ("$u7b$", "{"),
        ("$u7d$", "}"),
        ("$u27$", "'"),
        ("..", "::"),
    ] {
        out = out.replace(from, to);
    }
    out.strip_prefix('_').map_or(out.clone(), str::to_owned)
}

/// One call of a panic path that survived optimisation, located by the debug line tables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PanicSite {
    /// The function (symbol) that makes the call.
    pub caller: String,
    /// The panicking function it calls.
    pub callee: String,
    /// The source lines of the call, innermost first: the line of the call itself, then the
    /// workspace lines (`core/`, `firmware-sim/`) that lead to it within the same function.
    pub lines: Vec<String>,
}

/// The panic paths left in `binary` (a `nopanic-locate` build, which has a real panic handler):
/// from the panic entry points of `core::panicking`, the reverse call graph up to the first
/// function of the workspace, with the source line of each call (from `llvm-objdump -d -l`;
/// needs the `debug = 1` line tables of the release profile).
///
/// # Errors
/// When llvm-objdump is missing or fails.
pub fn panic_sites(binary: &Path) -> Result<Vec<PanicSite>, String> {
    let out = Command::new(llvm_tools_dir()?.join("llvm-objdump"))
        // Mangled names: they contain no `<`, `>` or `+`, which delimit the call targets.
        .args(["-d", "-l", "--no-show-raw-insn"])
        .arg(binary)
        .output()
        .map_err(|e| format!("cannot run llvm-objdump: {e}"))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let root = workspace_root();
    let root = root.to_string_lossy();
    // (callee → [(caller, recent source lines)])
    let mut calls: std::collections::BTreeMap<String, Vec<(String, Vec<String>)>> =
        std::collections::BTreeMap::new();
    let mut function = String::new();
    let mut recent: Vec<String> = Vec::new();
    for line in text.lines() {
        if let Some(name) = line.strip_suffix(">:").and_then(|l| l.split_once(" <")) {
            function = name.1.to_owned();
            recent.clear();
            continue;
        }
        if let Some(loc) = line.strip_prefix("; ") {
            if loc.starts_with('/') && loc.rsplit_once(':').is_some() {
                recent.push(loc.to_owned());
                if recent.len() > 64 {
                    recent.remove(0);
                }
            }
            continue;
        }
        let mut f = line.split_whitespace();
        let (Some(_addr), Some(op)) = (f.next(), f.next()) else {
            continue;
        };
        if !matches!(op, "bl" | "b" | "b.w" | "blx") {
            continue;
        }
        let Some(target) = line.split_once(" <").map(|(_, t)| t) else {
            continue;
        };
        let callee = target
            .split(['>', '+'])
            .next()
            .unwrap_or_default()
            .to_owned();
        if callee == function {
            continue;
        }
        let mut lines: Vec<String> = recent.iter().rev().take(1).cloned().collect();
        for l in recent.iter().rev().skip(1) {
            if l.starts_with(root.as_ref()) && !lines.contains(l) {
                lines.push(l.clone());
            }
            if lines.len() >= 6 {
                break;
            }
        }
        calls
            .entry(callee)
            .or_default()
            .push((function.clone(), lines));
    }
    // Legacy (`_ZN…`) and v0 (`_R…`) manglings both spell a path segment as <len><name>.
    let is_root = |name: &str| name.contains("4core9panicking");
    let in_workspace = |name: &str| {
        ["12obscura_core", "20obscura_firmware_sim", "7nopanic"]
            .iter()
            .any(|p| name.contains(p))
    };
    let mut sites = Vec::new();
    let mut seen: std::collections::BTreeSet<String> =
        calls.keys().filter(|c| is_root(c)).cloned().collect();
    let mut frontier: Vec<String> = seen.iter().cloned().collect();
    while let Some(callee) = frontier.pop() {
        for (caller, lines) in calls.get(&callee).map_or(&[][..], Vec::as_slice) {
            if is_root(caller) {
                continue;
            }
            if in_workspace(caller) {
                sites.push(PanicSite {
                    caller: demangle(caller),
                    callee: demangle(&callee),
                    lines: lines.clone(),
                });
            } else if seen.insert(caller.clone()) {
                frontier.push(caller.clone());
            }
        }
    }
    sites.sort_by(|a, b| (&a.lines, &a.caller).cmp(&(&b.lines, &b.caller)));
    sites.dedup_by(|a, b| a.lines == b.lines && a.callee == b.callee);
    Ok(sites)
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

/// The records of one kind (`"CHECK"`, `"DIGEST"`, `"COST"`, `"STACK"`), each as its fields
/// after the tag.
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
