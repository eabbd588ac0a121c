//! Target `homography`: the normalised DLT `fit::homography2` (and `fit::homography2_from_4`),
//! in f32 and f64.
//!
//! Decoded: two point counts (usually equal, 0…40), the source points (adversarial, ordinary,
//! repeated, collinear, or a well-spread grid with jitter), and the destinations (adversarial, or
//! the exact image of the sources under a decoded homography: the identity plus terms up to 0.3
//! with a perspective row up to 10⁻², or an adversarial matrix).
//!
//! Contract asserted (the docs of `fit::homography2`):
//! - errors in order: `LengthMismatch` exactly when the lengths differ, else `TooFewPoints`
//!   exactly below 4, else `NotFinite` exactly for a non-finite coordinate, else only
//!   `NotFinite`, `Degenerate`, `NotConverged`;
//! - `Ok`: a finite matrix of Frobenius norm 1 ± 16ε, σ₈/σ₁ ∈ (0, 1], σ₉/σ₁ ∈ [0, 1], residuals
//!   counting every correspondence with 0 ≤ rms ≤ max·(1 + 8ε) and no NaN;
//! - round trip: for the exact image of a well-spread grid under a well-conditioned homography
//!   the fit is `Ok` and reproduces the destinations to 1e-9 (f64) / 2e-2 (f32) pixels on a
//!   board of ±10 units (the doc example asks 1e-12 in f64 on a 10-unit board);
//! - `homography2_from_4` equals `homography2` on four correspondences.

use obscura_core::fit::{homography2, homography2_from_4};
use obscura_core::linalg::{Matrix3, Point2};
use obscura_core::{Error, Real, Transform2};

use crate::{FuzzReal, Input, allowed, finite};

fn apply<S: Real>(h: &Matrix3<S>, p: &Point2<S>) -> Point2<S> {
    let w = h[(2, 0)] * p.x + h[(2, 1)] * p.y + h[(2, 2)];
    Point2::new(
        (h[(0, 0)] * p.x + h[(0, 1)] * p.y + h[(0, 2)]) / w,
        (h[(1, 0)] * p.x + h[(1, 1)] * p.y + h[(1, 2)]) / w,
    )
}

/// Decodes one input and checks the contract.
pub fn run<S: FuzzReal>(data: &[u8]) {
    let mut inp = Input::new(data);
    let n = usize::from(inp.byte() % 41);
    let m = if inp.byte() % 16 == 0 {
        usize::from(inp.byte() % 41)
    } else {
        n
    };
    let src_mode = inp.byte() % 6;
    let base = Point2::new(inp.scalar::<S>(), inp.scalar::<S>());
    let dir = Point2::new(inp.range::<S>(-3.0, 3.0), inp.range::<S>(-3.0, 3.0));
    let mut well_spread = false;
    let src: Vec<Point2<S>> = (0..n)
        .map(|i| match src_mode {
            0 => Point2::new(inp.scalar(), inp.scalar()),
            1 => base,
            2 => {
                let t = S::from_f64(i as f64);
                Point2::new(base.x + t * dir.x, base.y + t * dir.y)
            }
            3 => Point2::new(inp.range(-10.0, 10.0), inp.range(-10.0, 10.0)),
            _ => {
                // A 4×k grid on [−10, 10]² with jitter below a tenth of its spacing.
                well_spread = true;
                let (gx, gy) = ((i % 4) as f64, (i / 4) as f64);
                let jx = inp.range::<f64>(-0.5, 0.5);
                let jy = inp.range::<f64>(-0.5, 0.5);
                Point2::new(
                    S::from_f64(-10.0 + 6.0 * gx + jx),
                    S::from_f64(-10.0 + 2.0 * gy + jy),
                )
            }
        })
        .collect();
    // Rows of the grid: collinear when every point is on one row.
    well_spread &= n >= 8 && m == n;
    let h_mode = inp.byte() % 4;
    let h: Matrix3<S> = if h_mode == 0 {
        Matrix3::from_fn(|_, _| inp.scalar())
    } else {
        let mut h = Matrix3::identity();
        for r in 0..2 {
            for c in 0..3 {
                h[(r, c)] += inp.range(-0.3, 0.3);
            }
        }
        h[(2, 0)] = inp.range(-1e-2, 1e-2);
        h[(2, 1)] = inp.range(-1e-2, 1e-2);
        h
    };
    let exact = inp.byte() % 4 != 0;
    let dst: Vec<Point2<S>> = (0..m)
        .map(|i| match src.get(i) {
            Some(p) if exact => apply(&h, p),
            _ => Point2::new(inp.scalar(), inp.scalar()),
        })
        .collect();

    let r = homography2(&src, &dst);
    let bad = |p: &Point2<S>| !(p.x.is_finite() && p.y.is_finite());
    let first = if n != m {
        Some(Error::LengthMismatch)
    } else if n < 4 {
        Some(Error::TooFewPoints)
    } else if src.iter().any(bad) || dst.iter().any(bad) {
        Some(Error::NotFinite)
    } else {
        None
    };
    match first {
        Some(e) => assert_eq!(
            r.as_ref().err(),
            Some(&e),
            "homography2: expected {e:?}, got {r:?}"
        ),
        None => allowed(
            "homography2",
            &r,
            &[Error::NotFinite, Error::Degenerate, Error::NotConverged],
        ),
    }
    let eps = S::EPSILON.to_f64();
    if let Ok(f) = &r {
        let hm = f.transform.matrix();
        finite("homography2", hm.as_slice());
        let frob = hm
            .iter()
            .map(|x: &S| x.to_f64().powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((frob - 1.0).abs() <= 16.0 * eps, "‖H‖_F = {frob}");
        let ic = f.inverse_condition;
        assert!(
            ic.is_finite() && ic > S::ZERO && ic <= S::ONE,
            "inverse_condition {ic:?}"
        );
        let rr = f.residual_ratio;
        assert!(
            rr.is_finite() && rr >= S::ZERO && rr <= S::ONE,
            "residual_ratio {rr:?}"
        );
        let res = f.residuals;
        assert_eq!(res.count, n);
        assert!(
            !res.rms.is_nan() && !res.max.is_nan(),
            "NaN residuals {res:?}"
        );
        assert!(
            res.rms >= S::ZERO && res.rms <= res.max * (S::ONE + S::from_f64(8.0) * S::EPSILON),
            "{res:?}"
        );
    }
    if well_spread && exact && h_mode != 0 {
        let lim = if S::MANTISSA_DIGITS > 24 { 1e-9 } else { 2e-2 };
        match &r {
            Ok(f) => assert!(
                f.residuals.max.to_f64() <= lim,
                "exact well-spread data: residual {:?} > {lim:e} (H = {h:?})",
                f.residuals
            ),
            Err(e) => panic!("exact well-spread data rejected: {e:?} (H = {h:?}, src = {src:?})"),
        }
    }
    if let (Ok(s4), Ok(d4)) = (
        <[Point2<S>; 4]>::try_from(&src[..]),
        <[Point2<S>; 4]>::try_from(&dst[..]),
    ) {
        assert_eq!(
            homography2_from_4(&s4, &d4),
            r,
            "homography2_from_4 differs from homography2"
        );
    }
}
