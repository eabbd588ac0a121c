//! Rotations: [`Rotation2`], [`Rotation3`] (an orthonormal matrix), [`UnitQuaternion`], and
//! the exponential and logarithm maps between rotation vectors r = θn̂ and rotations.

mod quaternion;
mod rotation2;
mod rotation3;

pub use quaternion::UnitQuaternion;
pub use rotation2::Rotation2;
pub use rotation3::Rotation3;
