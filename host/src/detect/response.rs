//! The saddle-point response: the negated Hessian determinant of the smoothed image.
//!
//! On a smoothed image `S` the Hessian `H = [[Sxx, Sxy], [Sxy, Syy]]` is estimated with the
//! 3×3 finite differences `Sxx = S(x+1) − 2S(x) + S(x−1)`, `Sxy = ¼[S(x+1,y+1) − S(x−1,y+1) −
//! S(x+1,y−1) + S(x−1,y−1)]`. The response is
//!
//! ```text
//! ρ = Sxy² − Sxx·Syy = −det H
//! ```
//!
//! It is positive at saddle points (an X-junction of a checkerboard, whatever the angle between
//! its two edges), ≈ 0 along straight edges and negative on blobs; it is rotation invariant and
//! scales with the square of the local contrast. Border pixels get 0.

/// Computes ρ for the `w × h` smoothed image `s` into `out` (resized to `w·h`) and returns the
/// largest value (0 for images smaller than 3×3).
pub(crate) fn saddle_response(s: &[f32], w: usize, h: usize, out: &mut Vec<f32>) -> f32 {
    out.resize(w * h, 0.0);
    if w < 3 || h < 3 || s.len() != w * h {
        out.fill(0.0);
        return 0.0;
    }
    // Interior pixels are overwritten below; the one-pixel border is 0.
    for y in [0, h - 1] {
        if let Some(row) = out.get_mut(y * w..(y + 1) * w) {
            row.fill(0.0);
        }
    }
    for y in 1..h - 1 {
        for x in [y * w, y * w + w - 1] {
            if let Some(v) = out.get_mut(x) {
                *v = 0.0;
            }
        }
    }
    let mut max = 0.0f32;
    let n = w - 2;
    for y in 1..h - 1 {
        let (Some(up), Some(mid), Some(down), Some(o)) = (
            s.get((y - 1) * w..y * w),
            s.get(y * w..(y + 1) * w),
            s.get((y + 1) * w..(y + 2) * w),
            out.get_mut(y * w + 1..y * w + 1 + n),
        ) else {
            return max;
        };
        // Shifted rows of equal length n: −1, 0, +1 columns.
        let (Some(ul), Some(uc), Some(ur)) = (up.get(..n), up.get(1..=n), up.get(2..)) else {
            return max;
        };
        let (Some(ml), Some(mc), Some(mr)) = (mid.get(..n), mid.get(1..=n), mid.get(2..)) else {
            return max;
        };
        let (Some(dl), Some(dc), Some(dr)) = (down.get(..n), down.get(1..=n), down.get(2..)) else {
            return max;
        };
        for i in 0..n
            .min(o.len())
            .min(ul.len())
            .min(uc.len())
            .min(ur.len())
            .min(ml.len())
            .min(mc.len())
            .min(mr.len())
            .min(dl.len())
            .min(dc.len())
            .min(dr.len())
        {
            let sxx = ml[i] - 2.0 * mc[i] + mr[i];
            let syy = uc[i] - 2.0 * mc[i] + dc[i];
            let sxy = 0.25 * (dr[i] - dl[i] - ur[i] + ul[i]);
            o[i] = sxy * sxy - sxx * syy;
        }
    }
    // Lane-wise maximum (vectorises; a NaN-free input gives NaN-free responses).
    let mut lanes = [0.0f32; 8];
    let mut chunks = out.chunks_exact(8);
    for ch in &mut chunks {
        for (m, &v) in lanes.iter_mut().zip(ch) {
            *m = if v > *m { v } else { *m };
        }
    }
    for &v in chunks.remainder() {
        max = if v > max { v } else { max };
    }
    for &m in &lanes {
        max = if m > max { m } else { max };
    }
    max
}

/// The Hessian `(Sxx, Sxy, Syy)` of the smoothed image at an interior pixel (zeros elsewhere).
#[must_use]
pub(crate) fn hessian_at(s: &[f32], w: usize, h: usize, x: usize, y: usize) -> [f32; 3] {
    if x == 0 || y == 0 || x + 1 >= w || y + 1 >= h || s.len() != w * h {
        return [0.0; 3];
    }
    let at = |xx: usize, yy: usize| s.get(yy * w + xx).copied().unwrap_or(0.0);
    let c = at(x, y);
    let sxx = at(x + 1, y) - 2.0 * c + at(x - 1, y);
    let syy = at(x, y + 1) - 2.0 * c + at(x, y - 1);
    let sxy = 0.25 * (at(x + 1, y + 1) - at(x - 1, y + 1) - at(x + 1, y - 1) + at(x - 1, y - 1));
    [sxx, sxy, syy]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saddle_is_positive_edge_is_zero() {
        let (w, h) = (9, 9);
        // A saddle x·y centred at (4, 4) and an edge (linear in x).
        let saddle: Vec<f32> = (0..w * h)
            .map(|i| ((i % w) as f32 - 4.0) * ((i / w) as f32 - 4.0))
            .collect();
        let mut r = Vec::new();
        let m = saddle_response(&saddle, w, h, &mut r);
        assert!((r[4 * w + 4] - 1.0).abs() < 1e-6 && (m - 1.0).abs() < 1e-6);
        let ramp: Vec<f32> = (0..w * h).map(|i| (i % w) as f32).collect();
        let m = saddle_response(&ramp, w, h, &mut r);
        assert!(m.abs() < 1e-6);
        let hs = hessian_at(&saddle, w, h, 4, 4);
        assert!((hs[1] - 1.0).abs() < 1e-6 && hs[0].abs() < 1e-6 && hs[2].abs() < 1e-6);
        assert_eq!(hessian_at(&saddle, w, h, 0, 4), [0.0; 3]);
    }
}
