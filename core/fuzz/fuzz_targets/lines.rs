//! Line meet and point join in 2D, line–plane meet, plane–plane meet and the line through two
//! points in 3D, in f32 and f64: see [`obscura_core_fuzz::lines`] for the contract asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    obscura_core_fuzz::lines::run::<f32>(data);
    obscura_core_fuzz::lines::run::<f64>(data);
});
