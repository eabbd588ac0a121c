//! Batch projection: camera-frame points and world points seen from one pose, to pixels.
//!
//! Every point goes through the same operations as [`Camera::project`] /
//! [`Camera::project_world`] — R·P + t in nalgebra's order, 1/Z, the model's distortion, K —
//! as straight-line code (selects, no branch on the point's value) in one counted loop over
//! the slices, which LLVM's loop vectoriser turns into vector code at the width the caller is
//! compiled for (2 f64 per instruction on the portable x86_64 target, 4 with AVX2, 8 with
//! AVX-512), the AoS → SoA shuffles of the x, y, z loads and of the u, v stores included. A
//! point that is not certainly valid (Z ≤ 0 or NaN, outside or at the edge of the valid
//! region, a non-finite pixel) is only flagged, and afterwards recomputed by the per-point
//! method, which sets its status.

use crate::camera::model::Camera;
use crate::camera::pinhole::Pinhole;
use crate::error::{Error, Result};
use crate::linalg::{Point2, Point3};
use crate::math::Real;
use crate::transform3::Rigid3;

use super::kernel::{BatchDistortion, DistortionKernel};
use super::lanes::{LANES, Lane};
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

    /// u = fx·x + s·y + cx, v = fy·y + cy ([`Pinhole::pixel_from_normalized`]) for one point.
    #[inline(always)]
    pub(crate) fn pixel(&self, x: S, y: S) -> (S, S) {
        (self.fx * x + self.skew * y + self.cx, self.fy * y + self.cy)
    }

    /// The largest |x|² = x² + y² of [`Pinhole::normalized_from_pixel`] over the pixels it
    /// accepts (x and y finite), 0 if none: the same operations per pixel, as one vectorised
    /// pass with a running maximum per lane (the per-point call's `Result` keeps a loop over
    /// it scalar).
    #[inline(always)]
    pub(crate) fn max_squared_radius(&self, pixels: &[Point2<S>]) -> S {
        let mut m = [S::ZERO; LANES];
        let (chunks, tail) = pixels.as_chunks::<LANES>();
        let update = |m: &mut S, p: &Point2<S>| {
            let y = (p.y - self.cy) / self.fy;
            let x = (p.x - self.cx - self.skew * y) / self.fx;
            let q = x * x + y * y;
            *m = if x.both_finite(y) & (q > *m) { q } else { *m };
        };
        for c in chunks {
            for i in 0..LANES {
                update(&mut m[i], &c[i]);
            }
        }
        for (mi, p) in m.iter_mut().zip(tail) {
            update(mi, p);
        }
        m.iter().fold(S::ZERO, |a, &b| a.max(b))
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

    /// R·P + t with nalgebra's order of operations, ((r₀·X + r₁·Y) + r₂·Z) + t, so the point
    /// is bit for bit [`Rigid3::transform_point`].
    #[inline(always)]
    fn apply(&self, p: &Point3<S>) -> [S; 3] {
        let r = &self.r;
        let t = &self.t;
        [
            r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z + t[0],
            r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z + t[1],
            r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z + t[2],
        ]
    }
}

/// A camera-frame point to its pixel: 1/Z, X/Z and Y/Z, D, K, and whether the point is fast
/// (in front, decided by the kernel, a finite pixel). Straight-line code with selects only, so
/// the loop of [`run`] over many points is vectorised.
#[inline(always)]
fn camera_point<S: Real, K: DistortionKernel<S>>(
    kernel: &K,
    pin: &PinholeLanes<S>,
    p: [S; 3],
) -> (S, S, bool) {
    let front = p[2] > S::ZERO;
    let (xd, yd, ok) = kernel.distort_ray(p[0], p[1], p[2]);
    let (u, v) = pin.pixel(xd, yd);
    (u, v, ok & front & u.both_finite(v))
}

/// Independent streams of points the projection interleaves for a kernel with
/// [`DistortionKernel::INTERLEAVED`] (see [`run`]). Four: at AVX-512 the fisheye kernel's
/// chain (≈ 140 cycles from load to store: √, two divisions, the arctangent and the lens
/// polynomial in sequence) needs about that many vectors in flight; in cache it ran
/// 1.0 : 0.85 : 0.7 for one, two and four streams on the development machine.
const STREAMS: usize = 4;

/// [`camera_point`] for [`STREAMS`] points at once through
/// [`DistortionKernel::distort_ray_group`]: the same operations on each point, so the same
/// bits.
#[inline(always)]
fn camera_point_group<S: Real, K: DistortionKernel<S>>(
    kernel: &K,
    pin: &PinholeLanes<S>,
    p: [[S; 3]; STREAMS],
) -> ([S; STREAMS], [S; STREAMS], [bool; STREAMS]) {
    let mut x = [S::ZERO; STREAMS];
    let (mut y, mut z) = (x, x);
    for k in 0..STREAMS {
        [x[k], y[k], z[k]] = p[k];
    }
    let (xd, yd, ok) = kernel.distort_ray_group(x, y, z);
    let (mut u, mut v, mut fast) = (xd, yd, ok);
    for k in 0..STREAMS {
        (u[k], v[k]) = pin.pixel(xd[k], yd[k]);
        fast[k] = ok[k] & (z[k] > S::ZERO) & u[k].both_finite(v[k]);
    }
    (u, v, fast)
}

/// Stores one point's fast result; 1 if it is flagged for the per-point method, else 0.
#[inline(always)]
fn store<S: Real>(o: &mut Point2<S>, s: &mut PointStatus, u: S, v: S, ok: bool) -> usize {
    o.x = u;
    o.y = v;
    *s = if ok {
        PointStatus::Valid
    } else {
        PointStatus::Other
    };
    usize::from(!ok)
}

/// Runs `fast` over every point in one counted loop (which LLVM vectorises: `fast` is
/// straight-line code, the pixels and statuses are stored whatever the outcome), then
/// `per_point` on every flagged point.
///
/// With `grouped` (a kernel's [`DistortionKernel::INTERLEAVED`]) the loop instead runs
/// `fast_group` on point i of each [`STREAMS`]-th of the batch together — independent streams,
/// each as contiguous as the one of the plain loop, so the vectorised body holds that many
/// interleaved dependency chains — and the remainder (fewer than [`STREAMS`] points) by `fast`.
/// Every point still goes through the same operations, so the pixels are the same.
#[inline(always)]
fn run<S: Real>(
    points: &[Point3<S>],
    pixels: &mut [Point2<S>],
    status: &mut [PointStatus],
    grouped: bool,
    fast: impl Fn(&Point3<S>) -> (S, S, bool),
    fast_group: impl Fn([&Point3<S>; STREAMS]) -> ([S; STREAMS], [S; STREAMS], [bool; STREAMS]),
    per_point: impl Fn(&Point3<S>) -> Result<Point2<S>>,
) -> Result<BatchSummary> {
    if pixels.len() != points.len() || status.len() != points.len() {
        return Err(Error::LengthMismatch);
    }
    let mut flagged = 0;
    let mut done = 0;
    if grouped {
        let n = points.len() / STREAMS;
        done = n * STREAMS;
        let (p0, rest) = points.split_at(n);
        let (p1, rest) = rest.split_at(n);
        let (p2, rest) = rest.split_at(n);
        let p3 = &rest[..n];
        let (o0, rest) = pixels.split_at_mut(n);
        let (o1, rest) = rest.split_at_mut(n);
        let (o2, rest) = rest.split_at_mut(n);
        let o3 = &mut rest[..n];
        let (s0, rest) = status.split_at_mut(n);
        let (s1, rest) = rest.split_at_mut(n);
        let (s2, rest) = rest.split_at_mut(n);
        let s3 = &mut rest[..n];
        // Every slice has exactly n elements, so the indexing below cannot fail (and compiles
        // to no check).
        for i in 0..n {
            let (u, v, ok) = fast_group([&p0[i], &p1[i], &p2[i], &p3[i]]);
            flagged += store(&mut o0[i], &mut s0[i], u[0], v[0], ok[0]);
            flagged += store(&mut o1[i], &mut s1[i], u[1], v[1], ok[1]);
            flagged += store(&mut o2[i], &mut s2[i], u[2], v[2], ok[2]);
            flagged += store(&mut o3[i], &mut s3[i], u[3], v[3], ok[3]);
        }
    }
    for ((p, o), s) in points
        .iter()
        .zip(pixels.iter_mut())
        .zip(status.iter_mut())
        .skip(done)
    {
        let (u, v, ok) = fast(p);
        flagged += store(o, s, u, v, ok);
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
            D::Kernel::INTERLEAVED,
            #[inline(always)]
            |p| camera_point(&kernel, &pin, [p.x, p.y, p.z]),
            #[inline(always)]
            |[a, b, c, d]| {
                camera_point_group(
                    &kernel,
                    &pin,
                    [
                        [a.x, a.y, a.z],
                        [b.x, b.y, b.z],
                        [c.x, c.y, c.z],
                        [d.x, d.y, d.z],
                    ],
                )
            },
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
            D::Kernel::INTERLEAVED,
            #[inline(always)]
            |p| camera_point(&kernel, &pin, pose.apply(p)),
            #[inline(always)]
            |[a, b, c, d]| {
                camera_point_group(
                    &kernel,
                    &pin,
                    [pose.apply(a), pose.apply(b), pose.apply(c), pose.apply(d)],
                )
            },
            |p| self.project_world(camera_from_world, p),
        )
    }
}
