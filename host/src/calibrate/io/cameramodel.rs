//! Reader of mrcal's `.cameramodel`: a Python dict literal, as `mrcal.cameramodel.write()`,
//! `mrcal-calibrate-cameras` and Obscura's `--mrcal` ([`super::super::mrcal_model`]) write it.
//!
//! ```text
//! # comments anywhere
//! {
//!     'lensmodel':  'LENSMODEL_OPENCV5',          required: OPENCV4, 5, 8 or 12
//!     'intrinsics': [ fx, fy, cx, cy, k1, … ],    required: 4 + the model's coefficients
//!     'imagersize': [ 640, 480 ],                 required: integers ≥ 1
//!     'extrinsics': [ … ], 'rt_cam_ref': [ … ], 'valid_intrinsics_region': [ … ],
//!     'icam_intrinsics': 0, 'optimization_inputs': b'…'   … and any other key: ignored
//! }
//! ```
//! The grammar read is the literal subset mrcal writes: dicts with string keys, lists and
//! tuples, numbers, strings and bytes (`'…'`, `"…"`, `b'…'`), `True`/`False`/`None`, `#`
//! comments, trailing commas. Nesting is limited to [`MAX_DEPTH`] levels (no stack overflow on
//! `[[[[…`). mrcal has no skew: the camera read has skew 0. Errors name the file, the line and
//! the key.
//!
//! ```
//! use obscura::calibrate::io::cameramodel::parse_cameramodel;
//! let text = "{\n 'lensmodel': 'LENSMODEL_OPENCV4',\n # fx fy cx cy k1 k2 p1 p2\n \
//!             'intrinsics': [ 500, 501, 320, 240, -0.1, 0.01, 0, 0,],\n \
//!             'imagersize': [ 640, 480,],\n}\n";
//! let cam = parse_cameramodel(text, "m.cameramodel".as_ref()).unwrap();
//! assert_eq!(cam.pinhole, [500.0, 501.0, 320.0, 240.0, 0.0]);
//! assert_eq!(cam.distortion, vec![-0.1, 0.01, 0.0, 0.0]);
//! let e = parse_cameramodel(&text.replace("240,", "240"), "m.cameramodel".as_ref()).unwrap_err();
//! assert!(e.to_string().starts_with("m.cameramodel:4: intrinsics:"), "{e}");
//! ```

use std::path::Path;

use obscura_core::camera::distortion::LensModel;

use super::{CameraReadError, read_text, validated};
use crate::calibrate::camera_json::CameraFile;

/// Deepest nesting of lists and dicts accepted (mrcal writes at most 3).
pub const MAX_DEPTH: usize = 16;

type R<T> = Result<T, CameraReadError>;

/// A parsed literal.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    Number(f64),
    Str(String),
    Bytes,
    Bool,
    None,
    List(Vec<(usize, Value)>),
    Dict(Vec<(String, usize, Value)>),
}

/// Reads a `.cameramodel` file (module docs).
///
/// # Errors
/// [`CameraReadError`] naming the file, the line or key, and the problem.
pub fn read_cameramodel(path: &Path) -> R<CameraFile> {
    parse_cameramodel(&read_text(path)?, path)
}

/// Parses `.cameramodel` text; `file` names it in errors.
///
/// # Errors
/// [`CameraReadError`] naming the file, the line or key, and the problem.
pub fn parse_cameramodel(text: &str, file: &Path) -> R<CameraFile> {
    let mut p = Parser {
        bytes: text.as_bytes(),
        pos: 0,
        line: 1,
        file,
    };
    p.skip_space();
    let start = p.line;
    let root = p.value(0, "")?;
    p.skip_space();
    if p.pos < p.bytes.len() {
        return Err(p.err("", "unexpected text after the closing `}`"));
    }
    let Value::Dict(entries) = root else {
        return Err(CameraReadError::new(
            file,
            Some(start),
            "",
            "expected a dict `{ … }`",
        ));
    };
    let get = |key: &str| -> R<(usize, &Value)> {
        entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, l, v)| (*l, v))
            .ok_or_else(|| CameraReadError::new(file, None, key, "missing"))
    };
    let at = |line: usize, key: &str, problem: String| {
        CameraReadError::new(file, Some(line), key, problem)
    };

    let (line, v) = get("lensmodel")?;
    let Value::Str(name) = v else {
        return Err(at(line, "lensmodel", "expected a string".into()));
    };
    let model = LensModel::ALL
        .into_iter()
        .find(|m| m.mrcal_name() == Some(name.as_str()))
        .filter(|m| crate::calibrate::lens::parse_model(m.name()).is_ok())
        .ok_or_else(|| {
            at(
                line,
                "lensmodel",
                format!(
                    "{name:?} is not a model obscura reads (LENSMODEL_OPENCV4, _OPENCV5, \
                     _OPENCV8, _OPENCV12)"
                ),
            )
        })?;

    let (line, v) = get("intrinsics")?;
    let numbers = list_of_numbers(v)
        .ok_or_else(|| at(line, "intrinsics", "expected a list of numbers".into()))?;
    let n = 4 + model.n_distortion();
    if numbers.len() != n {
        return Err(at(
            line,
            "intrinsics",
            format!("{} numbers for {name}, which has {n}", numbers.len()),
        ));
    }
    let (line_size, v) = get("imagersize")?;
    let size = list_of_numbers(v)
        .filter(|s| s.len() == 2)
        .and_then(|s| {
            let int = |x: f64| {
                (x.fract() == 0.0 && x >= 1.0 && x <= u32::MAX as f64).then_some(x as usize)
            };
            Some([int(s[0])?, int(s[1])?])
        })
        .ok_or_else(|| {
            at(
                line_size,
                "imagersize",
                "expected [width, height], integers ≥ 1".into(),
            )
        })?;
    let pinhole = [numbers[0], numbers[1], numbers[2], numbers[3], 0.0];
    validated(file, model, size, pinhole, numbers[4..].to_vec(), None).map_err(|mut e| {
        e.line = Some(line);
        e.field = format!("intrinsics ({})", e.field);
        e
    })
}

fn list_of_numbers(v: &Value) -> Option<Vec<f64>> {
    let Value::List(items) = v else { return None };
    items
        .iter()
        .map(|(_, x)| match x {
            Value::Number(n) => Some(*n),
            _ => None,
        })
        .collect()
}

struct Parser<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    file: &'a Path,
}

impl Parser<'_> {
    fn err(&self, key: &str, problem: impl Into<String>) -> CameraReadError {
        CameraReadError::new(self.file, Some(self.line), key, problem)
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn bump(&mut self) -> Option<u8> {
        let c = self.peek()?;
        self.pos += 1;
        if c == b'\n' {
            self.line += 1;
        }
        Some(c)
    }

    /// Skips white space and `#` comments.
    fn skip_space(&mut self) {
        while let Some(c) = self.peek() {
            if c == b'#' {
                while let Some(d) = self.peek() {
                    if d == b'\n' {
                        break;
                    }
                    self.bump();
                }
            } else if c.is_ascii_whitespace() {
                self.bump();
            } else {
                break;
            }
        }
    }

    fn value(&mut self, depth: usize, key: &str) -> R<Value> {
        if depth > MAX_DEPTH {
            return Err(self.err(key, format!("nested deeper than {MAX_DEPTH} levels")));
        }
        self.skip_space();
        match self.peek() {
            None => Err(self.err(key, "unexpected end of file")),
            Some(b'{') => self.dict(depth),
            Some(b'[') => self.list(depth, b']', key),
            Some(b'(') => self.list(depth, b')', key),
            Some(b'\'' | b'"') => Ok(Value::Str(self.string(key)?)),
            Some(b'b' | b'B') if matches!(self.bytes.get(self.pos + 1), Some(b'\'' | b'"')) => {
                self.bump();
                self.string(key)?;
                Ok(Value::Bytes)
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let word = self.word();
                match word.as_str() {
                    "True" | "False" => Ok(Value::Bool),
                    "None" => Ok(Value::None),
                    _ => Err(self.err(key, format!("unexpected word {word:?}"))),
                }
            }
            Some(_) => self.number(key),
        }
    }

    fn word(&mut self) -> String {
        let start = self.pos;
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_')
        {
            self.bump();
        }
        String::from_utf8_lossy(&self.bytes[start..self.pos]).into_owned()
    }

    fn number(&mut self, key: &str) -> R<Value> {
        let start = self.pos;
        while self
            .peek()
            .is_some_and(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E'))
        {
            self.bump();
        }
        let s = std::str::from_utf8(&self.bytes[start..self.pos]).unwrap_or("");
        if s.is_empty() {
            let c = self.peek().map_or(' ', char::from);
            return Err(self.err(key, format!("unexpected character {c:?}")));
        }
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Value::Number(v)),
            Ok(v) => Err(self.err(key, format!("{s} ({v}) is not a finite number"))),
            Err(_) => Err(self.err(key, format!("{s:?} is not a number"))),
        }
    }

    /// A quoted string (the quote is at `pos`), with Python's simple escapes.
    fn string(&mut self, key: &str) -> R<String> {
        let Some(quote) = self.bump() else {
            return Err(self.err(key, "unexpected end of file"));
        };
        let mut out = Vec::new();
        loop {
            match self.bump() {
                None | Some(b'\n') => return Err(self.err(key, "unterminated string")),
                Some(c) if c == quote => break,
                Some(b'\\') => match self.bump() {
                    None => return Err(self.err(key, "unterminated string")),
                    Some(b'n') => out.push(b'\n'),
                    Some(b't') => out.push(b'\t'),
                    Some(c) => out.push(c),
                },
                Some(c) => out.push(c),
            }
        }
        String::from_utf8(out).map_err(|_| self.err(key, "string is not UTF-8"))
    }

    fn list(&mut self, depth: usize, close: u8, key: &str) -> R<Value> {
        self.bump();
        let mut items = Vec::new();
        loop {
            self.skip_space();
            if self.peek() == Some(close) {
                self.bump();
                return Ok(Value::List(items));
            }
            let line = self.line;
            items.push((line, self.value(depth + 1, key)?));
            self.skip_space();
            match self.bump() {
                Some(b',') => {}
                Some(c) if c == close => return Ok(Value::List(items)),
                Some(c) => {
                    return Err(self.err(
                        key,
                        format!(
                            "expected `,` or `{}`, found {:?}",
                            char::from(close),
                            char::from(c)
                        ),
                    ));
                }
                None => return Err(self.err(key, "unexpected end of file in a list")),
            }
        }
    }

    fn dict(&mut self, depth: usize) -> R<Value> {
        self.bump();
        let mut entries: Vec<(String, usize, Value)> = Vec::new();
        loop {
            self.skip_space();
            if self.peek() == Some(b'}') {
                self.bump();
                return Ok(Value::Dict(entries));
            }
            let line = self.line;
            if !matches!(self.peek(), Some(b'\'' | b'"')) {
                return Err(self.err("", "expected a quoted key or `}`"));
            }
            let key = self.string("")?;
            self.skip_space();
            if self.bump() != Some(b':') {
                return Err(self.err(&key, "expected `:` after the key"));
            }
            let value = self.value(depth + 1, &key)?;
            if let Some((_, first, _)) = entries.iter().find(|(k, _, _)| *k == key) {
                return Err(CameraReadError::new(
                    self.file,
                    Some(line),
                    &key,
                    format!("given twice (first on line {first})"),
                ));
            }
            entries.push((key, line, value));
            self.skip_space();
            match self.bump() {
                Some(b',') => {}
                Some(b'}') => return Ok(Value::Dict(entries)),
                Some(c) => {
                    return Err(self.err(
                        "",
                        format!("expected `,` or `}}`, found {:?}", char::from(c)),
                    ));
                }
                None => return Err(self.err("", "unexpected end of file in the dict")),
            }
        }
    }
}
