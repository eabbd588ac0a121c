//! The JSON documents of the workspace's fixtures and generated tables, read and written with
//! `serde_json`.
//!
//! Reading: [`Json::parse`] is `serde_json` (with `float_roundtrip`, so a number parses
//! correctly rounded, exactly as Rust's `str::parse::<f64>` does: a test compares a fixture's
//! number with a table entry bit for bit, whatever library wrote the JSON).
//!
//! Writing: a [`Json`] keeps its object keys in the order they were built (the generated
//! tables list operations, chips and backends in a meaningful order; `serde_json`'s own map
//! sorts them), and [`Json::pretty`] writes it through `serde_json` with the tables' layout
//! (`TableFormatter`): two-space indentation, arrays of scalars on one line, floats as
//! Rust's `{:?}` writes them (shortest round-trip form).

use std::io::{self, Write};

use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};
use serde_json::ser::{CharEscape, Formatter};

/// A JSON value. Objects keep their keys in the order given (a parsed document: in
/// `serde_json`'s order, sorted).
#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i128),
    /// A number that is not an integer of 64 bits (always finite).
    Float(f64),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Json>),
    /// An object, in the order given.
    Object(Vec<(String, Json)>),
}

impl Json {
    /// Parses a whole document (standard JSON, RFC 8259, and nothing else).
    ///
    /// # Errors
    /// `serde_json`'s message, with the line and column of the first error.
    pub fn parse(text: &str) -> Result<Self, String> {
        serde_json::from_str::<serde_json::Value>(text)
            .map(Self::from)
            .map_err(|e| e.to_string())
    }

    /// The member `key` of an object.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<&Self> {
        match self {
            Self::Object(m) => m.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The elements of an array.
    #[must_use]
    pub fn as_array(&self) -> Option<&[Self]> {
        match self {
            Self::Array(a) => Some(a),
            _ => None,
        }
    }

    /// A number as f64 (an integer converted, correctly rounded).
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Float(x) => Some(*x),
            #[allow(clippy::cast_precision_loss)]
            Self::Int(n) => Some(*n as f64),
            _ => None,
        }
    }

    /// A non-negative integer.
    #[must_use]
    pub fn as_u64(&self) -> Option<u64> {
        match self {
            Self::Int(n) => u64::try_from(*n).ok(),
            _ => None,
        }
    }

    /// A string.
    #[must_use]
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Self::String(s) => Some(s),
            _ => None,
        }
    }

    /// A number value from an f64 (non-finite values become `null`).
    #[must_use]
    pub fn num(x: f64) -> Self {
        if x.is_finite() {
            Self::Float(x)
        } else {
            Self::Null
        }
    }

    /// A number value from an integer.
    #[must_use]
    pub fn int(x: impl Into<i128>) -> Self {
        Self::Int(x.into())
    }

    /// A string value.
    #[must_use]
    pub fn str(s: impl Into<String>) -> Self {
        Self::String(s.into())
    }

    /// The document, pretty-printed with two-space indentation; arrays of scalars stay on
    /// one line (`TableFormatter`); a final newline.
    #[must_use]
    pub fn pretty(&self) -> String {
        let mut one_line = Vec::new();
        self.arrays_on_one_line(&mut one_line);
        let formatter = TableFormatter {
            one_line_arrays: one_line.into_iter(),
            indent: 0,
            has_value: false,
            open: Vec::new(),
        };
        let mut out = Vec::new();
        let mut ser = serde_json::Serializer::with_formatter(&mut out, formatter);
        // Writing a `Json` into a Vec cannot fail: every key is a string.
        let _ = self.serialize(&mut ser);
        out.push(b'\n');
        String::from_utf8(out).unwrap_or_default()
    }

    fn is_scalar(&self) -> bool {
        !matches!(self, Self::Array(_) | Self::Object(_))
    }

    /// For every array inside `self`, in the order they are written: whether all its elements
    /// are scalars (it goes on one line).
    fn arrays_on_one_line(&self, out: &mut Vec<bool>) {
        match self {
            Self::Array(a) => {
                out.push(a.iter().all(Self::is_scalar));
                for v in a {
                    v.arrays_on_one_line(out);
                }
            }
            Self::Object(m) => {
                for (_, v) in m {
                    v.arrays_on_one_line(out);
                }
            }
            _ => {}
        }
    }
}

impl From<serde_json::Value> for Json {
    fn from(v: serde_json::Value) -> Self {
        use serde_json::Value as V;
        match v {
            V::Null => Self::Null,
            V::Bool(b) => Self::Bool(b),
            V::Number(n) => match (n.as_i64(), n.as_u64()) {
                (Some(i), _) => Self::Int(i.into()),
                (None, Some(u)) => Self::Int(u.into()),
                (None, None) => n.as_f64().map_or(Self::Null, Self::Float),
            },
            V::String(s) => Self::String(s),
            V::Array(a) => Self::Array(a.into_iter().map(Self::from).collect()),
            V::Object(m) => Self::Object(m.into_iter().map(|(k, v)| (k, Self::from(v))).collect()),
        }
    }
}

impl Serialize for Json {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Null => s.serialize_unit(),
            Self::Bool(b) => s.serialize_bool(*b),
            Self::Int(n) => s.serialize_i128(*n),
            Self::Float(x) => s.serialize_f64(*x),
            Self::String(t) => s.serialize_str(t),
            Self::Array(a) => {
                let mut seq = s.serialize_seq(Some(a.len()))?;
                for v in a {
                    seq.serialize_element(v)?;
                }
                seq.end()
            }
            Self::Object(m) => {
                let mut map = s.serialize_map(Some(m.len()))?;
                for (k, v) in m {
                    map.serialize_entry(k, v)?;
                }
                map.end()
            }
        }
    }
}

/// The tables' layout: `serde_json`'s pretty form (two spaces, `"key": value`), except that an
/// array of scalars is written on one line (`[1, 2]`), an object's closing brace always on its
/// own line, floats as Rust's `{:?}` (`1.0`, `1e-7`) and control characters other than `\n`,
/// `\r`, `\t` as `\u00XX` — the bytes of every table written so far. A formatter cannot look
/// ahead into an array, so it is given, array by array in the order they open, whether each
/// goes on one line (`Json::arrays_on_one_line`).
struct TableFormatter {
    one_line_arrays: std::vec::IntoIter<bool>,
    indent: usize,
    has_value: bool,
    /// The open containers, innermost last: `true` for an array on one line.
    open: Vec<bool>,
}

impl TableFormatter {
    fn in_one_line(&self) -> bool {
        self.open.last().copied().unwrap_or(false)
    }

    fn newline<W: ?Sized + Write>(&self, w: &mut W, comma: bool) -> io::Result<()> {
        w.write_all(if comma { b",\n" } else { b"\n" })?;
        for _ in 0..self.indent {
            w.write_all(b"  ")?;
        }
        Ok(())
    }
}

impl Formatter for TableFormatter {
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        let one_line = self.one_line_arrays.next().unwrap_or(false);
        self.open.push(one_line);
        if !one_line {
            self.indent += 1;
            self.has_value = false;
        }
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if !self.open.pop().unwrap_or(false) {
            self.indent = self.indent.saturating_sub(1);
            if self.has_value {
                self.newline(w, false)?;
            }
        }
        w.write_all(b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if self.in_one_line() {
            if first { Ok(()) } else { w.write_all(b", ") }
        } else {
            self.newline(w, !first)
        }
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        if !self.in_one_line() {
            self.has_value = true;
        }
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open.push(false);
        self.indent += 1;
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.open.pop();
        self.indent = self.indent.saturating_sub(1);
        self.newline(w, false)?;
        w.write_all(b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.newline(w, !first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn write_f64<W: ?Sized + Write>(&mut self, w: &mut W, value: f64) -> io::Result<()> {
        write!(w, "{value:?}")
    }

    fn write_char_escape<W: ?Sized + Write>(
        &mut self,
        w: &mut W,
        escape: CharEscape,
    ) -> io::Result<()> {
        match escape {
            CharEscape::Quote => w.write_all(b"\\\""),
            CharEscape::ReverseSolidus => w.write_all(b"\\\\"),
            CharEscape::LineFeed => w.write_all(b"\\n"),
            CharEscape::CarriageReturn => w.write_all(b"\\r"),
            CharEscape::Tab => w.write_all(b"\\t"),
            CharEscape::Solidus => w.write_all(b"/"),
            CharEscape::Backspace => w.write_all(b"\\u0008"),
            CharEscape::FormFeed => w.write_all(b"\\u000c"),
            CharEscape::AsciiControl(c) => write!(w, "\\u{:04x}", c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Json;

    #[test]
    fn round_trips_a_document() {
        let text = r#"{"a": [1, -2.5e-3, 0.1], "b": {"c": "x\"y\u0041\u0001"}, "d": [true, false, null], "e": [], "f": [[1], {"g": 2}]}"#;
        let v = Json::parse(text).expect("parses");
        assert_eq!(
            v.get("a").and_then(|a| a.as_array()).map(<[Json]>::len),
            Some(3)
        );
        assert_eq!(
            v.get("a")
                .and_then(|a| a.as_array())
                .and_then(|a| a[1].as_f64()),
            Some(-2.5e-3)
        );
        assert_eq!(
            v.get("b").and_then(|b| b.get("c")).and_then(Json::as_str),
            Some("x\"yA\u{1}")
        );
        assert_eq!(Json::parse(&v.pretty()).expect("re-parses"), v);
    }

    #[test]
    fn writes_the_tables_layout() {
        let v = Json::Object(vec![
            (
                "z".into(),
                Json::Array(vec![Json::int(1), Json::num(1e-7), Json::Null]),
            ),
            (
                "a".into(),
                Json::Array(vec![Json::Array(vec![]), Json::str("t\u{8}")]),
            ),
            ("o".into(), Json::Object(vec![])),
            ("x".into(), Json::num(2.0)),
        ]);
        assert_eq!(
            v.pretty(),
            "{\n  \"z\": [1, 1e-7, null],\n  \"a\": [\n    [],\n    \"t\\u0008\"\n  ],\n  \"o\": {\n  \
             },\n  \"x\": 2.0\n}\n"
        );
    }

    #[test]
    fn rejects_malformed_input() {
        for bad in [
            "",
            "[1,]",
            "{\"a\" 1}",
            "01x",
            "[1] 2",
            "\"open",
            "-",
            "1.e3",
        ] {
            assert!(Json::parse(bad).is_err(), "{bad:?} must not parse");
        }
    }

    #[test]
    fn parses_numbers_correctly_rounded() {
        // 0.1 + 0.2 is not 0.3: its shortest text parses back to the same double.
        let v = Json::parse("[0.30000000000000004, 5e-324, 1e308]").expect("parses");
        let a = v.as_array().expect("array");
        assert_eq!(a[0].as_f64(), Some(0.1 + 0.2));
        assert_eq!(a[1].as_f64(), Some(f64::from_bits(1)));
        assert_eq!(a[2].as_f64(), Some(1e308));
    }
}
