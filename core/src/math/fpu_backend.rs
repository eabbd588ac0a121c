//! Stub: [`FpuF32`].

/// Stub.
#[derive(Clone, Copy, Default, PartialEq, PartialOrd, Debug)]
pub struct FpuF32(pub f32);
