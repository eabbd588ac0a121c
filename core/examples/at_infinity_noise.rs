//! Measures how far from zero a fitted homography's w̃ is on its exact vanishing line, in units
//! of ε·‖h₃‖₁‖x̃‖∞: the data behind `AT_INFINITY_FACTOR` (docs/hard-cases.md HOMOG-3).
//! `cargo run --release -p obscura-core --example at_infinity_noise`
use obscura_core::fit::homography2;
use obscura_core::linalg::Point2;
use obscura_core::random::SplitMix64;
use obscura_core::{Real, Transform2};

fn ratios<S: Real>(rng: &mut SplitMix64, trials: usize) -> Vec<f64> {
    let mut out = Vec::new();
    for _ in 0..trials {
        let mut m = [0.0f64; 9];
        for v in &mut m {
            *v = rng.uniform(-1.0, 1.0);
        }
        m[8] = 0.0; // h33 = 0: the origin is on the vanishing line.
        if m[6].hypot(m[7]) < 0.2 {
            continue; // a vanishing line nearly at infinity: few points with |w| ≥ 0.3 in view.
        }
        let n = 6 + (rng.next_u64() % 30) as usize;
        let (mut src, mut dst) = (Vec::new(), Vec::new());
        let mut attempts = 0;
        while src.len() < n && attempts < 10_000 {
            attempts += 1;
            let (x, y) = (rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
            let w = m[6] * x + m[7] * y;
            if w.abs() < 0.3 {
                continue;
            }
            let (u, v) = (
                (m[0] * x + m[1] * y + m[2]) / w,
                (m[3] * x + m[4] * y + m[5]) / w,
            );
            src.push(Point2::new(S::from_f64(x), S::from_f64(y)));
            dst.push(Point2::new(S::from_f64(u), S::from_f64(v)));
        }
        if src.len() < n {
            continue;
        }
        let Ok(fit) = homography2(&src, &dst) else {
            continue;
        };
        let f = fit.transform.matrix();
        // Points on the exact vanishing line m6·x + m7·y = 0: t·(−m7, m6).
        for k in -3..=3 {
            let t = k as f64;
            let (x, y) = (S::from_f64(-m[7] * t), S::from_f64(m[6] * t));
            let xt = [x, y, S::ONE];
            let w = (0..3).fold(0.0, |s, j| s + f[(2, j)].to_f64() * xt[j].to_f64());
            let row = (0..3).fold(0.0, |s, j| s + f[(2, j)].to_f64().abs());
            let xn = xt.iter().fold(0.0f64, |a, v| a.max(v.to_f64().abs()));
            out.push(w.abs() / (S::EPSILON.to_f64() * row * xn));
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

fn main() {
    let mut rng = SplitMix64::new(0x1e16);
    for (name, r) in [
        ("f64", ratios::<f64>(&mut rng, 2000)),
        ("f32", ratios::<f32>(&mut rng, 2000)),
    ] {
        let q = |p: f64| r[((r.len() - 1) as f64 * p) as usize];
        println!(
            "{name}: n={} median {:.2} p90 {:.2} p99 {:.2} p99.9 {:.2} max {:.2} (units of ε‖h3‖₁‖x̃‖∞)",
            r.len(),
            q(0.5),
            q(0.9),
            q(0.99),
            q(0.999),
            r[r.len() - 1]
        );
    }
}
