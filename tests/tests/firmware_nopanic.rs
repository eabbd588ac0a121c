//! No panics in the firmware: the `nopanic` firmware calls every operation of the cost table
//! (every lens model's project and undistort, 2D and 3D transforms, rotation exp/log, shading,
//! the homography fits) for f32/libm, f32/fpu, f32/micromath and f64, with inputs the optimiser
//! cannot see, and its panic handler calls a function that is defined nowhere. It links only if
//! the optimiser removed every panic path (release, LTO), and it must then run and exit 0.
//! A variant with a deliberate out-of-bounds index must fail to link, naming the symbol: the
//! method catches real panic paths.
//!
//! When the proof fails, the test rebuilds the firmware with an ordinary panic handler
//! (`nopanic-locate`) and names every remaining panic call site with its source lines.

use std::sync::Mutex;

use obscura_tests::firmware::{self, CHIPS, Chip, M4F, PanicSite, Profile};

/// The symbol the `nopanic` panic handler calls (see `firmware-sim/src/platform.rs`).
const MARKER: &str = "obscura_reachable_panic";

/// The variants of `nopanic` share one output file: the tests build and run them one at a
/// time.
static NOPANIC_BINARY: Mutex<()> = Mutex::new(());

/// The panic call sites of `nopanic` built with an ordinary panic handler (`features` added to
/// `nopanic-locate`).
fn locate(chip: Chip, features: &str) -> Result<Vec<PanicSite>, String> {
    let features = format!("nopanic-locate{features}");
    let dir = firmware::build_profile(
        chip,
        Profile::Release,
        &["--features", &features, "--bin", "nopanic"],
    )?;
    firmware::panic_sites(&dir.join("nopanic"))
}

fn describe(sites: &[PanicSite]) -> String {
    if sites.is_empty() {
        return "  (no call site found)".into();
    }
    sites
        .iter()
        .map(|s| {
            format!(
                "  {} calls {}\n    at {}",
                s.caller,
                s.callee,
                s.lines.join("\n    near ")
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
#[cfg_attr(
    not(feature = "qemu"),
    ignore = "needs qemu-system-arm: tests/run-all.sh installs it and runs this test (feature qemu)"
)]
fn the_firmware_entry_points_have_no_reachable_panic_on_either_chip() {
    let _one_at_a_time = NOPANIC_BINARY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut failures = Vec::new();
    for chip in CHIPS {
        match firmware::build(chip, &["--features", "nopanic", "--bin", "nopanic"]) {
            Ok(dir) => {
                let run = firmware::run(chip, &dir.join("nopanic")).expect("qemu runs");
                if run.status != Some(0) {
                    failures.push(format!(
                        "{}: nopanic links but does not run every operation successfully \
                         (status {:?}): {}",
                        chip.name, run.status, run.stderr
                    ));
                }
            }
            Err(e) => {
                let linker: Vec<&str> = e
                    .lines()
                    .filter(|l| l.contains(">>>") || l.contains("undefined symbol"))
                    .collect();
                failures.push(format!(
                    "{}: a panic path is reachable from the firmware's entry points (the \
                     no-panic build does not link):\n{}\nremaining panic call sites:\n{}",
                    chip.name,
                    linker.join("\n"),
                    locate(chip, "")
                        .map_or_else(|e| format!("  (cannot locate: {e})"), |s| describe(&s))
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_reachable_panic_fails_the_link_and_is_located() {
    let _one_at_a_time = NOPANIC_BINARY
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let err = firmware::build(M4F, &["--features", "deliberate-panic", "--bin", "nopanic"])
        .expect_err("a firmware with a reachable panic must not link");
    assert!(
        err.contains(&format!("undefined symbol: {MARKER}")),
        "the link must fail on the panic handler's undefined symbol, not elsewhere:\n{err}"
    );
    // The same firmware with an ordinary handler: the locator names the deliberate index.
    let sites = locate(M4F, ",deliberate-panic").expect("the locating build links");
    assert!(
        sites.iter().any(|s| s
            .lines
            .iter()
            .any(|l| l.contains("firmware-sim/src/bin/nopanic.rs"))),
        "the deliberate out-of-bounds index in nopanic.rs is among the panic sites:\n{}",
        describe(&sites)
    );
}
