#!/usr/bin/python3
"""Golden vectors for obscura-core's rotations from OpenCV's own ``cv2.Rodrigues``.

What it computes (float64, written with Python's shortest round-trip repr as strings):

* vector → matrix: for rotation vectors r with |r| log-uniform in [1e-8, 3.1] plus fixed cases
  (0, tiny, and angles just below π about mixed-sign axes), ``R, J = cv2.Rodrigues(r)`` where J
  is OpenCV's 3×9 Jacobian dR/dr (row k = derivative with respect to r_k of R flattened
  row-major);
* matrix → vector: ``cv2.Rodrigues(R)`` for the same matrices, with the angle recorded so the
  consumer can exclude the ranges where OpenCV is known to be inaccurate (it returns exactly 0
  for angles below 1e-5 rad and can flip the axis within 1e-5 of π; docs/hard-cases.md ROT-2/3).

Regenerate (from the repository root; deterministic for a given OpenCV build):

    /usr/bin/python3 calib-data/opencv/make_rodrigues.py

Output: calib-data/opencv/rodrigues_golden.json (cv2.__version__ recorded in it).
Consumed by core/tests/rotation3_opencv.rs.
"""

import json
import os

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "rodrigues_golden.json")


def s(x):
    return repr(float(x))


def main():
    rng = np.random.default_rng(20261213)
    vectors = [np.zeros(3), np.array([1e-9, 0.0, 0.0]), np.array([3e-6, -2e-6, 1e-6])]
    for axis in ([-1.0, 1.0, 1.0], [0.6, -0.8, 0.0], [0.2, 0.3, -0.93]):
        a = np.array(axis) / np.linalg.norm(axis)
        for d in (1e-3, 1e-2, 0.1):
            vectors.append(a * (np.pi - d))
    for _ in range(200):
        theta = 10.0 ** rng.uniform(-8.0, np.log10(3.1))
        axis = rng.normal(size=3)
        vectors.append(axis / np.linalg.norm(axis) * theta)
    cases = []
    for r in vectors:
        rm, jac = cv2.Rodrigues(r.reshape(3, 1))
        back, _ = cv2.Rodrigues(rm)
        cases.append(
            {
                "rvec": [s(v) for v in r],
                "angle": s(np.linalg.norm(r)),
                "matrix": [s(v) for v in rm.reshape(-1)],
                "jacobian": [[s(v) for v in row] for row in jac.reshape(3, 9)],
                "rvec_from_matrix": [s(v) for v in back.reshape(-1)],
            }
        )
    doc = {
        "generator": "calib-data/opencv/make_rodrigues.py",
        "command": "/usr/bin/python3 calib-data/opencv/make_rodrigues.py",
        "opencv_version": cv2.__version__,
        "numpy_version": np.__version__,
        "jacobian_layout": "3x9: row k = d(R flattened row-major)/d(r_k)",
        "cases": cases,
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
