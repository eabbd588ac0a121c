#!/usr/bin/env python3
"""OpenCV's undistortion of the same camera into the same new camera, for Obscura's tests.

Usage: cv2_undistort.py SPEC.json OUT_DIR

SPEC.json: {"model": "opencv5" | "kannala_brandt4", "K": [9], "D": [n], "newK": [9],
            "size": [w, h], "images": [paths]}
Writes to OUT_DIR:
  mapx.f32, mapy.f32  cv2.initUndistortRectifyMap (or cv2.fisheye's) with CV_32FC1, raw
                      little-endian float32, row-major h x w;
  NAME.png            for each image, cv2.remap(image, mapx, mapy, INTER_LINEAR,
                      BORDER_CONSTANT 0) of the image read as it is (grey stays grey).
Prints {"cv2_version": ...} as JSON.
Run by host/tests/undistort_opencv.rs with /usr/bin/python3 (Debian's python3-opencv).
"""
import json
import os
import sys

import cv2
import numpy as np


def main():
    spec = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    K = np.array(spec["K"], dtype=np.float64).reshape(3, 3)
    D = np.array(spec["D"], dtype=np.float64)
    newK = np.array(spec["newK"], dtype=np.float64).reshape(3, 3)
    w, h = spec["size"]
    if spec["model"] == "kannala_brandt4":
        mapx, mapy = cv2.fisheye.initUndistortRectifyMap(
            K, D.reshape(4, 1), np.eye(3), newK, (w, h), cv2.CV_32FC1)
    else:
        mapx, mapy = cv2.initUndistortRectifyMap(K, D, None, newK, (w, h), cv2.CV_32FC1)
    mapx.astype("<f4").tofile(os.path.join(out, "mapx.f32"))
    mapy.astype("<f4").tofile(os.path.join(out, "mapy.f32"))
    for path in spec["images"]:
        img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
        res = cv2.remap(img, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                        borderValue=0)
        name = os.path.splitext(os.path.basename(path))[0] + ".png"
        cv2.imwrite(os.path.join(out, name), res)
    print(json.dumps({"cv2_version": cv2.__version__}))


if __name__ == "__main__":
    main()
