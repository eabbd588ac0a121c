//! OpenCV YAML camera files: any bytes give a camera or an error; a camera round-trips
//! through the writer.
#![no_main]
use obscura::formats::opencv_yaml::parse_opencv_yaml;
use obscura::formats::opencv_yaml::to_yaml;
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_opencv_yaml(text, "fuzz.yaml".as_ref())
    {
        let again = parse_opencv_yaml(&to_yaml(&cam), "again.yaml".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&cam), "OpenCV YAML round trip");
    }
});
