//! `corners.json`: detected checkerboard corners, one entry per image, written by
//! `obscura detect` and read by the calibrator.
//!
//! # Schema (version 1)
//! ```text
//! {
//!   "format": "obscura-corners",          required, exactly this string
//!   "version": 1,                         required, exactly 1
//!   "board": [W, H],                      inner corners per row, rows (integers ≥ 2)
//!   "images": [                           one object per input image, in input order
//!     {                                   — a found board:
//!       "image": "path/as/given.png",
//!       "found": true,
//!       "image_size": [w, h],             pixels (integers ≥ 1)
//!       "corners": [[x, y], …],           W·H entries, row-major (W per row), pixels;
//!                                         (0, 0) = centre of the top-left pixel; every
//!                                         coordinate finite and in [−0.5, size − 0.5]
//!       "corner_sigma": [σ, …],           W·H, per-axis std. dev. estimate (px), ≥ 0
//!       "corner_residual": [q, …],        W·H, normalised symmetry residual, ≥ 0
//!       "corner_status": ["ok", …]        W·H, one of ok | asymmetric | saturated |
//!                                         near_border | low_contrast | not_converged
//!                                         (see obscura::detect::RefineStatus)
//!     },
//!     {                                   — no board:
//!       "image": "…",
//!       "found": false,
//!       "image_size": [w, h] or null,     null when the file could not be decoded
//!       "reason": "partial_board",        unreadable | no_board | partial_board |
//!                                         wrong_board_size | low_quality
//!       "detail": "partial board: 40 of 54 corners",   human-readable
//!       … the reason's fields:            unreadable: "message" (string);
//!                                         partial_board: "found", "expected";
//!                                         wrong_board_size: "grid" [cols, rows];
//!                                         low_quality: "failed", "expected"
//!     }
//!   ]
//! }
//! ```
//! The corner order and the meaning of corner (row i, col j) are those of
//! [`crate::detect`](crate::detect#corner-ordering): board point (j·s, i·s, 0).
//!
//! The reader ([`parse_corners`], [`read_corners`]) accepts exactly this schema: a missing,
//! unknown or ill-typed field, a corner count other than W·H, a non-finite or out-of-image
//! coordinate is an error naming the file, the field (a JSON path such as
//! `images[3].corners[12][0]`) and the problem.
//!
//! ```
//! use obscura::corners_json::{CornersFile, ImageEntry, parse_corners, to_json};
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

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{Map, Value};

use crate::detect::{BoardCorners, BoardSize, Corner, NotFound, RefineStatus};

/// The value of the `format` field.
pub const FORMAT: &str = "obscura-corners";
/// The schema version written and accepted.
pub const VERSION: u64 = 1;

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

/// Serialises a [`CornersFile`] (one image per block, one line per array).
///
/// Non-finite numbers — which the detector never produces — are written as `null`, which
/// the reader rejects.
#[must_use]
pub fn to_json(file: &CornersFile) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{{");
    let _ = writeln!(s, "  \"format\": {},", json_str(FORMAT));
    let _ = writeln!(s, "  \"version\": {VERSION},");
    let _ = writeln!(
        s,
        "  \"board\": [{}, {}],",
        file.board.cols(),
        file.board.rows()
    );
    let _ = write!(s, "  \"images\": [");
    for (k, e) in file.images.iter().enumerate() {
        s.push_str(if k == 0 { "\n" } else { ",\n" });
        write_entry(&mut s, e);
    }
    if !file.images.is_empty() {
        s.push_str("\n  ");
    }
    s.push_str("]\n}\n");
    s
}

fn json_str(v: &str) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "\"\"".to_owned())
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "null".to_owned()
    }
}

fn write_entry(s: &mut String, e: &ImageEntry) {
    let _ = writeln!(s, "    {{");
    let _ = writeln!(s, "      \"image\": {},", json_str(&e.image));
    let size = match e.image_size {
        Some([w, h]) => format!("[{w}, {h}]"),
        None => "null".to_owned(),
    };
    match &e.outcome {
        Ok(b) => {
            let _ = writeln!(s, "      \"found\": true,");
            let _ = writeln!(s, "      \"image_size\": {size},");
            let list = |f: &dyn Fn(&Corner) -> String| {
                b.corners.iter().map(f).collect::<Vec<_>>().join(", ")
            };
            let _ = writeln!(
                s,
                "      \"corners\": [{}],",
                list(&|c| format!("[{}, {}]", num(c.position[0]), num(c.position[1])))
            );
            let _ = writeln!(s, "      \"corner_sigma\": [{}],", list(&|c| num(c.sigma)));
            let _ = writeln!(
                s,
                "      \"corner_residual\": [{}],",
                list(&|c| num(c.residual))
            );
            let _ = writeln!(
                s,
                "      \"corner_status\": [{}]",
                list(&|c| json_str(c.status.as_str()))
            );
        }
        Err(reason) => {
            let _ = writeln!(s, "      \"found\": false,");
            let _ = writeln!(s, "      \"image_size\": {size},");
            let _ = writeln!(s, "      \"reason\": {},", json_str(reason.kind()));
            let extra = match reason {
                NotFound::Unreadable(m) => format!(",\n      \"message\": {}", json_str(m)),
                NotFound::PartialBoard { found, expected } => {
                    format!(",\n      \"found_corners\": {found},\n      \"expected\": {expected}")
                }
                NotFound::WrongBoardSize { cols, rows } => {
                    format!(",\n      \"grid\": [{cols}, {rows}]")
                }
                NotFound::LowQuality { failed, expected } => {
                    format!(",\n      \"failed\": {failed},\n      \"expected\": {expected}")
                }
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "      \"detail\": {}{extra}",
                json_str(&reason.to_string())
            );
        }
    }
    s.push_str("    }");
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
        let (v, f) = self.get(m, "", "format")?;
        if self.string(v, &f)? != FORMAT {
            return self.err(&f, format!("expected {FORMAT:?}"));
        }
        let (v, f) = self.get(m, "", "version")?;
        let version = self.uint(v, &f, 0)?;
        if version as u64 != VERSION {
            return self.err(
                &f,
                format!("version {version} is not supported (expected {VERSION})"),
            );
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
        let m = self.object(
            v,
            field,
            &[
                "image",
                "found",
                "image_size",
                "corners",
                "corner_sigma",
                "corner_residual",
                "corner_status",
                "reason",
                "detail",
                "message",
                "found_corners",
                "expected",
                "grid",
                "failed",
            ],
        )?;
        let (iv, f) = self.get(m, field, "image")?;
        let image = self.string(iv, &f)?.to_owned();
        let (fv, f) = self.get(m, field, "found")?;
        let Some(found) = fv.as_bool() else {
            return self.err(&f, format!("expected true or false, found {}", kind(fv)));
        };
        let (sv, sf) = self.get(m, field, "image_size")?;
        let image_size = if sv.is_null() && !found {
            None
        } else {
            Some(self.pair(sv, &sf, 1)?)
        };
        let allowed_found = [
            "image",
            "found",
            "image_size",
            "corners",
            "corner_sigma",
            "corner_residual",
            "corner_status",
        ];
        if found {
            if let Some(k) = m.keys().find(|k| !allowed_found.contains(&k.as_str())) {
                return self.err(&format!("{field}.{k}"), "not allowed when found is true");
            }
            let [w, h] = image_size.unwrap_or([0, 0]);
            let n = board.corner_count();
            let (cv, cf) = self.get(m, field, "corners")?;
            let pts = self.array(cv, &cf, Some(n))?;
            let (sv, sgf) = self.get(m, field, "corner_sigma")?;
            let sig = self.array(sv, &sgf, Some(n))?;
            let (rv, rf) = self.get(m, field, "corner_residual")?;
            let res = self.array(rv, &rf, Some(n))?;
            let (tv, tf) = self.get(m, field, "corner_status")?;
            let st = self.array(tv, &tf, Some(n))?;
            let mut corners = Vec::with_capacity(n);
            for (k, (((p, s), r), t)) in pts.iter().zip(sig).zip(res).zip(st).enumerate() {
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
                let nonneg = |v: &Value, name: String| -> R<f64> {
                    let x = self.finite(v, &name)?;
                    if x < 0.0 {
                        return self.err(&name, format!("{x} is negative"));
                    }
                    Ok(x)
                };
                let sigma = nonneg(s, format!("{sgf}[{k}]"))?;
                let residual = nonneg(r, format!("{rf}[{k}]"))?;
                let tn = format!("{tf}[{k}]");
                let name = self.string(t, &tn)?;
                let Some(status) = RefineStatus::from_name(name) else {
                    return self.err(&tn, format!("unknown status {name:?}"));
                };
                corners.push(Corner {
                    position: pos,
                    sigma,
                    residual,
                    status,
                });
            }
            return Ok(ImageEntry {
                image,
                image_size,
                outcome: BoardCorners::full(board, corners)
                    .map_err(|e| NotFound::Unreadable(e.to_string())),
            });
        }
        for k in [
            "corners",
            "corner_sigma",
            "corner_residual",
            "corner_status",
        ] {
            if m.contains_key(k) {
                return self.err(&format!("{field}.{k}"), "not allowed when found is false");
            }
        }
        let (rv, rf) = self.get(m, field, "reason")?;
        let reason = self.string(rv, &rf)?;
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
