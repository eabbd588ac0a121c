#!/usr/bin/python3
"""OpenCV's calibrateCamera (or cv2.fisheye.calibrate for kb4) on the corners of a corners.json,
the reference that `obscura calibrate` is compared with (host/tests/calibrate_opencv.rs).

The corners are converted to float32 exactly as OpenCV does internally (calibrateCamera
copies image points into CV_32FC2), so the Rust side, rounding the same corners to float32,
solves exactly the same problem. Board point (row i, col j) is (j*square, i*square, 0), the
order of corners.json. Initial guess: none (CALIB_USE_INTRINSIC_GUESS off). Termination:
(COUNT + EPS, 200, 1e-15), far tighter than OpenCV's default (30, DBL_EPSILON).

Models and flags:
  opencv4  -> 5 coefficients with CALIB_FIX_K3 (k3 = 0 is reported as the 4-coefficient model)
  opencv5  -> OpenCV's default 5 coefficients
  opencv8  -> CALIB_RATIONAL_MODEL
  opencv12 -> CALIB_RATIONAL_MODEL | CALIB_THIN_PRISM_MODEL
  kb4      -> cv2.fisheye.calibrate with CALIB_RECOMPUTE_EXTRINSIC | CALIB_FIX_SKEW |
              CALIB_USE_INTRINSIC_GUESS from f = 0.85*width, principal point at the image
              centre, D = 0 (without a guess, 4.6's InitExtrinsics fails on these photos with
              "fabs(norm_u1) > 0", opencv #23962)
  --fix principal-point,aspect,zero-tangential,k1..k6,s  add CALIB_FIX_PRINCIPAL_POINT,
  CALIB_FIX_ASPECT_RATIO (ratio 1: no input camera matrix), CALIB_ZERO_TANGENT_DIST,
  CALIB_FIX_K1..K6, CALIB_FIX_S1_S2_S3_S4.

Timing: --reps N repeats the call and reports the median CPU time (time.process_time, one
thread: cv2.setNumThreads(1)) as cpu_ms; --plain times calibrateCamera instead of
calibrateCameraExtended; --criteria default uses OpenCV's default termination (30 iterations).
host/benches/calibrate.rs runs it beside Obscura's solver.

Output JSON: {"cv2_version", "command", "corners", "square", "model", "flags", "flag_names",
  "criteria", "image_size", "n_views", "n_points", "corner_dtype", "rms_px",
  "camera_matrix" (3x3), "distortion" (the model's coefficients), "rvecs", "tvecs",
  "std_intrinsics" (OpenCV layout fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 tx ty; not
  for kb4), "std_extrinsics" (per view r1 r2 r3 t1 t2 t3), "per_view_rms_px", "cpu_ms"}.

Regenerate the committed fixtures (OpenCV 4.6.0, Debian 12 python3-opencv):
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv5 --out calib-data/calibrate/opencv_right_opencv5.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv5 --fix principal-point --out calib-data/calibrate/opencv_right_opencv5_fix_pp.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv5 --fix aspect --out calib-data/calibrate/opencv_right_opencv5_fix_aspect.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv5 --fix zero-tangential,k3 --out calib-data/calibrate/opencv_right_opencv5_fix_tangential_k3.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv4 --out calib-data/calibrate/opencv_right_opencv4.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model opencv8 --out calib-data/calibrate/opencv_right_opencv8.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/calibrate/right_corners.json --model kb4 --out calib-data/calibrate/opencv_right_kb4.json
  /usr/bin/python3 calib-data/calibrate/opencv_calibrate.py --corners calib-data/detect/opencv_right_corners.json --model opencv5 --out calib-data/calibrate/opencv_right_opencv5_cvcorners.json
"""
import argparse
import json
import sys
import time

import cv2
import numpy as np

FIX_FLAGS = {
    "principal-point": ("CALIB_FIX_PRINCIPAL_POINT", cv2.CALIB_FIX_PRINCIPAL_POINT),
    "aspect": ("CALIB_FIX_ASPECT_RATIO", cv2.CALIB_FIX_ASPECT_RATIO),
    "zero-tangential": ("CALIB_ZERO_TANGENT_DIST", cv2.CALIB_ZERO_TANGENT_DIST),
    "k1": ("CALIB_FIX_K1", cv2.CALIB_FIX_K1),
    "k2": ("CALIB_FIX_K2", cv2.CALIB_FIX_K2),
    "k3": ("CALIB_FIX_K3", cv2.CALIB_FIX_K3),
    "k4": ("CALIB_FIX_K4", cv2.CALIB_FIX_K4),
    "k5": ("CALIB_FIX_K5", cv2.CALIB_FIX_K5),
    "k6": ("CALIB_FIX_K6", cv2.CALIB_FIX_K6),
    "s": ("CALIB_FIX_S1_S2_S3_S4", cv2.CALIB_FIX_S1_S2_S3_S4),
}
N_COEFFS = {"opencv4": 4, "opencv5": 5, "opencv8": 8, "opencv12": 12, "kb4": 4}


def load(path, square):
    d = json.load(open(path))
    w, h = d["board"]
    obj = np.array([[j * square, i * square, 0.0] for i in range(h) for j in range(w)], np.float32)
    objs, imgs, names, size = [], [], [], None
    for e in d["images"]:
        if not e.get("found"):
            continue
        size = tuple(e["image_size"])
        objs.append(obj.copy())
        imgs.append(np.array(e["corners"], np.float64).astype(np.float32).reshape(-1, 1, 2))
        names.append(e["image"])
    return objs, imgs, names, size


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corners", required=True)
    ap.add_argument("--square", type=float, default=1.0)
    ap.add_argument("--model", default="opencv5", choices=sorted(N_COEFFS))
    ap.add_argument("--fix", default="")
    ap.add_argument("--reps", type=int, default=1, help="repetitions for cpu_ms (median)")
    ap.add_argument("--criteria", default="tight", choices=["tight", "default"],
                    help="tight: (COUNT+EPS, 200, 1e-15); default: OpenCV's (COUNT+EPS, 30, DBL_EPSILON)")
    ap.add_argument("--plain", action="store_true",
                    help="time calibrateCamera instead of calibrateCameraExtended (no standard deviations)")
    ap.add_argument("--out")
    a = ap.parse_args()
    cv2.setNumThreads(1)
    objs, imgs, names, size = load(a.corners, a.square)
    flags, flag_names = 0, []
    fixes = [f for f in a.fix.split(",") if f]
    if a.criteria == "tight":
        crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-15)
    else:
        crit = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 30, np.finfo(np.float64).eps)
    out = {"cv2_version": cv2.__version__, "command": " ".join(["/usr/bin/python3"] + sys.argv),
           "corners": a.corners, "square": a.square, "model": a.model,
           "criteria": "COUNT+EPS, %d, %g" % (crit[1], crit[2]), "image_size": list(size), "n_views": len(objs),
           "n_points": int(sum(len(o) for o in objs)), "corner_dtype": "float32", "images": names}
    times = []
    if a.model == "kb4":
        flags = (cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC | cv2.fisheye.CALIB_FIX_SKEW
                 | cv2.fisheye.CALIB_USE_INTRINSIC_GUESS)
        flag_names = ["fisheye.CALIB_RECOMPUTE_EXTRINSIC", "fisheye.CALIB_FIX_SKEW",
                      "fisheye.CALIB_USE_INTRINSIC_GUESS"]
        f0 = 0.85 * size[0]
        k0 = np.array([[f0, 0, (size[0] - 1) / 2], [0, f0, (size[1] - 1) / 2], [0, 0, 1]])
        objs_f = [o.reshape(1, -1, 3).astype(np.float64) for o in objs]
        imgs_f = [i.reshape(1, -1, 2).astype(np.float64) for i in imgs]
        for _ in range(max(1, a.reps)):
            t0 = time.process_time()
            rms, K, D, rvecs, tvecs = cv2.fisheye.calibrate(objs_f, imgs_f, size, k0.copy(),
                                                            np.zeros(4), flags=flags,
                                                            criteria=crit)
            times.append((time.process_time() - t0) * 1e3)
        per_view = []
        for o, i, r, t in zip(objs_f, imgs_f, rvecs, tvecs):
            p, _ = cv2.fisheye.projectPoints(o, r, t, K, D)
            per_view.append(float(np.sqrt(np.mean(np.sum((p - i) ** 2, axis=2)))))
        out.update(rms_px=float(rms), std_intrinsics=None, std_extrinsics=None)
        dist = D.ravel()
    else:
        if a.model == "opencv4":
            flags |= cv2.CALIB_FIX_K3
            flag_names.append("CALIB_FIX_K3")
        elif a.model == "opencv8":
            flags |= cv2.CALIB_RATIONAL_MODEL
            flag_names.append("CALIB_RATIONAL_MODEL")
        elif a.model == "opencv12":
            flags |= cv2.CALIB_RATIONAL_MODEL | cv2.CALIB_THIN_PRISM_MODEL
            flag_names += ["CALIB_RATIONAL_MODEL", "CALIB_THIN_PRISM_MODEL"]
        for f in fixes:
            name, value = FIX_FLAGS[f]
            flags |= value
            flag_names.append(name)
        for _ in range(max(1, a.reps)):
            t0 = time.process_time()
            if a.plain:
                cv2.calibrateCamera(objs, imgs, size, None, None, flags=flags, criteria=crit)
            else:
                cv2.calibrateCameraExtended(objs, imgs, size, None, None, flags=flags,
                                            criteria=crit)
            times.append((time.process_time() - t0) * 1e3)
        rms, K, D, rvecs, tvecs, std_i, std_e, per_view = cv2.calibrateCameraExtended(
            objs, imgs, size, None, None, flags=flags, criteria=crit)
        out.update(rms_px=float(rms), std_intrinsics=std_i.ravel().tolist(),
                   std_extrinsics=std_e.reshape(-1, 6).tolist())
        per_view = per_view.ravel().tolist()
        dist = D.ravel()[: N_COEFFS[a.model]]
    out.update(flags=int(flags), flag_names=flag_names, camera_matrix=K.tolist(),
               distortion=[float(x) for x in dist],
               rvecs=[r.ravel().tolist() for r in rvecs], tvecs=[t.ravel().tolist() for t in tvecs],
               per_view_rms_px=[float(x) for x in per_view],
               cpu_ms=float(np.median(times)), cpu_ms_reps=len(times))
    text = json.dumps(out, indent=1) + "\n"
    if a.out:
        open(a.out, "w").write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
