#!/usr/bin/python3
"""OpenCV's classic checkerboard detector on a list of images, for comparison with `obscura detect`.

Runs cv2.findChessboardCorners (flags CALIB_CB_ADAPTIVE_THRESH | CALIB_CB_NORMALIZE_IMAGE, the
tutorial's) and cv2.cornerSubPix (criteria EPS | MAX_ITER, 30 iterations, eps 0.001, the
tutorial's; zeroZone (-1, -1)) on each image, on one thread, and prints or writes JSON:

  {"cv2_version", "command", "board": [W, H], "flags", "criteria", "window_rule",
   "images": [{"image", "found", "image_size": [w, h], "win": half-window,
               "corners": [[x, y], ...]   (OpenCV's own order, W*H entries),
               "find_ms", "subpix_ms"     (medians over --reps runs; omitted with --reps 0),
               "total_min_ms"             (fastest find + subpix run)}]}

Window: cornerSubPix's winSize is a half-size (the window is 2*win+1 pixels wide). The
tutorial's (11, 11) is too large for ~30 px squares (it can pull a corner onto its neighbour),
so by default the half-size is floor(0.3 * s_min) clamped to [2, 11], where s_min is the
smallest distance between grid neighbours among the unrefined corners (window width ~0.6 of a
square). On the OpenCV photos (s_min 21-33 px) half-sizes of 9-11 move some corners by 3-4 px
onto wrong points, 3-7 agree with each other to ~0.1 px. `--win N` fixes it instead.

Regenerate the committed fixture (OpenCV 4.6.0, Debian 12 python3-opencv):
  /usr/bin/python3 calib-data/detect/opencv_detect.py --board 9x6 --reps 0 \
      --out calib-data/detect/opencv_right_corners.json calib-data/photos/opencv-right/right*.jpg
"""
import argparse
import json
import sys
import time

import cv2
import numpy as np

FLAGS = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
CRITERIA = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)
WINDOW_FRACTION = 0.3


def min_spacing(corners, w, h):
    g = corners.reshape(h, w, 2).astype(np.float64)
    d1 = np.linalg.norm(np.diff(g, axis=0), axis=2).min()
    d2 = np.linalg.norm(np.diff(g, axis=1), axis=2).min()
    return float(min(d1, d2))


def detect(path, w, h, reps, fixed_win):
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        return {"image": path, "found": False, "reason": "unreadable"}
    entry = {"image": path, "image_size": [int(img.shape[1]), int(img.shape[0])]}
    ok, corners = cv2.findChessboardCorners(img, (w, h), flags=FLAGS)
    win = 0
    if ok:
        win = fixed_win or int(max(2, min(11, np.floor(WINDOW_FRACTION * min_spacing(corners, w, h)))))
        refined = cv2.cornerSubPix(img, corners.copy(), (win, win), (-1, -1), CRITERIA)
        entry.update(found=True, win=win, corners=refined.reshape(-1, 2).astype(float).tolist())
    else:
        entry["found"] = False
    if reps > 0:
        tf, ts = [], []
        for _ in range(reps):
            t0 = time.perf_counter()
            cv2.findChessboardCorners(img, (w, h), flags=FLAGS)
            t1 = time.perf_counter()
            if ok:
                cv2.cornerSubPix(img, corners.copy(), (win, win), (-1, -1), CRITERIA)
            t2 = time.perf_counter()
            tf.append(t1 - t0)
            ts.append(t2 - t1)
        entry["find_ms"] = 1e3 * float(np.median(tf))
        entry["subpix_ms"] = 1e3 * float(np.median(ts))
        entry["total_min_ms"] = 1e3 * float(min(a + b for a, b in zip(tf, ts)))
    return entry


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--board", required=True, help="WxH inner corners, e.g. 9x6")
    ap.add_argument("--reps", type=int, default=5, help="timing repetitions (0: no timing)")
    ap.add_argument("--win", type=int, default=0, help="fixed cornerSubPix half-window")
    ap.add_argument("--out", help="output file (default: stdout)")
    ap.add_argument("images", nargs="+")
    a = ap.parse_args()
    w, h = (int(v) for v in a.board.lower().split("x"))
    cv2.setNumThreads(1)
    # Warm up (first call allocates and initialises).
    first = cv2.imread(a.images[0], cv2.IMREAD_GRAYSCALE)
    if first is not None:
        cv2.findChessboardCorners(first, (w, h), flags=FLAGS)
    out = {
        "cv2_version": cv2.__version__,
        "command": "/usr/bin/python3 calib-data/detect/opencv_detect.py " + " ".join(sys.argv[1:]),
        "board": [w, h],
        "flags": "CALIB_CB_ADAPTIVE_THRESH|CALIB_CB_NORMALIZE_IMAGE",
        "criteria": "EPS|MAX_ITER, 30, 0.001",
        "window_rule": f"fixed {a.win}" if a.win else f"floor({WINDOW_FRACTION} * min neighbour spacing) in [2, 11]",
        "images": [detect(p, w, h, a.reps, a.win) for p in a.images],
    }
    text = json.dumps(out, indent=1)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")
    else:
        print(text)


if __name__ == "__main__":
    main()
