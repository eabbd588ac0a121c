//! [`ThinLens`]: focus, magnification, defocus blur and depth of field of an ideal thin lens.
//!
//! A lens of focal length f and f-number N has the aperture (entrance pupil) diameter
//! A = f/N. An object at distance o in front of it is imaged at the distance i behind it with
//!
//! ```text
//! 1/f = 1/o + 1/i        ⇔        i = f·o/(o − f)
//! ```
//!
//! All lengths share one unit (metres, millimetres: the caller's choice) and are measured from
//! the lens along the optical axis; o > 0 is a real object. o > f gives a real image (i > 0),
//! o < f a virtual one (i < 0), o = f an image at infinity.
//!
//! ## Why i = f·o/(o − f) (hard-cases F32-1)
//!
//! The textbook `1/(1/f − 1/o)` rounds both reciprocals before subtracting them; when o is
//! within a few ulp of f the difference has no correct digits (f32, f = 0.035, o = f + 5 ulp:
//! 65536 instead of 65766.72, 0.35 % off). In `f·(o/(o − f))` the difference o − f is exact
//! by Sterbenz's lemma (f/2 ≤ o ≤ 2f, with gradual underflow), and the two remaining
//! roundings bound the relative error by ≈ ε — with 2 multiplications and 1 division instead
//! of 3 divisions. Forming `o/(o − f)` before multiplying by f also keeps f·o from
//! overflowing when both are large.
//!
//! ## Defocus
//!
//! With the sensor at the image distance of the focus distance o, a point at depth Z is
//! imaged as a disc (the circle of confusion) of diameter
//!
//! ```text
//! c(Z) = A · |Z − o| / Z · f / (o − f),        Z > 0, o > f
//! ```
//!
//! (from similar triangles: c = A·|i(Z) − i(o)|/|i(Z)|; valid for every Z > 0, including
//! Z < f, whose virtual image still gives a blur disc of this size). c(o) = 0, c decreases on
//! (0, o) and increases on (o, ∞) towards A·f/(o − f).
//!
//! For an acceptable circle of confusion c the **hyperfocal distance** is
//! H = f²/(N·c) + f, and the depth of field around o is
//!
//! ```text
//! near = o·(H − f)/((H − f) + (o − f))
//! far  = o·(H − f)/((H − f) − (o − f))   for o < H,   infinite for o ≥ H
//! ```
//!
//! (solving c(Z) = c on either side of o). The far limit is a [`FarLimit`], never a silent ∞.

use crate::camera::fov::is_positive_finite;
use crate::error::{Error, Result};
use crate::math::Real;

/// An ideal thin lens: focal length f > 0 and f-number N > 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ThinLens<S: Real> {
    focal_length: S,
    f_number: S,
}

/// The far limit of the depth of field.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FarLimit<S: Real> {
    /// Everything up to this distance is acceptably sharp.
    Finite(S),
    /// Acceptably sharp out to infinity: the lens is focused at or beyond the hyperfocal
    /// distance.
    Infinite,
}

/// The range of depths imaged with at most the acceptable circle of confusion.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DepthOfField<S: Real> {
    /// The nearest acceptably sharp depth (≤ the focus distance).
    pub near: S,
    /// The farthest acceptably sharp depth (≥ the focus distance), or infinity.
    pub far: FarLimit<S>,
}

impl<S: Real> FarLimit<S> {
    /// The distance if finite, `None` for [`FarLimit::Infinite`].
    #[inline]
    #[must_use]
    pub fn finite(&self) -> Option<S> {
        match *self {
            Self::Finite(d) => Some(d),
            Self::Infinite => None,
        }
    }
}

impl<S: Real> DepthOfField<S> {
    /// `true` if `depth` lies within [near, far].
    #[inline]
    #[must_use]
    pub fn contains(&self, depth: S) -> bool {
        depth >= self.near
            && match self.far {
                FarLimit::Finite(far) => depth <= far,
                FarLimit::Infinite => true,
            }
    }

    /// far − near if the far limit is finite.
    #[inline]
    #[must_use]
    pub fn total(&self) -> Option<S> {
        self.far.finite().map(|far| far - self.near)
    }
}

impl<S: Real> ThinLens<S> {
    /// A thin lens of focal length `focal_length` and f-number `f_number` (aperture diameter
    /// `focal_length / f_number`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are positive and finite and the aperture
    /// diameter is finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// // A 50 mm f/2 lens, lengths in metres.
    /// let lens = ThinLens::try_new(0.05_f64, 2.0).unwrap();
    /// assert!((lens.aperture_diameter() - 0.025).abs() < 1e-17);
    /// assert!(ThinLens::try_new(0.05_f32, 0.0).is_err());
    /// ```
    pub fn try_new(focal_length: S, f_number: S) -> Result<Self> {
        if !is_positive_finite(focal_length)
            || !is_positive_finite(f_number)
            || !(focal_length / f_number).is_finite()
        {
            return Err(Error::InvalidParameter);
        }
        Ok(Self {
            focal_length,
            f_number,
        })
    }

    /// The focal length f.
    #[inline]
    #[must_use]
    pub fn focal_length(&self) -> S {
        self.focal_length
    }

    /// The f-number N.
    #[inline]
    #[must_use]
    pub fn f_number(&self) -> S {
        self.f_number
    }

    /// The aperture diameter A = f/N.
    #[inline]
    #[must_use]
    pub fn aperture_diameter(&self) -> S {
        self.focal_length / self.f_number
    }

    /// The image distance i = f·o/(o − f) of an object at distance `object_distance` = o,
    /// computed as f·(o/(o − f)) (see the [module docs](self)): positive (real image) for
    /// o > f, negative (virtual image) for o < f, f for o = +∞. Relative error ≈ ε for every
    /// o (hard-cases F32-1: ≤ 3e-7 in f32, 5e-16 in f64).
    ///
    /// # Errors
    /// - [`Error::InvalidParameter`] for o ≤ 0 or NaN.
    /// - [`Error::AtInfinity`] for o = f (the image is at infinity).
    /// - [`Error::NotFinite`] if the image distance overflows.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// let lens = ThinLens::try_new(0.05_f64, 2.0).unwrap();
    /// // Object at 2f: image at 2f (unit magnification).
    /// assert!((lens.image_distance(0.1).unwrap() - 0.1).abs() < 1e-16);
    /// // hard-cases F32-1: f32, object 5 ulp beyond f.
    /// let f = 0.035_f32;
    /// let o = f32::from_bits(f.to_bits() + 5);
    /// let i = ThinLens::try_new(f, 2.0).unwrap().image_distance(o).unwrap();
    /// assert!((f64::from(i) - 65766.72228000015).abs() <= 3e-7 * 65766.73);
    /// ```
    pub fn image_distance(&self, object_distance: S) -> Result<S> {
        conjugate_distance(self.focal_length, object_distance)
    }

    /// The object distance o = f·i/(i − f) imaged at `image_distance` = i (the same relation
    /// solved the other way: 1/f = 1/o + 1/i is symmetric), with the same accuracy.
    ///
    /// # Errors
    /// As [`image_distance`](Self::image_distance): [`Error::InvalidParameter`] for i ≤ 0,
    /// [`Error::AtInfinity`] for i = f (focused at infinity), [`Error::NotFinite`] on
    /// overflow.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// let lens = ThinLens::try_new(0.05_f64, 2.0).unwrap();
    /// let o = lens.object_distance(lens.image_distance(3.0).unwrap()).unwrap();
    /// assert!((o - 3.0).abs() < 1e-14);
    /// ```
    pub fn object_distance(&self, image_distance: S) -> Result<S> {
        conjugate_distance(self.focal_length, image_distance)
    }

    /// The lateral magnification m = −i/o = f/(f − o) for an object at distance o (negative:
    /// a real image is inverted; 0 for o = +∞). f − o is exact near o ≈ f (Sterbenz).
    ///
    /// # Errors
    /// As [`image_distance`](Self::image_distance).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// let lens = ThinLens::try_new(0.05_f64, 2.0).unwrap();
    /// assert_eq!(lens.magnification(0.1).unwrap(), -1.0);
    /// // A 50 mm lens at 5.05 m: 1:100.
    /// assert!((lens.magnification(5.05).unwrap() + 0.01).abs() < 1e-15);
    /// ```
    pub fn magnification(&self, object_distance: S) -> Result<S> {
        let (f, o) = (self.focal_length, object_distance);
        if !(o > S::ZERO) {
            return Err(Error::InvalidParameter);
        }
        if o == S::INFINITY {
            return Ok(S::ZERO);
        }
        let d = f - o;
        if d == S::ZERO {
            return Err(Error::AtInfinity);
        }
        finite(f / d)
    }

    /// The diameter of the circle of confusion of a point at depth `depth` = Z when the lens
    /// is focused at `focus_distance` = o (same unit as f):
    /// c = A·(|Z − o|/Z)·(f/(o − f)), ≥ 0, exactly 0 at Z = o, with the limit A·f/(o − f) for
    /// Z = +∞. Valid for Z > 0 and o > f (see the [module docs](self)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for Z ≤ 0 or NaN, or a focus distance that is not finite
    /// and greater than f; [`Error::NotFinite`] if the diameter overflows (Z → 0).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// let lens = ThinLens::try_new(0.05_f64, 2.0).unwrap();
    /// assert_eq!(lens.circle_of_confusion(2.0, 2.0).unwrap(), 0.0);
    /// // Focused at 2 m, a point at 4 m: A·(1/2)·(0.05/1.95).
    /// let c = lens.circle_of_confusion(4.0, 2.0).unwrap();
    /// assert!((c - 0.025 * 0.5 * 0.05 / 1.95).abs() < 1e-18);
    /// ```
    pub fn circle_of_confusion(&self, depth: S, focus_distance: S) -> Result<S> {
        let (f, o, z) = (self.focal_length, focus_distance, depth);
        if !(z > S::ZERO) || !o.is_finite() || !(o > f) {
            return Err(Error::InvalidParameter);
        }
        let defocus = if z == S::INFINITY {
            S::ONE
        } else {
            (z - o).abs() / z
        };
        finite(self.aperture_diameter() * defocus * (f / (o - f)))
    }

    /// The blur *radius* in pixels, c/(2·p), of a point at depth `depth` when focused at
    /// `focus_distance`, for a sensor with pixel pitch `pixel_pitch` = p (same unit as f).
    /// This is the defocus radius a renderer spreads each point over.
    ///
    /// # Errors
    /// As [`circle_of_confusion`](Self::circle_of_confusion), and
    /// [`Error::InvalidParameter`] for a pitch that is not positive and finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// // 8 mm f/1.4 lens, 3 µm pixels, focused at 0.5 m; a point at 0.25 m (lengths in m).
    /// let lens = ThinLens::try_new(0.008_f64, 1.4).unwrap();
    /// let r = lens.blur_radius_px(0.25, 0.5, 3.0e-6).unwrap();
    /// let c = (0.008 / 1.4) * (0.25 / 0.25) * (0.008 / 0.492);
    /// assert!((r - c / 6.0e-6).abs() < 1e-9);
    /// ```
    pub fn blur_radius_px(&self, depth: S, focus_distance: S, pixel_pitch: S) -> Result<S> {
        if !is_positive_finite(pixel_pitch) {
            return Err(Error::InvalidParameter);
        }
        let c = self.circle_of_confusion(depth, focus_distance)?;
        finite(c * S::HALF / pixel_pitch)
    }

    /// The hyperfocal distance H = f²/(N·c) + f for the acceptable circle of confusion
    /// `coc` = c: focused at H, everything from H/2 to infinity is acceptably sharp.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a `coc` that is not positive and finite;
    /// [`Error::NotFinite`] on overflow.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::ThinLens;
    /// // 50 mm f/8, c = 0.03 mm (lengths in mm): H = 2500/0.24 + 50.
    /// let lens = ThinLens::try_new(50.0_f64, 8.0).unwrap();
    /// let h = lens.hyperfocal_distance(0.03).unwrap();
    /// assert!((h - (2500.0 / 0.24 + 50.0)).abs() < 1e-9);
    /// ```
    pub fn hyperfocal_distance(&self, coc: S) -> Result<S> {
        let h0 = self.hyperfocal_excess(coc)?;
        finite(h0 + self.focal_length)
    }

    /// The near and far limits of acceptable sharpness (circle of confusion ≤ `coc`) when
    /// focused at `focus_distance` = o (see the [module docs](self) for the formulas):
    /// near ≤ o ≤ far, and the far limit is [`FarLimit::Infinite`] when o ≥ the
    /// [`hyperfocal_distance`](Self::hyperfocal_distance) (as computed by that function, so
    /// focusing at the returned H always gives an infinite far limit), and also for an o
    /// within rounding below H where the denominator (H − f) − (o − f) rounds to ≤ 0 (the
    /// exact far limit there exceeds o·(H − f)/ulp(H), beyond any scene).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a `coc` that is not positive and finite or a focus
    /// distance that is not finite and greater than f; [`Error::NotFinite`] if a finite far
    /// limit overflows.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::camera::thin_lens::{FarLimit, ThinLens};
    /// let lens = ThinLens::try_new(50.0_f64, 8.0).unwrap();
    /// let dof = lens.depth_of_field(3000.0, 0.03).unwrap();
    /// assert!(dof.near < 3000.0 && dof.far.finite().unwrap() > 3000.0);
    /// let h = lens.hyperfocal_distance(0.03).unwrap();
    /// let at_h = lens.depth_of_field(h, 0.03).unwrap();
    /// assert_eq!(at_h.far, FarLimit::Infinite);
    /// assert!((at_h.near - h / 2.0).abs() < 1e-9 * h);
    /// ```
    pub fn depth_of_field(&self, focus_distance: S, coc: S) -> Result<DepthOfField<S>> {
        let (f, o) = (self.focal_length, focus_distance);
        if !o.is_finite() || !(o > f) {
            return Err(Error::InvalidParameter);
        }
        let h0 = self.hyperfocal_excess(coc)?; // H − f
        let hyperfocal = finite(h0 + f)?;
        let beyond_focus = o - f;
        let near = o * (h0 / (h0 + beyond_focus));
        let far = if o >= hyperfocal {
            FarLimit::Infinite
        } else {
            let d = h0 - beyond_focus;
            if d > S::ZERO {
                FarLimit::Finite(finite(o * (h0 / d))?)
            } else {
                // o < H but o − f rounds to ≥ H − f: focused within rounding of H.
                FarLimit::Infinite
            }
        };
        Ok(DepthOfField { near, far })
    }

    /// H − f = f·(A/c) = f²/(N·c).
    fn hyperfocal_excess(&self, coc: S) -> Result<S> {
        if !is_positive_finite(coc) {
            return Err(Error::InvalidParameter);
        }
        finite(self.focal_length * (self.aperture_diameter() / coc))
    }
}

/// The conjugate distance f·(d/(d − f)) of `d` (object ↔ image).
fn conjugate_distance<S: Real>(f: S, d: S) -> Result<S> {
    if !(d > S::ZERO) {
        return Err(Error::InvalidParameter);
    }
    if d == S::INFINITY {
        return Ok(f);
    }
    let gap = d - f;
    if gap == S::ZERO {
        return Err(Error::AtInfinity);
    }
    finite(f * (d / gap))
}

/// `Ok(x)` if finite, else [`Error::NotFinite`].
#[inline]
fn finite<S: Real>(x: S) -> Result<S> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::NotFinite)
    }
}
