//! Totality of `shading`: channels, lights, the specular lobe and the Phong model, for
//! adversarial inputs (NaN, ±∞, subnormal, huge and tiny channel values, reflectances and
//! intensities up to `MAX`, exponents from 0 to `MAX`, zero and non-finite directions, points at
//! a point light), in f32 and f64, monochrome (`S`) and colour (`Rgb<S>`).
//!
//! Contract: the channel operations are channel-wise IEEE arithmetic (bit for bit), the
//! extremes follow the documented NaN rule, the predicates agree with their definitions;
//! constructors return exactly their documented errors (`NotFinite` for a non-finite position
//! checked first, `ZeroVector` for a zero direction, `InvalidParameter` for a negative or
//! non-finite channel or exponent); every `Ok` direction is finite and unit; the lobes are NaN
//! only for NaN input and in [0, 1] for exponents ≥ 0; `reflect` keeps |s| = |v| and
//! s·n̂ = v·n̂; `PhongModel::shade` returns only `NotFinite` or `ZeroVector`, and an `Ok`
//! intensity is never NaN, never negative, and at most k_a·L_a + Σ(k_d + k_s)·L_i — finite
//! whenever that bound is (the 0·∞ of a zero light channel times an overflowing weight was a
//! NaN, see `total_regressions.rs`); the active terms match the material and the lights, and
//! the model stays usable after `add_light` fails on a full model.
//!
//! Entry points (properties in parentheses):
//!
//! - `channels` (`channels_all`): `Rgb::new`, `Rgb::gray`, `Rgb::add`, `Rgb::mul`,
//!   `Rgb::splat`, `Rgb::modulate`, `Rgb::max_channel`, `Rgb::min_channel`, the scalar impl
//!   `S::splat`, `S::modulate`, `S::max_channel`, `S::min_channel`, and the trait's
//!   `Channels::splat`, `Channels::modulate`, `Channels::max_channel`,
//!   `Channels::min_channel`, `Channels::is_all_zero`, `Channels::is_non_negative_finite`.
//! - `light` (`lights_all`): `Light::try_point`, `Light::try_directional`, `Light::kind`,
//!   `Light::intensity`, `Light::direction_from`.
//! - `lobe` (`lobes_all`): `lobe::specular_lobe`, `lobe::specular_lobe_from_cos`,
//!   `lobe::specular_lobe_from_angle`, `lobe::reflect`.
//! - `phong` (`phong_all`): `PhongMaterial::try_new`, `PhongMaterial::ambient`,
//!   `PhongMaterial::diffuse`, `PhongMaterial::specular`, `PhongMaterial::exponent`,
//!   `PhongMaterial::has_ambient`, `PhongMaterial::has_diffuse`,
//!   `PhongMaterial::has_specular`, `PhongModel::try_new`, `PhongModel::add_light`,
//!   `PhongModel::clear_lights`, `PhongModel::set_material`, `PhongModel::material`,
//!   `PhongModel::ambient_light`, `PhongModel::lights`, `PhongModel::active_terms`,
//!   `PhongModel::has_diffuse`, `PhongModel::has_specular`, `PhongModel::shade`,
//!   `ActiveTerms::any_light_term`.

use crate::support_total;

use obscura_core::linalg::{Point3, Vector3};
use obscura_core::shading::lobe::{
    reflect, specular_lobe, specular_lobe_from_angle, specular_lobe_from_cos,
};
use obscura_core::shading::{Channels, Light, LightKind, PhongMaterial, PhongModel, Rgb};
use obscura_core::{Error, Real};
use proptest::prelude::*;
use support_total::*;

/// Capacity of the models under test.
const LIGHTS: usize = 3;

fn bits<S: Real>(x: S) -> u64 {
    x.to_bits_u64()
}

/// The channels of a value, as a vector.
trait Chan<S: Real>: Channels<S> + Send + 'static {
    fn chans(self) -> Vec<S>;
    fn from3(v: [S; 3]) -> Self;
}

impl<S: Real + Send + 'static> Chan<S> for S {
    fn chans(self) -> Vec<S> {
        vec![self]
    }
    fn from3(v: [S; 3]) -> Self {
        v[0]
    }
}

impl<S: Real + Send + 'static> Chan<S> for Rgb<S> {
    fn chans(self) -> Vec<S> {
        vec![self.r, self.g, self.b]
    }
    fn from3(v: [S; 3]) -> Self {
        Rgb::new(v[0], v[1], v[2])
    }
}

/// A channel value: mostly valid (0, ordinary in [0, 2], huge up to `MAX`), sometimes any.
fn channel_value<S: Adv>() -> BoxedStrategy<S> {
    prop_oneof![
        2 => Just(S::ZERO),
        4 => S::range(0.0, 2.0),
        2 => S::finite().prop_map(|x| x.abs()),
        1 => Just(S::MAX),
        2 => S::adv(),
    ]
    .boxed()
}

fn channels3<S: Adv>() -> BoxedStrategy<[S; 3]> {
    (
        channel_value::<S>(),
        channel_value::<S>(),
        channel_value::<S>(),
    )
        .prop_map(|(a, b, c)| [a, b, c])
        .boxed()
}

fn is_valid_channels<S: Real>(v: &[S]) -> bool {
    v.iter().all(|x| x.is_finite() && *x >= S::ZERO)
}

#[track_caller]
fn unit<S: Real>(what: &str, v: &Vector3<S>) {
    finite(what, [v.x, v.y, v.z]);
    let n = (v.x.to_f64().powi(2) + v.y.to_f64().powi(2) + v.z.to_f64().powi(2)).sqrt();
    assert!((n - 1.0).abs() <= 8.0 * eps::<S>(), "{what}: |v| = {n}");
}

fn channels_all<S: Adv, C: Chan<S>>(a: [S; 3], b: [S; 3], k: S) {
    let (x, y) = (C::from3(a), C::from3(b));
    let (xs, ys) = (x.chans(), y.chans());
    let sum = (x + y).chans();
    let scaled = (x * k).chans();
    let product = x.modulate(y).chans();
    for i in 0..xs.len() {
        assert_eq!(bits(sum[i]), bits(xs[i] + ys[i]), "add channel {i}");
        assert_eq!(bits(scaled[i]), bits(xs[i] * k), "mul channel {i}");
        assert_eq!(
            bits(product[i]),
            bits(xs[i] * ys[i]),
            "modulate channel {i}"
        );
    }
    assert!(
        C::splat(k).chans().iter().all(|c| bits(*c) == bits(k)),
        "splat"
    );
    let (hi, lo) = (x.max_channel(), x.min_channel());
    if xs.iter().any(|c| c.is_nan()) {
        assert!(
            hi.is_nan() && lo.is_nan(),
            "NaN channel: max {hi:?}, min {lo:?}"
        );
    } else {
        assert!(
            xs.iter().all(|c| *c <= hi && *c >= lo),
            "extremes {lo:?} {hi:?} of {xs:?}"
        );
        assert!(xs.contains(&hi) && xs.contains(&lo));
    }
    assert_eq!(x.is_all_zero(), xs.iter().all(|c| *c == S::ZERO));
    assert_eq!(x.is_non_negative_finite(), is_valid_channels(&xs), "{xs:?}");
    for g in [Rgb::gray(k), Rgb::splat(k), Rgb::new(k, k, k)] {
        assert!(
            [g.r, g.g, g.b].iter().all(|c| bits(*c) == bits(k)),
            "gray/splat/new of {k:?}"
        );
    }
}

fn lights_all<S: Adv, C: Chan<S>>(pos: Point3<S>, dir: Vector3<S>, at: Point3<S>, i: [S; 3]) {
    let intensity = C::from3(i);
    let ok_intensity = is_valid_channels(&intensity.chans());
    let pos_finite = all_finite([pos.x, pos.y, pos.z]);
    let lp = Light::try_point(pos, intensity);
    if !pos_finite {
        assert_eq!(lp, Err(Error::NotFinite));
    } else if !ok_intensity {
        assert_eq!(lp, Err(Error::InvalidParameter));
    } else {
        let Ok(l) = lp else {
            panic!("valid point light rejected: {lp:?}")
        };
        assert_eq!(l.kind(), LightKind::Point(pos));
        assert_eq!(l.intensity(), intensity);
        let d = l.direction_from(&at);
        allowed(
            "direction_from (point)",
            &d,
            &[Error::NotFinite, Error::ZeroVector],
        );
        if !all_finite([at.x, at.y, at.z]) {
            assert_eq!(d, Err(Error::NotFinite));
        } else if at == pos {
            assert_eq!(d, Err(Error::ZeroVector));
        }
        if let Ok(d) = d {
            unit("direction_from (point)", &d);
        }
    }
    let ld = Light::try_directional(dir, intensity);
    let dir_finite = all_finite([dir.x, dir.y, dir.z]);
    let dir_zero = dir.iter().all(|x| *x == S::ZERO);
    if !dir_finite {
        assert_eq!(ld, Err(Error::NotFinite));
    } else if dir_zero {
        assert_eq!(ld, Err(Error::ZeroVector));
    } else if !ok_intensity {
        assert_eq!(ld, Err(Error::InvalidParameter));
    } else {
        let Ok(l) = ld else {
            panic!("valid directional light rejected: {ld:?}")
        };
        let LightKind::Directional(d) = l.kind() else {
            panic!("kind {:?}", l.kind())
        };
        unit("try_directional", &d);
        // The same direction from everywhere, finite or not.
        assert_eq!(l.direction_from(&at), Ok(d));
    }
}

fn lobes_all<S: Adv>(q: S, k: S, angle: S, v: Vector3<S>, n: Vector3<S>) {
    for (what, r) in [
        ("specular_lobe", specular_lobe(q, k)),
        ("specular_lobe_from_cos", specular_lobe_from_cos(q, k)),
    ] {
        assert_eq!(
            r.is_nan(),
            q.is_nan() || k.is_nan(),
            "{what}({q:?}, {k:?}) = {r:?}"
        );
        if k >= S::ZERO && !q.is_nan() {
            assert!(
                r >= S::ZERO && r <= S::ONE,
                "{what}({q:?}, {k:?}) = {r:?} outside [0, 1]"
            );
        }
    }
    let r = specular_lobe_from_angle(angle, k);
    if angle.is_finite() && !k.is_nan() {
        assert!(
            !r.is_nan(),
            "specular_lobe_from_angle({angle:?}, {k:?}) is NaN"
        );
        if k >= S::ZERO {
            assert!(
                r >= S::ZERO && r <= S::ONE,
                "from_angle({angle:?}, {k:?}) = {r:?}"
            );
        }
    }
    let s = reflect(&v, &n);
    allowed("reflect", &s, &[Error::NotFinite, Error::ZeroVector]);
    let finite_in = all_finite([v.x, v.y, v.z, n.x, n.y, n.z]);
    if !finite_in {
        assert_eq!(s, Err(Error::NotFinite));
    } else if n.iter().all(|x| *x == S::ZERO) {
        assert_eq!(s, Err(Error::ZeroVector));
    }
    if let Ok(s) = s {
        finite("reflect", [s.x, s.y, s.z]);
        let v64 = v.map(|x| x.to_f64());
        let n64 = n.map(|x| x.to_f64());
        let s64 = s.map(|x| x.to_f64());
        let vmax = v64.amax();
        // The length and the normal component are kept (relative to |v|), wherever v is a
        // normal number (subnormal components carry less precision than ε).
        if vmax >= S::MIN_POSITIVE.to_f64() / eps::<S>()
            && vmax.is_finite()
            && n64.norm().is_finite()
        {
            let (vs, ss, nn) = (v64 / vmax, s64 / vmax, (n64 / n64.amax()).normalize());
            let tol = 16.0 * eps::<S>() * vs.norm();
            assert!(
                (ss.norm() - vs.norm()).abs() <= tol,
                "|s| {} vs |v| {}",
                ss.norm(),
                vs.norm()
            );
            assert!((ss.dot(&nn) - vs.dot(&nn)).abs() <= tol, "s·n̂ vs v·n̂");
        }
    }
}

/// A non-negative ordinary or huge scalar, or any.
fn exponent_value<S: Adv>() -> BoxedStrategy<S> {
    prop_oneof![
        1 => Just(S::ZERO),
        3 => S::range(0.0, 200.0),
        1 => S::finite().prop_map(|x| x.abs()),
        1 => S::adv(),
    ]
    .boxed()
}

#[derive(Clone, Debug)]
struct LightDraw<S: Real> {
    point: bool,
    at: Point3<S>,
    intensity: [S; 3],
}

fn light_draw<S: Adv>() -> BoxedStrategy<LightDraw<S>> {
    (any::<bool>(), pt3::<S>(), channels3::<S>())
        .prop_map(|(point, at, intensity)| LightDraw {
            point,
            at,
            intensity,
        })
        .boxed()
}

fn build_light<S: Adv, C: Chan<S>>(d: &LightDraw<S>) -> Option<Light<S, C>> {
    let i = C::from3(d.intensity);
    if d.point {
        Light::try_point(d.at, i).ok()
    } else {
        Light::try_directional(d.at.coords, i).ok()
    }
}

/// The bound k_a·L_a + Σ (k_d + k_s)·L_i of the module docs, per channel, in f64.
fn bound<S: Real, C: Chan<S>>(m: &PhongMaterial<S, C>, la: C, lights: &[Light<S, C>]) -> Vec<f64> {
    let f = |c: C| {
        c.chans()
            .into_iter()
            .map(|x| x.to_f64())
            .collect::<Vec<_>>()
    };
    let (ka, kd, ks, la) = (f(m.ambient()), f(m.diffuse()), f(m.specular()), f(la));
    (0..ka.len())
        .map(|i| {
            ka[i] * la[i]
                + lights
                    .iter()
                    .map(|l| (kd[i] + ks[i]) * f(l.intensity())[i])
                    .sum::<f64>()
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn phong_all<S: Adv, C: Chan<S>>(
    ka: [S; 3],
    kd: [S; 3],
    ks: [S; 3],
    ke: S,
    la: [S; 3],
    lights: Vec<LightDraw<S>>,
    position: Point3<S>,
    normal: Vector3<S>,
    view: Vector3<S>,
) {
    let (a, d, s, l) = (C::from3(ka), C::from3(kd), C::from3(ks), C::from3(la));
    let valid = is_valid_channels(&a.chans())
        && is_valid_channels(&d.chans())
        && is_valid_channels(&s.chans())
        && ke >= S::ZERO
        && ke.is_finite();
    let m = PhongMaterial::try_new(a, d, s, ke);
    if !valid {
        assert_eq!(m, Err(Error::InvalidParameter));
        return;
    }
    let Ok(m) = m else {
        panic!("valid material rejected: {m:?}")
    };
    assert_eq!(
        (m.ambient(), m.diffuse(), m.specular(), m.exponent()),
        (a, d, s, ke)
    );
    assert_eq!(m.has_ambient(), !a.is_all_zero());
    assert_eq!(m.has_diffuse(), !d.is_all_zero());
    assert_eq!(m.has_specular(), !s.is_all_zero());
    let model = PhongModel::<S, C, LIGHTS>::try_new(m, l);
    if !is_valid_channels(&l.chans()) {
        assert_eq!(model, Err(Error::InvalidParameter));
        return;
    }
    let Ok(mut model) = model else {
        panic!("valid ambient light rejected: {model:?}")
    };
    assert_eq!(model.material(), &m);
    assert_eq!(model.ambient_light(), l);
    let mut added = Vec::new();
    for draw in &lights {
        let Some(light) = build_light::<S, C>(draw) else {
            continue;
        };
        match model.add_light(light) {
            Ok(()) => added.push(light),
            Err(back) => {
                assert_eq!(back, light, "add_light returned another light");
                assert_eq!(added.len(), LIGHTS, "add_light failed below capacity");
            }
        }
    }
    assert_eq!(model.lights(), &added[..]);
    let lit = added.iter().any(|x| !x.intensity().is_all_zero());
    let t = model.active_terms();
    assert_eq!(t.ambient, m.has_ambient() && !l.is_all_zero());
    assert_eq!(t.diffuse, lit && m.has_diffuse());
    assert_eq!(t.specular, lit && m.has_specular());
    assert_eq!(t.any_light_term(), t.diffuse || t.specular);
    assert_eq!(
        (model.has_diffuse(), model.has_specular()),
        (t.diffuse, t.specular)
    );

    let c = model.shade(&position, &normal, &view);
    allowed("shade", &c, &[Error::NotFinite, Error::ZeroVector]);
    let finite_in = all_finite([
        position.x, position.y, position.z, normal.x, normal.y, normal.z, view.x, view.y, view.z,
    ]);
    if !finite_in {
        assert_eq!(c, Err(Error::NotFinite));
    }
    if let Ok(c) = c {
        let b = bound(&m, l, &added);
        for (i, x) in c.chans().into_iter().enumerate() {
            assert!(!x.is_nan() && x >= S::ZERO, "shade channel {i} = {x:?}");
            // Relative rounding, and absolute rounding of subnormal results.
            let limit =
                b[i] * (1.0 + 64.0 * eps::<S>()) + 4.0 * (S::MIN_POSITIVE * S::EPSILON).to_f64();
            if limit <= S::MAX.to_f64() {
                assert!(
                    x.is_finite(),
                    "shade channel {i} = {x:?} with a finite bound {limit:e}"
                );
                assert!(
                    x.to_f64() <= limit,
                    "shade channel {i} = {x:?} above the bound {limit:e}"
                );
            }
        }
    }
    // Re-configuring keeps the model consistent.
    model.set_material(m);
    assert_eq!(model.active_terms(), t);
    model.clear_lights();
    assert!(model.lights().is_empty() && !model.active_terms().any_light_term());
    if let Ok(c) = model.shade(&position, &normal, &view) {
        let want = if t.ambient {
            a.modulate(l)
        } else {
            C::splat(S::ZERO)
        };
        assert_eq!(c, want, "without lights only the ambient term remains");
    }
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn channels_all_prop(a in channels3::<S>(), b in channels3::<S>(), k in scalar::<S>()) {
                    channels_all::<S, S>(a, b, k);
                    channels_all::<S, Rgb<S>>(a, b, k);
                }

                #[test]
                fn lights_all_prop(pos in pt3::<S>(), dir in vec3::<S>(), at in pt3::<S>(), i in channels3::<S>()) {
                    lights_all::<S, S>(pos, dir, at, i);
                    lights_all::<S, Rgb<S>>(pos, dir, at, i);
                    // The light's own position.
                    lights_all::<S, Rgb<S>>(pos, dir, pos, i);
                }

                #[test]
                fn lobes_all_prop(
                    q in prop_oneof![S::range(-0.5, 1.5), scalar::<S>()],
                    k in exponent_value::<S>(),
                    angle in scalar::<S>(),
                    v in vec3::<S>(),
                    n in vec3::<S>(),
                ) {
                    lobes_all::<S>(q, k, angle, v, n);
                }

                #[test]
                fn phong_all_prop(
                    ka in channels3::<S>(), kd in channels3::<S>(), ks in channels3::<S>(),
                    ke in exponent_value::<S>(), la in channels3::<S>(),
                    lights in proptest::collection::vec(light_draw::<S>(), 0..=5),
                    position in pt3::<S>(), normal in vec3::<S>(), view in vec3::<S>(),
                ) {
                    phong_all::<S, S>(ka, kd, ks, ke, la, lights.clone(), position, normal, view);
                    phong_all::<S, Rgb<S>>(ka, kd, ks, ke, la, lights, position, normal, view);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
