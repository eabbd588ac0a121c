//! corners.json: any bytes give a corners file or a `CornersJsonError`; a file that parses
//! writes back to text that parses to the same value.
//! The property: `props::corners_json` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::corners_json(data));
