//! Undistorted images: the output camera ([`target`]), the map from output to source pixels
//! ([`mapping`]), and resampling whole images of any depth and channel count ([`mod@resample`]).
//!
//! The output is an ideal camera without distortion seeing from the same centre and with the
//! same orientation as the calibrated one: a **pinhole** (straight lines stay straight), or an
//! **equidistant** projection r = f·θ for fields of view a pinhole cannot show (a fisheye's 180°).
//! Every output pixel takes the value of the source image at the projection, through the
//! calibrated camera, of its ray ([`mapping::OutputToSource`]): the lens is evaluated forward,
//! exactly, per pixel, in f64.
//!
//! Pixel convention: (0, 0) is the centre of the top-left pixel, in source and output alike.

pub mod mapping;
pub mod resample;
pub mod target;

pub use mapping::OutputToSource;
pub use resample::{Interpolation, resample};
pub use target::{Projection, Target, TargetError, TargetSpec, choose_target};
