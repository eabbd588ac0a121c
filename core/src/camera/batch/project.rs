//! Batch projection: camera-frame points and world points seen from one pose, to pixels.
//!
//! Each chunk of [`LANES`] points goes through the same operations as
//! [`Camera::project`] / [`Camera::project_world`] — R·P + t in nalgebra's order, 1/Z, the
//! model's distortion, K — as straight-line code over the lanes; a lane that is not certainly
//! valid (Z ≤ 0 or NaN, outside or at the edge of the valid region, a non-finite pixel) is only
//! flagged, and afterwards recomputed by the per-point method, which sets its status.

use crate::camera::model::Camera;
use crate::camera::pinhole::Pinhole;
use crate::error::{Error, Result};
use crate::linalg::{Point2, Point3};
use crate::math::Real;
use crate::transform3::Rigid3;

use super::kernel::{BatchDistortion, DistortionKernel};
use super::lanes::{LANES, Lane, Mask};
use super::status::{BatchSummary, PointStatus};

/// K as lane constants.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PinholeLanes<S> {
    fx: S,
    fy: S,
    cx: S,
    cy: S,
    skew: S,
}

impl<S: Real> PinholeLanes<S> {
    pub(crate) fn of(k: &Pinhole<S>) -> Self {
        Self {
            fx: k.fx(),
            fy: k.fy(),
            cx: k.cx(),
            cy: k.cy(),
            skew: k.skew(),
        }
    }

    /// u = fx·x + s·y + cx, v = fy·y + cy ([`Pinhole::pixel_from_normalized`]); clears the
    /// mask of lanes whose pixel is not finite.
    #[inline(always)]
    pub(crate) fn pixels(&self, x: &Lane<S>, y: &Lane<S>, ok: &mut Mask) -> (Lane<S>, Lane<S>) {
        let mut u = *x;
        let mut v = *y;
        for i in 0..LANES {
            u[i] = self.fx * x[i] + self.skew * y[i] + self.cx;
            v[i] = self.fy * y[i] + self.cy;
            ok[i] = ok[i] && u[i].both_finite(v[i]);
        }
        (u, v)
    }

    /// y = (v − cy)/fy, x = (u − cx − s·y)/fx ([`Pinhole::normalized_from_pixel`]).
    #[inline(always)]
    pub(crate) fn normalized(&self, u: &Lane<S>, v: &Lane<S>) -> (Lane<S>, Lane<S>) {
        let mut x = *u;
        let mut y = *v;
        for i in 0..LANES {
            y[i] = (v[i] - self.cy) / self.fy;
            x[i] = (u[i] - self.cx - self.skew * y[i]) / self.fx;
        }
        (x, y)
    }
}

/// The pose as lane constants: the rotation matrix (row-major) and the translation.
#[derive(Clone, Copy)]
struct PoseLanes<S> {
    r: [[S; 3]; 3],
    t: [S; 3],
}

impl<S: Real> PoseLanes<S> {
    fn of(pose: &Rigid3<S>) -> Self {
        let m = pose.rotation.matrix();
        let mut r = [[S::ZERO; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = m[(i, j)];
            }
        }
        Self {
            r,
            t: [pose.translation.x, pose.translation.y, pose.translation.z],
        }
    }

    /// R·P + t with nalgebra's order of operations, ((r₀·X + r₁·Y) + r₂·Z) + t, so each lane
    /// is bit for bit [`Rigid3::transform_point`].
    #[inline(always)]
    fn apply(&self, p: &[Lane<S>; 3]) -> [Lane<S>; 3] {
        let mut out = *p;
        for (row, (o, t)) in self.r.iter().zip(out.iter_mut().zip(self.t)) {
            for i in 0..LANES {
                o[i] = row[0] * p[0][i] + row[1] * p[1][i] + row[2] * p[2][i] + t;
            }
        }
        out
    }
}

/// The lanes of a chunk of points, padded with (0, 0, 1) (a valid point for every model).
#[inline(always)]
fn load3<S: Real>(points: &[Point3<S>]) -> [Lane<S>; 3] {
    let mut p = [[S::ZERO; LANES], [S::ZERO; LANES], [S::ONE; LANES]];
    for (i, q) in points.iter().take(LANES).enumerate() {
        p[0][i] = q.x;
        p[1][i] = q.y;
        p[2][i] = q.z;
    }
    p
}

/// Camera-frame lanes to pixels: 1/Z, X/Z, Y/Z, D, K; the fast mask.
#[inline(always)]
fn camera_lanes<S: Real, K: DistortionKernel<S>>(
    kernel: &K,
    pin: &PinholeLanes<S>,
    p: &[Lane<S>; 3],
) -> (Lane<S>, Lane<S>, Mask) {
    let mut x = p[0];
    let mut y = p[1];
    let mut front = [false; LANES];
    for i in 0..LANES {
        let z = p[2][i];
        front[i] = z > S::ZERO;
        let iz = z.recip();
        x[i] = p[0][i] * iz;
        y[i] = p[1][i] * iz;
    }
    let (xd, yd, mut ok) = kernel.distort(&x, &y);
    for i in 0..LANES {
        ok[i] = ok[i] && front[i];
    }
    let (u, v) = pin.pixels(&xd, &yd, &mut ok);
    (u, v, ok)
}

/// Stores a chunk's pixels and placeholder statuses; returns the number of flagged lanes.
#[inline(always)]
fn store<S: Real>(
    u: &Lane<S>,
    v: &Lane<S>,
    ok: &Mask,
    out: &mut [Point2<S>],
    status: &mut [PointStatus],
) -> usize {
    let mut flagged = 0;
    for (i, (o, s)) in out
        .iter_mut()
        .zip(status.iter_mut())
        .take(LANES)
        .enumerate()
    {
        o.x = u[i];
        o.y = v[i];
        *s = if ok[i] {
            PointStatus::Valid
        } else {
            PointStatus::Other
        };
        flagged += usize::from(!ok[i]);
    }
    flagged
}

/// The lanes of a full chunk (fixed indices: the loads unroll).
#[inline(always)]
fn load3_exact<S: Real>(points: &[Point3<S>; LANES]) -> [Lane<S>; 3] {
    let mut p = [[S::ZERO; LANES]; 3];
    for i in 0..LANES {
        p[0][i] = points[i].x;
        p[1][i] = points[i].y;
        p[2][i] = points[i].z;
    }
    p
}

/// Stores a full chunk; returns the number of flagged lanes.
#[inline(always)]
pub(crate) fn store_exact<S: Real>(
    u: &Lane<S>,
    v: &Lane<S>,
    ok: &Mask,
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

/// Runs `lanes` over every chunk (full chunks with fixed indices, the tail padded), then
/// `per_point` on every flagged point.
#[inline(always)]
fn run<S: Real>(
    points: &[Point3<S>],
    pixels: &mut [Point2<S>],
    status: &mut [PointStatus],
    lanes: impl Fn(&[Lane<S>; 3]) -> (Lane<S>, Lane<S>, Mask),
    per_point: impl Fn(&Point3<S>) -> Result<Point2<S>>,
) -> Result<BatchSummary> {
    if pixels.len() != points.len() || status.len() != points.len() {
        return Err(Error::LengthMismatch);
    }
    let mut flagged = 0;
    let (pc, pt) = points.as_chunks::<LANES>();
    let (oc, ot) = pixels.as_chunks_mut::<LANES>();
    let (sc, st) = status.as_chunks_mut::<LANES>();
    for ((p, o), s) in pc.iter().zip(oc.iter_mut()).zip(sc.iter_mut()) {
        let (u, v, ok) = lanes(&load3_exact(p));
        flagged += store_exact(&u, &v, &ok, o, s);
    }
    if !pt.is_empty() {
        let (u, v, ok) = lanes(&load3(pt));
        flagged += store(&u, &v, &ok, ot, st);
    }
    if flagged > 0 {
        for ((p, o), s) in points.iter().zip(pixels.iter_mut()).zip(status.iter_mut()) {
            if !s.is_valid() {
                let r = per_point(p);
                *s = PointStatus::of(&r);
                *o = r.unwrap_or(Point2::new(S::NAN, S::NAN));
            }
        }
    }
    Ok(BatchSummary::tally(status, flagged))
}

impl<S: Real, D> Camera<S, D> {
    /// [`Camera::project`] for every point of `points`: `pixels[i]` and `status[i]` are what
    /// the per-point call returns for `points[i]` (NaN where it fails), bit for bit for every
    /// OpenCV model and the pinhole, within 4 ulps of the per-point pixel offset for the
    /// fisheye (module docs of [`crate::camera::batch`]).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the three slices differ in length (nothing is written).
    ///
    /// ```
    /// use obscura_core::camera::batch::PointStatus;
    /// use obscura_core::linalg::{Point2, Point3};
    /// use obscura_core::{Camera, OpenCv5, Pinhole};
    /// let cam = Camera::new(
    ///     Pinhole::try_new(800.0_f64, 800.0, 640.0, 480.0, 0.0).unwrap(),
    ///     OpenCv5::try_new([-0.2, 0.05, 1e-3, -2e-4, 0.0]).unwrap(),
    /// );
    /// let points = [Point3::new(0.1, -0.2, 2.0), Point3::new(0.0, 0.0, -1.0)];
    /// let mut pixels = [Point2::origin(); 2];
    /// let mut status = [PointStatus::Valid; 2];
    /// let summary = cam.project_points(&points, &mut pixels, &mut status).unwrap();
    /// assert_eq!(pixels[0], cam.project(&points[0]).unwrap());
    /// assert_eq!(status[1], PointStatus::BehindCamera);
    /// assert_eq!((summary.valid, summary.first_invalid), (1, Some(1)));
    /// ```
    #[inline(always)]
    pub fn project_points<const N: usize>(
        &self,
        points: &[Point3<S>],
        pixels: &mut [Point2<S>],
        status: &mut [PointStatus],
    ) -> Result<BatchSummary>
    where
        D: BatchDistortion<S, N>,
    {
        let kernel = self.distortion.kernel();
        let pin = PinholeLanes::of(&self.pinhole);
        run(
            points,
            pixels,
            status,
            #[inline(always)]
            |p| camera_lanes(&kernel, &pin, p),
            |p| self.project(p),
        )
    }

    /// [`Camera::project_world`] for every point of `points` seen from `camera_from_world`:
    /// as [`Camera::project_points`] for the camera-frame points R·P + t (computed bit for bit
    /// as [`Rigid3::transform_point`]).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the three slices differ in length.
    #[inline(always)]
    pub fn project_world_points<const N: usize>(
        &self,
        camera_from_world: &Rigid3<S>,
        points: &[Point3<S>],
        pixels: &mut [Point2<S>],
        status: &mut [PointStatus],
    ) -> Result<BatchSummary>
    where
        D: BatchDistortion<S, N>,
    {
        let kernel = self.distortion.kernel();
        let pin = PinholeLanes::of(&self.pinhole);
        let pose = PoseLanes::of(camera_from_world);
        run(
            points,
            pixels,
            status,
            #[inline(always)]
            |p| camera_lanes(&kernel, &pin, &pose.apply(p)),
            |p| self.project_world(camera_from_world, p),
        )
    }
}
