//! The undistortion contract: what the caller asks for ([`UndistortOptions`]) and what comes
//! back ([`Undistorted`]).

use crate::error::{Error, Result};
use crate::linalg::Point2;
use crate::math::Real;

/// Default iteration cap of the undistortion solvers.
///
/// Newton converges quadratically: ordinary lenses need 3–5 steps in f64 and f32 (DIST-3),
/// points close to a fold or a pole (where the map is nearly singular or very steep) converge
/// only linearly at first and need up to ≈ 15 (measured over the example sets of
/// `core/tests/distortion_suite.rs`). 32 leaves a margin and still bounds the cost of a point
/// that has no preimage (≈ 32 evaluations of the model and its Jacobian).
pub const DEFAULT_MAX_ITERATIONS: u32 = 32;

/// Options of an undistortion call: an iteration cap and a residual tolerance.
///
/// The tolerance is on the forward residual ‖distort(x) − x_d‖∞ in normalised image units
/// (pixels divided by the focal length; [`UndistortOptions::from_pixels`] converts). The
/// iteration also stops, successfully, at the resolution of the scalar type (see the module
/// docs of [`crate::camera::distortion`]): a tolerance below it cannot be met, and a fixed
/// threshold such as 1e-12 can never be met in f32 (hard-cases DIST-3), so the solver does not
/// insist. The default tolerance is 0, i.e. "as accurate as the precision allows".
///
/// ```
/// use obscura_core::camera::distortion::UndistortOptions;
/// let tight = UndistortOptions::<f64>::default();
/// assert_eq!(tight.tolerance, 0.0);
/// // 0.01 px at a focal length of 500 px:
/// let loose = UndistortOptions::<f64>::from_pixels(0.01, 500.0).unwrap();
/// assert!((loose.tolerance - 2e-5).abs() < 1e-18);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct UndistortOptions<S> {
    /// Most Newton steps to take before giving up with [`Error::NotConverged`].
    pub max_iterations: u32,
    /// Accepted forward residual ‖distort(x) − x_d‖∞, normalised units, ≥ 0. NaN or negative
    /// values act as 0.
    pub tolerance: S,
}

impl<S: Real> Default for UndistortOptions<S> {
    /// [`DEFAULT_MAX_ITERATIONS`] and tolerance 0 (the rounding floor of the model).
    fn default() -> Self {
        Self {
            max_iterations: DEFAULT_MAX_ITERATIONS,
            tolerance: S::ZERO,
        }
    }
}

impl<S: Real> UndistortOptions<S> {
    /// Options with an explicit cap and tolerance (normalised units).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `tolerance` is negative, NaN or infinite.
    ///
    /// ```
    /// use obscura_core::camera::distortion::UndistortOptions;
    /// let o = UndistortOptions::new(10, 1e-9_f64).unwrap();
    /// assert_eq!(o.max_iterations, 10);
    /// assert!(UndistortOptions::new(10, -1.0_f64).is_err());
    /// ```
    pub fn new(max_iterations: u32, tolerance: S) -> Result<Self> {
        if !(tolerance >= S::ZERO) || !tolerance.is_finite() {
            return Err(Error::InvalidParameter);
        }
        Ok(Self {
            max_iterations,
            tolerance,
        })
    }

    /// Options with the default cap and a tolerance of `tolerance_px` pixels for a camera of
    /// focal length `focal_px` pixels (tolerance = `tolerance_px / focal_px` normalised).
    /// For fx ≠ fy pass the larger, which makes the tolerance the tighter one.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `tolerance_px` is negative or non-finite, or `focal_px`
    /// is not positive and finite.
    ///
    /// ```
    /// use obscura_core::camera::distortion::UndistortOptions;
    /// let o = UndistortOptions::<f32>::from_pixels(1e-3, 3000.0).unwrap();
    /// assert!((o.tolerance - 3.3333e-7).abs() < 1e-10);
    /// assert!(UndistortOptions::<f32>::from_pixels(1e-3, 0.0).is_err());
    /// ```
    pub fn from_pixels(tolerance_px: S, focal_px: S) -> Result<Self> {
        if !(tolerance_px >= S::ZERO)
            || !tolerance_px.is_finite()
            || !(focal_px > S::ZERO)
            || !focal_px.is_finite()
        {
            return Err(Error::InvalidParameter);
        }
        Self::new(DEFAULT_MAX_ITERATIONS, tolerance_px / focal_px)
    }

    /// The same options with another iteration cap.
    #[inline]
    #[must_use]
    pub const fn with_max_iterations(mut self, max_iterations: u32) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The tolerance with NaN and negative values replaced by 0.
    #[inline]
    pub(crate) fn sanitized_tolerance(&self) -> S {
        if self.tolerance > S::ZERO {
            self.tolerance
        } else {
            S::ZERO
        }
    }
}

/// A converged undistortion: the undistorted normalised point and how it was reached.
///
/// Only converged results are returned: a call that hits its iteration cap returns
/// [`Error::NotConverged`], and one whose input has no preimage in the valid region returns
/// [`Error::OutsideValidRegion`] (never the input unchanged, hard-cases DIST-4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Undistorted<S: Real> {
    /// The undistorted normalised point x with distort(x) = x_d.
    pub point: Point2<S>,
    /// Newton steps taken (0 when the starting point already met the tolerance).
    pub iterations: u32,
    /// The final forward residual ‖distort(x) − x_d‖∞ as computed in `S`, normalised units
    /// (for the fisheye model: |θ_d(θ) − r_d|, the same quantity along the radius).
    pub residual: S,
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for Undistorted<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Undistorted {{ point: {}, iterations: {}, residual: {} }}",
            self.point.coords.as_slice(),
            self.iterations,
            self.residual
        );
    }
}
