#!/usr/bin/python3
"""Writes the OpenCV camera-file fixtures of host/tests/camera_readers*.rs with cv2.FileStorage
(OpenCV's own writer), and expected.json: what cv2.FileStorage reads back from each file (the
independent reference the readers are checked against).

    /usr/bin/python3 calib-data/cameras/make_fixtures.py calib-data/cameras

host/tests/camera_readers_cv2.rs runs it into a temporary directory and checks the fresh files
read as the committed ones.
"""
import json
import os
import sys

import cv2
import numpy as np

K = np.array([[537.8, 0.0, 327.2], [0.0, 537.2, 249.1], [0.0, 0.0, 1.0]])
D5 = np.array([[-0.296, 0.143, -5.9e-4, 4.5e-4, -0.0597]])
D14 = np.zeros((1, 14))
D14[0, :5] = D5[0]
D14[0, 5:8] = [0.01, -0.002, 0.0003]
D14_TILTED = D14.copy()
D14_TILTED[0, 12:] = [0.001, -0.002]
D_FISHEYE = np.array([[0.05], [-0.01], [0.002], [-0.0004]])

# name -> (format, [(key, value)]); value: an array (matrix), an int or a str.
FILES = {
    "opencv-kd-nosize.yaml": [("K", K), ("D", D5)],
    "opencv-14.yaml": [("image_width", 640), ("image_height", 480),
                       ("camera_matrix", K), ("distortion_coefficients", D14)],
    "opencv-14-tilted.yaml": [("image_width", 640), ("image_height", 480),
                              ("camera_matrix", K), ("distortion_coefficients", D14_TILTED)],
    "fisheye-unnamed.yaml": [("image_width", 640), ("image_height", 480), ("K", K), ("D", D_FISHEYE)],
    "opencv5.xml": [("calibration_time", "Thu Dec 24 2026"), ("image_width", 640),
                    ("image_height", 480), ("flags", 0), ("camera_matrix", K),
                    ("distortion_coefficients", D5), ("avg_reprojection_error", 0.1586),
                    ("per_view_reprojection_errors", np.linspace(0.1, 0.3, 20).reshape(20, 1))],
    "fisheye-unnamed.xml": [("image_width", 640), ("image_height", 480), ("K", K), ("D", D_FISHEYE)],
}


def main(out):
    os.makedirs(out, exist_ok=True)
    expected = {}
    for name, entries in FILES.items():
        path = os.path.join(out, name)
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
        for key, value in entries:
            fs.write(key, value)
        fs.release()
        # What OpenCV reads back.
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
        read = {}
        for key, value in entries:
            node = fs.getNode(key)
            if isinstance(value, np.ndarray):
                read[key] = node.mat().tolist()
            elif isinstance(value, str):
                read[key] = node.string()
            else:
                read[key] = node.real()
        fs.release()
        expected[name] = read
    with open(os.path.join(out, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)))
