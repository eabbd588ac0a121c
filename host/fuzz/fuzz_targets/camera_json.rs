//! Obscura's camera JSON: any bytes give a camera or an error; a camera round-trips.
#![no_main]
use obscura::formats::camera_json::{parse_camera, to_json};
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_camera(text)
    {
        assert_eq!(
            parse_camera(&to_json(&cam)).ok().as_ref(),
            Some(&cam),
            "camera round trip"
        );
    }
});
