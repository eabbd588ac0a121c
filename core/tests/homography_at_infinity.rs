//! Points at infinity after rounding (hard-cases HOMOG-3).
//!
//! A homography whose exact h₃₃ is 0 sends the origin (and its whole vanishing line) to infinity.
//! Fitted to data, the same homography has h₃₃ ≈ 1e-16 of rounding noise instead of 0; mapping
//! a point of the vanishing line then gives w̃ of that noise and a "point" at ~1e16 that carries no
//! information. `Homography2::try_apply_point` must report such a point at infinity, judged
//! relative to the rounding of its operands (|w̃| ≤ 64ε·‖h₃‖₁‖x̃‖∞), while points merely close
//! to the vanishing line, and the far meet of two near-parallel lines, keep their coordinates.
//!
//! References: the exact homography below, evaluated in closed form.

use obscura_core::fit::homography2;
use obscura_core::linalg::{Matrix3, Point2};
use obscura_core::{Error, Homography2, Line2, Transform2};

/// H = [[1, 0, 1], [0, 1, 0], [1, 0, 0]] (det −1): (x, y) ↦ ((x + 1)/x, y/x). Its vanishing
/// line is x = 0, and h₃₃ = 0 exactly.
fn exact() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0)
}

/// The exact image of (x, y) for x ≠ 0.
fn exact_image(x: f64, y: f64) -> Point2<f64> {
    Point2::new((x + 1.0) / x, y / x)
}

/// The homography fitted by the DLT to a grid of correspondences of [`exact`] on 1 ≤ x ≤ 5.
fn fitted() -> Homography2<f64> {
    let src: Vec<Point2<f64>> = (0..5)
        .flat_map(|i| (0..5).map(move |j| Point2::new(1.0 + f64::from(i), -2.0 + f64::from(j))))
        .collect();
    let dst: Vec<Point2<f64>> = src.iter().map(|p| exact_image(p.x, p.y)).collect();
    homography2(&src, &dst)
        .expect("a well-spread grid")
        .transform
}

/// The plain dot product w̃ = h₃·(x, y, 1), as a naive dehomogenisation computes it.
fn naive_w(h: &Homography2<f64>, p: Point2<f64>) -> f64 {
    let m = h.matrix();
    m[(2, 0)] * p.x + m[(2, 1)] * p.y + m[(2, 2)]
}

#[test]
fn fitted_homography_sends_its_vanishing_line_to_infinity() {
    let h = fitted();
    let on_line: Vec<Point2<f64>> = (-4..=4).map(|k| Point2::new(0.0, f64::from(k))).collect();
    // The test can fail: the fitted w̃ is not exactly zero on the vanishing line, so the old
    // test (w̃ == 0) returned a point for these.
    assert!(
        on_line.iter().any(|&p| naive_w(&h, p) != 0.0),
        "the fit happens to be exact; the test needs a rounded h33"
    );
    for p in on_line {
        assert_eq!(
            h.try_apply_point(&p),
            Err(Error::AtInfinity),
            "({}, {}) is on the vanishing line (w̃ = {:e})",
            p.x,
            p.y,
            naive_w(&h, p)
        );
    }
}

#[test]
fn points_near_the_vanishing_line_keep_their_coordinates() {
    let h = fitted();
    // x = 1e-9: the image is ~1e9 from the origin, w̃ ≈ 1e-9·|h₃₁| ≫ 64ε·‖h₃‖₁‖x̃‖∞. The fitted
    // matrix carries ~1e-15 relative noise, amplified by Σ|h₃ⱼx̃ⱼ|/|w̃| ≈ 1e-16/1e-9; 1e-5 is a
    // wide margin.
    for &(x, y) in &[(1e-9, 0.5), (-1e-9, 2.0), (1e-6, -3.0), (0.5, 0.5)] {
        let got = h
            .try_apply_point(&Point2::new(x, y))
            .expect("a finite image");
        let want = exact_image(x, y);
        let rel = ((got.x - want.x).powi(2) + (got.y - want.y).powi(2)).sqrt()
            / (want.x.powi(2) + want.y.powi(2)).sqrt();
        assert!(
            rel < 1e-5,
            "({x}, {y}): {got:?} vs {want:?} (relative {rel:e})"
        );
    }
}

#[test]
fn exact_homography_judges_at_the_rounding_level_of_the_point() {
    let h = Homography2::try_from_matrix(&exact()).unwrap();
    assert_eq!(h.try_apply_point(&Point2::origin()), Err(Error::AtInfinity));
    // The stored matrix is the unit-norm multiple of `exact()`, |h₃₁| = 1/√3, ‖h₃‖₁ = 1/√3; at
    // x̃ = (x, 0, 1), w̃ = x/√3 and the line is 64ε·(1/√3)·1: x = 64ε is the edge.
    for x in [1e-300, 1e-100, f64::EPSILON, 63.0 * f64::EPSILON] {
        assert_eq!(
            h.try_apply_point(&Point2::new(x, 0.0)),
            Err(Error::AtInfinity),
            "x = {x:e}"
        );
    }
    for x in [65.0 * f64::EPSILON, 1e-12, -1e-6, 1.0] {
        let p = h
            .try_apply_point(&Point2::new(x, 0.0))
            .expect("off the line");
        assert!(
            (p.x * x - (x + 1.0)).abs() <= 4.0 * f64::EPSILON * (x + 1.0).abs(),
            "x = {x:e}"
        );
    }
}

#[test]
fn near_parallel_lines_still_meet_at_their_far_point() {
    // y = 0 and y = 1e-12·x + 1 meet at x = −1e12.
    for slope in [1e-6, 1e-12, 1e-15] {
        let a = Line2::new(0.0_f64, 1.0, 0.0);
        let b = Line2::new(-slope, 1.0, -1.0);
        let p = a
            .meet(&b)
            .unwrap()
            .try_to_point()
            .expect("a far but finite meet");
        let want = -1.0 / slope;
        assert!(
            (p.x - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
            "{p:?} vs {want}"
        );
        assert!(p.y.abs() <= f64::EPSILON);
    }
}

#[test]
fn f32_fitted_homography_agrees() {
    let src: Vec<Point2<f32>> = (0..5)
        .flat_map(|i| (0..5).map(move |j| Point2::new(1.0 + i as f32, -2.0 + j as f32)))
        .collect();
    let dst: Vec<Point2<f32>> = src
        .iter()
        .map(|p| Point2::new((p.x + 1.0) / p.x, p.y / p.x))
        .collect();
    let h = homography2(&src, &dst)
        .expect("a well-spread grid")
        .transform;
    for k in -4..=4 {
        assert_eq!(
            h.try_apply_point(&Point2::new(0.0, k as f32)),
            Err(Error::AtInfinity)
        );
    }
    // x = 1e-2: w̃ ≈ 1e-2·|h₃₁|, the fit's noise of ~10ε‖h₃‖ is amplified by 1/x to ≈ 1e-4.
    let p = h.try_apply_point(&Point2::new(1e-2, 0.0)).unwrap();
    assert!((p.x - 101.0).abs() / 101.0 < 1e-3, "{p:?}");
}
