<?xml version="1.0"?>
<opencv_storage>
<calibration_time>"Thu Dec 24 2026"</calibration_time>
<image_width>640</image_width>
<image_height>480</image_height>
<flags>0</flags>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3779999999999995e+02 0. 3.2719999999999999e+02 0.
    5.3720000000000005e+02 2.4909999999999999e+02 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.9599999999999999e-01 1.4299999999999999e-01
    -5.9000000000000003e-04 4.4999999999999999e-04
    -5.9700000000000003e-02</data></distortion_coefficients>
<avg_reprojection_error>1.5859999999999999e-01</avg_reprojection_error>
<per_view_reprojection_errors type_id="opencv-matrix">
  <rows>20</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    1.0000000000000001e-01 1.1052631578947369e-01 1.2105263157894737e-01
    1.3157894736842107e-01 1.4210526315789473e-01 1.5263157894736842e-01
    1.6315789473684211e-01 1.7368421052631577e-01 1.8421052631578949e-01
    1.9473684210526315e-01 2.0526315789473684e-01 2.1578947368421053e-01
    2.2631578947368422e-01 2.3684210526315791e-01 2.4736842105263157e-01
    2.5789473684210529e-01 2.6842105263157895e-01 2.7894736842105261e-01
    2.8947368421052633e-01 2.9999999999999999e-01</data></per_view_reprojection_errors>
</opencv_storage>
