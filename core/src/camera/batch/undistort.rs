//! Batch undistortion: pixels to undistorted normalised points or unit rays.
//!
//! Per chunk: K⁻¹ (the per-point [`Pinhole::normalized_from_pixel`] operations), the start
//! x₀ = s(|x_d|²)·x_d from a Chebyshev fit of the radial inverse built once for the batch
//! ([`super::inverse_start`]), then at most [`FAST_NEWTON_STEPS`](super::kernel::FAST_NEWTON_STEPS) Newton steps on all lanes,
//! each lane frozen once ‖D(x) − x_d‖∞ ≤ max(tolerance, rounding floor) inside the valid region.
//! A lane that does not get there (no preimage, outside the region, a hard point next to a
//! fold, non-finite input) is handed to the per-point solver, whose result and status it
//! takes. So every `Valid` point has a residual within the requested tolerance (or at the
//! rounding floor), and every failure is the per-point error.
//!
//! [`Pinhole::normalized_from_pixel`]: crate::camera::pinhole::Pinhole::normalized_from_pixel

use crate::camera::distortion::UndistortOptions;
use crate::camera::model::Camera;
use crate::error::{Error, Result};
use crate::linalg::{Point2, Vector3, try_normalize};
use crate::math::Real;

use super::inverse_start::InverseStart;
use super::kernel::{BatchDistortion, DistortionKernel, batch_tolerance};
use super::lanes::{LANES, Lane};
use super::project::PinholeLanes;
use super::status::{BatchSummary, PointStatus};

/// The lanes of a chunk of pixels, padded with the principal point (the image centre of the
/// lens, valid for every model).
#[inline(always)]
fn load2<S: Real>(pixels: &[Point2<S>], pad: (S, S)) -> [Lane<S>; 2] {
    let mut p = [[pad.0; LANES], [pad.1; LANES]];
    for (i, q) in pixels.iter().take(LANES).enumerate() {
        p[0][i] = q.x;
        p[1][i] = q.y;
    }
    p
}

/// Stores a full chunk; returns the number of flagged lanes.
#[inline(always)]
fn store_exact<S: Real>(
    u: &Lane<S>,
    v: &Lane<S>,
    ok: &[bool; LANES],
    out: &mut [Point2<S>; LANES],
    status: &mut [PointStatus; LANES],
) -> usize {
    let mut flagged = 0;
    for i in 0..LANES {
        out[i].x = u[i];
        out[i].y = v[i];
        status[i] = if ok[i] {
            PointStatus::Valid
        } else {
            PointStatus::Other
        };
        flagged += usize::from(!ok[i]);
    }
    flagged
}

/// A batch undistorter for one camera and options: the kernel, K, and the fitted Newton start
/// for distorted radii up to a bound. Build it once and reuse it for many batches of the same
/// camera ([`Camera::undistort_pixels`] builds one per call, fitted to the batch's pixels).
#[derive(Clone, Copy, Debug)]
pub struct BatchUndistorter<S: Real, K> {
    kernel: K,
    pin: PinholeLanes<S>,
    start: InverseStart<S>,
    tolerance: S,
}

impl<S: Real, K: DistortionKernel<S>> BatchUndistorter<S, K> {
    /// The normalised distorted point of each pixel and the undistorted one, with the fast
    /// mask, for one chunk.
    #[inline(always)]
    fn chunk(&self, p: &[Lane<S>; 2]) -> (Lane<S>, Lane<S>, [bool; LANES]) {
        let (xd, yd) = self.pin.normalized(&p[0], &p[1]);
        self.kernel.undistort(&self.start, &xd, &yd, self.tolerance)
    }
}

impl<S: Real, D> Camera<S, D> {
    /// A [`BatchUndistorter`] whose Newton start is fitted for normalised distorted radii up
    /// to `max_distorted_radius` (|x_d| = |K⁻¹u|; beyond it the start is clamped and pixels
    /// take more steps or the per-point path).
    pub fn batch_undistorter<const N: usize>(
        &self,
        options: &UndistortOptions<S>,
        max_distorted_radius: S,
    ) -> BatchUndistorter<S, D::Kernel>
    where
        D: BatchDistortion<S, N>,
    {
        let kernel = self.distortion.kernel();
        let region = self.distortion.valid_region();
        let rd_max = max_distorted_radius.min(region.max_distorted_radius);
        let start = InverseStart::fit(|r| kernel.radial(r), kernel.radial_limit(), rd_max);
        BatchUndistorter {
            kernel,
            pin: PinholeLanes::of(&self.pinhole),
            start,
            tolerance: batch_tolerance(options),
        }
    }

    /// [`Camera::undistort_pixel`] for every pixel: `points[i]` is an undistorted normalised
    /// point of `pixels[i]` whose forward residual meets `options` (module docs of
    /// [`crate::camera::batch`]), `status[i]` the per-point status (NaN where it fails).
    /// Builds a [`BatchUndistorter`] fitted to the largest distorted radius of the batch.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the slices differ in length.
    ///
    /// ```
    /// use obscura_core::camera::batch::PointStatus;
    /// use obscura_core::linalg::Point2;
    /// use obscura_core::{Camera, OpenCv5, Pinhole, UndistortOptions};
    /// let cam = Camera::new(
    ///     Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap(),
    ///     OpenCv5::try_new([-0.2, 0.05, 1e-3, -2e-4, 0.0]).unwrap(),
    /// );
    /// let pixels = [Point2::new(100.0, 50.0), Point2::new(f64::NAN, 0.0)];
    /// let mut points = [Point2::origin(); 2];
    /// let mut status = [PointStatus::Valid; 2];
    /// let o = UndistortOptions::from_pixels(1e-6, 800.0).unwrap();
    /// cam.undistort_pixels(&pixels, &mut points, &mut status, &o).unwrap();
    /// let exact = cam.undistort_pixel(&pixels[0], &o).unwrap().point;
    /// assert!((points[0] - exact).norm() < 1e-8);
    /// assert_eq!(status[1], PointStatus::NotFinite);
    /// ```
    #[inline(always)]
    pub fn undistort_pixels<const N: usize>(
        &self,
        pixels: &[Point2<S>],
        points: &mut [Point2<S>],
        status: &mut [PointStatus],
        options: &UndistortOptions<S>,
    ) -> Result<BatchSummary>
    where
        D: BatchDistortion<S, N>,
    {
        let q_max = PinholeLanes::of(&self.pinhole).max_squared_radius(pixels);
        let u = self.batch_undistorter(options, q_max.sqrt());
        self.undistort_pixels_with(&u, pixels, points, status, options)
    }

    /// [`Camera::undistort_pixels`] with a prebuilt [`BatchUndistorter`] (made by
    /// [`Camera::batch_undistorter`] for this camera and `options`).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the slices differ in length.
    #[inline(always)]
    pub fn undistort_pixels_with<const N: usize>(
        &self,
        undistorter: &BatchUndistorter<S, D::Kernel>,
        pixels: &[Point2<S>],
        points: &mut [Point2<S>],
        status: &mut [PointStatus],
        options: &UndistortOptions<S>,
    ) -> Result<BatchSummary>
    where
        D: BatchDistortion<S, N>,
    {
        if points.len() != pixels.len() || status.len() != pixels.len() {
            return Err(Error::LengthMismatch);
        }
        let pad = (self.pinhole.cx(), self.pinhole.cy());
        let mut flagged = 0;
        let (pc, pt) = pixels.as_chunks::<LANES>();
        let (oc, ot) = points.as_chunks_mut::<LANES>();
        let (sc, st) = status.as_chunks_mut::<LANES>();
        for ((p, o), s) in pc.iter().zip(oc.iter_mut()).zip(sc.iter_mut()) {
            let mut lanes = [[S::ZERO; LANES]; 2];
            for i in 0..LANES {
                lanes[0][i] = p[i].x;
                lanes[1][i] = p[i].y;
            }
            let (x, y, ok) = undistorter.chunk(&lanes);
            flagged += store_exact(&x, &y, &ok, o, s);
        }
        if !pt.is_empty() {
            let (x, y, ok) = undistorter.chunk(&load2(pt, pad));
            for (i, (o, s)) in ot.iter_mut().zip(st.iter_mut()).take(LANES).enumerate() {
                o.x = x[i];
                o.y = y[i];
                *s = if ok[i] {
                    PointStatus::Valid
                } else {
                    PointStatus::Other
                };
                flagged += usize::from(!ok[i]);
            }
        }
        if flagged > 0 {
            for ((p, o), s) in pixels.iter().zip(points.iter_mut()).zip(status.iter_mut()) {
                if !s.is_valid() {
                    let r = self.undistort_pixel(p, options);
                    *s = PointStatus::of(&r);
                    *o = r.map_or(Point2::new(S::NAN, S::NAN), |u| u.point);
                }
            }
        }
        Ok(BatchSummary::tally(status, flagged))
    }

    /// [`Camera::unproject`] for every pixel: the unit ray of [`Camera::undistort_pixels`]'
    /// point, (x, y, 1)/‖(x, y, 1)‖ (normalised as the per-point method does), NaN and the
    /// per-point status where it fails.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the slices differ in length.
    pub fn unproject_pixels<const N: usize>(
        &self,
        pixels: &[Point2<S>],
        rays: &mut [Vector3<S>],
        status: &mut [PointStatus],
        options: &UndistortOptions<S>,
        scratch: &mut [Point2<S>],
    ) -> Result<BatchSummary>
    where
        D: BatchDistortion<S, N>,
    {
        if rays.len() != pixels.len() || scratch.len() != pixels.len() {
            return Err(Error::LengthMismatch);
        }
        let summary = self.undistort_pixels(pixels, scratch, status, options)?;
        let nan = Vector3::new(S::NAN, S::NAN, S::NAN);
        for ((x, ray), s) in scratch.iter().zip(rays.iter_mut()).zip(status.iter_mut()) {
            *ray = if s.is_valid() {
                match try_normalize(&Vector3::new(x.x, x.y, S::ONE)) {
                    Ok(v) => v,
                    Err(e) => {
                        *s = PointStatus::from_error(e);
                        nan
                    }
                }
            } else {
                nan
            };
        }
        Ok(BatchSummary::tally(status, summary.per_point))
    }
}
