//! Lens distortion models compatible with OpenCV: radial-tangential (4, 5, 8, 12
//! coefficients), Kannala-Brandt fisheye, and none.
