//! [`Conditioned`]: a join or meet together with how well its inputs determine it.

use crate::math::Real;

/// The result of a join or meet with the generalised sine between its homogeneous inputs.
///
/// For two inputs u, v (points for a join, lines for a meet) the sine is
///
/// ```text
/// sine = ‖u ∧ v‖ / (‖u‖ ‖v‖) ∈ [0, 1]        (‖u ∧ v‖ = ‖u × v‖ for 3-vectors)
/// ```
///
/// and for three points p, q, r spanning a plane it is ‖p ∧ q ∧ r‖ / (‖p‖ ‖q‖ ‖r‖). It is scale
/// invariant. A relative perturbation δ of the inputs (rounding them, say) moves the result by
/// up to ≈ δ / sine in relative terms: the reciprocal of the sine is the condition number.
/// Near 1 for well separated inputs, near ε when they coincide to working precision (the
/// operations then return [`Error::Degenerate`](crate::Error::Degenerate), decided
/// componentwise, see the [module docs](crate::homog)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioned<T, S> {
    /// The join or meet.
    pub value: T,
    /// The generalised sine between the inputs (see the type docs).
    pub sine: S,
}

impl<T, S: Real> Conditioned<T, S> {
    /// The sine below which [`is_ill_conditioned`](Self::is_ill_conditioned) reports a problem:
    /// √ε (1.5e-8 for f64, 3.5e-4 for f32). Below it, perturbing the inputs by their rounding
    /// error (ε) can change the result by more than √ε, i.e. at least half of the significant
    /// digits of the result are not determined by the inputs. For f64 it flags every pair with
    /// ‖p × q‖ < 1e-8 ‖p‖ ‖q‖ (hard-cases HOMO-3).
    #[inline]
    #[must_use]
    pub fn ill_conditioned_below() -> S {
        S::EPSILON.sqrt()
    }

    /// `true` when the sine is below [`ill_conditioned_below`](Self::ill_conditioned_below)
    /// (or NaN): the inputs are nearly coincident and the result is sensitive to them.
    ///
    /// ```
    /// use obscura_core::Homog2;
    /// let p = Homog2::new(1.0_f64, 2.0, 1.0);
    /// let q = Homog2::new(1.0 + 1e-12, 2.0, 1.0);
    /// let line = p.join_conditioned(&q).unwrap();
    /// assert!(line.is_ill_conditioned());
    /// let far = Homog2::new(5.0_f64, -3.0, 1.0);
    /// assert!(!p.join_conditioned(&far).unwrap().is_ill_conditioned());
    /// ```
    #[inline]
    #[must_use]
    pub fn is_ill_conditioned(&self) -> bool {
        !(self.sine >= Self::ill_conditioned_below())
    }
}
