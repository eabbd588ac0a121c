//! Rotation exp/log (matrix and quaternion) in f32 and f64: see
//! [`obscura_core_fuzz::rotation`] for the contract asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    obscura_core_fuzz::rotation::run::<f32>(data);
    obscura_core_fuzz::rotation::run::<f64>(data);
});
