//! mrcal's `corners.vnl`: the corners of every view, as `mrcal-calibrate-cameras
//! --corners-cache corners.vnl --corners-cache-has-weights` reads them.
//!
//! ```text
//! # filename x y weight
//! frame-0000.png 127.80748863501607 110.48662334790316 1
//! …                                   W·H rows per image, row-major (W per row)
//! frame-0001.png - - -                a corner that is not used
//! ```
//!
//! One row per board corner, W·H rows per image in Obscura's (and mrcal's) order: corner
//! (row i, col j) is the board point (j·s, i·s, 0). Coordinates are written with 17
//! significant digits, so mrcal reads exactly the `f64` Obscura solved with. The 4th column
//! is the corner's weight (mrcal: weight ≤ 0 or `-` = not observed).
//!
//! File names: mrcal takes the first whitespace-free field as the file name and numbers the
//! frames from the digits in the names, so every view is written as `frame-NNNN.png` (its
//! index in the observations, [`frame_name`]) rather than its own path, which may contain
//! spaces or no digits.

use std::fmt::Write as _;

use crate::calibrate::Observations;

/// The glob that matches every [`frame_name`] (the images argument of
/// `mrcal-calibrate-cameras`).
pub const FRAME_GLOB: &str = "frame-*.png";

/// The name under which view `k` is written.
///
/// ```
/// assert_eq!(obscura::xcheck::vnl::frame_name(7), "frame-0007.png");
/// ```
#[must_use]
pub fn frame_name(k: usize) -> String {
    format!("frame-{k:04}.png")
}

/// The `corners.vnl` text of the views of `obs` (module docs). A corner a view does not
/// list, or lists with weight 0, is written as `- - -`.
///
/// ```
/// use obscura::calibrate::Observations;
/// use obscura::detect::BoardSize;
/// use obscura::xcheck::vnl::to_vnl;
/// let mut obs = Observations::new(BoardSize::new(2, 2).unwrap(), 1.0, [64, 48]).unwrap();
/// obs.push_full_view("a b.png", &[[1.0, 2.0], [3.5, 2.0], [1.0, 4.25], [3.5, 4.25]]).unwrap();
/// obs.views[0].corners[3].weight = 0.0;
/// let text = to_vnl(&obs);
/// assert_eq!(text.lines().nth(1), Some("frame-0000.png 1.0000000000000000e0 2.0000000000000000e0 1"));
/// assert_eq!(text.lines().nth(4), Some("frame-0000.png - - -"));
/// ```
#[must_use]
pub fn to_vnl(obs: &Observations) -> String {
    let n = obs.board.corner_count();
    let mut s = String::from("# filename x y weight\n");
    for (k, view) in obs.views.iter().enumerate() {
        let name = frame_name(k);
        let mut rows: Vec<Option<([f64; 2], f64)>> = vec![None; n];
        for c in &view.corners {
            if let Some(r) = rows.get_mut(c.index)
                && c.weight > 0.0
            {
                *r = Some((c.pixel, c.weight));
            }
        }
        for r in rows {
            match r {
                Some((p, w)) => {
                    let _ = writeln!(s, "{name} {:.16e} {:.16e} {w}", p[0], p[1]);
                }
                None => {
                    let _ = writeln!(s, "{name} - - -");
                }
            }
        }
    }
    s
}
