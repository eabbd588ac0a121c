//! Homography fit (normalised DLT) in f32 and f64: see [`obscura_core_fuzz::homography`] for
//! the contract asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    obscura_core_fuzz::homography::run::<f32>(data);
    obscura_core_fuzz::homography::run::<f64>(data);
});
