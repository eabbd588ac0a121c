//! The arithmetic of an `f32` newtype backend: every operator is exactly `f32` arithmetic, so a
//! backend newtype differs from `f32` only in its [`Real`](super::Real) functions.

/// Implements `Display`, `From` both ways, the four arithmetic operators and their assigning
/// forms, `Neg`, and `num_traits::{Zero, One}` for a `struct $t(pub f32)`.
macro_rules! f32_newtype_arithmetic {
    ($t:ident) => {
        impl core::fmt::Display for $t {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                core::fmt::Display::fmt(&self.0, f)
            }
        }
        impl From<f32> for $t {
            #[inline]
            fn from(x: f32) -> Self {
                Self(x)
            }
        }
        impl From<$t> for f32 {
            #[inline]
            fn from(x: $t) -> Self {
                x.0
            }
        }
        $crate::math::newtype::f32_newtype_arithmetic!(@binop $t, Add, add, AddAssign, add_assign, +);
        $crate::math::newtype::f32_newtype_arithmetic!(@binop $t, Sub, sub, SubAssign, sub_assign, -);
        $crate::math::newtype::f32_newtype_arithmetic!(@binop $t, Mul, mul, MulAssign, mul_assign, *);
        $crate::math::newtype::f32_newtype_arithmetic!(@binop $t, Div, div, DivAssign, div_assign, /);
        impl core::ops::Neg for $t {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self(-self.0)
            }
        }
        impl num_traits::Zero for $t {
            #[inline]
            fn zero() -> Self {
                Self(0.0)
            }
            #[inline]
            fn is_zero(&self) -> bool {
                self.0 == 0.0
            }
        }
        impl num_traits::One for $t {
            #[inline]
            fn one() -> Self {
                Self(1.0)
            }
        }
    };
    (@binop $t:ident, $tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl core::ops::$tr for $t {
            type Output = Self;
            #[inline]
            fn $f(self, rhs: Self) -> Self {
                Self(self.0 $op rhs.0)
            }
        }
        impl core::ops::$tra for $t {
            #[inline]
            fn $fa(&mut self, rhs: Self) {
                self.0 = self.0 $op rhs.0;
            }
        }
    };
}

pub(crate) use f32_newtype_arithmetic;
