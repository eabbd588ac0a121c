//! corners.json: any bytes give a corners file or a `CornersJsonError`; a file that parses
//! writes back to text that parses to the same value.
#![no_main]
use obscura::formats::corners_json::{parse_corners, to_json};
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(file) = parse_corners(text, "fuzz.json".as_ref())
    {
        let again = parse_corners(&to_json(&file), "again.json".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&file), "corners.json round trip");
    }
});
