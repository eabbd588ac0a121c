//! The layout of the JSON files Obscura writes: `serde_json`'s pretty printer (two-space
//! indentation, `"key": value`, one member or element a line), except that some arrays are
//! written on one line, `[a, b, c]` — which ones is the file's [`OneLine`] rule.
//!
//! `serde_json` writes a document in one pass and cannot look ahead into an array, so
//! [`to_string`] serialises twice: the first pass only records, array by array in the order
//! they open, whether the rule allows one line; the second writes with those decisions.
//!
//! ```
//! use obscura::formats::json_layout::{Floats, OneLine, to_string};
//! #[derive(serde::Serialize)]
//! struct Doc { size: [u32; 2], points: Vec<[f64; 2]>, views: Vec<View> }
//! #[derive(serde::Serialize)]
//! struct View { name: &'static str }
//! let doc = Doc { size: [4, 3], points: vec![[0.5, 1.0]], views: vec![View { name: "a" }] };
//! assert_eq!(
//!     to_string(&doc, OneLine::WithoutContainers, Floats::Shortest),
//!     "{\n  \"size\": [4, 3],\n  \"points\": [\n    [0.5, 1.0]\n  ],\n  \"views\": [\n    {\n      \
//!      \"name\": \"a\"\n    }\n  ]\n}\n"
//! );
//! assert!(to_string(&doc, OneLine::WithoutObjects, Floats::Display)
//!     .contains("\"points\": [[0.5, 1]],"));
//! ```

use std::io::{self, Write};

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter, Serializer};

/// Which arrays are written on one line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OneLine {
    /// An array none of whose elements is an array or an object (`truth.json`: every list of
    /// numbers, flags or names; a list of pixels has one pixel a line).
    WithoutContainers,
    /// An array with no object anywhere inside it (`corners.json`: a whole list of corners
    /// `[[x, y], …]` on one line; the list of image entries one entry a block).
    WithoutObjects,
}

/// How floating-point numbers are written (both read back bit for bit).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Floats {
    /// `serde_json`'s shortest round-trip form (`1.0`, `1e-7`).
    Shortest,
    /// Rust's `Display` of `f64`: shortest round-trip digits without an exponent and without
    /// a `.0` on integers (`1`, `0.0000001`).
    Display,
}

/// The JSON text of `value` in the layout `one_line`, with a final newline. Non-finite
/// numbers are written as `null` (as `serde_json` writes them).
#[must_use]
pub fn to_string<T: Serialize + ?Sized>(value: &T, one_line: OneLine, floats: Floats) -> String {
    let mut recorder = Recorder {
        rule: one_line,
        open: Vec::new(),
        one_line: Vec::new(),
    };
    // Serialising our own types into a sink or a Vec cannot fail (no map has non-string keys).
    let _ = value.serialize(&mut Serializer::with_formatter(io::sink(), &mut recorder));
    let mut layout = Layout {
        decisions: recorder.one_line.into_iter(),
        floats,
        indent: 0,
        has_value: false,
        arrays: Vec::new(),
    };
    let mut out = Vec::new();
    let _ = value.serialize(&mut Serializer::with_formatter(&mut out, &mut layout));
    out.push(b'\n');
    String::from_utf8(out).unwrap_or_default()
}

/// Pass 1: for every array, in the order they open, whether it may be written on one line.
struct Recorder {
    rule: OneLine,
    /// The open containers, innermost last: `Some(k)` for the array of decision `k`, `None`
    /// for an object.
    open: Vec<Option<usize>>,
    one_line: Vec<bool>,
}

impl Recorder {
    fn opening(&mut self, is_object: bool) {
        match self.rule {
            OneLine::WithoutContainers => {
                if let Some(Some(k)) = self.open.last()
                    && let Some(d) = self.one_line.get_mut(*k)
                {
                    *d = false;
                }
            }
            OneLine::WithoutObjects if is_object => {
                for k in self.open.iter().flatten() {
                    if let Some(d) = self.one_line.get_mut(*k) {
                        *d = false;
                    }
                }
            }
            OneLine::WithoutObjects => {}
        }
    }
}

impl Formatter for &mut Recorder {
    fn begin_array<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.opening(false);
        self.open.push(Some(self.one_line.len()));
        self.one_line.push(true);
        Ok(())
    }

    fn end_array<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.open.pop();
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.opening(true);
        self.open.push(None);
        Ok(())
    }

    fn end_object<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.open.pop();
        Ok(())
    }
}

/// Pass 2: `serde_json`'s `PrettyFormatter` (two spaces), with the recorded arrays on one line.
struct Layout {
    decisions: std::vec::IntoIter<bool>,
    floats: Floats,
    /// Indentation level of the pretty-printed containers.
    indent: usize,
    /// Whether the innermost pretty-printed container has an element (as `PrettyFormatter`).
    has_value: bool,
    /// The open arrays, innermost last: `true` for one written on one line.
    arrays: Vec<bool>,
}

impl Layout {
    fn in_one_line(&self) -> bool {
        self.arrays.last().copied().unwrap_or(false)
    }

    fn newline<W: ?Sized + Write>(&self, w: &mut W, first: bool) -> io::Result<()> {
        w.write_all(if first { b"\n" } else { b",\n" })?;
        for _ in 0..self.indent {
            w.write_all(b"  ")?;
        }
        Ok(())
    }
}

impl Formatter for &mut Layout {
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        // Inside a one-line array everything is on that line.
        let one_line = self.decisions.next().unwrap_or(false) || self.in_one_line();
        self.arrays.push(one_line);
        if !one_line {
            self.indent += 1;
            self.has_value = false;
        }
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if !self.arrays.pop().unwrap_or(false) {
            self.indent = self.indent.saturating_sub(1);
            if self.has_value {
                self.newline(w, true)?;
            }
        }
        w.write_all(b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if self.in_one_line() {
            if first { Ok(()) } else { w.write_all(b", ") }
        } else {
            self.newline(w, first)
        }
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        if !self.in_one_line() {
            self.has_value = true;
        }
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        // An object is never inside a one-line array (both rules exclude it): pretty.
        self.arrays.push(false);
        self.indent += 1;
        self.has_value = false;
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.arrays.pop();
        self.indent = self.indent.saturating_sub(1);
        if self.has_value {
            self.newline(w, true)?;
        }
        w.write_all(b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.newline(w, first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn write_f64<W: ?Sized + Write>(&mut self, w: &mut W, value: f64) -> io::Result<()> {
        match self.floats {
            Floats::Shortest => CompactFormatter.write_f64(w, value),
            Floats::Display => write!(w, "{value}"),
        }
    }

    fn write_f32<W: ?Sized + Write>(&mut self, w: &mut W, value: f32) -> io::Result<()> {
        match self.floats {
            Floats::Shortest => CompactFormatter.write_f32(w, value),
            Floats::Display => write!(w, "{value}"),
        }
    }
}
