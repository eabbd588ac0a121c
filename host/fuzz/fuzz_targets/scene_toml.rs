//! Scene TOML: any bytes give a scene or a `SceneError`, never a panic or a hang.
//! The property: `props::scene_toml` (shared with the corpus replay of `cargo test`).
#![no_main]
#[path = "../props/mod.rs"]
#[allow(dead_code)]
mod props;
libfuzzer_sys::fuzz_target!(|data: &[u8]| props::scene_toml(data));
