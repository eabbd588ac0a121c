//! [`SceneCamera`]: the scene's pinhole intrinsics and a distortion model chosen at run time,
//! projecting and unprojecting through `obscura_core`'s [`Camera`].
//!
//! Projection goes through [`Camera::project_world`] of the concrete model (so the truth is
//! exactly the core's projection), and for the Kannala-Brandt fisheye also through
//! [`KannalaBrandt4::project_ray`] for points at or beyond 90° off-axis (Z ≤ 0), which a
//! normalised point cannot represent. Unprojection is [`Camera::unproject`], or
//! [`KannalaBrandt4::unproject_ray`] for the fisheye (rays beyond 90° included).

use obscura_core::camera::batch::PointStatus;
use obscura_core::camera::distortion::UndistortOptions;
use obscura_core::linalg::{Point2, Point3, Vector3};
use obscura_core::{AnyDistortion, Camera, Error, KannalaBrandt4, LensModel, Pinhole, Rigid3};

/// A camera of the scene: intrinsics and a run-time distortion model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneCamera {
    /// K (fx, fy, cx, cy, skew in pixels; pixel (0, 0) is the centre of the top-left pixel).
    pub pinhole: Pinhole<f64>,
    /// The lens distortion.
    pub distortion: AnyDistortion<f64>,
}

/// Runs `$body` with `$cam` bound to the concrete `Camera<f64, Model>` of `$sc`.
macro_rules! with_camera {
    ($sc:expr, $cam:ident => $body:expr) => {
        match $sc.distortion {
            AnyDistortion::Pinhole(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
            AnyDistortion::OpenCv4(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
            AnyDistortion::OpenCv5(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
            AnyDistortion::OpenCv8(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
            AnyDistortion::OpenCv12(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
            AnyDistortion::KannalaBrandt4(d) => {
                let $cam = Camera::new($sc.pinhole, d);
                $body
            }
        }
    };
}

impl SceneCamera {
    /// A camera from its intrinsics and distortion.
    #[must_use]
    pub const fn new(pinhole: Pinhole<f64>, distortion: AnyDistortion<f64>) -> Self {
        Self {
            pinhole,
            distortion,
        }
    }

    /// The lens model.
    #[must_use]
    pub fn model(&self) -> LensModel {
        self.distortion.model()
    }

    /// The distortion coefficients in the model's (OpenCV) order.
    #[must_use]
    pub fn coefficients(&self) -> Vec<f64> {
        self.distortion.coefficients().iter().copied().collect()
    }

    /// The pixel of the camera-frame point `p`: [`Camera::project`] of the concrete model, or
    /// for the fisheye and Z ≤ 0, [`KannalaBrandt4::project_ray`] followed by K.
    ///
    /// # Errors
    /// As the core's projection: [`Error::BehindCamera`], [`Error::OutsideValidRegion`],
    /// [`Error::NotFinite`].
    pub fn project(&self, p: &Point3<f64>) -> Result<Point2<f64>, Error> {
        if !(p.z > 0.0)
            && let AnyDistortion::KannalaBrandt4(kb) = self.distortion
        {
            return self.project_fisheye_ray(&kb, &p.coords);
        }
        with_camera!(self, cam => cam.project(p))
    }

    /// The pixel of the board point `p` seen from `camera_from_board`: the core's
    /// [`Camera::project_world`] of the concrete model (or the fisheye ray projection for a
    /// point at or beyond 90° off-axis).
    ///
    /// # Errors
    /// As [`SceneCamera::project`].
    ///
    /// ```
    /// use obscura::scene::SceneCamera;
    /// use obscura_core::linalg::{Point3, Vector3};
    /// use obscura_core::{AnyDistortion, LensModel, Pinhole, Rigid3, Rotation3};
    /// let cam = SceneCamera::new(
    ///     Pinhole::try_new(800.0, 800.0, 639.5, 479.5, 0.0).unwrap(),
    ///     AnyDistortion::try_new(LensModel::OpenCv5, &[-0.2, 0.05, 0.0, 0.0, 0.0]).unwrap(),
    /// );
    /// let pose = Rigid3::new(Rotation3::identity(), Vector3::new(0.0, 0.0, 2.0));
    /// let px = cam.project_world(&pose, &Point3::origin()).unwrap();
    /// assert_eq!((px.x, px.y), (639.5, 479.5));
    /// ```
    pub fn project_world(
        &self,
        camera_from_board: &Rigid3<f64>,
        p: &Point3<f64>,
    ) -> Result<Point2<f64>, Error> {
        let pc = camera_from_board.transform_point(p);
        if !(pc.z > 0.0)
            && let AnyDistortion::KannalaBrandt4(kb) = self.distortion
        {
            return self.project_fisheye_ray(&kb, &pc.coords);
        }
        with_camera!(self, cam => cam.project_world(camera_from_board, p))
    }

    fn project_fisheye_ray(
        &self,
        kb: &KannalaBrandt4<f64>,
        ray: &Vector3<f64>,
    ) -> Result<Point2<f64>, Error> {
        let xd = kb.project_ray(ray)?;
        self.pinhole.pixel_from_normalized(&xd)
    }

    /// [`SceneCamera::project`] of every point, through the core's batch projection
    /// (`obscura_core::camera::batch`, bit-identical to the per-point projection); fisheye
    /// points at or beyond 90° off-axis, which the batch reports behind the camera, are
    /// projected one by one as [`SceneCamera::project`] does. `status[i]` is `Valid` exactly
    /// when `pixels[i]` holds the projection.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the slices differ in length.
    pub fn project_points(
        &self,
        points: &[Point3<f64>],
        pixels: &mut [Point2<f64>],
        status: &mut [PointStatus],
    ) -> Result<(), Error> {
        with_camera!(self, cam => cam.project_points(points, pixels, status))?;
        if matches!(self.distortion, AnyDistortion::KannalaBrandt4(_)) {
            for ((p, px), st) in points.iter().zip(pixels.iter_mut()).zip(status.iter_mut()) {
                if *st == PointStatus::BehindCamera
                    && let Ok(q) = self.project(p)
                {
                    *px = q;
                    *st = PointStatus::Valid;
                }
            }
        }
        Ok(())
    }

    /// The unit ray (camera frame) of `pixel`: [`Camera::unproject`] with the default
    /// undistortion options (converged to the precision of f64), or for the fisheye
    /// [`KannalaBrandt4::unproject_ray`] (which reaches 90° and beyond).
    ///
    /// # Errors
    /// [`Error::OutsideValidRegion`] for a pixel outside the lens's valid region,
    /// [`Error::NotConverged`], [`Error::NotFinite`], and for a non-fisheye model
    /// [`Error::BehindCamera`] never (pinhole rays have Z > 0).
    pub fn ray(&self, pixel: &Point2<f64>) -> Result<Vector3<f64>, Error> {
        let options = UndistortOptions::default();
        if let AnyDistortion::KannalaBrandt4(kb) = self.distortion {
            let xd = self.pinhole.normalized_from_pixel(pixel)?;
            return kb.unproject_ray_with(&xd, &options);
        }
        with_camera!(self, cam => cam.unproject(pixel, &options))
    }

    /// This camera with the focal lengths multiplied by `scale` and `dk1` added to the first
    /// radial coefficient k1 (a colour channel's lateral chromatic aberration).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the result is not a valid camera, or `dk1 ≠ 0` for the
    /// pinhole model (which has no k1).
    pub fn shifted(&self, scale: f64, dk1: f64) -> Result<Self, Error> {
        let p = self.pinhole;
        let pinhole = Pinhole::try_new(p.fx() * scale, p.fy() * scale, p.cx(), p.cy(), p.skew())?;
        let model = self.model();
        let mut k = self.distortion.coefficients();
        match k.first_mut() {
            Some(k1) => *k1 += dk1,
            None if dk1 == 0.0 => {}
            None => return Err(Error::InvalidParameter),
        }
        let distortion = AnyDistortion::try_new(model, &k)?;
        Ok(Self {
            pinhole,
            distortion,
        })
    }
}
