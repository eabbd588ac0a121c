//! The operations whose cost the firmware measures, with their input sets.
//!
//! The same input sets are used on the host to compute each operation's error against the f64
//! reference, so the cost table can put the instructions and the error side by side.

use crate::cost::{Meter, report};
use core::fmt::Write;
use obscura_core::Real;
use obscura_core::linalg::{Matrix3, try_inverse};
use obscura_core::math::c;

/// Scalar inputs in [0.1, 3): arguments for the elementary functions.
pub const SCALARS: [f64; 8] = [0.1, 0.37, 0.5, 0.93, 1.2, 1.7, 2.4, 2.9];

/// Measures every operation for the scalar `S`.
pub fn measure_all<S: Real, W: Write>(out: &mut W, meter: &Meter) {
    let xs: [S; 8] = SCALARS.map(c::<S>);
    report(
        out,
        "sqrt",
        S::NAME,
        meter.instructions(&xs, |x: S| x.sqrt()),
    );
    report(
        out,
        "sin_cos",
        S::NAME,
        meter.instructions(&xs, |x: S| x.sin_cos()),
    );
    report(
        out,
        "atan2",
        S::NAME,
        meter.instructions(&xs, |x: S| x.atan2(S::ONE - x)),
    );
    report(
        out,
        "hypot",
        S::NAME,
        meter.instructions(&xs, |x: S| x.hypot(S::TWO)),
    );
    let ms: [Matrix3<S>; 2] = [
        Matrix3::new(
            c(2.0),
            c(0.5),
            c(0.1),
            c(-0.3),
            c(1.5),
            c(0.2),
            c(0.05),
            c(-0.4),
            c(1.0),
        ),
        Matrix3::new(
            c(1.0),
            c(0.2),
            c(0.0),
            c(0.1),
            c(3.0),
            c(0.7),
            c(0.0),
            c(0.3),
            c(0.5),
        ),
    ];
    report(
        out,
        "matrix3_inverse",
        S::NAME,
        meter.instructions(&ms, |m| try_inverse(&m)),
    );
}
