//! Target `lines`: the join of two 2D points, the meet of two 2D lines (accurate and plain
//! kernels), the line through two 3D points, the meet of two planes and of a line with a
//! plane, in f32 and f64.
//!
//! Decoded: homogeneous coordinates, each set either adversarial, ordinary, ordinary scaled by
//! one power of two (huge or tiny with ordinary ratios), small integers (exact coincidences and
//! parallels), or the second equal to the first up to a factor and a one-ulp nudge.
//!
//! Contract asserted (the docs of `Homog2::join`, `Line2::meet`, `Line2::meet_plain`,
//! `Line3::through`, `Plane3::meet`, `Line3::meet_plane`):
//! - only `NotFinite`, `ZeroVector`, `Degenerate`; `NotFinite` for any non-finite input (or
//!   `ZeroVector` when the other input is zero) and `ZeroVector` for an all-zero finite input;
//! - `Ok` values are finite and non-zero; a join contains both points and a meet lies on both
//!   lines within 64ε (relative), and the same for the line through two 3D points;
//! - `join_conditioned` and `meet_conditioned` return the same value as `join` and `meet`.

use obscura_core::{Error, Homog2, Homog3, Line2, Line3, Plane3};

use crate::{FuzzReal, Input, allowed, finite};

/// `N` coordinates: adversarial, ordinary, scaled, or small integers.
fn coords<S: FuzzReal, const N: usize>(inp: &mut Input<'_>) -> [S; N] {
    match inp.byte() % 5 {
        0 => core::array::from_fn(|_| inp.scalar()),
        1 => {
            let k = S::from_f64(2f64.powi(i32::from(inp.byte() as i8) * 8));
            core::array::from_fn(|_| inp.range::<S>(-10.0, 10.0) * k)
        }
        2 => core::array::from_fn(|_| S::from_f64(f64::from(inp.byte() % 7) - 3.0)),
        _ => core::array::from_fn(|_| inp.range(-10.0, 10.0)),
    }
}

/// A second set: independent, or a multiple of the first with one entry nudged by an ulp.
fn second<S: FuzzReal, const N: usize>(inp: &mut Input<'_>, a: &[S; N]) -> [S; N] {
    match inp.byte() % 4 {
        0 => {
            let k = S::from_f64(f64::from(inp.byte() % 5) - 2.0);
            let mut b = a.map(|x| x * k);
            let i = usize::from(inp.byte()) % N;
            b[i] = b[i] + b[i].abs() * S::EPSILON * S::from_f64(f64::from(inp.byte() % 3));
            b
        }
        _ => coords(inp),
    }
}

fn tol<S: FuzzReal>() -> S {
    S::from_f64(64.0) * S::EPSILON
}

fn classify<S: FuzzReal, T: core::fmt::Debug>(what: &str, r: &Result<T, Error>, inputs: &[&[S]]) {
    allowed(
        what,
        r,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    let zero = inputs.iter().any(|v| v.iter().all(|x| *x == S::ZERO));
    if inputs.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
        // Which of the two is reported when one input is non-finite and the other zero is not
        // documented.
        let e = r.as_ref().err();
        assert!(
            e == Some(&Error::NotFinite) || (zero && e == Some(&Error::ZeroVector)),
            "{what}: non-finite input gave {r:?}"
        );
    } else if zero {
        assert_eq!(
            r.as_ref().err(),
            Some(&Error::ZeroVector),
            "{what}: zero input gave {r:?}"
        );
    }
}

fn nonzero_finite<S: FuzzReal>(what: &str, v: &[S]) {
    finite(what, v);
    assert!(v.iter().any(|x| *x != S::ZERO), "{what}: zero result");
}

/// Decodes one input and checks the contract.
pub fn run<S: FuzzReal>(data: &[u8]) {
    let mut inp = Input::new(data);

    let pa: [S; 3] = coords(&mut inp);
    let qa = second(&mut inp, &pa);
    let (p, q) = (
        Homog2::new(pa[0], pa[1], pa[2]),
        Homog2::new(qa[0], qa[1], qa[2]),
    );
    let j = p.join(&q);
    classify("Homog2::join", &j, &[&pa, &qa]);
    if let Ok(l) = &j {
        nonzero_finite("join", l.coords.as_slice());
        assert!(
            l.contains(&p, tol()) && l.contains(&q, tol()),
            "join {l:?} misses {p:?} or {q:?}"
        );
    }
    assert_eq!(
        p.join_conditioned(&q).map(|c| c.value),
        j,
        "join_conditioned differs"
    );

    let la: [S; 3] = coords(&mut inp);
    let ma = second(&mut inp, &la);
    let (l, m) = (
        Line2::new(la[0], la[1], la[2]),
        Line2::new(ma[0], ma[1], ma[2]),
    );
    let x = l.meet(&m);
    classify("Line2::meet", &x, &[&la, &ma]);
    if let Ok(x) = &x {
        nonzero_finite("meet", x.coords.as_slice());
        assert!(
            l.contains(x, tol()) && m.contains(x, tol()),
            "meet {x:?} not on {l:?} and {m:?}"
        );
    }
    assert_eq!(
        l.meet_conditioned(&m).map(|c| c.value),
        x,
        "meet_conditioned differs"
    );
    let xp = l.meet_plain(&m);
    classify("Line2::meet_plain", &xp, &[&la, &ma]);
    if let Ok(x) = &xp {
        nonzero_finite("meet_plain", x.coords.as_slice());
    }

    let aa: [S; 4] = coords(&mut inp);
    let ba = second(&mut inp, &aa);
    let (a, b) = (
        Homog3::new(aa[0], aa[1], aa[2], aa[3]),
        Homog3::new(ba[0], ba[1], ba[2], ba[3]),
    );
    let line = Line3::through(&a, &b);
    classify("Line3::through", &line, &[&aa, &ba]);
    if let Ok(ln) = &line {
        finite("through direction", ln.direction.as_slice());
        finite("through moment", ln.moment.as_slice());
        assert!(
            ln.contains(&a, tol()) && ln.contains(&b, tol()),
            "line through {a:?}, {b:?} misses one"
        );
    }

    let ea: [S; 4] = coords(&mut inp);
    let fa = second(&mut inp, &ea);
    let (e, f) = (
        Plane3::new(ea[0], ea[1], ea[2], ea[3]),
        Plane3::new(fa[0], fa[1], fa[2], fa[3]),
    );
    let pm = e.meet(&f);
    classify("Plane3::meet", &pm, &[&ea, &fa]);
    if let Ok(ln) = &pm {
        finite("meet direction", ln.direction.as_slice());
        finite("meet moment", ln.moment.as_slice());
    }
    if let Ok(ln) = &line {
        let r = ln.meet_plane(&e);
        allowed(
            "Line3::meet_plane",
            &r,
            &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
        );
        if ea.iter().any(|x| !x.is_finite()) {
            assert_eq!(r.as_ref().err(), Some(&Error::NotFinite));
        }
        if let Ok(x) = &r {
            nonzero_finite("meet_plane", x.coords.as_slice());
        }
    }
}
