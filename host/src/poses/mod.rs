//! Board poses of synthetic views: the one place where Obscura decides where a board stands in
//! front of a camera. Scene files' `[views.generate]` and the calibration's synthetic scenes
//! ([`crate::calibrate::synthetic`]) both place their views here.
//!
//! # How a view is placed
//! Every view is built the same way ([`board_on_ray`]): pick an *aim* pixel, take the camera
//! ray through it, put the board's centre on that ray at a drawn distance, turn the board by a
//! drawn tilt (about an axis in its plane) and roll (about its normal), and keep the pose only
//! if the board's points project inside the image with a margin
//! ([`crate::scene::views::inside_image`]). Draws come from the core's seeded
//! [`SplitMix64`](crate::random::SplitMix64), so a pose set is a pure function of its spec.
//!
//! # Two aim policies, for two jobs
//! - [`cover`] (scene files, `[views.generate]`): realistic captures that cover the whole image,
//!   corners and edges included. The first nine aims are the image's corners, edge midpoints
//!   and centre, then a Halton sequence; the board faces the aim ray before its tilt; a board
//!   that does not fit at its aim slides toward the image centre (bisection) until it does.
//! - [`grid`] (synthetic calibration scenes of the tests, benchmarks and report sweeps):
//!   *controlled* coverage. Aims lie on a regular grid over a centred fraction of the image
//!   (`aim_fraction`, down to 0 for the degenerate all-centre view sets the solver's hard-case
//!   tests need); the tilt is measured from the optical axis; a board that does not fit is
//!   redrawn a little further away, so its aim is kept.
//!
//! The two are kept as two policies because they answer different questions: a scene file
//! describes a capture, where coverage is the goal; a synthetic test fixes where the boards may
//! be, because what it measures (extrapolation, observability, degeneracy) depends on it. Their
//! pose sets are part of committed figures (the scenes' renders and truth, the report's sweeps),
//! which is why neither was rewritten in terms of the other.

pub mod cover;
pub mod grid;

use obscura_core::Rotation3;
use obscura_core::linalg::Vector3;

/// The translation that puts the board point `board_centre` (board frame, metres) at
/// `centre_in_camera` (camera frame) when the board is turned by `rotation`:
/// t = c − R·b, so that R·b + t = c.
#[must_use]
pub fn board_on_ray(
    centre_in_camera: Vector3<f64>,
    rotation: &Rotation3<f64>,
    board_centre: &Vector3<f64>,
) -> Vector3<f64> {
    centre_in_camera - rotation.rotate(board_centre)
}
