#!/usr/bin/python3
"""Independent check of `obscura render`: OpenCV's detector on the rendered images vs truth.json.

For every view of a truth.json (written by `obscura render`), runs cv2.findChessboardCorners
(flags CALIB_CB_ADAPTIVE_THRESH | CALIB_CB_NORMALIZE_IMAGE) on the 8-bit grey image and refines
the corners with cv2.cornerSubPix on the full-precision grey image (float32; 16-bit files keep
their precision), then compares them with the truth's corner pixels. The pixel convention is
the same in both (OpenCV's and Obscura's: (0, 0) is the centre of the top-left pixel), so a
half-pixel offset anywhere would show as an error of ~0.7 px.

Corner order: OpenCV's order for a W x H board is row-major like the truth's, but it may start
from either end of the board; both readings (as given and reversed) are compared and the one
with the smaller error kept.

cornerSubPix window: half-size floor(0.3 * s_min) clamped to [2, 11], s_min the smallest
spacing of neighbouring detected corners (a window ~0.6 square wide, which never reaches a
neighbouring corner); criteria EPS | MAX_ITER, 100 iterations, eps 1e-4; zeroZone (-1, -1).
Colour images are converted to grey with BT.601 weights (cv2.cvtColor BGR2GRAY), as Obscura's
reader does.

Usage (prints JSON on stdout; exit status 0 unless the inputs cannot be read):
  /usr/bin/python3 calib-data/render/cv2_check.py out/default/truth.json

Output: {"cv2_version", "truth", "views": [{"image", "found", "rms", "max", "corners"}],
         "found", "total", "rms"}   (rms over all corners of the views where OpenCV found the board)
"""
import json
import math
import os
import sys

import cv2
import numpy as np

FLAGS = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
CRITERIA = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_MAX_ITER, 100, 1e-4)
WINDOW_FRACTION = 0.3


def grey(path):
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if img is None:
        raise SystemExit(f"cannot read {path}")
    full = 65535.0 if img.dtype == np.uint16 else 255.0
    f = img.astype(np.float32) / full
    if f.ndim == 3:
        # cv2 reads RGB files as BGR.
        f = cv2.cvtColor(f, cv2.COLOR_BGR2GRAY)
    return f


def check_view(path, w, h, truth):
    f = grey(path)
    u8 = np.clip(np.rint(f * 255.0), 0, 255).astype(np.uint8)
    ok, corners = cv2.findChessboardCorners(u8, (w, h), flags=FLAGS)
    if not ok:
        return {"image": os.path.basename(path), "found": False}
    g = corners.reshape(h, w, 2).astype(np.float64)
    s_min = min(np.linalg.norm(np.diff(g, axis=0), axis=2).min(),
                np.linalg.norm(np.diff(g, axis=1), axis=2).min())
    win = int(min(11, max(2, math.floor(WINDOW_FRACTION * s_min))))
    refined = cv2.cornerSubPix(f, corners.astype(np.float32), (win, win), (-1, -1), CRITERIA)
    found = refined.reshape(-1, 2).astype(np.float64)
    t = np.array([c if c is not None else [np.nan, np.nan] for c in truth], dtype=np.float64)
    best = None
    for candidate in (found, found[::-1]):
        d = np.linalg.norm(candidate - t, axis=1)
        d = d[np.isfinite(d)]
        rms = float(np.sqrt(np.mean(d * d)))
        if best is None or rms < best[0]:
            best = (rms, float(d.max()), d)
    rms, mx, d = best
    return {"image": os.path.basename(path), "found": True, "window": win,
            "rms": rms, "max": mx, "sum_sq": float(np.sum(d * d)), "corners": int(d.size)}


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    truth_path = sys.argv[1]
    with open(truth_path) as fh:
        truth = json.load(fh)
    w, h = truth["board"]["inner_corners"]
    base = os.path.dirname(truth_path)
    views = [check_view(os.path.join(base, v["image"]), w, h, v["corners"]) for v in truth["views"]]
    found = [v for v in views if v["found"]]
    n = sum(v["corners"] for v in found)
    rms = math.sqrt(sum(v["sum_sq"] for v in found) / n) if n else None
    json.dump({"cv2_version": cv2.__version__, "truth": truth_path, "views": views,
               "found": len(found), "total": len(views), "rms": rms}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
