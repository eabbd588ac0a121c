//! Aliases for the common scalar instantiations: `…F32` for firmware, `…F64` for hosts.

use crate::camera::pinhole::Pinhole;
use crate::camera::thin_lens::ThinLens;
use crate::homog::{Homog2, Homog3, Line2, Line3, ParametricLine3, Plane3};
use crate::rotation::{Rotation2, Rotation3, UnitQuaternion};
use crate::transform2::{Affine2, Homography2, Rigid2, Similarity2, Translation2};
use crate::transform3::{Affine3, Projective3, Rigid3, Similarity3, Translation3};

macro_rules! aliases {
    ($($generic:ident => $f32:ident, $f64:ident;)*) => {$(
        #[doc = concat!("[`", stringify!($generic), "`] in `f32` (firmware).")]
        pub type $f32 = $generic<f32>;
        #[doc = concat!("[`", stringify!($generic), "`] in `f64` (hosts).")]
        pub type $f64 = $generic<f64>;
    )*};
}

aliases! {
    Homog2 => Homog2F32, Homog2F64;
    Homog3 => Homog3F32, Homog3F64;
    Line2 => Line2F32, Line2F64;
    Line3 => Line3F32, Line3F64;
    ParametricLine3 => ParametricLine3F32, ParametricLine3F64;
    Plane3 => Plane3F32, Plane3F64;
    Rotation2 => Rotation2F32, Rotation2F64;
    Rotation3 => Rotation3F32, Rotation3F64;
    UnitQuaternion => UnitQuaternionF32, UnitQuaternionF64;
    Translation2 => Translation2F32, Translation2F64;
    Rigid2 => Rigid2F32, Rigid2F64;
    Similarity2 => Similarity2F32, Similarity2F64;
    Affine2 => Affine2F32, Affine2F64;
    Homography2 => Homography2F32, Homography2F64;
    Translation3 => Translation3F32, Translation3F64;
    Rigid3 => Rigid3F32, Rigid3F64;
    Similarity3 => Similarity3F32, Similarity3F64;
    Affine3 => Affine3F32, Affine3F64;
    Projective3 => Projective3F32, Projective3F64;
    Pinhole => PinholeF32, PinholeF64;
    ThinLens => ThinLensF32, ThinLensF64;
}
