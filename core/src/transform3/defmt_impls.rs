//! `defmt::Format` for the 3D transforms (feature `defmt`). nalgebra's vectors and matrices do
//! not implement it, so their entries are printed from their slices (matrices column-major).

use crate::math::Real;
use crate::transform3::{Affine3, Projective3, Rigid3, Similarity3, Translation3};

impl<S: Real> defmt::Format for Translation3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Translation3 {{ vector: {} }}", self.vector.as_slice());
    }
}

impl<S: Real> defmt::Format for Rigid3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Rigid3 {{ rotation: {}, translation: {} }}",
            self.rotation,
            self.translation.as_slice()
        );
    }
}

impl<S: Real> defmt::Format for Similarity3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Similarity3 {{ scale: {}, rotation: {}, translation: {} }}",
            self.scale(),
            self.rotation(),
            self.translation().as_slice()
        );
    }
}

impl<S: Real> defmt::Format for Affine3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Affine3 {{ linear (column-major): {}, translation: {} }}",
            self.linear().as_slice(),
            self.translation().as_slice()
        );
    }
}

impl<S: Real> defmt::Format for Projective3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Projective3 {{ matrix (column-major): {} }}",
            self.as_matrix().as_slice()
        );
    }
}
