//! `corners.json`: detected checkerboard corners, one entry per image, written by
//! `obscura detect` and read by the calibrator — or written by another detector: only what a
//! generic detector knows is required (the image, its size, the corners and, for a partial
//! board, their board indices).
//!
//! # Schema (version 2)
//! ```text
//! {
//!   "format": "obscura-corners",          optional; when present exactly this string
//!   "version": 2,                         optional; 1 or 2 (absent: read as 2)
//!   "board": [W, H],                      required: inner corners per row, rows (integers ≥ 2)
//!   "images": [                           required: one object per input image, in input order
//!     {                                   — a found board (full or partial):
//!       "image": "path/as/given.png",     required
//!       "found": true,                    optional when "corners" is present (absent: true)
//!       "partial": true,                  optional: true exactly when fewer than W·H corners
//!                                         (written only then; when present it must agree)
//!       "image_size": [w, h],             required: pixels (integers ≥ 1)
//!       "corners": [[x, y], …],           required: 1 to W·H entries, pixels; (0, 0) = centre
//!                                         of the top-left pixel; every coordinate finite and
//!                                         in [−0.5, size − 0.5]
//!       "indices": [[row, col], …],       the board index of each corner, same count as
//!                                         "corners", each inside the board (row < H,
//!                                         col < W), none twice, any order. Required when
//!                                         there are fewer than W·H corners; optional for a
//!                                         full board, where absent means row-major (W per
//!                                         row). Written for every found board.
//!       "corner_sigma": [σ, …],           optional: per corner, per-axis std. dev. estimate
//!                                         (px), ≥ 0; absent: ABSENT_SIGMA_PX (1 px) each
//!       "corner_residual": [q, …],        optional: per corner, normalised symmetry residual,
//!                                         ≥ 0; absent: 0 each
//!       "corner_status": ["ok", …]        optional: per corner, one of ok | asymmetric |
//!                                         saturated | near_border | low_contrast |
//!                                         not_converged (obscura::detect::RefineStatus);
//!                                         absent: "ok" each
//!     },
//!     {                                   — no board:
//!       "image": "…",                     required
//!       "found": false,                   required
//!       "image_size": [w, h] or null,     required; null when the file could not be decoded
//!       "reason": "partial_board",        optional (absent: no_board): unreadable | no_board |
//!                                         partial_board | wrong_board_size | low_quality
//!       "detail": "partial board: 5 of 54 corners",   optional, human-readable
//!       … the reason's fields:            unreadable: "message" (string);
//!                                         partial_board: "found_corners", "expected";
//!                                         wrong_board_size: "grid" [cols, rows];
//!                                         low_quality: "failed", "expected"
//!     }
//!   ]
//! }
//! ```
//! Corner (row i, col j) is the board point (j·s, i·s, 0) for square size s — the meaning of
//! [`crate::detect`](crate::detect#corner-ordering). The reader returns every board's corners in
//! board order (row-major by index), whatever order the file lists them in. Of a partial board,
//! the indices need only be consistent *within the image* (see
//! [partial boards](crate::detect#partial-boards)).
//!
//! **What the calibrator does with the optional per-corner fields:** nothing. Every corner of
//! a found board — partial or full, flagged or not — enters the fit with weight 1, as in
//! OpenCV's `calibrateCamera`; robust outlier rejection works on the residuals of the fit.
//! σ, residual and status are kept for the reader's and `obscura detect`'s reports (a file
//! without them reads as all corners "ok", residual 0, σ [`ABSENT_SIGMA_PX`]), and written
//! back explicitly when Obscura re-writes the file.
//!
//! **Versions.** Version 2 added `indices` and `partial` (partial boards); a version 1 file
//! (full boards only, every per-corner field present) is a valid version 2 file and is read as
//! such. The writer writes version 2 because a version 1 reader refuses unknown fields, so it
//! could not read the `indices` written for every board.
//!
//! The reader ([`parse_corners`], [`read_corners`]) accepts exactly this schema: a missing,
//! unknown or ill-typed field, a corner count of 0 or more than W·H, indices that do not match
//! the corners (outside the board, twice, another count), a non-finite or out-of-image
//! coordinate is an error naming the file, the field (a JSON path such as
//! `images[3].corners[12][0]`) and the problem.
//!
//! A minimal file, as another tool would write it — a full board (row-major, no indices), a
//! partial board (three corners with their indices) and an image without a board:
//! ```
//! use obscura::formats::corners_json::parse_corners;
//! use obscura::detect::{BoardIndex, RefineStatus};
//! let text = r#"{
//!   "board": [3, 2],
//!   "images": [
//!     {"image": "left.png", "image_size": [640, 480],
//!      "corners": [[100, 80], [150, 80], [200, 81], [100, 130], [150, 130.5], [200, 131]]},
//!     {"image": "right.png", "image_size": [640, 480],
//!      "corners": [[350, 250], [300, 200], [350, 201]],
//!      "indices": [[1, 2], [0, 1], [0, 2]]},
//!     {"image": "blank.png", "found": false, "image_size": [640, 480]}
//!   ]
//! }"#;
//! let file = parse_corners(text, "minimal.json".as_ref()).unwrap();
//! let full = file.images[0].outcome.as_ref().unwrap();
//! assert!(full.is_full());
//! assert_eq!(full.indices[4], BoardIndex { row: 1, col: 1 });
//! assert_eq!(full.corners[4].position, [150.0, 130.5]);
//! assert_eq!(full.corners[4].status, RefineStatus::Converged); // absent status: "ok"
//! let part = file.images[1].outcome.as_ref().unwrap();
//! assert!(!part.is_full());
//! assert_eq!(part.indices, [BoardIndex { row: 0, col: 1 }, BoardIndex { row: 0, col: 2 },
//!                           BoardIndex { row: 1, col: 2 }]);       // sorted into board order
//! assert_eq!(part.corners[2].position, [350.0, 250.0]);
//! assert!(file.images[2].outcome.is_err());
//! // A partial board needs its indices; an index off the board is named by its JSON path.
//! let e = parse_corners(&text.replace(r#",
//!      "indices": [[1, 2], [0, 1], [0, 2]]"#, ""), "m.json".as_ref()).unwrap_err();
//! assert!(e.to_string().starts_with("m.json: images[1].indices: missing"), "{e}");
//! let e = parse_corners(&text.replace("[[1, 2], [0, 1]", "[[2, 2], [0, 1]"), "m.json".as_ref());
//! assert!(e.unwrap_err().to_string().contains("images[1].indices[0]: (row 2, col 2) is outside"));
//! ```
//!
//! What the writer writes reads back equal:
//! ```
//! use obscura::formats::corners_json::{CornersFile, ImageEntry, parse_corners, to_json};
//! use obscura::detect::{BoardSize, NotFound};
//! let file = CornersFile {
//!     board: BoardSize::new(9, 6).unwrap(),
//!     images: vec![ImageEntry {
//!         image: "a.png".into(),
//!         image_size: Some([640, 480]),
//!         outcome: Err(NotFound::NoBoard),
//!     }],
//! };
//! let text = to_json(&file);
//! assert_eq!(parse_corners(&text, "corners.json".as_ref()).unwrap(), file);
//! let err = parse_corners(&text.replace("\"board\": [9, 6]", "\"board\": [9]"), "c.json".as_ref());
//! assert!(err.unwrap_err().to_string().contains("c.json: board:"));
//! ```

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::{Map, Value};

use super::json_layout::{self, Floats, OneLine};
use crate::detect::{BoardCorners, BoardIndex, BoardSize, Corner, NotFound, RefineStatus};

/// The value of the `format` field.
pub const FORMAT: &str = "obscura-corners";
/// The schema version written (2: `indices` and partial boards), and the newest read.
pub const VERSION: u64 = 2;
/// The oldest schema version read (1: full boards only; a valid version 2 file).
pub const MIN_VERSION: u64 = 1;
/// σ (px) of a corner whose file has no `corner_sigma`: "unknown", taken as one pixel — a
/// plain detector's typical uncertainty, the same for every corner (the calibrator does not
/// read σ; see the module docs).
pub const ABSENT_SIGMA_PX: f64 = 1.0;
/// Normalised residual of a corner whose file has no `corner_residual`.
pub const ABSENT_RESIDUAL: f64 = 0.0;
/// Status of a corner whose file has no `corner_status`: converged (`"ok"`), since another
/// detector reports only the corners it accepted.
pub const ABSENT_STATUS: RefineStatus = RefineStatus::Converged;

/// Fields of every image entry.
const COMMON_FIELDS: &[&str] = &["image", "found", "image_size"];
/// Fields of a found board's entry only.
const BOARD_FIELDS: &[&str] = &[
    "partial",
    "corners",
    "indices",
    "corner_sigma",
    "corner_residual",
    "corner_status",
];
/// Fields of an entry without a board only.
const NOT_FOUND_FIELDS: &[&str] = &[
    "reason",
    "detail",
    "message",
    "found_corners",
    "expected",
    "grid",
    "failed",
];

/// A whole `corners.json`.
#[derive(Clone, Debug, PartialEq)]
pub struct CornersFile {
    /// The board searched for.
    pub board: BoardSize,
    /// One entry per image, in input order.
    pub images: Vec<ImageEntry>,
}

/// One image's entry.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageEntry {
    /// The image path as given on the command line.
    pub image: String,
    /// `[width, height]` in pixels; `None` when the file could not be decoded.
    pub image_size: Option<[usize; 2]>,
    /// The corners, or why there are none.
    pub outcome: Result<BoardCorners, NotFound>,
}

/// A `corners.json` that cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CornersJsonError {
    /// The file could not be read.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not JSON.
    #[error("{file}: not valid JSON: {message}")]
    Syntax {
        /// The file.
        file: PathBuf,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A field is missing, unknown, of the wrong type or out of range.
    #[error("{file}: {field}: {problem}")]
    Field {
        /// The file.
        file: PathBuf,
        /// JSON path of the field, e.g. `images[3].corners[12][0]`.
        field: String,
        /// What is wrong.
        problem: String,
    },
}

/// Serialises a [`CornersFile`] (one image per block, each array on one line:
/// [`OneLine::WithoutObjects`]; numbers as Rust's `Display` writes them, e.g. `130.5`, `100`).
///
/// Non-finite numbers — which the detector never produces — are written as `null`, which
/// the reader rejects.
#[must_use]
pub fn to_json(file: &CornersFile) -> String {
    let written = WrittenFile {
        format: FORMAT,
        version: VERSION,
        board: [file.board.cols(), file.board.rows()],
        images: file.images.iter().map(WrittenEntry::of).collect(),
    };
    json_layout::to_string(&written, OneLine::WithoutObjects, Floats::Display)
}

/// The written file, field by field in the order written (the schema in the module docs).
#[derive(Serialize)]
struct WrittenFile<'a> {
    format: &'static str,
    version: u64,
    /// `[W, H]`.
    board: [usize; 2],
    images: Vec<WrittenEntry<'a>>,
}

/// One written image entry: a found board, or none.
#[derive(Serialize)]
#[serde(untagged)]
enum WrittenEntry<'a> {
    Found(WrittenBoard<'a>),
    NotFound(WrittenNotFound<'a>),
}

/// The entry of a found board (full or partial).
#[derive(Serialize)]
struct WrittenBoard<'a> {
    image: &'a str,
    /// Always `true`.
    found: bool,
    /// `Some(true)` for a partial board, absent for a full one.
    #[serde(skip_serializing_if = "Option::is_none")]
    partial: Option<bool>,
    image_size: Option<[usize; 2]>,
    corners: Vec<[f64; 2]>,
    /// `[row, col]` of each corner.
    indices: Vec<[usize; 2]>,
    corner_sigma: Vec<f64>,
    corner_residual: Vec<f64>,
    corner_status: Vec<&'static str>,
}

/// The entry of an image without a board; the reason's fields only where it has them.
#[derive(Serialize)]
struct WrittenNotFound<'a> {
    image: &'a str,
    /// Always `false`.
    found: bool,
    /// `null` for a file that could not be decoded.
    image_size: Option<[usize; 2]>,
    /// [`NotFound::kind`].
    reason: &'static str,
    /// [`NotFound`]'s message.
    detail: String,
    /// `unreadable`: the decoder's message.
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<&'a str>,
    /// `partial_board`: the corners found ([`NotFound::PartialBoard`]'s `found`).
    #[serde(skip_serializing_if = "Option::is_none")]
    found_corners: Option<usize>,
    /// `wrong_board_size`: `[cols, rows]` of the grid found.
    #[serde(skip_serializing_if = "Option::is_none")]
    grid: Option<[usize; 2]>,
    /// `low_quality`: the corners that could not be refined.
    #[serde(skip_serializing_if = "Option::is_none")]
    failed: Option<usize>,
    /// `partial_board` and `low_quality`: W·H.
    #[serde(skip_serializing_if = "Option::is_none")]
    expected: Option<usize>,
}

impl<'a> WrittenEntry<'a> {
    fn of(e: &'a ImageEntry) -> Self {
        match &e.outcome {
            Ok(b) => Self::Found(WrittenBoard {
                image: &e.image,
                found: true,
                partial: (!b.is_full()).then_some(true),
                image_size: e.image_size,
                corners: b.corners.iter().map(|c| c.position).collect(),
                indices: b.indices.iter().map(|k| [k.row, k.col]).collect(),
                corner_sigma: b.corners.iter().map(|c| c.sigma).collect(),
                corner_residual: b.corners.iter().map(|c| c.residual).collect(),
                corner_status: b.corners.iter().map(|c| c.status.as_str()).collect(),
            }),
            Err(reason) => {
                let mut entry = WrittenNotFound {
                    image: &e.image,
                    found: false,
                    image_size: e.image_size,
                    reason: reason.kind(),
                    detail: reason.to_string(),
                    message: None,
                    found_corners: None,
                    grid: None,
                    failed: None,
                    expected: None,
                };
                match reason {
                    NotFound::Unreadable(m) => entry.message = Some(m),
                    NotFound::PartialBoard { found, expected } => {
                        entry.found_corners = Some(*found);
                        entry.expected = Some(*expected);
                    }
                    NotFound::WrongBoardSize { cols, rows } => entry.grid = Some([*cols, *rows]),
                    NotFound::LowQuality { failed, expected } => {
                        entry.failed = Some(*failed);
                        entry.expected = Some(*expected);
                    }
                    _ => {}
                }
                Self::NotFound(entry)
            }
        }
    }
}

/// Reads and validates a `corners.json` file.
///
/// # Errors
/// [`CornersJsonError`] naming the file, the field and the problem.
pub fn read_corners(path: &Path) -> Result<CornersFile, CornersJsonError> {
    let text = std::fs::read_to_string(path).map_err(|source| CornersJsonError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse_corners(&text, path)
}

/// Parses and validates `corners.json` text; `file` names it in errors.
///
/// # Errors
/// [`CornersJsonError`] naming the file, the field and the problem.
pub fn parse_corners(text: &str, file: &Path) -> Result<CornersFile, CornersJsonError> {
    let root: Value = serde_json::from_str(text).map_err(|e| CornersJsonError::Syntax {
        file: file.to_path_buf(),
        message: e.to_string(),
    })?;
    Reader { file }.file(&root)
}

struct Reader<'a> {
    file: &'a Path,
}

type R<T> = Result<T, CornersJsonError>;

impl Reader<'_> {
    fn err<T>(&self, field: &str, problem: impl Into<String>) -> R<T> {
        Err(CornersJsonError::Field {
            file: self.file.to_path_buf(),
            field: field.to_owned(),
            problem: problem.into(),
        })
    }

    fn object<'v>(&self, v: &'v Value, field: &str, allowed: &[&str]) -> R<&'v Map<String, Value>> {
        let Some(m) = v.as_object() else {
            return self.err(field, format!("expected an object, found {}", kind(v)));
        };
        if let Some(k) = m.keys().find(|k| !allowed.contains(&k.as_str())) {
            let name = if field.is_empty() {
                k.clone()
            } else {
                format!("{field}.{k}")
            };
            return self.err(&name, "unknown field");
        }
        Ok(m)
    }

    fn get<'v>(
        &self,
        m: &'v Map<String, Value>,
        parent: &str,
        key: &str,
    ) -> R<(&'v Value, String)> {
        let name = if parent.is_empty() {
            key.to_owned()
        } else {
            format!("{parent}.{key}")
        };
        match m.get(key) {
            Some(v) => Ok((v, name)),
            None => self.err(&name, "missing"),
        }
    }

    fn uint(&self, v: &Value, field: &str, min: u64) -> R<usize> {
        match v.as_u64() {
            Some(n) if n >= min => usize::try_from(n).or_else(|_| self.err(field, "too large")),
            Some(n) => self.err(field, format!("{n} is below the minimum {min}")),
            None => self.err(
                field,
                format!("expected a non-negative integer, found {}", kind(v)),
            ),
        }
    }

    fn finite(&self, v: &Value, field: &str) -> R<f64> {
        match v.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => self.err(
                field,
                format!("expected a finite number, found {}", kind(v)),
            ),
        }
    }

    fn array<'v>(&self, v: &'v Value, field: &str, len: Option<usize>) -> R<&'v Vec<Value>> {
        let Some(a) = v.as_array() else {
            return self.err(field, format!("expected an array, found {}", kind(v)));
        };
        if let Some(n) = len
            && a.len() != n
        {
            return self.err(field, format!("expected {n} entries, found {}", a.len()));
        }
        Ok(a)
    }

    fn string<'v>(&self, v: &'v Value, field: &str) -> R<&'v str> {
        v.as_str().map_or_else(
            || self.err(field, format!("expected a string, found {}", kind(v))),
            Ok,
        )
    }

    fn pair(&self, v: &Value, field: &str, min: u64) -> R<[usize; 2]> {
        let a = self.array(v, field, Some(2))?;
        let (Some(x), Some(y)) = (a.first(), a.get(1)) else {
            return self.err(field, "expected 2 entries");
        };
        Ok([
            self.uint(x, &format!("{field}[0]"), min)?,
            self.uint(y, &format!("{field}[1]"), min)?,
        ])
    }

    fn file(&self, root: &Value) -> R<CornersFile> {
        let m = self.object(root, "", &["format", "version", "board", "images"])?;
        if let Some(v) = m.get("format")
            && self.string(v, "format")? != FORMAT
        {
            return self.err("format", format!("expected {FORMAT:?}"));
        }
        if let Some(v) = m.get("version") {
            let version = self.uint(v, "version", 0)?;
            if !(MIN_VERSION..=VERSION).contains(&(version as u64)) {
                return self.err(
                    "version",
                    format!(
                        "version {version} is not supported (expected {MIN_VERSION} to {VERSION})"
                    ),
                );
            }
        }
        let (v, f) = self.get(m, "", "board")?;
        let [w, h] = self.pair(v, &f, 0)?;
        let board = match BoardSize::new(w, h) {
            Ok(b) => b,
            Err(e) => return self.err(&f, e.problem),
        };
        let (v, f) = self.get(m, "", "images")?;
        let list = self.array(v, &f, None)?;
        let mut images = Vec::with_capacity(list.len());
        for (k, e) in list.iter().enumerate() {
            images.push(self.entry(e, &format!("images[{k}]"), board)?);
        }
        Ok(CornersFile { board, images })
    }

    fn entry(&self, v: &Value, field: &str, board: BoardSize) -> R<ImageEntry> {
        let all: Vec<&str> = COMMON_FIELDS
            .iter()
            .chain(BOARD_FIELDS)
            .chain(NOT_FOUND_FIELDS)
            .copied()
            .collect();
        let m = self.object(v, field, &all)?;
        let (iv, f) = self.get(m, field, "image")?;
        let image = self.string(iv, &f)?.to_owned();
        let found = match m.get("found") {
            Some(fv) => match fv.as_bool() {
                Some(b) => b,
                None => {
                    return self.err(
                        &format!("{field}.found"),
                        format!("expected true or false, found {}", kind(fv)),
                    );
                }
            },
            // A generic detector lists the boards it found: corners mean found.
            None if m.contains_key("corners") => true,
            None => {
                return self.err(
                    &format!("{field}.found"),
                    "missing (an entry without \"corners\" needs \"found\": false)",
                );
            }
        };
        let (sv, sf) = self.get(m, field, "image_size")?;
        let image_size = if sv.is_null() && !found {
            None
        } else {
            Some(self.pair(sv, &sf, 1)?)
        };
        if found {
            if let Some(k) = m.keys().find(|k| {
                !COMMON_FIELDS.contains(&k.as_str()) && !BOARD_FIELDS.contains(&k.as_str())
            }) {
                return self.err(&format!("{field}.{k}"), "not allowed when found is true");
            }
            let board_corners = self.found_board(m, field, board, image_size.unwrap_or([0, 0]))?;
            return Ok(ImageEntry {
                image,
                image_size,
                outcome: Ok(board_corners),
            });
        }
        for &k in BOARD_FIELDS {
            if m.contains_key(k) {
                return self.err(&format!("{field}.{k}"), "not allowed when found is false");
            }
        }
        let rf = format!("{field}.reason");
        let reason = match m.get("reason") {
            Some(rv) => self.string(rv, &rf)?,
            None => "no_board",
        };
        if let Some(d) = m.get("detail") {
            self.string(d, &format!("{field}.detail"))?;
        }
        let num_field = |key: &str| -> R<usize> {
            let (v, f) = self.get(m, field, key)?;
            self.uint(v, &f, 0)
        };
        let outcome = match reason {
            "unreadable" => {
                let (v, f) = self.get(m, field, "message")?;
                NotFound::Unreadable(self.string(v, &f)?.to_owned())
            }
            "no_board" => NotFound::NoBoard,
            "partial_board" => NotFound::PartialBoard {
                found: num_field("found_corners")?,
                expected: num_field("expected")?,
            },
            "wrong_board_size" => {
                let (v, f) = self.get(m, field, "grid")?;
                let [cols, rows] = self.pair(v, &f, 0)?;
                NotFound::WrongBoardSize { cols, rows }
            }
            "low_quality" => NotFound::LowQuality {
                failed: num_field("failed")?,
                expected: num_field("expected")?,
            },
            other => return self.err(&rf, format!("unknown reason {other:?}")),
        };
        Ok(ImageEntry {
            image,
            image_size,
            outcome: Err(outcome),
        })
    }

    /// The corners of a found board (full or partial), in board order.
    fn found_board(
        &self,
        m: &Map<String, Value>,
        field: &str,
        board: BoardSize,
        [w, h]: [usize; 2],
    ) -> R<BoardCorners> {
        let full = board.corner_count();
        let (cv, cf) = self.get(m, field, "corners")?;
        let pts = self.array(cv, &cf, None)?;
        let n = pts.len();
        if n == 0 {
            return self.err(
                &cf,
                "no corners (an image without a board is written with \"found\": false)",
            );
        }
        if n > full {
            return self.err(
                &cf,
                format!("expected at most {full} entries (the {board} board), found {n}"),
            );
        }
        let partial = n < full;
        if let Some(pv) = m.get("partial") {
            let pf = format!("{field}.partial");
            match pv.as_bool() {
                None => {
                    return self.err(&pf, format!("expected true or false, found {}", kind(pv)));
                }
                Some(true) if !partial => {
                    return self.err(&pf, format!("true, but the board has all {full} corners"));
                }
                Some(false) if partial => {
                    return self.err(
                        &pf,
                        format!("false, but the board has {n} of {full} corners"),
                    );
                }
                Some(_) => {}
            }
        }
        let indices = match m.get("indices") {
            Some(iv) => self.indices(iv, &format!("{field}.indices"), board, n)?,
            None if partial => {
                return self.err(
                    &format!("{field}.indices"),
                    format!(
                        "missing: required when a board has fewer than its {full} corners \
                         (this one has {n})"
                    ),
                );
            }
            None => (0..board.rows())
                .flat_map(|row| (0..board.cols()).map(move |col| BoardIndex { row, col }))
                .collect(),
        };
        let optional = |key: &str| -> R<Option<(&Vec<Value>, String)>> {
            match m.get(key) {
                None => Ok(None),
                Some(v) => {
                    let f = format!("{field}.{key}");
                    Ok(Some((self.array(v, &f, Some(n))?, f)))
                }
            }
        };
        let sig = optional("corner_sigma")?;
        let res = optional("corner_residual")?;
        let st = optional("corner_status")?;
        let nonneg = |v: &Value, name: String| -> R<f64> {
            let x = self.finite(v, &name)?;
            if x < 0.0 {
                return self.err(&name, format!("{x} is negative"));
            }
            Ok(x)
        };
        let mut labelled = Vec::with_capacity(n);
        for (k, (p, &index)) in pts.iter().zip(&indices).enumerate() {
            let pf = format!("{cf}[{k}]");
            let xy = self.array(p, &pf, Some(2))?;
            let mut pos = [0.0; 2];
            for (d, (c, lim)) in xy.iter().zip([w, h]).enumerate() {
                let name = format!("{pf}[{d}]");
                let val = self.finite(c, &name)?;
                if !(-0.5..=lim as f64 - 0.5).contains(&val) {
                    return self.err(
                        &name,
                        format!("{val} is outside the image [-0.5, {}]", lim as f64 - 0.5),
                    );
                }
                pos[d] = val;
            }
            let sigma = match &sig {
                Some((a, f)) => nonneg(&a[k], format!("{f}[{k}]"))?,
                None => ABSENT_SIGMA_PX,
            };
            let residual = match &res {
                Some((a, f)) => nonneg(&a[k], format!("{f}[{k}]"))?,
                None => ABSENT_RESIDUAL,
            };
            let status = match &st {
                Some((a, f)) => {
                    let tn = format!("{f}[{k}]");
                    let name = self.string(&a[k], &tn)?;
                    match RefineStatus::from_name(name) {
                        Some(s) => s,
                        None => return self.err(&tn, format!("unknown status {name:?}")),
                    }
                }
                None => ABSENT_STATUS,
            };
            labelled.push((
                index,
                Corner {
                    position: pos,
                    sigma,
                    residual,
                    status,
                },
            ));
        }
        // Checked above (count, inside the board, none twice): cannot fail; reported as the
        // field if it ever does.
        BoardCorners::labelled(board, labelled).or_else(|e| self.err(&cf, e.to_string()))
    }

    /// `indices`: `n` pairs `[row, col]` inside `board`, none twice.
    fn indices(&self, v: &Value, field: &str, board: BoardSize, n: usize) -> R<Vec<BoardIndex>> {
        let Some(a) = v.as_array() else {
            return self.err(field, format!("expected an array, found {}", kind(v)));
        };
        if a.len() != n {
            return self.err(
                field,
                format!(
                    "{} entries, expected {n} (one per corner of \"corners\")",
                    a.len()
                ),
            );
        }
        let mut first_at = std::collections::HashMap::with_capacity(n);
        let mut out = Vec::with_capacity(n);
        for (k, e) in a.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let [row, col] = self.pair(e, &f, 0)?;
            if row >= board.rows() || col >= board.cols() {
                return self.err(
                    &f,
                    format!(
                        "(row {row}, col {col}) is outside the {board} board (rows 0 to {}, \
                         cols 0 to {})",
                        board.rows() - 1,
                        board.cols() - 1
                    ),
                );
            }
            let index = BoardIndex { row, col };
            if let Some(j) = first_at.insert(index, k) {
                return self.err(
                    &f,
                    format!("(row {row}, col {col}) appears twice (also {field}[{j}])"),
                );
            }
            out.push(index);
        }
        Ok(out)
    }
}

/// A JSON value's kind, for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
