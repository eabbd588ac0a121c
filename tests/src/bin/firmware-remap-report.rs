//! Regenerates the chip's lens-correction table `calib-data/firmware/remap.{json,md}`: runs the
//! `remap` firmware on the Cortex-M4F and the Cortex-M3 under QEMU and computes each path's
//! error against the exact f64 mapping on the host (`obscura_tests::remap_table`).
//!
//! Run from anywhere in the workspace: `cargo run -p obscura-tests --bin firmware-remap-report`.

fn main() {
    if let Err(e) = obscura_tests::remap_table::generate() {
        eprintln!("firmware-remap-report: {e}");
        std::process::exit(1);
    }
}
