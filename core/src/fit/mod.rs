//! Estimation of 2D transforms from point correspondences, minimal and least squares, in
//! fixed-size arithmetic.
