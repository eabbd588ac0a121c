//! Homogeneous primitives: 2D points and lines, 3D points, planes and lines.
//!
//! Points at infinity, the line at infinity and the plane at infinity are ordinary values of
//! these types; only the conversion to inhomogeneous coordinates can fail.
//!
//! | type                | coordinates      | meaning                                   |
//! |---------------------|------------------|-------------------------------------------|
//! | [`Homog2`]          | (x̃, ỹ, w̃)        | point (x̃/w̃, ỹ/w̃); w̃ = 0 a direction        |
//! | [`Line2`]           | (a, b, c)        | ax + by + c = 0; (0, 0, c) at infinity    |
//! | [`Homog3`]          | (x̃, ỹ, z̃, w̃)     | point; w̃ = 0 a direction                  |
//! | [`Plane3`]          | (a, b, c, d)     | ax + by + cz + d = 0; (0, 0, 0, d) at ∞   |
//! | [`Line3`]           | Plücker (d, m)   | direction d, moment m = p × d, d·m = 0    |
//! | [`ParametricLine3`] | p, q             | r(t) = (1 − t)p + tq                      |
//!
//! ## Numerics
//!
//! Joins and meets are wedge products: 2×2 minors (cross products, Plücker coordinates) and
//! 3×3 minors (plane through three points, point of three planes).
//!
//! - **Accurate by default.** Every minor is computed with Kahan's compensated 2×2 determinant
//!   ([`crate::math::compensated::diff_of_products`]) and every 3-term sum with a compensated
//!   dot product, so a minor is within ≈ 1.5 ulp of its exact value however much it cancels:
//!   nearly parallel lines still meet at the right far point (hard-cases HOMO-1, -2).
//!   [`Line2::meet_plain`] is the uncompensated alternative, for comparison.
//! - **Scale.** Homogeneous vectors are defined up to scale, so inputs whose largest entry is
//!   outside [2^−E, 2^(E+1)) (E = 31 for f32, 255 for f64) are first multiplied by a power of two,
//!   exactly. Products then neither overflow nor underflow; results are the textbook formula up
//!   to a positive power-of-two factor (exactly the formula for inputs in that range). Entries
//!   far below the largest one of their vector can still give products below the normal
//!   range; when a product of the smallest non-zero entries could fall below `MIN_POSITIVE/ε`
//!   (where subnormal rounding is absolute, not relative), the inputs are lifted by a further
//!   power of two towards the top of the safe range first, so that the result keeps its
//!   relative accuracy and the degeneracy test below stays meaningful.
//!   Normalisations scale by the power of two of the largest entry before squaring
//!   (hard-cases HOMO-4).
//! - **Degeneracy is decided relative to the inputs.** A join or meet returns
//!   [`Error::Degenerate`](crate::Error::Degenerate) when every component of the result is
//!   zero to working precision: at most 4ε times the sum of the magnitudes of the products it
//!   is made of. The test is componentwise, so it is invariant under scaling each input (and
//!   each coordinate) and never forms 0/0; exactly coincident or collinear inputs always fail
//!   it. The `*_conditioned` variants return the generalised sine between the inputs as well
//!   ([`Conditioned`]), the reciprocal of the condition number, with a √ε flag for nearly
//!   coincident inputs (hard-cases HOMO-3).
//! - **Results stay homogeneous.** Meets return homogeneous points; parallel lines and planes
//!   give points and lines at infinity rather than errors. Only `try_to_point` and the metric
//!   operations (distances, normal forms) can fail at infinity, with
//!   [`Error::AtInfinity`](crate::Error::AtInfinity), and they never return a non-finite value.
//! - **Non-finite input** (NaN, ±∞) gives [`Error::NotFinite`](crate::Error::NotFinite) from
//!   every fallible operation and `false` from the predicates.

mod conditioning;
#[cfg(feature = "defmt")]
mod defmt_impls;
mod homog2;
mod homog3;
pub(crate) mod kernels;
mod line2;
mod line3;
mod parametric3;
mod plane3;

pub use conditioning::Conditioned;
pub use homog2::Homog2;
pub use homog3::Homog3;
pub use line2::Line2;
pub use line3::Line3;
pub use parametric3::ParametricLine3;
pub use plane3::Plane3;
