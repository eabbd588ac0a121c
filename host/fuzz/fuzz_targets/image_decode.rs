//! Image decoding (PNG, JPEG): any bytes give a grey image within the size limit or an
//! error; never a panic or an allocation past the limit.
//! The property: `props::image_decode` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::image_decode(data));
