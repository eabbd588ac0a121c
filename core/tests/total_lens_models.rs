//! Totality suite of the lens-model table (`camera::distortion::model`): the one registry of
//! model names, aliases and coefficient names that the host reads (scenes, camera files and the
//! command line all parse through it).
//!
//! - `LensModel` (`names_parse_back`): `LensModel::aliases`: every canonical name, alias and mrcal
//!   name parses back to its model with `from_name`, and no two models share a name or alias;
//!   `kb4` is the Kannala-Brandt model's alias.
//! - `LensModel` (`coefficients_match_the_distortion_types`): `LensModel::coefficient_names`
//!   has the count of the core's distortion type of the model (`AnyDistortion::try_new` accepts
//!   exactly that many coefficients and reports the model back) and OpenCV's order;
//!   `LensModel::is_opencv` holds exactly for the models with tangential terms p1, p2.

use std::collections::HashSet;

use obscura_core::camera::distortion::{AnyDistortion, LensModel};

#[test]
fn names_parse_back() {
    let mut all = HashSet::new();
    for m in LensModel::ALL {
        let names = core::iter::once(m.name())
            .chain(m.aliases().iter().copied())
            .chain(m.mrcal_name());
        for n in names {
            assert_eq!(LensModel::from_name(n), Ok(m), "{n}");
            assert!(all.insert(n), "{n} names two models");
        }
    }
    assert_eq!(LensModel::from_name("kb4"), Ok(LensModel::KannalaBrandt4));
    assert!(LensModel::from_name("KB4").is_err(), "names match exactly");
}

#[test]
fn coefficients_match_the_distortion_types() {
    for m in LensModel::ALL {
        let names = m.coefficient_names();
        assert_eq!(names.len(), m.n_distortion());
        let zeros = vec![0.0_f64; names.len()];
        let d = AnyDistortion::try_new(m, &zeros).expect("zero coefficients are valid");
        assert_eq!(d.model(), m);
        let one_more = vec![0.0_f64; names.len() + 1];
        assert!(
            AnyDistortion::try_new(m, &one_more).is_err(),
            "{m}: accepts too many"
        );
        assert_eq!(
            m.is_opencv(),
            names.contains(&"p1") && names.contains(&"p2"),
            "{m}"
        );
        if m.is_opencv() {
            let opencv = [
                "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4",
            ];
            assert_eq!(names, &opencv[..names.len()], "{m}: OpenCV order");
        }
    }
}
