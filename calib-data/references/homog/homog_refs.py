#!/usr/bin/env python3
"""Exact references for the 2D transform and homography hard cases of obscura-core.

What it computes (docs/hard-cases.md ids in brackets), always from the exact binary value of each
input (`Fraction(float)` is exact; f32 inputs are first rounded to f32 with `struct`):

- [HOMOG-1] a 9x6 board (30 mm pitch, 0..240 x 0..150 mm) mapped by an exactly representable
  homography to a ~60 px patch near pixel (3900, 2950): the exact images (rationals, rounded
  once to f64), the true H normalised to unit Frobenius norm with det > 0 (mpmath, 50 digits),
  and the condition numbers sigma1/sigma8 of the raw and of the Hartley-normalised DLT matrix
  (eigenvalues of A^T A at 60 digits).
- [HOMOG-3] the opencv #4834 correspondences: the exact null vector of their DLT system
  (rank 8; h22 = 0, the source origin maps to infinity), normalised as above.
- [minimal] a four-point case far from the origin: the exact homography, normalised.
- [HOMOG-2] collinear, near-collinear and repeated-point sets plus controls: for four points
  the minimal collinearity measure min |det[pi pj pk]| / scale^2 in Hartley-normalised
  coordinates (scale = mean distance to the centroid, so scale^2 = 2 there), for every set
  sigma8/sigma1 of the normalised DLT matrix, and whether obscura must reject it in f64 and in
  f32 (the thresholds of core/src/fit/thresholds.rs: 1e-9, 1e-10, each raised to the
  precision floor 1e3*eps).
- [XFORM-2/3, ROT] exact inverses of an affine map and of a homography, the exact 1-norm rcond
  of the ill-conditioned XFORM-2 matrices, and cos/sin/atan2 of binary angles at 50 digits.

Regenerate (from the repository root):

    python3 calib-data/references/homog/homog_refs.py

It writes calib-data/references/homog/homog_refs.json (floats as shortest round-trip decimal
strings, so any correctly rounding parser recovers the exact binary value) and the Rust tables
core/checks/src/homog_fit/data.rs and core/checks/src/xform2/data.rs (generated; edit this
script, not them).
The Rust tables are what the checks load (each group's `pub mod data`); the JSON is the
human-readable record (with the high-precision values), read by no test.
Needs mpmath (pip install mpmath).
"""

import json
import os
import struct
from fractions import Fraction as F

import mpmath as mp

mp.mp.dps = 60

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
JSON_PATH = os.path.join(HERE, "homog_refs.json")
HOMOG_RS = os.path.join(ROOT, "core", "checks", "src", "homog_fit", "data.rs")
XFORM_RS = os.path.join(ROOT, "core", "checks", "src", "xform2", "data.rs")

EPS64 = 2.0 ** -52
EPS32 = 2.0 ** -23
RCOND_FACTOR = 1e3


def f32(x):
    """x rounded to the nearest f32, as a Python float (exact)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def exact(x):
    return F(x)


def to_f64(q):
    """Correctly rounded f64 of a rational or mpf."""
    if isinstance(q, F):
        return q.numerator / q.denominator  # int true division rounds correctly
    return float(q)


# ---------------------------------------------------------------- exact linear algebra

def null_space(rows):
    """Exact null space basis of a list of rows of Fractions (reduced row echelon form)."""
    m = [list(r) for r in rows]
    ncols = len(m[0])
    pivots = []
    r = 0
    for col in range(ncols):
        piv = next((i for i in range(r, len(m)) if m[i][col] != 0), None)
        if piv is None:
            continue
        m[r], m[piv] = m[piv], m[r]
        p = m[r][col]
        m[r] = [x / p for x in m[r]]
        for i in range(len(m)):
            if i != r and m[i][col] != 0:
                f = m[i][col]
                m[i] = [a - f * b for a, b in zip(m[i], m[r])]
        pivots.append(col)
        r += 1
        if r == len(m):
            break
    free = [c for c in range(ncols) if c not in pivots]
    basis = []
    for fc in free:
        v = [F(0)] * ncols
        v[fc] = F(1)
        for i, pc in enumerate(pivots):
            v[pc] = -m[i][fc]
        basis.append(v)
    return basis


def dlt_rows(src, dst):
    """The exact DLT rows (row-major h) of correspondences given as Fractions."""
    rows = []
    for (x, y), (u, v) in zip(src, dst):
        rows.append([x, y, F(1), F(0), F(0), F(0), -u * x, -u * y, -u])
        rows.append([F(0), F(0), F(0), x, y, F(1), -v * x, -v * y, -v])
    return rows


def det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def canonical(h):
    """9 entries (row-major, exact or mpf) -> unit Frobenius norm, det > 0, as f64."""
    hm = [mp.mpf(x.numerator) / x.denominator if isinstance(x, F) else mp.mpf(x) for x in h]
    n = mp.sqrt(sum(x * x for x in hm))
    u = [x / n for x in hm]
    d = det3([u[0:3], u[3:6], u[6:9]])
    if d < 0:
        u = [-x for x in u]
    return [float(x) for x in u]


def apply_h(h, p):
    x, y = p
    w = h[6] * x + h[7] * y + h[8]
    return ((h[0] * x + h[1] * y + h[2]) / w, (h[3] * x + h[4] * y + h[5]) / w)


def hartley(points):
    """mpf Hartley normalisation (centroid, scale) of exact points."""
    n = len(points)
    cx = sum(mp.mpf(p[0].numerator) / p[0].denominator for p in points) / n
    cy = sum(mp.mpf(p[1].numerator) / p[1].denominator for p in points) / n
    mean = sum(mp.sqrt((mpq(p[0]) - cx) ** 2 + (mpq(p[1]) - cy) ** 2) for p in points) / n
    return cx, cy, mp.sqrt(2) / mean if mean != 0 else mp.inf


def mpq(q):
    return mp.mpf(q.numerator) / q.denominator


def sigmas(rows):
    """Singular values (descending) of a matrix of mpf rows, via the eigenvalues of A^T A."""
    a = mp.matrix([[mpq(x) if isinstance(x, F) else mp.mpf(x) for x in r] for r in rows])
    ata = a.T * a
    ev = mp.eigsy(ata, eigvals_only=True)
    return sorted((mp.sqrt(max(e, 0)) for e in ev), reverse=True)


def normalized_rows(src, dst):
    """Rows of the Hartley-normalised DLT matrix (mpf)."""
    cs = hartley(src)
    cd = hartley(dst)
    rows = []
    for (x, y), (u, v) in zip(src, dst):
        px, py = (mpq(x) - cs[0]) * cs[2], (mpq(y) - cs[1]) * cs[2]
        qx, qy = (mpq(u) - cd[0]) * cd[2], (mpq(v) - cd[1]) * cd[2]
        rows.append([px, py, 1, 0, 0, 0, -qx * px, -qx * py, -qx])
        rows.append([0, 0, 0, px, py, 1, -qy * px, -qy * py, -qy])
    return rows


def min_triangle_measure(points):
    """min |det[pi pj pk]| / scale^2 over the triples of four points (scale: mean distance)."""
    cx, cy, k = hartley(points)
    q = [((mpq(p[0]) - cx) * k, (mpq(p[1]) - cy) * k) for p in points]
    best = mp.inf
    for i, j, l in [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]:
        ux, uy = q[j][0] - q[i][0], q[j][1] - q[i][1]
        vx, vy = q[l][0] - q[i][0], q[l][1] - q[i][1]
        best = min(best, abs(ux * vy - uy * vx) / 2)  # scale^2 = 2 after normalisation
    return best


def floor_bound(bound, eps):
    return max(bound, RCOND_FACTOR * eps)


# ---------------------------------------------------------------- HOMOG-1

def homog1():
    src = [(F(30 * i), F(30 * j)) for j in range(6) for i in range(9)]
    # H = T(3900, 2950)·H0: H0 maps mm to a local ~60 px patch (0.25 px/mm, a small rotation and
    # shear, 1.5 % perspective); T moves the patch to the corner of a 12 Mpx image. Every
    # entry is dyadic with ≤ 24 significant bits, so H is exact in f32 and f64.
    h0 = [F(1, 4), F(1, 32), F(0), F(-3, 128), F(1, 4), F(0), F(1, 16384), F(-1, 32768), F(1)]
    t = [F(1), F(0), F(3900), F(0), F(1), F(2950), F(0), F(0), F(1)]
    h = [sum(t[3 * i + k] * h0[3 * k + j] for k in range(3)) for i in range(3) for j in range(3)]
    for x in h:
        assert f32(to_f64(x)) == to_f64(x) and F(to_f64(x)) == x, "H must be exact in f32"
    dst = [apply_h(h, p) for p in src]
    cond_raw = sigmas(dlt_rows(src, dst))
    cond_norm = sigmas(normalized_rows(src, dst))
    return {
        "src": [[to_f64(x), to_f64(y)] for x, y in src],
        "dst": [[to_f64(x), to_f64(y)] for x, y in dst],
        "h_true": [to_f64(x) for x in h],
        "h_true_canonical": canonical(h),
        "cond_raw_sigma1_over_sigma8": float(cond_raw[0] / cond_raw[7]),
        "cond_normalized_sigma1_over_sigma8": float(cond_norm[0] / cond_norm[7]),
        "f32_floor_ulp_3900": 2.0 ** -12,
    }


# ---------------------------------------------------------------- HOMOG-3 and minimal

def exact_homography(src, dst):
    basis = null_space(dlt_rows(src, dst))
    assert len(basis) == 1, "the DLT system must have rank 8"
    h = basis[0]
    m = max(abs(x) for x in h)
    h = [x / m for x in h]
    for p, q in zip(src, dst):
        assert apply_h(h, p) == q, "inconsistent correspondences"
    return h


def homog3():
    p1 = [[1, 1], [2, 2], [-1, 1], [-2, 2], [0, 1]]
    p2 = [[1, 0], [1, 1], [0, 0], [0, 1], [0.5, 0]]
    src = [(exact(x), exact(y)) for x, y in p1]
    dst = [(exact(x), exact(y)) for x, y in p2]
    h = exact_homography(src, dst)
    assert h[8] == 0, "opencv #4834: h22 = 0"
    return {
        "src": [[float(x), float(y)] for x, y in p1],
        "dst": [[float(x), float(y)] for x, y in p2],
        "h_exact_maxabs": [to_f64(x) for x in h],
        "h_exact_maxabs_rational": [str(x) for x in h],
        "h_canonical": canonical(h),
    }


def minimal4():
    s = [[100.0, 100.0], [300.0, 120.0], [280.0, 310.0], [90.0, 290.0]]
    d = [[1000.5, 800.25], [1400.75, 780.5], [1450.0, 1210.0], [980.0, 1190.125]]
    src = [(exact(x), exact(y)) for x, y in s]
    dst = [(exact(x), exact(y)) for x, y in d]
    h = exact_homography(src, dst)
    # An extra point and its exact image, to check interpolation inside the quadrilateral.
    probe = (F(200), F(200))
    img = apply_h(h, probe)
    return {
        "src": s,
        "dst": d,
        "h_canonical": canonical(h),
        "probe": [200.0, 200.0],
        "probe_image": [to_f64(img[0]), to_f64(img[1])],
    }


# ---------------------------------------------------------------- HOMOG-2

def homog2():
    line_h = [F(2), F(1, 2), F(10), F(-1, 4), F(3, 2), F(20), F(1, 64), F(1, 128), F(1)]
    on_line = [(F(x), F(x, 2) + 1) for x in range(6)]
    near = [(F(x), F(x, 2) + 1) for x in range(5)] + [(F(5), F(7, 2) + exact(1e-12))]
    sets = [
        ("near-collinear src (HOMOG-2 measured)",
         [[0, 0], [1, 0], [2, 1e-10], [0, 1]], [[10, 10], [20, 11], [31, 12], [9, 21]]),
        ("near-collinear src, collinear dst",
         [[0, 0], [1, 0], [2, 1e-10], [0, 1]], [[10, 10], [20, 11], [30, 12], [9, 21]]),
        ("exactly collinear src",
         [[0, 0], [1, 0], [2, 0], [0, 1]], [[10, 10], [20, 11], [31, 12], [9, 21]]),
        ("repeated src point",
         [[0, 0], [1, 0], [1, 0], [0, 1]], [[10, 10], [20, 11], [31, 12], [9, 21]]),
        ("six collinear points (least squares)",
         [[float(x), float(y)] for x, y in on_line],
         [[to_f64(c) for c in apply_h(line_h, p)] for p in on_line]),
        ("six near-collinear points, 1e-12 off (least squares)",
         [[float(x), float(y)] for x, y in near],
         [[to_f64(c) for c in apply_h(line_h, p)] for p in near]),
        ("1e-5 off collinear: regular in f64, below the f32 floor",
         [[0, 0], [1, 0], [2, 1e-5], [0, 1]], [[10, 10], [20, 11], [31, 12], [9, 21]]),
        ("control: square to quadrilateral",
         [[0, 0], [1, 0], [1, 1], [0, 1]], [[10, 10], [20, 11], [21, 22], [9, 21]]),
        ("control: five spread points",
         [[0, 0], [4, 0], [4, 3], [0, 3], [1, 2]],
         [[to_f64(c) for c in apply_h(line_h, (F(x), F(y)))]
          for x, y in [[0, 0], [4, 0], [4, 3], [0, 3], [1, 2]]]),
    ]
    out = []
    for name, s, d in sets:
        entry = {"name": name, "src": [[float(x), float(y)] for x, y in s],
                 "dst": [[float(x), float(y)] for x, y in d]}
        for tag, rnd, eps in [("f64", float, EPS64), ("f32", f32, EPS32)]:
            src = [(exact(rnd(float(x))), exact(rnd(float(y)))) for x, y in s]
            dst = [(exact(rnd(float(x))), exact(rnd(float(y)))) for x, y in d]
            sig = sigmas(normalized_rows(src, dst))
            ratio = sig[7] / sig[0]
            degenerate = ratio <= floor_bound(1e-10, eps)
            if len(src) == 4:
                tri = min(min_triangle_measure(src), min_triangle_measure(dst))
                entry["min_triangle_" + tag] = float(tri)
                degenerate = degenerate or tri <= floor_bound(1e-9, eps)
            entry["sigma8_over_sigma1_" + tag] = float(ratio)
            entry["degenerate_" + tag] = bool(degenerate)
        out.append(entry)
    return out


# ---------------------------------------------------------------- XFORM and ROT

def xform():
    a = [[F(7, 4), F(-1, 2)], [F(5, 8), F(9, 4)]]
    t = [F(7, 2), F(-5, 4)]
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    inv = [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]]
    tinv = [-(inv[0][0] * t[0] + inv[0][1] * t[1]), -(inv[1][0] * t[0] + inv[1][1] * t[1])]
    h = [F(2), F(1), F(-3), F(1, 2), F(3), F(1), F(1, 4), F(-1, 8), F(1)]
    m = [h[0:3], h[3:6], h[6:9]]
    adj = [[(m[(j + 1) % 3][(i + 1) % 3] * m[(j + 2) % 3][(i + 2) % 3]
             - m[(j + 1) % 3][(i + 2) % 3] * m[(j + 2) % 3][(i + 1) % 3])
            for j in range(3)] for i in range(3)]
    hinv = [adj[i][j] for i in range(3) for j in range(3)]
    prod = [[sum(m[i][k] * adj[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    d = det3(m)
    assert all(prod[i][j] == (d if i == j else 0) for i in range(3) for j in range(3))
    rconds = {}
    for tag, k in [("f64", 50), ("f32", 21)]:
        delta = F(1, 2 ** k)
        # A = [[1, 1], [1, 1 + delta]]: |A|_1 = 2 + delta, A^-1 = [[1 + delta, -1], [-1, 1]]/delta.
        rconds[tag] = {"delta_exponent": -k, "rcond_1": to_f64(delta / (2 + delta) ** 2)}
    return {
        "affine_linear": [to_f64(x) for r in a for x in r],
        "affine_translation": [to_f64(x) for x in t],
        "affine_inverse_linear": [to_f64(x) for r in inv for x in r],
        "affine_inverse_translation": [to_f64(x) for x in tinv],
        "homography": [to_f64(x) for x in h],
        "homography_inverse_canonical": canonical(hinv),
        "ill_conditioned_rcond": rconds,
    }


def rotations():
    angles = [0.3, 1e-8, 3.0, -2.5, 100.0, 3.141592653589793 - 1e-6]
    pairs = [(-1.0, 2.0 ** -30), (1.0, -1.0), (3.0, 4.0), (-0.6, -0.8), (-1.0, -(2.0 ** -40))]
    out = {}
    for tag, rnd in [("f64", float), ("f32", f32)]:
        rows = []
        for a in angles:
            x = mp.mpf(rnd(a))
            rows.append([rnd(a), float(mp.cos(x)), float(mp.sin(x))])
        atan = []
        for c, s in pairs:
            atan.append([rnd(c), rnd(s), float(mp.atan2(mp.mpf(rnd(s)), mp.mpf(rnd(c))))])
        out[tag] = {"angle_cos_sin": rows, "cos_sin_atan2": atan}
    return out


# ---------------------------------------------------------------- output

def rs_f64(x):
    r = repr(float(x))
    if "inf" in r or "nan" in r:
        raise ValueError("non-finite reference")
    if "e" not in r and "." not in r:
        r += ".0"
    return r


def rs_vec(v):
    return "[" + ", ".join(rs_f64(x) for x in v) + "]"


def rs_points(ps):
    return "[" + ", ".join(rs_vec(p) for p in ps) + "]"


BANNER = ("//!\n"
          "//! Generated by `calib-data/references/homog/homog_refs.py`; do not edit. Regenerate from\n"
          "//! the repository root with:\n"
          "//!\n"
          "//! ```text\n"
          "//! /usr/bin/python3 calib-data/references/homog/homog_refs.py\n"
          "//! ```\n"
          "//!\n"
          "//! The same values with their exact forms are in `calib-data/references/homog/homog_refs.json`.\n")


def write_homog_rs(data):
    h1, h3, m4 = data["homog1"], data["homog3"], data["minimal4"]
    lines = [
        "//! Reference data of the HOMOG checks (exact rationals and mpmath, 50+ digits).",
        BANNER,
        "/// HOMOG-1: the 9×6 board in mm (0..240 × 0..150).",
        f"pub const BOARD_SRC: [[f64; 2]; {len(h1['src'])}] = {rs_points(h1['src'])};",
        "/// HOMOG-1: the exact images of the board, rounded once to f64 (a ≈ 65 × 45 px patch at (3900, 2950)).",
        f"pub const BOARD_DST: [[f64; 2]; {len(h1['dst'])}] = {rs_points(h1['dst'])};",
        "/// HOMOG-1: the true homography (exact dyadic entries, row-major).",
        f"pub const BOARD_H_TRUE: [f64; 9] = {rs_vec(h1['h_true'])};",
        "/// HOMOG-1: the true homography with unit Frobenius norm and det > 0 (row-major).",
        f"pub const BOARD_H_CANONICAL: [f64; 9] = {rs_vec(h1['h_true_canonical'])};",
        "/// HOMOG-1: σ₁/σ₈ of the Hartley-normalised DLT matrix of the exact data.",
        f"pub const BOARD_COND_NORMALIZED: f64 = {rs_f64(h1['cond_normalized_sigma1_over_sigma8'])};",
        "/// HOMOG-1: σ₁/σ₈ of the raw (unnormalised) DLT matrix of the exact data.",
        f"pub const BOARD_COND_RAW: f64 = {rs_f64(h1['cond_raw_sigma1_over_sigma8'])};",
        "",
        "/// HOMOG-3 (opencv #4834): source points.",
        f"pub const OPENCV_4834_SRC: [[f64; 2]; 5] = {rs_points(h3['src'])};",
        "/// HOMOG-3 (opencv #4834): destination points.",
        f"pub const OPENCV_4834_DST: [[f64; 2]; 5] = {rs_points(h3['dst'])};",
        "/// HOMOG-3: the exact homography scaled to max |hᵢⱼ| = 1 (exact in f32 and f64; h₂₂ = 0).",
        f"pub const OPENCV_4834_H_EXACT: [f64; 9] = {rs_vec(h3['h_exact_maxabs'])};",
        "/// HOMOG-3: the exact homography with unit Frobenius norm and det > 0.",
        f"pub const OPENCV_4834_H_CANONICAL: [f64; 9] = {rs_vec(h3['h_canonical'])};",
        "",
        "/// Minimal case: four source points far from the origin.",
        f"pub const MINIMAL_SRC: [[f64; 2]; 4] = {rs_points(m4['src'])};",
        "/// Minimal case: their images.",
        f"pub const MINIMAL_DST: [[f64; 2]; 4] = {rs_points(m4['dst'])};",
        "/// Minimal case: the exact homography, unit Frobenius norm, det > 0.",
        f"pub const MINIMAL_H_CANONICAL: [f64; 9] = {rs_vec(m4['h_canonical'])};",
        "/// Minimal case: an interior probe point and its exact image.",
        f"pub const MINIMAL_PROBE: [[f64; 2]; 2] = [{rs_vec(m4['probe'])}, {rs_vec(m4['probe_image'])}];",
        "",
        "/// A HOMOG-2 point set and whether the estimator must reject it.",
        "#[derive(Clone, Copy, Debug)]",
        "pub struct DegenerateCase {",
        "    /// What the set is.",
        "    pub name: &'static str,",
        "    /// Source points.",
        "    pub src: &'static [[f64; 2]],",
        "    /// Destination points.",
        "    pub dst: &'static [[f64; 2]],",
        "    /// Err(Degenerate) expected in f64.",
        "    pub degenerate_f64: bool,",
        "    /// Err(Degenerate) expected in f32.",
        "    pub degenerate_f32: bool,",
        "}",
        "",
        "/// HOMOG-2: the sets, with σ₈/σ₁ (mpmath) in the comments.",
        "pub const DEGENERATE_CASES: &[DegenerateCase] = &[",
    ]
    for e in data["homog2"]:
        lines += [
            f"    // σ₈/σ₁: f64 {e['sigma8_over_sigma1_f64']:.3e}, f32 {e['sigma8_over_sigma1_f32']:.3e}",
            "    DegenerateCase {",
            f"        name: {json.dumps(e['name'], ensure_ascii=False)},",
            f"        src: &{rs_points(e['src'])},",
            f"        dst: &{rs_points(e['dst'])},",
            f"        degenerate_f64: {str(e['degenerate_f64']).lower()},",
            f"        degenerate_f32: {str(e['degenerate_f32']).lower()},",
            "    },",
        ]
    lines.append("];")
    write(HOMOG_RS, "\n".join(lines) + "\n")


def write_xform_rs(data):
    x, r = data["xform"], data["rotation"]
    lines = [
        "//! Reference data of the XFORM2 checks (exact rationals and mpmath, 50+ digits).",
        BANNER,
        "/// XFORM: a well-conditioned affine map A (row-major) …",
        f"pub const AFFINE_LINEAR: [f64; 4] = {rs_vec(x['affine_linear'])};",
        "/// … with translation t …",
        f"pub const AFFINE_TRANSLATION: [f64; 2] = {rs_vec(x['affine_translation'])};",
        "/// … and its exact inverse A⁻¹ (row-major, rounded once) …",
        f"pub const AFFINE_INVERSE_LINEAR: [f64; 4] = {rs_vec(x['affine_inverse_linear'])};",
        "/// … with translation −A⁻¹t.",
        f"pub const AFFINE_INVERSE_TRANSLATION: [f64; 2] = {rs_vec(x['affine_inverse_translation'])};",
        "/// XFORM-3: a homography (row-major) …",
        f"pub const HOMOGRAPHY: [f64; 9] = {rs_vec(x['homography'])};",
        "/// … and its exact inverse, unit Frobenius norm, det > 0.",
        f"pub const HOMOGRAPHY_INVERSE_CANONICAL: [f64; 9] = {rs_vec(x['homography_inverse_canonical'])};",
        "/// XFORM-2: exact rcond₁ of [[1, 1], [1, 1 + 2⁻⁵⁰]] (the f64 case).",
        f"pub const ILL_RCOND_F64: f64 = {rs_f64(x['ill_conditioned_rcond']['f64']['rcond_1'])};",
        "/// XFORM-2: exact rcond₁ of [[1, 1], [1, 1 + 2⁻²¹]] (the f32 case; 2⁻⁵⁰ is not representable next to 1).",
        f"pub const ILL_RCOND_F32: f64 = {rs_f64(x['ill_conditioned_rcond']['f32']['rcond_1'])};",
    ]
    for tag in ["f64", "f32"]:
        up = tag.upper()
        rows = r[tag]["angle_cos_sin"]
        at = r[tag]["cos_sin_atan2"]
        lines += [
            f"/// ROT: (θ, cos θ, sin θ) for binary {tag} angles θ.",
            f"pub const ANGLE_COS_SIN_{up}: [[f64; 3]; {len(rows)}] = {rs_points(rows)};",
            f"/// ROT: (c, s, atan2(s, c)) for binary {tag} pairs.",
            f"pub const COS_SIN_ATAN2_{up}: [[f64; 3]; {len(at)}] = {rs_points(at)};",
        ]
    write(XFORM_RS, "\n".join(lines) + "\n")


def as_strings(v):
    """Floats as their shortest round-trip decimal strings: exact for any correctly rounding
    parser (JSON number parsers need not round correctly; serde_json's default does not)."""
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, dict):
        return {k: as_strings(x) for k, x in v.items()}
    if isinstance(v, list):
        return [as_strings(x) for x in v]
    return v


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main():
    data = {
        "generator": "calib-data/references/homog/homog_refs.py",
        "homog1": homog1(),
        "homog3": homog3(),
        "minimal4": minimal4(),
        "homog2": homog2(),
        "xform": xform(),
        "rotation": rotations(),
    }
    write(JSON_PATH, json.dumps(as_strings(data), indent=1, ensure_ascii=False) + "\n")
    write_homog_rs(data)
    write_xform_rs(data)
    h1 = data["homog1"]
    print("HOMOG-1 cond raw %.3g, normalised %.3g" % (
        h1["cond_raw_sigma1_over_sigma8"], h1["cond_normalized_sigma1_over_sigma8"]))
    for e in data["homog2"]:
        print("%-55s s8/s1 %.2e/%.2e degenerate f64 %s f32 %s" % (
            e["name"], e["sigma8_over_sigma1_f64"], e["sigma8_over_sigma1_f32"],
            e["degenerate_f64"], e["degenerate_f32"]))


if __name__ == "__main__":
    main()
