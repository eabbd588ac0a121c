//! The suites of this package that need something outside Rust, one ignored test each while
//! its feature is off: on a machine with only Rust, `cargo test` passes the pure-Rust suites
//! and lists each of these as ignored with what it needs, on one line. `tests/run-all.sh`
//! installs QEMU and runs the suites themselves (`--features obscura-tests/external-tools`);
//! with the feature on, this file builds no test.

obscura_tests::suite_needs!(
    firmware,
    features = ["qemu"],
    "needs qemu-system-arm: tests/run-all.sh installs it and runs this suite (feature qemu)"
);
obscura_tests::suite_needs!(
    firmware_memory,
    features = ["qemu"],
    "needs qemu-system-arm: tests/run-all.sh installs it and runs this suite (feature qemu)"
);
obscura_tests::suite_needs!(
    firmware_remap,
    features = ["qemu"],
    "needs qemu-system-arm: tests/run-all.sh installs it and runs this suite (feature qemu)"
);
