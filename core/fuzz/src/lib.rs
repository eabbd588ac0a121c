//! The contracts the cargo-fuzz targets of `obscura-core` assert, one module per target.
//!
//! Every target decodes its input bytes with [`Input`] into scalars that are raw bit patterns
//! (every NaN payload, subnormal, huge value and ∞ is reachable), special values, ordinary
//! values or ordinary values scaled by a power of two, and then calls the entry points and
//! asserts what their docs promise: no panic, only documented errors, finite `Ok` values, and
//! the round trips that the docs state with a tolerance. A failed assertion is a panic, which
//! libFuzzer reports as a crash with the input that caused it. Case ids such as
//! `hard-cases ROT-1` are sections of `docs/hard-cases.md` in the repository.

#![forbid(unsafe_code)]

use obscura_core::Real;

pub mod distortion;
pub mod homography;
pub mod lines;
pub mod rotation;

/// A scalar type the targets run in: `Real` plus decoding from raw bits.
pub trait FuzzReal: Real + Send + 'static {
    /// The value with the low bits of `bits` as its IEEE pattern.
    fn from_raw(bits: u64) -> Self;
}

impl FuzzReal for f32 {
    fn from_raw(bits: u64) -> Self {
        f32::from_bits(bits as u32)
    }
}

impl FuzzReal for f64 {
    fn from_raw(bits: u64) -> Self {
        f64::from_bits(bits)
    }
}

/// A reader of fuzzer bytes; reads past the end give zeros (every input decodes).
pub struct Input<'a> {
    data: &'a [u8],
}

impl<'a> Input<'a> {
    /// A reader over `data`.
    #[must_use]
    pub fn new(data: &'a [u8]) -> Self {
        Self { data }
    }

    /// The next byte (0 once exhausted).
    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    /// The next `n ≤ 8` bytes as a little-endian integer.
    pub fn bits(&mut self, n: usize) -> u64 {
        (0..n.min(8)).fold(0u64, |acc, i| acc | (u64::from(self.byte()) << (8 * i)))
    }

    /// A fraction in [0, 1] from 32 bits.
    pub fn unit(&mut self) -> f64 {
        self.bits(4) as f64 / f64::from(u32::MAX)
    }

    /// An ordinary value in [lo, hi].
    pub fn range<S: FuzzReal>(&mut self, lo: f64, hi: f64) -> S {
        S::from_f64(lo + (hi - lo) * self.unit())
    }

    /// An adversarial scalar: selected by a tag byte among raw bits, special values, ordinary
    /// values in [−10, 10] and ordinary values scaled by 2ᵏ over the whole exponent range.
    pub fn scalar<S: FuzzReal>(&mut self) -> S {
        let tag = self.byte();
        match tag % 8 {
            0 => S::from_raw(self.bits(8)),
            1 => special::<S>(self.byte()),
            2 => {
                let x: S = self.range(-10.0, 10.0);
                let k = i32::from(self.byte() as i8) * 9; // ±1143: beyond both exponent ranges
                x * S::from_f64(2f64.powi(k.clamp(-1074, 1023)))
            }
            _ => self.range(-10.0, 10.0),
        }
    }

    /// A scalar that is ordinary in [lo, hi] unless a tag byte asks for an adversarial one
    /// (one time in 16).
    pub fn mostly<S: FuzzReal>(&mut self, lo: f64, hi: f64) -> S {
        if self.byte() % 16 == 0 {
            self.scalar()
        } else {
            self.range(lo, hi)
        }
    }
}

/// One of the special values of `S` (0, −0, subnormals, `MIN_POSITIVE`, `MAX`, ±∞, NaN, 1 ± ulp,
/// ε, π, …), chosen by `i`.
pub fn special<S: FuzzReal>(i: u8) -> S {
    let tiny = S::MIN_POSITIVE * S::EPSILON; // the smallest subnormal
    let table = [
        S::ZERO,
        tiny,
        S::MIN_POSITIVE,
        S::MIN_POSITIVE - tiny,
        S::MAX,
        S::INFINITY,
        S::NAN,
        S::ONE,
        S::ONE + S::EPSILON,
        S::ONE - S::EPSILON * S::HALF,
        S::EPSILON,
        S::PI,
        S::FRAC_PI_2,
        S::TWO,
        S::HALF,
        S::MAX * S::HALF,
    ];
    let x = table[usize::from(i >> 1) % table.len()];
    if i & 1 == 1 { -x } else { x }
}

/// ‖a − b‖∞ of two slices, as f64.
#[must_use]
pub fn max_diff<S: Real>(a: &[S], b: &[S]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0, |m, (x, y)| m.max((x.to_f64() - y.to_f64()).abs()))
}

/// Panics with `what` and the error unless `r` is `Ok` or one of `allowed`.
#[track_caller]
pub fn allowed<T: core::fmt::Debug>(
    what: &str,
    r: &Result<T, obscura_core::Error>,
    allowed: &[obscura_core::Error],
) {
    if let Err(e) = r {
        assert!(
            allowed.contains(e),
            "{what}: undocumented error {e:?} (documented {allowed:?})"
        );
    }
}

/// Panics unless every value is finite.
#[track_caller]
pub fn finite<S: Real>(what: &str, v: &[S]) {
    assert!(
        v.iter().all(|x| x.is_finite()),
        "{what}: non-finite value in {v:?}"
    );
}
