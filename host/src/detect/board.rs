//! [`BoardSize`]: the number of inner corners of a checkerboard, and its `WxH` spelling.

use std::fmt;
use std::str::FromStr;

/// The inner-corner count of a checkerboard: `cols` (W) corners in each row, `rows` (H) rows.
///
/// A board of W×H inner corners has (W + 1) × (H + 1) squares. Both counts are at least
/// [`BoardSize::MIN_CORNERS_PER_SIDE`] and at most [`BoardSize::MAX_CORNERS_PER_SIDE`], and W·H
/// is at most [`BoardSize::MAX_CORNERS`].
///
/// ```
/// use obscura::detect::BoardSize;
/// let b: BoardSize = "9x6".parse().unwrap();
/// assert_eq!((b.cols(), b.rows(), b.corner_count()), (9, 6, 54));
/// assert_eq!(b.to_string(), "9x6");
/// assert!("1x6".parse::<BoardSize>().is_err());
/// assert!("9by6".parse::<BoardSize>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BoardSize {
    cols: usize,
    rows: usize,
}

/// A board size that cannot be used (see [`BoardSize::new`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("invalid board size {spelling:?}: {problem}")]
pub struct BoardSizeError {
    /// What was given.
    pub spelling: String,
    /// What is wrong with it.
    pub problem: &'static str,
}

impl BoardSize {
    /// Fewest inner corners along either side: 2 (one full square between two rows of corners).
    pub const MIN_CORNERS_PER_SIDE: usize = 2;
    /// Most inner corners along either side: 200 (the detector's grid is a dense square array
    /// of about (2·200)² cells).
    pub const MAX_CORNERS_PER_SIDE: usize = 200;
    /// Most inner corners in total: 10 000 (a 100×100 board), far beyond any printed target;
    /// keeps the detector's per-board work and memory bounded.
    pub const MAX_CORNERS: usize = 10_000;

    /// A board of `cols` (W) × `rows` (H) inner corners.
    ///
    /// # Errors
    /// [`BoardSizeError`] if a side has fewer than [`Self::MIN_CORNERS_PER_SIDE`] or more than
    /// [`Self::MAX_CORNERS_PER_SIDE`] corners, or the total exceeds [`Self::MAX_CORNERS`].
    ///
    /// ```
    /// use obscura::detect::BoardSize;
    /// assert_eq!(BoardSize::new(9, 6).unwrap().corner_count(), 54);
    /// assert!(BoardSize::new(9, 1).is_err());
    /// assert!(BoardSize::new(201, 2).is_err());
    /// ```
    pub fn new(cols: usize, rows: usize) -> Result<Self, BoardSizeError> {
        let err = |problem| BoardSizeError {
            spelling: format!("{cols}x{rows}"),
            problem,
        };
        if cols < Self::MIN_CORNERS_PER_SIDE || rows < Self::MIN_CORNERS_PER_SIDE {
            return Err(err("each side needs at least 2 inner corners"));
        }
        if cols > Self::MAX_CORNERS_PER_SIDE || rows > Self::MAX_CORNERS_PER_SIDE {
            return Err(err("a side has more than 200 inner corners"));
        }
        match cols.checked_mul(rows) {
            Some(n) if n <= Self::MAX_CORNERS => Ok(Self { cols, rows }),
            _ => Err(err("more than 10000 inner corners")),
        }
    }

    /// W: inner corners per row.
    #[must_use]
    #[inline]
    pub fn cols(self) -> usize {
        self.cols
    }

    /// H: rows of inner corners.
    #[must_use]
    #[inline]
    pub fn rows(self) -> usize {
        self.rows
    }

    /// W·H.
    #[must_use]
    #[inline]
    pub fn corner_count(self) -> usize {
        self.cols * self.rows
    }

    /// `true` when the checker colours single out one of the two 180°-related readings of the
    /// board, i.e. W + H is odd (see the [ordering rules](super#corner-ordering)).
    #[must_use]
    #[inline]
    pub fn colour_disambiguates(self) -> bool {
        (self.cols + self.rows) % 2 == 1
    }
}

impl fmt::Display for BoardSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.cols, self.rows)
    }
}

impl FromStr for BoardSize {
    type Err = BoardSizeError;

    /// Parses `WxH` (also `W×H` or `WXH`), e.g. `9x6`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |problem| BoardSizeError {
            spelling: s.to_owned(),
            problem,
        };
        let t = s.trim();
        let mut parts = t.split(['x', 'X', '×']);
        let (Some(w), Some(h), None) = (parts.next(), parts.next(), parts.next()) else {
            return Err(err("expected WxH, e.g. 9x6"));
        };
        let (Ok(w), Ok(h)) = (w.trim().parse::<usize>(), h.trim().parse::<usize>()) else {
            return Err(err("W and H must be positive integers, e.g. 9x6"));
        };
        Self::new(w, h).map_err(|e| BoardSizeError {
            spelling: s.to_owned(),
            problem: e.problem,
        })
    }
}
