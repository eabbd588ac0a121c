//! mrcal .cameramodel: any bytes give a camera or an error; a camera round-trips through
//! the writer.
#![no_main]
use obscura::formats::cameramodel::parse_cameramodel;
use obscura::formats::cameramodel::to_cameramodel;
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(cam) = parse_cameramodel(text, "fuzz.cameramodel".as_ref())
        && let Ok(written) = to_cameramodel(&cam)
    {
        let again = parse_cameramodel(&written, "again.cameramodel".as_ref());
        assert_eq!(again.ok().as_ref(), Some(&cam), ".cameramodel round trip");
    }
});
