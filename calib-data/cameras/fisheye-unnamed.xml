<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<K type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.3779999999999995e+02 0. 3.2719999999999999e+02 0.
    5.3720000000000005e+02 2.4909999999999999e+02 0. 0. 1.</data></K>
<D type_id="opencv-matrix">
  <rows>4</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    5.0000000000000003e-02 -1.0000000000000000e-02
    2.0000000000000000e-03 -4.0000000000000002e-04</data></D>
</opencv_storage>
