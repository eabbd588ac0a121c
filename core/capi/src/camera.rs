//! From a C camera to the core's [`Camera`] of its lens model, and the operations of the
//! interface on it. Safe code: the pointers are dealt with in [`crate::ffi`].
//!
//! Every call validates the camera as `obscura_camera_check` does (the C struct is plain data
//! that the caller may have changed since), then builds the concrete core camera — the same
//! `Camera<S, OpenCv5<S>>` (etc.) a Rust program would build — and calls its method, so the
//! results are the Rust API's, bit for bit.

use obscura_core::camera::distortion::{
    Distortion, KannalaBrandt4, NoDistortion, OpenCv4, OpenCv5, OpenCv8, OpenCv12, UndistortOptions,
};
use obscura_core::linalg::{Point2, Point3};
use obscura_core::{Camera, Error, Pinhole, Real};

use crate::types::obscura_model_code::*;
use crate::types::{OBSCURA_MAX_DISTORTION, obscura_camera, obscura_camera_f32, obscura_model};

/// What a C camera struct holds, whatever its scalar type.
pub trait CameraParams {
    /// The scalar of the camera and of the computation.
    type Scalar: Real;
    /// The lens model number.
    fn model(&self) -> obscura_model;
    /// (width, height) in pixels.
    fn size(&self) -> (u32, u32);
    /// (fx, fy, cx, cy, skew).
    fn pinhole(&self) -> [Self::Scalar; 5];
    /// The distortion coefficients, OpenCV's order.
    fn distortion(&self) -> &[Self::Scalar; OBSCURA_MAX_DISTORTION];
}

impl CameraParams for obscura_camera {
    type Scalar = f64;
    fn model(&self) -> obscura_model {
        self.model
    }
    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
    fn pinhole(&self) -> [f64; 5] {
        [self.fx, self.fy, self.cx, self.cy, self.skew]
    }
    fn distortion(&self) -> &[f64; OBSCURA_MAX_DISTORTION] {
        &self.distortion
    }
}

impl CameraParams for obscura_camera_f32 {
    type Scalar = f32;
    fn model(&self) -> obscura_model {
        self.model
    }
    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
    fn pinhole(&self) -> [f32; 5] {
        [self.fx, self.fy, self.cx, self.cy, self.skew]
    }
    fn distortion(&self) -> &[f32; OBSCURA_MAX_DISTORTION] {
        &self.distortion
    }
}

/// An operation on a core camera of any lens model.
pub trait CameraOp<S: Real> {
    /// What the operation returns.
    type Output;
    /// Runs the operation on `camera`.
    ///
    /// # Errors
    /// The core's error.
    fn apply<D: Distortion<S, N>, const N: usize>(
        self,
        camera: &Camera<S, D>,
    ) -> Result<Self::Output, Error>;
}

/// The first `N` coefficients.
fn first<S: Real, const N: usize>(k: &[S; OBSCURA_MAX_DISTORTION]) -> [S; N] {
    core::array::from_fn(|i| k.get(i).copied().unwrap_or(S::ZERO))
}

/// Validates `params` and runs `op` on the core camera of its model.
///
/// # Errors
/// [`Error::InvalidParameter`] for an image size of 0, an unknown model, or intrinsics or
/// coefficients the core's constructors reject; otherwise the error of `op`.
pub fn with_camera<C: CameraParams, O: CameraOp<C::Scalar>>(
    params: &C,
    op: O,
) -> Result<O::Output, Error> {
    let (width, height) = params.size();
    if width == 0 || height == 0 {
        return Err(Error::InvalidParameter);
    }
    let pinhole = Pinhole::try_from_params(params.pinhole())?;
    let k = params.distortion();
    let model = params.model();
    if model == OBSCURA_MODEL_PINHOLE as obscura_model {
        op.apply(&Camera::new(pinhole, NoDistortion::new()))
    } else if model == OBSCURA_MODEL_OPENCV4 as obscura_model {
        op.apply(&Camera::new(pinhole, OpenCv4::try_new(first(k))?))
    } else if model == OBSCURA_MODEL_OPENCV5 as obscura_model {
        op.apply(&Camera::new(pinhole, OpenCv5::try_new(first(k))?))
    } else if model == OBSCURA_MODEL_OPENCV8 as obscura_model {
        op.apply(&Camera::new(pinhole, OpenCv8::try_new(first(k))?))
    } else if model == OBSCURA_MODEL_OPENCV12 as obscura_model {
        op.apply(&Camera::new(pinhole, OpenCv12::try_new(first(k))?))
    } else if model == OBSCURA_MODEL_KB4 as obscura_model {
        op.apply(&Camera::new(pinhole, KannalaBrandt4::try_new(first(k))?))
    } else {
        Err(Error::InvalidParameter)
    }
}

/// Nothing: the camera's validation alone (`obscura_camera_check`).
pub struct Check;

impl<S: Real> CameraOp<S> for Check {
    type Output = ();
    fn apply<D: Distortion<S, N>, const N: usize>(self, _: &Camera<S, D>) -> Result<(), Error> {
        Ok(())
    }
}

/// [`Camera::project`] of a camera-frame point.
pub struct Project<S>(pub [S; 3]);

impl<S: Real> CameraOp<S> for Project<S> {
    type Output = [S; 2];
    fn apply<D: Distortion<S, N>, const N: usize>(
        self,
        camera: &Camera<S, D>,
    ) -> Result<[S; 2], Error> {
        let [x, y, z] = self.0;
        let uv = camera.project(&Point3::new(x, y, z))?;
        Ok([uv.x, uv.y])
    }
}

/// [`Camera::unproject`] of a pixel with the default options (iteration cap
/// [`obscura_core::camera::distortion::DEFAULT_MAX_ITERATIONS`], tolerance: the precision of
/// the scalar).
pub struct Unproject<S>(pub [S; 2]);

impl<S: Real> CameraOp<S> for Unproject<S> {
    type Output = [S; 3];
    fn apply<D: Distortion<S, N>, const N: usize>(
        self,
        camera: &Camera<S, D>,
    ) -> Result<[S; 3], Error> {
        let [u, v] = self.0;
        let ray = camera.unproject(&Point2::new(u, v), &UndistortOptions::default())?;
        Ok([ray.x, ray.y, ray.z])
    }
}

/// Projects points `0..n` of `input` with one camera, handing each result to `output`: the
/// batch form, which validates and builds the camera once for all the points.
pub struct ProjectEach<I, O> {
    /// Number of points.
    pub n: usize,
    /// The i-th camera-frame point.
    pub input: I,
    /// Receives the i-th result.
    pub output: O,
}

impl<S: Real, I: FnMut(usize) -> [S; 3], O: FnMut(usize, Result<[S; 2], Error>)> CameraOp<S>
    for ProjectEach<I, O>
{
    type Output = ();
    fn apply<D: Distortion<S, N>, const N: usize>(
        mut self,
        camera: &Camera<S, D>,
    ) -> Result<(), Error> {
        for i in 0..self.n {
            let p = (self.input)(i);
            let r = if p.iter().all(|v| v.is_finite()) {
                Project(p).apply(camera)
            } else {
                Err(Error::NotFinite)
            };
            (self.output)(i, r);
        }
        Ok(())
    }
}

/// Unprojects pixels `0..n` of `input` with one camera (the batch form of [`Unproject`]).
pub struct UnprojectEach<I, O> {
    /// Number of pixels.
    pub n: usize,
    /// The i-th pixel.
    pub input: I,
    /// Receives the i-th result.
    pub output: O,
}

impl<S: Real, I: FnMut(usize) -> [S; 2], O: FnMut(usize, Result<[S; 3], Error>)> CameraOp<S>
    for UnprojectEach<I, O>
{
    type Output = ();
    fn apply<D: Distortion<S, N>, const N: usize>(
        mut self,
        camera: &Camera<S, D>,
    ) -> Result<(), Error> {
        for i in 0..self.n {
            let p = (self.input)(i);
            let r = if p.iter().all(|v| v.is_finite()) {
                Unproject(p).apply(camera)
            } else {
                Err(Error::NotFinite)
            };
            (self.output)(i, r);
        }
        Ok(())
    }
}
