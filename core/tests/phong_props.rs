//! Property suite of Phong shading, for f32 and f64 (hard-cases PHONG-1…4).
//!
//! References: exact identities (the unlit side gives exactly the ambient term, monotonicity
//! in k_d, bounds), the 50-digit lobe sweep of the reference JSON, and the f64 instantiation
//! for f32 inputs. A deterministic sweep of 10⁶ random configurations per precision checks
//! for NaN and range (PHONG-2).

use crate::support_optics;

use obscura_core::Real;
use obscura_core::linalg::{Point3, Vector3, norm, try_normalize};
use obscura_core::random::SplitMix64;
use obscura_core::shading::lobe::{reflect, specular_lobe_from_angle};
use obscura_core::shading::{Channels, Light, PhongMaterial, PhongModel, Rgb};
use proptest::prelude::*;
use support_optics::{Dd, Worst, nums, rel_err, rows, two_prod};

fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

fn v3<S: Real>(v: [f64; 3]) -> Vector3<S> {
    Vector3::new(S::from_f64(v[0]), S::from_f64(v[1]), S::from_f64(v[2]))
}

fn p3<S: Real>(v: [f64; 3]) -> Point3<S> {
    Point3::from(v3::<S>(v))
}

/// A direction with components in [−1, 1] (not the zero vector).
fn dir() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("non-zero", |v| v.iter().any(|x| x.abs() > 1e-3))
}

/// A light: directional or point (position within 10 of the origin), intensity in [0, 2].
#[derive(Clone, Copy, Debug)]
struct LightSpec {
    point: bool,
    at: [f64; 3],
    intensity: f64,
}

fn light() -> impl Strategy<Value = LightSpec> {
    (
        any::<bool>(),
        prop::array::uniform3(-10.0..10.0f64),
        0.0..2.0f64,
    )
        .prop_map(|(point, at, intensity)| LightSpec {
            point,
            at,
            intensity,
        })
}

fn make_light<S: Real>(l: &LightSpec) -> Option<Light<S, S>> {
    let i = S::from_f64(l.intensity);
    if l.point {
        Light::try_point(p3(l.at), i).ok()
    } else {
        Light::try_directional(v3(l.at), i).ok()
    }
}

/// A model with up to four lights.
fn model<S: Real>(k: [f64; 4], ambient: f64, lights: &[LightSpec]) -> PhongModel<S, S, 4> {
    let m = PhongMaterial::try_new(
        S::from_f64(k[0]),
        S::from_f64(k[1]),
        S::from_f64(k[2]),
        S::from_f64(k[3]),
    )
    .expect("material");
    let mut model = PhongModel::try_new(m, S::from_f64(ambient)).expect("model");
    for l in lights {
        if let Some(l) = make_light::<S>(l) {
            model.add_light(l).expect("capacity");
        }
    }
    model
}

/// k_a, k_d, k_s ∈ [0, 1] with k_d + k_s ≤ 1, exponent in [0, 1e4].
fn material() -> impl Strategy<Value = [f64; 4]> {
    (
        0.0..1.0f64,
        0.0..1.0f64,
        0.0..1.0f64,
        prop_oneof![Just(0.0), 0.0..1.0e4f64],
    )
        .prop_map(|(ka, a, b, ke)| [ka, a * (1.0 - b), a * b, ke])
}

/// Output in [0, k_a·L_a + Σ (k_d + k_s)·L_i] ⊆ [0, total light].
fn bounded<S: Real>(
    k: [f64; 4],
    ambient: f64,
    lights: &[LightSpec],
    p: [f64; 3],
    n: [f64; 3],
    v: [f64; 3],
) -> Result<(), TestCaseError> {
    let m = model::<S>(k, ambient, lights);
    let Ok(out) = m.shade(&p3(p), &v3(n), &v3(v)) else {
        return Ok(()); // a point light at the shaded point (measure zero)
    };
    let total: f64 = ambient
        + m.lights()
            .iter()
            .map(|l| l.intensity().to_f64())
            .sum::<f64>();
    let bound = k[0] * ambient
        + m.lights()
            .iter()
            .map(|l| (k[1] + k[2]) * l.intensity().to_f64())
            .sum::<f64>();
    let out = out.to_f64();
    prop_assert!(out >= 0.0, "{out}");
    prop_assert!(
        out <= bound * (1.0 + 8.0 * eps::<S>()) + 1e-30,
        "{out} > {bound}"
    );
    prop_assert!(out <= total * (1.0 + 8.0 * eps::<S>()) + 1e-30);
    Ok(())
}

/// Raising k_d never lowers the output (IEEE rounding is monotone).
fn monotonic_in_kd<S: Real>(
    k: [f64; 4],
    extra: f64,
    lights: &[LightSpec],
    n: [f64; 3],
    v: [f64; 3],
) -> Result<(), TestCaseError> {
    let lo = model::<S>(k, 0.5, lights);
    let hi = model::<S>([k[0], k[1] + extra, k[2], k[3]], 0.5, lights);
    let p = p3::<S>([0.0, 0.0, 0.0]);
    if let (Ok(a), Ok(b)) = (lo.shade(&p, &v3(n), &v3(v)), hi.shade(&p, &v3(n), &v3(v))) {
        prop_assert!(b >= a, "k_d + {extra}: {b} < {a}");
    }
    Ok(())
}

/// PHONG-1: when every light is on or below the horizon the output is exactly the ambient
/// term, whatever the viewer.
fn unlit_side<S: Real>(
    k: [f64; 4],
    ambient: f64,
    n: [f64; 3],
    ls: [[f64; 3]; 3],
    v: [f64; 3],
) -> Result<(), TestCaseError> {
    let ns = v3::<S>(n);
    let nh = try_normalize(&ns).expect("n");
    let specs: Vec<LightSpec> = ls
        .iter()
        .map(|l| {
            // Flip the direction below the horizon: n̂·l ≤ 0.
            let lv = v3::<S>(*l);
            let below = if nh.dot(&lv) > S::ZERO { -lv } else { lv };
            LightSpec {
                point: false,
                at: [below.x.to_f64(), below.y.to_f64(), below.z.to_f64()],
                intensity: 1.0,
            }
        })
        .collect();
    let m = model::<S>(k, ambient, &specs);
    // The light directions are normalised by the lights: re-check the sign after that.
    if m.lights().iter().any(|l| {
        l.direction_from(&Point3::origin())
            .is_ok_and(|d| nh.dot(&d) > S::ZERO)
    }) {
        return Ok(());
    }
    let out = m.shade(&Point3::origin(), &ns, &v3(v)).expect("shade");
    let ambient_term = S::from_f64(k[0]) * S::from_f64(ambient);
    prop_assert_eq!(out.to_bits_u64(), ambient_term.to_bits_u64());
    Ok(())
}

/// PHONG-4: reflection with a non-unit normal: |s| = |v| ± 4ε, s·n̂ = v·n̂ ± 4ε (relative to
/// |v|, measured in f64 on the binary inputs), and reflecting twice returns v. Returns the two
/// errors in units of ε·|v|.
fn reflection<S: Real>(v: [f64; 3], n: [f64; 3], len: f64) -> Result<[f64; 2], TestCaseError> {
    let (vs, ns) = (v3::<S>(v), v3::<S>(n) * S::from_f64(len));
    let s = reflect(&vs, &ns).expect("normal");
    // Measured in double-double so that the measurement adds no error of its own in f64:
    // |s| − |v| = (|s|² − |v|²)/(|s| + |v|) and s·n̂ − v·n̂ = (s − v)·n/|n|.
    let to64 = |x: Vector3<S>| [x.x.to_f64(), x.y.to_f64(), x.z.to_f64()];
    let (v64, s64, n64) = (to64(vs), to64(s), to64(ns));
    let dot = |a: [f64; 3], b: [f64; 3]| {
        (0..3).fold(Dd::from(0.0), |acc, i| acc.add(two_prod(a[i], b[i])))
    };
    let (vv, ss, nn) = (dot(v64, v64), dot(s64, s64), dot(n64, n64));
    let len_v = vv.sqrt();
    let scale = eps::<S>() * len_v.value();
    let e_len = ss.sub(vv).div(ss.sqrt().add(len_v)).value().abs() / scale;
    let sn = dot(s64, n64).sub(dot(v64, n64));
    let e_dot = sn.div(nn.sqrt()).value().abs() / scale;
    prop_assert!(e_len <= 4.0, "| |s| - |v| | = {e_len} eps |v|");
    prop_assert!(e_dot <= 4.0, "| s.n - v.n | = {e_dot} eps |v|");
    let back = reflect(&s, &ns).expect("normal");
    prop_assert!(norm(&(back - vs)).to_f64() <= 8.0 * scale);
    Ok([e_len, e_dot])
}

/// PHONG-4: l = −v gives no highlight; a back-facing viewer gives none either.
fn no_highlight_from_behind<S: Real>(
    n: [f64; 3],
    v: [f64; 3],
    ke: f64,
) -> Result<(), TestCaseError> {
    let ns = v3::<S>(n);
    let vs = v3::<S>(v);
    let spec = [0.0, 0.0, 1.0, ke];
    let opposite = LightSpec {
        point: false,
        at: [-v[0], -v[1], -v[2]],
        intensity: 1.0,
    };
    let m = model::<S>(spec, 0.0, &[opposite]);
    prop_assert_eq!(
        m.shade(&Point3::origin(), &ns, &vs).expect("shade"),
        S::ZERO
    );
    // Viewer below the surface: flip v if needed, any light.
    let below = if ns.dot(&vs) > S::ZERO { -vs } else { vs };
    let m = model::<S>(
        spec,
        0.0,
        &[LightSpec {
            point: false,
            at: n,
            intensity: 1.0,
        }],
    );
    prop_assert_eq!(
        m.shade(&Point3::origin(), &ns, &below).expect("shade"),
        S::ZERO
    );
    Ok(())
}

/// With k_s = 0 the view direction is not used (the cheap path gives the same bits), and
/// with no lights only the ambient term remains.
fn cheap_path<S: Real>(
    k: [f64; 4],
    lights: &[LightSpec],
    n: [f64; 3],
    v1: [f64; 3],
    v2: [f64; 3],
) -> Result<(), TestCaseError> {
    let m = model::<S>([k[0], k[1], 0.0, k[3]], 1.0, lights);
    prop_assert!(!m.has_specular());
    let p = Point3::origin();
    let (a, b) = (m.shade(&p, &v3(n), &v3(v1)), m.shade(&p, &v3(n), &v3(v2)));
    if let (Ok(a), Ok(b)) = (a, b) {
        prop_assert_eq!(a.to_bits_u64(), b.to_bits_u64());
    }
    let dark = model::<S>(k, 1.0, &[]);
    prop_assert!(!dark.has_diffuse() && !dark.has_specular());
    let out = dark.shade(&p, &v3(n), &v3(v1)).expect("shade");
    prop_assert_eq!(out.to_bits_u64(), S::from_f64(k[0]).to_bits_u64());
    Ok(())
}

/// RGB shading is three monochrome evaluations.
fn rgb_is_per_channel<S: Real>(
    k: [[f64; 3]; 3],
    ke: f64,
    li: [f64; 3],
    l: [f64; 3],
    n: [f64; 3],
    v: [f64; 3],
) -> Result<(), TestCaseError> {
    let c = |x: [f64; 3]| Rgb::new(S::from_f64(x[0]), S::from_f64(x[1]), S::from_f64(x[2]));
    let m = PhongMaterial::try_new(c(k[0]), c(k[1]), c(k[2]), S::from_f64(ke)).expect("material");
    let mut rgb = PhongModel::<S, Rgb<S>, 1>::try_new(m, Rgb::gray(S::ONE)).expect("model");
    rgb.add_light(Light::try_directional(v3(l), c(li)).expect("light"))
        .expect("capacity");
    let p = Point3::origin();
    let out = rgb.shade(&p, &v3(n), &v3(v)).expect("shade");
    for (ch, got) in [out.r, out.g, out.b].into_iter().enumerate() {
        let mono = model::<S>(
            [k[0][ch], k[1][ch], k[2][ch], ke],
            1.0,
            &[LightSpec {
                point: false,
                at: l,
                intensity: li[ch],
            }],
        );
        let want = mono.shade(&p, &v3(n), &v3(v)).expect("shade");
        prop_assert_eq!(got.to_bits_u64(), want.to_bits_u64(), "channel {}", ch);
    }
    prop_assert!(out.max_channel() >= out.min_channel());
    Ok(())
}

/// The exact lobe for the normal (0, 0, 1), a directional light from `l` and the viewer in
/// direction `v` (binary inputs): the mirror direction is s = (−l_x, −l_y, l_z), and
/// q = 1 − cos α = ‖v̂ − ŝ‖²/2 is formed in double-double with exactly normalised vectors;
/// then cosᵏα = exp(k·ln_1p(−q)) with std's functions (relative error ≈ |k·ln cos α|·ε).
fn lobe_reference(l: [f64; 3], v: [f64; 3], k: f64) -> f64 {
    if !(l[2] > 0.0 && v[2] > 0.0) {
        return 0.0;
    }
    let s = [-l[0], -l[1], l[2]];
    let dd_norm = |x: [f64; 3]| {
        x.iter()
            .fold(Dd::from(0.0), |acc, &c| acc.add(two_prod(c, c)))
            .sqrt()
    };
    let (ns, nv) = (dd_norm(s), dd_norm(v));
    let mut q = Dd::from(0.0);
    for i in 0..3 {
        let d = Dd::from(v[i]).div(nv).sub(Dd::from(s[i]).div(ns));
        q = q.add(d.mul(d));
    }
    let q = q.value() / 2.0;
    if q >= 1.0 {
        return 0.0;
    }
    (k * (-q).ln_1p()).exp()
}

/// The lobe of the vector path near the mirror direction against [`lobe_reference`]. The
/// directions are rounded to S when normalised (≈ ε rad each), and the lobe's logarithmic
/// sensitivity to the angle α is k·tan α ≈ k·α, so the tolerance is the PHONG-3 limit plus
/// 16ε·k·α (for f32 and k = 10⁴ near the edge of the lobe that is ≈ 5e-4; the lobe *function*
/// itself meets 2e-4, see `lobe_matches_reference_sweep`).
fn vector_lobe_accuracy<S: Real>(
    inc: f64,
    off: [f64; 2],
    ke: f64,
    worst: &mut [Worst; 2],
) -> Result<(), TestCaseError> {
    let n = [0.0, 0.0, 1.0];
    let l = [inc.sin(), 0.0, inc.cos()];
    let v = [-inc.sin() + off[0], off[1], inc.cos()];
    let spec = LightSpec {
        point: false,
        at: l,
        intensity: 1.0,
    };
    let m = model::<S>([0.0, 0.0, 1.0, ke], 0.0, &[spec]);
    let got = m
        .shade(&Point3::origin(), &v3(n), &v3(v))
        .expect("shade")
        .to_f64();
    let round = |x: [f64; 3]| -> [f64; 3] { x.map(|c| S::from_f64(c).to_f64()) };
    let kr = S::from_f64(ke).to_f64();
    let want = lobe_reference(round(l), round(v), kr);
    if want >= 1.0e-6 {
        let lim = if S::MANTISSA_DIGITS > 24 {
            1.0e-12
        } else {
            2.0e-4
        };
        let alpha = (-want.ln() / kr.max(1.0)).sqrt() * std::f64::consts::SQRT_2;
        let limit = lim + 16.0 * eps::<S>() * kr * alpha;
        let rel = (got - want).abs() / want;
        prop_assert!(rel <= limit, "rel {rel:e} > {limit:e}");
        let [fraction, raw] = worst;
        fraction.add(rel / limit, (inc, off, ke));
        raw.add(rel, (inc, off, ke));
    } else {
        prop_assert!(
            (0.0..=1.0e-6 * (1.0 + 2.0e-4)).contains(&got),
            "{got} vs {want}"
        );
    }
    Ok(())
}

macro_rules! phong_suite {
    ($m:ident, $S:ty) => {
        mod $m {
            use super::*;

            type S = $S;

            proptest! {
                #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

                #[test]
                fn output_in_bounds(
                    k in material(),
                    ambient in 0.0..1.0f64,
                    lights in prop::collection::vec(light(), 0..4),
                    p in prop::array::uniform3(-1.0..1.0f64),
                    n in dir(),
                    v in dir(),
                ) {
                    bounded::<S>(k, ambient, &lights, p, n, v)?;
                }

                #[test]
                fn monotonic_in_diffuse(
                    k in material(),
                    extra in 0.0..1.0f64,
                    lights in prop::collection::vec(light(), 1..4),
                    n in dir(),
                    v in dir(),
                ) {
                    monotonic_in_kd::<S>(k, extra, &lights, n, v)?;
                }

                #[test]
                fn unlit_side_is_ambient_only(
                    k in material(),
                    ambient in 0.0..1.0f64,
                    n in dir(),
                    ls in prop::array::uniform3(dir()),
                    v in dir(),
                ) {
                    unlit_side::<S>(k, ambient, n, ls, v)?;
                }

                #[test]
                fn reflection_preserves_length_and_normal_component(
                    v in dir(),
                    n in dir(),
                    len in prop_oneof![0.1..10.0f64, Just(0.9)],
                ) {
                    reflection::<S>(v, n, len)?;
                }

                #[test]
                fn no_highlight_from_behind_holds(n in dir(), v in dir(), ke in 0.0..1.0e4f64) {
                    no_highlight_from_behind::<S>(n, v, ke)?;
                }

                #[test]
                fn cheap_path_skips_inactive_terms(
                    k in material(),
                    lights in prop::collection::vec(light(), 1..4),
                    n in dir(),
                    v1 in dir(),
                    v2 in dir(),
                ) {
                    cheap_path::<S>(k, &lights, n, v1, v2)?;
                }

                #[test]
                fn rgb_equals_three_monochrome_evaluations(
                    k in prop::array::uniform3(prop::array::uniform3(0.0..1.0f64)),
                    ke in 0.0..200.0f64,
                    li in prop::array::uniform3(0.0..2.0f64),
                    l in dir(),
                    n in dir(),
                    v in dir(),
                ) {
                    rgb_is_per_channel::<S>(k, ke, li, l, n, v)?;
                }
            }

            /// PHONG-4 over 2·10⁵ deterministic samples with normal lengths 10⁻³…10³, reported.
            #[test]
            fn reflection_worst_reported() {
                let mut worst = [
                    Worst::new(format!("{} PHONG-4 abs(norm(s) - norm(v)) / (eps norm(v))", stringify!($S)), 4.0),
                    Worst::new(format!("{} PHONG-4 abs(s.n - v.n) / (eps norm(v))", stringify!($S)), 4.0),
                ];
                let mut rng = SplitMix64::new(0x7f4a_7c15);
                for _ in 0..200_000 {
                    let mut d = || [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
                    let (v, n) = (d(), d());
                    let len = 10f64.powf(rng.uniform(-3.0, 3.0));
                    let [a, b] = reflection::<S>(v, n, len).expect("reflection");
                    worst[0].add(a, (v, n, len));
                    worst[1].add(b, (v, n, len));
                }
            }

            /// PHONG-3: the angle form of the lobe against the 50-digit sweep (rel ≤ 2e-4 in
            /// f32, 1e-12 in f64 wherever cosᵏ ≥ 1e-6; in [0, 1e-6] elsewhere).
            #[test]
            fn lobe_matches_reference_sweep() {
                let wide = <S as Real>::MANTISSA_DIGITS > 24;
                let limit = if wide { 1.0e-12 } else { 2.0e-4 };
                let mut worst = Worst::new(format!("{} PHONG-3 lobe sweep: max rel err", stringify!($S)), limit);
                for row in rows("sweeps", "LOBE_SWEEP") {
                    let angle = <S as Real>::from_f64(support_optics::num(&row["angle"]));
                    let k = <S as Real>::from_f64(support_optics::num(&row["exponent"]));
                    let r = nums::<2>(&row["lobe"]);
                    let got = specular_lobe_from_angle(angle, k).to_f64();
                    if r[0] >= 1.0e-6 {
                        worst.add(rel_err(got, r), (angle, k));
                    } else {
                        assert!((0.0..=1.0e-6 * (1.0 + limit)).contains(&got), "{got} at {angle}, {k}");
                    }
                }
            }

            /// The vector path near the mirror direction (large exponents), reported as the
            /// worst fraction of its tolerance.
            #[test]
            fn vector_lobe_near_mirror() {
                let mut worst = [
                    Worst::new(format!("{} PHONG-3 vector-path lobe: max rel err / tolerance", stringify!($S)), 1.0),
                    // Reported only: bounded through the tolerance above.
                    Worst::new(format!("{} PHONG-3 vector-path lobe: max rel err", stringify!($S)), f64::INFINITY),
                ];
                let mut rng = SplitMix64::new(0x0b5c_0e4a);
                for _ in 0..20000 {
                    let inc = rng.uniform(0.0, 1.5);
                    let ke = 10f64.powf(rng.uniform(0.0, 6.0));
                    let spread = (4.0 / ke).sqrt();
                    let off = [rng.uniform(-spread, spread), rng.uniform(-spread, spread)];
                    vector_lobe_accuracy::<S>(inc, off, ke, &mut worst).expect("accuracy");
                }
            }

            /// PHONG-2: 10⁶ random configurations (deterministic): no NaN, output in
            /// [0, total light].
            #[test]
            fn million_random_configurations_no_nan() {
                let mut rng = SplitMix64::new(0x9e37_79b9);
                let mut unit = || {
                    let v = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
                    v3::<S>(v)
                };
                let m = PhongMaterial::try_new(0.1 as S, 0.5, 0.4, 1000.0).expect("material");
                let mut count = 0u32;
                let mut lit = 0u32;
                for batch in 0..1000 {
                    let mut model = PhongModel::<S, S, 2>::try_new(m, 1.0).expect("model");
                    model.add_light(Light::try_directional(unit(), 1.0).expect("light")).expect("cap");
                    model.add_light(Light::try_point(Point3::from(unit() * (3.0 as S)), 0.5).expect("light")).expect("cap");
                    let bound = 0.1 + 0.9 * 1.5;
                    for _ in 0..1000 {
                        let (p, n, v) = (Point3::from(unit()), unit(), unit());
                        match model.shade(&p, &n, &v) {
                            Ok(x) => {
                                assert!(!x.is_nan() && x >= 0.1 && x.to_f64() <= bound * (1.0 + 1e-6), "{x} in batch {batch}");
                                lit += u32::from(x > 0.1);
                                count += 1;
                            }
                            Err(e) => panic!("{e:?} in batch {batch}"),
                        }
                    }
                }
                assert_eq!(count, 1_000_000);
                assert!(lit > 100_000, "too few lit samples ({lit}): the sweep would test little");
            }
        }
    };
}

phong_suite!(f32_suite, f32);
phong_suite!(f64_suite, f64);

/// The micromath backend (an explicit opt-in for shading on the firmware, feature `micromath`):
/// its approximate sqrt, ln and exp must not break the robustness rules (no NaN, output in
/// [0, k_a·L_a + Σ (k_d + k_s)·L_i]), and its error against the
/// libm f32 path is measured and printed (max and RMS, in units of the total light).
#[test]
fn micromath_backend_is_robust_and_measured() {
    use obscura_core::math::MicromathF32 as M;
    let mm = |x: f32| M(x);
    let mut rng = SplitMix64::new(0x3c6e_f372);
    let draw = |rng: &mut SplitMix64| {
        [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ]
    };
    let (ka, kd, ks, ke) = (0.1_f32, 0.5, 0.4, 50.0);
    let bound = f64::from(ka) + f64::from(kd + ks) * 1.5;
    let (mut max_err, mut sum_sq, mut count) = (0.0_f64, 0.0_f64, 0u32);
    for _ in 0..200 {
        let (l1, l2) = (draw(&mut rng), draw(&mut rng));
        let lib = model::<f32>(
            [0.1, 0.5, 0.4, 50.0],
            1.0,
            &[
                LightSpec {
                    point: false,
                    at: l1,
                    intensity: 1.0,
                },
                LightSpec {
                    point: false,
                    at: l2,
                    intensity: 0.5,
                },
            ],
        );
        let material = PhongMaterial::try_new(mm(ka), mm(kd), mm(ks), mm(ke)).expect("material");
        let mut fast = PhongModel::<M, M, 4>::try_new(material, mm(1.0)).expect("model");
        for (l, i) in [(l1, 1.0), (l2, 0.5)] {
            let d = Vector3::new(mm(l[0] as f32), mm(l[1] as f32), mm(l[2] as f32));
            fast.add_light(Light::try_directional(d, mm(i)).expect("light"))
                .expect("capacity");
        }
        for _ in 0..500 {
            let (n, v) = (draw(&mut rng), draw(&mut rng));
            let to_m =
                |x: [f64; 3]| Vector3::new(mm(x[0] as f32), mm(x[1] as f32), mm(x[2] as f32));
            let got = fast
                .shade(&Point3::origin(), &to_m(n), &to_m(v))
                .expect("shade")
                .0;
            let want = lib.shade(&Point3::origin(), &v3(n), &v3(v)).expect("shade");
            assert!(
                !got.is_nan() && got >= 0.0 && f64::from(got) <= bound * (1.0 + 1e-6),
                "{got}"
            );
            let e = f64::from((got - want).abs()) / 1.5;
            max_err = max_err.max(e);
            sum_sq += e * e;
            count += 1;
        }
    }
    println!(
        "MicromathF32 Phong vs libm f32 ({count} samples): max err {max_err:.3e}, RMS {:.3e} (of the total light)",
        (sum_sq / f64::from(count)).sqrt()
    );
}
