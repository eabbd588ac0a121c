//! The `grid` aim policy ([module docs](super)): board poses for the synthetic calibration
//! scenes, aimed at a regular grid over a centred fraction of the image.
//!
//! View k (of n) aims the board centre at cell k of a grid of ⌈√(n·w/h)⌉ columns over the
//! central `aim_fraction` of the image (row-major; one row or column sits at the centre),
//! jittered by up to ±[`AIM_JITTER`] of that span. For each attempt it draws, in this order
//! from the caller's generator: the two jitters, a distance (of the board centre's depth Z),
//! the direction φ of the tilt axis in the image plane, the tilt, and the spin about the
//! board normal. The board's orientation is R = exp(tilt·(cos φ, sin φ, 0)) · exp(spin·ẑ):
//! tilted away from facing the optical axis (not the aim ray). A pose the caller refuses —
//! or an aim with no ray — is drawn again [`RETRY_STRETCH`] times further away, up to
//! [`MAX_ATTEMPTS`] times.

use obscura_core::Rotation3;
use obscura_core::linalg::{Point2, Vector3};

use crate::random::SplitMix64;

/// Attempts per view before giving up.
pub const MAX_ATTEMPTS: usize = 200;

/// Factor on the distance range after each refused attempt: 5 % further away, so that a view
/// too large for the image at its aim shrinks until it fits (200 attempts reach 1.7·10⁴×).
pub const RETRY_STRETCH: f64 = 1.05;

/// Largest aim jitter, as a fraction of the aimed span on each axis (keeps views of one grid
/// cell from being identical across seeds without moving them into a neighbour's cell).
pub const AIM_JITTER: f64 = 0.03;

/// Where and how the views are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridSpec {
    /// Number of views.
    pub views: usize,
    /// `[width, height]` (px).
    pub image_size: [usize; 2],
    /// Range of depths Z of the board centre (m).
    pub distance: [f64; 2],
    /// Range of tilts (degrees).
    pub tilt_deg: [f64; 2],
    /// Largest spin about the board normal (degrees).
    pub spin_deg: f64,
    /// Fraction of the image (centred) over which the board centres are aimed, in [0, 1].
    pub aim_fraction: f64,
}

/// One placed view: the pose (camera_from_board) and what the caller's test returned for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed<T> {
    /// R.
    pub rotation: Rotation3<f64>,
    /// t.
    pub translation: Vector3<f64>,
    /// The caller's value (e.g. the board's projected corners).
    pub value: T,
}

/// The views of `spec` for a board whose centre is `board_centre` (board frame, m).
///
/// `ray(pixel)` is the camera ray of a pixel (any length, Z > 0), `None` where the camera has
/// none; `accept(R, t)` tests a candidate pose and returns what to keep of it, or `None` to
/// redraw it.
///
/// # Errors
/// The number of the first view that could not be placed after [`MAX_ATTEMPTS`] attempts.
pub fn place<T>(
    spec: &GridSpec,
    rng: &mut SplitMix64,
    board_centre: &Vector3<f64>,
    mut ray: impl FnMut(&Point2<f64>) -> Option<Vector3<f64>>,
    mut accept: impl FnMut(&Rotation3<f64>, &Vector3<f64>) -> Option<T>,
) -> Result<Vec<Placed<T>>, usize> {
    let [w, h] = spec.image_size.map(|v| v as f64);
    let cols = ((spec.views as f64 * w / h).sqrt().ceil() as usize).max(1);
    let rows = spec.views.div_ceil(cols).max(1);
    let (lo, span) = (0.5 - 0.5 * spec.aim_fraction, spec.aim_fraction);
    let cell = |i: usize, n: usize| {
        if n > 1 {
            i as f64 / (n - 1) as f64
        } else {
            0.5
        }
    };
    let mut placed = Vec::with_capacity(spec.views);
    for k in 0..spec.views {
        let (fx, fy) = (cell(k % cols, cols), cell(k / cols, rows));
        let mut stretch = 1.0;
        let mut found = None;
        for _ in 0..MAX_ATTEMPTS {
            let aim = Point2::new(
                w * (lo + span * fx) + rng.uniform(-AIM_JITTER, AIM_JITTER) * w * span - 0.5,
                h * (lo + span * fy) + rng.uniform(-AIM_JITTER, AIM_JITTER) * h * span - 0.5,
            );
            let depth = rng.uniform(spec.distance[0], spec.distance[1]) * stretch;
            let phi = rng.uniform(0.0, std::f64::consts::TAU);
            let tilt = rng.uniform(spec.tilt_deg[0], spec.tilt_deg[1]).to_radians();
            let spin = rng.uniform(-spec.spin_deg, spec.spin_deg).to_radians();
            let r_tilt = Rotation3::exp(&(Vector3::new(phi.cos(), phi.sin(), 0.0) * tilt));
            let r_spin = Rotation3::exp(&Vector3::new(0.0, 0.0, spin));
            let rotation = r_tilt.compose(&r_spin);
            let Some(r) = ray(&aim) else {
                stretch *= RETRY_STRETCH;
                continue;
            };
            let translation = super::board_on_ray(r * (depth / r.z), &rotation, board_centre);
            if let Some(value) = accept(&rotation, &translation) {
                found = Some(Placed {
                    rotation,
                    translation,
                    value,
                });
                break;
            }
            stretch *= RETRY_STRETCH;
        }
        placed.push(found.ok_or(k)?);
    }
    Ok(placed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pinhole with f = 500 px, centre (319.5, 239.5): ray of a pixel and its projection.
    const F: f64 = 500.0;
    const C: [f64; 2] = [319.5, 239.5];

    fn spec(views: usize, aim_fraction: f64) -> GridSpec {
        GridSpec {
            views,
            image_size: [640, 480],
            distance: [1.0, 2.0],
            tilt_deg: [10.0, 30.0],
            spin_deg: 10.0,
            aim_fraction,
        }
    }

    fn centre_pixel(p: &Placed<()>) -> [f64; 2] {
        let t = p.translation; // board centre at the origin of the board frame
        [F * t.x / t.z + C[0], F * t.y / t.z + C[1]]
    }

    #[test]
    fn aims_follow_the_grid_and_a_refused_pose_is_redrawn_further_away() {
        let ray = |p: &Point2<f64>| Some(Vector3::new((p.x - C[0]) / F, (p.y - C[1]) / F, 1.0));
        // aim_fraction 0: every board centre on the image centre, whatever the jitter.
        let mut rng = SplitMix64::new(3);
        let placed = place(&spec(5, 0.0), &mut rng, &Vector3::zeros(), ray, |_, _| {
            Some(())
        })
        .unwrap();
        for p in &placed {
            let [u, v] = centre_pixel(p);
            assert!(
                (u - C[0]).abs() < 1e-9 && (v - C[1]).abs() < 1e-9,
                "{u} {v}"
            );
            assert!((1.0..=2.0).contains(&p.translation.z));
        }
        // Full fraction, 4 views of a 4:3 image: a 3×2 grid's first four cells, within the
        // jitter of the left/centre/right columns and the top row.
        let mut rng = SplitMix64::new(3);
        let placed = place(&spec(4, 1.0), &mut rng, &Vector3::zeros(), ray, |_, _| {
            Some(())
        })
        .unwrap();
        let expected = [[-0.5, -0.5], [319.5, -0.5], [639.5, -0.5], [-0.5, 479.5]];
        for (p, e) in placed.iter().zip(expected) {
            let [u, v] = centre_pixel(p);
            assert!(
                (u - e[0]).abs() <= AIM_JITTER * 640.0 + 1e-9,
                "{u} vs {}",
                e[0]
            );
            assert!(
                (v - e[1]).abs() <= AIM_JITTER * 480.0 + 1e-9,
                "{v} vs {}",
                e[1]
            );
        }
        // A test that refuses depths below 10 m: the retries stretch the distance until it passes.
        let mut rng = SplitMix64::new(3);
        let far = place(&spec(2, 0.5), &mut rng, &Vector3::zeros(), ray, |_, t| {
            (t.z >= 10.0).then_some(())
        })
        .unwrap();
        assert!(far.iter().all(|p| p.translation.z >= 10.0));
        // Refusing everything names the first view.
        let mut rng = SplitMix64::new(3);
        assert_eq!(
            place(
                &spec(2, 0.5),
                &mut rng,
                &Vector3::zeros(),
                ray,
                |_, _| None::<()>
            ),
            Err(0)
        );
    }
}
