#!/usr/bin/python3
"""Writes camera files with the reference tools themselves (mrcal and OpenCV), so that
Obscura's readers (host/src/formats/opencv_yaml.rs, host/src/formats/cameramodel.rs) are tested against files they did not write.

Run from the repository root:  /usr/bin/python3 calib-data/io/make_reference_files.py
Needs Debian's python3-mrcal and python3-opencv. The camera is OpenCV's calibration of the
bundled photos (calib-data/calibrate/opencv_right_opencv5.json, rounded)."""
import cv2
import mrcal
import numpy as np

FX, FY, CX, CY = 537.8123, 537.2514, 327.2156, 249.1087
D5 = [-0.2961, 0.1432, -5.9e-4, 4.5e-4, -0.0597]
D8 = D5[:4] + [0.0123, -0.0011, 0.0007, -0.0004]

for name, dist in (("OPENCV5", D5), ("OPENCV8", D8)):
    m = mrcal.cameramodel(
        intrinsics=("LENSMODEL_" + name, np.array([FX, FY, CX, CY] + dist)),
        imagersize=(640, 480),
    )
    m.write(f"calib-data/io/mrcal_{name.lower()}.cameramodel")

fs = cv2.FileStorage("calib-data/io/opencv_opencv5.yaml", cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 640)
fs.write("image_height", 480)
fs.write("camera_matrix", np.array([[FX, 0, CX], [0, FY, CY], [0, 0, 1]], dtype=np.float64))
fs.write("distortion_coefficients", np.array([D5], dtype=np.float64))
fs.write("avg_reprojection_error", 0.1586)
fs.release()
