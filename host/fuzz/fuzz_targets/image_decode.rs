//! Image decoding (PNG, JPEG): any bytes give a grey image within the size limit or an
//! error; never a panic or an allocation past the limit.
#![no_main]
use obscura::imageio::{MAX_PIXELS, decode_grey};
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(img) = decode_grey(data) {
        let px = img.image.width() as u64 * img.image.height() as u64;
        assert!(px <= MAX_PIXELS);
    }
});
