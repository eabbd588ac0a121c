//! `defmt::Format` for the homogeneous primitives (feature `defmt`). nalgebra's vectors do not
//! implement it, so the coordinates are written one by one.

use super::{Conditioned, Homog2, Homog3, Line2, Line3, ParametricLine3, Plane3};
use crate::math::Real;

impl<S: Real> defmt::Format for Homog2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let c = &self.coords;
        defmt::write!(f, "Homog2({}, {}, {})", c.x, c.y, c.z);
    }
}

impl<S: Real> defmt::Format for Line2<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let c = &self.coords;
        defmt::write!(f, "Line2({}, {}, {})", c.x, c.y, c.z);
    }
}

impl<S: Real> defmt::Format for Homog3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let c = &self.coords;
        defmt::write!(f, "Homog3({}, {}, {}, {})", c.x, c.y, c.z, c.w);
    }
}

impl<S: Real> defmt::Format for Plane3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let c = &self.coords;
        defmt::write!(f, "Plane3({}, {}, {}, {})", c.x, c.y, c.z, c.w);
    }
}

impl<S: Real> defmt::Format for Line3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let (d, m) = (&self.direction, &self.moment);
        defmt::write!(
            f,
            "Line3(d = ({}, {}, {}), m = ({}, {}, {}))",
            d.x,
            d.y,
            d.z,
            m.x,
            m.y,
            m.z
        );
    }
}

impl<S: Real> defmt::Format for ParametricLine3<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let (p, q) = (&self.p, &self.q);
        defmt::write!(
            f,
            "ParametricLine3(p = ({}, {}, {}), q = ({}, {}, {}))",
            p.x,
            p.y,
            p.z,
            q.x,
            q.y,
            q.z
        );
    }
}

impl<T: defmt::Format, S: Real> defmt::Format for Conditioned<T, S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Conditioned({}, sine = {})", self.value, self.sine);
    }
}
