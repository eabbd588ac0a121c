//! Cross-checks with the references people already trust: the same corners through
//! Obscura's calibrator, OpenCV (in process, cargo feature `opencv`) and mrcal
//! (`mrcal-calibrate-cameras`), side by side (`obscura xcheck`).
//!
//! ```text
//! images | corners.json | scene ──► corners ──► Obscura: like-for-like (plain least squares)
//!                                     │                   and best practice (outliers, checks)
//!                                     ├──► OpenCV: calibrateCamera / fisheye::calibrate,
//!                                     │            projectPoints, undistortPoints,
//!                                     │            findChessboardCorners + cornerSubPix
//!                                     └──► mrcal: corners.vnl ──► mrcal-calibrate-cameras
//!                                                  ──► .cameramodel
//!            ──► per parameter: Obscura ± σ, reference, difference, difference / σ,
//!                and the largest projection difference over an image grid
//! ```
//!
//! One job per module:
//! * [`compare`] — the parameter table and the projection difference of two cameras;
//! * [`error`] — what can go wrong;
//! * the mrcal input `corners.vnl` — [`crate::formats::corners_vnl::observations_to_vnl`];
//! * [`mrcal`] — running `mrcal-calibrate-cameras` like-for-like and with best practice;
//! * `opencv` (feature `opencv`) — OpenCV's functions on Obscura's types;
//! * `opencv_checks` (feature `opencv`) — the OpenCV comparisons and checks;
//! * [`scene`] — rendering and detecting a scene in memory for `--scene`;
//! * [`report`] — the text table and the JSON document;
//! * [`run`] — the pipeline.
//!
//! # Like-for-like
//! * **OpenCV** stores image points as `f32` inside `calibrateCamera`, so the Obscura solve
//!   compared with it runs on the same corners rounded to `f32` (otherwise the two optima
//!   differ by what the rounding moves them, ≈ 1e-5 px). Termination (COUNT + EPS, 200, 1e-15),
//!   no intrinsic guess (except `fisheye::calibrate`, see `opencv`).
//! * **mrcal** reads the corners as text in full precision (17 significant digits), weight 1
//!   each. Like-for-like runs pass `--skip-regularization --skip-outlier-rejection
//!   --skip-calobject-warp-solve` (mrcal 2.2; the tool still regularises an intermediate
//!   solve that seeds the final one, which does not change the optimum). What cannot be turned
//!   off: mrcal's own seeding (stereographic model, then progressive solves), its solver's
//!   stopping rule, the random ±1e-6 start of the added distortion coefficients, and the
//!   10 significant digits to which it writes the intrinsics in the `.cameramodel`
//!   (≈ 1e-7 px at 640×480). mrcal drops a corner with a negative coordinate (its "not
//!   detected" marker), has no skew, no Kannala-Brandt model and no fixed principal point or
//!   aspect ratio in `mrcal-calibrate-cameras`.

pub mod compare;
pub mod error;
pub mod mrcal;
#[cfg(feature = "opencv")]
pub mod opencv;
#[cfg(feature = "opencv")]
pub mod opencv_checks;
pub mod report;
pub mod run;
pub mod scene;
pub use error::XcheckError;
pub use run::{ImageSource, XcheckInput, XcheckOptions, cross_check};
