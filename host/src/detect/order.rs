//! Corner labelling: mapping a found grid onto the board's rows and columns.
//!
//! The rules are documented in the [parent module](super#corner-ordering) (full boards) and
//! [there](super#partial-boards) (partial ones). Of the eight ways (transpose × two flips) to
//! lay a grid onto the board, this keeps those that (1) fit inside the board with W corners per
//! row and (2) are *not mirrored* (the image of board +x turned towards board +y is clockwise
//! on screen, as for a board seen from its printed side), then places the grid at an offset
//! inside the board and (3) prefers the layouts whose cell inside corner (0, 0) is dark, then
//! (for a partial grid, whose extent may fit either way) the one whose rows run closer to the
//! image's x axis, and (4) breaks any remaining tie with the first corner nearest to pixel
//! (0, 0).

use super::grid::{Grid, sub};
use super::{BoardIndex, BoardSize};

/// Board (row r, col c) → grid (row, col) offsets from the grid's minimum corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Layout {
    transpose: bool,
    flip_rows: bool,
    flip_cols: bool,
}

impl Layout {
    /// Grid offsets `(a, b)` of the grid-local board position `(r, c)` (both measured from
    /// the grid's own extent, `0..rows` × `0..cols` in board orientation).
    fn grid_index(self, r: usize, c: usize, grows: usize, gcols: usize) -> (usize, usize) {
        let (a, b) = if self.transpose { (c, r) } else { (r, c) };
        let a = if self.flip_rows { grows - 1 - a } else { a };
        let b = if self.flip_cols { gcols - 1 - b } else { b };
        (a, b)
    }
}

/// One way to lay the grid on the board, with what decides between the ways.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    layout: Layout,
    /// Board (row, col) of the grid's first local corner.
    offset: (usize, usize),
    /// The cell inside board corner (0, 0) is dark.
    dark: bool,
    /// |cos| of the angle between the board rows and the image x axis (partial grids only).
    along_x: f32,
    /// Squared distance from pixel (0, 0) of the first corner in board order.
    dist: f32,
}

/// The grid's corners with their board indices, in board order (row-major), at detection
/// scale. `sample(p)` reads the smoothed detection image. `None` when no layout fits inside
/// the board without mirroring (or the grid has no complete cell to judge it by).
pub(crate) fn label(
    grid: &Grid,
    board: BoardSize,
    sample: &dyn Fn([f32; 2]) -> f32,
) -> Option<Vec<(BoardIndex, [f32; 2])>> {
    let (grows, gcols) = grid.dims();
    let (w, h) = (board.cols(), board.rows());
    let at = |a: usize, b: usize| grid.pos(grid.imin + a as i32, grid.jmin + b as i32);
    let full_extent = (grows, gcols) == (h, w) || (grows, gcols) == (w, h);
    let mut best: Option<Candidate> = None;
    for transpose in [false, true] {
        // Extent in board orientation: rows × cols.
        let (er, ec) = if transpose {
            (gcols, grows)
        } else {
            (grows, gcols)
        };
        if er > h || ec > w || er == 0 || ec == 0 {
            continue;
        }
        for flip_rows in [false, true] {
            for flip_cols in [false, true] {
                let layout = Layout {
                    transpose,
                    flip_rows,
                    flip_cols,
                };
                let p = |r: usize, c: usize| {
                    let (a, b) = layout.grid_index(r, c, grows, gcols);
                    at(a, b)
                };
                // Handedness, colour vote and row direction over the complete cells.
                let (mut hand, mut vote) = (0.0f64, 0.0f64);
                let mut row_dir = [0.0f32; 2];
                let mut cells = 0usize;
                for r in 0..er.saturating_sub(1) {
                    for c in 0..ec.saturating_sub(1) {
                        let (Some(p00), Some(p01), Some(p10), Some(p11)) =
                            (p(r, c), p(r, c + 1), p(r + 1, c), p(r + 1, c + 1))
                        else {
                            continue;
                        };
                        cells += 1;
                        let (ec_, er_) = (sub(p01, p00), sub(p10, p00));
                        hand += f64::from(ec_[0] * er_[1] - ec_[1] * er_[0]);
                        row_dir = [row_dir[0] + ec_[0], row_dir[1] + ec_[1]];
                        let centre = [
                            0.25 * (p00[0] + p01[0] + p10[0] + p11[0]),
                            0.25 * (p00[1] + p01[1] + p10[1] + p11[1]),
                        ];
                        let corners =
                            0.25 * (sample(p00) + sample(p01) + sample(p10) + sample(p11));
                        let d = f64::from(sample(centre) - corners);
                        vote += if (r + c) % 2 == 0 { d } else { -d };
                    }
                }
                if cells == 0 || !(hand > 0.0) {
                    continue;
                }
                // The grid's local cell (0, 0) is dark when the vote is negative; on the board
                // cell (r0 + r, c0 + c) is dark iff r0 + r + c0 + c is even, so the offset's
                // parity must be even exactly when the local cell (0, 0) is dark.
                let local_dark = vote < 0.0;
                let want_even = local_dark;
                let mut offset = None;
                'search: for r0 in 0..=h - er {
                    for c0 in 0..=w - ec {
                        if ((r0 + c0) % 2 == 0) == want_even {
                            offset = Some((r0, c0));
                            break 'search;
                        }
                    }
                }
                let (offset, dark) = match offset {
                    Some(o) => (o, true),
                    None => ((0, 0), false),
                };
                let norm = row_dir[0].hypot(row_dir[1]);
                let along_x = if full_extent || !(norm > 0.0) {
                    0.0
                } else {
                    (row_dir[0] / norm).abs()
                };
                let first = (0..er)
                    .flat_map(|r| (0..ec).map(move |c| (r, c)))
                    .find_map(|(r, c)| p(r, c));
                let dist = first.map_or(f32::INFINITY, |q| q[0] * q[0] + q[1] * q[1]);
                let cand = Candidate {
                    layout,
                    offset,
                    dark,
                    along_x,
                    dist,
                };
                let better = match best {
                    None => true,
                    Some(b) => {
                        (cand.dark, along_x_step(cand.along_x), -cand.dist)
                            > (b.dark, along_x_step(b.along_x), -b.dist)
                    }
                };
                if better {
                    best = Some(cand);
                }
            }
        }
    }
    let b = best?;
    let (er, ec) = if b.layout.transpose {
        (gcols, grows)
    } else {
        (grows, gcols)
    };
    let mut out = Vec::with_capacity(grid.count);
    for r in 0..er {
        for c in 0..ec {
            let (a, bb) = b.layout.grid_index(r, c, grows, gcols);
            if let Some(q) = at(a, bb) {
                out.push((
                    BoardIndex {
                        row: b.offset.0 + r,
                        col: b.offset.1 + c,
                    },
                    q,
                ));
            }
        }
    }
    Some(out)
}

/// Row-direction preference in steps of 0.1 of |cos|, so that a nearly diagonal board does
/// not flip its labelling on rounding; ties go to the distance rule.
fn along_x_step(along_x: f32) -> f32 {
    (along_x * 10.0).round()
}
