//! A calibrated camera against the true camera of a rendered scene: parameter by parameter
//! (error, and error in units of the solver's own standard deviation) and pixel by pixel over
//! the whole image (how far the recovered camera puts the true ray of each pixel).

use obscura_core::linalg::{Point2, Point3};

use crate::calibrate::Calibration;
use crate::scene::SceneCamera;

/// Pixels between samples of the image grid on which the two cameras are compared. 16 px gives
/// 4800 samples on a 1280×960 image: dense enough to find the worst pixel of a smooth
/// distortion field (it varies on the scale of the image, hundreds of pixels).
pub const GRID_STEP_PX: usize = 16;

/// One parameter, recovered and true.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    /// The parameter's name (fx, fy, cx, cy, skew, k1, …).
    pub name: &'static str,
    /// The true value.
    pub truth: f64,
    /// The recovered value.
    pub recovered: f64,
    /// The solver's standard deviation (0 for a fixed parameter).
    pub stddev: f64,
    /// Whether the parameter was held fixed.
    pub fixed: bool,
}

impl ParameterError {
    /// recovered − truth.
    #[must_use]
    pub fn error(&self) -> f64 {
        self.recovered - self.truth
    }

    /// (recovered − truth) / σ; `None` for a fixed parameter or σ = 0.
    #[must_use]
    pub fn error_in_sigma(&self) -> Option<f64> {
        (!self.fixed && self.stddev > 0.0).then(|| self.error() / self.stddev)
    }
}

/// The parameters of `cal` beside those of `truth`, in `cal.names` order. A coefficient the
/// true model does not have (a higher-order fit of a lower-order lens) has truth 0.
#[must_use]
pub fn parameter_errors(cal: &Calibration, truth: &SceneCamera) -> Vec<ParameterError> {
    let mut true_values: Vec<f64> = truth.pinhole.params().to_vec();
    true_values.extend(truth.coefficients());
    cal.names
        .iter()
        .enumerate()
        .map(|(i, &name)| ParameterError {
            name,
            truth: true_values.get(i).copied().unwrap_or(0.0),
            recovered: cal.intrinsics.get(i).copied().unwrap_or(f64::NAN),
            stddev: cal.stddev.get(i).copied().unwrap_or(0.0),
            fixed: !cal.free.contains(&name),
        })
        .collect()
}

/// How far apart two cameras put the same rays, over a grid of the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionDifference {
    /// Grid pixels compared.
    pub samples: usize,
    /// Grid pixels where either camera has no answer (outside a valid region).
    pub skipped: usize,
    /// RMS over the compared pixels (px).
    pub rms_px: f64,
    /// The largest difference (px).
    pub max_px: f64,
    /// Where the largest difference is (px).
    pub worst_pixel: [f64; 2],
}

/// For each pixel `u` of a grid with step [`GRID_STEP_PX`] over `[0, w−1]×[0, h−1]`: the ray
/// `r = truth⁻¹(u)` and the distance `‖recovered(r) − u‖`. Both cameras must be in the same
/// pixel frame; the comparison is meaningful only where the true camera has a ray.
#[must_use]
pub fn projection_difference(
    truth: &SceneCamera,
    recovered: &SceneCamera,
    image_size: [usize; 2],
) -> ProjectionDifference {
    let [w, h] = image_size;
    let coords = |n: usize| {
        let last = n.saturating_sub(1);
        (0..=last)
            .step_by(GRID_STEP_PX)
            .chain((!last.is_multiple_of(GRID_STEP_PX)).then_some(last))
    };
    let pixels = coords(h).flat_map(|y| coords(w).map(move |x| Point2::new(x as f64, y as f64)));
    grid_difference(pixels, |u| {
        let r = truth.ray(u).ok()?;
        let p = recovered.project(&Point3::from(r)).ok()?;
        Some((p - u).norm())
    })
}

/// The statistics of `moved(u)` (a distance in px, `None` where there is no answer) over
/// `pixels`: the one loop behind every "camera against camera over the image" comparison
/// (this module's, and `xcheck`'s against OpenCV and mrcal). Non-finite distances count as
/// skipped.
pub fn grid_difference(
    pixels: impl IntoIterator<Item = Point2<f64>>,
    moved: impl Fn(&Point2<f64>) -> Option<f64>,
) -> ProjectionDifference {
    let (mut samples, mut skipped, mut sum2, mut max, mut worst) = (0, 0, 0.0, 0.0, [0.0; 2]);
    for u in pixels {
        match moved(&u) {
            Some(d) if d.is_finite() => {
                samples += 1;
                sum2 += d * d;
                if d > max {
                    max = d;
                    worst = [u.x, u.y];
                }
            }
            _ => skipped += 1,
        }
    }
    ProjectionDifference {
        samples,
        skipped,
        rms_px: if samples > 0 {
            (sum2 / samples as f64).sqrt()
        } else {
            f64::NAN
        },
        max_px: max,
        worst_pixel: worst,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use obscura_core::{AnyDistortion, LensModel, Pinhole};

    fn camera(fx: f64, k1: f64) -> SceneCamera {
        SceneCamera::new(
            Pinhole::try_new(fx, fx, 319.5, 239.5, 0.0).expect("pinhole"),
            AnyDistortion::try_new(LensModel::OpenCv5, &[k1, 0.0, 0.0, 0.0, 0.0]).expect("lens"),
        )
    }

    #[test]
    fn a_camera_against_itself_differs_by_rounding_only() {
        let c = camera(500.0, -0.2);
        let d = projection_difference(&c, &c, [640, 480]);
        assert_eq!(d.skipped, 0);
        assert_eq!(d.samples, 41 * 31);
        assert!(d.max_px < 1e-9, "{d:?}");
    }

    #[test]
    fn a_focal_error_moves_the_corners_most() {
        // Without distortion a focal error δf moves pixel u by (u − c)·δf/f: largest at the
        // image corners, |(319.5, 239.5)|·0.01 = 3.99 px for a 1 % error.
        let truth = camera(500.0, 0.0);
        let wrong = camera(505.0, 0.0);
        let d = projection_difference(&truth, &wrong, [640, 480]);
        let expected = (319.5f64.hypot(239.5)) * 0.01;
        assert!((d.max_px - expected).abs() < 1e-9, "{d:?} vs {expected}");
        assert!(d.worst_pixel[0] == 0.0 || d.worst_pixel[0] == 639.0);
    }
}
