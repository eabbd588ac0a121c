//! How much of the image the corners cover: a grid of cells, and the zones left empty.
//!
//! The image is cut into [`GRID_COLS`] columns and as many rows as keep the cells about
//! square; a cell is covered when a used corner lies in it. The distortion is only measured
//! where corners are (mrcal: "cover the whole image including the corners"); outside, it is
//! extrapolated. [`Coverage::warning`] names the 3×3 zones (top-left … bottom-right) that hold
//! no corner at all and warns when less than [`MIN_FRACTION`] of the cells are covered.

/// Columns of the grid.
pub const GRID_COLS: usize = 8;
/// Below this fraction of covered cells, coverage is poor.
pub const MIN_FRACTION: f64 = 0.5;

/// The zones, row-major over a 3×3 split of the image.
const ZONES: [&str; 9] = [
    "top-left",
    "top",
    "top-right",
    "left",
    "centre",
    "right",
    "bottom-left",
    "bottom",
    "bottom-right",
];

/// The coverage of the image by corners.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Grid columns.
    pub cols: usize,
    /// Grid rows.
    pub rows: usize,
    /// Corners per cell, row-major (`rows × cols`).
    pub counts: Vec<usize>,
    /// Fraction of cells with at least one corner.
    pub fraction: f64,
    /// Names of the 3×3 zones without any corner.
    pub empty_zones: Vec<&'static str>,
}

/// The coverage of `pixels` in an image of `size` (module docs).
///
/// ```
/// use obscura::calibrate::coverage::coverage;
/// let c = coverage([640, 480], [[10.0, 10.0], [320.0, 240.0]].iter().copied());
/// assert_eq!(c.counts.iter().sum::<usize>(), 2);
/// assert!(c.empty_zones.contains(&"bottom-right") && !c.empty_zones.contains(&"top-left"));
/// assert!(c.warning().is_some());
/// ```
#[must_use]
pub fn coverage(size: [usize; 2], pixels: impl Iterator<Item = [f64; 2]>) -> Coverage {
    let (w, h) = (size[0].max(1) as f64, size[1].max(1) as f64);
    let cols = GRID_COLS;
    let rows = ((cols as f64 * h / w).round() as usize).clamp(2, 4 * GRID_COLS);
    let mut counts = vec![0usize; rows * cols];
    let mut zone_counts = [0usize; 9];
    let cell = |x: f64, n: usize, extent: f64| -> usize {
        let f = (x + 0.5) / extent;
        ((f * n as f64).floor().max(0.0) as usize).min(n - 1)
    };
    for p in pixels {
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        let (cx, cy) = (cell(p[0], cols, w), cell(p[1], rows, h));
        if let Some(c) = counts.get_mut(cy * cols + cx) {
            *c += 1;
        }
        let (zx, zy) = (cell(p[0], 3, w), cell(p[1], 3, h));
        if let Some(z) = zone_counts.get_mut(zy * 3 + zx) {
            *z += 1;
        }
    }
    let covered = counts.iter().filter(|&&c| c > 0).count();
    let empty_zones = ZONES
        .iter()
        .zip(zone_counts)
        .filter(|(_, n)| *n == 0)
        .map(|(z, _)| *z)
        .collect();
    Coverage {
        cols,
        rows,
        counts,
        fraction: covered as f64 / (rows * cols) as f64,
        empty_zones,
    }
}

impl Coverage {
    /// A warning when coverage is poor or a zone is empty, naming where.
    #[must_use]
    pub fn warning(&self) -> Option<String> {
        let poor = self.fraction < MIN_FRACTION;
        if !poor && self.empty_zones.is_empty() {
            return None;
        }
        let mut s = format!(
            "the corners cover {:.0} % of the image ({}×{} cells)",
            100.0 * self.fraction,
            self.cols,
            self.rows
        );
        if !self.empty_zones.is_empty() {
            s.push_str(&format!(
                "; no corner in the {} of the image",
                self.empty_zones.join(", ")
            ));
        }
        s.push_str(
            ": the distortion there is extrapolated; add views with the board in those parts",
        );
        Some(s)
    }
}
