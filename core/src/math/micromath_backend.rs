//! [`MicromathF32`]: an `f32` whose transcendental functions are micromath's fast
//! approximations.
//!
//! Arithmetic is exactly `f32` arithmetic; only the functions differ. micromath documents its
//! bounds loosely (`sin`, `cos`, `atan`, `atan2` up to ≈ 0.002 rad; `sqrt` ≈ 5 % average
//! deviation; `tan` much worse near its poles). In pixels that is a lot: 0.002 rad is 2 px at a
//! focal length of 1000 px. So this scalar is never used by the crate on its own: a caller
//! names it where it trades accuracy for speed and code size, and the benchmarks and the firmware
//! measure what it costs in pixels beside what it saves in time.
//!
//! Exact operations (`abs`, `copysign`, `floor`, `round`, comparisons) are exact here too.
//! `mul_add` is *not* fused (micromath computes `a·b + c` with two roundings), so compensated
//! algorithms that depend on a fused multiply-add lose their extra accuracy with this backend.

use super::Real;
use micromath::F32Ext;

/// An `f32` computed with micromath's fast approximate functions.
///
/// Arithmetic is exactly `f32` arithmetic; only the functions differ. micromath documents its
/// bounds loosely: `sin`, `cos`, `atan`, `atan2` up to ≈ 0.002 rad, `sqrt` ≈ 5 % average
/// deviation, `tan` much worse near its poles; 0.002 rad is 2 px at a focal length of 1000 px.
/// It is never used by the crate on its own: a caller names it where speed and code size matter
/// more than accuracy, and the benchmarks and the firmware report its error beside its cost.
/// `mul_add` is not fused here (two roundings).
#[derive(Clone, Copy, Default, PartialEq, PartialOrd, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[repr(transparent)]
pub struct MicromathF32(pub f32);

super::newtype::f32_newtype_arithmetic!(MicromathF32);

impl Real for MicromathF32 {
    const NAME: &'static str = "f32/micromath";
    const ZERO: Self = Self(0.0);
    const ONE: Self = Self(1.0);
    const TWO: Self = Self(2.0);
    const HALF: Self = Self(0.5);
    const EPSILON: Self = Self(f32::EPSILON);
    const MIN_POSITIVE: Self = Self(f32::MIN_POSITIVE);
    const MAX: Self = Self(f32::MAX);
    const INFINITY: Self = Self(f32::INFINITY);
    const NAN: Self = Self(f32::NAN);
    const PI: Self = Self(core::f32::consts::PI);
    const FRAC_PI_2: Self = Self(core::f32::consts::FRAC_PI_2);
    const SPLITTER: Self = Self(4097.0);
    const MANTISSA_DIGITS: u32 = f32::MANTISSA_DIGITS;

    #[inline]
    fn from_f64(x: f64) -> Self {
        Self(x as f32)
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self.0)
    }
    #[inline]
    fn to_bits_u64(self) -> u64 {
        u64::from(self.0.to_bits())
    }
    #[inline]
    fn abs(self) -> Self {
        Self(f32::from_bits(self.0.to_bits() & 0x7fff_ffff))
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        Self(f32::from_bits(
            (self.0.to_bits() & 0x7fff_ffff) | (sign.0.to_bits() & 0x8000_0000),
        ))
    }
    #[inline]
    fn floor(self) -> Self {
        Self(F32Ext::floor(self.0))
    }
    #[inline]
    fn round(self) -> Self {
        Self(F32Ext::round(self.0))
    }
    // The calls below name `F32Ext` explicitly: with a plain `self.0.sqrt()` the host build
    // would resolve to std's inherent method and the target build to micromath's.
    #[inline]
    fn sqrt(self) -> Self {
        Self(F32Ext::sqrt(self.0))
    }
    #[inline]
    fn hypot(self, other: Self) -> Self {
        Self(F32Ext::hypot(self.0, other.0))
    }
    #[inline]
    fn sin(self) -> Self {
        Self(F32Ext::sin(self.0))
    }
    #[inline]
    fn cos(self) -> Self {
        Self(F32Ext::cos(self.0))
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = F32Ext::sin_cos(self.0);
        (Self(s), Self(c))
    }
    #[inline]
    fn tan(self) -> Self {
        Self(F32Ext::tan(self.0))
    }
    #[inline]
    fn atan(self) -> Self {
        Self(F32Ext::atan(self.0))
    }
    #[inline]
    fn atan2(self, other: Self) -> Self {
        Self(F32Ext::atan2(self.0, other.0))
    }
    #[inline]
    fn asin(self) -> Self {
        Self(F32Ext::asin(self.0))
    }
    #[inline]
    fn acos(self) -> Self {
        Self(F32Ext::acos(self.0))
    }
    #[inline]
    fn exp(self) -> Self {
        Self(F32Ext::exp(self.0))
    }
    #[inline]
    fn ln(self) -> Self {
        Self(F32Ext::ln(self.0))
    }
    /// micromath has no `ln_1p`: ln(1 + x), which loses the accuracy for tiny x that the name
    /// promises (consistent with the backend's loose bounds).
    #[inline]
    fn ln_1p(self) -> Self {
        Self(F32Ext::ln(1.0 + self.0))
    }
    /// micromath has no `exp_m1`: eˣ − 1 directly.
    #[inline]
    fn exp_m1(self) -> Self {
        Self(F32Ext::exp(self.0) - 1.0)
    }
    #[inline]
    fn powf(self, exponent: Self) -> Self {
        Self(F32Ext::powf(self.0, exponent.0))
    }
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Self(self.0 * a.0 + b.0)
    }
}
