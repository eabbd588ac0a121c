//! Image formation: the pinhole camera, field of view, the thin lens, and lens distortion.

pub mod distortion;
pub mod fov;
pub mod pinhole;
pub mod thin_lens;
