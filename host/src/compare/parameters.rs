//! Two cameras parameter by parameter.

use obscura_core::LensModel;

use crate::calibrate::params::PINHOLE_NAMES;
use crate::scene::SceneCamera;

/// One parameter of a camera beside its reference value.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterComparison {
    /// Its name (fx, fy, cx, cy, skew, then the model's coefficients).
    pub name: &'static str,
    /// The compared (recovered) camera's value.
    pub value: f64,
    /// The reference's value (the truth, or another solver's).
    pub reference: f64,
    /// The compared camera's standard deviation; `None` when it has none (a fixed parameter,
    /// or a camera without uncertainty).
    pub sigma: Option<f64>,
}

impl ParameterComparison {
    /// value − reference.
    #[must_use]
    pub fn difference(&self) -> f64 {
        self.value - self.reference
    }

    /// (value − reference)/σ; `None` without a positive σ.
    #[must_use]
    pub fn difference_in_sigma(&self) -> Option<f64> {
        self.sigma
            .filter(|&s| s > 0.0)
            .map(|s| self.difference() / s)
    }
}

/// Two cameras whose parameters cannot be set side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("cannot compare a {compared} camera with a {reference} camera parameter by parameter")]
pub struct ModelMismatch {
    /// The compared camera's model.
    pub compared: LensModel,
    /// The reference's model.
    pub reference: LensModel,
}

/// Whether the model is of the polynomial family (pinhole, opencv4/5/8/12), in which each
/// model is the next larger one with its extra coefficients zero.
fn polynomial(model: LensModel) -> bool {
    model != LensModel::KannalaBrandt4
}

/// fx fy cx cy skew, then the coefficients in the model's order.
pub(crate) fn raw_parameters(camera: &SceneCamera) -> Vec<f64> {
    let mut v = camera.pinhole.params().to_vec();
    v.extend(camera.coefficients());
    v
}

/// The parameters of `compared` beside those of `reference`: fx fy cx cy, skew unless it is 0
/// in both and has no σ, then `compared`'s coefficients. `sigma` is `compared`'s standard
/// deviations in the same raw order (fx fy cx cy skew, coefficients), 0 for a fixed
/// parameter; `None` for a camera without them. A coefficient the reference's model does not
/// have is 0 in it (an opencv8 fit of an opencv5 lens: k4 … k6 against 0).
///
/// # Errors
/// [`ModelMismatch`] for models of different families (kb4 against an OpenCV model), whose
/// coefficients of the same name mean different things.
pub fn compare_parameters(
    compared: &SceneCamera,
    sigma: Option<&[f64]>,
    reference: &SceneCamera,
) -> Result<Vec<ParameterComparison>, ModelMismatch> {
    let (model, ref_model) = (compared.model(), reference.model());
    if model != ref_model && !(polynomial(model) && polynomial(ref_model)) {
        return Err(ModelMismatch {
            compared: model,
            reference: ref_model,
        });
    }
    let (values, reference_values) = (raw_parameters(compared), raw_parameters(reference));
    let sigma_of = |i: usize| sigma.map(|s| s.get(i).copied().unwrap_or(0.0));
    let names = PINHOLE_NAMES.iter().chain(model.coefficient_names());
    Ok(names
        .enumerate()
        .map(|(i, &name)| ParameterComparison {
            name,
            value: values.get(i).copied().unwrap_or(f64::NAN),
            reference: reference_values.get(i).copied().unwrap_or(0.0),
            sigma: sigma_of(i).filter(|&s| s > 0.0),
        })
        .filter(|p| {
            !(p.name == "skew" && p.value == 0.0 && p.reference == 0.0 && p.sigma.is_none())
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use obscura_core::{AnyDistortion, Pinhole};

    fn camera(model: LensModel, fx: f64, coefficients: &[f64]) -> SceneCamera {
        SceneCamera::new(
            Pinhole::try_new(fx, fx + 1.0, 320.0, 240.0, 0.0).expect("pinhole"),
            AnyDistortion::try_new(model, coefficients).expect("lens"),
        )
    }

    #[test]
    fn differences_and_sigmas_follow_the_raw_order() {
        let truth = camera(LensModel::OpenCv4, 500.0, &[-0.2, 0.05, 0.0, 0.0]);
        let fit = camera(LensModel::OpenCv4, 502.0, &[-0.21, 0.05, 1e-4, 0.0]);
        let sigma = [1.0, 1.0, 0.5, 0.5, 0.0, 0.01, 0.0, 1e-4, 1e-4];
        let rows = compare_parameters(&fit, Some(&sigma), &truth).expect("same model");
        let names: Vec<_> = rows.iter().map(|r| r.name).collect();
        assert_eq!(names, ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"]);
        assert_eq!(rows[0].difference(), 2.0);
        assert_eq!(rows[0].difference_in_sigma(), Some(2.0));
        assert!((rows[4].difference_in_sigma().expect("σ") + 1.0).abs() < 1e-12);
        // k2 has σ 0 (fixed): no σ, no difference/σ.
        assert_eq!((rows[5].sigma, rows[5].difference_in_sigma()), (None, None));
        assert!(
            compare_parameters(&fit, None, &truth).expect("same model")[0]
                .sigma
                .is_none()
        );
    }

    #[test]
    fn a_larger_polynomial_model_is_compared_against_zeros_and_kb4_is_refused() {
        let truth = camera(LensModel::OpenCv4, 500.0, &[-0.2, 0.05, 0.0, 0.0]);
        let fit = camera(LensModel::OpenCv5, 500.0, &[-0.2, 0.05, 0.0, 0.0, 0.003]);
        let rows = compare_parameters(&fit, None, &truth).expect("nested models");
        let k3 = rows.iter().find(|r| r.name == "k3").expect("k3");
        assert_eq!((k3.value, k3.reference), (0.003, 0.0));
        let kb4 = camera(LensModel::KannalaBrandt4, 500.0, &[0.01, 0.0, 0.0, 0.0]);
        assert_eq!(
            compare_parameters(&kb4, None, &truth),
            Err(ModelMismatch {
                compared: LensModel::KannalaBrandt4,
                reference: LensModel::OpenCv4
            })
        );
    }
}
