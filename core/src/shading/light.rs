//! [`Light`]: a point or directional light source with an intensity per channel.
//!
//! The intensity L is the radiance-like quantity Phong's model multiplies by the
//! reflectances; there is no distance fall-off (Phong's original model). A caller who wants
//! inverse-square fall-off scales the intensity of a point light itself.

use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3, all_finite, try_normalize};
use crate::math::Real;
use crate::shading::channels::Channels;

/// Where the light comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind<S: Real> {
    /// A point source at this position.
    Point(Point3<S>),
    /// A source at infinity in this direction: the unit vector pointing *towards* the light.
    Directional(Vector3<S>),
}

/// A light source: where it is and how bright it is in each channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light<S: Real, C: Channels<S>> {
    kind: LightKind<S>,
    intensity: C,
}

impl<S: Real, C: Channels<S>> Light<S, C> {
    /// A point light at `position` with `intensity`.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite position; [`Error::InvalidParameter`] for an
    /// intensity channel that is negative or not finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::Point3;
    /// use obscura_core::shading::{Light, LightKind, Rgb};
    /// let lamp = Light::try_point(Point3::new(0.0_f32, -2.0, 0.0), Rgb::gray(0.8)).unwrap();
    /// assert!(matches!(lamp.kind(), LightKind::Point(_)));
    /// assert!(Light::try_point(Point3::new(0.0_f32, 0.0, 0.0), -1.0_f32).is_err());
    /// ```
    pub fn try_point(position: Point3<S>, intensity: C) -> Result<Self> {
        if !all_finite(&position.coords) {
            return Err(Error::NotFinite);
        }
        Self::with_kind(LightKind::Point(position), intensity)
    }

    /// A directional light shining from direction `towards_light` (any non-zero length; it is
    /// normalised) with `intensity`.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::ZeroVector`] for the direction;
    /// [`Error::InvalidParameter`] for an intensity channel that is negative or not finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::{Vector3, norm};
    /// use obscura_core::shading::{Light, LightKind};
    /// let sun = Light::try_directional(Vector3::new(0.0_f64, 0.0, -2.0), 1.0).unwrap();
    /// if let LightKind::Directional(d) = sun.kind() {
    ///     assert!((norm(&d) - 1.0).abs() < 1e-15 && d.z < 0.0);
    /// }
    /// ```
    pub fn try_directional(towards_light: Vector3<S>, intensity: C) -> Result<Self> {
        let d = try_normalize(&towards_light)?;
        Self::with_kind(LightKind::Directional(d), intensity)
    }

    fn with_kind(kind: LightKind<S>, intensity: C) -> Result<Self> {
        if !intensity.is_non_negative_finite() {
            return Err(Error::InvalidParameter);
        }
        Ok(Self { kind, intensity })
    }

    /// Where the light is.
    #[inline]
    #[must_use]
    pub fn kind(&self) -> LightKind<S> {
        self.kind
    }

    /// The intensity per channel.
    #[inline]
    #[must_use]
    pub fn intensity(&self) -> C {
        self.intensity
    }

    /// The unit vector from `point` towards the light.
    ///
    /// # Errors
    /// [`Error::ZeroVector`] if `point` is at a point light's position; [`Error::NotFinite`]
    /// for a non-finite point or an overflowing difference.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::Point3;
    /// use obscura_core::shading::Light;
    /// let lamp = Light::try_point(Point3::new(0.0_f64, 0.0, 5.0), 1.0).unwrap();
    /// let l = lamp.direction_from(&Point3::new(0.0, 0.0, 1.0)).unwrap();
    /// assert_eq!((l.x, l.y, l.z), (0.0, 0.0, 1.0));
    /// ```
    pub fn direction_from(&self, point: &Point3<S>) -> Result<Vector3<S>> {
        match self.kind {
            LightKind::Point(position) => {
                if !all_finite(&point.coords) {
                    return Err(Error::NotFinite);
                }
                try_normalize(&(position - point))
            }
            LightKind::Directional(d) => Ok(d),
        }
    }
}

#[cfg(feature = "defmt")]
impl<S: Real> defmt::Format for LightKind<S> {
    fn format(&self, f: defmt::Formatter<'_>) {
        match self {
            Self::Point(p) => defmt::write!(f, "Point({})", p.coords.as_slice()),
            Self::Directional(d) => defmt::write!(f, "Directional({})", d.as_slice()),
        }
    }
}

#[cfg(feature = "defmt")]
impl<S: Real, C: Channels<S>> defmt::Format for Light<S, C> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "Light {{ kind: {}, intensity: {} }}",
            self.kind,
            self.intensity
        );
    }
}
