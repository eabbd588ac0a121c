//! The firmware on the emulated chips: the shared checks pass on the Cortex-M4F and the
//! Cortex-M3, their output equals the host's run of the same program line for line (so every
//! f32 and f64 result is bit-identical), and a fault can never pass.

use obscura_tests::firmware::{self, CHIPS, M3, M4F, records};

/// The host's run of the `checks` program: the reference the chips must reproduce exactly.
fn host_checks() -> String {
    let mut out = String::new();
    let ok = obscura_firmware_sim::programs::run_checks(&mut out);
    assert!(ok, "the shared checks fail on the host:\n{out}");
    out
}

#[test]
fn shared_checks_pass_on_both_chips_bit_identical_to_the_host() {
    let host = host_checks();
    let host_checks = records(&host, "CHECK");
    let host_digests = records(&host, "DIGEST");
    let mut summary = Vec::new();
    for chip in CHIPS {
        let dir =
            firmware::build(chip, &[]).unwrap_or_else(|e| panic!("build for {}: {e}", chip.target));
        let run = firmware::run(chip, &dir.join("checks")).expect("qemu runs");
        let (passed, failed) = firmware::summary(&run.stdout).unwrap_or((0, 0));
        summary.push(format!("{}: {passed} passed, {failed} failed", chip.name));
        assert!(
            run.passed(),
            "firmware checks on {} did not pass (status {:?}, timed out {}):\n{}\n{}",
            chip.name,
            run.status,
            run.timed_out,
            run.stdout,
            run.stderr
        );
        let chip_checks = records(&run.stdout, "CHECK");
        let chip_digests = records(&run.stdout, "DIGEST");
        assert_eq!(
            chip_checks.len(),
            host_checks.len(),
            "{}: number of checks",
            chip.name
        );
        let differing: Vec<String> = host_checks
            .iter()
            .zip(&chip_checks)
            .filter(|(h, c)| h != c)
            .map(|(h, c)| format!("host {}\n chip {}", h.join("|"), c.join("|")))
            .collect();
        assert!(
            differing.is_empty(),
            "{}: results differ from the host:\n{}",
            chip.name,
            differing.join("\n")
        );
        assert_eq!(
            chip_digests, host_digests,
            "{}: digests differ from the host",
            chip.name
        );
    }
    let line = summary.join("; ");
    println!("firmware checks: {line}");
    let _ = std::fs::create_dir_all(firmware::firmware_target_dir());
    let _ = std::fs::write(
        firmware::firmware_target_dir().join("checks-summary.txt"),
        format!("{line}\n"),
    );
}

#[test]
fn a_hard_fault_is_a_failure() {
    // eabihf code on the FPU-less M3 faults at its first floating-point instruction.
    let dir = firmware::build(M4F, &[]).expect("firmware builds");
    let run = firmware::run(M3, &dir.join("checks")).expect("qemu runs");
    assert!(
        !run.passed(),
        "an eabihf binary must not pass on the Cortex-M3"
    );
    assert!(
        run.stdout.contains("HARDFAULT|"),
        "the fault handler reports: {}",
        run.stdout
    );
    assert_eq!(run.status, Some(1));
}
