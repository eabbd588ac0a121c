//! What a view shows: the exact pixel of every inner corner through the core's projection and
//! whether it is visible.

use obscura_core::Rigid3;
use obscura_core::linalg::{Point2, Vector3};

use super::board::Board;
use super::camera::SceneCamera;

/// The inner corners of the board in one view.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewCorners {
    /// The pixel of each corner (row-major), `None` where the core's projection has none
    /// (behind the camera, outside the lens's valid region).
    pub pixels: Vec<Option<Point2<f64>>>,
    /// Whether each corner is visible: projected inside the image
    /// ([−0.5, w − 0.5] × [−0.5, h − 0.5]) on the printed side of the board.
    pub visible: Vec<bool>,
    /// Whether the camera is on the printed side of the board (z < 0 in the board frame).
    pub front_facing: bool,
}

impl ViewCorners {
    /// Number of visible corners.
    #[must_use]
    pub fn visible_count(&self) -> usize {
        self.visible.iter().filter(|&&v| v).count()
    }
}

/// `true` if `p` lies in the image area [−0.5, w − 0.5] × [−0.5, h − 0.5] shrunk by `margin`.
#[must_use]
pub fn inside_image(p: &Point2<f64>, width: usize, height: usize, margin: f64) -> bool {
    let (w, h) = (width as f64, height as f64);
    p.x >= -0.5 + margin
        && p.x <= w - 0.5 - margin
        && p.y >= -0.5 + margin
        && p.y <= h - 0.5 - margin
}

/// `true` if the camera centre is on the printed side of the board plane z = 0 of
/// `camera_from_board`.
#[must_use]
pub fn is_front_facing(camera_from_board: &Rigid3<f64>) -> bool {
    // The camera centre in board coordinates is −Rᵀt; it must have z < 0.
    let centre = camera_from_board.inverse_transform_point(&Vector3::zeros().into());
    centre.z < 0.0
}

/// The corners of `board` seen by `camera` (image `width × height`) from `camera_from_board`.
#[must_use]
pub fn observe(
    camera: &SceneCamera,
    width: usize,
    height: usize,
    board: &Board,
    camera_from_board: &Rigid3<f64>,
) -> ViewCorners {
    let front_facing = is_front_facing(camera_from_board);
    let pixels: Vec<Option<Point2<f64>>> = board
        .corners()
        .iter()
        .map(|p| camera.project_world(camera_from_board, p).ok())
        .collect();
    let visible = pixels
        .iter()
        .map(|p| front_facing && p.is_some_and(|p| inside_image(&p, width, height, 0.0)))
        .collect();
    ViewCorners {
        pixels,
        visible,
        front_facing,
    }
}
