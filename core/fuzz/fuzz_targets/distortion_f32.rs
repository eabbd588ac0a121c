//! Projection and undistortion of every distortion model (OpenCV 4/5/8/12, Kannala-Brandt 4)
//! in f32: see [`obscura_core_fuzz::distortion`] for the contract asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    obscura_core_fuzz::distortion::run::<f32>(data);
});
