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

use serde::{Deserialize, Serialize};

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
    let text = crate::input_file::read_text(path, crate::input_file::MAX_CORNERS_JSON_BYTES)
        .map_err(|e| CornersJsonError::Io {
            file: path.to_path_buf(),
            source: e.into_io(),
        })?;
    parse_corners(&text, path)
}

/// Parses and validates `corners.json` text; `file` names it in errors.
///
/// Two passes, both typed: serde reads the text into schema types (which fixes the fields,
/// their types and — for `images` — the count, [`MAX_ENTRIES`], while reading, so an oversized
/// list is refused without being held), then a checker checks what types cannot say (ranges,
/// counts against the board, the fields a found or missing board allows) and builds the
/// [`CornersFile`].
///
/// # Errors
/// [`CornersJsonError`] naming the file, the field and the problem.
pub fn parse_corners(text: &str, file: &Path) -> Result<CornersFile, CornersJsonError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let schema: FileSchema = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        if inner.is_syntax() || inner.is_eof() {
            CornersJsonError::Syntax {
                file: file.to_path_buf(),
                message: inner.to_string(),
            }
        } else {
            CornersJsonError::Field {
                file: file.to_path_buf(),
                field: if field == "." { String::new() } else { field },
                problem: schema_problem(&inner),
            }
        }
    })?;
    de.end().map_err(|e| CornersJsonError::Syntax {
        file: file.to_path_buf(),
        message: format!("trailing characters: {e}"),
    })?;
    Checker { file }.file(schema)
}

/// The most image entries a file may hold: the tool's limit on images per run.
pub const MAX_ENTRIES: usize = crate::cli::inputs::MAX_IMAGES;

/// serde's message without its " at line L column C" suffix, which `serde_path_to_error`'s
/// path replaces (the path names the field; the line of a one-line file says nothing).
fn schema_problem(e: &serde_json::Error) -> String {
    let m = e.to_string();
    match m.rfind(" at line ") {
        Some(i) => m[..i].to_owned(),
        None => m,
    }
}

/// The file as typed fields (the schema in the module docs). Numbers read as `f64` are finite
/// by construction: JSON has no NaN or ∞, and a literal beyond the f64 range is an error.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSchema {
    #[serde(default, deserialize_with = "present")]
    format: Option<String>,
    #[serde(default, deserialize_with = "present")]
    version: Option<Uint>,
    /// `[W, H]`.
    board: [Uint; 2],
    #[serde(deserialize_with = "bounded_entries")]
    images: Vec<EntrySchema>,
}

/// One image entry: every field of both kinds (found or not), checked against `found` by
/// [`Checker::entry`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EntrySchema {
    image: String,
    #[serde(default, deserialize_with = "present")]
    found: Option<bool>,
    /// Required; `null` allowed (an undecodable image): absent is `None`, null `Some(None)`.
    #[serde(default, deserialize_with = "present")]
    image_size: Option<Option<[Uint; 2]>>,
    #[serde(default, deserialize_with = "present")]
    partial: Option<bool>,
    #[serde(default, deserialize_with = "present")]
    corners: Option<Vec<[f64; 2]>>,
    /// `[row, col]` of each corner.
    #[serde(default, deserialize_with = "present")]
    indices: Option<Vec<[Uint; 2]>>,
    #[serde(default, deserialize_with = "present")]
    corner_sigma: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "present")]
    corner_residual: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "present")]
    corner_status: Option<Vec<String>>,
    #[serde(default, deserialize_with = "present")]
    reason: Option<String>,
    #[serde(default, deserialize_with = "present")]
    detail: Option<String>,
    #[serde(default, deserialize_with = "present")]
    message: Option<String>,
    #[serde(default, deserialize_with = "present")]
    found_corners: Option<Uint>,
    #[serde(default, deserialize_with = "present")]
    expected: Option<Uint>,
    #[serde(default, deserialize_with = "present")]
    grid: Option<[Uint; 2]>,
    #[serde(default, deserialize_with = "present")]
    failed: Option<Uint>,
}

impl EntrySchema {
    /// The names of the fields present that a found board's entry does not have.
    fn not_found_fields(&self) -> impl Iterator<Item = &'static str> {
        [
            ("reason", self.reason.is_some()),
            ("detail", self.detail.is_some()),
            ("message", self.message.is_some()),
            ("found_corners", self.found_corners.is_some()),
            ("expected", self.expected.is_some()),
            ("grid", self.grid.is_some()),
            ("failed", self.failed.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, present)| present.then_some(k))
    }

    /// The names of the fields present that only a found board's entry has.
    fn board_fields(&self) -> impl Iterator<Item = &'static str> {
        [
            ("partial", self.partial.is_some()),
            ("corners", self.corners.is_some()),
            ("indices", self.indices.is_some()),
            ("corner_sigma", self.corner_sigma.is_some()),
            ("corner_residual", self.corner_residual.is_some()),
            ("corner_status", self.corner_status.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, present)| present.then_some(k))
    }
}

/// An optional field that, when present, must hold a `T` (a `null` is refused as the wrong
/// type rather than read as absent); with `T = Option<U>`, a required field that may be
/// `null`: absent `None`, null `Some(None)`.
fn present<'de, D, T>(de: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    T::deserialize(de).map(Some)
}

/// A JSON integer ≥ 0 (counts, sizes, indices); its serde error says so in those words.
#[derive(Clone, Copy)]
struct Uint(u64);

impl<'de> Deserialize<'de> for Uint {
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Uint;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a non-negative integer")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Uint, E> {
                Ok(Uint(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Uint, E> {
                u64::try_from(v)
                    .map(Uint)
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
            }
        }
        de.deserialize_u64(V)
    }
}

/// `images`, refused as soon as it holds more than [`MAX_ENTRIES`] entries.
fn bounded_entries<'de, D>(de: D) -> Result<Vec<EntrySchema>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    struct Bounded;
    impl<'de> serde::de::Visitor<'de> for Bounded {
        type Value = Vec<EntrySchema>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "an array of at most {MAX_ENTRIES} image entries")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some(e) = seq.next_element()? {
                if out.len() == MAX_ENTRIES {
                    return Err(serde::de::Error::custom(format!(
                        "more than {MAX_ENTRIES} entries (the limit of images per run)"
                    )));
                }
                out.push(e);
            }
            Ok(out)
        }
    }
    de.deserialize_seq(Bounded)
}

/// The checks that types cannot express, and the conversion to [`CornersFile`].
struct Checker<'a> {
    file: &'a Path,
}

type R<T> = Result<T, CornersJsonError>;

impl Checker<'_> {
    fn err<T>(&self, field: &str, problem: impl Into<String>) -> R<T> {
        Err(CornersJsonError::Field {
            file: self.file.to_path_buf(),
            field: field.to_owned(),
            problem: problem.into(),
        })
    }

    /// A count or index read as `u64`, at least `min`.
    fn uint(&self, Uint(n): Uint, field: &str, min: u64) -> R<usize> {
        if n < min {
            return self.err(field, format!("{n} is below the minimum {min}"));
        }
        usize::try_from(n).or_else(|_| self.err(field, "too large"))
    }

    fn pair(&self, [a, b]: [Uint; 2], field: &str, min: u64) -> R<[usize; 2]> {
        Ok([
            self.uint(a, &format!("{field}[0]"), min)?,
            self.uint(b, &format!("{field}[1]"), min)?,
        ])
    }

    fn file(&self, root: FileSchema) -> R<CornersFile> {
        if let Some(f) = &root.format
            && f != FORMAT
        {
            return self.err("format", format!("expected {FORMAT:?}"));
        }
        if let Some(Uint(version)) = root.version
            && !(MIN_VERSION..=VERSION).contains(&version)
        {
            return self.err(
                "version",
                format!("version {version} is not supported (expected {MIN_VERSION} to {VERSION})"),
            );
        }
        let [w, h] = self.pair(root.board, "board", 0)?;
        let board = match BoardSize::new(w, h) {
            Ok(b) => b,
            Err(e) => return self.err("board", e.problem),
        };
        let mut images = Vec::with_capacity(root.images.len());
        for (k, e) in root.images.into_iter().enumerate() {
            images.push(self.entry(e, &format!("images[{k}]"), board)?);
        }
        Ok(CornersFile { board, images })
    }

    fn entry(&self, e: EntrySchema, field: &str, board: BoardSize) -> R<ImageEntry> {
        let found = match e.found {
            Some(b) => b,
            // A generic detector lists the boards it found: corners mean found.
            None if e.corners.is_some() => true,
            None => {
                return self.err(
                    &format!("{field}.found"),
                    "missing (an entry without \"corners\" needs \"found\": false)",
                );
            }
        };
        let sf = format!("{field}.image_size");
        let image_size = match e.image_size {
            None => return self.err(&sf, "missing"),
            Some(None) if !found => None,
            Some(None) => return self.err(&sf, "expected [w, h], found null"),
            Some(Some(pair)) => Some(self.pair(pair, &sf, 1)?),
        };
        if found {
            if let Some(k) = e.not_found_fields().next() {
                return self.err(&format!("{field}.{k}"), "not allowed when found is true");
            }
            let board_corners = self.found_board(&e, field, board, image_size.unwrap_or([0, 0]))?;
            return Ok(ImageEntry {
                image: e.image,
                image_size,
                outcome: Ok(board_corners),
            });
        }
        if let Some(k) = e.board_fields().next() {
            return self.err(&format!("{field}.{k}"), "not allowed when found is false");
        }
        let rf = format!("{field}.reason");
        let num_field = |key: &str, v: Option<Uint>| -> R<usize> {
            let f = format!("{field}.{key}");
            match v {
                Some(n) => self.uint(n, &f, 0),
                None => self.err(&f, "missing"),
            }
        };
        let outcome = match e.reason.as_deref().unwrap_or("no_board") {
            "unreadable" => match e.message {
                Some(m) => NotFound::Unreadable(m),
                None => return self.err(&format!("{field}.message"), "missing"),
            },
            "no_board" => NotFound::NoBoard,
            "partial_board" => NotFound::PartialBoard {
                found: num_field("found_corners", e.found_corners)?,
                expected: num_field("expected", e.expected)?,
            },
            "wrong_board_size" => {
                let gf = format!("{field}.grid");
                let Some(grid) = e.grid else {
                    return self.err(&gf, "missing");
                };
                let [cols, rows] = self.pair(grid, &gf, 0)?;
                NotFound::WrongBoardSize { cols, rows }
            }
            "low_quality" => NotFound::LowQuality {
                failed: num_field("failed", e.failed)?,
                expected: num_field("expected", e.expected)?,
            },
            other => return self.err(&rf, format!("unknown reason {other:?}")),
        };
        Ok(ImageEntry {
            image: e.image,
            image_size,
            outcome: Err(outcome),
        })
    }

    /// The corners of a found board (full or partial), in board order.
    fn found_board(
        &self,
        e: &EntrySchema,
        field: &str,
        board: BoardSize,
        [w, h]: [usize; 2],
    ) -> R<BoardCorners> {
        let full = board.corner_count();
        let cf = format!("{field}.corners");
        let Some(pts) = &e.corners else {
            return self.err(&cf, "missing");
        };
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
        let pf = format!("{field}.partial");
        match e.partial {
            Some(true) if !partial => {
                return self.err(&pf, format!("true, but the board has all {full} corners"));
            }
            Some(false) if partial => {
                return self.err(
                    &pf,
                    format!("false, but the board has {n} of {full} corners"),
                );
            }
            _ => {}
        }
        let indices = match &e.indices {
            Some(list) => self.indices(list, &format!("{field}.indices"), board, n)?,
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
        let per_corner = |key: &str, list: Option<usize>| -> R<()> {
            match list {
                Some(len) if len != n => self.err(
                    &format!("{field}.{key}"),
                    format!("expected {n} entries, found {len}"),
                ),
                _ => Ok(()),
            }
        };
        per_corner("corner_sigma", e.corner_sigma.as_ref().map(Vec::len))?;
        per_corner("corner_residual", e.corner_residual.as_ref().map(Vec::len))?;
        per_corner("corner_status", e.corner_status.as_ref().map(Vec::len))?;
        let nonneg = |list: &Option<Vec<f64>>, key: &str, k: usize, absent: f64| -> R<f64> {
            match list.as_ref().and_then(|l| l.get(k)) {
                None => Ok(absent),
                Some(&x) if x < 0.0 => {
                    self.err(&format!("{field}.{key}[{k}]"), format!("{x} is negative"))
                }
                Some(&x) => Ok(x),
            }
        };
        let mut labelled = Vec::with_capacity(n);
        for (k, (p, &index)) in pts.iter().zip(&indices).enumerate() {
            for (d, (&val, lim)) in p.iter().zip([w, h]).enumerate() {
                if !(-0.5..=lim as f64 - 0.5).contains(&val) {
                    return self.err(
                        &format!("{cf}[{k}][{d}]"),
                        format!("{val} is outside the image [-0.5, {}]", lim as f64 - 0.5),
                    );
                }
            }
            let status = match e.corner_status.as_ref().and_then(|l| l.get(k)) {
                None => ABSENT_STATUS,
                Some(name) => match RefineStatus::from_name(name) {
                    Some(s) => s,
                    None => {
                        return self.err(
                            &format!("{field}.corner_status[{k}]"),
                            format!("unknown status {name:?}"),
                        );
                    }
                },
            };
            labelled.push((
                index,
                Corner {
                    position: *p,
                    sigma: nonneg(&e.corner_sigma, "corner_sigma", k, ABSENT_SIGMA_PX)?,
                    residual: nonneg(&e.corner_residual, "corner_residual", k, ABSENT_RESIDUAL)?,
                    status,
                },
            ));
        }
        // Checked above (count, inside the board, none twice): cannot fail; reported as the
        // field if it ever does.
        BoardCorners::labelled(board, labelled).or_else(|err| self.err(&cf, err.to_string()))
    }

    /// `indices`: `n` pairs `[row, col]` inside `board`, none twice.
    fn indices(
        &self,
        list: &[[Uint; 2]],
        field: &str,
        board: BoardSize,
        n: usize,
    ) -> R<Vec<BoardIndex>> {
        if list.len() != n {
            return self.err(
                field,
                format!(
                    "{} entries, expected {n} (one per corner of \"corners\")",
                    list.len()
                ),
            );
        }
        let mut first_at = std::collections::HashMap::with_capacity(n);
        let mut out = Vec::with_capacity(n);
        for (k, &pair) in list.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let [row, col] = self.pair(pair, &f, 0)?;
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
