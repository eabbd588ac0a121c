//! [`Channels`]: a value per colour channel — a scalar for monochrome light, [`Rgb`] for
//! colour — with the few operations shading needs.

use core::ops::{Add, Mul};

use crate::math::{MaybeDefmt, Real};

/// A light intensity or a reflectance with one value per channel.
///
/// Implemented for every [`Real`] `S` itself (monochrome) and for [`Rgb<S>`]. Addition is
/// channel-wise, `Mul<S>` scales every channel, [`modulate`](Self::modulate) multiplies
/// channel by channel (reflectance × light).
pub trait Channels<S: Real>:
    Copy + PartialEq + core::fmt::Debug + MaybeDefmt + Add<Output = Self> + Mul<S, Output = Self>
{
    /// Number of channels (1 or 3).
    const COUNT: usize;

    /// Every channel `x`.
    #[must_use]
    fn splat(x: S) -> Self;

    /// Channel-wise product.
    #[must_use]
    fn modulate(self, other: Self) -> Self;

    /// The largest channel (NaN if any channel is NaN).
    #[must_use]
    fn max_channel(self) -> S;

    /// The smallest channel (NaN if any channel is NaN).
    #[must_use]
    fn min_channel(self) -> S;

    /// `true` if every channel is 0 (so a term scaled by it can be skipped). Named apart from
    /// `num_traits::Zero::is_zero`, which scalars also have.
    #[inline]
    #[must_use]
    fn is_all_zero(self) -> bool {
        self.max_channel() == S::ZERO && self.min_channel() == S::ZERO
    }

    /// `true` if every channel is finite and ≥ 0 (a valid intensity or reflectance).
    #[inline]
    #[must_use]
    fn is_non_negative_finite(self) -> bool {
        let (lo, hi) = (self.min_channel(), self.max_channel());
        lo >= S::ZERO && hi.is_finite()
    }
}

impl<S: Real> Channels<S> for S {
    const COUNT: usize = 1;

    #[inline]
    fn splat(x: S) -> Self {
        x
    }

    #[inline]
    fn modulate(self, other: Self) -> Self {
        self * other
    }

    #[inline]
    fn max_channel(self) -> S {
        self
    }

    #[inline]
    fn min_channel(self) -> S {
        self
    }
}

/// A red, green, blue triple (linear, not gamma-encoded).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Rgb<S: Real> {
    /// Red.
    pub r: S,
    /// Green.
    pub g: S,
    /// Blue.
    pub b: S,
}

impl<S: Real> Rgb<S> {
    /// The triple (r, g, b).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::shading::{Channels, Rgb};
    /// let c = Rgb::new(0.25_f32, 0.5, 1.0);
    /// assert_eq!(c.max_channel(), 1.0);
    /// assert_eq!(c.modulate(Rgb::splat(0.5)), Rgb::new(0.125, 0.25, 0.5));
    /// ```
    #[inline]
    #[must_use]
    pub const fn new(r: S, g: S, b: S) -> Self {
        Self { r, g, b }
    }

    /// The grey (x, x, x).
    #[inline]
    #[must_use]
    pub const fn gray(x: S) -> Self {
        Self { r: x, g: x, b: x }
    }
}

impl<S: Real> Add for Rgb<S> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        Self::new(self.r + rhs.r, self.g + rhs.g, self.b + rhs.b)
    }
}

impl<S: Real> Mul<S> for Rgb<S> {
    type Output = Self;
    #[inline]
    fn mul(self, k: S) -> Self {
        Self::new(self.r * k, self.g * k, self.b * k)
    }
}

impl<S: Real> Channels<S> for Rgb<S> {
    const COUNT: usize = 3;

    #[inline]
    fn splat(x: S) -> Self {
        Self::gray(x)
    }

    #[inline]
    fn modulate(self, other: Self) -> Self {
        Self::new(self.r * other.r, self.g * other.g, self.b * other.b)
    }

    #[inline]
    fn max_channel(self) -> S {
        if self.r.is_nan() || self.g.is_nan() || self.b.is_nan() {
            return S::NAN;
        }
        self.r.max(self.g).max(self.b)
    }

    #[inline]
    fn min_channel(self) -> S {
        if self.r.is_nan() || self.g.is_nan() || self.b.is_nan() {
            return S::NAN;
        }
        self.r.min(self.g).min(self.b)
    }
}
