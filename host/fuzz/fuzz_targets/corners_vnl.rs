//! corners.vnl: any bytes (and any board from the first two bytes) give corners or an error.
//! The property: `props::corners_vnl` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::corners_vnl(data));
