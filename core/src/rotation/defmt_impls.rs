//! `defmt::Format` for the 3D rotation types (feature `defmt`). nalgebra's matrices do not
//! implement it, so the entries are printed from their slices (column-major).

use crate::math::Real;
use crate::rotation::{Rotation3, UnitQuaternion};

impl<S: Real> defmt::Format for Rotation3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Rotation3 {{ matrix (column-major): {} }}",
            self.matrix().as_slice()
        );
    }
}

impl<S: Real> defmt::Format for UnitQuaternion<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "UnitQuaternion {{ w: {}, x: {}, y: {}, z: {} }}",
            self.w(),
            self.x(),
            self.y(),
            self.z()
        );
    }
}
