//! Shared checks: group `homo`, the homogeneous-geometry hard cases HOMO-1 … HOMO-4 of
//! docs/hard-cases.md (section 2), for the primitives of [`obscura_core::homog`].
//!
//! References are independent of the code under test: exact rational arithmetic and 60-digit
//! mpmath in `calib-data/references/homo/homo_refs.py` (the tables in [`data`]), or closed forms
//! stated next to each check. Every check is a handful of operations, so the group runs
//! unchanged on the Cortex-M firmware.

#[rustfmt::skip]
pub mod data;

use crate::{Checker, eps, tol};
use data::{Homo1Case, Homo2NearParallelCase, Homo4LineCase, Homo4PointCase};
use obscura_core::error::Error;
use obscura_core::homog::{Homog2, Homog3, Line2, Line3, Plane3};
use obscura_core::linalg::{Point3, Vector3, norm};
use obscura_core::math::Real;
use obscura_core::math::compensated::{dot3, two_product, two_sum};

/// HOMO-1 accurate tier: each coordinate of the meet within 2 ulp of the exact cross product.
const ACCURATE_ULPS: f64 = 2.0;
/// HOMO-1 / HOMO-2: relative error of the Euclidean intersection point.
const POINT_REL_TOL: f64 = 1.0e-6;
/// HOMO-1 stable tier: |w − w_exact| ≤ 4ε(|a₁b₂| + |b₁a₂|), expressed as a ratio ≤ 1.
const STABLE_FACTOR: f64 = 4.0;
/// HOMO-3: backward stability of a join, |l·p| ≤ 8ε‖l‖‖p‖.
const BACKWARD_FACTOR: f64 = 8.0;
/// HOMO-3: the conditioning flag must be set when ‖p × q‖ < 1e-8 ‖p‖‖q‖.
const HOMO3_FLAG_SINE: f64 = 1.0e-8;
/// HOMO-4: normalised coefficients within 2 ulp.
const NORMALIZE_ULPS: f64 = 2.0;
/// 2⁻¹⁰⁰ (exact in f32 and f64), to scale inputs far below 1.
const TWO_POW_MINUS_100: f64 = 7.888_609_052_210_118e-31;
/// Sine tolerance, in units of ε, for "the same projective element as the closed form".
const SAME_FACTOR: f64 = 8.0;

/// Runs every check of this group.
pub fn run<S: Real>(c: &mut Checker<'_>) {
    homo1::<S>(c);
    homo2::<S>(c);
    homo3::<S>(c);
    homo4::<S>(c);
}

/// `true` for the 53-bit types (selects the f64 tables).
fn wide<S: Real>() -> bool {
    S::MANTISSA_DIGITS > 24
}

fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

/// |got − (hi + lo)| in units of the ulp of the reference in `S`; exact zero references demand
/// an exact zero.
fn ulp_error<S: Real>(got: S, hi: f64, lo: f64) -> f64 {
    let g = got.to_f64();
    if hi == 0.0 {
        return if g == 0.0 { 0.0 } else { f64::INFINITY };
    }
    // g − hi is exact when they are within a factor 2 (Sterbenz), the only case that matters.
    let diff = (g - hi) - lo;
    diff.abs() / s::<S>(hi).ulp().to_f64()
}

/// max |got − expected| / |expected| over the pairs (∞ if a reference is zero and got is not).
fn rel_error(pairs: &[(f64, f64)]) -> f64 {
    pairs.iter().fold(0.0, |worst: f64, &(got, expected)| {
        let e = if expected == 0.0 {
            if got == 0.0 { 0.0 } else { f64::INFINITY }
        } else {
            ((got - expected) / expected).abs()
        };
        if e.is_nan() {
            f64::INFINITY
        } else {
            worst.max(e)
        }
    })
}

/// |l·p| / (‖l‖‖p‖) with a compensated dot product, as an f64.
fn incidence<S: Real>(l: [S; 3], p: [S; 3]) -> f64 {
    let (a, b) = (Vector3::from(l), Vector3::from(p));
    (dot3(l, p).abs() / (norm(&a) * norm(&b))).to_f64()
}

/// |π·X| / (‖π‖‖X‖) for 4-vectors: a compensated dot of the first three coordinates plus the
/// error-free product of the fourth, summed with its rounding error.
fn incidence4<S: Real>(pi: &Plane3<S>, x: &Homog3<S>) -> f64 {
    let (a, b) = (&pi.coords, &x.coords);
    let head = dot3([a.x, a.y, a.z], [b.x, b.y, b.z]);
    let (p, e) = two_product(a.w, b.w);
    let (s, f) = two_sum(head, p);
    ((s + (e + f)).abs() / (norm(a) * norm(b))).to_f64()
}

fn line2<S: Real>([a, b, c]: [f64; 3]) -> Line2<S> {
    Line2::new(s(a), s(b), s(c))
}

// ---------------------------------------------------------------------------------------------
// HOMO-1: nearly parallel lines
// ---------------------------------------------------------------------------------------------

fn homo1<S: Real>(c: &mut Checker<'_>) {
    let cases: &[Homo1Case] = if wide::<S>() {
        &data::HOMO1_F64
    } else {
        &data::HOMO1_F32
    };
    for case in cases {
        homo1_case::<S>(c, case);
    }
}

fn homo1_case<S: Real>(c: &mut Checker<'_>, case: &Homo1Case) {
    let [n_accurate, n_point, n_flag, n_plain] = case.names;
    let l1 = line2::<S>(case.l1);
    let l2 = line2::<S>(case.l2);
    match l1.meet(&l2) {
        Ok(p) => {
            let got = [p.coords.x, p.coords.y, p.coords.z];
            let worst = got
                .iter()
                .zip(case.cross_hi.iter().zip(case.cross_lo.iter()))
                .fold(0.0_f64, |w, (&g, (&hi, &lo))| w.max(ulp_error(g, hi, lo)));
            c.le(n_accurate, worst, ACCURATE_ULPS);
            if case.finite {
                let rel = match p.try_to_point() {
                    Ok(e) => {
                        let [x, y] = case.point;
                        rel_error(&[(e.x.to_f64(), x), (e.y.to_f64(), y)])
                    }
                    Err(_) => f64::INFINITY,
                };
                c.le(n_point, rel, POINT_REL_TOL);
                c.holds(n_flag, !p.is_at_infinity() && p.try_to_point().is_ok());
            } else {
                c.holds(n_point, p.coords.z == S::ZERO);
                c.holds(n_flag, p.try_to_point() == Err(Error::AtInfinity));
            }
        }
        Err(_) => {
            c.le(n_accurate, f64::INFINITY, ACCURATE_ULPS);
            c.holds(n_point, false);
            c.holds(n_flag, false);
        }
    }
    // Stable tier for the plain kernel: |w − w_exact| ≤ 4ε(|a₁b₂| + |b₁a₂|).
    let ([a1, b1, _], [a2, b2, _]) = (case.l1, case.l2);
    let scale = (a1 * b2).abs() + (b1 * a2).abs();
    let ratio = match l1.meet_plain(&l2) {
        Ok(p) => {
            let w = p.coords.z.to_f64();
            let ([_, _, w_hi], [_, _, w_lo]) = (case.cross_hi, case.cross_lo);
            (((w - w_hi) - w_lo).abs()) / (STABLE_FACTOR * eps::<S>() * scale)
        }
        Err(_) => f64::INFINITY,
    };
    c.le(n_plain, ratio, 1.0);
}

// ---------------------------------------------------------------------------------------------
// HOMO-2: parallel and coincident lines; line parallel to a plane
// ---------------------------------------------------------------------------------------------

fn homo2<S: Real>(c: &mut Checker<'_>) {
    let tight = s::<S>(SAME_FACTOR) * S::EPSILON;
    let (one, two) = (S::ONE, S::TWO);
    let i = |n: i32| S::from_i32(n);

    // 2D, parallel distinct lines with small-integer coefficients: the ideal point, w == 0.
    let l = Line2::new(one, two, i(3));
    let m = Line2::new(two, i(4), i(7));
    let p = l.meet(&m);
    c.holds(
        "HOMO-2 2D parallel (1,2,3),(2,4,7): Ok, w == 0 exactly, direction (2,-1)",
        matches!(p, Ok(p) if p.coords.z == S::ZERO
            && p.is_same_point(&Homog2::at_infinity(two, -one), tight)),
    );
    c.holds(
        "HOMO-2 2D parallel: try_to_point -> Err(AtInfinity), never inf",
        p.and_then(|p| p.try_to_point()) == Err(Error::AtInfinity),
    );
    c.holds(
        "HOMO-2 2D parallel: plain kernel also gives w == 0",
        matches!(l.meet_plain(&m), Ok(p) if p.coords.z == S::ZERO),
    );
    // Exactly parallel but not integers: 0.2 = 2·0.1 and 0.6 = 2·0.3 in binary.
    let l = line2::<S>([0.1, 0.3, 1.0]);
    let m = line2::<S>([0.2, 0.6, 5.0]);
    c.holds(
        "HOMO-2 2D parallel (0.1,0.3,1),(0.2,0.6,5): w == 0 exactly",
        matches!(l.meet(&m), Ok(p) if p.coords.z == S::ZERO),
    );
    // Coincident lines: Err(Degenerate), no 0/0.
    let l = Line2::new(one, two, i(3));
    c.holds(
        "HOMO-2 2D coincident (1,2,3),(2,4,6): Err(Degenerate)",
        l.meet(&Line2::new(two, i(4), i(6))) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-2 2D coincident (1,2,3),(-3,-6,-9): Err(Degenerate), plain too",
        l.meet(&Line2::new(i(-3), i(-6), i(-9))) == Err(Error::Degenerate)
            && l.meet_plain(&Line2::new(i(-3), i(-6), i(-9))) == Err(Error::Degenerate),
    );
    let tiny = s::<S>(TWO_POW_MINUS_100);
    c.holds(
        "HOMO-2 2D coincident scaled by 2^-100: Err(Degenerate)",
        l.meet(&Line2::new(two * tiny, i(4) * tiny, i(6) * tiny)) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-2 2D zero line: Err(ZeroVector)",
        l.meet(&Line2::new(S::ZERO, S::ZERO, S::ZERO)) == Err(Error::ZeroVector),
    );
    c.holds(
        "HOMO-2 2D NaN line: Err(NotFinite)",
        l.meet(&Line2::new(S::NAN, one, one)) == Err(Error::NotFinite),
    );

    // 3D: the line through (0,0,1) with direction (1,0,0) against z = 0 (n·d = 0).
    let z0 = Plane3::new(S::ZERO, S::ZERO, one, S::ZERO);
    let origin_up = Point3::new(S::ZERO, S::ZERO, one);
    let x_dir = Vector3::new(one, S::ZERO, S::ZERO);
    let parallel = Line3::from_point_direction(&origin_up, &x_dir).and_then(|l| l.meet_plane(&z0));
    c.holds(
        "HOMO-2 3D line || plane: Ok ideal point (w == 0) along (1,0,0)",
        matches!(parallel, Ok(x) if x.is_at_infinity()
            && x.is_same_point(&Homog3::at_infinity(&x_dir), tight)),
    );
    c.holds(
        "HOMO-2 3D line || plane: try_to_point -> Err(AtInfinity)",
        parallel.and_then(|x| x.try_to_point()) == Err(Error::AtInfinity),
    );
    let inside =
        Line3::from_point_direction(&Point3::origin(), &x_dir).and_then(|l| l.meet_plane(&z0));
    c.holds(
        "HOMO-2 3D line in plane: Err(Degenerate)",
        inside == Err(Error::Degenerate),
    );
    let cases: &[Homo2NearParallelCase] = if wide::<S>() {
        &data::HOMO2_NEAR_PARALLEL_F64
    } else {
        &data::HOMO2_NEAR_PARALLEL_F32
    };
    for case in cases {
        let dir = Vector3::new(one, S::ZERO, s(case.dz));
        let x = Line3::from_point_direction(&origin_up, &dir)
            .and_then(|l| l.meet_plane(&z0))
            .and_then(|x| x.try_to_point());
        let [n_x, n_yz] = case.names;
        match x {
            Ok(x) => {
                c.le(n_x, rel_error(&[(x.x.to_f64(), case.x)]), POINT_REL_TOL);
                c.holds(n_yz, x.y == S::ZERO && x.z == S::ZERO);
            }
            Err(_) => {
                c.le(n_x, f64::INFINITY, POINT_REL_TOL);
                c.holds(n_yz, false);
            }
        }
    }
    // Planes: parallel distinct → a line at infinity; coincident → Err(Degenerate).
    let z1 = Plane3::new(S::ZERO, S::ZERO, two, -two);
    c.holds(
        "HOMO-2 3D parallel planes z=0, z=1: Ok line at infinity",
        matches!(z0.meet(&z1), Ok(l) if l.is_at_infinity()),
    );
    c.holds(
        "HOMO-2 3D coincident planes: Err(Degenerate)",
        z1.meet(&Plane3::new(S::ZERO, S::ZERO, -one, one)) == Err(Error::Degenerate),
    );
    let y0 = Plane3::new(S::ZERO, one, S::ZERO, S::ZERO);
    c.holds(
        "HOMO-2 3D meet3 with two parallel planes: ideal point along (1,0,0)",
        matches!(Plane3::meet3(&z0, &y0, &z1), Ok(x) if x.is_at_infinity()
            && x.is_same_point(&Homog3::at_infinity(&x_dir), tight)),
    );
}

// ---------------------------------------------------------------------------------------------
// HOMO-3: joins of (nearly) coincident points, planes through (nearly) collinear points
// ---------------------------------------------------------------------------------------------

fn homo3<S: Real>(c: &mut Checker<'_>) {
    let tight = s::<S>(SAME_FACTOR) * S::EPSILON;
    let (one, two) = (S::ONE, S::TWO);
    let p = Homog2::new(one, two, one);
    c.holds(
        "HOMO-3 join(p, p), p = (1,2,1): Err(Degenerate)",
        p.join(&p) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-3 join(p, 3p): Err(Degenerate)",
        p.join(&Homog2::new(S::from_i32(3), S::from_i32(6), S::from_i32(3)))
            == Err(Error::Degenerate),
    );
    let q = Homog2::new(s(1.0 + 1e-12), two, one);
    if q == p {
        c.holds(
            "HOMO-3 q = (1+1e-12,2,1) rounds to p in this precision: Err(Degenerate)",
            p.join(&q) == Err(Error::Degenerate),
        );
    } else {
        match p.join_conditioned(&q) {
            Ok(j) => {
                let l = [j.value.coords.x, j.value.coords.y, j.value.coords.z];
                let lp = incidence(l, [p.coords.x, p.coords.y, p.coords.z]);
                let lq = incidence(l, [q.coords.x, q.coords.y, q.coords.z]);
                c.le(
                    "HOMO-3 near-identical: |l.p| / (eps |l| |p|)",
                    lp / eps::<S>(),
                    BACKWARD_FACTOR,
                );
                c.le(
                    "HOMO-3 near-identical: |l.q| / (eps |l| |q|)",
                    lq / eps::<S>(),
                    BACKWARD_FACTOR,
                );
                c.holds(
                    "HOMO-3 near-identical: conditioning flag set (sine < 1e-8)",
                    j.is_ill_conditioned() && j.sine.to_f64() < HOMO3_FLAG_SINE,
                );
                // The exact join of the binary inputs is (0, h, -2h) ∝ (0, 1, -2): y = 2.
                c.holds(
                    "HOMO-3 near-identical: the line is y = 2 (exact join of the inputs)",
                    j.value.is_same_line(&Line2::new(S::ZERO, one, -two), tight),
                );
            }
            Err(_) => {
                c.holds("HOMO-3 near-identical: Ok line", false);
            }
        }
    }
    let far = Homog2::new(S::from_i32(5), S::from_i32(-3), one);
    c.holds(
        "HOMO-3 well separated points: no conditioning flag",
        matches!(p.join_conditioned(&far), Ok(j) if !j.is_ill_conditioned()),
    );

    // Planes through three points.
    let h3 = |x: f64, y: f64, z: f64, w: f64| Homog3::new(s::<S>(x), s(y), s(z), s(w));
    let o = h3(0.0, 0.0, 0.0, 1.0);
    let a = h3(1.0, 1.0, 1.0, 1.0);
    c.holds(
        "HOMO-3 plane through collinear (0,0,0),(1,1,1),(2,2,2): Err(Degenerate)",
        Plane3::through_points(&o, &a, &h3(2.0, 2.0, 2.0, 1.0)) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-3 plane through (0,0,0),(1,1,1) and their point at infinity: Err(Degenerate)",
        Plane3::through_points(&o, &a, &h3(1.0, 1.0, 1.0, 0.0)) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-3 plane through a repeated point: Err(Degenerate)",
        Plane3::through_points(&o, &a, &a) == Err(Error::Degenerate),
    );
    c.holds(
        "HOMO-3 3D line through identical points: Err(Degenerate)",
        Line3::through(&a, &h3(-2.0, -2.0, -2.0, -2.0)) == Err(Error::Degenerate),
    );
    let b = h3(2.0, 2.0, 2.0 + 1e-9, 1.0);
    if b.coords.z == S::TWO {
        c.holds(
            "HOMO-3 (2,2,2+1e-9) rounds to (2,2,2) in this precision: Err(Degenerate)",
            Plane3::through_points(&o, &a, &b) == Err(Error::Degenerate),
        );
    } else {
        match Plane3::through_points_conditioned(&o, &a, &b) {
            Ok(pl) => {
                let worst = [o, a, b]
                    .iter()
                    .fold(0.0_f64, |w, x| w.max(incidence4(&pl.value, x)));
                c.le(
                    "HOMO-3 near-collinear plane: max |pi.X| / (eps |pi| |X|)",
                    worst / eps::<S>(),
                    BACKWARD_FACTOR,
                );
                c.holds(
                    "HOMO-3 near-collinear plane: conditioning flag set",
                    pl.is_ill_conditioned(),
                );
                // Exact plane of the binary inputs: normal (1,1,1) × (2,2,2+h) = (h, -h, 0).
                c.holds(
                    "HOMO-3 near-collinear plane: x = y (exact plane of the inputs)",
                    pl.value
                        .is_same_plane(&Plane3::new(one, -one, S::ZERO, S::ZERO), tight),
                );
            }
            Err(_) => {
                c.holds("HOMO-3 near-collinear plane: Ok plane", false);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// HOMO-4: normalisation without overflow or underflow; points at and near infinity
// ---------------------------------------------------------------------------------------------

fn homo4<S: Real>(c: &mut Checker<'_>) {
    let lines: &[Homo4LineCase] = if wide::<S>() {
        &data::HOMO4_LINES_F64
    } else {
        &data::HOMO4_LINES_F32
    };
    for case in lines {
        let [n_line, n_plane] = case.names;
        let [a, b, cc] = case.line;
        let worst = |got: [S; 3]| {
            got.iter()
                .zip(case.normalized_hi.iter().zip(case.normalized_lo.iter()))
                .fold(0.0_f64, |w, (&g, (&hi, &lo))| w.max(ulp_error(g, hi, lo)))
        };
        let err = match line2::<S>(case.line).try_normalized() {
            Ok(l) => worst([l.coords.x, l.coords.y, l.coords.z]),
            Err(_) => f64::INFINITY,
        };
        c.le(n_line, err, NORMALIZE_ULPS);
        let err = match Plane3::new(s::<S>(a), s(b), S::ZERO, s(cc)).try_normalized() {
            Ok(p) if p.coords.z == S::ZERO => worst([p.coords.x, p.coords.y, p.coords.w]),
            _ => f64::INFINITY,
        };
        c.le(n_plane, err, NORMALIZE_ULPS);
    }
    let (zero, one) = (S::ZERO, S::ONE);
    c.holds(
        "HOMO-4 line at infinity (0,0,1): normalise -> Err(AtInfinity)",
        Line2::new(zero, zero, one).try_normalized() == Err(Error::AtInfinity),
    );
    c.holds(
        "HOMO-4 line (0,0,0): normalise -> Err(ZeroVector)",
        Line2::new(zero, zero, zero).try_normalized() == Err(Error::ZeroVector),
    );
    c.holds(
        "HOMO-4 plane at infinity (0,0,0,1): normalise -> Err(AtInfinity)",
        Plane3::new(zero, zero, zero, one).try_normalized() == Err(Error::AtInfinity),
    );
    c.holds(
        "HOMO-4 line (inf,0,1): normalise -> Err(NotFinite)",
        Line2::new(S::INFINITY, zero, one).try_normalized() == Err(Error::NotFinite),
    );
    c.holds(
        "HOMO-4 point (1,2,0): to_point -> Err(AtInfinity)",
        Homog2::new(one, S::TWO, zero).try_to_point() == Err(Error::AtInfinity),
    );
    let points: &[Homo4PointCase] = if wide::<S>() {
        &data::HOMO4_POINTS_F64
    } else {
        &data::HOMO4_POINTS_F32
    };
    for case in points {
        let [x, y, w] = case.point;
        let p2 = Homog2::new(s::<S>(x), s(y), s(w)).try_to_point();
        let p3 = Homog3::new(s::<S>(x), s(y), s::<S>(x) + s(y), s(w)).try_to_point();
        if case.finite {
            let rel2 = match p2 {
                Ok(p) => {
                    let [ex, ey] = case.euclidean;
                    rel_error(&[(p.x.to_f64(), ex), (p.y.to_f64(), ey)])
                }
                Err(_) => f64::INFINITY,
            };
            // Division is correctly rounded: ≤ half an ulp, i.e. ε/2 relative.
            c.le(case.name, rel2, tol::<S>(1.2e-16, 6.0e-8));
            c.holds(
                "HOMO-4 Homog3 with the same tiny w: Ok, finite",
                matches!(p3, Ok(p) if p.x.is_finite() && p.y.is_finite() && p.z.is_finite()),
            );
        } else {
            c.holds(case.name, p2 == Err(Error::AtInfinity));
            c.holds(
                "HOMO-4 Homog3 with the same tiny w: Err(AtInfinity)",
                p3 == Err(Error::AtInfinity),
            );
        }
    }
}
