//! Corner ordering: mapping a found grid onto the board's rows and columns.
//!
//! The rules are documented in the [parent module](super#corner-ordering). Of the eight ways
//! (transpose × two flips) to lay a grid of the right size onto the board, this keeps those
//! that (1) give W corners per row and (2) are *not mirrored* (the image of board +x turned
//! towards board +y is clockwise on screen, as for a board seen from its printed side), then
//! (3) prefers those whose first cell is dark, and (4) breaks any remaining tie with the
//! corner nearest to pixel (0, 0).

use super::BoardSize;
use super::grid::{Grid, sub};

/// Board (row r, col c) → grid (row, col) offsets from the grid's minimum corner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Layout {
    transpose: bool,
    flip_rows: bool,
    flip_cols: bool,
}

impl Layout {
    fn grid_index(self, r: usize, c: usize, grows: usize, gcols: usize) -> (usize, usize) {
        let (a, b) = if self.transpose { (c, r) } else { (r, c) };
        let a = if self.flip_rows { grows - 1 - a } else { a };
        let b = if self.flip_cols { gcols - 1 - b } else { b };
        (a, b)
    }
}

/// The complete grid's corners in board order (row-major, W per row), at detection scale.
/// `sample(p)` reads the smoothed detection image. Returns `None` if the grid is not the
/// board's size or not complete.
pub(crate) fn board_order(
    grid: &Grid,
    board: BoardSize,
    sample: &dyn Fn([f32; 2]) -> f32,
) -> Option<Vec<[f32; 2]>> {
    let (grows, gcols) = grid.dims();
    let (w, h) = (board.cols(), board.rows());
    let at = |a: usize, b: usize| grid.pos(grid.imin + a as i32, grid.jmin + b as i32);
    let mut best: Option<(Layout, bool, f32)> = None; // (layout, dark first cell, |p0|²)
    for transpose in [false, true] {
        let (need_r, need_c) = if transpose { (w, h) } else { (h, w) };
        if (grows, gcols) != (need_r, need_c) {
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
                // Handedness and colour vote over all cells.
                let (mut hand, mut vote) = (0.0f64, 0.0f64);
                for r in 0..h - 1 {
                    for c in 0..w - 1 {
                        let (p00, p01, p10, p11) =
                            (p(r, c)?, p(r, c + 1)?, p(r + 1, c)?, p(r + 1, c + 1)?);
                        let (ec, er) = (sub(p01, p00), sub(p10, p00));
                        hand += f64::from(ec[0] * er[1] - ec[1] * er[0]);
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
                if !(hand > 0.0) {
                    continue;
                }
                let dark = vote < 0.0;
                let p0 = p(0, 0)?;
                let dist = p0[0] * p0[0] + p0[1] * p0[1];
                let better = match best {
                    None => true,
                    Some((_, bdark, bdist)) => (dark && !bdark) || (dark == bdark && dist < bdist),
                };
                if better {
                    best = Some((layout, dark, dist));
                }
            }
        }
    }
    let (layout, _, _) = best?;
    let mut out = Vec::with_capacity(board.corner_count());
    for r in 0..h {
        for c in 0..w {
            let (a, b) = layout.grid_index(r, c, grows, gcols);
            out.push(at(a, b)?);
        }
    }
    Some(out)
}
