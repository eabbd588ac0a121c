%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3781230000000005e+02, 0., 3.2721559999999999e+02, 0.,
       5.3725139999999999e+02, 2.4910870000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.9609999999999997e-01, 1.4319999999999999e-01,
       -5.9000000000000003e-04, 4.4999999999999999e-04,
       -5.9700000000000003e-02 ]
avg_reprojection_error: 1.5859999999999999e-01
