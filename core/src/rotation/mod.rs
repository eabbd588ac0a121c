//! Rotations: [`Rotation2`], [`Rotation3`] (an orthonormal matrix), [`UnitQuaternion`], and
//! the exponential and logarithm maps between rotation vectors r = θn̂ and rotations.
//!
//! | file                    | contents                                                      |
//! |-------------------------|---------------------------------------------------------------|
//! | `rotation2.rs`          | [`Rotation2`]: plane rotations                                 |
//! | `rotation3.rs`          | [`Rotation3`]: the type, composition, inverse, angles          |
//! | `rotation3_exp_log.rs`  | Rodrigues exp, log, axis–angle                                 |
//! | `orthonormal.rs`        | validation, projection onto SO(3), renormalisation policy      |
//! | `jacobian.rs`           | right Jacobian, its inverse, ∂(R(r)p)/∂r for the calibrator    |
//! | `quaternion.rs`         | [`UnitQuaternion`]: the type, Hamilton product, rotate, angle  |
//! | `quaternion_convert.rs` | matrix ↔ quaternion (largest pivot), exp, log, axis–angle      |
//! | `slerp.rs`, `arc.rs`    | interpolation; the rotation taking a to b                      |
//! | [`coefficients`]        | sin θ/θ, (1 − cos θ)/θ², … evaluated without cancellation      |
//!
//! Every operation is accurate near θ = 0 and θ = π (hard-cases ROT-1 … ROT-9); the shared
//! checks in `obscura_checks::rot` run the hard cases on the host and on the firmware.

mod arc;
pub mod coefficients;
#[cfg(feature = "defmt")]
mod defmt_impls;
mod jacobian;
mod orthonormal;
mod quaternion;
mod quaternion_convert;
mod rotation2;
mod rotation3;
mod rotation3_exp_log;
mod slerp;

pub use orthonormal::{
    ORTHONORMAL_TOL_F32, ORTHONORMAL_TOL_F64, default_orthonormal_tol, orthonormality_defect,
};
pub use quaternion::UnitQuaternion;
pub use rotation2::Rotation2;
pub use rotation3::Rotation3;
