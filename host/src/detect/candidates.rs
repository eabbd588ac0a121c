//! Corner candidates: local maxima of the saddle response, with their Hessian, and a bucket
//! index for radius queries.

use super::response::hessian_at;

/// Non-maximum suppression radius (px at detection scale): a candidate is the largest response
/// in its 5×5 neighbourhood. Neighbouring checker corners are ≥ 2·radius + 1 px apart on any
/// board the detector can read (squares below ≈ 5 px are not resolved after smoothing).
const NMS_RADIUS: usize = 2;

/// Responses below this fraction of the image's largest response are not candidates. ρ scales
/// with contrast², so 1e-3 keeps corners down to ≈ 3 % of the strongest corner's contrast.
const RELATIVE_THRESHOLD: f32 = 1e-3;

/// Pixels tested at a time by the branch-free maximum scan.
const SCAN_BLOCK: usize = 16;
/// Bucket side (px at detection scale) of the spatial index.
const BUCKET: f32 = 8.0;

/// A response maximum.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Candidate {
    /// Position (px at detection scale), peak-interpolated.
    pub(crate) p: [f32; 2],
    /// Response ρ at the peak pixel.
    pub(crate) strength: f32,
    /// Hessian `(Sxx, Sxy, Syy)` of the smoothed image at the peak pixel.
    pub(crate) hessian: [f32; 3],
}

impl Candidate {
    /// `aᵀ H b`: the second derivative of the smoothed image along directions `a` and `b`.
    /// Its sign tells which pair of opposite sectors is bright (see `grid`).
    #[must_use]
    #[inline]
    pub(crate) fn mixed(&self, a: [f32; 2], b: [f32; 2]) -> f32 {
        let [xx, xy, yy] = self.hessian;
        a[0] * (xx * b[0] + xy * b[1]) + a[1] * (xy * b[0] + yy * b[1])
    }
}

/// Fills `out` with the strongest response maxima (at most `cap`, strongest first). `maxbuf`
/// and `rowmax` are scratch buffers.
pub(crate) fn extract(
    resp: &[f32],
    smooth: &[f32],
    w: usize,
    h: usize,
    max_resp: f32,
    cap: usize,
    maxbuf: &mut Vec<f32>,
    rowmax: &mut Vec<f32>,
    out: &mut Vec<Candidate>,
) {
    out.clear();
    let r = NMS_RADIUS;
    if w < 2 * r + 3 || h < 2 * r + 3 || resp.len() != w * h || !(max_resp > 0.0) {
        return;
    }
    let threshold = max_resp * RELATIVE_THRESHOLD;
    // Separable (2r+1)² max filter: horizontal maxima into `maxbuf`, then each candidate
    // compares with the vertical maximum of those.
    // Columns [r, w − r) of every row are overwritten; the rest is never read.
    maxbuf.resize(w * h, 0.0);
    for (src, dst) in resp.chunks_exact(w).zip(maxbuf.chunks_exact_mut(w)) {
        if let (Some(d), Some(s0)) = (dst.get_mut(r..w - r), src.get(..w - 2 * r)) {
            d.copy_from_slice(s0);
            for t in 1..=2 * r {
                if let Some(st) = src.get(t..t + w - 2 * r) {
                    for (o, &v) in d.iter_mut().zip(st) {
                        *o = if v > *o { v } else { *o };
                    }
                }
            }
        }
    }
    let at = |x: usize, y: usize| resp.get(y * w + x).copied().unwrap_or(0.0);
    rowmax.resize(w, 0.0);
    for y in r + 1..h - r - 1 {
        let Some(row) = resp.get(y * w..(y + 1) * w) else {
            break;
        };
        // Vertical maximum of the horizontal maxima: the (2r+1)² maximum of each pixel.
        if let Some(first) = maxbuf.get((y - r) * w..(y - r + 1) * w) {
            for (o, &v) in rowmax.iter_mut().zip(first) {
                *o = v;
            }
        }
        for yy in y - r + 1..=y + r {
            if let Some(m) = maxbuf.get(yy * w..(yy + 1) * w) {
                for (o, &v) in rowmax.iter_mut().zip(m) {
                    *o = if v > *o { v } else { *o };
                }
            }
        }
        // Branch-free test of 16 pixels at a time (vectorises); maxima are rare.
        let (lo, hi) = (r + 1, w - r - 1);
        let (Some(vals), Some(maxs)) = (row.get(lo..hi), rowmax.get(lo..hi)) else {
            continue;
        };
        for (ci, (vs, ms)) in vals
            .chunks(SCAN_BLOCK)
            .zip(maxs.chunks(SCAN_BLOCK))
            .enumerate()
        {
            let mut any = false;
            for (&v, &m) in vs.iter().zip(ms) {
                any |= (v > threshold) & (v >= m);
            }
            if !any {
                continue;
            }
            for (k, (&v, &m)) in vs.iter().zip(ms).enumerate() {
                if !(v > threshold) || v < m {
                    continue;
                }
                let x = lo + ci * SCAN_BLOCK + k;
                // Plateaus: keep the first pixel in raster order.
                let mut first = true;
                'nb: for yy in y - r..=y {
                    for xx in x - r..=x + r {
                        if (yy, xx) >= (y, x) {
                            break 'nb;
                        }
                        if at(xx, yy) >= v {
                            first = false;
                            break 'nb;
                        }
                    }
                }
                if !first {
                    continue;
                }
                let peak = |a: f32, c: f32, b: f32| {
                    let den = a - 2.0 * c + b;
                    if den < 0.0 {
                        (0.5 * (a - b) / den).clamp(-0.5, 0.5)
                    } else {
                        0.0
                    }
                };
                let dx = peak(at(x - 1, y), v, at(x + 1, y));
                let dy = peak(at(x, y - 1), v, at(x, y + 1));
                out.push(Candidate {
                    p: [x as f32 + dx, y as f32 + dy],
                    strength: v,
                    hessian: hessian_at(smooth, w, h, x, y),
                });
            }
        }
    }
    let by_strength = |a: &Candidate, b: &Candidate| b.strength.total_cmp(&a.strength);
    if out.len() > cap && cap > 0 {
        out.select_nth_unstable_by(cap - 1, by_strength);
        out.truncate(cap);
    }
    // Stable order for equal strengths: raster order of the scan, hence deterministic.
    out.sort_by(by_strength);
}

/// A uniform bucket grid over candidate positions for radius queries.
#[derive(Debug, Default)]
pub(crate) struct Buckets {
    nx: usize,
    ny: usize,
    start: Vec<usize>,
    items: Vec<usize>,
    fill: Vec<usize>,
}

impl Buckets {
    /// Rebuilds the index for `cands` in a `w × h` image.
    pub(crate) fn build(&mut self, cands: &[Candidate], w: usize, h: usize) {
        self.nx = (w as f32 / BUCKET).ceil() as usize + 1;
        self.ny = (h as f32 / BUCKET).ceil() as usize + 1;
        let nb = self.nx * self.ny;
        self.start.clear();
        self.start.resize(nb + 1, 0);
        for c in cands {
            let b = self.bucket_of(c.p);
            if let Some(s) = self.start.get_mut(b + 1) {
                *s += 1;
            }
        }
        for i in 0..nb {
            let prev = self.start.get(i).copied().unwrap_or(0);
            if let Some(s) = self.start.get_mut(i + 1) {
                *s += prev;
            }
        }
        self.items.clear();
        self.items.resize(cands.len(), 0);
        let mut fill = std::mem::take(&mut self.fill);
        fill.clear();
        fill.extend_from_slice(&self.start);
        for (idx, c) in cands.iter().enumerate() {
            let b = self.bucket_of(c.p);
            if let Some(f) = fill.get_mut(b) {
                if let Some(slot) = self.items.get_mut(*f) {
                    *slot = idx;
                }
                *f += 1;
            }
        }
        self.fill = fill;
    }

    fn cell(&self, v: f32, n: usize) -> usize {
        if v.is_finite() && v > 0.0 {
            ((v / BUCKET) as usize).min(n - 1)
        } else {
            0
        }
    }

    fn bucket_of(&self, p: [f32; 2]) -> usize {
        self.cell(p[1], self.ny) * self.nx + self.cell(p[0], self.nx)
    }

    /// Calls `f(index)` for every candidate within `radius` of `p` (and a few just outside:
    /// callers check the distance).
    pub(crate) fn for_each_near(&self, p: [f32; 2], radius: f32, mut f: impl FnMut(usize)) {
        if self.nx == 0 || !p[0].is_finite() || !p[1].is_finite() || !radius.is_finite() {
            return;
        }
        let x0 = self.cell(p[0] - radius, self.nx);
        let x1 = self.cell(p[0] + radius, self.nx);
        let y0 = self.cell(p[1] - radius, self.ny);
        let y1 = self.cell(p[1] + radius, self.ny);
        for by in y0..=y1 {
            for bx in x0..=x1 {
                let b = by * self.nx + bx;
                let (Some(&s), Some(&e)) = (self.start.get(b), self.start.get(b + 1)) else {
                    continue;
                };
                for &i in self.items.get(s..e).unwrap_or(&[]) {
                    f(i);
                }
            }
        }
    }
}

/// Samples on the verification ring.
const RING_SAMPLES: usize = 24;
/// Ring radius as a fraction of the local corner spacing: inside the four squares around the
/// corner, clear of the blur at the centre.
pub(crate) const RING_FRACTION: f32 = 0.3;
/// Smallest ring radius (px at detection scale).
const RING_MIN_RADIUS: f32 = 2.0;
/// Largest mean |S(θ) − S(θ + π)| on the ring, relative to its range, for an X-junction. An
/// ideal X scores 0, an L-corner (a square's corner on the board's outer edge) ≈ 0.5, a
/// T-junction ≈ 0.25–0.5.
const RING_MAX_ASYMMETRY: f32 = 0.2;
/// Samples whose deviation from the ring's mean is below this fraction of its range are
/// ignored when counting sectors (noise hysteresis).
const RING_HYSTERESIS: f32 = 0.1;

/// `true` if the ring of radius `RING_FRACTION · spacing` around `p` looks like an X-junction:
/// four alternating sectors, point-symmetric. `sample` reads the smoothed image.
pub(crate) fn ring_is_x_junction(
    sample: &dyn Fn([f32; 2]) -> f32,
    p: [f32; 2],
    spacing: f32,
) -> bool {
    ring_asymmetry(sample, p, spacing).is_some()
}

/// The ring's point asymmetry `mean |S(θ) − S(θ + π)| / range` if it looks like an
/// X-junction (four alternating sectors, asymmetry ≤ `RING_MAX_ASYMMETRY`), else `None`.
pub(crate) fn ring_asymmetry(
    sample: &dyn Fn([f32; 2]) -> f32,
    p: [f32; 2],
    spacing: f32,
) -> Option<f32> {
    let r = (RING_FRACTION * spacing).max(RING_MIN_RADIUS);
    let mut v = [0.0f32; RING_SAMPLES];
    for (k, s) in v.iter_mut().enumerate() {
        let t = k as f32 * std::f32::consts::TAU / RING_SAMPLES as f32;
        *s = sample([p[0] + r * t.cos(), p[1] + r * t.sin()]);
    }
    let (lo, hi) = v
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let range = hi - lo;
    if !(range > 0.0) {
        return None;
    }
    let half = RING_SAMPLES / 2;
    let asym: f32 = v
        .iter()
        .take(half)
        .zip(v.iter().skip(half))
        .map(|(a, b)| (a - b).abs())
        .sum::<f32>()
        / (half as f32 * range);
    if !(asym <= RING_MAX_ASYMMETRY) {
        return None;
    }
    let mean = v.iter().sum::<f32>() / RING_SAMPLES as f32;
    let mut signs = v
        .iter()
        .map(|&x| x - mean)
        .filter(|d| d.abs() > RING_HYSTERESIS * range)
        .map(|d| d > 0.0);
    let first = signs.next()?;
    let (mut prev, mut changes) = (first, 0);
    for s in signs {
        if s != prev {
            changes += 1;
            prev = s;
        }
    }
    if prev != first {
        changes += 1;
    }
    (changes == 4).then_some(asym)
}
