//! `fit::homography2` on the HOMOG-1 board of the shared checks with 0.1 px Gaussian noise on the
//! images: the error statistics match the theory, in f32 and f64.

use obscura_checks::homog_fit::data;
use obscura_core::fit;
use obscura_core::linalg::{Matrix3, Point2, Vector3};
use obscura_core::{Real, Transform2};

/// The point (x, y) in `S`.
fn pt<S: Real>(x: f64, y: f64) -> Point2<S> {
    Point2::new(S::from_f64(x), S::from_f64(y))
}

/// A matrix widened to f64.
fn m64<S: Real>(m: &Matrix3<S>) -> Matrix3<f64> {
    m.map(|x| x.to_f64())
}

/// H·(x, y, 1) dehomogenised, in f64.
fn apply64(m: &Matrix3<f64>, p: &Point2<f64>) -> Point2<f64> {
    let v = m * Vector3::new(p.x, p.y, 1.0);
    Point2::new(v.x / v.z, v.y / v.z)
}

/// HOMOG-1 with 0.1 px Gaussian noise on the 54 board images: the error of the estimate
/// against the true map, RMS over the board, is ≈ σ·√(2·8/108) ≈ 0.038 px (hard-cases measured
/// 0.037), the same in f32 and f64; the residual RMS is ≈ σ·√(2·100/108) ≈ 0.136 px.
fn noisy_board<S: Real>() -> (f64, f64) {
    let h = Matrix3::from_row_slice(&data::BOARD_H_TRUE);
    let mut rng = obscura_core::random::SplitMix64::new(0x0b0a_2d00);
    let mut gauss = || {
        // Box–Muller from two uniforms in (0, 1].
        let (u1, u2) = (1.0 - rng.next_f64(), rng.next_f64());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let (mut err2, mut res2, mut count) = (0.0, 0.0, 0.0);
    for _ in 0..40 {
        let src: Vec<Point2<S>> = data::BOARD_SRC
            .iter()
            .map(|&[x, y]| pt::<S>(x, y))
            .collect();
        let dst: Vec<Point2<S>> = data::BOARD_DST
            .iter()
            .map(|&[x, y]| pt::<S>(x + 0.1 * gauss(), y + 0.1 * gauss()))
            .collect();
        let f = fit::homography2(&src, &dst).unwrap();
        let m = m64(&f.transform.matrix());
        for &[x, y] in &data::BOARD_SRC {
            let p = Point2::new(x, y);
            err2 += (apply64(&m, &p) - apply64(&h, &p)).norm_squared();
            count += 1.0;
        }
        res2 += f.residuals.rms.to_f64().powi(2) * 54.0;
    }
    ((err2 / count).sqrt(), (res2 / count).sqrt())
}

#[test]
fn noisy_board_matches_the_statistics() {
    let (e64, r64) = noisy_board::<f64>();
    let (e32, r32) = noisy_board::<f32>();
    eprintln!(
        "estimate error RMS: f64 {e64:.5} f32 {e32:.5}; residual RMS: f64 {r64:.5} f32 {r32:.5}"
    );
    for (e, r) in [(e64, r64), (e32, r32)] {
        assert!((0.030..0.046).contains(&e), "estimate error {e}");
        assert!((0.125..0.147).contains(&r), "residual rms {r}");
    }
    // f32 differs from f64 only at its coordinate floor (ulp(3900) = 2.4e-4 px).
    assert!(
        (e32 - e64).abs() < 1e-3 && (r32 - r64).abs() < 1e-3,
        "{e32} {e64} {r32} {r64}"
    );
}
