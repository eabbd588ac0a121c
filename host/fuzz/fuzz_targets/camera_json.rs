//! Obscura's camera JSON: any bytes give a camera or an error; a camera round-trips.
//! The property: `props::camera_json` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::camera_json(data));
