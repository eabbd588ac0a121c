//! The generic property suite of the `Transform3` contract, run for all five classes
//! (Translation3, Rigid3, Similarity3, Affine3, Projective3) × {f32, f64}:
//!
//! - group axioms: associativity, identity, inverse round trips (matrices and points);
//! - compose = the matrix product; apply_homog = the matrix; try_apply_point = the
//!   dehomogenised apply_homog; directions stay directions for the affine classes;
//! - apply_plane: the images of points on a plane lie on the mapped plane, and the mapped
//!   plane is a *positive* multiple of H⁻ᵀπ (the side of every point is kept);
//! - widening to Projective3 commutes with composition; DOF and class constants;
//! - each invariant the class claims (`PRESERVES`) holds for every instance, and each one it
//!   does not claim fails for some instance;
//! - `Mul` for all 25 ordered pairs (result class = join, = widened composition, = applying
//!   both), and `TryNarrow` for the 10 narrowing pairs.

use crate::support_rot3;

use obscura_core::homog::{Homog3, Plane3};
use obscura_core::linalg::{Matrix4, Point3, Vector3, Vector4, det4};
use obscura_core::{
    Affine3, Error, Projective3, Real, Rigid3, Rotation3, Similarity3, Transform3, TransformClass,
    Translation3, TryNarrow,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use support_rot3::*;

type Res = Result<(), TestCaseError>;

/// The tolerance of every "holds" comparison: 1e3·ε (relative to the size of the quantities).
/// The instances are well conditioned by construction (singular values in [0.5, 2],
/// projective maps with bounded condition and w' ≥ 0.35 on |p| ≤ 1), so rounding errors stay
/// far below it.
fn hold_tol<S: Real>() -> f64 {
    1e3 * eps::<S>()
}

/// A violation of a property a class does not claim must exceed this multiple of
/// [`hold_tol`] for at least one of [`SAMPLES`] random instances.
const FAIL_FACTOR: f64 = 100.0;
/// Random instances drawn to find a violation of each non-invariant.
const SAMPLES: usize = 64;

/// Random instances of a class for the suite.
trait Arb<S: Real>: Transform3<S> + PartialEq + 'static
where
    Projective3<S>: From<Self>,
{
    /// The degrees of freedom of the class in 3D.
    const EXPECTED_DOF: usize;
    /// A strategy for well-conditioned instances.
    fn arb() -> BoxedStrategy<Self>;
}

/// The linear part R₁·diag(±σ)·R₂ with σ ∈ [0.5, 2] (a reflection when `reflect`).
fn linear_part(
    r1: [f64; 3],
    r2: [f64; 3],
    sigma: [f64; 3],
    reflect: bool,
) -> obscura_core::linalg::Matrix3<f64> {
    let a = Rotation3::exp(&Vector3::from(r1));
    let b = Rotation3::exp(&Vector3::from(r2));
    let d = obscura_core::linalg::Matrix3::from_diagonal(&Vector3::new(
        sigma[0],
        sigma[1],
        if reflect { -sigma[2] } else { sigma[2] },
    ));
    a.matrix() * d * b.matrix()
}

fn sigma() -> impl Strategy<Value = [f64; 3]> {
    [
        log_uniform(-0.301, 0.301),
        log_uniform(-0.301, 0.301),
        log_uniform(-0.301, 0.301),
    ]
}

impl<S: Real> Arb<S> for Translation3<S> {
    const EXPECTED_DOF: usize = 3;
    fn arb() -> BoxedStrategy<Self> {
        point(2.0)
            .prop_map(|t| Translation3::from_vector(v3::<S>(t)))
            .boxed()
    }
}

impl<S: Real> Arb<S> for Rigid3<S> {
    const EXPECTED_DOF: usize = 6;
    fn arb() -> BoxedStrategy<Self> {
        // θ ≥ 0.01: a random rigid transform is never within a test tolerance of a translation
        // (the narrowing tests rely on it; θ = 0 is covered by the widened translations).
        (rvec_with(0.01..std::f64::consts::PI), point(2.0))
            .prop_map(|(r, t)| Rigid3::new(Rotation3::exp(&v3::<S>(r)), v3::<S>(t)))
            .boxed()
    }
}

impl<S: Real> Arb<S> for Similarity3<S> {
    const EXPECTED_DOF: usize = 7;
    fn arb() -> BoxedStrategy<Self> {
        // s ∈ [0.5, 0.955] ∪ [1.047, 2]: a random similarity is then never within any test
        // tolerance of a rigid transform (the narrowing tests rely on it; s = 1 is covered by
        // the widened rigid transforms).
        (0.02f64..0.301, any::<bool>(), any_rvec(), point(2.0))
            .prop_filter_map("valid similarity", |(e, up, r, t)| {
                let k = 10f64.powf(if up { e } else { -e });
                Similarity3::try_new(s::<S>(k), Rotation3::exp(&v3::<S>(r)), v3::<S>(t)).ok()
            })
            .boxed()
    }
}

impl<S: Real> Arb<S> for Affine3<S> {
    const EXPECTED_DOF: usize = 12;
    fn arb() -> BoxedStrategy<Self> {
        (any_rvec(), any_rvec(), sigma(), any::<bool>(), point(2.0))
            .prop_filter_map("valid affine", |(r1, r2, sg, reflect, t)| {
                Affine3::try_new(linear_part(r1, r2, sg, reflect).map(s::<S>), v3::<S>(t)).ok()
            })
            .boxed()
    }
}

impl<S: Real> Arb<S> for Projective3<S> {
    const EXPECTED_DOF: usize = 15;
    fn arb() -> BoxedStrategy<Self> {
        // H = [I 0; vᵀ h]·[A t; 0 1]: det H = h·det A and the Schur complement of A is h, so H is
        // well conditioned (cond ≲ 30) for every draw, and w' = vᵀ(Ap + t) + h ≥ 0.35 on the test
        // region |p| ≤ 1 (|v| ≤ 0.087, |Ap + t| ≤ 5.2, h ≥ 0.8).
        (
            (any_rvec(), any_rvec(), sigma(), any::<bool>()),
            point(1.0),
            point(0.05),
            0.8f64..1.25,
            log_uniform(-3.0, 3.0),
            any::<bool>(),
        )
            .prop_filter_map(
                "valid projective",
                |((r1, r2, sg, reflect), t, v, h, scale, negate)| {
                    let a = linear_part(r1, r2, sg, reflect);
                    let mut m = Matrix4::<f64>::identity();
                    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
                    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&Vector3::from(t));
                    let mut persp = Matrix4::<f64>::identity();
                    persp
                        .fixed_view_mut::<1, 3>(3, 0)
                        .copy_from(&Vector3::from(v).transpose());
                    persp[(3, 3)] = h;
                    // An arbitrary overall scale and sign: the stored form must not depend on it.
                    let k = if negate { -scale } else { scale };
                    Projective3::try_from_matrix(&(persp * m).map(|x| s::<S>(x * k))).ok()
                },
            )
            .boxed()
    }
}

/// The matrix in the canonical projective normalisation (unit Frobenius norm, largest entry
/// positive), in f64: the representation-independent form of a transform.
fn canonical<S: Real>(m: &Matrix4<S>) -> Matrix4<f64> {
    let m = m.map(|x| x.to_f64());
    let mut lead = 0.0f64;
    for &x in m.iter() {
        if x.abs() > lead.abs() {
            lead = x;
        }
    }
    let n = m.norm() * lead.signum();
    m / n
}

/// max |a − b| of the canonical forms.
fn transform_diff<S: Real>(a: &Matrix4<S>, b: &Matrix4<S>) -> f64 {
    (canonical(a) - canonical(b)).amax()
}

fn p3<S: Real>(p: [f64; 3]) -> Point3<S> {
    Point3::new(s(p[0]), s(p[1]), s(p[2]))
}

fn image<S: Real, T: Transform3<S>>(t: &T, p: &Point3<f64>) -> Result<Vector3<f64>, TestCaseError> {
    let q = t
        .try_apply_point(&Point3::new(s(p.x), s(p.y), s(p.z)))
        .map_err(|e| TestCaseError::fail(format!("try_apply_point: {e}")))?;
    Ok(Vector3::new(q.x.to_f64(), q.y.to_f64(), q.z.to_f64()))
}

fn homog64<S: Real>(h: &Homog3<S>) -> Vector4<f64> {
    h.coords.map(|x| x.to_f64())
}

// ---------------------------------------------------------------------------------------------
// The contract
// ---------------------------------------------------------------------------------------------

fn group_axioms<S: Real, T: Arb<S>>(a: &T, b: &T, c: &T, p: [f64; 3]) -> Res
where
    Projective3<S>: From<T>,
{
    let tol = hold_tol::<S>();
    let lhs = a.compose(b).compose(c).matrix();
    let rhs = a.compose(&b.compose(c)).matrix();
    prop_assert!(
        transform_diff(&lhs, &rhs) <= tol,
        "associativity: {:e}",
        transform_diff(&lhs, &rhs)
    );
    let id = T::identity();
    prop_assert!(
        transform_diff(&a.compose(&id).matrix(), &a.matrix()) <= tol,
        "right identity"
    );
    prop_assert!(
        transform_diff(&id.compose(a).matrix(), &a.matrix()) <= tol,
        "left identity"
    );
    let inv = a
        .try_inverse()
        .map_err(|e| TestCaseError::fail(format!("try_inverse: {e}")))?;
    let i4 = Matrix4::<S>::identity();
    prop_assert!(
        transform_diff(&a.compose(&inv).matrix(), &i4) <= tol,
        "a∘a⁻¹"
    );
    prop_assert!(
        transform_diff(&inv.compose(a).matrix(), &i4) <= tol,
        "a⁻¹∘a"
    );
    let inv2 = inv
        .try_inverse()
        .map_err(|e| TestCaseError::fail(format!("(a⁻¹)⁻¹: {e}")))?;
    prop_assert!(
        transform_diff(&inv2.matrix(), &a.matrix()) <= tol,
        "(a⁻¹)⁻¹ = a"
    );
    let pt = Point3::new(p[0], p[1], p[2]);
    let there = image(a, &pt)?;
    let back = image(&inv, &Point3::from(there))?;
    prop_assert!(
        (back - pt.coords).amax() <= tol * (1.0 + there.amax()),
        "a⁻¹(a(p)) = p"
    );
    // The identity's matrix.
    prop_assert!(transform_diff(&id.matrix(), &i4) == 0.0, "identity matrix");
    Ok(())
}

fn compose_is_matrix_product<S: Real, T: Arb<S>>(a: &T, b: &T) -> Res
where
    Projective3<S>: From<T>,
{
    let product = a.matrix() * b.matrix();
    let composed = a.compose(b).matrix();
    prop_assert!(transform_diff(&composed, &product) <= hold_tol::<S>());
    if T::CLASS != TransformClass::Projective {
        // The affine classes keep the last row (0, 0, 0, 1) exactly, and their matrix is the
        // product itself (not just up to scale).
        let m = composed.map(|x| x.to_f64());
        prop_assert_eq!(
            m.row(3).iter().copied().collect::<Vec<_>>(),
            vec![0.0, 0.0, 0.0, 1.0]
        );
        let d = (m - product.map(|x| x.to_f64())).amax();
        prop_assert!(d <= hold_tol::<S>() * (1.0 + m.amax()));
    }
    Ok(())
}

fn apply_matches_matrix<S: Real, T: Arb<S>>(a: &T, x: [f64; 3], w: f64) -> Res
where
    Projective3<S>: From<T>,
{
    let tol = hold_tol::<S>();
    let h = Homog3::new(s(x[0]), s(x[1]), s(x[2]), s(w));
    let got = homog64(&a.apply_homog(&h));
    let want = a.matrix().map(|v| v.to_f64()) * homog64(&h);
    prop_assert!(
        (got - want).amax() <= tol * (1.0 + want.amax()),
        "apply_homog vs matrix"
    );
    if T::CLASS != TransformClass::Projective {
        prop_assert_eq!(
            a.apply_homog(&h).coords.w,
            h.coords.w,
            "w is kept (directions stay at infinity)"
        );
    }
    // try_apply_point = dehomogenised apply_homog of (p, 1).
    let p = p3::<S>(x);
    let q = a
        .try_apply_point(&p)
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let hp = homog64(&a.apply_homog(&Homog3::from_point(&p)));
    let dehom = Vector3::new(hp.x / hp.w, hp.y / hp.w, hp.z / hp.w);
    let q64 = Vector3::new(q.x.to_f64(), q.y.to_f64(), q.z.to_f64());
    prop_assert!((q64 - dehom).amax() <= tol * (1.0 + dehom.amax()));
    Ok(())
}

/// The plane through three points, (n, −n·p₁) with n = (p₂ − p₁) × (p₃ − p₁).
fn plane_through(p: &[Vector3<f64>; 3]) -> Vector4<f64> {
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    Vector4::new(n.x, n.y, n.z, -n.dot(&p[0]))
}

fn planes_follow_points<S: Real, T: Arb<S>>(a: &T, pts: [[f64; 3]; 3], q: [f64; 3]) -> Res
where
    Projective3<S>: From<T>,
{
    let tol = hold_tol::<S>();
    let pts64 = pts.map(|p| v64(&v3::<S>(p)));
    let plane = plane_through(&pts64);
    prop_assume!(plane.xyz().norm() > 0.1, "well-defined plane");
    let plane_s = Plane3::new(s(plane.x), s(plane.y), s(plane.z), s(plane.w));
    let mapped = a.apply_plane(&plane_s).coords.map(|x| x.to_f64());
    let pin = plane_s.coords.map(|x| x.to_f64());
    for p in &pts64 {
        let img = homog64(&a.apply_homog(&Homog3::new(s(p.x), s(p.y), s(p.z), S::ONE)));
        let residual = mapped.dot(&img).abs() / (mapped.norm() * img.norm());
        prop_assert!(residual <= tol, "incidence residual {residual:e}");
    }
    // π'·(H x̃) = λ·(π·x̃) with the same λ > 0 for every point: π' is a positive multiple of H⁻ᵀπ.
    let mut lambdas = Vec::new();
    for x in [q, [q[1], -q[2], q[0]]] {
        let xs = v3::<S>(x);
        let xh = Homog3::new(xs.x, xs.y, xs.z, S::ONE);
        let before = pin.dot(&homog64(&xh));
        if before.abs() < 0.1 * pin.norm() {
            continue;
        }
        let after = mapped.dot(&homog64(&a.apply_homog(&xh)));
        lambdas.push(after / before);
    }
    for l in &lambdas {
        prop_assert!(*l > 0.0, "orientation of the plane kept: λ = {l:e}");
    }
    if let [l1, l2] = lambdas[..] {
        prop_assert!(
            (l1 - l2).abs() <= tol * l1.abs().max(l2.abs()) * 10.0,
            "λ constant: {l1:e} vs {l2:e}"
        );
    }
    Ok(())
}

fn widening_commutes<S: Real, T: Arb<S>>(a: &T, b: &T) -> Res
where
    Projective3<S>: From<T>,
{
    let lhs = Projective3::from(a.compose(b)).matrix();
    let rhs = Projective3::from(*a)
        .compose(&Projective3::from(*b))
        .matrix();
    prop_assert!(transform_diff(&lhs, &rhs) <= hold_tol::<S>());
    // The widened transform is the same map.
    prop_assert!(transform_diff(&Projective3::from(*a).matrix(), &a.matrix()) <= hold_tol::<S>());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Invariants
// ---------------------------------------------------------------------------------------------

/// Relative violations of each invariant on a configuration of points.
#[derive(Debug, Default, Clone, Copy)]
struct Violations {
    orientation: f64,
    lengths: f64,
    angles: f64,
    parallelism: f64,
    straight_lines: f64,
}

/// Test points: p, and offsets of length ≥ 0.5 from it, all inside [−1, 1]³ + margin.
#[derive(Debug, Clone, Copy)]
struct Config {
    p: [f64; 3],
    d1: [f64; 3],
    d2: [f64; 3],
    shift: [f64; 3],
    lambda: f64,
}

fn config() -> impl Strategy<Value = Config> {
    (
        point(0.5),
        unit_vector(),
        unit_vector(),
        point(0.5),
        -1.0f64..1.0,
    )
        .prop_filter("distinct directions", |(_, a, b, _, _)| {
            Vector3::from(*a).cross(&Vector3::from(*b)).norm() > 0.3
        })
        .prop_map(|(p, d1, d2, shift, lambda)| Config {
            p,
            d1: d1.map(|x| x * 0.5),
            d2: d2.map(|x| x * 0.5),
            shift,
            lambda,
        })
}

fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

fn violations<S: Real, T: Transform3<S>>(t: &T, c: &Config) -> Result<Violations, TestCaseError> {
    let p = Point3::from(c.p);
    let (d1, d2) = (Vector3::from(c.d1), Vector3::from(c.d2));
    let q = p + d1;
    let r = p + d2;
    let (tp, tq, tr) = (image(t, &p)?, image(t, &q)?, image(t, &r)?);
    let (u, v) = (tq - tp, tr - tp);
    let lengths =
        ((u.norm() - d1.norm()).abs() / d1.norm()).max((v.norm() - d2.norm()).abs() / d2.norm());
    let angles = (angle_between(&u, &v) - angle_between(&d1, &d2)).abs();
    let ratio = (u.norm() / v.norm()) / (d1.norm() / d2.norm());
    let angles = angles.max((ratio - 1.0).abs());
    // A parallel segment elsewhere, and the midpoint of pq (ratios along lines).
    let p2 = p + Vector3::from(c.shift);
    let q2 = p2 + d1 * 0.7;
    let (tp2, tq2) = (image(t, &p2)?, image(t, &q2)?);
    let w = tq2 - tp2;
    let parallel = u.cross(&w).norm() / (u.norm() * w.norm());
    let mid = image(t, &Point3::from((p.coords + q.coords) * 0.5))?;
    let midpoint = (mid - (tp + tq) * 0.5).norm() / u.norm();
    let parallelism = parallel.max(midpoint);
    let x = image(t, &(p + d1 * c.lambda))?;
    let straight_lines = u.cross(&(x - tp)).norm() / (u.norm() * u.norm());
    let det = det4(&t.matrix()).to_f64();
    Ok(Violations {
        orientation: if det > 0.0 { 0.0 } else { 1.0 },
        lengths,
        angles,
        parallelism,
        straight_lines,
    })
}

fn invariants_hold<S: Real, T: Arb<S>>(t: &T, c: &Config) -> Res
where
    Projective3<S>: From<T>,
{
    let tol = hold_tol::<S>();
    let v = violations(t, c)?;
    let inv = T::PRESERVES;
    if inv.orientation {
        prop_assert!(v.orientation == 0.0, "orientation");
    }
    if inv.lengths {
        prop_assert!(v.lengths <= tol, "lengths: {:e}", v.lengths);
    }
    if inv.angles {
        prop_assert!(v.angles <= tol, "angles and length ratios: {:e}", v.angles);
    }
    if inv.parallelism {
        prop_assert!(
            v.parallelism <= tol,
            "parallelism and ratios along lines: {:e}",
            v.parallelism
        );
    }
    if inv.straight_lines {
        prop_assert!(
            v.straight_lines <= tol,
            "collinearity: {:e}",
            v.straight_lines
        );
    }
    Ok(())
}

/// Each invariant the class does not claim is violated clearly by some random instance.
fn non_invariants_fail<S: Real, T: Arb<S>>()
where
    Projective3<S>: From<T>,
{
    let mut runner = TestRunner::deterministic();
    let strat = (T::arb(), config());
    let mut worst = Violations::default();
    for _ in 0..SAMPLES {
        let (t, c) = strat.new_tree(&mut runner).expect("a sample").current();
        let v = violations(&t, &c).expect("points map");
        worst.orientation = worst.orientation.max(v.orientation);
        worst.lengths = worst.lengths.max(v.lengths);
        worst.angles = worst.angles.max(v.angles);
        worst.parallelism = worst.parallelism.max(v.parallelism);
        worst.straight_lines = worst.straight_lines.max(v.straight_lines);
    }
    let threshold = FAIL_FACTOR * hold_tol::<S>();
    let inv = T::PRESERVES;
    let name = format!("{:?}/{}", T::CLASS, S::NAME);
    if !inv.orientation {
        assert!(
            worst.orientation > 0.5,
            "{name}: no instance reverses orientation"
        );
    }
    if !inv.lengths {
        assert!(
            worst.lengths > threshold,
            "{name}: lengths never change ({:e})",
            worst.lengths
        );
    }
    if !inv.angles {
        assert!(
            worst.angles > threshold,
            "{name}: angles never change ({:e})",
            worst.angles
        );
    }
    if !inv.parallelism {
        assert!(
            worst.parallelism > threshold,
            "{name}: parallelism never breaks ({:e})",
            worst.parallelism
        );
    }
    if !inv.straight_lines {
        assert!(worst.straight_lines > threshold, "{name}: lines never bend");
    }
}

fn dof_and_class<S: Real, T: Arb<S>>(class: TransformClass)
where
    Projective3<S>: From<T>,
{
    assert_eq!(T::CLASS, class);
    assert_eq!(T::DOF, T::EXPECTED_DOF);
    assert_eq!(T::identity().class(), class);
    assert_eq!(T::PRESERVES, class.invariants());
}

macro_rules! transform_suite {
    ($name:ident, $t:ident, $s:ty, $class:ident) => {
        mod $name {
            use super::*;
            type S = $s;
            type T = $t<$s>;

            fn arb() -> BoxedStrategy<T> {
                <T as Arb<S>>::arb()
            }

            proptest! {
                #[test]
                fn group_axioms(a in arb(), b in arb(), c in arb(), p in point(1.0)) {
                    super::group_axioms::<S, T>(&a, &b, &c, p)?;
                }

                #[test]
                fn compose_is_the_matrix_product(a in arb(), b in arb()) {
                    compose_is_matrix_product::<S, T>(&a, &b)?;
                }

                #[test]
                fn apply_homog_is_the_matrix(a in arb(), x in point(1.0), w in prop_oneof![Just(0.0), Just(1.0), 0.5f64..2.0]) {
                    apply_matches_matrix::<S, T>(&a, x, w)?;
                }

                #[test]
                fn planes_follow_their_points(a in arb(), p1 in point(1.0), p2 in point(1.0), p3 in point(1.0), q in point(1.0)) {
                    planes_follow_points::<S, T>(&a, [p1, p2, p3], q)?;
                }

                #[test]
                fn widening_commutes_with_composition(a in arb(), b in arb()) {
                    super::widening_commutes::<S, T>(&a, &b)?;
                }

                #[test]
                fn claimed_invariants_hold(a in arb(), c in config()) {
                    invariants_hold::<S, T>(&a, &c)?;
                }
            }

            #[test]
            fn unclaimed_invariants_fail_for_some_instance() {
                non_invariants_fail::<S, T>();
            }

            #[test]
            fn dof_and_class_constants() {
                dof_and_class::<S, T>(TransformClass::$class);
            }
        }
    };
}

transform_suite!(translation_f32, Translation3, f32, Translation);
transform_suite!(translation_f64, Translation3, f64, Translation);
transform_suite!(rigid_f32, Rigid3, f32, Rigid);
transform_suite!(rigid_f64, Rigid3, f64, Rigid);
transform_suite!(similarity_f32, Similarity3, f32, Similarity);
transform_suite!(similarity_f64, Similarity3, f64, Similarity);
transform_suite!(affine_f32, Affine3, f32, Affine);
transform_suite!(affine_f64, Affine3, f64, Affine);
transform_suite!(projective_f32, Projective3, f32, Projective);
transform_suite!(projective_f64, Projective3, f64, Projective);

// ---------------------------------------------------------------------------------------------
// Mul for the 25 ordered pairs
// ---------------------------------------------------------------------------------------------

fn mul_pair<S, A, B, O>(a: A, b: B, p: [f64; 3]) -> Res
where
    S: Real,
    A: Arb<S> + core::ops::Mul<B, Output = O>,
    B: Arb<S>,
    O: Arb<S> + From<A> + From<B>,
    Projective3<S>: From<A> + From<B> + From<O>,
{
    prop_assert_eq!(
        O::CLASS,
        A::CLASS.join(B::CLASS),
        "the product has the more general class"
    );
    let product: O = a * b;
    let widened = O::from(a).compose(&O::from(b));
    prop_assert!(transform_diff(&product.matrix(), &widened.matrix()) <= hold_tol::<S>());
    // Applying the product = applying b, then a (homogeneously: no division).
    let x = Homog3::new(s(p[0]), s(p[1]), s(p[2]), S::ONE);
    let direct = homog64(&a.apply_homog(&b.apply_homog(&x)));
    let via = homog64(&product.apply_homog(&x));
    let (dn, vn) = (direct / direct.norm(), via / via.norm());
    let d = (dn - vn).amax().min((dn + vn).amax());
    prop_assert!(d <= hold_tol::<S>(), "applying the product: {d:e}");
    Ok(())
}

macro_rules! mul_pairs {
    ($($name:ident: $a:ident * $b:ident => $o:ident;)*) => {$(
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
                #[test]
                fn f32(a in <$a<f32> as Arb<f32>>::arb(), b in <$b<f32> as Arb<f32>>::arb(), p in point(1.0)) {
                    mul_pair::<f32, $a<f32>, $b<f32>, $o<f32>>(a, b, p)?;
                }
                #[test]
                fn f64(a in <$a<f64> as Arb<f64>>::arb(), b in <$b<f64> as Arb<f64>>::arb(), p in point(1.0)) {
                    mul_pair::<f64, $a<f64>, $b<f64>, $o<f64>>(a, b, p)?;
                }
            }
        }
    )*};
}

mul_pairs! {
    mul_t_t: Translation3 * Translation3 => Translation3;
    mul_t_r: Translation3 * Rigid3 => Rigid3;
    mul_t_s: Translation3 * Similarity3 => Similarity3;
    mul_t_a: Translation3 * Affine3 => Affine3;
    mul_t_p: Translation3 * Projective3 => Projective3;
    mul_r_t: Rigid3 * Translation3 => Rigid3;
    mul_r_r: Rigid3 * Rigid3 => Rigid3;
    mul_r_s: Rigid3 * Similarity3 => Similarity3;
    mul_r_a: Rigid3 * Affine3 => Affine3;
    mul_r_p: Rigid3 * Projective3 => Projective3;
    mul_s_t: Similarity3 * Translation3 => Similarity3;
    mul_s_r: Similarity3 * Rigid3 => Similarity3;
    mul_s_s: Similarity3 * Similarity3 => Similarity3;
    mul_s_a: Similarity3 * Affine3 => Affine3;
    mul_s_p: Similarity3 * Projective3 => Projective3;
    mul_a_t: Affine3 * Translation3 => Affine3;
    mul_a_r: Affine3 * Rigid3 => Affine3;
    mul_a_s: Affine3 * Similarity3 => Affine3;
    mul_a_a: Affine3 * Affine3 => Affine3;
    mul_a_p: Affine3 * Projective3 => Projective3;
    mul_p_t: Projective3 * Translation3 => Projective3;
    mul_p_r: Projective3 * Rigid3 => Projective3;
    mul_p_s: Projective3 * Similarity3 => Projective3;
    mul_p_a: Projective3 * Affine3 => Projective3;
    mul_p_p: Projective3 * Projective3 => Projective3;
}

// ---------------------------------------------------------------------------------------------
// Narrowing
// ---------------------------------------------------------------------------------------------

/// Widening then narrowing returns the same transform; a generic instance of the wider class
/// is not representable in the narrower one (the strategies keep generic instances far from
/// the narrower classes: scales ≥ 4.5 % from 1, rotation angles ≥ 0.01, singular-value spreads
/// and perspective rows drawn from continuous ranges); a negative tolerance is refused.
fn narrow_pair<S, N, W>(narrow: N, wide: W) -> Res
where
    S: Real,
    N: Arb<S>,
    W: Arb<S> + From<N> + TryNarrow<S, N>,
    Projective3<S>: From<N> + From<W>,
{
    let tol = s::<S>(hold_tol::<S>());
    let widened = W::from(narrow);
    let back = widened
        .try_narrow(tol)
        .map_err(|e| TestCaseError::fail(format!("narrowing back: {e}")))?;
    prop_assert!(transform_diff(&back.matrix(), &narrow.matrix()) <= hold_tol::<S>());
    let res: Result<N, Error> = wide.try_narrow(tol);
    prop_assert_eq!(
        res.err(),
        Some(Error::NotRepresentable),
        "a generic {:?} is not a {:?}",
        W::CLASS,
        N::CLASS
    );
    let negative: Result<N, Error> = widened.try_narrow(-tol);
    prop_assert_eq!(negative.err(), Some(Error::InvalidParameter));
    Ok(())
}

macro_rules! narrow_pairs {
    ($($name:ident: $w:ident => $n:ident;)*) => {$(
        mod $name {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
                #[test]
                fn f32(n in <$n<f32> as Arb<f32>>::arb(), w in <$w<f32> as Arb<f32>>::arb()) {
                    narrow_pair::<f32, $n<f32>, $w<f32>>(n, w)?;
                }
                #[test]
                fn f64(n in <$n<f64> as Arb<f64>>::arb(), w in <$w<f64> as Arb<f64>>::arb()) {
                    narrow_pair::<f64, $n<f64>, $w<f64>>(n, w)?;
                }
            }
        }
    )*};
}

narrow_pairs! {
    narrow_r_t: Rigid3 => Translation3;
    narrow_s_t: Similarity3 => Translation3;
    narrow_s_r: Similarity3 => Rigid3;
    narrow_a_t: Affine3 => Translation3;
    narrow_a_r: Affine3 => Rigid3;
    narrow_a_s: Affine3 => Similarity3;
    narrow_p_t: Projective3 => Translation3;
    narrow_p_r: Projective3 => Rigid3;
    narrow_p_s: Projective3 => Similarity3;
    narrow_p_a: Projective3 => Affine3;
}

/// Rigid3 from/to OpenCV's (rvec, tvec) and the rigid inverse's exact rotation block.
#[test]
fn rigid_rvec_tvec_and_inverse() {
    let rvec = Vector3::new(0.3, -1.2, 2.0f64);
    let tvec = Vector3::new(0.1, 0.2, 3.0);
    let pose = Rigid3::from_rvec_tvec(&rvec, &tvec);
    assert!((pose.rvec() - rvec).amax() < 1e-15);
    assert_eq!(pose.tvec(), tvec);
    assert_eq!(Rigid3::try_from_rvec_tvec(&rvec, &tvec), Ok(pose));
    assert_eq!(
        Rigid3::try_from_rvec_tvec(&Vector3::new(f64::NAN, 0.0, 0.0), &tvec),
        Err(Error::NotFinite)
    );
    let inv = pose.inverse();
    assert_eq!(*inv.rotation.matrix(), pose.rotation.matrix().transpose());
}
