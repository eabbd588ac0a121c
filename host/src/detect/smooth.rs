//! Separable Gaussian smoothing and 2× box downsampling of row-major `f32` buffers.
//!
//! Borders replicate the edge sample. The passes are written as slice `axpy`s over whole rows
//! so the compiler vectorises them; no allocation happens once the buffers have grown.

/// Kernel half-width in units of σ. The Gaussian beyond 2.5σ holds 1.2 % of the mass; the
/// truncated kernel is renormalised and stays symmetric, which is all the detector and the
/// point-symmetry fit need (σ = 1.5 gives 9 taps instead of 11).
const KERNEL_SIGMAS: f32 = 2.5;

/// Fills `out` with a normalised Gaussian kernel of standard deviation `sigma` (px), of length
/// `2r + 1` with `r = max(1, ceil(2.5σ))`. A non-finite or non-positive σ gives the identity
/// kernel `[1]`.
pub(crate) fn gaussian_kernel(sigma: f32, out: &mut Vec<f32>) {
    out.clear();
    if !(sigma > 0.0) || !sigma.is_finite() {
        out.push(1.0);
        return;
    }
    let r = ((KERNEL_SIGMAS * sigma).ceil() as usize).clamp(1, MAX_TAPS / 2);
    let inv = 1.0 / (2.0 * sigma * sigma);
    for i in 0..=2 * r {
        let d = i as f32 - r as f32;
        out.push((-d * d * inv).exp());
    }
    let sum: f32 = out.iter().sum();
    for k in out.iter_mut() {
        *k /= sum;
    }
}

/// Blurs the `w × h` image `src` with the separable `kernel` (odd length) into `dst`, using
/// `tmp` as scratch. `dst` and `tmp` are resized to `w·h`. `src.len()` must be `w·h`; a
/// mismatched buffer leaves `dst` zero-filled.
pub(crate) fn blur(
    src: &[f32],
    w: usize,
    h: usize,
    kernel: &[f32],
    tmp: &mut Vec<f32>,
    dst: &mut Vec<f32>,
) {
    let n = w * h;
    // Both buffers are overwritten entirely below: resize without clearing.
    tmp.resize(n, 0.0);
    dst.resize(n, 0.0);
    if src.len() != n || n == 0 || kernel.is_empty() {
        dst.fill(0.0);
        return;
    }
    let r = kernel.len() / 2;
    // Horizontal pass.
    for (srow, trow) in src.chunks_exact(w).zip(tmp.chunks_exact_mut(w)) {
        blur_row(srow, kernel, r, trow);
    }
    // Vertical pass: each output row is a weighted sum of (clamped) input rows.
    for y in 0..h {
        let Some(out) = dst.get_mut(y * w..(y + 1) * w) else {
            return;
        };
        let mut rows: [&[f32]; MAX_TAPS] = [&[]; MAX_TAPS];
        for (t, slot) in rows.iter_mut().enumerate().take(kernel.len()) {
            let yy = (y + t).saturating_sub(r).min(h - 1);
            *slot = tmp.get(yy * w..(yy + 1) * w).unwrap_or(&[]);
        }
        weighted_sum(&rows, kernel, out);
    }
}

/// Longest kernel handled (σ ≤ 10 px); longer kernels are truncated to it.
const MAX_TAPS: usize = 61;
/// Outputs accumulated in registers at a time.
const BLOCK: usize = 16;

/// `out[x] = Σ_t kernel[t] · rows[t][x]`, accumulated in blocks of [`BLOCK`] outputs so the
/// partial sums stay in registers (one store per output instead of one per tap). Missing
/// samples count as 0.
fn weighted_sum(rows: &[&[f32]; MAX_TAPS], kernel: &[f32], out: &mut [f32]) {
    let taps = kernel.len().min(MAX_TAPS);
    let n = out.len();
    let mut x = 0;
    while x + BLOCK <= n {
        let mut acc = [0.0f32; BLOCK];
        for (row, &k) in rows.iter().zip(kernel).take(taps) {
            if let Some(seg) = row.get(x..x + BLOCK) {
                for (a, &v) in acc.iter_mut().zip(seg) {
                    *a += k * v;
                }
            }
        }
        if let Some(o) = out.get_mut(x..x + BLOCK) {
            o.copy_from_slice(&acc);
        }
        x += BLOCK;
    }
    for (xx, o) in out.iter_mut().enumerate().skip(x) {
        let mut a = 0.0;
        for (row, &k) in rows.iter().zip(kernel).take(taps) {
            a += k * row.get(xx).copied().unwrap_or(0.0);
        }
        *o = a;
    }
}

/// One row of the horizontal pass: interior by shifted slice sums, the `r` samples at each
/// end with clamped indices.
fn blur_row(src: &[f32], kernel: &[f32], r: usize, out: &mut [f32]) {
    let w = src.len();
    let last = w - 1;
    let clamped = |x: usize, out: &mut f32| {
        let mut acc = 0.0;
        for (t, &k) in kernel.iter().enumerate() {
            let xx = (x + t).saturating_sub(r).min(last);
            acc += k * src.get(xx).copied().unwrap_or(0.0);
        }
        *out = acc;
    };
    if w <= 2 * r {
        for (x, o) in out.iter_mut().enumerate() {
            clamped(x, o);
        }
        return;
    }
    let inner = w - 2 * r;
    if let Some(mid) = out.get_mut(r..r + inner) {
        let mut rows: [&[f32]; MAX_TAPS] = [&[]; MAX_TAPS];
        for (t, slot) in rows.iter_mut().enumerate().take(kernel.len()) {
            *slot = src.get(t..t + inner).unwrap_or(&[]);
        }
        weighted_sum(&rows, kernel, mid);
    }
    for x in (0..r).chain(w - r..w) {
        if let Some(o) = out.get_mut(x) {
            clamped(x, o);
        }
    }
}

/// Halves a `w × h` image by averaging 2×2 blocks into `dst` (`⌊w/2⌋ × ⌊h/2⌋`). Output pixel
/// `(x, y)` is centred on input coordinate `(2x + 0.5, 2y + 0.5)`. Non-finite samples count
/// as 0.
pub(crate) fn downsample2(src: &[f32], w: usize, h: usize, dst: &mut Vec<f32>) -> (usize, usize) {
    let (w2, h2) = (w / 2, h / 2);
    dst.clear();
    dst.resize(w2 * h2, 0.0);
    if src.len() != w * h {
        return (w2, h2);
    }
    for (y, out) in dst.chunks_exact_mut(w2.max(1)).enumerate().take(h2) {
        let (Some(a), Some(b)) = (
            src.get(2 * y * w..(2 * y + 1) * w),
            src.get((2 * y + 1) * w..(2 * y + 2) * w),
        ) else {
            return (w2, h2);
        };
        let fin = |v: f32| if v.is_finite() { v } else { 0.0 };
        for ((o, pa), pb) in out.iter_mut().zip(a.chunks_exact(2)).zip(b.chunks_exact(2)) {
            *o = 0.25 * (fin(pa[0]) + fin(pa[1]) + fin(pb[0]) + fin(pb[1]));
        }
    }
    (w2, h2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_preserves_constants_and_mass() {
        let mut k = Vec::new();
        gaussian_kernel(1.5, &mut k);
        assert_eq!(k.len(), 9);
        assert!((k.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        let (w, h) = (7, 5);
        let src = vec![0.75; w * h];
        let (mut t, mut d) = (Vec::new(), Vec::new());
        blur(&src, w, h, &k, &mut t, &mut d);
        assert!(d.iter().all(|&v| (v - 0.75).abs() < 1e-6));
        // An impulse far from the borders spreads into the kernel's outer product.
        let (w, h) = (31, 31);
        let mut src = vec![0.0; w * h];
        src[15 * w + 15] = 1.0;
        blur(&src, w, h, &k, &mut t, &mut d);
        assert!((d.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        assert!((d[15 * w + 17] - k[4] * k[6]).abs() < 1e-7);
    }

    #[test]
    fn downsample_averages_blocks() {
        let src: Vec<f32> = (0..12).map(|v| v as f32).collect();
        let mut d = Vec::new();
        let dims = downsample2(&src, 4, 3, &mut d);
        assert_eq!(dims, (2, 1));
        assert_eq!(d, vec![2.5, 4.5]);
    }
}
