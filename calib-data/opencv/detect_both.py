#!/usr/bin/python3
"""OpenCV's two checkerboard detectors on a list of images, for comparison with Obscura's.

Used live (never as a fixture) by host/tests/detect_real_photos.rs and by
`cargo bench -p obscura --bench detect_real`. For each image, read as grey (cv2.IMREAD_GRAYSCALE),
on one thread (cv2.setNumThreads(1)):

  classic: cv2.findChessboardCorners, flags CALIB_CB_ADAPTIVE_THRESH | CALIB_CB_NORMALIZE_IMAGE
           (the tutorial's), then cv2.cornerSubPix (criteria EPS | MAX_ITER, 30 iterations,
           eps 0.001; zeroZone (-1, -1)) with half-window floor(0.3 * s_min) clamped to [2, 11],
           s_min the smallest grid-neighbour distance of the unrefined corners (the rule of
           calib-data/detect/opencv_detect.py: the tutorial's fixed 11 pulls corners of small
           squares onto their neighbours);
  sb:      cv2.findChessboardCornersSB, flags CALIB_CB_NORMALIZE_IMAGE | CALIB_CB_EXHAUSTIVE |
           CALIB_CB_ACCURACY (its own sub-pixel refinement).

Times are time.perf_counter per image and per detector (decoding excluded): the median of
--reps runs (classic = find + cornerSubPix). Output on stdout, JSON:

  {"cv2_version", "board": [W, H], "reps",
   "images": [{"image", "image_size": [w, h],
               "classic": {"found", "corners": [[x, y], ...] (W*H, OpenCV's order), "ms"},
               "sb":      {"found", "corners": [...], "ms"}}]}

Usage:  /usr/bin/python3 calib-data/opencv/detect_both.py --board 9x6 [--reps N] IMAGE...
Exit status 3 (with a one-line message) when cv2 cannot be imported: install python3-opencv.
"""
import argparse
import json
import sys
import time

try:
    import cv2
    import numpy as np
except ImportError as e:  # the caller turns this into a clear test failure
    print(f"detect_both.py: cannot import cv2/numpy ({e}): install python3-opencv", file=sys.stderr)
    sys.exit(3)

CLASSIC_FLAGS = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
SB_FLAGS = cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_EXHAUSTIVE | cv2.CALIB_CB_ACCURACY
CRITERIA = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)
WINDOW_FRACTION = 0.3
WINDOW_MIN, WINDOW_MAX = 2, 11


def min_spacing(corners, w, h):
    g = corners.reshape(h, w, 2).astype(np.float64)
    d1 = np.linalg.norm(np.diff(g, axis=0), axis=2).min()
    d2 = np.linalg.norm(np.diff(g, axis=1), axis=2).min()
    return float(min(d1, d2))


def classic(img, w, h):
    ok, corners = cv2.findChessboardCorners(img, (w, h), flags=CLASSIC_FLAGS)
    if not ok:
        return None
    win = int(max(WINDOW_MIN, min(WINDOW_MAX, np.floor(WINDOW_FRACTION * min_spacing(corners, w, h)))))
    return cv2.cornerSubPix(img, corners, (win, win), (-1, -1), CRITERIA)


def sb(img, w, h):
    ok, corners = cv2.findChessboardCornersSB(img, (w, h), flags=SB_FLAGS)
    return corners if ok else None


def timed(fn, img, w, h, reps):
    times, result = [], None
    for _ in range(max(1, reps)):
        t0 = time.perf_counter()
        result = fn(img, w, h)
        times.append(1e3 * (time.perf_counter() - t0))
    times.sort()
    entry = {"found": result is not None, "ms": times[len(times) // 2]}
    if result is not None:
        entry["corners"] = result.reshape(-1, 2).astype(float).tolist()
    return entry


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--board", required=True, help="WxH inner corners, e.g. 9x6")
    ap.add_argument("--reps", type=int, default=1, help="timing runs per image and detector")
    ap.add_argument("images", nargs="+")
    a = ap.parse_args()
    w, h = (int(v) for v in a.board.lower().split("x"))
    cv2.setNumThreads(1)
    out = {"cv2_version": cv2.__version__, "board": [w, h], "reps": a.reps, "images": []}
    for path in a.images:
        img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
        if img is None:
            out["images"].append({"image": path, "error": "unreadable"})
            continue
        out["images"].append({
            "image": path,
            "image_size": [int(img.shape[1]), int(img.shape[0])],
            "classic": timed(classic, img, w, h, a.reps),
            "sb": timed(sb, img, w, h, a.reps),
        })
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
