//! Fixed-size real polynomials and the isolation of their real roots on an interval, used once
//! per model at construction to find where a distortion model stops being valid.
//!
//! Root isolation is exact in exact arithmetic and needs no scan: the real roots of p′ split
//! [lo, hi] into intervals on which p is monotonic, so each interval holds at most one root of
//! p, found by a sign test and a bracketed Newton–bisection solve. The roots of p′ come from
//! the same procedure one degree lower, down to a linear polynomial (Collins–Loos style
//! isolation by derivative sequence). For the degrees used here (≤ 6) the whole chain costs a
//! few thousand flops.

use crate::math::Real;

/// Upper bound on bracketed-solve iterations for one root. Bisection alone halves the bracket
/// each step, so 2·53 + 32 steps reach adjacent floats from any bracket inside [0, 10⁴] even in
/// f64 for roots as small as 10⁻¹⁰; the Newton steps make the usual count ≈ 6–10.
const MAX_ROOT_ITERATIONS: u32 = 160;

/// A polynomial c₀ + c₁x + … + c_{M−1}x^{M−1} with real coefficients, lowest degree first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Poly<S, const M: usize> {
    /// Coefficients, `c[i]` multiplies xⁱ.
    pub(crate) c: [S; M],
}

impl<S: Real, const M: usize> Poly<S, M> {
    /// The polynomial with the given coefficients (lowest degree first).
    #[inline]
    pub(crate) const fn new(c: [S; M]) -> Self {
        Self { c }
    }

    /// p(x) by Horner's rule.
    #[inline]
    pub(crate) fn eval(&self, x: S) -> S {
        self.c.iter().rev().fold(S::ZERO, |acc, &ci| acc * x + ci)
    }

    /// (p(x), p′(x)) by Horner's rule carried for the derivative.
    #[inline]
    pub(crate) fn eval_with_derivative(&self, x: S) -> (S, S) {
        let mut p = S::ZERO;
        let mut dp = S::ZERO;
        for &ci in self.c.iter().rev() {
            dp = dp * x + p;
            p = p * x + ci;
        }
        (p, dp)
    }

    /// Σ|cᵢ|·xⁱ for x ≥ 0: the magnitude that bounds the rounding error of [`Poly::eval`]
    /// (Higham, Accuracy and Stability, §5.1: |p̂(x) − p(x)| ≤ γ₂ₙ·Σ|cᵢ||x|ⁱ).
    #[inline]
    pub(crate) fn eval_abs(&self, x: S) -> S {
        let ax = x.abs();
        self.c
            .iter()
            .rev()
            .fold(S::ZERO, |acc, &ci| acc * ax + ci.abs())
    }

    /// p′, with the same storage size (the top coefficient becomes 0).
    #[must_use]
    pub(crate) fn derivative(&self) -> Self {
        let mut d = [S::ZERO; M];
        let mut power = S::ZERO;
        for (di, &ci) in d.iter_mut().zip(self.c.iter().skip(1)) {
            power += S::ONE;
            *di = power * ci;
        }
        Self { c: d }
    }

    /// Degree of the polynomial (index of the highest non-zero coefficient); `None` for the
    /// zero polynomial.
    #[must_use]
    pub(crate) fn degree(&self) -> Option<usize> {
        self.c.iter().rposition(|&ci| ci != S::ZERO)
    }
}

/// Up to `M` sorted real numbers in a fixed array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RootSet<S, const M: usize> {
    values: [S; M],
    len: usize,
}

impl<S: Real, const M: usize> RootSet<S, M> {
    fn new() -> Self {
        Self {
            values: [S::ZERO; M],
            len: 0,
        }
    }

    fn push(&mut self, x: S) {
        if let Some(slot) = self.values.get_mut(self.len) {
            *slot = x;
            self.len += 1;
        }
    }

    /// The roots, in increasing order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = S> + '_ {
        self.values.iter().take(self.len).copied()
    }

    /// The smallest root, if any.
    pub(crate) fn first(&self) -> Option<S> {
        self.iter().next()
    }
}

/// The real roots of `p` in the half-open interval (lo, hi], in increasing order, by derivative
/// isolation (module docs). Requires lo < hi, both finite, and `p` finite on [lo, hi] (the
/// caller bounds `hi` so that Σ|cᵢ|hiⁱ does not overflow).
///
/// Roots are found to within a few ulp of the root of the *computed* polynomial. A root where
/// p touches zero without changing sign is reported only if p evaluates to exactly zero at the
/// critical point; a numerically positive touch is treated as no root (the callers only need
/// sign changes: a touch leaves the distortion map monotonic).
pub(crate) fn real_roots<S: Real, const M: usize>(p: &Poly<S, M>, lo: S, hi: S) -> RootSet<S, M> {
    real_roots_at_depth(p, lo, hi, M)
}

fn real_roots_at_depth<S: Real, const M: usize>(
    p: &Poly<S, M>,
    lo: S,
    hi: S,
    depth: usize,
) -> RootSet<S, M> {
    let mut roots = RootSet::new();
    if !(lo < hi) || depth == 0 {
        return roots;
    }
    match p.degree() {
        None | Some(0) => roots,
        Some(1) => {
            let (c0, c1) = (p.c.first().copied(), p.c.get(1).copied());
            if let (Some(c0), Some(c1)) = (c0, c1) {
                let x = -c0 / c1;
                if x > lo && x <= hi {
                    roots.push(x);
                }
            }
            roots
        }
        Some(_) => {
            let critical = real_roots_at_depth(&p.derivative(), lo, hi, depth - 1);
            let mut a = lo;
            let mut fa = p.eval(lo);
            for b in critical.iter().chain(core::iter::once(hi)) {
                if !(b > a) {
                    continue;
                }
                let fb = p.eval(b);
                if (fa < S::ZERO && fb > S::ZERO) || (fa > S::ZERO && fb < S::ZERO) {
                    roots.push(bracketed_root(p, a, fa, b, fb));
                } else if fb == S::ZERO {
                    roots.push(b);
                }
                a = b;
                fa = fb;
            }
            roots
        }
    }
}

/// The root of `p` in (a, b) where p(a) = fa and p(b) = fb have opposite signs and p is
/// monotonic: Newton steps from the midpoint, replaced by bisection whenever a step would leave
/// the bracket, stopping when the bracket can shrink no further or p vanishes.
fn bracketed_root<S: Real, const M: usize>(p: &Poly<S, M>, a: S, fa: S, b: S, fb: S) -> S {
    let (mut lo, mut hi) = (a, b);
    // Orient so that p(lo) < 0 < p(hi).
    let increasing = fa < S::ZERO && fb > S::ZERO;
    let mut x = S::HALF * (lo + hi);
    for _ in 0..MAX_ROOT_ITERATIONS {
        let (fx, dfx) = p.eval_with_derivative(x);
        if fx == S::ZERO {
            return x;
        }
        let below = if increasing {
            fx < S::ZERO
        } else {
            fx > S::ZERO
        };
        if below {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / dfx;
        let next = if newton > lo.min(hi) && newton < lo.max(hi) {
            newton
        } else {
            S::HALF * (lo + hi)
        };
        if next == x || !(next > lo.min(hi) && next < lo.max(hi)) {
            return x;
        }
        x = next;
    }
    x
}

/// The largest `t ≤ hi` (by repeated division of `hi` by 4, at most 64 times) at which every
/// one of `polys` has Σ|cᵢ|tⁱ ≤ MAX/64, so that evaluating them on [0, t] cannot overflow;
/// `None` if none is found.
pub(crate) fn overflow_safe_upper<S: Real, const M: usize>(
    polys: &[&Poly<S, M>],
    hi: S,
) -> Option<S> {
    let limit = S::MAX * S::from_f64(1.0 / 64.0);
    let quarter = S::from_f64(0.25);
    let mut t = hi;
    for _ in 0..64 {
        let ok = polys.iter().all(|p| {
            let m = p.eval_abs(t);
            m.is_finite() && m <= limit
        });
        if ok {
            return Some(t);
        }
        t *= quarter;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_a_product_of_linear_factors() {
        // (x − 0.5)(x − 2)(x − 3)(x + 1) = x⁴ − 4.5x³ + 3x² + 5.5x − 3
        let p = Poly::new([-3.0_f64, 5.5, 3.0, -4.5, 1.0]);
        let r = real_roots(&p, 0.0, 10.0);
        let v: [f64; 3] = [0.5, 2.0, 3.0];
        assert_eq!(r.iter().count(), 3);
        for (got, want) in r.iter().zip(v) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
    }

    #[test]
    fn no_roots_and_constants() {
        let p = Poly::new([1.0_f64, 0.0, 1.0]);
        assert_eq!(real_roots(&p, 0.0, 100.0).first(), None);
        let c = Poly::new([1.0_f64, 0.0, 0.0]);
        assert_eq!(real_roots(&c, 0.0, 100.0).first(), None);
    }
}
