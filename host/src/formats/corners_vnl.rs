//! mrcal's `corners.vnl`: the corner cache `mrcal-calibrate-cameras --corners-cache` reads.
//! Written from a [`CornersFile`] ([`to_vnl`]) or from the observations `obscura xcheck` hands
//! to mrcal ([`observations_to_vnl`]) by one row writer; read by [`parse_vnl`] / [`read_vnl`].
//!
//! A [vnlog](https://github.com/dkogan/vnlog): `#` comment lines, the first of which names the
//! columns, then one row per corner, whitespace-separated:
//! ```text
//! # filename x y weight
//! right01.jpg 244.97 94.21 1
//! right01.jpg 274.66 92.88 1        … W·H rows per image, row-major (W per row), in the order
//! …                                   of obscura's corners (board point (j·s, i·s, 0))
//! right02.jpg - - -                 an image without a board: one row of `-`
//! ```
//! A [partial board](crate::detect#partial-boards) is written as mrcal stores one: all W·H rows
//! in board order, each corner that is not visible as `filename -1 -1 -1` (mrcal marks an
//! observation to ignore by a negative weight, and a negative coordinate is never a detection).
//! [`VnlImage::board_corners`] and [`VnlFile::to_corners_file`] read such rows back into a
//! partial board with the visible corners and their board indices.
//!
//! The rows of one image are consecutive. A `-` coordinate or weight, a negative coordinate, or
//! (for a `weight` column) a weight ≤ 0 marks a corner that was not detected — mrcal's rules
//! (`mrcal.compute_chessboard_corners`). The fourth column is a `weight` (what [`to_vnl`]
//! writes; pass `--corners-cache-has-weights` to mrcal) or a decimation `level`
//! (weight = 2^−level, what mrgingham writes); [`parse_vnl`] reads either, as the header says,
//! and rows of only `filename x y` (weight 1).
//!
//! The reader is strict: a row with the wrong number of fields, a number that is not finite,
//! an image whose rows are not W·H (or one `-` row), an image that appears in two separate
//! runs of rows, is an error naming the file, the line, the column and the problem.
//!
//! ```
//! use obscura::formats::corners_vnl::{parse_vnl, to_vnl};
//! use obscura::formats::corners_json::{CornersFile, ImageEntry};
//! use obscura::detect::{BoardCorners, BoardSize, Corner, NotFound, RefineStatus};
//! let board = BoardSize::new(2, 2).unwrap();
//! let corner = |x: f64, y: f64| Corner { position: [x, y], sigma: 0.01, residual: 0.0,
//!                                        status: RefineStatus::Converged };
//! let file = CornersFile { board, images: vec![
//!     ImageEntry { image: "a.png".into(), image_size: Some([64, 48]), outcome: Ok(BoardCorners::full(
//!         board, vec![corner(10.0, 10.0), corner(20.0, 10.0),
//!                     corner(10.0, 20.0), corner(20.5, 20.25)]).unwrap()) },
//!     ImageEntry { image: "b.png".into(), image_size: Some([64, 48]),
//!                  outcome: Err(NotFound::NoBoard) },
//! ]};
//! let text = to_vnl(&file).unwrap();
//! assert!(text.starts_with("# filename x y weight\na.png 10 10 1\n"));
//! let back = parse_vnl(&text, "corners.vnl".as_ref(), board).unwrap();
//! assert_eq!(back.images[0].image, "a.png");
//! assert_eq!(back.images[0].corners.as_ref().unwrap()[3], Some(([20.5, 20.25], 1.0)));
//! assert!(back.images[1].corners.is_none());
//! let e = parse_vnl(&text.replace("20.25", "nan"), "corners.vnl".as_ref(), board).unwrap_err();
//! assert_eq!(e.to_string(), "corners.vnl:5: y: \"nan\" is not a finite number");
//! ```
//!
//! A partial board: the corners that are not visible are `-1 -1 -1` rows, and come back as
//! the same partial board.
//! ```
//! use obscura::formats::corners_vnl::{parse_vnl, to_vnl};
//! use obscura::formats::corners_json::{CornersFile, ImageEntry};
//! use obscura::detect::{BoardCorners, BoardIndex, BoardSize, Corner, RefineStatus};
//! let board = BoardSize::new(3, 2).unwrap();
//! let corner = |x: f64| Corner { position: [x, 5.0], sigma: 1.0, residual: 0.0,
//!                                status: RefineStatus::Converged };
//! let part = BoardCorners::labelled(board, vec![
//!     (BoardIndex { row: 0, col: 1 }, corner(20.0)), (BoardIndex { row: 1, col: 2 }, corner(30.0))]).unwrap();
//! let file = CornersFile { board, images: vec![
//!     ImageEntry { image: "p.png".into(), image_size: Some([64, 48]), outcome: Ok(part.clone()) }]};
//! let text = to_vnl(&file).unwrap();
//! assert_eq!(text, "# filename x y weight\np.png -1 -1 -1\np.png 20 5 1\np.png -1 -1 -1\n\
//!                   p.png -1 -1 -1\np.png -1 -1 -1\np.png 30 5 1\n");
//! let back = parse_vnl(&text, "c.vnl".as_ref(), board).unwrap().to_corners_file(board, Some([64, 48]));
//! assert_eq!(back.images[0].outcome, Ok(part));
//! ```

use std::collections::HashMap;
use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};

use super::corners_json::{
    ABSENT_RESIDUAL, ABSENT_SIGMA_PX, ABSENT_STATUS, CornersFile, ImageEntry,
};
use crate::calibrate::Observations;
use crate::detect::{BoardCorners, BoardIndex, BoardSize, Corner, NotFound};

/// The row written for a corner of a partial board that is not visible: x, y and weight −1
/// (mrcal ignores an observation of negative weight; [`parse_vnl`] reads it as not detected).
const MISSING_ROW: &str = "-1 -1 -1";

/// Largest `corners.vnl` read (bytes): 1 GiB, some ten million corners.
pub const MAX_VNL_BYTES: u64 = 1 << 30;

/// What the fourth column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WeightColumn {
    /// A weight (> 0 used, ≤ 0 or `-` not detected).
    Weight,
    /// A decimation level ℓ: weight 2^−ℓ (< 0 or `-` not detected).
    Level,
    /// No fourth column: weight 1.
    Absent,
}

/// One corner row: `Some((position, weight))`, or `None` for a corner that was not detected.
pub type VnlCorner = Option<([f64; 2], f64)>;

/// The rows of the image being read: its name, the line of its first row, the corners, and
/// whether every row so far was a `-` row.
struct Pending {
    image: String,
    first: usize,
    rows: Vec<VnlCorner>,
    blank: bool,
}

/// One image of a `corners.vnl`.
#[derive(Clone, Debug, PartialEq)]
pub struct VnlImage {
    /// The file name as written.
    pub image: String,
    /// W·H corners, row-major: `Some((position, weight))` or `None` for an undetected corner;
    /// `None` for an image without a board (one `-` row).
    pub corners: Option<Vec<VnlCorner>>,
}

impl VnlImage {
    /// The board of this image: the detected rows as labelled corners (row `k / W`, column
    /// `k % W` for row `k` of the image; a partial board when some rows are not detected).
    /// The vnlog weight is not a corner property of Obscura's and is dropped; σ, residual and
    /// status take `corners.json`'s defaults for absent fields
    /// ([`ABSENT_SIGMA_PX`], …).
    ///
    /// # Errors
    /// [`NotFound::NoBoard`] for an image without a board or without a single detected row.
    pub fn board_corners(&self, board: BoardSize) -> Result<BoardCorners, NotFound> {
        let Some(rows) = &self.corners else {
            return Err(NotFound::NoBoard);
        };
        let w = board.cols().max(1);
        let labelled: Vec<(BoardIndex, Corner)> = rows
            .iter()
            .enumerate()
            .filter_map(|(k, r)| {
                r.map(|(position, _)| {
                    (
                        BoardIndex {
                            row: k / w,
                            col: k % w,
                        },
                        Corner {
                            position,
                            sigma: ABSENT_SIGMA_PX,
                            residual: ABSENT_RESIDUAL,
                            status: ABSENT_STATUS,
                        },
                    )
                })
            })
            .collect();
        BoardCorners::labelled(board, labelled).map_err(|_| NotFound::NoBoard)
    }
}

impl VnlFile {
    /// The images as a [`CornersFile`] of `board` (see [`VnlImage::board_corners`]); a vnlog has
    /// no image sizes, so every image gets `image_size`.
    #[must_use]
    pub fn to_corners_file(&self, board: BoardSize, image_size: Option<[usize; 2]>) -> CornersFile {
        CornersFile {
            board,
            images: self
                .images
                .iter()
                .map(|i| ImageEntry {
                    image: i.image.clone(),
                    image_size,
                    outcome: i.board_corners(board),
                })
                .collect(),
        }
    }
}

/// A parsed `corners.vnl`.
#[derive(Clone, Debug, PartialEq)]
pub struct VnlFile {
    /// The fourth column's meaning (from the header).
    pub weight_column: WeightColumn,
    /// The images in file order.
    pub images: Vec<VnlImage>,
}

/// A `corners.vnl` that cannot be read or written: `file[:line]: column: problem`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct VnlError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: Option<usize>,
    /// The column (`filename`, `x`, `y`, `weight`, `level`), empty for the whole row.
    pub column: String,
    /// What is wrong.
    pub problem: String,
}

impl fmt::Display for VnlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        super::write_located(f, &self.file, self.line, &self.column, &self.problem)
    }
}

/// The `corners.vnl` text of a corners file: W·H rows per found board in board order, a
/// `weight` of 1 for every visible corner and `-1 -1 -1` for each corner a partial board lacks;
/// one `- - -` row per image without a board (module docs). Coordinates are written in their
/// shortest round-trip form (Rust's `Display`).
///
/// # Errors
/// [`VnlError`] for an image name that a vnlog row cannot hold (empty, white space, a leading
/// `#`) or a non-finite corner.
pub fn to_vnl(file: &CornersFile) -> Result<String, VnlError> {
    let err = |image: &str, problem: String| VnlError {
        file: PathBuf::from(image),
        line: None,
        column: "filename".into(),
        problem,
    };
    let mut images = Vec::with_capacity(file.images.len());
    for e in &file.images {
        let name = e.image.as_str();
        if name.is_empty() || name.starts_with('#') || name.chars().any(char::is_whitespace) {
            return Err(err(
                name,
                "a corners.vnl file name cannot be empty, contain white space or start with #"
                    .into(),
            ));
        }
        let rows = match &e.outcome {
            Ok(b) => {
                let mut rows: Vec<VnlCorner> = vec![None; file.board.corner_count()];
                for (k, c) in b.iter() {
                    let [x, y] = c.position;
                    if !(x.is_finite() && y.is_finite()) {
                        return Err(err(name, format!("corner ({x}, {y}) is not finite")));
                    }
                    match rows.get_mut(k.linear(file.board)) {
                        Some(r) => *r = Some((c.position, 1.0)),
                        None => {
                            return Err(err(
                                name,
                                format!(
                                    "board index (row {}, col {}) is outside the {} board",
                                    k.row, k.col, file.board
                                ),
                            ));
                        }
                    }
                }
                Some(rows)
            }
            Err(_) => None,
        };
        images.push(VnlImage {
            image: name.to_owned(),
            corners: rows,
        });
    }
    Ok(write_vnl(&images, RowStyle::CORNERS_FILE))
}

/// The glob that matches every [`frame_name`] (the images argument of
/// `mrcal-calibrate-cameras`).
pub const FRAME_GLOB: &str = "frame-*.png";

/// The name under which view `k` of [`observations_to_vnl`] is written.
///
/// ```
/// assert_eq!(obscura::formats::corners_vnl::frame_name(7), "frame-0007.png");
/// ```
#[must_use]
pub fn frame_name(k: usize) -> String {
    format!("frame-{k:04}.png")
}

/// The `corners.vnl` text of the views of `obs`, as `mrcal-calibrate-cameras --corners-cache
/// corners.vnl --corners-cache-has-weights` reads them (`obscura xcheck`): W·H rows per view,
/// coordinates with 17 significant digits (mrcal reads exactly the `f64` Obscura solved with),
/// the corner's weight in the 4th column, and `- - -` for a corner the view does not list or
/// lists with weight 0.
///
/// File names: mrcal takes the first whitespace-free field as the file name and numbers the
/// frames from the digits in the names, so every view is written as `frame-NNNN.png` (its
/// index in the observations, [`frame_name`]) rather than its own path, which may contain
/// spaces or no digits.
///
/// ```
/// use obscura::calibrate::Observations;
/// use obscura::detect::BoardSize;
/// use obscura::formats::corners_vnl::observations_to_vnl;
/// let mut obs = Observations::new(BoardSize::new(2, 2).unwrap(), 1.0, [64, 48]).unwrap();
/// obs.push_full_view("a b.png", &[[1.0, 2.0], [3.5, 2.0], [1.0, 4.25], [3.5, 4.25]]).unwrap();
/// obs.views[0].corners[3].weight = 0.0;
/// let text = observations_to_vnl(&obs);
/// assert_eq!(text.lines().nth(1), Some("frame-0000.png 1.0000000000000000e0 2.0000000000000000e0 1"));
/// assert_eq!(text.lines().nth(4), Some("frame-0000.png - - -"));
/// ```
#[must_use]
pub fn observations_to_vnl(obs: &Observations) -> String {
    let n = obs.board.corner_count();
    let images: Vec<VnlImage> = obs
        .views
        .iter()
        .enumerate()
        .map(|(k, view)| {
            let mut rows: Vec<VnlCorner> = vec![None; n];
            for c in &view.corners {
                if let Some(r) = rows.get_mut(c.index)
                    && c.weight > 0.0
                {
                    *r = Some((c.pixel, c.weight));
                }
            }
            VnlImage {
                image: frame_name(k),
                corners: Some(rows),
            }
        })
        .collect();
    write_vnl(&images, RowStyle::MRCAL_INPUT)
}

/// How the two writers spell their rows (each keeps the bytes it has always written).
#[derive(Clone, Copy)]
struct RowStyle {
    /// The fields after the file name of a corner that is not observed.
    missing: &'static str,
    /// Coordinates with 17 significant digits (`{:.16e}`) rather than the shortest form.
    seventeen_digits: bool,
}

impl RowStyle {
    /// [`to_vnl`]: shortest coordinates; a missing corner of a partial board has weight −1.
    const CORNERS_FILE: Self = Self {
        missing: MISSING_ROW,
        seventeen_digits: false,
    };
    /// [`observations_to_vnl`]: 17 digits; an unused corner is `- - -`.
    const MRCAL_INPUT: Self = Self {
        missing: NO_BOARD_ROW,
        seventeen_digits: true,
    };
}

/// The fields of the one row of an image without a board (and of an unused corner for mrcal).
const NO_BOARD_ROW: &str = "- - -";

/// The header and the rows of `images`: W·H rows of `name x y weight` per board, one
/// `name - - -` row per image without one.
fn write_vnl(images: &[VnlImage], style: RowStyle) -> String {
    let mut s = String::from("# filename x y weight\n");
    for image in images {
        let name = &image.image;
        let Some(rows) = &image.corners else {
            let _ = writeln!(s, "{name} {NO_BOARD_ROW}");
            continue;
        };
        for row in rows {
            let _ = match row {
                Some(([x, y], w)) if style.seventeen_digits => {
                    writeln!(s, "{name} {x:.16e} {y:.16e} {w}")
                }
                Some(([x, y], w)) => writeln!(s, "{name} {x} {y} {w}"),
                None => writeln!(s, "{name} {}", style.missing),
            };
        }
    }
    s
}

/// Reads a `corners.vnl` of a `board` (module docs).
///
/// # Errors
/// [`VnlError`] naming the file, the line, the column and the problem.
pub fn read_vnl(path: &Path, board: BoardSize) -> Result<VnlFile, VnlError> {
    let err = |problem: String| VnlError {
        file: path.to_path_buf(),
        line: None,
        column: String::new(),
        problem,
    };
    let text = crate::input_file::read_text(path, MAX_VNL_BYTES).map_err(|e| err(e.problem()))?;
    parse_vnl(&text, path, board)
}

/// Parses `corners.vnl` text of a `board`; `file` names it in errors.
///
/// # Errors
/// [`VnlError`] naming the file, the line, the column and the problem.
pub fn parse_vnl(text: &str, file: &Path, board: BoardSize) -> Result<VnlFile, VnlError> {
    let at = |line: usize, column: &str, problem: String| VnlError {
        file: file.to_path_buf(),
        line: Some(line),
        column: column.to_owned(),
        problem,
    };
    let n = board.corner_count();
    let mut weight_column = None;
    let mut images: Vec<VnlImage> = Vec::new();
    // Per image: the rows so far and the line of its first row.
    let mut current: Option<Pending> = None;
    let mut seen: HashMap<String, usize> = HashMap::new();
    let finish = |cur: Option<Pending>, images: &mut Vec<VnlImage>| -> Result<(), VnlError> {
        let Some(Pending {
            image,
            first,
            rows,
            blank,
        }) = cur
        else {
            return Ok(());
        };
        let corners = if rows.len() == 1 && blank {
            None
        } else if rows.len() == n {
            Some(rows)
        } else {
            return Err(at(
                first,
                "filename",
                format!(
                    "image {image:?} has {} rows from this line on; a {board} board needs {n} \
                     (or one `- - -` row for an image without a board)",
                    rows.len()
                ),
            ));
        };
        images.push(VnlImage { image, corners });
        Ok(())
    };
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(comment) = t.strip_prefix('#') {
            if weight_column.is_none() && images.is_empty() && current.is_none() {
                let cols: Vec<&str> = comment.split_whitespace().collect();
                if cols.first() == Some(&"filename") {
                    weight_column = Some(match cols.as_slice() {
                        ["filename", "x", "y"] => WeightColumn::Absent,
                        ["filename", "x", "y", "weight"] => WeightColumn::Weight,
                        ["filename", "x", "y", "level"] => WeightColumn::Level,
                        _ => {
                            return Err(at(
                                line,
                                "",
                                format!(
                                    "header {t:?}: expected `# filename x y weight`, \
                                     `# filename x y level` or `# filename x y`"
                                ),
                            ));
                        }
                    });
                }
            }
            continue;
        }
        let kind = *weight_column.get_or_insert(WeightColumn::Level);
        let fields: Vec<&str> = t.split_whitespace().collect();
        let expected = if kind == WeightColumn::Absent { 3 } else { 4 };
        if fields.len() != expected && !(kind != WeightColumn::Absent && fields.len() == 3) {
            return Err(at(
                line,
                "",
                format!(
                    "{} fields, expected {expected} (filename x y{})",
                    fields.len(),
                    match kind {
                        WeightColumn::Weight => " weight",
                        WeightColumn::Level => " level",
                        WeightColumn::Absent => "",
                    }
                ),
            ));
        }
        let name = fields[0];
        let value = |k: usize, column: &str| -> Result<Option<f64>, VnlError> {
            match fields.get(k) {
                None => Ok(None),
                Some(&"-") => Ok(None),
                Some(s) => match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    _ => Err(at(line, column, format!("{s:?} is not a finite number"))),
                },
            }
        };
        let x = value(1, "x")?;
        let y = value(2, "y")?;
        let w_name = if kind == WeightColumn::Weight {
            "weight"
        } else {
            "level"
        };
        let w = value(3, w_name)?;
        let dash = |k: usize| fields.get(k).is_none_or(|s| *s == "-");
        let blank = fields.get(1) == Some(&"-") && fields.get(2) == Some(&"-") && dash(3);
        let weight = match (kind, w, fields.get(3)) {
            (WeightColumn::Absent, _, _) | (_, None, None) => Some(1.0),
            (_, None, Some(_)) => None,
            (WeightColumn::Weight, Some(w), _) => (w > 0.0).then_some(w),
            (WeightColumn::Level, Some(l), _) => {
                if l > f64::from(f64::MAX_EXP) {
                    return Err(at(line, "level", format!("{l} is too large")));
                }
                (l >= 0.0).then(|| (-l).exp2())
            }
        };
        let corner = match (x, y, weight) {
            (Some(x), Some(y), Some(w)) if x >= 0.0 && y >= 0.0 => Some(([x, y], w)),
            _ => None,
        };
        let same = current.as_ref().is_some_and(|p| p.image == name);
        if !same {
            finish(current.take(), &mut images)?;
            if let Some(first) = seen.get(name) {
                return Err(at(
                    line,
                    "filename",
                    format!(
                        "image {name:?} appears again (its rows started on line {first}); the rows of an image must be consecutive"
                    ),
                ));
            }
            seen.insert(name.to_owned(), line);
            current = Some(Pending {
                image: name.to_owned(),
                first: line,
                rows: Vec::new(),
                blank,
            });
        }
        if let Some(Pending {
            first,
            rows,
            blank: all_blank,
            ..
        }) = current.as_mut()
        {
            if rows.len() >= n {
                return Err(at(
                    line,
                    "filename",
                    format!(
                        "image {name:?} (from line {first}) has more than the {n} rows of a {board} board"
                    ),
                ));
            }
            *all_blank &= blank;
            rows.push(corner);
        }
    }
    finish(current.take(), &mut images)?;
    Ok(VnlFile {
        weight_column: weight_column.unwrap_or(WeightColumn::Level),
        images,
    })
}
