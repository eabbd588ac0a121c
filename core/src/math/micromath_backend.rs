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
    /// Exact: micromath's `floor` below 2²³ (where its conversion through i32 is exact), the
    /// input itself from there on (every such f32 is an integer; micromath's i32 conversion
    /// saturates beyond 2³¹).
    fn floor(self) -> Self {
        Self(floor_exact(self.0))
    }
    /// Exact, ties away from zero (micromath's `round` adds ½ first, which rounds
    /// 0.49999997 up to 1, and saturates beyond 2³¹).
    #[inline]
    fn round(self) -> Self {
        Self(round_exact(self.0))
    }
    // The calls below name `F32Ext` explicitly: with a plain `self.0.sqrt()` the host build
    // would resolve to std's inherent method and the target build to micromath's.
    #[inline]
    fn sqrt(self) -> Self {
        Self(F32Ext::sqrt(self.0))
    }
    #[inline]
    /// micromath's √(x² + y²), with x and y first scaled by an even power of two when the
    /// larger is beyond 2^±60 (where the squares would overflow or underflow), which leaves
    /// its approximation bit for bit unchanged; +∞ if either is infinite.
    fn hypot(self, other: Self) -> Self {
        Self(hypot_scaled(self.0, other.0))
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
    /// micromath's `atan`, ±π/2 beyond 2⁶⁰ (where micromath's x² overflows to ∞/∞ = NaN and
    /// its value has long been π/2 in f32).
    fn atan(self) -> Self {
        Self(atan_guarded(self.0))
    }
    /// micromath's `atan2` for finite, non-zero (x, y) (scaled by a power of two when extreme,
    /// which leaves its value unchanged), and the IEEE values for zeros and infinities (micromath
    /// returns NaN for atan2(0, 0) and wherever its squares overflow or underflow).
    #[inline]
    fn atan2(self, other: Self) -> Self {
        Self(atan2_guarded(self.0, other.0))
    }
    #[inline]
    /// asin x for |x| ≤ 1, NaN outside (micromath's own `asin` takes the inverse square root
    /// of 1 − x², which overflows an integer and panics in debug builds for |x| > 1.1).
    fn asin(self) -> Self {
        Self(asin_guarded(self.0))
    }
    #[inline]
    /// micromath's `acos`, π/2 for |x| < 2⁻⁶⁰ (where micromath divides by x and its arctangent
    /// of the huge quotient is NaN).
    fn acos(self) -> Self {
        Self(acos_guarded(self.0))
    }
    #[inline]
    /// eˣ, +∞ from x ≥ ln(`f32::MAX`) on (micromath's `exp` trips a debug assertion there).
    fn exp(self) -> Self {
        Self(exp_guarded(self.0))
    }
    /// ln x for x > 0 (+∞ at +∞); −∞ for ±0 and NaN for x < 0 (micromath's `ln` subtracts the
    /// bits of a negative input from a constant, an integer overflow that panics in debug
    /// builds, and returns NaN at +∞).
    #[inline]
    fn ln(self) -> Self {
        Self(ln_guarded(self.0))
    }
    /// micromath has no `ln_1p`: ln(1 + x), which loses the accuracy for tiny x that the name
    /// promises (consistent with the backend's loose bounds).
    #[inline]
    fn ln_1p(self) -> Self {
        Self(ln_guarded(1.0 + self.0))
    }
    /// micromath has no `exp_m1`: eˣ − 1 directly.
    #[inline]
    fn exp_m1(self) -> Self {
        Self(exp_guarded(self.0) - 1.0)
    }
    /// xʸ = e^(y·ln|x|) with the guarded `exp` and `ln` and the IEEE sign rules (a negative
    /// base needs an integer exponent, odd exponents keep its sign; x⁰ = 1 and 1ʸ = 1 for every
    /// x and y). micromath's own `powf` panics in debug builds wherever its `exp` or `ln` does,
    /// and takes some fractions for integers (it returned 2 for (−4)^0.5).
    #[inline]
    fn powf(self, exponent: Self) -> Self {
        Self(powf_guarded(self.0, exponent.0))
    }
    #[inline]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Self(self.0 * a.0 + b.0)
    }
}

/// ln(`f32::MAX`) rounded down to f32: from here on eˣ overflows f32, and micromath's `exp`
/// would set an exponent of 128 (a debug assertion).
const EXP_OVERFLOW: f32 = 88.722_83;

/// micromath's `exp` where it is defined, +∞ from [`EXP_OVERFLOW`] on, 0 at −∞.
#[inline]
fn exp_guarded(x: f32) -> f32 {
    if x >= EXP_OVERFLOW {
        f32::INFINITY
    } else if x == f32::NEG_INFINITY {
        0.0
    } else {
        F32Ext::exp(x)
    }
}

/// micromath's `ln` for finite x > 0 and NaN, +∞ at +∞, −∞ for ±0, NaN for x < 0.
#[inline]
fn ln_guarded(x: f32) -> f32 {
    if x == f32::INFINITY {
        // micromath divides ∞ by ∞ here (NaN).
        f32::INFINITY
    } else if x > 0.0 || x.is_nan() {
        F32Ext::ln(x)
    } else if x == 0.0 {
        f32::NEG_INFINITY
    } else {
        f32::NAN
    }
}

/// micromath's `asin` on [−1, 1], NaN elsewhere.
#[inline]
fn asin_guarded(x: f32) -> f32 {
    if f32::from_bits(x.to_bits() & 0x7fff_ffff) <= 1.0 {
        F32Ext::asin(x)
    } else {
        f32::NAN
    }
}

/// 2²⁴: every f32 of at least this magnitude is an even integer.
const ALL_EVEN: f32 = 16_777_216.0;

/// xʸ from the guarded `exp` and `ln` (see [`MicromathF32::powf`](Real::powf)).
fn powf_guarded(x: f32, y: f32) -> f32 {
    if y == 0.0 || x == 1.0 {
        return 1.0;
    }
    if x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    let ay = f32::from_bits(y.to_bits() & 0x7fff_ffff);
    // Integer and odd tests, exact: below 2²⁴ the conversion to i32 is exact for integers.
    #[allow(clippy::cast_possible_truncation)]
    let (integer, odd) = if ay >= ALL_EVEN {
        (true, false)
    } else {
        let t = y as i32;
        (t as f32 == y, t % 2 != 0)
    };
    let negative = x.is_sign_negative();
    if negative && x != 0.0 && !integer {
        return f32::NAN;
    }
    let ax = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    let magnitude = exp_guarded(y * ln_guarded(ax));
    if negative && odd {
        -magnitude
    } else {
        magnitude
    }
}

/// |x| (the sign bit cleared).
#[inline]
fn abs_f32(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0x7fff_ffff)
}

/// 2²³: every f32 of at least this magnitude is an integer.
const ALL_INTEGER: f32 = 8_388_608.0;

/// ⌊x⌋, exact for every input (see [`MicromathF32::floor`](Real::floor)).
#[inline]
fn floor_exact(x: f32) -> f32 {
    if abs_f32(x) < ALL_INTEGER {
        F32Ext::floor(x)
    } else {
        x
    }
}

/// x rounded to the nearest integer, ties away from zero, exact for every input.
#[inline]
fn round_exact(x: f32) -> f32 {
    let a = abs_f32(x);
    if !(a < ALL_INTEGER) {
        return x;
    }
    let t = floor_exact(a);
    // a − t ∈ [0, 1) is exact (both below 2²³ and within 1 of each other).
    let r = if a - t >= 0.5 { t + 1.0 } else { t };
    f32::from_bits(r.to_bits() | (x.to_bits() & 0x8000_0000))
}

/// 2⁶⁰ and 2⁻⁶⁰: inside this range of magnitudes micromath's squares neither overflow nor
/// underflow (2¹²⁰ < `f32::MAX`, 2⁻¹²⁰ > `f32::MIN_POSITIVE`), outside it the arguments are
/// rescaled.
const SQUARE_SAFE_HI: f32 = 1.152_921_5e18;
const SQUARE_SAFE_LO: f32 = 8.673_617e-19;

/// The factors 2ᵏ and 2⁻ᵏ, k even in [−126, 126], that bring `m` (finite, > 0) close to 1
/// (into [½, 4), or [2⁻²³, ½) for subnormal m): multiplying by them is exact, and an even
/// exponent commutes with micromath's √ and leaves its arctangent ratio unchanged.
#[inline]
fn even_pow2_towards_one(m: f32) -> (f32, f32) {
    // ⌊log₂ m⌋ for normal m; −127 for subnormal m (then 2¹²⁶ is the clamped factor).
    let e = ((m.to_bits() >> 23) & 0xff) as i32 - 127;
    let k = (e.rem_euclid(2) - e).clamp(-126, 126);
    let scale = f32::from_bits(((k + 127) as u32) << 23);
    let back = f32::from_bits(((127 - k) as u32) << 23);
    (scale, back)
}

/// See [`MicromathF32::hypot`](Real::hypot).
fn hypot_scaled(x: f32, y: f32) -> f32 {
    let (ax, ay) = (abs_f32(x), abs_f32(y));
    if ax == f32::INFINITY || ay == f32::INFINITY {
        return f32::INFINITY;
    }
    if x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    let m = if ax > ay { ax } else { ay };
    if m == 0.0 || (SQUARE_SAFE_LO..=SQUARE_SAFE_HI).contains(&m) {
        return F32Ext::hypot(x, y);
    }
    let (scale, back) = even_pow2_towards_one(m);
    F32Ext::hypot(x * scale, y * scale) * back
}

/// See [`MicromathF32::atan`](Real::atan).
#[inline]
fn atan_guarded(x: f32) -> f32 {
    if abs_f32(x) > SQUARE_SAFE_HI {
        f32::from_bits(core::f32::consts::FRAC_PI_2.to_bits() | (x.to_bits() & 0x8000_0000))
    } else {
        F32Ext::atan(x)
    }
}

/// `magnitude` with the sign of `sign`.
#[inline]
fn with_sign(magnitude: f32, sign: f32) -> f32 {
    f32::from_bits(abs_f32(magnitude).to_bits() | (sign.to_bits() & 0x8000_0000))
}

/// See [`MicromathF32::atan2`](Real::atan2).
fn atan2_guarded(y: f32, x: f32) -> f32 {
    use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    if x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    let (ax, ay) = (abs_f32(x), abs_f32(y));
    let x_negative = x.to_bits() & 0x8000_0000 != 0;
    if ax == f32::INFINITY || ay == f32::INFINITY {
        let angle = match (ax == f32::INFINITY, ay == f32::INFINITY) {
            (true, true) if x_negative => 3.0 * FRAC_PI_4,
            (true, true) => FRAC_PI_4,
            (false, true) => FRAC_PI_2,
            _ if x_negative => PI,
            _ => 0.0,
        };
        return with_sign(angle, y);
    }
    let m = if ax > ay { ax } else { ay };
    if m == 0.0 {
        return with_sign(if x_negative { PI } else { 0.0 }, y);
    }
    if (SQUARE_SAFE_LO..=SQUARE_SAFE_HI).contains(&m) {
        // The larger square is representable and not subnormal, so micromath's ratio is
        // well defined (a negligible smaller component only underflows its own terms).
        return F32Ext::atan2(y, x);
    }
    // Scale the larger magnitude towards 1 (exact; the ratio is unchanged).
    let (scale, _) = even_pow2_towards_one(m);
    F32Ext::atan2(y * scale, x * scale)
}

/// See [`MicromathF32::acos`](Real::acos).
#[inline]
fn acos_guarded(x: f32) -> f32 {
    if abs_f32(x) < SQUARE_SAFE_LO {
        core::f32::consts::FRAC_PI_2
    } else {
        F32Ext::acos(x)
    }
}
