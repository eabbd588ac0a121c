//! The image grid on which two cameras are compared.

use obscura_core::linalg::Point2;

/// Columns of the comparison grid, whatever the image width.
pub const GRID_COLS: usize = 64;

/// The comparison grid of an image of `width × height` pixels: [`GRID_COLS`] columns and as
/// many rows as keep the spacing about equal in x and y, spaced evenly from the first pixel
/// centre to the last, in the pixel frame where (0, 0) is the centre of the top-left pixel:
///
/// x_j = (w − 1)·j/(C − 1), j = 0 … C − 1;  y_i = (h − 1)·i/(R − 1), i = 0 … R − 1,
/// R = max(2, round((C − 1)·(h − 1)/(w − 1)) + 1).
///
/// (1280×960 and 640×480 both give 64 × 48 = 3072 pixels, every 20.3 or 10.1 px.) Why this
/// grid: it reaches the four image corners, where no board is ever seen whole and a distortion
/// fit errs most; every sample is a pixel centre, a point the image measures (the outer pixel
/// edges at −0.5 and w − 0.5 lie half a pixel beyond it, outside some lenses' valid region);
/// the count is the same for every image size, so figures of two cameras compare across
/// resolutions; and 3072 samples find the worst pixel of a distortion field that varies over
/// hundreds of pixels while keeping the rotation fit of [`super::Alignment::BestRotation`]
/// cheap. An image 1 pixel wide (or high) has the one column (row) at 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ComparisonGrid {
    /// Columns.
    pub cols: usize,
    /// Rows.
    pub rows: usize,
    /// `[width, height]` of the image (px).
    pub image_size: [usize; 2],
}

impl ComparisonGrid {
    /// The grid of an image of `[width, height]` pixels (type docs).
    #[must_use]
    pub fn for_image(image_size: [usize; 2]) -> Self {
        let [w, h] = image_size.map(|v| v.max(1));
        let cols = if w > 1 { GRID_COLS } else { 1 };
        let rows = if h > 1 {
            let spans = if w > 1 {
                (GRID_COLS - 1) as f64 * (h - 1) as f64 / (w - 1) as f64
            } else {
                (GRID_COLS - 1) as f64
            };
            (spans.round() as usize + 1).max(2)
        } else {
            1
        };
        Self {
            cols,
            rows,
            image_size,
        }
    }

    /// Number of grid pixels.
    #[must_use]
    pub const fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Whether the grid has no pixel (never, for [`ComparisonGrid::for_image`]).
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid pixels, row by row from the top (type docs).
    pub fn pixels(&self) -> impl Iterator<Item = Point2<f64>> + '_ {
        let at = |k: usize, count: usize, size: usize| {
            if count > 1 {
                (size.max(1) - 1) as f64 * k as f64 / (count - 1) as f64
            } else {
                0.0
            }
        };
        let [w, h] = self.image_size;
        (0..self.rows).flat_map(move |i| {
            (0..self.cols).map(move |j| Point2::new(at(j, self.cols, w), at(i, self.rows, h)))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_spans_the_pixel_centres_corner_to_corner() {
        let g = ComparisonGrid::for_image([1280, 960]);
        assert_eq!((g.cols, g.rows), (64, 48));
        let p: Vec<_> = g.pixels().collect();
        assert_eq!(p.len(), g.len());
        assert_eq!((p[0].x, p[0].y), (0.0, 0.0));
        let last = p[p.len() - 1];
        assert_eq!((last.x, last.y), (1279.0, 959.0));
        // Spacing about equal in x and y: 1279/63 = 20.30 px against 959/47 = 20.40 px.
        assert!((1279.0 / 63.0 / (959.0 / 47.0_f64) - 1.0).abs() < 0.01);
        assert_eq!(ComparisonGrid::for_image([640, 480]).len(), 3072);
    }

    #[test]
    fn degenerate_images_have_one_row_or_column() {
        let g = ComparisonGrid::for_image([1, 5]);
        assert_eq!(g.cols, 1);
        assert!(g.pixels().all(|p| p.x == 0.0 && p.y <= 4.0));
        assert_eq!(ComparisonGrid::for_image([7, 1]).rows, 1);
    }
}
