//! Homogeneous primitives: 2D points and lines, 3D points, planes and lines.
//!
//! Points at infinity, the line at infinity and the plane at infinity are ordinary values of
//! these types; only the conversion to inhomogeneous coordinates can fail.

mod homog2;
mod homog3;
mod line2;
mod line3;
mod plane3;

pub use homog2::Homog2;
pub use homog3::Homog3;
pub use line2::Line2;
pub use line3::Line3;
pub use plane3::Plane3;
