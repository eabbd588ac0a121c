//! Board cells and exact area coverage: which part of a pixel's footprint on the board is dark,
//! light or off the board.
//!
//! # Cells
//! Along each board axis the pattern has bands: background, margin, the W+1 (or H+1) squares,
//! margin, background. A point's cell is the pair of band indices ([`Cells::key`]); its class
//! is [`Class::Dark`] for square (a, b) with a + b even (see [`crate::scene::board`]),
//! [`Class::Light`] for the other squares and the margin, [`Class::Background`] off the board.
//! All background cells of one of the eight regions around the board share one key, so that
//! four pixel corners with one key always enclose a convex region of one class.
//!
//! # Coverage
//! A pixel is the square [x − ½, x + ½] × [y − ½, y + ½]; its footprint on the board is the
//! image of that square, approximated by the quadrilateral through the board points of its four
//! corners. (The true footprint's edges are curved by perspective and distortion; over one pixel
//! the deviation is second order — below 6e-4 px of coverage even at the periphery of the
//! strongly distorted default scene — and `host/tests/render_antialias.rs` measures it against a
//! footprint subdivided 8×8 with exact rays.) Because an
//! affine map preserves area ratios, the fraction of the quad's area in each class equals, to
//! that order, the fraction of the pixel's area in the image: [`coverage`] computes it exactly,
//! clipping the quad against the board's outline and each dark square it overlaps
//! (Sutherland–Hodgman against axis-aligned rectangles, shoelace areas). An area-sampled edge is
//! thereby rendered at its exact sub-pixel position, so corner positions carry no sampling bias.

/// The class of a board point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Class {
    /// A dark square.
    Dark = 0,
    /// A light square or the margin.
    Light = 1,
    /// Off the board (or the ray misses the board's plane).
    Background = 2,
    /// No ray: the pixel corner is outside the lens's valid region.
    Void = 3,
}

/// The key of a pixel corner whose ray has no board point (misses the plane): class
/// background, and a value no board cell or region has.
pub const KEY_MISS: u64 = (2 << 60) | (1 << 59);
/// The key of a pixel corner without a ray (class void).
pub const KEY_VOID: u64 = 3 << 60;

/// Most dark squares clipped for one pixel: beyond this the squares are far smaller than a
/// pixel (the board is unresolved) and [`coverage`] samples the footprint on a grid instead.
pub const MAX_CLIPPED_SQUARES: i64 = 64;
/// Grid side of that sampling fallback.
const FALLBACK_GRID: usize = 8;

/// The band structure of a board.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cells {
    s: f64,
    inv_s: f64,
    cols: i64,
    rows: i64,
    outline: [f64; 4],
    checker: [f64; 4],
}

/// ⌊x⌋ for |x| < 2⁶², without a call into libm (a truncating conversion and a correction;
/// `f64::floor` is a library call on baseline x86-64). NaN gives 0.
#[inline(always)]
#[must_use]
pub fn fast_floor(x: f64) -> i64 {
    let i = x as i64;
    i - i64::from((i as f64) > x)
}

/// Band index along one axis: −3 background below, −2 margin below, −1..=n−1 squares, n margin
/// above, n + 1 background above. Branch-free (selects only): one multiply, one conversion and a
/// few comparisons.
#[inline(always)]
fn band(t: f64, inv_s: f64, out_lo: f64, in_lo: f64, out_hi: f64, n: i64) -> i64 {
    let a = fast_floor(t * inv_s);
    let inside = (a >= -1) & (a < n);
    let below = t < in_lo;
    let off = (t < out_lo) | (t >= out_hi);
    let edge = match (below, off) {
        (true, true) => -3,
        (true, false) => -2,
        (false, false) => n,
        (false, true) => n + 1,
    };
    if inside { a } else { edge }
}

/// The class stored in the top bits of a key.
const CLASS_SHIFT: u32 = 60;

/// The class of a key.
#[inline(always)]
#[must_use]
pub fn class_of(key: u64) -> Class {
    match (key >> CLASS_SHIFT) & 3 {
        0 => Class::Dark,
        1 => Class::Light,
        2 => Class::Background,
        _ => Class::Void,
    }
}

impl Cells {
    /// The cells of a board with `cols × rows` inner corners, squares of side `square` and a
    /// margin `margin`.
    #[must_use]
    pub fn new(cols: usize, rows: usize, square: f64, margin: f64) -> Self {
        let (w, h) = (cols as f64, rows as f64);
        Self {
            s: square,
            inv_s: 1.0 / square,
            cols: cols as i64,
            rows: rows as i64,
            outline: [
                -square - margin,
                w * square + margin,
                -square - margin,
                h * square + margin,
            ],
            checker: [-square, w * square, -square, h * square],
        }
    }

    /// The cells of a scene's board.
    #[must_use]
    pub fn of(board: &crate::scene::Board) -> Self {
        Self::new(board.cols, board.rows, board.square, board.margin)
    }

    /// The key of the board point (u, v) (finite): equal keys mean the same cell (a square, a
    /// margin cell, or one of the eight background regions around the board), and the top
    /// bits hold its class ([`class_of`]).
    #[inline(always)]
    #[must_use]
    pub fn key(&self, u: f64, v: f64) -> u64 {
        let [x0, x1, y0, y1] = self.outline;
        let [cx0, _, cy0, _] = self.checker;
        let (n, m) = (self.cols, self.rows);
        let a = band(u, self.inv_s, x0, cx0, x1, n);
        let b = band(v, self.inv_s, y0, cy0, y1, m);
        let off = (a == -3) | (a == n + 1) | (b == -3) | (b == m + 1);
        let margin = (a == -2) | (a == n) | (b == -2) | (b == m);
        let dark = !margin & ((a + b) & 1 == 0);
        let class: u64 = if off {
            2
        } else if dark {
            0
        } else {
            1
        };
        // Background regions: (sign of a, sign of b) relative to the board, one key each.
        let region = |i: i64, hi: i64| -> u64 { u64::from(i >= 0) + u64::from(i > hi) };
        let cell = if off {
            (1 << 56) | (region(a, n) << 2) | region(b, m)
        } else {
            (((a + 4) as u64) << 28) | (b + 4) as u64
        };
        (class << CLASS_SHIFT) | cell
    }

    /// The class of (u, v).
    #[inline]
    #[must_use]
    pub fn class(&self, u: f64, v: f64) -> Class {
        class_of(self.key(u, v))
    }
}

/// Area fractions of a footprint: dark, light, background (summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coverage {
    /// Fraction on dark squares.
    pub dark: f64,
    /// Fraction on light squares and margin.
    pub light: f64,
    /// Fraction off the board.
    pub background: f64,
}

impl Coverage {
    /// All of one class.
    #[must_use]
    pub fn all(class: Class) -> Self {
        let (dark, light, background) = match class {
            Class::Dark => (1.0, 0.0, 0.0),
            Class::Light => (0.0, 1.0, 0.0),
            Class::Background | Class::Void => (0.0, 0.0, 1.0),
        };
        Self {
            dark,
            light,
            background,
        }
    }
}

/// A polygon of at most 4 + 4 vertices (a quad clipped by four half-planes).
#[derive(Clone, Copy)]
struct Poly {
    v: [[f64; 2]; 12],
    n: usize,
}

impl Poly {
    fn area(&self) -> f64 {
        let pts = self.v.get(..self.n).unwrap_or(&[]);
        let mut acc = 0.0;
        for (i, p) in pts.iter().enumerate() {
            let q = pts.get((i + 1) % self.n.max(1)).unwrap_or(p);
            acc += p[0] * q[1] - q[0] * p[1];
        }
        0.5 * acc.abs()
    }

    /// Keeps the part with `coord(axis) ≥ c` (`keep_above`) or `≤ c`.
    fn clip(&self, axis: usize, c: f64, keep_above: bool) -> Self {
        let mut out = Self {
            v: [[0.0; 2]; 12],
            n: 0,
        };
        let inside = |p: &[f64; 2]| {
            let t = p.get(axis).copied().unwrap_or(0.0);
            if keep_above { t >= c } else { t <= c }
        };
        let pts = self.v.get(..self.n).unwrap_or(&[]);
        let push = |p: [f64; 2], out: &mut Self| {
            if let Some(slot) = out.v.get_mut(out.n) {
                *slot = p;
                out.n += 1;
            }
        };
        for (i, cur) in pts.iter().enumerate() {
            let prev = pts.get((i + self.n - 1) % self.n).unwrap_or(cur);
            let (ci, pi) = (inside(cur), inside(prev));
            if ci != pi {
                let (a, b) = (prev[axis], cur[axis]);
                let t = (c - a) / (b - a);
                let other = 1 - axis;
                let mut p = [0.0; 2];
                p[axis] = c;
                p[other] = prev[other] + t * (cur[other] - prev[other]);
                push(p, &mut out);
            }
            if ci {
                push(*cur, &mut out);
            }
        }
        out
    }

    /// The part inside [x0, x1] × [y0, y1], given the polygon's bounding box `bb` (same
    /// layout): a side that does not cut the box is skipped.
    fn clip_rect(&self, r: [f64; 4], bb: [f64; 4]) -> Self {
        let [x0, x1, y0, y1] = r;
        let mut p = *self;
        for (axis, c, above, needed) in [
            (0, x0, true, bb[0] < x0),
            (0, x1, false, bb[1] > x1),
            (1, y0, true, bb[2] < y0),
            (1, y1, false, bb[3] > y1),
        ] {
            if needed {
                p = p.clip(axis, c, above);
                if p.n == 0 {
                    break;
                }
            }
        }
        p
    }
}

/// The exact area fractions of the quadrilateral `quad` (board coordinates, vertices in order
/// around it) in each class of `cells` (see the [module docs](self)).
///
/// A degenerate (zero-area or non-finite) quad takes the class of its centre; a quad over more
/// than [`MAX_CLIPPED_SQUARES`] squares is sampled on an 8×8 grid of its bilinear
/// parametrisation.
#[must_use]
pub fn coverage(quad: &[[f64; 2]; 4], cells: &Cells) -> Coverage {
    // Work relative to the first vertex: small coordinates keep the shoelace sums exact to
    // ≈ 1e-16 of the pixel's area.
    let o = quad[0];
    let mut poly = Poly {
        v: [[0.0; 2]; 12],
        n: 4,
    };
    for (dst, p) in poly.v.iter_mut().zip(quad) {
        *dst = [p[0] - o[0], p[1] - o[1]];
    }
    let total = poly.area();
    let centre = quad
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + 0.25 * p[0], a[1] + 0.25 * p[1]]);
    if !(total > 0.0) || !total.is_finite() {
        return Coverage::all(cells.class(centre[0], centre[1]));
    }
    let shift = |r: [f64; 4]| [r[0] - o[0], r[1] - o[0], r[2] - o[1], r[3] - o[1]];
    let (mut umin, mut umax, mut vmin, mut vmax) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in quad {
        umin = umin.min(p[0]);
        umax = umax.max(p[0]);
        vmin = vmin.min(p[1]);
        vmax = vmax.max(p[1]);
    }
    let [x0, x1, y0, y1] = cells.outline;
    if umax < x0 || umin > x1 || vmax < y0 || vmin > y1 {
        return Coverage::all(Class::Background);
    }
    let bb = shift([umin, umax, vmin, vmax]);
    let board = if umin >= x0 && umax <= x1 && vmin >= y0 && vmax <= y1 {
        total
    } else {
        poly.clip_rect(shift(cells.outline), bb).area()
    };
    if board == 0.0 {
        return Coverage::all(Class::Background);
    }
    let a0 = fast_floor(umin * cells.inv_s).max(-1);
    let a1 = fast_floor(umax * cells.inv_s).min(cells.cols - 1);
    let b0 = fast_floor(vmin * cells.inv_s).max(-1);
    let b1 = fast_floor(vmax * cells.inv_s).min(cells.rows - 1);
    if a1 >= a0 && b1 >= b0 && (a1 - a0 + 1) * (b1 - b0 + 1) > MAX_CLIPPED_SQUARES {
        return sampled(quad, cells);
    }
    let mut dark = 0.0;
    for b in b0..=b1 {
        for a in a0..=a1 {
            if (a + b).rem_euclid(2) != 0 {
                continue;
            }
            let (fa, fb) = (a as f64 * cells.s, b as f64 * cells.s);
            dark += poly
                .clip_rect(shift([fa, fa + cells.s, fb, fb + cells.s]), bb)
                .area();
        }
    }
    let dark = dark.min(board);
    let inv = 1.0 / total;
    Coverage {
        dark: dark * inv,
        light: (board - dark) * inv,
        background: ((total - board) * inv).max(0.0),
    }
}

/// Grid sampling of the bilinear patch through `quad` (for unresolved boards).
fn sampled(quad: &[[f64; 2]; 4], cells: &Cells) -> Coverage {
    let [p00, p10, p11, p01] = *quad;
    let mut counts = [0usize; 3];
    for j in 0..FALLBACK_GRID {
        let t = (j as f64 + 0.5) / FALLBACK_GRID as f64;
        for i in 0..FALLBACK_GRID {
            let s = (i as f64 + 0.5) / FALLBACK_GRID as f64;
            let lerp = |k: usize| {
                let top = p00[k] + s * (p10[k] - p00[k]);
                let bot = p01[k] + s * (p11[k] - p01[k]);
                top + t * (bot - top)
            };
            let idx = match cells.class(lerp(0), lerp(1)) {
                Class::Dark => 0,
                Class::Light => 1,
                Class::Background | Class::Void => 2,
            };
            if let Some(c) = counts.get_mut(idx) {
                *c += 1;
            }
        }
    }
    let n = (FALLBACK_GRID * FALLBACK_GRID) as f64;
    Coverage {
        dark: counts[0] as f64 / n,
        light: counts[1] as f64 / n,
        background: counts[2] as f64 / n,
    }
}
