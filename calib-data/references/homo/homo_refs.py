#!/usr/bin/env python3
"""Reference values for the HOMO hard cases (docs/hard-cases.md section 2) of obscura-core.

What it computes, from the exact binary value of every input (never its decimal spelling):

* HOMO-1  Intersection l1 x l2 of nearly parallel lines
          l1 = (cos 0.3, sin 0.3, -2), l2 = (cos(0.3 + d), sin(0.3 + d), -2.5)
          for d in 1e-2 .. 1e-12. The f64 inputs are cos and sin, correctly rounded (mpmath,
          60 digits), of the binary doubles 0.3 and fl64(0.3 + d) -- what `f64::cos` computes.
          The f32 inputs are the f32 roundings of those doubles (= of their 17-digit decimal
          spellings; the script asserts that the two roundings agree). The cross product is
          computed EXACTLY with fractions.Fraction and stored as a double-double (hi, lo);
          the Euclidean point X/W, Y/W is stored rounded to the nearest double.
* HOMO-2  The 3D line through (0, 0, 1) with direction (1, 0, dz) against the plane z = 0
          meets it at x = -1/dz (exact rational, rounded to the nearest double), for the binary
          value of dz in each precision.
* HOMO-4  Normalised lines (a, b, c)/sqrt(a^2 + b^2) (mpmath, 60 digits, stored as (hi, lo))
          for the binary values of the inputs in each precision, and the dehomogenised point
          (1, 2, 1e-39), which overflows in f32 and is finite in f64.

Outputs, next to this script and in the crate:
    calib-data/references/homo/homo_refs.json   (values as decimal and as IEEE-754 bit patterns)
    core/checks/src/homo/data.rs                (the Rust tables the shared checks embed)
The Rust tables are what the checks load (each group's `pub mod data`); the JSON is the
human-readable record (with the high-precision values), read by no test.

Regenerate (from the repository root; needs mpmath, tested with mpmath 1.3.0, Python 3.11):
    python3 calib-data/references/homo/homo_refs.py
"""

import json
import os
import struct
from fractions import Fraction

import mpmath as mp

mp.mp.dps = 60

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
JSON_PATH = os.path.join(HERE, "homo_refs.json")
RUST_PATH = os.path.join(ROOT, "core", "checks", "src", "homo", "data.rs")


# ---------------------------------------------------------------------------------------------
# Exact binary helpers
# ---------------------------------------------------------------------------------------------

def f32(x: float) -> float:
    """The f32 nearest to the double x (round to nearest even), as a double (exact)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def f32_neighbours(x: float):
    bits = struct.unpack("<I", struct.pack("<f", x))[0]
    return [struct.unpack("<f", struct.pack("<I", b))[0] for b in (bits - 1, bits + 1)]


def nearest_f32_of_decimal(text: str) -> float:
    """The f32 nearest to the exact decimal `text` (checked by comparing with both neighbours)."""
    exact = Fraction(text)
    cand = f32(float(text))
    for nb in f32_neighbours(cand):
        assert abs(Fraction(cand) - exact) <= abs(Fraction(nb) - exact), text
    return cand


def nearest_double(q) -> float:
    """The double nearest to a Fraction or an mpf (60 digits are far more than 53 bits)."""
    if isinstance(q, Fraction):
        # float(Fraction) rounds correctly (integer true division is correctly rounded).
        return q.numerator / q.denominator
    return float(q)


def double_double(q):
    """(hi, lo): hi = nearest double, lo = nearest double of the remainder."""
    hi = nearest_double(q)
    if isinstance(q, Fraction):
        lo = nearest_double(q - Fraction(hi))
    else:
        lo = float(q - mp.mpf(hi))
    return hi, lo


def bits(x: float) -> str:
    return "0x%016x" % struct.unpack("<Q", struct.pack("<d", x))[0]


def value(x: float) -> dict:
    return {"value": repr(x), "bits": bits(x)}


# ---------------------------------------------------------------------------------------------
# HOMO-1
# ---------------------------------------------------------------------------------------------

HOMO1_DELTAS = ["1e-2", "1e-4", "1e-6", "1e-8", "1e-12"]
PUBLIC_DELTA = "1e-8"


def homo1_inputs(delta: str):
    theta1 = 0.3
    theta2 = 0.3 + float(delta)  # fl64(0.3 + d), as a program computes it
    a1 = float(mp.cos(mp.mpf(theta1)))
    b1 = float(mp.sin(mp.mpf(theta1)))
    a2 = float(mp.cos(mp.mpf(theta2)))
    b2 = float(mp.sin(mp.mpf(theta2)))
    return [a1, b1, -2.0], [a2, b2, -2.5]


def homo1_case(delta: str, precision: str):
    l1, l2 = homo1_inputs(delta)
    if precision == "f32":
        l1 = [nearest_f32_of_decimal(repr(x)) for x in l1]
        l2 = [nearest_f32_of_decimal(repr(x)) for x in l2]
        assert l1 == [f32(x) for x in homo1_inputs(delta)[0]]
        assert l2 == [f32(x) for x in homo1_inputs(delta)[1]]
    a1, b1, c1 = map(Fraction, l1)
    a2, b2, c2 = map(Fraction, l2)
    cross = [b1 * c2 - c1 * b2, c1 * a2 - a1 * c2, a1 * b2 - b1 * a2]
    finite = cross[2] != 0
    point = [nearest_double(cross[0] / cross[2]), nearest_double(cross[1] / cross[2])] if finite else [0.0, 0.0]
    public = " (public)" if delta == PUBLIC_DELTA else ""
    label = "HOMO-1 %s d=%s%s" % (precision, delta, public)
    if finite:
        names = [
            label + ": accurate meet, max error of (x, y, w) [ulp]",
            label + ": Euclidean point rel error",
            label + ": not reported at infinity (Ok finite point)",
            label + ": plain meet, |w - w_exact| / 4eps(|a1b2|+|b1a2|)",
        ]
    else:
        names = [
            label + ": inputs parallel in this precision, accurate meet exact (ulp)",
            label + ": ideal point, w == 0 exactly",
            label + ": try_to_point -> Err(AtInfinity)",
            label + ": plain meet, |w - w_exact| / 4eps(|a1b2|+|b1a2|)",
        ]
    hi_lo = [double_double(q) for q in cross]
    return {
        "label": label,
        "names": names,
        "precision": precision,
        "delta": delta,
        "l1": [value(x) for x in l1],
        "l2": [value(x) for x in l2],
        "cross_hi": [value(h) for h, _ in hi_lo],
        "cross_lo": [value(lo) for _, lo in hi_lo],
        "finite": finite,
        "point": [value(x) for x in point],
    }


# ---------------------------------------------------------------------------------------------
# HOMO-2 (3D near-parallel line and plane)
# ---------------------------------------------------------------------------------------------

HOMO2_DZ = ["1e-17", "1e-30"]


def homo2_case(dz_text: str, precision: str):
    dz = float(dz_text) if precision == "f64" else nearest_f32_of_decimal(dz_text)
    x = nearest_double(-1 / Fraction(dz))
    public = " (public)" if dz_text == "1e-17" else ""
    label = "HOMO-2 %s 3D dir (1,0,%s)%s" % (precision, dz_text, public)
    return {
        "label": label,
        "names": [label + ": finite meet, rel error of x", label + ": y, z exact"],
        "precision": precision,
        "dz": value(dz),
        "x": value(x),
    }


# ---------------------------------------------------------------------------------------------
# HOMO-4
# ---------------------------------------------------------------------------------------------

HOMO4_LINES = [("3e20", "4e20", "1"), ("3e-25", "4e-25", "1e-25")]


def homo4_line_case(spelling, precision: str):
    if precision == "f64":
        line = [float(t) for t in spelling]
    else:
        line = [nearest_f32_of_decimal(t) for t in spelling]
    a, b, c = (mp.mpf(x) for x in line)
    r = mp.sqrt(a * a + b * b)
    hi_lo = [double_double(t / r) for t in (a, b, c)]
    label = "HOMO-4 %s normalise (%s, %s, %s)" % ((precision,) + tuple(spelling))
    return {
        "label": label,
        "names": [label + ": line, max error [ulp]", label + ": plane (a, b, 0, c), max error [ulp]"],
        "precision": precision,
        "line": [value(x) for x in line],
        "normalized_hi": [value(h) for h, _ in hi_lo],
        "normalized_lo": [value(lo) for _, lo in hi_lo],
    }


HOMO4_POINTS = [("1", "2", "1e-39")]
F32_MAX = Fraction(struct.unpack("<f", bytes.fromhex("ffff7f7f"))[0])


def homo4_point_case(spelling, precision: str):
    if precision == "f64":
        p = [float(t) for t in spelling]
        limit = Fraction(1.7976931348623157e308)
    else:
        p = [nearest_f32_of_decimal(t) for t in spelling]
        limit = F32_MAX
    x, y, w = map(Fraction, p)
    euclid = [x / w, y / w]
    finite = all(abs(q) <= limit for q in euclid)
    label = "HOMO-4 %s to_point (%s, %s, %s)" % ((precision,) + tuple(spelling))
    name = label + (": Ok, rel error" if finite else ": Err(AtInfinity), never inf")
    return {
        "label": label,
        "name": name,
        "precision": precision,
        "point": [value(t) for t in p],
        "finite": finite,
        "euclidean": [value(nearest_double(q) if finite else 0.0) for q in euclid],
    }


# ---------------------------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------------------------

def build():
    out = {
        "generator": "calib-data/references/homo/homo_refs.py",
        "command": "python3 calib-data/references/homo/homo_refs.py",
        "mpmath": mp.__version__,
        "homo1": [homo1_case(d, p) for p in ("f64", "f32") for d in HOMO1_DELTAS],
        "homo2_near_parallel": [homo2_case(d, p) for p in ("f64", "f32") for d in HOMO2_DZ],
        "homo4_lines": [homo4_line_case(s, p) for p in ("f64", "f32") for s in HOMO4_LINES],
        "homo4_points": [homo4_point_case(s, p) for p in ("f64", "f32") for s in HOMO4_POINTS],
    }
    # Sanity: the public HOMO-1 variant as stated in docs/hard-cases.md.
    pub = [c for c in out["homo1"] if c["label"] == "HOMO-1 f64 d=1e-8 (public)"][0]
    px, py = float(pub["point"][0]["value"]), float(pub["point"][1]["value"])
    assert abs(px / -1.4776008435e7 - 1) < 1e-10 and abs(py / 4.7766825089e7 - 1) < 1e-10, (px, py)
    return out


def rust_f64(v: dict) -> str:
    return "f64::from_bits(%s) /* %s */" % (v["bits"][:2] + "_".join(
        [v["bits"][2 + 4 * i:6 + 4 * i] for i in range(4)]), v["value"])


def rust_arr(vs) -> str:
    return "[" + ", ".join(rust_f64(v) for v in vs) + "]"


def rust_str(s: str) -> str:
    return json.dumps(s, ensure_ascii=False)


def rust_names(ns) -> str:
    return "[" + ", ".join(rust_str(n) for n in ns) + "]"


def render_rust(out) -> str:
    lines = []
    w = lines.append
    w("//! Reference tables for the HOMO checks (docs/hard-cases.md section 2).")
    w("//!")
    w("//! Generated by `calib-data/references/homo/homo_refs.py`; do not edit. Regenerate from the")
    w("//! repository root with:")
    w("//!")
    w("//! ```text")
    w("//! /usr/bin/python3 calib-data/references/homo/homo_refs.py")
    w("//! ```")
    w("//!")
    w("//! The same values are in `calib-data/references/homo/homo_refs.json`.")
    w("//!")
    w("//! Every value is the exact IEEE-754 bit pattern of an f64 (the decimal in the comment is for")
    w("//! reading). f32 inputs are f64 values that are exactly representable in f32.")
    w("")
    w("/// HOMO-1: intersection of two nearly parallel lines.")
    w("#[derive(Clone, Copy, Debug)]")
    w("pub struct Homo1Case {")
    w("    /// Case label (also the key in the JSON file).")
    w("    pub label: &'static str,")
    w("    /// Check names: accurate meet, Euclidean point or ideal point, finiteness, plain meet.")
    w("    pub names: [&'static str; 4],")
    w("    /// First line (a, b, c).")
    w("    pub l1: [f64; 3],")
    w("    /// Second line (a, b, c).")
    w("    pub l2: [f64; 3],")
    w("    /// Exact l1 x l2, high parts (nearest double).")
    w("    pub cross_hi: [f64; 3],")
    w("    /// Exact l1 x l2, low parts (nearest double of exact - hi).")
    w("    pub cross_lo: [f64; 3],")
    w("    /// Whether the exact w is non-zero (the lines are not parallel in this precision).")
    w("    pub finite: bool,")
    w("    /// The exact Euclidean intersection (x/w, y/w), nearest double; zeros when not finite.")
    w("    pub point: [f64; 2],")
    w("}")
    w("")
    w("/// HOMO-2: the line through (0, 0, 1) with direction (1, 0, dz) against the plane z = 0.")
    w("#[derive(Clone, Copy, Debug)]")
    w("pub struct Homo2NearParallelCase {")
    w("    /// Case label (also the key in the JSON file).")
    w("    pub label: &'static str,")
    w("    /// Check names: relative error of x, exactness of y and z.")
    w("    pub names: [&'static str; 2],")
    w("    /// The z component of the direction.")
    w("    pub dz: f64,")
    w("    /// The exact x = -1/dz of the intersection, nearest double.")
    w("    pub x: f64,")
    w("}")
    w("")
    w("/// HOMO-4: normalising a line (a, b, c) to a unit normal.")
    w("#[derive(Clone, Copy, Debug)]")
    w("pub struct Homo4LineCase {")
    w("    /// Case label (also the key in the JSON file).")
    w("    pub label: &'static str,")
    w("    /// Check names: the line, and the plane (a, b, 0, c).")
    w("    pub names: [&'static str; 2],")
    w("    /// The line (a, b, c).")
    w("    pub line: [f64; 3],")
    w("    /// (a, b, c)/sqrt(a^2 + b^2), high parts.")
    w("    pub normalized_hi: [f64; 3],")
    w("    /// (a, b, c)/sqrt(a^2 + b^2), low parts.")
    w("    pub normalized_lo: [f64; 3],")
    w("}")
    w("")
    w("/// HOMO-4: dehomogenising a point with a tiny w.")
    w("#[derive(Clone, Copy, Debug)]")
    w("pub struct Homo4PointCase {")
    w("    /// Case label (also the key in the JSON file).")
    w("    pub label: &'static str,")
    w("    /// Check name.")
    w("    pub name: &'static str,")
    w("    /// The homogeneous point (x, y, w).")
    w("    pub point: [f64; 3],")
    w("    /// Whether (x/w, y/w) is finite in this precision.")
    w("    pub finite: bool,")
    w("    /// The exact (x/w, y/w), nearest double; zeros when not finite.")
    w("    pub euclidean: [f64; 2],")
    w("}")

    def table(const, ty, cases, render):
        w("")
        w("/// %s cases for %s." % (ty, "f64" if const.endswith("F64") else "f32"))
        w("pub const %s: [%s; %d] = [" % (const, ty, len(cases)))
        for case in cases:
            w("    %s {" % ty)
            for line in render(case):
                w("        " + line)
            w("    },")
        w("];")

    def r1(c):
        return [
            "label: %s," % rust_str(c["label"]),
            "names: %s," % rust_names(c["names"]),
            "l1: %s," % rust_arr(c["l1"]),
            "l2: %s," % rust_arr(c["l2"]),
            "cross_hi: %s," % rust_arr(c["cross_hi"]),
            "cross_lo: %s," % rust_arr(c["cross_lo"]),
            "finite: %s," % ("true" if c["finite"] else "false"),
            "point: %s," % rust_arr(c["point"]),
        ]

    def r2(c):
        return [
            "label: %s," % rust_str(c["label"]),
            "names: %s," % rust_names(c["names"]),
            "dz: %s," % rust_f64(c["dz"]),
            "x: %s," % rust_f64(c["x"]),
        ]

    def r4l(c):
        return [
            "label: %s," % rust_str(c["label"]),
            "names: %s," % rust_names(c["names"]),
            "line: %s," % rust_arr(c["line"]),
            "normalized_hi: %s," % rust_arr(c["normalized_hi"]),
            "normalized_lo: %s," % rust_arr(c["normalized_lo"]),
        ]

    def r4p(c):
        return [
            "label: %s," % rust_str(c["label"]),
            "name: %s," % rust_str(c["name"]),
            "point: %s," % rust_arr(c["point"]),
            "finite: %s," % ("true" if c["finite"] else "false"),
            "euclidean: %s," % rust_arr(c["euclidean"]),
        ]

    for prec in ("f64", "f32"):
        suffix = prec.upper()
        table("HOMO1_" + suffix, "Homo1Case", [c for c in out["homo1"] if c["precision"] == prec], r1)
        table("HOMO2_NEAR_PARALLEL_" + suffix, "Homo2NearParallelCase",
              [c for c in out["homo2_near_parallel"] if c["precision"] == prec], r2)
        table("HOMO4_LINES_" + suffix, "Homo4LineCase",
              [c for c in out["homo4_lines"] if c["precision"] == prec], r4l)
        table("HOMO4_POINTS_" + suffix, "Homo4PointCase",
              [c for c in out["homo4_points"] if c["precision"] == prec], r4p)
    return "\n".join(lines) + "\n"


def main():
    out = build()
    with open(JSON_PATH, "w", encoding="utf-8") as f:
        json.dump(out, f, indent=1, ensure_ascii=False)
        f.write("\n")
    os.makedirs(os.path.dirname(RUST_PATH), exist_ok=True)
    with open(RUST_PATH, "w", encoding="utf-8") as f:
        f.write(render_rust(out))
    print("wrote", os.path.relpath(JSON_PATH, ROOT), "and", os.path.relpath(RUST_PATH, ROOT))


if __name__ == "__main__":
    main()
