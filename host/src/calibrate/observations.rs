//! [`Observations`]: the board's points and, per view, the detected corners with their
//! weights — everything the solver reads, independent of where the corners came from
//! (`corners.json`, the detector run on images, or a synthetic scene).
//!
//! A W×H board with square `s` has the points (j·s, i·s, 0) for corner (row i, col j), corner
//! index i·W + j (the detector's order, [`crate::detect`]). A view lists the corners it uses;
//! each has a weight w ≥ 0 that multiplies its squared residual (1 for a plain least-squares
//! fit like OpenCV's; 0 removes it). A view of a [partial board](crate::detect#partial-boards)
//! lists only its visible corners, each with the board point of its own board index
//! ([`Observations::push_view`]); [`View::is_partial`] tells them apart.

use obscura_core::linalg::Point3;

use super::error::CalibrateError;
use crate::detect::{BoardIndex, BoardSize, NotFound};
use crate::formats::corners_json::CornersFile;

/// One observed corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerObservation {
    /// Index of the corner on the board (i·W + j).
    pub index: usize,
    /// The point on the board (board frame, z = 0 on the board plane).
    pub board_point: Point3<f64>,
    /// The detected pixel `[x, y]`.
    pub pixel: [f64; 2],
    /// Weight of its squared residual (≥ 0; 1 for ordinary least squares).
    pub weight: f64,
}

/// The corners of one image.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// The image (path as given), used in reports.
    pub image: String,
    /// The corners used.
    pub corners: Vec<CornerObservation>,
}

impl View {
    /// `true` when the view holds fewer corners than the `board` has (a partial board).
    #[must_use]
    pub fn is_partial(&self, board: BoardSize) -> bool {
        self.corners.len() < board.corner_count()
    }

    /// `"partial: 31 of 54 corners"` for a partial view (what calibrate's per-view line says),
    /// `None` for a full one.
    ///
    /// ```
    /// use obscura::calibrate::Observations;
    /// use obscura::detect::{BoardIndex, BoardSize};
    /// let board = BoardSize::new(3, 2).unwrap();
    /// let mut obs = Observations::new(board, 1.0, [64, 48]).unwrap();
    /// let at = |row, col| BoardIndex { row, col };
    /// obs.push_view("p.png", &[(at(0, 0), [1.0, 1.0]), (at(0, 1), [9.0, 1.0]),
    ///                          (at(1, 1), [9.0, 9.0])]).unwrap();
    /// assert_eq!(obs.views[0].partial_note(board).as_deref(), Some("partial: 3 of 6 corners"));
    /// ```
    #[must_use]
    pub fn partial_note(&self, board: BoardSize) -> Option<String> {
        self.is_partial(board).then(|| {
            format!(
                "partial: {} of {} corners",
                self.corners.len(),
                board.corner_count()
            )
        })
    }

    /// Number of corners with a positive weight.
    #[must_use]
    pub fn n_used(&self) -> usize {
        self.corners.iter().filter(|c| c.weight > 0.0).count()
    }
}

/// An image that was not used, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SkippedImage {
    /// The image.
    pub image: String,
    /// Why (the detector's reason, or the calibrator's).
    pub reason: String,
}

/// Everything the solver reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Observations {
    /// The board.
    pub board: BoardSize,
    /// Square size (board units; it scales only the translations).
    pub square: f64,
    /// `[width, height]` of the images in pixels.
    pub image_size: [usize; 2],
    /// The views.
    pub views: Vec<View>,
}

/// The board point of corner `index` of a `board` with square `square`: (j·s, i·s, 0).
#[must_use]
pub fn board_point(board: BoardSize, square: f64, index: usize) -> Point3<f64> {
    let w = board.cols().max(1);
    let (i, j) = (index / w, index % w);
    Point3::new(j as f64 * square, i as f64 * square, 0.0)
}

impl Observations {
    /// An empty set for a board and image size.
    ///
    /// # Errors
    /// [`CalibrateError::InvalidObservations`] for a square that is not positive and finite
    /// or an empty image size.
    pub fn new(
        board: BoardSize,
        square: f64,
        image_size: [usize; 2],
    ) -> Result<Self, CalibrateError> {
        if !(square.is_finite() && square > 0.0) {
            return Err(CalibrateError::InvalidObservations(format!(
                "square size {square} must be positive and finite"
            )));
        }
        if image_size[0] == 0 || image_size[1] == 0 {
            return Err(CalibrateError::InvalidObservations(
                "image size must be at least 1×1".into(),
            ));
        }
        Ok(Self {
            board,
            square,
            image_size,
            views: Vec::new(),
        })
    }

    /// Adds a view from the full board's pixels in board order (W·H of them), all with
    /// weight 1.
    ///
    /// # Errors
    /// [`CalibrateError::InvalidObservations`] for a wrong count or a non-finite pixel.
    pub fn push_full_view(
        &mut self,
        image: impl Into<String>,
        pixels: &[[f64; 2]],
    ) -> Result<(), CalibrateError> {
        let image = image.into();
        let n = self.board.corner_count();
        if pixels.len() != n {
            return Err(CalibrateError::InvalidObservations(format!(
                "{image}: {} corners, the {} board has {n}",
                pixels.len(),
                self.board
            )));
        }
        if let Some(k) = pixels
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(CalibrateError::InvalidObservations(format!(
                "{image}: corner {k} is not finite"
            )));
        }
        let corners = pixels
            .iter()
            .enumerate()
            .map(|(index, &pixel)| CornerObservation {
                index,
                board_point: board_point(self.board, self.square, index),
                pixel,
                weight: 1.0,
            })
            .collect();
        self.views.push(View { image, corners });
        Ok(())
    }

    /// Adds a view from labelled corners — `(board index, pixel)` in any order, at least one —
    /// all with weight 1: exactly these corners, each with the board point of its index (a
    /// partial board's view; a full board in any order gives the same view as
    /// [`push_full_view`](Self::push_full_view)).
    ///
    /// # Errors
    /// [`CalibrateError::InvalidObservations`] for no corner, an index outside the board, an
    /// index twice or a non-finite pixel.
    ///
    /// ```
    /// use obscura::calibrate::Observations;
    /// use obscura::detect::{BoardIndex, BoardSize};
    /// let mut obs = Observations::new(BoardSize::new(4, 3).unwrap(), 0.5, [64, 48]).unwrap();
    /// obs.push_view("a.png", &[(BoardIndex { row: 2, col: 1 }, [3.0, 4.0]),
    ///                          (BoardIndex { row: 0, col: 3 }, [8.0, 1.0])]).unwrap();
    /// let v = &obs.views[0];
    /// assert_eq!((v.corners[0].index, v.corners[1].index), (3, 9)); // board order
    /// assert_eq!(v.corners[1].board_point, obscura_core::linalg::Point3::new(0.5, 1.0, 0.0));
    /// assert!(obs.push_view("b.png", &[(BoardIndex { row: 3, col: 0 }, [1.0, 1.0])]).is_err());
    /// ```
    pub fn push_view(
        &mut self,
        image: impl Into<String>,
        corners: &[(BoardIndex, [f64; 2])],
    ) -> Result<(), CalibrateError> {
        let image = image.into();
        let bad = |m: String| Err(CalibrateError::InvalidObservations(format!("{image}: {m}")));
        if corners.is_empty() {
            return bad("no corners".into());
        }
        let mut sorted: Vec<(usize, BoardIndex, [f64; 2])> = Vec::with_capacity(corners.len());
        for &(k, pixel) in corners {
            if k.row >= self.board.rows() || k.col >= self.board.cols() {
                return bad(format!(
                    "board index (row {}, col {}) is outside the {} board",
                    k.row, k.col, self.board
                ));
            }
            if !(pixel[0].is_finite() && pixel[1].is_finite()) {
                return bad(format!(
                    "corner (row {}, col {}) is not finite",
                    k.row, k.col
                ));
            }
            sorted.push((k.linear(self.board), k, pixel));
        }
        sorted.sort_by_key(|c| c.0);
        if let Some(w) = sorted.windows(2).find(|w| w[0].0 == w[1].0) {
            return bad(format!(
                "board index (row {}, col {}) appears twice",
                w[0].1.row, w[0].1.col
            ));
        }
        let corners = sorted
            .into_iter()
            .map(|(index, _, pixel)| CornerObservation {
                index,
                board_point: board_point(self.board, self.square, index),
                pixel,
                weight: 1.0,
            })
            .collect();
        self.views.push(View { image, corners });
        Ok(())
    }

    /// The observations of a `corners.json`: every image with a board becomes a view of
    /// exactly its corners — all W·H of a full board, the visible ones of a partial board, each
    /// at the board point of its board index — with weight 1, including those the detector
    /// flagged (σ, residual and status are not read); images without one are returned with the
    /// detector's reason.
    ///
    /// Found boards in images of another size than the most common one are skipped with both
    /// sizes as the reason (one camera, one size).
    ///
    /// # Errors
    /// [`CalibrateError::InvalidObservations`] if no image has a size.
    pub fn from_corners_file(
        file: &CornersFile,
        square: f64,
    ) -> Result<(Self, Vec<SkippedImage>), CalibrateError> {
        // One camera, one size: the most common size among the found boards (the first seen
        // on a tie); a board in an image of another size is skipped with both sizes named, as
        // `obscura calibrate` does for images.
        let mut counts: Vec<([usize; 2], usize)> = Vec::new();
        for e in &file.images {
            if let (Ok(_), Some(s)) = (&e.outcome, e.image_size) {
                match counts.iter_mut().find(|(t, _)| *t == s) {
                    Some((_, n)) => *n += 1,
                    None => counts.push((s, 1)),
                }
            }
        }
        let size = counts
            .iter()
            .fold(None::<([usize; 2], usize)>, |best, &(t, n)| match best {
                Some((_, bn)) if bn >= n => best,
                _ => Some((t, n)),
            })
            .map(|(t, _)| t);
        let size = size
            .or_else(|| file.images.iter().find_map(|e| e.image_size))
            .unwrap_or([0, 0]);
        if size == [0, 0] {
            return Err(CalibrateError::InvalidObservations(
                "no image has a size (no image could be read)".into(),
            ));
        }
        let mut obs = Self::new(file.board, square, size)?;
        let mut skipped = Vec::new();
        for e in &file.images {
            match &e.outcome {
                Ok(_) if e.image_size.is_some_and(|s| s != size) => {
                    let s = e.image_size.unwrap_or(size);
                    skipped.push(SkippedImage {
                        image: e.image.clone(),
                        reason: format!(
                            "image size {}x{} differs from the {}x{} of the other images (one \
                             camera, one size)",
                            s[0], s[1], size[0], size[1]
                        ),
                    });
                }
                Ok(b) => {
                    let labelled: Vec<(BoardIndex, [f64; 2])> =
                        b.iter().map(|(k, c)| (k, c.position)).collect();
                    obs.push_view(e.image.clone(), &labelled)?;
                }
                Err(reason) => skipped.push(SkippedImage {
                    image: e.image.clone(),
                    reason: describe_not_found(reason),
                }),
            }
        }
        Ok((obs, skipped))
    }

    /// Total number of corners with a positive weight.
    #[must_use]
    pub fn n_used(&self) -> usize {
        self.views.iter().map(View::n_used).sum()
    }

    /// (row, col) of board corner `index`.
    #[must_use]
    pub fn row_col(&self, index: usize) -> (usize, usize) {
        let w = self.board.cols().max(1);
        (index / w, index % w)
    }
}

fn describe_not_found(reason: &NotFound) -> String {
    reason.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{BoardCorners, Corner, RefineStatus};
    use crate::formats::corners_json::ImageEntry;

    fn entry(image: &str, size: [usize; 2]) -> ImageEntry {
        let board = BoardSize::new(3, 2).unwrap();
        let corners = (0..6)
            .map(|k| Corner {
                position: [10.0 + 5.0 * (k % 3) as f64, 10.0 + 5.0 * (k / 3) as f64],
                sigma: 0.01,
                residual: 0.0,
                status: RefineStatus::Converged,
            })
            .collect();
        ImageEntry {
            image: image.into(),
            image_size: Some(size),
            outcome: Ok(BoardCorners::full(board, corners).unwrap()),
        }
    }

    /// A board in an image of another size than most is skipped with both sizes named; the
    /// others make the observations (as `obscura calibrate` does for images).
    #[test]
    fn a_board_in_an_image_of_another_size_is_skipped_with_both_sizes() {
        let file = CornersFile {
            board: BoardSize::new(3, 2).unwrap(),
            images: vec![
                entry("a.png", [64, 48]),
                entry("odd.png", [65, 49]),
                entry("b.png", [64, 48]),
            ],
        };
        let (obs, skipped) = Observations::from_corners_file(&file, 1.0).unwrap();
        assert_eq!(obs.image_size, [64, 48]);
        assert_eq!(obs.views.len(), 2);
        assert_eq!(skipped.len(), 1);
        assert_eq!(skipped[0].image, "odd.png");
        assert!(
            skipped[0].reason.contains("65x49") && skipped[0].reason.contains("64x48"),
            "{}",
            skipped[0].reason
        );
    }
}
