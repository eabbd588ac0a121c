//! Image formation: the pinhole camera, field of view, the thin lens, lens distortion, and
//! [`model::Camera`] which chains intrinsics and distortion with their Jacobians; [`batch`]
//! runs projection and undistortion over slices of points.

pub mod batch;
pub mod distortion;
pub mod fov;
pub mod model;
pub mod pinhole;
pub mod thin_lens;
pub mod world_projection;
