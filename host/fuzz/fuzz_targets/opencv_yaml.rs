//! OpenCV YAML camera files: any bytes give a camera or an error; a camera round-trips
//! through the writer.
//! The property: `props::opencv_yaml` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::opencv_yaml(data));
