//! Scene TOML: any bytes give a scene or a `SceneError`, never a panic or a hang.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = obscura::scene::parse_scene(text, "fuzz.toml".as_ref());
    }
});
