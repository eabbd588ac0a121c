#!/usr/bin/python3
"""The embedded golden vectors of the firmware: a compact subset of OpenCV's own results.

What it computes: nothing new. It selects, from calib-data/opencv/distortion_golden.json (made
by cv2 4.6 with calib-data/opencv/make_golden.py, all in float64), for each of the six lens
cases (OpenCV 4, 5, 8 and 12 coefficients, two Kannala-Brandt fisheyes):

* PURE_POINTS projections of camera-frame points (x, y, 1) through cv2.projectPoints /
  cv2.fisheye.projectPoints: the first four special points (the centre, a 1e-9 offset, two
  points at the edge of the sampled disc) and then every PURE_STRIDE-th of the random ones;
* GENERAL_POINTS projections of world points through a non-trivial pose (rvec, tvec), the
  first ones of the file;
* UNDISTORT_POINTS undistortions of image pixels by cv2.undistortPointsIter /
  cv2.fisheye.undistortPoints, evenly spaced over the pixels where OpenCV itself converged
  (its forward residual below CONVERGED_PX): where OpenCV's fixed-point iteration fails it
  is no reference (docs/hard-cases.md DIST-4).

and writes them as the Rust table core/checks/src/golden/data.rs that the GOLDEN check group
embeds, on the host and on the chips. Every number is copied as the JSON's own text (Python's
shortest round-trip repr), so the Rust literal is the same float64. The host test
tests/tests/firmware_golden_table.rs re-reads the JSON and checks every entry of the table,
bit for bit, with its source index.

Regenerate (from the repository root):

    /usr/bin/python3 calib-data/firmware/make_golden_table.py
"""

import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SOURCE = os.path.join(ROOT, "calib-data", "opencv", "distortion_golden.json")
OUT = os.path.join(ROOT, "core", "checks", "src", "golden", "data.rs")

PURE_POINTS = 20
PURE_SPECIAL = 4
PURE_STRIDE = 6
GENERAL_POINTS = 10
UNDISTORT_POINTS = 18
CONVERGED_PX = 1e-10

MODELS = {
    "opencv4": "OpenCv4",
    "opencv5": "OpenCv5",
    "opencv8": "OpenCv8",
    "opencv12": "OpenCv12",
    "kannala_brandt4": "KannalaBrandt4",
}


def lit(v):
    """The Rust literal of a float64: Python's shortest round-trip repr, which Rust parses to
    the same value."""
    s = repr(float(v))
    assert float(s) == v and "n" not in s, s
    return s


def arr(vs):
    return "[" + ", ".join(lit(v) for v in vs) + "]"


def pure_indices(n):
    idx = list(range(PURE_SPECIAL))
    k = PURE_SPECIAL
    while len(idx) < PURE_POINTS and k < n:
        idx.append(k)
        k += PURE_STRIDE
    return idx


def undistort_indices(residuals):
    ok = [i for i, r in enumerate(residuals) if r < CONVERGED_PX]
    if len(ok) <= UNDISTORT_POINTS:
        return ok
    step = (len(ok) - 1) / (UNDISTORT_POINTS - 1)
    return [ok[round(j * step)] for j in range(UNDISTORT_POINTS)]


def case_rs(case, group, index):
    name = case["name"]
    pure, gen, und = case["pure"], case["general"], case["undistort"]
    lines = []
    lines.append("    GoldenCase {")
    lines.append(f"        name: {json.dumps(name)},")
    lines.append(f"        source: ({json.dumps(group)}, {index}),")
    lines.append(f"        model: Model::{MODELS[case['model']]},")
    lines.append(f"        k: {arr(case['K'])},")
    lines.append(f"        dist: &{arr(case['dist'])},")
    lines.append(f"        rvec: {arr(gen['rvec'])},")
    lines.append(f"        tvec: {arr(gen['tvec'])},")
    lines.append(f"        checks: [")
    for what in ("pure projection", "posed projection", "undistortion"):
        lines.append(f"            {json.dumps('GOLDEN ' + name + ' ' + what + ': max err/tol')},")
    lines.append("        ],")
    lines.append("        pure: &[")
    for i in pure_indices(len(pure["object_points"])):
        lines.append(
            f"            Projection {{ index: {i}, object: {arr(pure['object_points'][i])}, "
            f"pixel: {arr(pure['image_points'][i])} }},"
        )
    lines.append("        ],")
    lines.append("        general: &[")
    for i in range(GENERAL_POINTS):
        lines.append(
            f"            Projection {{ index: {i}, object: {arr(gen['object_points'][i])}, "
            f"pixel: {arr(gen['image_points'][i])} }},"
        )
    lines.append("        ],")
    lines.append("        undistort: &[")
    for i in undistort_indices(und["opencv_residual_px"]):
        lines.append(
            f"            Undistortion {{ index: {i}, pixel: {arr(und['pixels'][i])}, "
            f"normalized: {arr(und['normalized'][i])} }},"
        )
    lines.append("        ],")
    lines.append("    },")
    return lines


def main():
    with open(SOURCE) as f:
        doc = json.load(f)
    cases = [("opencv", i, c) for i, c in enumerate(doc["opencv"])]
    cases += [("fisheye", i, c) for i, c in enumerate(doc["fisheye"])]
    out = [
        "//! Golden vectors of OpenCV " + doc["opencv_version"] + " for the GOLDEN checks: a subset of",
        "//! `calib-data/opencv/distortion_golden.json` (float64, cv2.projectPoints,",
        "//! cv2.fisheye.projectPoints, cv2.undistortPointsIter, cv2.fisheye.undistortPoints).",
        "//!",
        "//! Generated by `calib-data/firmware/make_golden_table.py`; do not edit. Regenerate from the",
        "//! repository root with:",
        "//!",
        "//! ```text",
        "//! /usr/bin/python3 calib-data/firmware/make_golden_table.py",
        "//! ```",
        "//!",
        "//! The host test `tests/tests/firmware_golden_table.rs` checks every entry against the JSON",
        "//! bit for bit.",
        "",
        "use super::{GoldenCase, Model, Projection, Undistortion};",
        "",
        f"/// Selection: {PURE_POINTS} pure projections (the first {PURE_SPECIAL}, then every "
        f"{PURE_STRIDE}th), the first",
        f"/// {GENERAL_POINTS} posed projections and {UNDISTORT_POINTS} undistortions evenly "
        f"spaced over the pixels where",
        f"/// OpenCV converged (forward residual < {CONVERGED_PX:g} px), per case.",
        f"pub const CONVERGED_PX: f64 = {lit(CONVERGED_PX)};",
        "",
        "/// The cases, in the order of the JSON (`opencv` then `fisheye`).",
        f"pub static CASES: [GoldenCase; {len(cases)}] = [",
    ]
    for group, i, c in cases:
        out += case_rs(c, group, i)
    out.append("];")
    with open(OUT, "w") as f:
        f.write("\n".join(out) + "\n")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
