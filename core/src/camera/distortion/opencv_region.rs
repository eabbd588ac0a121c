//! The valid region of the OpenCV radial-tangential models, computed once at construction.
//!
//! With u = r², N(u) = 1 + k1u + k2u² + k3u³, D(u) = 1 + k4u + k5u² + k6u³ and
//! g(r) = r·N/D (the radial map):
//!
//! 1. **Pole.** The smallest positive root u_p of D (the rational model blows up there).
//! 2. **Radial fold.** g′(r) = Q(u)/D(u)² with Q = N·D + 2u(N′D − N·D′), a polynomial of
//!    degree ≤ 6 in u. The smallest positive root u_f of Q below u_p is where the radial map
//!    stops being monotonic (hard-cases DIST-1). Both roots are isolated exactly by the
//!    derivative sequence of [`super::poly`] (no scan that could miss a close pair).
//! 3. **Jacobian fold.** With tangential or thin-prism terms, J = J_rad + E where J_rad is the
//!    symmetric Jacobian of the radial map, with eigenvalues N/D and g′ (> 0 below u_f), and E
//!    the Jacobian of the tangential and prism terms. Weyl's inequality gives
//!    σ_min(J) ≥ min(N/D, g′) − ‖E‖₂, and on the circle |x| = ρ each entry of E is a linear form
//!    a·x + b·y with |a·x + b·y| ≤ ρ·√(a² + b²), so ‖E‖₂ ≤ ‖E‖_F ≤ L(ρ) = ρ·√M(ρ²) with M the
//!    sum of the four (a² + b²). The region is cut at the first ρ where
//!    h(ρ) = min(N/D, g′) − L(ρ) reaches 0: on the open disc inside, det J > 0 everywhere (it is
//!    non-zero on a connected set and 1 at the origin), which is the 2-D fold check of DIST-5
//!    made uniform, so a per-point test is a single compare of r². The bound is conservative
//!    (for p1 = 0.3 alone it cuts at ρ = 1/(√48·p1) = 0.481 where the fold along x = 0 is at
//!    1/(6p1) = 0.556) and costs nothing for ordinary lenses, whose tangential terms move the
//!    edge by a fraction of a per cent. The first crossing is found by a geometric scan (8
//!    points per octave over 16 octaves below the radial limit), a golden-section refinement of
//!    every sampled local minimum (so a dip between two samples is not missed), and bisection.
//! 4. **Cap.** Everything is limited to r < [`MAX_RADIUS`].
//!
//! The image of the disc is bounded using |tangential + prism| ≤ τ(ρ) on the circle:
//! it lies inside |x_d| < g(ρ) + τ(ρ) and contains |x_d| < g(ρ) − τ(ρ) (the boundary curve of
//! the image of an injective map of a disc stays between the two circles).

use super::opencv::Coefficients;
use super::poly::{Poly, overflow_safe_upper, real_roots};
use super::region::{RegionLimit, ValidRegion};
use crate::error::{Error, Result};
use crate::math::{Real, c};

/// Largest valid undistorted normalised radius of the pinhole-based (OpenCV) models:
/// r = 10 is 84.3° off-axis (a 168.6° field of view). A polynomial fitted to a pinhole image
/// says nothing about directions further out (mrcal, "Uglyness at the edges"), and the cap keeps
/// every term of the region computation (u⁶ ≤ 10¹²) finite in f32.
pub const MAX_RADIUS: f64 = 10.0;

/// Geometric scan of h(ρ): points per octave (a factor 2^(1/8) ≈ 1.09 between samples).
const SCAN_PER_OCTAVE: u32 = 8;
/// Geometric scan of h(ρ): octaves below the radial limit (down to 2⁻¹⁶ of it, where
/// h ≈ 1 for any coefficient set with |p|, |s| ≲ 10³).
const SCAN_OCTAVES: u32 = 16;
/// 2^−16 = 2^(−`SCAN_OCTAVES`), the first scan point relative to the radial limit.
const SCAN_START: f64 = 1.0 / 65536.0;
/// 2^(1/8), the ratio between scan points.
const SCAN_RATIO: f64 = 1.090_507_732_665_257_7;
/// Golden-section iterations for a sampled local minimum of h: the bracket shrinks by
/// 0.618⁴⁸ ≈ 10⁻¹⁰, far finer than any feature of a degree-≤7 rational function that the
/// scan could have stepped over.
const GOLDEN_ITERATIONS: u32 = 48;
/// (√5 − 1)/2.
const INV_GOLDEN: f64 = 0.618_033_988_749_894_8;
/// Bisection cap for the crossing of h: adjacent floats are reached from a 9 % bracket in
/// ≈ 53 steps in f64; the loop also stops as soon as the midpoint equals an endpoint.
const MAX_BISECTIONS: u32 = 96;

/// The computed region and the squared radius bound used by the per-point test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OpenCvRegion<S> {
    /// Valid iff x² + y² < `u_max`.
    pub(crate) u_max: S,
    /// The public description.
    pub(crate) region: ValidRegion<S>,
}

/// N, D and Q as polynomials in u (storage for degree 6).
pub(crate) fn radial_polynomials<S: Real>(k: &Coefficients<S>) -> [Poly<S, 7>; 3] {
    let z = S::ZERO;
    let n = [S::ONE, k.k1, k.k2, k.k3];
    let d = [S::ONE, k.k4, k.k5, k.k6];
    let dn = [k.k1, c::<S>(2.0) * k.k2, c::<S>(3.0) * k.k3];
    let dd = [k.k4, c::<S>(2.0) * k.k5, c::<S>(3.0) * k.k6];
    let mut q = [z; 7];
    // N·D
    for (i, &ni) in n.iter().enumerate() {
        for (j, &dj) in d.iter().enumerate() {
            if let Some(slot) = q.get_mut(i + j) {
                *slot += ni * dj;
            }
        }
    }
    // + 2u·(N′D − N·D′)
    for (i, &dni) in dn.iter().enumerate() {
        for (j, &dj) in d.iter().enumerate() {
            if let Some(slot) = q.get_mut(i + j + 1) {
                *slot += S::TWO * dni * dj;
            }
        }
    }
    for (i, &ni) in n.iter().enumerate() {
        for (j, &ddj) in dd.iter().enumerate() {
            if let Some(slot) = q.get_mut(i + j + 1) {
                *slot -= S::TWO * ni * ddj;
            }
        }
    }
    [
        Poly::new([S::ONE, k.k1, k.k2, k.k3, z, z, z]),
        Poly::new([S::ONE, k.k4, k.k5, k.k6, z, z, z]),
        Poly::new(q),
    ]
}

/// min(N/D, g′) − L(ρ) at radius ρ (see the module docs); NaN-safe: a NaN becomes −1 so a
/// non-finite evaluation ends the region.
fn fold_margin<S: Real>(k: &Coefficients<S>, polys: &[Poly<S, 7>; 3], rho: S) -> S {
    let [n, d, q] = polys;
    let u = rho * rho;
    let nu = n.eval(u);
    let du = d.eval(u);
    let qu = q.eval(u);
    let sigma = (nu / du).min(qu / (du * du));
    let h = sigma - rho * tangential_jacobian_bound_sq(k, u).sqrt();
    if h.is_nan() { -S::ONE } else { h }
}

/// M(u): the bound ‖E‖_F² ≤ ρ²·M(u) of the tangential and thin-prism Jacobian on |x| = ρ.
fn tangential_jacobian_bound_sq<S: Real>(k: &Coefficients<S>, u: S) -> S {
    let two = S::TWO;
    let six = c::<S>(6.0);
    let four = c::<S>(4.0);
    let sx = two * k.s1 + four * k.s2 * u;
    let sy = two * k.s3 + four * k.s4 * u;
    let p1sq = (two * k.p1).sq();
    let p2sq = (two * k.p2).sq();
    (six * k.p2 + sx).sq()
        + p1sq
        + p1sq
        + (two * k.p2 + sx).sq()
        + (two * k.p1 + sy).sq()
        + p2sq
        + p2sq
        + (six * k.p1 + sy).sq()
}

/// τ(ρ) ≥ |tangential + prism terms| on the circle |x| = ρ (u = ρ²).
fn tangential_value_bound<S: Real>(k: &Coefficients<S>, u: S) -> S {
    let three = c::<S>(3.0);
    let tx = u * (k.p1.abs() + three * k.p2.abs() + k.s1.abs() + k.s2.abs() * u);
    let ty = u * (three * k.p1.abs() + k.p2.abs() + k.s3.abs() + k.s4.abs() * u);
    tx.hypot(ty)
}

/// The radius where h first reaches 0 on (0, r_hi], or `r_hi` if it does not.
fn jacobian_fold_radius<S: Real>(k: &Coefficients<S>, polys: &[Poly<S, 7>; 3], r_hi: S) -> S {
    let h = |rho: S| fold_margin(k, polys, rho);
    let ratio = c::<S>(SCAN_RATIO);
    let steps = SCAN_OCTAVES * SCAN_PER_OCTAVE;
    let mut rho = r_hi * c::<S>(SCAN_START);
    // (ρ, h) two samples back and one sample back; h(0) = 1.
    let mut back2 = (S::ZERO, S::ONE);
    let mut back1 = (S::ZERO, S::ONE);
    for i in 0..=steps {
        if i == steps {
            rho = r_hi;
        }
        let hr = h(rho);
        if !(hr > S::ZERO) {
            return bisect_crossing(&h, back1.0, rho);
        }
        if i >= 2 && back1.1 <= back2.1 && back1.1 <= hr {
            let (rho_min, h_min) = golden_minimum(&h, back2.0, rho);
            if !(h_min > S::ZERO) {
                return bisect_crossing(&h, back2.0, rho_min);
            }
        }
        back2 = back1;
        back1 = (rho, hr);
        rho *= ratio;
    }
    r_hi
}

/// The crossing of h from > 0 at `a` to ≤ 0 at `b`, to adjacent floats; returns the last
/// point where h > 0 (so the region stays on the safe side).
fn bisect_crossing<S: Real>(h: &impl Fn(S) -> S, a: S, b: S) -> S {
    let (mut lo, mut hi) = (a, b);
    for _ in 0..MAX_BISECTIONS {
        let mid = S::HALF * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        if h(mid) > S::ZERO {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Golden-section search for the minimum of h on [a, b]: (argmin, min).
fn golden_minimum<S: Real>(h: &impl Fn(S) -> S, a: S, b: S) -> (S, S) {
    let g = c::<S>(INV_GOLDEN);
    let (mut lo, mut hi) = (a, b);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let mut h1 = h(x1);
    let mut h2 = h(x2);
    for _ in 0..GOLDEN_ITERATIONS {
        if h1 <= h2 {
            hi = x2;
            x2 = x1;
            h2 = h1;
            x1 = hi - g * (hi - lo);
            h1 = h(x1);
        } else {
            lo = x1;
            x1 = x2;
            h1 = h2;
            x2 = lo + g * (hi - lo);
            h2 = h(x2);
        }
    }
    if h1 <= h2 { (x1, h1) } else { (x2, h2) }
}

/// The valid region of an OpenCV coefficient set (module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] if the polynomials cannot be evaluated without overflow on any
/// interval (coefficients beyond ≈ MAX/10¹²) or the region comes out empty.
pub(crate) fn opencv_region<S: Real>(k: &Coefficients<S>) -> Result<OpenCvRegion<S>> {
    let polys = radial_polynomials(k);
    let [n, d, q] = &polys;
    let cap = c::<S>(MAX_RADIUS * MAX_RADIUS);
    let u_hi = overflow_safe_upper(&[n, d, q], cap).ok_or(Error::InvalidParameter)?;

    let mut u_lim = u_hi;
    let mut limit = RegionLimit::Cap;
    if let Some(pole) = real_roots(d, S::ZERO, u_hi).first() {
        u_lim = pole;
        limit = RegionLimit::Pole;
    }
    if let Some(fold) = real_roots(q, S::ZERO, u_lim).first() {
        u_lim = fold;
        limit = RegionLimit::RadialFold;
    }
    if !(u_lim > S::ZERO) {
        return Err(Error::InvalidParameter);
    }
    let r_rad = u_lim.sqrt();

    let mut u_max = u_lim;
    let mut r_valid = r_rad;
    if k.has_tangential_or_prism() {
        let rho = jacobian_fold_radius(k, &polys, r_rad);
        if rho < r_rad {
            r_valid = rho;
            u_max = rho * rho;
            limit = RegionLimit::JacobianFold;
        }
    }
    if !(u_max > S::ZERO) {
        return Err(Error::InvalidParameter);
    }

    // Radius of the radial image of the boundary circle; +∞ at a pole (N > 0 there since
    // g′ > 0 below it).
    let g = if limit == RegionLimit::Pole {
        S::INFINITY
    } else {
        let g = r_valid * (n.eval(u_max) / d.eval(u_max));
        if g.is_finite() { g } else { S::INFINITY }
    };
    let tau = tangential_value_bound(k, u_max);
    let outer = g + tau;
    let inner = (g - tau).max(S::ZERO);
    Ok(OpenCvRegion {
        u_max,
        region: ValidRegion {
            max_radius: r_valid,
            max_distorted_radius: if outer.is_finite() {
                outer
            } else {
                S::INFINITY
            },
            inner_distorted_radius: if inner.is_nan() { S::ZERO } else { inner },
            max_angle: r_valid.atan(),
            limit,
        },
    })
}
