//! How much of the image the corners cover: a grid of cells, and the zones left empty.
//!
//! The image is cut into [`GRID_COLS`] columns and as many rows as keep the cells about
//! square; a cell is covered when a used corner lies in it. The distortion is only measured
//! where corners are (mrcal: "cover the whole image including the corners"); outside, it is
//! extrapolated. [`Coverage::warning`] names the 3×3 zones (top-left … bottom-right) that hold
//! no corner at all, the bands along the image's edges wider than [`MAX_EMPTY_BAND`] of the
//! image without a corner (a zone can hold a corner while most of it is empty: the bundled
//! photos reach x = 460 of 640, into the right zone, and leave the right 28 % empty), and warns
//! when less than [`MIN_FRACTION`] of the cells are covered. [`Coverage::hull`] is the convex
//! hull of the corners: the region where the fitted camera is measured rather than extrapolated
//! (mrcal's valid-intrinsics region).

/// Columns of the grid.
pub const GRID_COLS: usize = 8;
/// Below this fraction of covered cells, coverage is poor.
pub const MIN_FRACTION: f64 = 0.5;
/// An edge band without corners wider than this fraction of the image's width (left, right)
/// or height (top, bottom) is reported. mrcal and OpenCV's guides ask for corners up to the
/// image's edges; the first 3.5 px are out of reach of the corner refinement, and a careful
/// capture with a 9×6 board still leaves a few % of the width at each edge (the bundled scenes
/// leave 0–8 %); 15 % is a band in which the distortion is clearly extrapolated.
pub const MAX_EMPTY_BAND: f64 = 0.15;

/// The sides of the image, in the order bands are reported, and the name each adds to
/// [`Coverage::empty_zones`].
const EDGES: [(Edge, &str); 4] = [
    (Edge::Left, "left edge"),
    (Edge::Right, "right edge"),
    (Edge::Top, "top edge"),
    (Edge::Bottom, "bottom edge"),
];

/// A side of the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// x = 0.
    Left,
    /// x = width.
    Right,
    /// y = 0.
    Top,
    /// y = height.
    Bottom,
}

/// A band along an edge of the image with no corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmptyBand {
    /// The edge.
    pub edge: Edge,
    /// Its name in [`Coverage::empty_zones`] (`"right edge"`, …).
    pub name: &'static str,
    /// Width of the band as a fraction of the image's width (left/right) or height.
    pub fraction: f64,
    /// Where the band starts (px): the outermost corner's coordinate on that side.
    pub from_px: f64,
}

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
    /// Names of the 3×3 zones without any corner, then of the edges with an empty band
    /// ([`Coverage::empty_bands`]: `"left edge"`, `"right edge"`, `"top edge"`, `"bottom edge"`).
    pub empty_zones: Vec<&'static str>,
    /// Bands along the edges wider than [`MAX_EMPTY_BAND`] without a corner.
    pub empty_bands: Vec<EmptyBand>,
    /// Convex hull of the corners (px), counter-clockwise in image coordinates seen with y
    /// up, without repeated first point; empty without 3 non-collinear corners.
    pub hull: Vec<[f64; 2]>,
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
    let mut used: Vec<[f64; 2]> = Vec::new();
    let cell = |x: f64, n: usize, extent: f64| -> usize {
        let f = (x + 0.5) / extent;
        ((f * n as f64).floor().max(0.0) as usize).min(n - 1)
    };
    for p in pixels {
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        used.push(p);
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
    let mut empty_zones: Vec<&'static str> = ZONES
        .iter()
        .zip(zone_counts)
        .filter(|(_, n)| *n == 0)
        .map(|(z, _)| *z)
        .collect();
    let empty_bands = empty_bands(&used, w, h);
    empty_zones.extend(empty_bands.iter().map(|b| b.name));
    Coverage {
        cols,
        rows,
        counts,
        fraction: covered as f64 / (rows * cols) as f64,
        empty_zones,
        empty_bands,
        hull: convex_hull(&used),
    }
}

/// The edge bands of a `w` × `h` image that `points` leave empty, wider than
/// [`MAX_EMPTY_BAND`]. Pixel centres run from −0.5 to `w − 0.5`: the band beyond the rightmost
/// corner at `x` is `(w − 0.5 − x) / w` of the width. No point: no band is reported (the other
/// warnings say there is nothing).
fn empty_bands(points: &[[f64; 2]], w: f64, h: f64) -> Vec<EmptyBand> {
    if points.is_empty() {
        return Vec::new();
    }
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    EDGES
        .iter()
        .filter_map(|&(edge, name)| {
            let (fraction, from_px) = match edge {
                Edge::Left => ((x0 + 0.5) / w, x0),
                Edge::Right => ((w - 0.5 - x1) / w, x1),
                Edge::Top => ((y0 + 0.5) / h, y0),
                Edge::Bottom => ((h - 0.5 - y1) / h, y1),
            };
            (fraction > MAX_EMPTY_BAND).then_some(EmptyBand {
                edge,
                name,
                fraction,
                from_px,
            })
        })
        .collect()
}

/// The convex hull of `points` (Andrew's monotone chain): vertices in counter-clockwise order
/// for a y-up frame (clockwise on screen, y down), collinear points dropped; fewer than 3
/// vertices (all points on a line) give an empty hull.
#[must_use]
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points
        .iter()
        .copied()
        .filter(|q| q[0].is_finite() && q[1].is_finite())
        .collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return Vec::new();
    }
    // z of (a − o) × (b − o): > 0 for a left turn o → a → b.
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        // The last point of each chain is the first of the other.
        hull.pop();
    }
    if hull.len() < 3 { Vec::new() } else { hull }
}

impl Coverage {
    /// A warning when coverage is poor or a zone is empty, naming where.
    #[must_use]
    pub fn warning(&self) -> Option<String> {
        let poor = self.fraction < MIN_FRACTION;
        if !poor && self.empty_zones.is_empty() {
            return None;
        }
        let zones: Vec<&str> = self
            .empty_zones
            .iter()
            .copied()
            .filter(|z| !self.empty_bands.iter().any(|b| b.name == *z))
            .collect();
        let mut s = format!(
            "the corners cover {:.0} % of the image ({}×{} cells)",
            100.0 * self.fraction,
            self.cols,
            self.rows
        );
        if !zones.is_empty() {
            s.push_str(&format!(
                "; no corner in the {} of the image",
                zones.join(", ")
            ));
        }
        for b in &self.empty_bands {
            let (side, axis) = match b.edge {
                Edge::Left => ("left", "x <"),
                Edge::Right => ("right", "x >"),
                Edge::Top => ("top", "y <"),
                Edge::Bottom => ("bottom", "y >"),
            };
            s.push_str(&format!(
                "; no corner in the {side} {:.0} % of the image ({axis} {:.0} px)",
                100.0 * b.fraction,
                b.from_px
            ));
        }
        s.push_str(
            ": the distortion there is extrapolated; add views with the board in those parts",
        );
        Some(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 9×6 grid of corners spanning `[x0, x1] × [y0, y1]`.
    fn grid(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for r in 0..6 {
            for c in 0..9 {
                v.push([
                    x0 + (x1 - x0) * f64::from(c) / 8.0,
                    y0 + (y1 - y0) * f64::from(r) / 5.0,
                ]);
            }
        }
        v
    }

    #[test]
    fn an_empty_right_band_is_reported_though_every_zone_has_a_corner() {
        // The bundled photos: x = 40…460 of 640, y = 30…450 of 480.
        let c = coverage([640, 480], grid(40.0, 460.0, 30.0, 450.0).into_iter());
        assert_eq!(c.empty_bands.len(), 1, "{:?}", c.empty_bands);
        let band = c.empty_bands[0];
        assert_eq!((band.edge, band.name), (Edge::Right, "right edge"));
        assert!((band.fraction - (639.5 - 460.0) / 640.0).abs() < 1e-12);
        assert_eq!(c.empty_zones, vec!["right edge"]);
        let w = c.warning().expect("a warning");
        assert!(w.contains("right 28 % of the image (x > 460 px)"), "{w}");
    }

    #[test]
    fn corners_up_to_the_edges_leave_no_band() {
        let c = coverage([640, 480], grid(20.0, 620.0, 15.0, 465.0).into_iter());
        assert!(c.empty_bands.is_empty() && c.empty_zones.is_empty());
        assert_eq!(c.warning(), None);
    }

    #[test]
    fn the_hull_is_the_outer_corners_in_order() {
        let c = coverage([640, 480], grid(40.0, 460.0, 30.0, 450.0).into_iter());
        // The grid's four corners; the collinear edge points are dropped.
        assert_eq!(
            c.hull,
            vec![[40.0, 30.0], [460.0, 30.0], [460.0, 450.0], [40.0, 450.0]]
        );
        // Counter-clockwise with y up = positive shoelace area in (x, y) as given.
        let area: f64 = (0..c.hull.len())
            .map(|i| {
                let (a, b) = (c.hull[i], c.hull[(i + 1) % c.hull.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 420.0 * 420.0).abs() < 1e-6, "{area}");
        assert!(convex_hull(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).is_empty());
    }
}
