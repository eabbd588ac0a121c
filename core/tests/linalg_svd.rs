//! The Jacobi SVD against independent facts (hard-cases HOMOG-1 "SVD backend check"), including
//! rank-deficient input, which must converge.

use obscura_core::linalg::qr::GivensQr;
use obscura_core::linalg::svd::svd_jacobi;
use obscura_core::linalg::{SMatrix, norm};
use obscura_core::random::SplitMix64;

fn random<const N: usize>(rng: &mut SplitMix64) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|_, _| rng.uniform(-1.0, 1.0))
}

#[test]
fn rank_deficient_input_converges_with_a_zero_singular_value() {
    // Two rows of a 3-column system: rank 2, the case that used to run to the sweep cap.
    let mut qr = GivensQr::<f64, 3>::new();
    qr.push_row([1.0, 2.0, 3.0]);
    qr.push_row([-0.5, 0.25, 4.0]);
    let svd = svd_jacobi(qr.r());
    assert!(svd.converged);
    assert!(
        svd.singular_values[2] <= 1e-15 * svd.singular_values[0],
        "{:?}",
        svd.singular_values
    );
    // The null vector is orthogonal to both rows.
    let n = svd.null_vector();
    assert!((n[0] + 2.0 * n[1] + 3.0 * n[2]).abs() < 1e-14);
    assert!((-0.5 * n[0] + 0.25 * n[1] + 4.0 * n[2]).abs() < 1e-14);
}

#[test]
fn all_ones_matrices_have_sigma1_sqrt_lk() {
    // σ₁ of the all-ones N×N matrix is N, the others 0 (nalgebra #1172 got this wrong).
    fn check<const N: usize>() {
        let svd = svd_jacobi(&SMatrix::<f64, N, N>::repeat(1.0));
        assert!(svd.converged, "N = {N}");
        assert!(
            (svd.singular_values[0] - N as f64).abs() <= 1e-13 * N as f64,
            "N = {N}: {:?}",
            svd.singular_values
        );
        for s in &svd.singular_values[1..] {
            assert!(*s <= 1e-13 * N as f64, "N = {N}: {:?}", svd.singular_values);
        }
    }
    check::<2>();
    check::<3>();
    check::<9>();
    check::<16>();
}

#[test]
fn random_matrices_reconstruct_and_preserve_the_frobenius_norm() {
    let mut rng = SplitMix64::new(7);
    for _ in 0..200 {
        let a = random::<9>(&mut rng);
        let svd = svd_jacobi(&a);
        assert!(svd.converged);
        // Σσᵢ² = ‖A‖_F²
        let sum2: f64 = svd.singular_values.iter().map(|s| s * s).sum();
        let f2 = norm(&a).powi(2);
        assert!((sum2 - f2).abs() <= 1e-12 * f2);
        // V orthonormal; the columns of A·V are orthogonal with norms σᵢ (so A = UΣVᵀ).
        let v = svd.v;
        assert!(norm(&(v.transpose() * v - SMatrix::<f64, 9, 9>::identity())) <= 1e-13);
        let av = a * v;
        for i in 0..9 {
            let ci = av.column(i);
            assert!(
                (ci.dot(&ci).sqrt() - svd.singular_values[i]).abs()
                    <= 1e-13 * svd.singular_values[0]
            );
            for j in (i + 1)..9 {
                assert!(ci.dot(&av.column(j)).abs() <= 1e-13 * svd.singular_values[0].powi(2));
            }
        }
        // Descending order.
        assert!(svd.singular_values.windows(2).all(|w| w[0] >= w[1]));
    }
}

#[test]
fn scaling_changes_only_the_singular_values() {
    let mut rng = SplitMix64::new(11);
    let a = random::<4>(&mut rng);
    let base = svd_jacobi(&a);
    for scale in [1e-150, 1e-20, 1e20, 1e150] {
        let s = svd_jacobi(&(a * scale));
        for (x, y) in s.singular_values.iter().zip(&base.singular_values) {
            assert!((x / scale - y).abs() <= 1e-13 * base.singular_values[0]);
        }
    }
}

#[test]
fn non_finite_input_terminates_without_claiming_convergence() {
    let mut a = SMatrix::<f64, 3, 3>::identity();
    a[(1, 2)] = f64::NAN;
    let svd = svd_jacobi(&a);
    assert!(!svd.converged);
    assert!(svd.singular_values.iter().all(|s| s.is_nan()));
    let zero = svd_jacobi(&SMatrix::<f64, 3, 3>::zeros());
    assert!(zero.converged && zero.singular_values == [0.0; 3]);
}
