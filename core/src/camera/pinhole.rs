//! [`Pinhole`]: the ideal perspective camera and its intrinsic matrix K.
//!
//! A camera-frame point P = (X, Y, Z) with Z > 0 projects to the *normalised* image point
//! (x, y) = (X/Z, Y/Z) on the plane Z = 1, and then through the affine map K to the pixel
//!
//! ```text
//! ⎡u⎤   ⎡fx  s  cx⎤ ⎡x⎤        u = fx·x + s·y + cx
//! ⎢v⎥ = ⎢ 0 fy  cy⎥ ⎢y⎥        v = fy·y + cy
//! ⎣1⎦   ⎣ 0  0   1⎦ ⎣1⎦
//! ```
//!
//! with focal lengths fx, fy > 0 and skew s in pixels, and the principal point (cx, cy) in
//! the crate's pixel convention: (0, 0) is the *centre* of the top-left pixel, as in OpenCV
//! and mrcal, so an image of W × H pixels spans [−0.5, W − 0.5] × [−0.5, H − 0.5].
//! The parameter order of every parameter vector and Jacobian is (fx, fy, cx, cy, s).
//!
//! The pinhole sees only the half-space in front of it: a point with Z ≤ 0 is
//! [`Error::BehindCamera`], never the pixel of its mirror image (hard-cases PROJ-1). A tiny
//! positive Z is valid as long as the pixel is finite; overflow is [`Error::NotFinite`], and no
//! operation returns an infinite or NaN pixel (PROJ-2).

use crate::camera::fov::{FieldOfView, angle_between, is_positive_finite};
use crate::error::{Error, Result};
use crate::linalg::{Matrix2, Matrix3, Point2, Point3, SMatrix, Vector3, all_finite};
use crate::math::Real;
use crate::math::compensated::{two_product, two_sum};

/// The pinhole camera: intrinsics fx, fy, cx, cy and skew s (all in pixels).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Pinhole<S: Real> {
    fx: S,
    fy: S,
    cx: S,
    cy: S,
    skew: S,
}

/// Below this magnitude of x and y the unit ray (x, y, 1)/‖(x, y, 1)‖ is formed directly: the
/// squares stay below 1e30 ≪ f32::MAX ≈ 3.4e38, so x² + y² + 1 cannot overflow in either
/// precision. Beyond it (rays within ≈ 1e-15 rad of the image plane) the components are scaled
/// by the largest one first.
const RAY_DIRECT_LIMIT: f64 = 1.0e15;

impl<S: Real> Pinhole<S> {
    /// A pinhole with focal lengths `fx`, `fy`, principal point (`cx`, `cy`) and `skew` (the
    /// K₀₁ entry), all in pixels.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a focal length is not positive and finite, or the
    /// principal point or the skew is not finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// assert_eq!(cam.fx(), 500.0);
    /// assert!(Pinhole::try_new(0.0_f32, 500.0, 320.0, 240.0, 0.0).is_err());
    /// assert!(Pinhole::try_new(500.0_f32, 500.0, f32::NAN, 240.0, 0.0).is_err());
    /// ```
    pub fn try_new(fx: S, fy: S, cx: S, cy: S, skew: S) -> Result<Self> {
        if !is_positive_finite(fx)
            || !is_positive_finite(fy)
            || !cx.is_finite()
            || !cy.is_finite()
            || !skew.is_finite()
        {
            return Err(Error::InvalidParameter);
        }
        Ok(Self {
            fx,
            fy,
            cx,
            cy,
            skew,
        })
    }

    /// The pinhole from its parameter vector (fx, fy, cx, cy, s), the order of
    /// [`params`](Self::params) and of the parameter Jacobians.
    ///
    /// # Errors
    /// As [`try_new`](Self::try_new).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// let cam = Pinhole::try_from_params([800.0_f32, 810.0, 319.5, 239.5, 0.0]).unwrap();
    /// assert_eq!(cam.params(), [800.0, 810.0, 319.5, 239.5, 0.0]);
    /// ```
    pub fn try_from_params(p: [S; 5]) -> Result<Self> {
        let [fx, fy, cx, cy, skew] = p;
        Self::try_new(fx, fy, cx, cy, skew)
    }

    /// The pinhole from an upper-triangular intrinsic matrix, scaled so that K₂₂ = 1.
    ///
    /// # Errors
    /// [`Error::NotRepresentable`] unless K₁₀ = K₂₀ = K₂₁ = 0 exactly and K₂₂ ≠ 0;
    /// otherwise as [`try_new`](Self::try_new) for the scaled entries (a negative K₂₂ flips
    /// the sign of the focal lengths, which is then [`Error::InvalidParameter`]).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Matrix3;
    /// let k = Matrix3::new(1000.0_f64, 0.5, 640.0, 0.0, 1000.0, 360.0, 0.0, 0.0, 2.0);
    /// let cam = Pinhole::try_from_matrix(&k).unwrap();
    /// assert_eq!(cam.params(), [500.0, 500.0, 320.0, 180.0, 0.25]);
    /// ```
    pub fn try_from_matrix(k: &Matrix3<S>) -> Result<Self> {
        if !all_finite(k) {
            return Err(Error::NotFinite);
        }
        let w = k[(2, 2)];
        if k[(1, 0)] != S::ZERO || k[(2, 0)] != S::ZERO || k[(2, 1)] != S::ZERO || w == S::ZERO {
            return Err(Error::NotRepresentable);
        }
        Self::try_new(
            k[(0, 0)] / w,
            k[(1, 1)] / w,
            k[(0, 2)] / w,
            k[(1, 2)] / w,
            k[(0, 1)] / w,
        )
    }

    /// Focal length along x, in pixels.
    #[inline]
    #[must_use]
    pub fn fx(&self) -> S {
        self.fx
    }

    /// Focal length along y, in pixels.
    #[inline]
    #[must_use]
    pub fn fy(&self) -> S {
        self.fy
    }

    /// Principal point, x (pixel-centre convention).
    #[inline]
    #[must_use]
    pub fn cx(&self) -> S {
        self.cx
    }

    /// Principal point, y (pixel-centre convention).
    #[inline]
    #[must_use]
    pub fn cy(&self) -> S {
        self.cy
    }

    /// Skew s, the K₀₁ entry (0 for square-pixel sensors).
    #[inline]
    #[must_use]
    pub fn skew(&self) -> S {
        self.skew
    }

    /// The parameter vector (fx, fy, cx, cy, s).
    #[inline]
    #[must_use]
    pub fn params(&self) -> [S; 5] {
        [self.fx, self.fy, self.cx, self.cy, self.skew]
    }

    /// The intrinsic matrix K = [[fx, s, cx], [0, fy, cy], [0, 0, 1]].
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// let cam = Pinhole::try_new(500.0_f64, 510.0, 320.0, 240.0, 1.5).unwrap();
    /// let k = cam.matrix();
    /// assert_eq!((k[(0, 0)], k[(0, 1)], k[(0, 2)]), (500.0, 1.5, 320.0));
    /// assert_eq!((k[(1, 0)], k[(1, 1)], k[(1, 2)]), (0.0, 510.0, 240.0));
    /// assert_eq!((k[(2, 0)], k[(2, 1)], k[(2, 2)]), (0.0, 0.0, 1.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn matrix(&self) -> Matrix3<S> {
        Matrix3::new(
            self.fx,
            self.skew,
            self.cx,
            S::ZERO,
            self.fy,
            self.cy,
            S::ZERO,
            S::ZERO,
            S::ONE,
        )
    }

    /// K⁻¹ in closed form (K is upper-triangular):
    ///
    /// ```text
    ///        ⎡1/fx  −s/(fx·fy)  (s·cy − fy·cx)/(fx·fy)⎤
    /// K⁻¹ =  ⎢ 0      1/fy           −cy/fy           ⎥
    ///        ⎣ 0       0                1             ⎦
    /// ```
    ///
    /// # Errors
    /// [`Error::NotFinite`] if an entry overflows (focal lengths near the smallest normal
    /// number).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::{Matrix3, max_abs};
    /// let cam = Pinhole::try_new(500.0_f64, 400.0, 320.0, 240.0, 2.0).unwrap();
    /// let id = cam.matrix() * cam.try_inverse_matrix().unwrap();
    /// assert!(max_abs(&(id - Matrix3::identity())) < 1e-15);
    /// ```
    pub fn try_inverse_matrix(&self) -> Result<Matrix3<S>> {
        let (ifx, ify) = (self.fx.recip(), self.fy.recip());
        // −s/(fx·fy) and (s·cy − fy·cx)/(fx·fy), in the order that keeps intermediates small.
        let k01 = -(self.skew * ifx) * ify;
        let k02 = (self.skew * self.cy * ify - self.cx) * ifx;
        let inv = Matrix3::new(
            ifx,
            k01,
            k02,
            S::ZERO,
            ify,
            -self.cy * ify,
            S::ZERO,
            S::ZERO,
            S::ONE,
        );
        if all_finite(&inv) {
            Ok(inv)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The pixel of a normalised image point: u = fx·x + s·y + cx, v = fy·y + cy.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite input or an overflowing result.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Point2;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// let px = cam.pixel_from_normalized(&Point2::new(0.01, -0.02)).unwrap();
    /// assert!((px.x - 325.0).abs() < 1e-12 && (px.y - 230.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn pixel_from_normalized(&self, p: &Point2<S>) -> Result<Point2<S>> {
        let u = self.fx * p.x + self.skew * p.y + self.cx;
        let v = self.fy * p.y + self.cy;
        finite_point(u, v)
    }

    /// The normalised image point of a pixel, the exact inverse of
    /// [`pixel_from_normalized`](Self::pixel_from_normalized) by back-substitution (K is
    /// upper-triangular): y = (v − cy)/fy, x = (u − cx − s·y)/fx. The principal point is
    /// subtracted first, so the result carries the relative precision of the offset from it.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite input or an overflowing result.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::{Point2, norm};
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 3.0).unwrap();
    /// let n = Point2::new(0.25, -0.125);
    /// let back = cam.normalized_from_pixel(&cam.pixel_from_normalized(&n).unwrap()).unwrap();
    /// assert!(norm(&(back - n)) < 1e-15);
    /// ```
    #[inline]
    pub fn normalized_from_pixel(&self, p: &Point2<S>) -> Result<Point2<S>> {
        let y = (p.y - self.cy) / self.fy;
        let x = (p.x - self.cx - self.skew * y) / self.fx;
        finite_point(x, y)
    }

    /// ∂(u, v)/∂(x, y), the Jacobian of [`pixel_from_normalized`](Self::pixel_from_normalized)
    /// with respect to the normalised point: the upper-left 2×2 block of K, [[fx, s], [0, fy]]
    /// (constant).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// let cam = Pinhole::try_new(500.0_f32, 400.0, 320.0, 240.0, 2.0).unwrap();
    /// let j = cam.d_pixel_d_normalized();
    /// assert_eq!((j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]), (500.0, 2.0, 0.0, 400.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn d_pixel_d_normalized(&self) -> Matrix2<S> {
        Matrix2::new(self.fx, self.skew, S::ZERO, self.fy)
    }

    /// ∂(u, v)/∂(fx, fy, cx, cy, s) at the normalised point (x, y):
    ///
    /// ```text
    /// ⎡x  0  1  0  y⎤
    /// ⎣0  y  0  1  0⎦
    /// ```
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Point2;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// let j = cam.d_pixel_d_params(&Point2::new(0.5, -0.25));
    /// let expected = [[0.5, 0.0, 1.0, 0.0, -0.25], [0.0, -0.25, 0.0, 1.0, 0.0]];
    /// for (r, row) in expected.iter().enumerate() {
    ///     for (c, &e) in row.iter().enumerate() {
    ///         assert_eq!(j[(r, c)], e);
    ///     }
    /// }
    /// ```
    #[inline]
    #[must_use]
    pub fn d_pixel_d_params(&self, normalized: &Point2<S>) -> SMatrix<S, 2, 5> {
        let (x, y) = (normalized.x, normalized.y);
        let (o, i) = (S::ZERO, S::ONE);
        SMatrix::<S, 2, 5>::from_row_slice(&[x, o, i, o, y, o, y, o, i, o])
    }

    /// ∂(x, y)/∂(u, v), the Jacobian of [`normalized_from_pixel`](Self::normalized_from_pixel):
    /// the inverse block [[1/fx, −s/(fx·fy)], [0, 1/fy]].
    ///
    /// # Errors
    /// [`Error::NotFinite`] if an entry overflows (focal lengths near the smallest normal
    /// number).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::{Matrix2, max_abs};
    /// let cam = Pinhole::try_new(500.0_f64, 400.0, 320.0, 240.0, 2.0).unwrap();
    /// let prod = cam.d_pixel_d_normalized() * cam.d_normalized_d_pixel().unwrap();
    /// assert!(max_abs(&(prod - Matrix2::identity())) < 1e-15);
    /// ```
    pub fn d_normalized_d_pixel(&self) -> Result<Matrix2<S>> {
        let (ifx, ify) = (self.fx.recip(), self.fy.recip());
        let j = Matrix2::new(ifx, -(self.skew * ifx) * ify, S::ZERO, ify);
        if all_finite(&j) {
            Ok(j)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// ∂(x, y)/∂(fx, fy, cx, cy, s) of [`normalized_from_pixel`](Self::normalized_from_pixel)
    /// at a fixed pixel, with (x, y) the normalised point of that pixel:
    ///
    /// ```text
    /// ∂y = (  0,        −y/fy,     0,     −1/fy,      0   )
    /// ∂x = ( −x/fx,  s·y/(fx·fy), −1/fx, s/(fx·fy), −y/fx )
    /// ```
    ///
    /// # Errors
    /// As [`normalized_from_pixel`](Self::normalized_from_pixel), and [`Error::NotFinite`]
    /// if an entry overflows.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Point2;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// let j = cam.d_normalized_d_params(&Point2::new(570.0, 240.0)).unwrap();
    /// // x = 0.5: ∂x/∂fx = −x/fx, ∂x/∂cx = −1/fx.
    /// assert!((j[(0, 0)] + 0.001).abs() < 1e-18 && (j[(0, 2)] + 0.002).abs() < 1e-18);
    /// ```
    pub fn d_normalized_d_params(&self, pixel: &Point2<S>) -> Result<SMatrix<S, 2, 5>> {
        let n = self.normalized_from_pixel(pixel)?;
        let (ifx, ify) = (self.fx.recip(), self.fy.recip());
        let s_fxfy = self.skew * ifx * ify;
        let o = S::ZERO;
        let j = SMatrix::<S, 2, 5>::from_row_slice(&[
            -n.x * ifx,
            s_fxfy * n.y,
            -ifx,
            s_fxfy,
            -n.y * ifx,
            o,
            -n.y * ify,
            o,
            -ify,
            o,
        ]);
        if all_finite(&j) {
            Ok(j)
        } else {
            Err(Error::NotFinite)
        }
    }

    /// Projects a camera-frame point: (x, y) = (X/Z, Y/Z), then
    /// [`pixel_from_normalized`](Self::pixel_from_normalized).
    ///
    /// Valid for Z > 0. A tiny Z is fine as long as the pixel is finite; nothing is rejected
    /// on |Z| < ε alone.
    ///
    /// # Errors
    /// - [`Error::NotFinite`] for a NaN or infinite coordinate, or when X/Z, Y/Z or the pixel
    ///   overflows (e.g. f32 (1e10, 0, 1e-30)).
    /// - [`Error::BehindCamera`] for Z ≤ 0 (including −0): the pinhole has no image of
    ///   points behind it or on its plane (hard-cases PROJ-1, PROJ-2).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::Error;
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Point3;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// let px = cam.project(&Point3::new(10.0, 10.0, 1000.0)).unwrap();
    /// assert_eq!((px.x, px.y), (325.0, 245.0));
    /// // Its mirror image behind the camera has no pixel.
    /// assert_eq!(cam.project(&Point3::new(-10.0, -10.0, -1000.0)), Err(Error::BehindCamera));
    /// ```
    #[inline]
    pub fn project(&self, p: &Point3<S>) -> Result<Point2<S>> {
        let n = normalized_from_camera(p)?;
        self.pixel_from_normalized(&n)
    }

    /// [`project`](Self::project) rounded once: the quotients X/Z, Y/Z and the products with
    /// the intrinsics are carried with their exact rounding errors (error-free products and
    /// sums, no fused multiply-add needed), so the pixel is within ≈ 1 ulp of the exact
    /// projection of the binary inputs. [`project`](Self::project) rounds four times and may
    /// be off by 2 ulp of the pixel (4.9e-4 px in f32 above 2048 px).
    ///
    /// Use it where the last ulp matters, e.g. when re-projecting f32 rays: pixel → ray →
    /// pixel with this function returns within 1 ulp of the pixel at (4000, 3000) with
    /// c = (2000, 1500), ≤ 2.44e-4 px for every focal length (hard-cases F32-4). It costs
    /// ≈ 40 more floating-point operations than `project` (compensated arithmetic is an
    /// explicit choice, never the default path).
    ///
    /// # Errors
    /// As [`project`](Self::project).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::{Point2, Point3};
    /// let cam = Pinhole::try_new(7323.5157_f32, 7323.5157, 2000.0, 1500.0, 0.0).unwrap();
    /// let px = Point2::new(4000.0_f32, 3000.0);
    /// let back = cam.project_accurate(&Point3::from(cam.ray_from_pixel(&px).unwrap())).unwrap();
    /// assert!((back.x - px.x).abs() <= 2.5e-4 && (back.y - px.y).abs() <= 2.5e-4);
    /// ```
    pub fn project_accurate(&self, p: &Point3<S>) -> Result<Point2<S>> {
        let n = normalized_from_camera(p)?;
        // Exact X/Z = n.x + dx (up to the rounding of the tiny dx), likewise for y.
        let dx = quotient_residual(p.x, p.z, n.x);
        let dy = quotient_residual(p.y, p.z, n.y);
        // u = fx·x + s·y + cx with every product and sum error carried along.
        let (a, ea) = two_product(self.fx, n.x);
        let (b, eb) = two_product(self.skew, n.y);
        let (ab, eab) = two_sum(a, b);
        let (u, eu) = two_sum(ab, self.cx);
        let u = u + (eu + eab + ea + eb + self.fx * dx + self.skew * dy);
        // v = fy·y + cy.
        let (c, ec) = two_product(self.fy, n.y);
        let (v, ev) = two_sum(c, self.cy);
        let v = v + (ev + ec + self.fy * dy);
        finite_point(u, v)
    }

    /// [`project`](Self::project) and ∂(u, v)/∂(X, Y, Z):
    ///
    /// ```text
    ///           1 ⎡fx  s  −(fx·x + s·y)⎤
    /// J   =    ── ⎢                    ⎥ ,   (x, y) = (X/Z, Y/Z)
    ///           Z ⎣ 0  fy     −fy·y    ⎦
    /// ```
    ///
    /// # Errors
    /// As [`project`](Self::project), and [`Error::NotFinite`] if a Jacobian entry
    /// overflows (Z so small that fx/Z exceeds the range).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::Point3;
    /// let cam = Pinhole::try_new(500.0_f64, 500.0, 320.0, 240.0, 0.0).unwrap();
    /// let (px, j) = cam.project_with_jacobian(&Point3::new(1.0, 2.0, 4.0)).unwrap();
    /// assert_eq!((px.x, px.y), (445.0, 490.0));
    /// assert_eq!((j[(0, 0)], j[(0, 2)], j[(1, 1)], j[(1, 2)]), (125.0, -31.25, 125.0, -62.5));
    /// ```
    pub fn project_with_jacobian(&self, p: &Point3<S>) -> Result<(Point2<S>, SMatrix<S, 2, 3>)> {
        let n = normalized_from_camera(p)?;
        let px = self.pixel_from_normalized(&n)?;
        let iz = p.z.recip();
        let j = SMatrix::<S, 2, 3>::from_row_slice(&[
            self.fx * iz,
            self.skew * iz,
            -(self.fx * n.x + self.skew * n.y) * iz,
            S::ZERO,
            self.fy * iz,
            -(self.fy * n.y) * iz,
        ]);
        if all_finite(&j) {
            Ok((px, j))
        } else {
            Err(Error::NotFinite)
        }
    }

    /// The unit ray (in the camera frame, Z > 0) through a pixel: the normalised point
    /// (x, y) of [`normalized_from_pixel`](Self::normalized_from_pixel) lifted to (x, y, 1)
    /// and scaled by r = 1/√(x² + y² + 1).
    ///
    /// The principal point is subtracted first, and all three components are scaled by the
    /// *same* rounded r, so the ratios X/Z and Y/Z of the ray carry only the roundings of
    /// x = (u − cx − s·y)/fx and of X = x·r, ≤ 2·2⁻ᵖ relative to the offset from the
    /// principal point: re-projecting the ray with [`project_accurate`](Self::project_accurate)
    /// returns the pixel within 1 ulp at (4000, 3000) with c = (2000, 1500) (hard-cases F32-4:
    /// ≤ 2.44e-4 px in f32 for every focal length, against a pass limit of 3e-4 px), with
    /// [`project`](Self::project) within 2 ulp (4.9e-4 px there).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite pixel (or one whose normalised point overflows).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::pinhole::Pinhole;
    /// use obscura_core::linalg::{Point2, Point3, norm};
    /// let cam = Pinhole::try_new(3000.0_f32, 3000.0, 2000.0, 1500.0, 0.0).unwrap();
    /// let px = Point2::new(4000.0, 3000.0);
    /// let ray = cam.ray_from_pixel(&px).unwrap();
    /// assert!((norm(&ray) - 1.0).abs() < 1e-6 && ray.z > 0.0);
    /// let back = cam.project_accurate(&Point3::from(ray)).unwrap();
    /// assert!(norm(&(back - px)) <= 3e-4);
    /// ```
    pub fn ray_from_pixel(&self, p: &Point2<S>) -> Result<Vector3<S>> {
        let n = self.normalized_from_pixel(p)?;
        let limit = S::from_f64(RAY_DIRECT_LIMIT);
        let ray = if n.x.abs() <= limit && n.y.abs() <= limit {
            let r = (n.x * n.x + n.y * n.y + S::ONE).sqrt().recip();
            Vector3::new(n.x * r, n.y * r, r)
        } else {
            // Far off-axis: scale by the largest component so that squaring cannot overflow.
            let a = n.x.abs().max(n.y.abs());
            let (x, y, z) = (n.x / a, n.y / a, a.recip());
            let r = (x * x + y * y + z * z).sqrt().recip();
            Vector3::new(x * r, y * r, z * r)
        };
        Ok(ray)
    }

    /// The fields of view of a `width` × `height` pixel image seen through this camera, as
    /// angles between the rays through its edges (so an off-centre principal point and skew
    /// are accounted for): horizontal between the left and right edges at the principal
    /// row (u = −0.5 and u = W − 0.5, v = cy), vertical between the top and bottom edges at
    /// the principal column, diagonal between the top-left and bottom-right corners.
    ///
    /// For a centred principal point, cx = (W − 1)/2 and cy = (H − 1)/2, and no skew, this
    /// equals [`FieldOfView::try_from_sensor`]`(W, H, f)` per axis.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `width` and `height` are positive and finite;
    /// [`Error::NotFinite`] if an edge ray overflows.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::Real;
    /// use obscura_core::camera::pinhole::Pinhole;
    /// // 640 × 480 with f = 320 px and a centred principal point: 90° horizontally.
    /// let cam = Pinhole::try_new(320.0_f64, 320.0, 319.5, 239.5, 0.0).unwrap();
    /// let fov = cam.field_of_view(640.0, 480.0).unwrap();
    /// assert!((fov.horizontal - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// assert!((fov.vertical - 2.0 * Real::atan(0.75_f64)).abs() < 1e-15);
    /// ```
    pub fn field_of_view(&self, width: S, height: S) -> Result<FieldOfView<S>> {
        if !is_positive_finite(width) || !is_positive_finite(height) {
            return Err(Error::InvalidParameter);
        }
        let left = -S::HALF;
        let right = width - S::HALF;
        let top = -S::HALF;
        let bottom = height - S::HALF;
        let angle = |a: (S, S), b: (S, S)| -> Result<S> {
            let ra = self.homogeneous_ray(a)?;
            let rb = self.homogeneous_ray(b)?;
            angle_between(&ra, &rb)
        };
        Ok(FieldOfView {
            horizontal: angle((left, self.cy), (right, self.cy))?,
            vertical: angle((self.cx, top), (self.cx, bottom))?,
            diagonal: angle((left, top), (right, bottom))?,
        })
    }

    /// (x, y, 1) for the pixel (u, v): a ray through the pixel, not normalised.
    fn homogeneous_ray(&self, (u, v): (S, S)) -> Result<Vector3<S>> {
        let n = self.normalized_from_pixel(&Point2::new(u, v))?;
        Ok(Vector3::new(n.x, n.y, S::ONE))
    }
}

/// (X/Z, Y/Z) for a point in front of the camera.
///
/// # Errors
/// [`Error::NotFinite`] for non-finite input or overflow, [`Error::BehindCamera`] for Z ≤ 0.
#[inline]
fn normalized_from_camera<S: Real>(p: &Point3<S>) -> Result<Point2<S>> {
    if !all_finite(&p.coords) {
        return Err(Error::NotFinite);
    }
    if !(p.z > S::ZERO) {
        return Err(Error::BehindCamera);
    }
    finite_point(p.x / p.z, p.y / p.z)
}

/// (x − q·z)/z for the rounded quotient q = fl(x/z): the part of x/z that q lost. q·z is
/// formed exactly (error-free product); x − fl(q·z) is exact by Sterbenz's lemma.
#[inline]
fn quotient_residual<S: Real>(x: S, z: S, q: S) -> S {
    let (p, e) = two_product(q, z);
    ((x - p) - e) / z
}

/// `Ok((x, y))` if both are finite, else [`Error::NotFinite`].
#[inline]
fn finite_point<S: Real>(x: S, y: S) -> Result<Point2<S>> {
    if x.both_finite(y) {
        Ok(Point2::new(x, y))
    } else {
        Err(Error::NotFinite)
    }
}
