//! Grid assembly: from corner candidates to a topologically consistent grid of corners.
//!
//! 1. **Seed cell.** For a strong candidate `A`, among its nearest candidates find `B`, `C`
//!    such that `B + C − A` has a candidate `D`: the smallest such parallelogram whose corner
//!    *polarities* fit a checker cell (below) and whose centre has the colour the polarity
//!    predicts is one square of the board. `A, B, C, D` become grid cells (0,0), (0,1), (1,0),
//!    (1,1).
//! 2. **Growth.** An empty cell next to the grid gets a predicted position — from the
//!    parallelogram of three filled neighbours when there is one (`p = a + b − c`, accurate
//!    under perspective and lens curvature since it only assumes the grid is locally affine),
//!    otherwise by extrapolating two (linear) or three (quadratic) cells along a row or column
//!    — and takes the nearest unused candidate within 0.3 × the local spacing whose polarity
//!    is right. Nothing assumes straight rows, so strongly curved (fisheye) boards grow too.
//! 3. **Trimming.** A grid one or two lines larger than the board loses an end line whose
//!    ring asymmetry is clearly worse than the grid's typical corner (a false line of edge
//!    points, seen on small boards with a dark frame); a board that is really larger keeps
//!    good lines at both ends and is reported as the wrong size.
//! 4. **Completion.** Where no candidate was found (a weak corner under glare, a corner lost
//!    to thresholding) the predicted position is *probed*: refined directly, and accepted if
//!    the refinement converges with a symmetric window, moves less than 0.35 × the spacing, and
//!    the result is a saddle of the right polarity.
//!
//! **Polarity.** At a corner with local grid directions `e_j` (along a row, increasing column)
//! and `e_i` (increasing row), the mixed second derivative `e_jᵀ H e_i` of the smoothed image
//! is positive when the sectors spanned by `±(e_j, e_i)` are bright and negative when they are
//! dark; it alternates in sign from one corner to the next like the squares themselves. This
//! is what rejects stray saddles (texture, the board's outer frame) and keeps the grid from
//! skipping a corner.

use super::BoardSize;
use super::candidates::{Buckets, Candidate, ring_asymmetry, ring_is_x_junction};

/// Neighbours of a seed examined for its cell.
const SEED_NEIGHBOURS: usize = 8;
/// Seeds tried per image (strongest candidates first, skipping ones already in a grid).
const SEED_LIMIT: usize = 24;
/// Largest |cos| of the angle between the two sides of a seed cell (angles 37°–143°).
const SEED_MAX_COS: f32 = 0.8;
/// Largest ratio between the two side lengths of a seed cell (foreshortening up to 4:1).
const SEED_MAX_ASPECT: f32 = 4.0;
/// Neighbours of a seed must have at least this fraction of its response (ρ ∝ contrast²:
/// 0.1 ↔ 32 % of its contrast; glare rarely changes it by half from one corner to the next),
/// and pass the ring test, so that weak texture or quantisation saddles inside the
/// squares do not crowd out the real neighbours.
const SEED_MIN_RELATIVE_STRENGTH: f32 = 0.1;
/// Candidates closer than this (px at detection scale) are not neighbours.
const MIN_SPACING: f32 = 3.0;
/// Search radius around a predicted position, as a fraction of the local spacing: predictions
/// are within ≈ 0.1 spacing under perspective and curvature, and the next corner is ≥ 0.7
/// spacing away from the prediction even at 4:1 foreshortening.
const MATCH_FRACTION: f32 = 0.3;

/// At most this many end lines are trimmed from a grid larger than the board.
const MAX_TRIMMED_LINES: usize = 2;
/// An end line is trimmed when its mean ring asymmetry exceeds this multiple of the grid's
/// median…
const TRIM_RELATIVE: f32 = 2.0;
/// …and this absolute value (real corners score ≈ 0.02–0.06 on photos).
const TRIM_MIN_ASYMMETRY: f32 = 0.08;

/// One grid cell's content.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cell {
    /// Position (px at detection scale).
    pub(crate) p: [f32; 2],
    /// The candidate it came from, or `None` when probed.
    pub(crate) cand: Option<usize>,
}

/// A sparse square array of cells indexed by signed (row, column), seed at (0, 0).
#[derive(Clone, Debug, Default)]
pub(crate) struct Grid {
    half: i32,
    side: usize,
    cells: Vec<Option<Cell>>,
    /// Inclusive index extent of the filled cells.
    pub(crate) imin: i32,
    pub(crate) imax: i32,
    pub(crate) jmin: i32,
    pub(crate) jmax: i32,
    /// Filled cells.
    pub(crate) count: usize,
    /// Sign of the polarity at (0, 0).
    s0: f32,
}

impl Grid {
    fn reset(&mut self, half: i32) {
        self.half = half;
        self.side = (2 * half + 1) as usize;
        self.cells.clear();
        self.cells.resize(self.side * self.side, None);
        self.imin = i32::MAX;
        self.imax = i32::MIN;
        self.jmin = i32::MAX;
        self.jmax = i32::MIN;
        self.count = 0;
        self.s0 = 1.0;
    }

    fn index(&self, i: i32, j: i32) -> Option<usize> {
        if i.abs() > self.half || j.abs() > self.half {
            return None;
        }
        Some((i + self.half) as usize * self.side + (j + self.half) as usize)
    }

    /// The cell at (i, j), if filled.
    pub(crate) fn get(&self, i: i32, j: i32) -> Option<Cell> {
        self.index(i, j)
            .and_then(|k| self.cells.get(k).copied().flatten())
    }

    /// Position at (i, j), if filled.
    pub(crate) fn pos(&self, i: i32, j: i32) -> Option<[f32; 2]> {
        self.get(i, j).map(|c| c.p)
    }

    fn set(&mut self, i: i32, j: i32, cell: Cell) {
        if let Some(slot) = self.index(i, j).and_then(|k| self.cells.get_mut(k)) {
            if slot.is_none() {
                self.count += 1;
            }
            *slot = Some(cell);
            self.imin = self.imin.min(i);
            self.imax = self.imax.max(i);
            self.jmin = self.jmin.min(j);
            self.jmax = self.jmax.max(j);
        }
    }

    /// Empties row `i` (`row = true`) or column `i` and recomputes the extent.
    fn remove_line(&mut self, row: bool, i: i32) {
        for k in -self.half..=self.half {
            let (a, b) = if row { (i, k) } else { (k, i) };
            if let Some(slot) = self.index(a, b).and_then(|x| self.cells.get_mut(x))
                && slot.take().is_some()
            {
                self.count -= 1;
            }
        }
        self.imin = i32::MAX;
        self.imax = i32::MIN;
        self.jmin = i32::MAX;
        self.jmax = i32::MIN;
        for a in -self.half..=self.half {
            for b in -self.half..=self.half {
                if self.get(a, b).is_some() {
                    self.imin = self.imin.min(a);
                    self.imax = self.imax.max(a);
                    self.jmin = self.jmin.min(b);
                    self.jmax = self.jmax.max(b);
                }
            }
        }
    }

    /// Distance from (i, j) to its nearest filled row/column neighbour.
    fn spacing_at(&self, i: i32, j: i32) -> Option<f32> {
        let p = self.pos(i, j)?;
        [(0, 1), (0, -1), (1, 0), (-1, 0)]
            .into_iter()
            .filter_map(|(di, dj)| self.pos(i + di, j + dj))
            .map(|q| norm(sub(q, p)))
            .reduce(f32::min)
    }

    /// (rows, cols) of the filled extent.
    pub(crate) fn dims(&self) -> (usize, usize) {
        if self.count == 0 {
            return (0, 0);
        }
        (
            (self.imax - self.imin + 1) as usize,
            (self.jmax - self.jmin + 1) as usize,
        )
    }

    /// Extent (rows, cols) if (i, j) were added.
    fn dims_with(&self, i: i32, j: i32) -> (usize, usize) {
        (
            (self.imax.max(i) - self.imin.min(i) + 1) as usize,
            (self.jmax.max(j) - self.jmin.min(j) + 1) as usize,
        )
    }

    /// Expected polarity sign at (i, j).
    pub(crate) fn expected_sign(&self, i: i32, j: i32) -> f32 {
        if (i + j).rem_euclid(2) == 0 {
            self.s0
        } else {
            -self.s0
        }
    }

    /// Local grid directions `(e_j, e_i)` at (i, j), taking `p` as that cell's position.
    pub(crate) fn axes(&self, i: i32, j: i32, p: [f32; 2]) -> Option<([f32; 2], [f32; 2])> {
        let at = |ii: i32, jj: i32| {
            if (ii, jj) == (i, j) {
                Some(p)
            } else {
                self.pos(ii, jj)
            }
        };
        let dir = |pairs: [((i32, i32), (i32, i32)); 6]| {
            pairs.into_iter().find_map(|(a, b)| {
                let (pa, pb) = (at(a.0, a.1)?, at(b.0, b.1)?);
                Some(sub(pb, pa))
            })
        };
        let ej = dir([
            ((i, j - 1), (i, j)),
            ((i, j), (i, j + 1)),
            ((i - 1, j - 1), (i - 1, j)),
            ((i - 1, j), (i - 1, j + 1)),
            ((i + 1, j - 1), (i + 1, j)),
            ((i + 1, j), (i + 1, j + 1)),
        ])?;
        let ei = dir([
            ((i - 1, j), (i, j)),
            ((i, j), (i + 1, j)),
            ((i - 1, j - 1), (i, j - 1)),
            ((i, j - 1), (i + 1, j - 1)),
            ((i - 1, j + 1), (i, j + 1)),
            ((i, j + 1), (i + 1, j + 1)),
        ])?;
        Some((ej, ei))
    }

    /// Predicted positions for the empty cell (i, j), best first, with the local spacing.
    /// `linear` allows the local homography and row/column extrapolation when no
    /// parallelogram exists. Where a parallelogram exists it is the only prediction here; the
    /// caller falls back to [`Self::local_homography_prediction`] when it finds nothing there
    /// (under steep perspective the spacing changes from one cell to the next and the
    /// parallelogram misses), so the fit costs nothing where the parallelogram matches.
    /// Returns `true` when the prediction is a parallelogram's.
    fn predictions(&self, i: i32, j: i32, linear: bool, out: &mut Vec<([f32; 2], f32)>) -> bool {
        out.clear();
        // Parallelograms: q = a + b − c with a, b edge neighbours of q and c their corner.
        let mut acc = [0.0f32; 2];
        let mut n = 0.0f32;
        let mut spacing = f32::INFINITY;
        for (di, dj) in [(-1, -1), (-1, 1), (1, -1), (1, 1)] {
            if let (Some(a), Some(b), Some(c)) = (
                self.pos(i + di, j),
                self.pos(i, j + dj),
                self.pos(i + di, j + dj),
            ) {
                let p = sub(add(a, b), c);
                acc = add(acc, p);
                n += 1.0;
                spacing = spacing.min(norm(sub(a, c))).min(norm(sub(b, c)));
            }
        }
        if n > 0.0 {
            out.push(([acc[0] / n, acc[1] / n], spacing));
            return true;
        }
        if !linear {
            return false;
        }
        if let Some(p) = self.local_homography_prediction(i, j) {
            let s = [(0, 1), (0, -1), (1, 0), (-1, 0)]
                .into_iter()
                .filter_map(|(di, dj)| self.pos(i + di, j + dj).map(|q| norm(sub(q, p))))
                .reduce(f32::min);
            if let Some(s) = s {
                out.push((p, s));
            }
        }
        for (di, dj) in [(0, 1), (0, -1), (1, 0), (-1, 0)] {
            let (Some(n1), Some(n2)) = (self.pos(i - di, j - dj), self.pos(i - 2 * di, j - 2 * dj))
            else {
                continue;
            };
            let d = sub(n1, n2);
            let s = norm(d);
            if let Some(n3) = self.pos(i - 3 * di, j - 3 * dj) {
                // Quadratic: 3 n1 − 3 n2 + n3, for rows that curve or shrink under perspective
                // and lens curvature. Where three cells exist it is the only prediction: the
                // linear one errs by the second difference (≈ 0.2 spacing on a foreshortened
                // row), enough to pick up a stray saddle beyond the board's edge.
                let q = [
                    3.0 * n1[0] - 3.0 * n2[0] + n3[0],
                    3.0 * n1[1] - 3.0 * n2[1] + n3[1],
                ];
                out.push((q, s));
            } else {
                out.push((add(n1, d), s));
            }
        }
        false
    }
}

impl Grid {
    /// The image of cell (i, j) under the homography fitted to the filled cells within
    /// [`LOCAL_RADIUS`] cells of it (grid (row, col) → image): exact for a pinhole view of a
    /// flat board, and within a fraction of a pixel under lens curvature over a few cells.
    /// `None` with fewer than [`LOCAL_MIN_CELLS`] cells, cells on fewer than two rows or
    /// columns, or an ill-conditioned fit.
    fn local_homography_prediction(&self, i: i32, j: i32) -> Option<[f32; 2]> {
        let mut pts: [([f64; 2], [f64; 2]); LOCAL_MAX_CELLS] =
            [([0.0; 2], [0.0; 2]); LOCAL_MAX_CELLS];
        let mut n = 0usize;
        let (mut rows, mut cols) = (0u32, 0u32);
        for di in -LOCAL_RADIUS..=LOCAL_RADIUS {
            for dj in -LOCAL_RADIUS..=LOCAL_RADIUS {
                let Some(p) = self.pos(i + di, j + dj) else {
                    continue;
                };
                if let Some(slot) = pts.get_mut(n) {
                    *slot = (
                        [f64::from(dj), f64::from(di)],
                        [f64::from(p[0]), f64::from(p[1])],
                    );
                    n += 1;
                    rows |= 1 << (di + LOCAL_RADIUS);
                    cols |= 1 << (dj + LOCAL_RADIUS);
                }
            }
        }
        if n < LOCAL_MIN_CELLS || rows.count_ones() < 2 || cols.count_ones() < 2 {
            return None;
        }
        let pts = pts.get(..n)?;
        homography_at_origin(pts).map(|q| [q[0] as f32, q[1] as f32])
    }
}

/// Cells within this many rows and columns take part in the local homography prediction.
const LOCAL_RADIUS: i32 = 2;
/// At most (2·LOCAL_RADIUS + 1)² cells.
const LOCAL_MAX_CELLS: usize = 25;
/// Fewest cells for a local homography: 8 unknowns from 2 equations each, with one cell to
/// spare so that a single mislocated corner shows as a poor fit rather than an exact one.
const LOCAL_MIN_CELLS: usize = 5;

/// The image of the grid origin under the homography `H` fitted to `pairs` of (grid offset
/// `(u, v)`, image point `(x, y)`): `x ≃ H (u, v, 1)ᵀ` with `h₃₃ = 1` (the origin maps to a
/// finite point: it is the cell predicted). Image points are centred and scaled to unit RMS
/// first (Hartley's normalisation); the 8×8 normal equations are solved by Cholesky. Returns
/// `H`'s translation column undone by the normalisation, or `None` if the fit is singular.
fn homography_at_origin(pairs: &[([f64; 2], [f64; 2])]) -> Option<[f64; 2]> {
    let n = pairs.len() as f64;
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), (_, x)| (a + x[0], b + x[1]));
    let (mx, my) = (mx / n, my / n);
    let rms = (pairs
        .iter()
        .map(|(_, x)| (x[0] - mx).powi(2) + (x[1] - my).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    if !(rms > 0.0 && rms.is_finite()) {
        return None;
    }
    let s = 1.0 / rms;
    // Unknowns h = (h11 h12 h13 h21 h22 h23 h31 h32); rows
    //   [u v 1 0 0 0 −ux −vx] h = x,   [0 0 0 u v 1 −uy −vy] h = y.
    let mut ata = nalgebra::SMatrix::<f64, 8, 8>::zeros();
    let mut atb = nalgebra::SVector::<f64, 8>::zeros();
    for &(g, x) in pairs {
        let (u, v) = (g[0], g[1]);
        let (x, y) = ((x[0] - mx) * s, (x[1] - my) * s);
        let r1 = nalgebra::SVector::<f64, 8>::from([u, v, 1.0, 0.0, 0.0, 0.0, -u * x, -v * x]);
        let r2 = nalgebra::SVector::<f64, 8>::from([0.0, 0.0, 0.0, u, v, 1.0, -u * y, -v * y]);
        ata += r1 * r1.transpose() + r2 * r2.transpose();
        atb += r1 * x + r2 * y;
    }
    let h = ata.cholesky()?.solve(&atb);
    let (x, y) = (h[2] / s + mx, h[5] / s + my);
    (x.is_finite() && y.is_finite()).then_some([x, y])
}

/// How the search ended.
#[derive(Clone, Debug)]
pub(crate) enum GridOutcome {
    /// A full grid of the board's size.
    Complete(Grid),
    /// The largest grid found (a partial board when it fits inside the board), its extent,
    /// and whether it exceeds the board in every orientation.
    Incomplete {
        grid: Option<Grid>,
        count: usize,
        rows: usize,
        cols: usize,
        too_large: bool,
    },
}

/// What a probe needs to know and returns: position (detection px), spacing (detection px),
/// expected polarity sign and local axes; the refined position (detection px) if accepted.
pub(crate) type Probe<'a> =
    dyn FnMut([f32; 2], f32, f32, ([f32; 2], [f32; 2])) -> Option<[f32; 2]> + 'a;

/// Reusable state of the assembly.
#[derive(Debug, Default)]
pub(crate) struct Assembler {
    used: Vec<bool>,
    taken: Vec<bool>,
    grid: Grid,
    preds: Vec<([f32; 2], f32)>,
    failed: Vec<bool>,
}

/// `true` if a rows × cols extent fits inside the board in either orientation.
fn fits(board: BoardSize, rows: usize, cols: usize) -> bool {
    (rows <= board.rows() && cols <= board.cols()) || (rows <= board.cols() && cols <= board.rows())
}

/// `true` if a rows × cols extent is exactly the board in either orientation.
fn matches(board: BoardSize, rows: usize, cols: usize) -> bool {
    (rows, cols) == (board.rows(), board.cols()) || (rows, cols) == (board.cols(), board.rows())
}

impl Assembler {
    /// Finds the board's grid among `cands` (strongest first). `sample(p)` reads the smoothed
    /// detection image; `probe` refines a predicted position.
    pub(crate) fn assemble(
        &mut self,
        cands: &[Candidate],
        buckets: &Buckets,
        board: BoardSize,
        sample: &dyn Fn([f32; 2]) -> f32,
        probe: &mut Probe<'_>,
    ) -> GridOutcome {
        self.taken.clear();
        self.taken.resize(cands.len(), false);
        let cap = board.cols().max(board.rows()) + 1;
        let mut best = GridOutcome::Incomplete {
            grid: None,
            count: 0,
            rows: 0,
            cols: 0,
            too_large: false,
        };
        let mut best_count = 0usize;
        let mut seeds = 0usize;
        for seed in 0..cands.len() {
            if seeds >= SEED_LIMIT {
                break;
            }
            if self.taken.get(seed).copied().unwrap_or(true) {
                continue;
            }
            seeds += 1;
            let Some(quad) = seed_cell(cands, seed, sample) else {
                continue;
            };
            let [Some(ca), Some(cb), Some(cc)] = [quad[0], quad[1], quad[2]].map(|k| cands.get(k))
            else {
                continue;
            };
            self.used.clear();
            self.used.resize(cands.len(), false);
            self.grid.reset(cap as i32 + 1);
            self.grid.s0 = ca.mixed(sub(cb.p, ca.p), sub(cc.p, ca.p)).signum();
            for (k, (i, j)) in quad.into_iter().zip([(0, 0), (0, 1), (1, 0), (1, 1)]) {
                if let Some(cand) = cands.get(k) {
                    self.grid.set(
                        i,
                        j,
                        Cell {
                            p: cand.p,
                            cand: Some(k),
                        },
                    );
                }
                if let Some(u) = self.used.get_mut(k) {
                    *u = true;
                }
            }
            self.grow(cands, buckets, cap, sample);
            self.trim(board, sample);
            for cell in self.grid.cells.iter().flatten() {
                if let Some(t) = cell.cand.and_then(|k| self.taken.get_mut(k)) {
                    *t = true;
                }
            }
            let (rows, cols) = self.grid.dims();
            if fits(board, rows, cols) && self.grid.count >= 4 {
                self.complete(board, probe);
            }
            let (rows, cols) = self.grid.dims();
            if matches(board, rows, cols) && self.grid.count == board.corner_count() {
                return GridOutcome::Complete(std::mem::take(&mut self.grid));
            }
            if self.grid.count > best_count {
                best_count = self.grid.count;
                best = GridOutcome::Incomplete {
                    grid: Some(self.grid.clone()),
                    count: self.grid.count,
                    rows,
                    cols,
                    too_large: !fits(board, rows, cols),
                };
            }
        }
        best
    }

    /// A grid one or two lines larger than the board often has a false line along the board's
    /// edge (the outer squares against a dark frame beyond a thin white margin look like
    /// X-junctions when squares are small). Drop an end line whose ring asymmetry is clearly
    /// worse than the grid's typical corner; a board that is really larger keeps good lines
    /// at both ends and stays too large.
    fn trim(&mut self, board: BoardSize, sample: &dyn Fn([f32; 2]) -> f32) {
        for _ in 0..MAX_TRIMMED_LINES {
            let (rows, cols) = self.grid.dims();
            if fits(board, rows, cols) {
                return;
            }
            let excess = |tr: usize, tc: usize| rows.saturating_sub(tr) + cols.saturating_sub(tc);
            let (tr, tc) =
                if excess(board.rows(), board.cols()) <= excess(board.cols(), board.rows()) {
                    (board.rows(), board.cols())
                } else {
                    (board.cols(), board.rows())
                };
            if excess(tr, tc) > MAX_TRIMMED_LINES {
                return;
            }
            let quality = |i: i32, j: i32| {
                let (Some(p), Some(s)) = (self.grid.pos(i, j), self.grid.spacing_at(i, j)) else {
                    return None;
                };
                Some(ring_asymmetry(sample, p, s).unwrap_or(1.0))
            };
            let mut all: Vec<f32> = Vec::with_capacity(self.grid.count);
            for i in self.grid.imin..=self.grid.imax {
                for j in self.grid.jmin..=self.grid.jmax {
                    all.extend(quality(i, j));
                }
            }
            all.sort_by(f32::total_cmp);
            let typical = all.get(all.len() / 2).copied().unwrap_or(0.0);
            let line_mean = |row: bool, k: i32| {
                let (lo, hi) = if row {
                    (self.grid.jmin, self.grid.jmax)
                } else {
                    (self.grid.imin, self.grid.imax)
                };
                let v: Vec<f32> = (lo..=hi)
                    .filter_map(|m| if row { quality(k, m) } else { quality(m, k) })
                    .collect();
                if v.is_empty() {
                    0.0
                } else {
                    v.iter().sum::<f32>() / v.len() as f32
                }
            };
            let row = rows > tr;
            let (first, last) = if row {
                (self.grid.imin, self.grid.imax)
            } else {
                (self.grid.jmin, self.grid.jmax)
            };
            let (qf, ql) = (line_mean(row, first), line_mean(row, last));
            let (line, q) = if qf >= ql { (first, qf) } else { (last, ql) };
            if !(q > TRIM_RELATIVE * typical && q > TRIM_MIN_ASYMMETRY) {
                return;
            }
            self.grid.remove_line(row, line);
        }
    }

    /// Grows the grid with candidates until nothing more matches.
    fn grow(
        &mut self,
        cands: &[Candidate],
        buckets: &Buckets,
        cap: usize,
        sample: &dyn Fn([f32; 2]) -> f32,
    ) {
        loop {
            let mut added = self.sweep(cands, buckets, cap, false, sample);
            if added == 0 {
                added = self.sweep(cands, buckets, cap, true, sample);
            }
            if added == 0 {
                break;
            }
        }
    }

    /// One pass over the empty cells bordering the grid; returns how many were filled.
    fn sweep(
        &mut self,
        cands: &[Candidate],
        buckets: &Buckets,
        cap: usize,
        linear: bool,
        sample: &dyn Fn([f32; 2]) -> f32,
    ) -> usize {
        let mut added = 0;
        let (i0, i1, j0, j1) = (
            self.grid.imin - 1,
            self.grid.imax + 1,
            self.grid.jmin - 1,
            self.grid.jmax + 1,
        );
        let mut preds = std::mem::take(&mut self.preds);
        for i in i0..=i1 {
            for j in j0..=j1 {
                if self.grid.get(i, j).is_some() {
                    continue;
                }
                let (r, c) = self.grid.dims_with(i, j);
                if r > cap || c > cap {
                    continue;
                }
                let is_parallelogram = self.grid.predictions(i, j, linear, &mut preds);
                // A parallelogram that finds nothing: the local homography, computed only then.
                let parallelogram = preds.first().filter(|_| is_parallelogram).map(|&(_, s)| s);
                let grid = &self.grid;
                let fallback = std::iter::once_with(|| {
                    parallelogram
                        .and_then(|s| grid.local_homography_prediction(i, j).map(|p| (p, s)))
                })
                .flatten();
                let mut hit: Option<usize> = None;
                for (p, spacing) in preds.iter().copied().chain(fallback) {
                    if !(spacing >= MIN_SPACING) {
                        continue;
                    }
                    let Some((ej, ei)) = grid.axes(i, j, p) else {
                        continue;
                    };
                    let want = grid.expected_sign(i, j);
                    let radius = MATCH_FRACTION * spacing;
                    // The strongest valid candidate: a real corner dominates weak saddles nearby.
                    let mut found: Option<(usize, f32)> = None;
                    buckets.for_each_near(p, radius, |k| {
                        if self.used.get(k).copied().unwrap_or(true) {
                            return;
                        }
                        let Some(cand) = cands.get(k) else {
                            return;
                        };
                        let d = norm(sub(cand.p, p));
                        if d > radius
                            || cand.mixed(ej, ei) * want <= 0.0
                            || !ring_is_x_junction(sample, cand.p, spacing)
                        {
                            return;
                        }
                        if found.is_none_or(|(_, bs)| cand.strength > bs) {
                            found = Some((k, cand.strength));
                        }
                    });
                    if let Some((k, _)) = found {
                        hit = Some(k);
                        break;
                    }
                }
                if let Some(k) = hit {
                    if let Some(cand) = cands.get(k) {
                        self.grid.set(
                            i,
                            j,
                            Cell {
                                p: cand.p,
                                cand: Some(k),
                            },
                        );
                    }
                    if let Some(u) = self.used.get_mut(k) {
                        *u = true;
                    }
                    added += 1;
                }
            }
        }
        self.preds = preds;
        added
    }

    /// Fills holes and missing rows by probing predicted positions, within the board's size.
    fn complete(&mut self, board: BoardSize, probe: &mut Probe<'_>) {
        let mut budget = 3 * board.corner_count();
        let mut preds = std::mem::take(&mut self.preds);
        // Cells already probed without success are not retried (the grid only grows, but a
        // failed probe rarely succeeds with a slightly different prediction).
        let mut failed = std::mem::take(&mut self.failed);
        failed.clear();
        failed.resize(self.grid.cells.len(), false);
        loop {
            let mut added = 0;
            for linear in [false, true] {
                let (i0, i1, j0, j1) = (
                    self.grid.imin - 1,
                    self.grid.imax + 1,
                    self.grid.jmin - 1,
                    self.grid.jmax + 1,
                );
                for i in i0..=i1 {
                    for j in j0..=j1 {
                        let tried = self
                            .grid
                            .index(i, j)
                            .and_then(|k| failed.get(k).copied())
                            .unwrap_or(true);
                        if budget == 0 || tried || self.grid.get(i, j).is_some() {
                            continue;
                        }
                        let (r, c) = self.grid.dims_with(i, j);
                        if !fits(board, r, c) {
                            continue;
                        }
                        self.grid.predictions(i, j, linear, &mut preds);
                        let Some(&(p, spacing)) = preds.first() else {
                            continue;
                        };
                        if !(spacing >= MIN_SPACING) {
                            continue;
                        }
                        let Some(axes) = self.grid.axes(i, j, p) else {
                            continue;
                        };
                        budget -= 1;
                        let want = self.grid.expected_sign(i, j);
                        match probe(p, spacing, want, axes) {
                            Some(q) => {
                                self.grid.set(i, j, Cell { p: q, cand: None });
                                added += 1;
                            }
                            None => {
                                if let Some(f) =
                                    self.grid.index(i, j).and_then(|k| failed.get_mut(k))
                                {
                                    *f = true;
                                }
                            }
                        }
                    }
                }
                if added > 0 {
                    break;
                }
            }
            if added == 0 || budget == 0 {
                break;
            }
        }
        self.preds = preds;
        self.failed = failed;
    }
}

/// The smallest valid checker cell with `seed` as one corner: `[A, B, C, D]` for cells
/// (0,0), (0,1), (1,0), (1,1).
fn seed_cell(
    cands: &[Candidate],
    seed: usize,
    sample: &dyn Fn([f32; 2]) -> f32,
) -> Option<[usize; 4]> {
    let a = cands.get(seed)?;
    // The nearest neighbours, by brute force (the candidate list is capped).
    let mut near: [(f32, usize); SEED_NEIGHBOURS] = [(f32::INFINITY, usize::MAX); SEED_NEIGHBOURS];
    for (k, c) in cands.iter().enumerate() {
        if k == seed {
            continue;
        }
        let d = norm(sub(c.p, a.p));
        if !(d >= MIN_SPACING) || !(c.strength >= SEED_MIN_RELATIVE_STRENGTH * a.strength) {
            continue;
        }
        if let Some(last) = near.last_mut() {
            // The ring test, with the distance to the seed as the spacing, only for candidates
            // that would enter the list.
            if d < last.0 && ring_is_x_junction(sample, c.p, d) {
                *last = (d, k);
                near.sort_by(|x, y| x.0.total_cmp(&y.0));
            }
        }
    }
    let mut best: Option<(f32, [usize; 4])> = None;
    for &(db, b) in &near {
        let Some(cb) = cands.get(b) else { continue };
        for &(dc, c) in &near {
            if b == c {
                continue;
            }
            let Some(cc) = cands.get(c) else { continue };
            let (e1, e2) = (sub(cb.p, a.p), sub(cc.p, a.p));
            let cross = e1[0] * e2[1] - e1[1] * e2[0];
            if cross <= 0.0 {
                continue;
            }
            let cos = (e1[0] * e2[0] + e1[1] * e2[1]) / (db * dc);
            if cos.abs() > SEED_MAX_COS || db > SEED_MAX_ASPECT * dc || dc > SEED_MAX_ASPECT * db {
                continue;
            }
            let ma = a.mixed(e1, e2);
            if !(ma * cb.mixed(e1, e2) < 0.0 && ma * cc.mixed(e1, e2) < 0.0) {
                continue;
            }
            let pd = sub(add(cb.p, cc.p), a.p);
            let radius = MATCH_FRACTION * db.min(dc);
            let mut dbest: Option<(usize, f32)> = None;
            for &(_, k) in &near {
                if k == b || k == c {
                    continue;
                }
                let Some(ck) = cands.get(k) else { continue };
                let dd = norm(sub(ck.p, pd));
                if dd <= radius && ck.mixed(e1, e2) * ma > 0.0 && dbest.is_none_or(|(_, x)| dd < x)
                {
                    dbest = Some((k, dd));
                }
            }
            let Some((d, _)) = dbest else { continue };
            let Some(cd) = cands.get(d) else { continue };
            let spacing = db.min(dc);
            if ![a.p, cb.p, cc.p, cd.p]
                .iter()
                .all(|&p| ring_is_x_junction(sample, p, spacing))
            {
                continue;
            }
            // The cell's centre has the colour the polarity predicts.
            let centre = [
                0.25 * (a.p[0] + cb.p[0] + cc.p[0] + cd.p[0]),
                0.25 * (a.p[1] + cb.p[1] + cc.p[1] + cd.p[1]),
            ];
            let mean = 0.25 * (sample(a.p) + sample(cb.p) + sample(cc.p) + sample(cd.p));
            if (sample(centre) - mean) * ma <= 0.0 {
                continue;
            }
            if best.is_none_or(|(area, _)| cross < area) {
                best = Some((cross, [seed, b, c, d]));
            }
        }
    }
    best.map(|(_, q)| q)
}

#[inline]
pub(crate) fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
pub(crate) fn add(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline]
pub(crate) fn norm(a: [f32; 2]) -> f32 {
    a[0].hypot(a[1])
}
