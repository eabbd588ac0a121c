#!/usr/bin/python3
"""Golden vectors for obscura-core's lens distortion models, computed by OpenCV itself.

What it computes (all in float64, written with Python's shortest round-trip repr):

* ``cv2.projectPoints`` for the OpenCV radial-tangential models with 4, 5, 8 (rational) and 12
  (thin prism) coefficients, each with a non-trivial camera matrix K:
    - a *pure* case: rvec = tvec = 0 and object points (x, y, 1), so the pixel is
      K * distort(x, y) and the test exercises the distortion alone;
    - a *general* case: non-zero rvec and tvec and a 3-D point cloud in front of the camera.
  For the first points of each case the full Jacobian that projectPoints returns is stored
  (columns: rvec 3, tvec 3, fx fy, cx cy, then the distortion coefficients in OpenCV order).
* ``cv2.undistortPointsIter`` (normalised output, R = P = None) with tight criteria on a pixel
  grid, plus OpenCV's own forward residual of each result (re-projected with projectPoints), so
  the consumer can exclude pixels where OpenCV's fixed-point iteration did not converge or
  returned its input (the ``icdist < 0`` branch, docs/hard-cases.md DIST-4).
* ``cv2.fisheye.projectPoints`` (Kannala-Brandt, pure and general cases, with the Jacobian:
  columns f 2, c 2, k 4, rvec 3, tvec 3, alpha 1) and ``cv2.fisheye.undistortPoints`` with
  tight criteria, with OpenCV's forward residual.

Every stored Jacobian column that the Rust tests use is first checked here against central
differences of OpenCV's own projection (so a mislabelled column fails at generation time).

Regenerate (from the repository root; output is deterministic for a given OpenCV build):

    /usr/bin/python3 calib-data/opencv/make_golden.py

Output: calib-data/opencv/distortion_golden.json (cv2.__version__ and numpy.__version__ are
recorded in it). Consumed by core/tests/distortion_opencv_golden.rs.
"""

import json
import os

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "distortion_golden.json")

RNG = np.random.default_rng(20240611)

# Tight criteria: OpenCV compares its EPS in pixels (undistortPointsIter) or radians of theta
# (fisheye); 1e-13 is below what f64 can resolve, so the iteration runs to the count cap and the
# result is the converged fixed point whenever the fixed-point map contracts.
CRITERIA = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-13)
FISH_CRITERIA = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-15)

# name, K = (fx, fy, cx, cy), distortion coefficients in OpenCV order, radius of the sample
# disc (normalised, inside the model's valid region), image size for the undistortion grid
OPENCV_CASES = [
    ("opencv4_typical", (800.0, 780.0, 320.5, 239.25),
     [-0.28, 0.07, 5e-4, -3e-4], 1.0, (640, 480)),
    ("opencv5_strong", (500.0, 505.0, 331.0, 247.0),
     [-0.42, 0.18, 1e-3, -8e-4, -0.03], 1.5, (640, 480)),
    ("opencv8_rational", (610.0, 600.0, 640.0, 360.0),
     [1.2, 0.3, 1e-4, -2e-4, 0.005, 1.6, 0.6, 0.02], 2.2, (1280, 720)),
    ("opencv12_prism", (900.0, 905.0, 640.0, 480.0),
     [-0.3, 0.1, 1e-3, -1e-3, -0.02, 0.1, 0.01, 0.001, 1e-3, -1e-4, 2e-3, 1e-4], 1.15,
     (1280, 960)),
]

# name, K, k1..k4, largest ray angle (radians) for the samples, image size
FISHEYE_CASES = [
    ("fisheye_typical", (420.0, 421.0, 640.0, 400.0),
     [0.05, -0.01, 0.002, -0.0003], 1.45, (1280, 800)),
    ("fisheye_strong", (330.0, 330.0, 512.0, 512.0),
     [-0.08, 0.01, -0.002, 0.0001], 1.5, (1024, 1024)),
]

N_PURE = 100
N_GENERAL = 50
N_JACOBIAN = 8
GRID = (15, 11)
# Sampled inputs are rounded to this many significant digits before OpenCV sees them, so the
# fixture stores them exactly in a few characters (outputs keep full precision).
INPUT_DIGITS = 7


def short(a):
    """`a` rounded elementwise to INPUT_DIGITS significant digits."""
    return np.vectorize(lambda v: float("%.*g" % (INPUT_DIGITS, v)))(np.asarray(a, dtype=float))


def km(K):
    fx, fy, cx, cy = K
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def disc_points(n, radius):
    """Points in a disc: the centre, a tiny offset, then r ~ radius*sqrt(U) (uniform area)."""
    pts = [(0.0, 0.0), (1e-9, -2e-9), (radius * 0.999, 0.0), (0.0, -radius * 0.999)]
    while len(pts) < n:
        r = radius * np.sqrt(RNG.uniform())
        a = RNG.uniform(0.0, 2.0 * np.pi)
        pts.append((r * np.cos(a), r * np.sin(a)))
    return short(pts[:n])


def rodrigues(rvec):
    R, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64))
    return R


def general_points(n, rvec, tvec, radius):
    """World points whose camera-frame normalised radius stays below `radius`."""
    R = rodrigues(rvec)
    t = np.asarray(tvec)
    out = []
    while len(out) < n:
        z = RNG.uniform(0.5, 4.0)
        r = radius * np.sqrt(RNG.uniform())
        a = RNG.uniform(0.0, 2.0 * np.pi)
        pc = np.array([r * np.cos(a) * z, r * np.sin(a) * z, z])
        out.append(R.T @ (pc - t))
    return short(out)


def fd_check(project, params, jac, cols, what):
    """Central differences of `project(params)` against the Jacobian columns `cols`."""
    params = np.array(params, dtype=np.float64)
    for j, col in enumerate(cols):
        h = 1e-6 * max(1.0, abs(params[j]))
        p1 = params.copy(); p1[j] += h
        p0 = params.copy(); p0[j] -= h
        num = (project(p1) - project(p0)) / (2 * h)
        ana = jac[:, col]
        scale = max(1.0, np.max(np.abs(num)))
        err = np.max(np.abs(num - ana)) / scale
        assert err < 1e-5, f"{what}: column {col} disagrees with central differences ({err})"


def opencv_case(name, K, dist, radius, size):
    Km = km(K)
    D = np.array(dist)
    n = len(dist)
    # pure: rvec = tvec = 0, points (x, y, 1)
    xy = disc_points(N_PURE, radius)
    obj = np.column_stack([xy, np.ones(len(xy))])
    zero = np.zeros(3)
    img, jac = cv2.projectPoints(obj, zero, zero, Km, D)
    img = img.reshape(-1, 2)
    # general
    rvec = np.array([0.12, -0.21, 0.05])
    tvec = np.array([0.1, -0.05, 2.0])
    objg = general_points(N_GENERAL, rvec, tvec, radius)
    imgg, jacg = cv2.projectPoints(objg, rvec, tvec, Km, D)
    imgg = imgg.reshape(-1, 2)

    # Check the distortion columns (10..10+n) of the pure Jacobian by central differences.
    sub = obj[:N_JACOBIAN]
    proj = lambda d: cv2.projectPoints(sub, zero, zero, Km, d)[0].reshape(-1)
    fd_check(proj, D, jac[: 2 * N_JACOBIAN], list(range(10, 10 + n)), name + " pure")
    subg = objg[:N_JACOBIAN]
    projg = lambda d: cv2.projectPoints(subg, rvec, tvec, Km, d)[0].reshape(-1)
    fd_check(projg, D, jacg[: 2 * N_JACOBIAN], list(range(10, 10 + n)), name + " general")

    # undistortion on a pixel grid over the image
    w, h = size
    us = np.round(np.linspace(0.0, w - 1.0, GRID[0]))
    vs = np.round(np.linspace(0.0, h - 1.0, GRID[1]))
    pix = np.array([(u, v) for v in vs for u in us])
    und = cv2.undistortPointsIter(pix.reshape(-1, 1, 2), Km, D, None, None, CRITERIA)
    und = und.reshape(-1, 2)
    back, _ = cv2.projectPoints(np.column_stack([und, np.ones(len(und))]), zero, zero, Km, D)
    resid = np.linalg.norm(back.reshape(-1, 2) - pix, axis=1)

    return {
        "name": name,
        "model": "opencv%d" % n,
        "K": list(K),
        "dist": list(dist),
        "pure": {
            "object_points": obj.tolist(),
            "image_points": img.tolist(),
            "jacobian": jac[: 2 * N_JACOBIAN].tolist(),
        },
        "general": {
            "rvec": rvec.tolist(),
            "tvec": tvec.tolist(),
            "object_points": objg.tolist(),
            "image_points": imgg.tolist(),
            "jacobian": jacg[: 2 * N_JACOBIAN].tolist(),
        },
        "undistort": {
            "criteria": [CRITERIA[1], CRITERIA[2]],
            "pixels": pix.tolist(),
            "normalized": und.tolist(),
            "opencv_residual_px": resid.tolist(),
        },
    }


def fisheye_case(name, K, dist, theta_max, size):
    Km = km(K)
    D = np.array(dist)
    # pure: rays at angles up to theta_max, as points (x, y, 1) with r = tan(theta)
    pts = [(0.0, 0.0), (1e-9, 2e-9)]
    while len(pts) < N_PURE:
        th = theta_max * np.sqrt(RNG.uniform())
        a = RNG.uniform(0.0, 2.0 * np.pi)
        r = np.tan(th)
        pts.append((r * np.cos(a), r * np.sin(a)))
    xy = short(pts)
    obj = np.column_stack([xy, np.ones(len(xy))]).reshape(-1, 1, 3)
    zero = np.zeros((3, 1))
    img, jac = cv2.fisheye.projectPoints(obj, zero, zero, Km, D)
    img = img.reshape(-1, 2)
    rvec = np.array([[0.1], [0.2], [-0.15]])
    tvec = np.array([[0.05], [-0.1], [1.5]])
    objg = general_points(N_GENERAL, rvec.ravel(), tvec.ravel(), np.tan(theta_max * 0.95))
    imgg, jacg = cv2.fisheye.projectPoints(objg.reshape(-1, 1, 3), rvec, tvec, Km, D)
    imgg = imgg.reshape(-1, 2)

    sub = obj[:N_JACOBIAN]
    proj = lambda d: cv2.fisheye.projectPoints(sub, zero, zero, Km, d)[0].reshape(-1)
    fd_check(proj, D, jac[: 2 * N_JACOBIAN], [4, 5, 6, 7], name + " pure")
    subg = objg[:N_JACOBIAN].reshape(-1, 1, 3)
    projg = lambda d: cv2.fisheye.projectPoints(subg, rvec, tvec, Km, d)[0].reshape(-1)
    fd_check(projg, D, jacg[: 2 * N_JACOBIAN], [4, 5, 6, 7], name + " general")

    w, h = size
    us = np.round(np.linspace(0.0, w - 1.0, GRID[0]))
    vs = np.round(np.linspace(0.0, h - 1.0, GRID[1]))
    pix = np.array([(u, v) for v in vs for u in us])
    und = cv2.fisheye.undistortPoints(pix.reshape(-1, 1, 2), Km, D, criteria=FISH_CRITERIA)
    und = und.reshape(-1, 2)
    back, _ = cv2.fisheye.projectPoints(
        np.column_stack([und, np.ones(len(und))]).reshape(-1, 1, 3), zero, zero, Km, D)
    resid = np.linalg.norm(back.reshape(-1, 2) - pix, axis=1)

    return {
        "name": name,
        "model": "kannala_brandt4",
        "K": list(K),
        "dist": list(dist),
        "pure": {
            "object_points": obj.reshape(-1, 3).tolist(),
            "image_points": img.tolist(),
            "jacobian": jac[: 2 * N_JACOBIAN].tolist(),
        },
        "general": {
            "rvec": rvec.ravel().tolist(),
            "tvec": tvec.ravel().tolist(),
            "object_points": objg.tolist(),
            "image_points": imgg.tolist(),
            "jacobian": jacg[: 2 * N_JACOBIAN].tolist(),
        },
        "undistort": {
            "criteria": [FISH_CRITERIA[1], FISH_CRITERIA[2]],
            "pixels": pix.tolist(),
            "normalized": und.tolist(),
            "opencv_residual_px": resid.tolist(),
        },
    }


def main():
    doc = {
        "generator": "calib-data/opencv/make_golden.py",
        "command": "/usr/bin/python3 calib-data/opencv/make_golden.py",
        "opencv_version": cv2.__version__,
        "numpy_version": np.__version__,
        "jacobian_columns": {
            "opencv": "rvec(3) tvec(3) fx fy cx cy k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]]",
            "fisheye": "fx fy cx cy k1 k2 k3 k4 rvec(3) tvec(3) alpha",
        },
        "opencv": [opencv_case(*c) for c in OPENCV_CASES],
        "fisheye": [fisheye_case(*c) for c in FISHEYE_CASES],
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    print("wrote", OUT, os.path.getsize(OUT), "bytes")


if __name__ == "__main__":
    main()
