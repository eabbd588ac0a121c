//! Numeric kernels shared by the homogeneous primitives (crate-private).
//!
//! Homogeneous vectors are defined up to scale, so every operation may first multiply its inputs
//! by a power of two: that is exact (barring underflow of entries negligible next to the largest
//! one) and keeps products away from overflow and underflow. The kernels here do that scaling,
//! the error-free cross products and dot products, and the scale-invariant "is this result zero
//! to working precision" test.

use crate::error::{Error, Result};
use crate::math::Real;
use crate::math::compensated::{diff_of_products, two_product, two_sum};

/// Safety factor, in units of ε, of the degeneracy test [`negligible`]: a component of a wedge
/// product (a 2×2 or 3×3 minor of the inputs: cross product, Plücker coordinates, plane through
/// three points) is zero to working precision when its magnitude is at most
/// `DEGENERATE_FACTOR · ε · b`, where b is the sum of the magnitudes of the products it is made
/// of. The test is componentwise, hence invariant under scaling each input, and even each
/// coordinate, independently: points far from the origin that differ by more than a few ulps
/// of their own coordinates are distinct, however small that is next to their norm.
///
/// Why 4 is safe: a minor of two vectors that are roundings of proportional vectors is at most
/// ≈ 1·ε·b (each coordinate carries a relative error ≤ ε/2), and the plain kernel adds at most
/// ≈ 1·ε·b of rounding; 4 covers both with margin, while inputs that differ by more than
/// ≈ 8 ulps in some coordinate pass.
pub(crate) const DEGENERATE_FACTOR: f64 = 4.0;

/// Vectors whose largest magnitude lies in `[2^−E, 2^(E+1))` with `E = max_exponent / 4`
/// (31 for f32, 255 for f64) are used as given; others are scaled by a power of two. Products of
/// two such entries stay below `2^(2E+2)` ≪ `MAX / SPLITTER` (the limit of the error-free product)
/// and the rounding errors of products of the largest entries stay normal.
const SAFE_RANGE_DIVISOR: i32 = 4;

/// Number of partial multiplications of [`mul_pow2`]: each one scales by at most `2^(emax−1)`, so
/// four cover every exponent shift between the smallest subnormal and the largest finite value.
const POW2_STEPS: usize = 4;

/// ⌊log₂ |x|⌋ for a finite non-zero f64 (subnormals included); 0 for 0.
#[inline]
fn exponent_f64(x: f64) -> i32 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        let mantissa = bits & ((1_u64 << 52) - 1);
        if mantissa == 0 {
            return 0;
        }
        // value = mantissa · 2^−1074
        63 - mantissa.leading_zeros() as i32 - 1074
    } else {
        biased - 1023
    }
}

/// 2ᵉ as an f64 for e ∈ [−1022, 1023] (clamped to that range).
#[inline]
fn pow2_f64(e: i32) -> f64 {
    let e = e.clamp(-1022, 1023);
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// ⌊log₂ MAX⌋ of the scalar type (127 for f32, 1023 for f64).
#[inline]
fn max_exponent<S: Real>() -> i32 {
    exponent_f64(S::MAX.to_f64())
}

/// ⌊log₂ |x|⌋ for a finite non-zero `x` (0 for 0).
#[inline]
pub(crate) fn exponent<S: Real>(x: S) -> i32 {
    exponent_f64(x.to_f64())
}

/// `x · 2ᵏ`, exact unless the result overflows or underflows.
#[inline]
pub(crate) fn mul_pow2<S: Real>(x: S, k: i32) -> S {
    let step = (max_exponent::<S>() - 1).max(1);
    let mut x = x;
    let mut k = k;
    for _ in 0..POW2_STEPS {
        if k == 0 {
            break;
        }
        let s = k.clamp(-step, step);
        x *= S::from_f64(pow2_f64(s));
        k -= s;
    }
    x
}

/// Largest magnitude of the entries, after checking them.
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite entry, [`Error::ZeroVector`] if all are zero.
#[inline]
pub(crate) fn checked_max_abs<S: Real>(v: &[S]) -> Result<S> {
    let mut m = S::ZERO;
    for &x in v {
        if !x.is_finite() {
            return Err(Error::NotFinite);
        }
        m = m.max(x.abs());
    }
    if m == S::ZERO {
        return Err(Error::ZeroVector);
    }
    Ok(m)
}

/// Largest magnitude of the entries (NaN-propagating is not needed: callers pass finite data).
#[inline]
pub(crate) fn max_abs<S: Real>(v: &[S]) -> S {
    v.iter().fold(S::ZERO, |m, &x| m.max(x.abs()))
}

/// `v` scaled by a power of two into the safe range (see [`SAFE_RANGE_DIVISOR`]), or unchanged if
/// it is already there. Exact.
///
/// # Errors
/// As [`checked_max_abs`].
#[inline]
pub(crate) fn rescale<S: Real, const N: usize>(v: [S; N]) -> Result<[S; N]> {
    let m = checked_max_abs(&v)?;
    let e = exponent(m);
    let limit = max_exponent::<S>() / SAFE_RANGE_DIVISOR;
    if (-limit..=limit).contains(&e) {
        Ok(v)
    } else {
        Ok(v.map(|x| mul_pow2(x, -e)))
    }
}

/// `v · 2^−e` with `e = ⌊log₂ m⌋`, so that an entry of magnitude `m` lands in [1, 2). Exact
/// unless entries much larger than `m` overflow (the caller checks) or much smaller ones
/// underflow (harmless).
#[inline]
pub(crate) fn scale_by_exponent_of<S: Real, const N: usize>(v: [S; N], m: S) -> [S; N] {
    let e = exponent(m);
    v.map(|x| mul_pow2(x, -e))
}

/// The smallest non-zero magnitude of the entries (`MAX` if all are zero).
#[inline]
fn smallest_nonzero<S: Real>(v: &[S]) -> S {
    v.iter()
        .map(|x| x.abs())
        .filter(|&a| a > S::ZERO)
        .fold(S::MAX, |m, a| m.min(a))
}

/// `true` when, after [`rescale`], a product of one non-zero entry from each of `vectors`
/// (the inputs as given, finite and non-zero) could fall below `MIN_POSITIVE/ε`: such products
/// may underflow into the subnormal range (or to 0), where rounding is absolute rather than
/// relative, so neither the wedge components made of them nor the degeneracy test on those
/// components could be trusted. Decided from the exponents of the smallest and largest
/// non-zero entries (scale-invariant, no arithmetic that could itself underflow). It happens
/// only for vectors whose entries span more than ≈ the safe range of [`rescale`] (a point with
/// a subnormal w joined with its own point at infinity gave a line of the wrong direction;
/// nearly collinear points with entries spanning 2¹²⁹ gave a plane through only two of them);
/// the kernels then compute from [`lift`]ed inputs instead, and every other result is
/// exactly as before.
#[inline]
pub(crate) fn products_may_underflow<S: Real>(vectors: &[&[S]]) -> bool {
    let limit = max_exponent::<S>() / SAFE_RANGE_DIVISOR;
    let floor = exponent(S::MIN_POSITIVE / S::EPSILON);
    let mut total = 0i32;
    for v in vectors {
        let hi = exponent(max_abs(v));
        let lo = exponent(smallest_nonzero(v));
        // The exponent the largest entry has after `rescale`.
        let top = if (-limit..=limit).contains(&hi) {
            hi
        } else {
            0
        };
        total += lo - hi + top;
    }
    // Each exponent is a floor: the product is below 2^(total + n).
    total < floor + vectors.len() as i32
}

/// The inputs of a kernel with products of `factors` entries, checked and scaled: by
/// [`rescale`], or — when [`products_may_underflow`] — by [`lift`] from the inputs as given (so
/// that no entry is first flushed into the subnormal range by the rescaling).
///
/// # Errors
/// As [`checked_max_abs`] for either input.
#[inline]
pub(crate) fn scaled_pair<S: Real, const N: usize, const M: usize>(
    u: [S; N],
    v: [S; M],
    factors: i32,
) -> Result<([S; N], [S; M])> {
    let (su, sv) = (rescale(u)?, rescale(v)?);
    if products_may_underflow(&[&u, &v]) {
        Ok((lift(u, factors), lift(v, factors)))
    } else {
        Ok((su, sv))
    }
}

/// `v` (finite, not all zero) scaled by a power of two so that its largest entry lies in
/// [2ᵀ, 2ᵀ⁺¹) with T = ⌊(E − s − 2)/`factors`⌋ (E = ⌊log₂ MAX⌋, s the bits of
/// [`Real::SPLITTER`]): products of `factors` such entries stay below `MAX / SPLITTER`, so the
/// error-free products stay exact, while the entries far below the largest are lifted as high
/// as the range allows (496 binades in f64, 56 in f32, for products of two). Exact; used only
/// after [`products_may_underflow`].
#[inline]
pub(crate) fn lift<S: Real, const N: usize>(v: [S; N], factors: i32) -> [S; N] {
    let splitter_bits = (S::MANTISSA_DIGITS as i32 + 1) / 2 + 1;
    let target = (max_exponent::<S>() - splitter_bits - 2) / factors.max(1);
    let e = exponent(max_abs(&v));
    v.map(|x| mul_pow2(x, target - e))
}

/// Euclidean norm of a short vector, scaled by its largest entry so that squaring neither
/// overflows nor underflows. 0 for the zero vector.
#[inline]
pub(crate) fn norm<S: Real>(v: &[S]) -> S {
    let m = max_abs(v);
    if !(m > S::ZERO) || !m.is_finite() {
        return m;
    }
    let e = exponent(m);
    let mut s = S::ZERO;
    for &x in v {
        s += mul_pow2(x, -e).sq();
    }
    mul_pow2(s.sqrt(), e)
}

/// Cross product u × v with each component computed by Kahan's compensated 2×2 determinant
/// ([`diff_of_products`]): accurate to ≈ 1.5 ulp of the component however much its two products
/// cancel (for inputs in the safe range of [`rescale`]).
#[inline]
#[must_use]
pub(crate) fn cross_accurate<S: Real>(u: [S; 3], v: [S; 3]) -> [S; 3] {
    let [a, b, c] = u;
    let [d, e, f] = v;
    [
        diff_of_products(b, f, c, e),
        diff_of_products(c, d, a, f),
        diff_of_products(a, e, b, d),
    ]
}

/// Cross product u × v in plain arithmetic: each component `p − q` with two rounded products, so
/// its absolute error is up to ≈ ε(|p| + |q|), i.e. unbounded relative error when p ≈ q.
#[inline]
#[must_use]
pub(crate) fn cross_plain<S: Real>(u: [S; 3], v: [S; 3]) -> [S; 3] {
    let [a, b, c] = u;
    let [d, e, f] = v;
    [b * f - c * e, c * d - a * f, a * e - b * d]
}

/// Compensated dot product Σ aᵢbᵢ (Ogita–Rump–Oishi Dot2): as accurate as if computed in twice
/// the working precision and then rounded.
#[inline]
#[must_use]
pub(crate) fn dot2<S: Real, const N: usize>(a: [S; N], b: [S; N]) -> S {
    let mut s = S::ZERO;
    let mut c = S::ZERO;
    for (&x, &y) in a.iter().zip(b.iter()) {
        let (p, e) = two_product(x, y);
        let (t, f) = two_sum(s, p);
        s = t;
        c += e + f;
    }
    s + c
}

/// `true` when every component of a wedge product `r` is zero to working precision:
/// `|rₖ| ≤ DEGENERATE_FACTOR · ε · bₖ + MIN_POSITIVE`, where `bₖ` is the sum of the magnitudes of
/// the products that make up `rₖ` (see [`DEGENERATE_FACTOR`]). The inputs must have been scaled
/// into the safe range of [`rescale`], so the bounds neither overflow nor underflow for the
/// largest products.
///
/// The absolute term `MIN_POSITIVE` is the rounding noise of products that underflowed even
/// after [`lift`] (entries spanning more than the exponent range, e.g. a triple product of
/// three entries each 2⁻¹²⁰ below their vector's largest in f32): such a component is noise,
/// not a coordinate. Whenever no product can underflow ([`products_may_underflow`] is false)
/// every bₖ with a non-zero product is ≥ `MIN_POSITIVE/ε`, so the term raises the threshold by
/// at most a quarter, and only at the very bottom of the range.
#[inline]
pub(crate) fn negligible<S: Real>(r: &[S], bound: &[S]) -> bool {
    let k = S::from_f64(DEGENERATE_FACTOR) * S::EPSILON;
    r.iter()
        .zip(bound.iter())
        .all(|(&x, &b)| x.abs() <= k * b + S::MIN_POSITIVE)
}

/// Safety factor, in units of ε, of [`at_infinity_after_rounding`]: the last homogeneous
/// coordinate w = h·x̃ of a mapped point is zero to working precision when
/// |w| ≤ `AT_INFINITY_FACTOR`·ε·‖h‖₁‖x̃‖∞ (h the last row of the matrix).
///
/// Why 64: a matrix fitted to data is a null vector known to a few ε of its norm, not each entry
/// to ε of itself, so on the exact vanishing line w is noise of order ε‖h‖₁‖x̃‖∞. Measured on
/// 2000 random homographies with h₃₃ = 0 fitted by the DLT to 6–35 exact correspondences, 7
/// points each on the exact vanishing line (`cargo run --release -p obscura-core --example
/// at_infinity_noise`): |w|/(ε‖h₃‖₁‖x̃‖∞) has median 1.2, p99 10, max 32 in f64 and 64 in f32.
/// 64 covers the f64 maximum twice. At that level a quotient x/w has no correct digit left, so
/// the cost is nothing that carries information: a point mapped farther than ≈ 1/(64ε) times
/// the scale of its input (7e13 in f64, 1.3e5 in f32) is reported at infinity.
pub(crate) const AT_INFINITY_FACTOR: f64 = 64.0;

/// Whether the last coordinate `w` of a mapped point is rounding noise at the `scale`
/// ‖h‖₁‖x̃‖∞ of its operands (see [`AT_INFINITY_FACTOR`]): |w| ≤ 64ε·scale, or w = 0. A
/// non-finite scale (an overflowing norm) is capped at `MAX`; NaN is never at infinity here
/// (the callers check finiteness first).
#[inline]
#[must_use]
pub(crate) fn at_infinity_after_rounding<S: Real>(w: S, scale: S) -> bool {
    w == S::ZERO || w.abs() <= S::from_f64(AT_INFINITY_FACTOR) * S::EPSILON * scale.min(S::MAX)
}

/// The componentwise bounds of u × v for [`negligible`]: `bₖ = |uᵢvⱼ| + |uⱼvᵢ|`.
#[inline]
#[must_use]
pub(crate) fn cross_bound<S: Real>(u: [S; 3], v: [S; 3]) -> [S; 3] {
    let [a, b, c] = u.map(Real::abs);
    let [d, e, f] = v.map(Real::abs);
    [b * f + c * e, c * d + a * f, a * e + b * d]
}

/// ‖r‖ / (‖u‖·‖v‖) in [0, 1] (up to rounding): the generalised sine between `u` and `v` when `r`
/// is their wedge product. Inputs finite and non-zero.
#[inline]
pub(crate) fn sine<S: Real>(r: &[S], u: &[S], v: &[S]) -> S {
    // Divide in two steps so that neither the product of the norms nor the quotient underflows.
    (norm(r) / norm(u)) / norm(v)
}

/// Two vectors are equal up to a non-zero scale (of either sign): the sine of the angle between
/// them is at most `tol`. `false` for non-finite or zero vectors.
pub(crate) fn same_up_to_scale<S: Real, const N: usize>(u: [S; N], v: [S; N], tol: S) -> bool {
    let (Ok(u), Ok(v)) = (rescale(u), rescale(v)) else {
        return false;
    };
    // Scale both to a largest entry in [1, 2) so that the 2×2 minors neither overflow nor
    // underflow, then ‖u ∧ v‖² = Σ_{i<j} (uᵢvⱼ − uⱼvᵢ)².
    let u = scale_by_exponent_of(u, max_abs(&u));
    let v = scale_by_exponent_of(v, max_abs(&v));
    let mut wedge_sq = S::ZERO;
    for (i, (&ui, &vi)) in u.iter().zip(v.iter()).enumerate() {
        for (&uj, &vj) in u.iter().zip(v.iter()).skip(i + 1) {
            wedge_sq += diff_of_products(ui, vj, uj, vi).sq();
        }
    }
    let nu = norm(&u);
    let nv = norm(&v);
    wedge_sq.sqrt() <= tol * nu * nv
}

/// Which 2×2 determinant a cross product uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CrossKernel {
    /// [`cross_accurate`].
    Accurate,
    /// [`cross_plain`].
    Plain,
}

/// The wedge (cross product) of two homogeneous 3-vectors, with the checks every join and meet
/// of the plane needs. Returns `(u × v, u′, v′)` where u′, v′ are the inputs after the exact
/// power-of-two scaling of [`rescale`] (the product is u′ × v′, a positive power-of-two multiple
/// of u × v).
///
/// # Errors
/// [`Error::NotFinite`] for a non-finite entry, [`Error::ZeroVector`] if an input is all zeros,
/// [`Error::Degenerate`] if the inputs are proportional to working precision: every component
/// of the product is [`negligible`].
#[inline]
pub(crate) fn wedge3<S: Real>(
    u: [S; 3],
    v: [S; 3],
    kernel: CrossKernel,
) -> Result<([S; 3], [S; 3], [S; 3])> {
    let (u, v) = scaled_pair(u, v, 2)?;
    let r = match kernel {
        CrossKernel::Accurate => cross_accurate(u, v),
        CrossKernel::Plain => cross_plain(u, v),
    };
    if negligible(&r, &cross_bound(u, v)) {
        return Err(Error::Degenerate);
    }
    Ok((r, u, v))
}

/// `v / ‖v‖`, scaled by a power of two first (exact) so that the squares neither overflow nor
/// underflow, and divided by the [`AccurateNorm`]: ≈ 1 ulp per entry.
///
/// # Errors
/// As [`checked_max_abs`].
#[inline]
pub(crate) fn unit<S: Real, const N: usize>(v: [S; N]) -> Result<[S; N]> {
    let m = checked_max_abs(&v)?;
    let v = scale_by_exponent_of(v, m);
    let n = AccurateNorm::of(&v);
    Ok(v.map(|x| n.divide(x)))
}

/// The Euclidean norm as an unevaluated product r·(1 + t), accurate to ≈ ε² relative: the sum
/// of squares is compensated (error-free products and sums) and the square root gets one
/// Newton correction t = (s − r²)/(2s) with the residual s − r² computed exactly. Dividing by it
/// ([`divide`](Self::divide)) costs one rounding, so a normalised entry is within ≈ 1 ulp
/// instead of ≈ 2 ulp with a plain √ (which matters just below powers of two).
///
/// For entries scaled so that the largest is in [1, 2) (no overflow or underflow of squares).
#[derive(Clone, Copy, Debug)]
pub(crate) struct AccurateNorm<S> {
    r: S,
    t: S,
}

impl<S: Real> AccurateNorm<S> {
    /// The norm of `v` (largest entry in [1, 2)).
    #[inline]
    pub(crate) fn of(v: &[S]) -> Self {
        let mut s = S::ZERO;
        let mut c = S::ZERO;
        for &x in v {
            let (p, e) = two_product(x, x);
            let (t, f) = two_sum(s, p);
            s = t;
            c += e + f;
        }
        let r = s.sqrt();
        let (p, e) = two_product(r, r);
        // s − p is exact (Sterbenz: r² is within a factor 2 of s) and so is the residual up to
        // one rounding; t is the relative correction of r.
        let residual = ((s - p) - e) + c;
        Self {
            r,
            t: residual / (S::TWO * s),
        }
    }

    /// x / ‖v‖ with ≈ one rounding.
    #[inline]
    pub(crate) fn divide(&self, x: S) -> S {
        let q = x / self.r;
        q - q * self.t
    }

    /// x / (k·‖v‖) with ≈ two roundings (k ≠ 0).
    #[inline]
    pub(crate) fn divide_times(&self, x: S, k: S) -> S {
        let q = x / (k * self.r);
        q - q * self.t
    }
}

/// Incidence of a point and a line or plane (or any covector): |u·v| ≤ tol·‖u‖‖v‖, with a
/// compensated dot product on power-of-two-scaled inputs. `false` for non-finite or zero input.
#[inline]
pub(crate) fn incident<S: Real, const N: usize>(u: [S; N], v: [S; N], tol: S) -> bool {
    let (Ok(u), Ok(v)) = (rescale(u), rescale(v)) else {
        return false;
    };
    dot2(u, v).abs() <= tol * norm(&u) * norm(&v)
}

/// Plücker coordinates of the line through two homogeneous points p = (p̃, p_w), q = (q̃, q_w)
/// with their componentwise bounds: `(d, m, b_d, b_m)` with d = p_w q̃ − q_w p̃ and m = p̃ × q̃,
/// every component a compensated 2×2 minor.
#[inline]
pub(crate) fn plucker_of_points<S: Real>(p: [S; 4], q: [S; 4]) -> ([S; 3], [S; 3], [S; 3], [S; 3]) {
    let [px, py, pz, pw] = p;
    let [qx, qy, qz, qw] = q;
    let d = [
        diff_of_products(pw, qx, qw, px),
        diff_of_products(pw, qy, qw, py),
        diff_of_products(pw, qz, qw, pz),
    ];
    let (apw, aqw) = (pw.abs(), qw.abs());
    let bd = [
        apw * qx.abs() + aqw * px.abs(),
        apw * qy.abs() + aqw * py.abs(),
        apw * qz.abs() + aqw * pz.abs(),
    ];
    let m = cross_accurate([px, py, pz], [qx, qy, qz]);
    let bm = cross_bound([px, py, pz], [qx, qy, qz]);
    (d, m, bd, bm)
}

/// The 4-vector orthogonal to three homogeneous 4-vectors p, q, r (their generalised cross
/// product, the four signed 3×3 minors): the plane through three points, or dually the point of
/// three planes. Computed as the join of the line p ∧ q (compensated minors) with r (compensated
/// dot products), so each component is backward stable with a componentwise error of a few ε
/// times the sum of the magnitudes of its six triple products.
///
/// For finite points (w = 1) the result is ((q − p) × (r − p), −p·((q − p) × (r − p))) up to a
/// positive power-of-two factor. Returns the result and the scaled inputs.
///
/// # Errors
/// [`Error::NotFinite`], [`Error::ZeroVector`] for a zero input, [`Error::Degenerate`] when the
/// three are linearly dependent to working precision (every component [`negligible`] against
/// its sum of triple products).
pub(crate) fn triple_wedge<S: Real>(
    p: [S; 4],
    q: [S; 4],
    r: [S; 4],
) -> Result<([S; 4], [[S; 4]; 3])> {
    let (sp, sq, sr) = (rescale(p)?, rescale(q)?, rescale(r)?);
    let risk = products_may_underflow(&[&p, &q, &r])
        || products_may_underflow(&[&p, &q])
        || products_may_underflow(&[&p, &r])
        || products_may_underflow(&[&q, &r]);
    if !risk {
        let (wedge, bound) = triple_wedge_of(sp, sq, sr);
        if negligible(&wedge, &bound) {
            return Err(Error::Degenerate);
        }
        return Ok((wedge, [sp, sq, sr]));
    }
    let (p, q, r) = (lift(p, 3), lift(q, 3), lift(r, 3));
    let (wedge, bound) = triple_wedge_of(p, q, r);
    let noise = lift_rounding_noise_3(&p, &q, &r);
    if negligible_with_noise(&wedge, &bound, noise) {
        return Err(Error::Degenerate);
    }
    Ok((wedge, [p, q, r]))
}

/// Bound on how much the components of the triple wedge of [`lift`]ed `p`, `q`, `r` can differ
/// from those of the vectors before lifting, scaled alike: `η·(S_q S_r + S_p S_r + S_p S_q)`
/// with `S_v = Σ|vᵢ|` and η = `MIN_POSITIVE·ε` (one ulp of the subnormal range).
///
/// Lifting is exact except for entries it moves into the subnormal range (vectors whose
/// entries span more than the exponent range allows): each of those is rounded with an
/// absolute error ≤ η/2. A triple product abc then changes by at most
/// η/2·(|b||c| + |a||c| + |a||b|) to first order, and each wedge component sums six such
/// products over distinct index pairs, which the products of the ℓ₁ norms bound (with the
/// factor 2 of η covering the second-order terms). Independent rounding of the three vectors
/// can turn exactly dependent points (r = p + q) into a tiny spurious plane; components within
/// this bound are not determined by the inputs. No overflow: lifted entries are below
/// 2^(E/3), so the sums of products stay far below `MAX`.
#[inline]
fn lift_rounding_noise_3<S: Real>(p: &[S; 4], q: &[S; 4], r: &[S; 4]) -> S {
    let l1 = |v: &[S; 4]| v.iter().fold(S::ZERO, |s, &x| s + x.abs());
    let (a, b, c) = (l1(p), l1(q), l1(r));
    S::MIN_POSITIVE * S::EPSILON * (b * c + a * c + a * b)
}

/// [`negligible`] with an absolute allowance `noise` for the input rounding of [`lift`] (see
/// [`lift_rounding_noise_3`]): every component within `DEGENERATE_FACTOR·ε·bₖ + MIN_POSITIVE
/// + noise`.
#[inline]
fn negligible_with_noise<S: Real>(r: &[S], bound: &[S], noise: S) -> bool {
    let k = S::from_f64(DEGENERATE_FACTOR) * S::EPSILON;
    r.iter()
        .zip(bound.iter())
        .all(|(&x, &b)| x.abs() <= k * b + S::MIN_POSITIVE + noise)
}

/// The four triple products of [`triple_wedge`] and their componentwise bounds, for inputs
/// already scaled.
#[inline]
fn triple_wedge_of<S: Real>(p: [S; 4], q: [S; 4], r: [S; 4]) -> ([S; 4], [S; 4]) {
    let ([dx, dy, dz], [mx, my, mz], [bdx, bdy, bdz], [bmx, bmy, bmz]) = plucker_of_points(p, q);
    let [rx, ry, rz, rw] = r;
    // Plane through the line (d, m) and the point (r̃, r_w): (r_w m + d × r̃, −r̃·m).
    let wedge = [
        dot2([rw, dy, -dz], [mx, rz, ry]),
        dot2([rw, dz, -dx], [my, rx, rz]),
        dot2([rw, dx, -dy], [mz, ry, rx]),
        -dot2([rx, ry, rz], [mx, my, mz]),
    ];
    let [ax, ay, az, aw] = r.map(Real::abs);
    let bound = [
        aw * bmx + bdy * az + bdz * ay,
        aw * bmy + bdz * ax + bdx * az,
        aw * bmz + bdx * ay + bdy * ax,
        ax * bmx + ay * bmy + az * bmz,
    ];
    (wedge, bound)
}
