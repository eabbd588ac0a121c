//! Lens distortion models compatible with OpenCV: radial-tangential with 4, 5, 8 (rational)
//! and 12 (thin prism) coefficients, the Kannala-Brandt fisheye, and none.
//!
//! | model ([`LensModel`])  | type                  | coefficients, in order                     |
//! |------------------------|-----------------------|--------------------------------------------|
//! | `pinhole`              | [`NoDistortion`]      | —                                          |
//! | `opencv4`              | [`OpenCv4`]           | k1 k2 p1 p2                                |
//! | `opencv5`              | [`OpenCv5`]           | k1 k2 p1 p2 k3                             |
//! | `opencv8`              | [`OpenCv8`]           | k1 k2 p1 p2 k3 k4 k5 k6                    |
//! | `opencv12`             | [`OpenCv12`]          | k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4        |
//! | `kannala_brandt4`      | [`KannalaBrandt4`]    | k1 k2 k3 k4 (`cv::fisheye`)                |
//!
//! Names, counts and the parser come from the one table in [`LensModel`]; the OpenCV names
//! and orders are those of `cv::projectPoints` and mrcal's LENSMODEL_OPENCV4/5/8/12;
//! [`AnyDistortion`] picks a model at run time.
//!
//! ## Conventions
//!
//! Every model maps *normalised* image coordinates: an undistorted point x = (X/Z, Y/Z) of a
//! camera-frame point goes to a distorted point x_d, and the camera multiplies by K:
//! pixel = (fx·x_d + cx, fy·y_d + cy) (plus the skew α·fx·y_d of `cv::fisheye`). The fisheye
//! also takes rays ([`KannalaBrandt4::project_ray`], [`KannalaBrandt4::unproject_ray`]), which
//! reach 90° and beyond. Jacobians are ∂x_d/∂x (2×2) and ∂x_d/∂k (2×N, columns in coefficient
//! order).
//!
//! ## Valid region
//!
//! Each model computes at construction the region where it is a smooth one-to-one map
//! ([`ValidRegion`], [`Distortion::valid_region`]), and rejects points outside it in both
//! directions with [`Error::OutsideValidRegion`](crate::Error::OutsideValidRegion):
//!
//! - **OpenCV**: the open disc r < r_valid, where r_valid is the smallest of the first
//!   positive root of d(r·radial(r))/dr (the radial map folds, hard-cases DIST-1), the first
//!   pole of the rational denominator, the radius beyond which the tangential and thin-prism
//!   terms could make det J vanish (DIST-5; a certified bound, so det J > 0 on the whole disc),
//!   and [`MAX_RADIUS`]. Roots are isolated exactly (derivative sequence + bracketed Newton),
//!   the 2-D bound by a scan with refinement; details in the `opencv_region` source.
//! - **Kannala-Brandt**: θ < θ_max = min(θ*, π), θ* the first root of dθ_d/dθ (FISH-1), and
//!   distorted radii below θ_d,max = θ_d(θ_max) (FISH-2).
//!
//! ## Undistortion
//!
//! [`Distortion::undistort`] solves distort(x) = x_d:
//!
//! - OpenCV: Newton's method on F(x) = distort(x) − x_d with the analytic 2×2 Jacobian, from
//!   x_d, with a backtracking line search that accepts a step only if it stays inside the valid
//!   disc and decreases ‖F‖∞ (Armijo). The merit decreases monotonically, so the iteration
//!   cannot cycle (DIST-2), and it never crosses the fold onto the wrong branch (DIST-1).
//!   Distorted points beyond the image of the disc are rejected up front or, in the thin band
//!   where the bound is not decisive, when the iteration stalls against the boundary (DIST-4).
//! - Kannala-Brandt: Newton on θ_d(θ) = r_d safeguarded by bisection on [0, θ_max].
//!
//! The iteration stops when the forward residual ‖F‖∞ is ≤ the caller's `tolerance` or at
//! the resolution of the scalar type: a residual ≤ 2ε·s, where s is the scale of the model's
//! terms at the iterate ([`ROUNDING_FLOOR_ULPS`]), or a Newton correction below 4 ulps of the
//! iterate, which is then applied ([`STEP_FLOOR_ULPS`]), or — when rounding noise keeps any
//! step from reducing the residual — a residual ≤ 64ε·s ([`STAGNATION_FLOOR_ULPS`]). These
//! tests scale with ε, so they are met in f32 as in f64 (DIST-3's f32 trap), and they make the
//! result as accurate as the precision allows rather than as loose as a threshold. Otherwise
//! the call fails with [`Error::NotConverged`](crate::Error::NotConverged) after
//! [`UndistortOptions::max_iterations`] steps. Ordinary lenses converge in 3–5 steps, points
//! next to a fold or a pole in up to ≈ 15.
//!
//! ## f32 error budget
//!
//! Measured by `core/tests/distortion_f32_budget.rs` (`--nocapture` prints the table) against
//! the same computation in f64 with the same coefficient values, on a 161×121 grid of pixels
//! covering the whole image, for the two cameras of the issue and four lenses: *typical*
//! OpenCV4 (k1 = −0.28, k2 = 0.07, p1 = 5e-4, p2 = −3e-4), *strong* OpenCV5 barrel
//! (k1 = −0.42, k2 = 0.18, p1 = 1e-3, p2 = −8e-4, k3 = −0.03), a *rational* wide-angle OpenCV8
//! (k = 1.2, 0.3, 1e-4, −2e-4, 0.005, 1.6, 0.6, 0.02; the VGA corner is 66° off-axis) and a
//! fisheye (k = 0.05, −0.01, 0.002, −3e-4). Errors are in pixels of an ideal pinhole image
//! (f·|Δx|), starting from the f32 rounding of the exact input, so they include its
//! quantisation.
//!
//! | camera              | lens     | distort, max (rms) px | undistort, max (rms) px |
//! |---------------------|----------|-----------------------|-------------------------|
//! | 640×480, f = 500    | typical  | 6.1e-5 (1.2e-5)       | 2.1e-4 (3.7e-5)         |
//! | 640×480, f = 500    | strong   | 6.4e-5 (1.3e-5)       | 1.8e-4 (3.3e-5)         |
//! | 640×480, f = 500    | rational | 7.9e-5 (1.6e-5)       | 2.8e-4 (5.4e-5)         |
//! | 640×480, f = 500    | fisheye  | 6.4e-5 (1.4e-5)       | 1.1e-4 (2.7e-5)         |
//! | 4000×3000, f = 3000 | typical  | 3.6e-4 (7.7e-5)       | 1.2e-3 (2.3e-4)         |
//! | 4000×3000, f = 3000 | strong   | 3.4e-4 (7.9e-5)       | 1.0e-3 (2.1e-4)         |
//! | 4000×3000, f = 3000 | rational | 5.6e-4 (1.0e-4)       | 1.7e-3 (3.2e-4)         |
//! | 4000×3000, f = 3000 | fisheye  | 4.0e-4 (9.1e-5)       | 6.6e-4 (1.7e-4)         |
//!
//! Every pixel stays within 2ε·f·(1 + |x|)² (|x| the normalised radius), and the test asserts
//! 4ε·f·(1 + |x|)²: the error is a few ulp of the normalised coordinates times the focal
//! length, so it grows linearly with f — ≈ 3e-4 px for a VGA camera, ≈ 2e-3 px for a 12 MP
//! one, far below detection noise (≈ 0.05 px). Undistortion loses a factor ≈ 3 more than
//! distortion through 1/σ_min(J) (the barrel compresses the edge). For better than that in
//! f32, keep the principal point in the image coordinates small (they are: normalised
//! coordinates are centred) and avoid chaining conversions.

mod any;
mod jacobians;
mod kannala_brandt;
mod model;
mod newton;
mod none;
mod opencv;
mod opencv_region;
mod poly;
mod region;
mod undistort;

pub use any::AnyDistortion;
pub use jacobians::DistortionJacobians;
pub use kannala_brandt::{KannalaBrandt4, RayJacobians};
pub use model::{LensModel, MAX_DISTORTION_COEFFICIENTS, N_CORE_INTRINSICS};
pub use newton::{ROUNDING_FLOOR_ULPS, STAGNATION_FLOOR_ULPS, STEP_FLOOR_ULPS};
pub use none::NoDistortion;
pub use opencv::{OpenCv4, OpenCv5, OpenCv8, OpenCv12, OpenCvDistortion};
pub use opencv_region::MAX_RADIUS;
pub use region::{RegionLimit, ValidRegion};
pub use undistort::{DEFAULT_MAX_ITERATIONS, UndistortOptions, Undistorted};

use crate::error::Result;
use crate::linalg::Point2;
use crate::math::Real;

/// A lens distortion model with `N` coefficients, acting on normalised image coordinates.
///
/// Implemented by [`NoDistortion`] (N = 0), [`OpenCv4`], [`OpenCv5`], [`OpenCv8`],
/// [`OpenCv12`] and [`KannalaBrandt4`] (N = 4). `N` always equals
/// `Self::MODEL.n_distortion()`.
pub trait Distortion<S: Real, const N: usize> {
    /// The model's row in the table of [`LensModel`].
    const MODEL: LensModel;

    /// The coefficients, in the model's order.
    fn coefficients(&self) -> [S; N];

    /// The region where the model is valid (computed at construction).
    fn valid_region(&self) -> ValidRegion<S>;

    /// The radius of the disc of valid undistorted normalised points (∞ if unbounded):
    /// `valid_region().max_radius`.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, OpenCv8};
    /// // k4 = −1 puts a pole of the rational model at r = 1 (hard-cases DIST-1).
    /// let d = OpenCv8::try_new([0.0_f64, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0]).unwrap();
    /// assert!((d.max_valid_radius() - 1.0).abs() < 1e-12);
    /// ```
    #[inline]
    fn max_valid_radius(&self) -> S {
        self.valid_region().max_radius
    }

    /// Whether `point` (undistorted, normalised) is finite and inside the valid region.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, OpenCv4};
    /// use obscura_core::linalg::Point2;
    /// // p1 = 0.3 folds the map at y = −1/(6 p1) (hard-cases DIST-5).
    /// let d = OpenCv4::try_new([0.0_f64, 0.0, 0.3, 0.0]).unwrap();
    /// assert!(d.is_valid(&Point2::new(0.0, -0.4)));
    /// assert!(!d.is_valid(&Point2::new(0.0, -0.6)));
    /// ```
    fn is_valid(&self, point: &Point2<S>) -> bool;

    /// The distorted normalised point of the undistorted normalised point `point`.
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for non-finite input (or output, next to
    /// a pole), [`Error::OutsideValidRegion`](crate::Error::OutsideValidRegion) outside the
    /// valid region.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, OpenCv5};
    /// use obscura_core::linalg::Point2;
    /// let d = OpenCv5::try_new([-0.6_f64, 0.0, 0.0, 0.0, 0.0]).unwrap();
    /// let xd = d.distort(&Point2::new(0.5, 0.0)).unwrap();
    /// assert!((xd.x - 0.5 * (1.0 - 0.6 * 0.25)).abs() < 1e-15);
    /// // r = 1.2 is beyond the fold at r* = 0.745 (it would land at r_d = 0.1632).
    /// assert!(d.distort(&Point2::new(1.2, 0.0)).is_err());
    /// ```
    fn distort(&self, point: &Point2<S>) -> Result<Point2<S>>;

    /// [`Distortion::distort`] with ∂x_d/∂x and ∂x_d/∂k.
    ///
    /// # Errors
    /// As [`Distortion::distort`].
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, OpenCv4};
    /// use obscura_core::linalg::Point2;
    /// let d = OpenCv4::try_new([0.1_f64, 0.0, 0.0, 0.0]).unwrap();
    /// let j = d.distort_with_jacobians(&Point2::new(0.5, 0.0)).unwrap();
    /// // x_d = x + k1·x³: ∂x_d/∂x = 1 + 3k1x², ∂x_d/∂k1 = x³.
    /// assert!((j.d_point[(0, 0)] - 1.075).abs() < 1e-15);
    /// assert!((j.d_coefficients[(0, 0)] - 0.125).abs() < 1e-15);
    /// ```
    fn distort_with_jacobians(&self, point: &Point2<S>) -> Result<DistortionJacobians<S, N>>;

    /// The undistorted normalised point x with distort(x) = `distorted` (module docs for the
    /// algorithm and the tolerance).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for non-finite input,
    /// [`Error::OutsideValidRegion`](crate::Error::OutsideValidRegion) if `distorted` has no
    /// preimage in the valid region (never the input returned unchanged),
    /// [`Error::NotConverged`](crate::Error::NotConverged) if the iteration cap is reached, and
    /// for the fisheye [`Error::BehindCamera`](crate::Error::BehindCamera) if the preimage is
    /// a ray at 90° or more.
    ///
    /// ```
    /// use obscura_core::camera::distortion::{Distortion, OpenCv5, UndistortOptions};
    /// use obscura_core::linalg::Point2;
    /// let d = OpenCv5::try_new([-0.6_f64, 0.0, 0.0, 0.0, 0.0]).unwrap();
    /// let o = UndistortOptions::default();
    /// // r_d = 0.1632 has two preimages, 0.1659 and 1.2: only the valid one comes back.
    /// let u = d.undistort(&Point2::new(0.1632, 0.0), &o).unwrap();
    /// assert!((u.point.x - 0.1659416862).abs() < 1e-9 && u.residual <= 1e-15);
    /// // Beyond r_d,max = 0.4969 there is no preimage (hard-cases DIST-4).
    /// assert!(d.undistort(&Point2::new(0.6, 0.0), &o).is_err());
    /// ```
    fn undistort(
        &self,
        distorted: &Point2<S>,
        options: &UndistortOptions<S>,
    ) -> Result<Undistorted<S>>;
}
