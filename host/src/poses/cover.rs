//! The `cover` aim policy ([module docs](super)), the view generator of `[views.generate]`:
//! board poses that spread the board over the whole image, corners and edges included, as a
//! good calibration capture does.
//!
//! View k aims the board's centre at a target in the image. The first nine targets are the
//! image's four corners, the four edge midpoints and the centre; later ones follow a Halton
//! sequence (bases 2 and 3, shifted by the seed), which fills the image evenly. For each view
//! a distance, a tilt (angle between the board normal and the viewing ray, about an axis of
//! random direction in the board plane) and a roll (in-plane rotation) are drawn from the
//! seeded generator. The board is placed on the ray through the point at fraction λ of the way
//! from the image centre to the target, facing that ray before the tilt, and λ ∈ [0, 1] is the
//! largest value (by bisection) for which the whole checker area stays inside the image with
//! `edge_margin_px` to spare: so boards aimed at a corner go as far into it as they fit. A draw
//! that does not fit even at the centre is drawn again (up to [`MAX_ATTEMPTS`] times) before
//! the scene is refused.
//!
//! Everything is a pure function of the spec, the camera and the board: the same scene always
//! gives the same poses.

use std::f64::consts::PI;

use obscura_core::linalg::{Point2, Vector3};
use obscura_core::{Rigid3, Rotation3};

use crate::random::SplitMix64;

use crate::scene::board::Board;
use crate::scene::camera::SceneCamera;
use crate::scene::views::{inside_image, is_front_facing};

/// Draws per view before the generator gives up: each draw has a fresh distance, tilt and roll.
pub const MAX_ATTEMPTS: u64 = 24;

/// Bisection steps on λ: 2⁻¹⁶ of the centre-to-target distance, well below a pixel.
const BISECTION_STEPS: usize = 16;

/// Outline points per side of the checker area tested against the image border (enough to
/// follow the curvature of a distorted edge to a fraction of a pixel).
const OUTLINE_POINTS_PER_SIDE: usize = 9;

/// `[views.generate]`, checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneratorSpec {
    /// Number of views.
    pub count: usize,
    /// Distance range from the camera to the board centre (metres).
    pub distance: [f64; 2],
    /// Tilt range (degrees).
    pub tilt_deg: [f64; 2],
    /// Largest |roll| (degrees).
    pub roll_deg: f64,
    /// Seed.
    pub seed: u64,
    /// Least distance of the squares from the image border (pixels).
    pub edge_margin_px: f64,
}

/// Why the generator could not place a view.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unplaceable {
    /// The view.
    pub view: usize,
    /// Why.
    pub message: String,
}

/// Key multiplier of the attempt number (the fractional bits of √3, as SHA-256's second
/// initial word); the view number is multiplied by [`SplitMix64::GOLDEN`].
const ATTEMPT_KEY: u64 = 0xbb67_ae85_84ca_a73b;

/// Key offset of the seed (the fractional bits of √2, SHA-256's first initial word).
const SEED_KEY: u64 = 0x6a09_e667_f3bc_c909;

/// The generator of one (view, attempt) draw: a SplitMix64 stream whose state is derived from
/// (seed, view, attempt) by two steps of the stream itself, each folding in one key.
fn draw_stream(seed: u64, view: u64, attempt: u64) -> SplitMix64 {
    let mut s = SplitMix64::from_state(seed ^ SEED_KEY);
    let mut s = SplitMix64::from_state(s.next_u64() ^ view.wrapping_mul(SplitMix64::GOLDEN));
    SplitMix64::from_state(s.next_u64() ^ attempt.wrapping_mul(ATTEMPT_KEY))
}

/// The radical inverse of `k` in `base` (van der Corput).
fn radical_inverse(mut k: u64, base: u64) -> f64 {
    let mut inv = 1.0 / base as f64;
    let mut x = 0.0;
    while k > 0 {
        x += (k % base) as f64 * inv;
        k /= base;
        inv /= base as f64;
    }
    x
}

/// The target of view k in the unit square (0 = left/top, 1 = right/bottom).
fn target(k: usize, seed: u64) -> (f64, f64) {
    const FIRST: [(f64, f64); 9] = [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (1.0, 1.0),
        (0.5, 0.0),
        (0.0, 0.5),
        (1.0, 0.5),
        (0.5, 1.0),
        (0.5, 0.5),
    ];
    if let Some(&t) = FIRST.get(k) {
        return t;
    }
    let mut s = draw_stream(seed, u64::MAX, 0);
    let (ox, oy) = (s.next_f64(), s.next_f64());
    let i = k as u64;
    (
        (radical_inverse(i, 2) + ox).fract(),
        (radical_inverse(i, 3) + oy).fract(),
    )
}

/// One random draw of a view's shape.
#[derive(Clone, Copy, Debug)]
struct Draw {
    distance: f64,
    tilt: f64,
    azimuth: f64,
    roll: f64,
}

/// The pose for the board centre on the ray through `pixel`, or `None` if the pixel has no ray.
fn pose_at(
    camera: &SceneCamera,
    board: &Board,
    pixel: Point2<f64>,
    d: &Draw,
) -> Option<Rigid3<f64>> {
    let ray = camera.ray(&pixel).ok()?;
    let face = Rotation3::rotation_between(&Vector3::z(), &ray).ok()?;
    let axis = Vector3::new(d.azimuth.cos(), d.azimuth.sin(), 0.0);
    let tilt = Rotation3::from_axis_angle(&axis, d.tilt).ok()?;
    let roll = Rotation3::from_axis_angle(&Vector3::z(), d.roll).ok()?;
    let rotation = face.compose(&tilt).compose(&roll);
    let (cx, cy) = board.centre();
    let translation = super::board_on_ray(ray * d.distance, &rotation, &Vector3::new(cx, cy, 0.0));
    Some(Rigid3::new(rotation, translation))
}

/// `true` if the whole checker area of `board` is inside the image (with `margin`) and on the
/// printed side.
fn fits(
    camera: &SceneCamera,
    size: (usize, usize),
    board: &Board,
    pose: &Rigid3<f64>,
    margin: f64,
) -> bool {
    if !is_front_facing(pose) {
        return false;
    }
    board
        .outline_points(board.checker_area(), OUTLINE_POINTS_PER_SIDE)
        .iter()
        .all(|p| {
            camera
                .project_world(pose, p)
                .is_ok_and(|px| inside_image(&px, size.0, size.1, margin))
        })
}

/// The poses of `spec` for `camera` (image `width × height`) and `board`.
///
/// # Errors
/// [`Unplaceable`] for the first view that fits nowhere after [`MAX_ATTEMPTS`] draws.
pub fn generate(
    spec: &GeneratorSpec,
    camera: &SceneCamera,
    width: usize,
    height: usize,
    board: &Board,
) -> Result<Vec<Rigid3<f64>>, Unplaceable> {
    let size = (width, height);
    let centre = Point2::new((width as f64 - 1.0) * 0.5, (height as f64 - 1.0) * 0.5);
    let [dmin, dmax] = spec.distance;
    let [tmin, tmax] = spec.tilt_deg.map(f64::to_radians);
    let roll_max = spec.roll_deg.to_radians();
    let mut poses = Vec::with_capacity(spec.count);
    for k in 0..spec.count {
        let (tx, ty) = target(k, spec.seed);
        let aim = Point2::new(tx * (width as f64 - 1.0), ty * (height as f64 - 1.0));
        let at = |lambda: f64| centre + (aim - centre) * lambda;
        let mut placed = None;
        for attempt in 0..MAX_ATTEMPTS {
            let mut s = draw_stream(spec.seed, k as u64, attempt);
            let draw = Draw {
                distance: dmin + (dmax - dmin) * s.next_f64(),
                tilt: tmin + (tmax - tmin) * s.next_f64(),
                azimuth: 2.0 * PI * s.next_f64(),
                roll: roll_max * (2.0 * s.next_f64() - 1.0),
            };
            let try_at = |lambda: f64| {
                pose_at(camera, board, at(lambda), &draw)
                    .filter(|p| fits(camera, size, board, p, spec.edge_margin_px))
            };
            if let Some(p) = try_at(1.0) {
                placed = Some(p);
                break;
            }
            let Some(mut best) = try_at(0.0) else {
                continue;
            };
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..BISECTION_STEPS {
                let mid = 0.5 * (lo + hi);
                match try_at(mid) {
                    Some(p) => {
                        best = p;
                        lo = mid;
                    }
                    None => hi = mid,
                }
            }
            placed = Some(best);
            break;
        }
        match placed {
            Some(p) => poses.push(p),
            None => {
                return Err(Unplaceable {
                    view: k,
                    message: format!(
                        "view {k}: the board's squares do not fit in the {width}x{height} image \
                         (with {} px to spare) at distances {dmin}..{dmax} m and tilts {}..{} deg \
                         after {MAX_ATTEMPTS} draws; increase the distance or use a smaller board",
                        spec.edge_margin_px, spec.tilt_deg[0], spec.tilt_deg[1]
                    ),
                });
            }
        }
    }
    Ok(poses)
}
