//! The board's surface in one view: from a camera-frame ray to the board point it hits.
//!
//! * Flat board: the plane n·X = h of the board (n = R·e_z, h = n·t for camera_from_board
//!   (R, t)). A ray X = τ·d hits it at τ = h/(n·d) (in front iff n·d > 0, the camera being on
//!   the printed side, h > 0), and the pattern point is u = r₁·(X − t) = τ·(r₁·d) − r₁·t,
//!   v = τ·(r₂·d) − r₂·t (r₁, r₂ the board's x and y axes in the camera frame): nine products
//!   and one division per ray.
//! * Bowed board: in the board frame the ray is O + τ·e (O = −Rᵀt the camera centre,
//!   e = Rᵀd), and the surface z = κ/2·((x − x_c)² + (y − y_c)²) gives a quadratic
//!   a·τ² + b·τ + c = 0, solved with the cancellation-free formula; the nearest positive root
//!   is the visible hit (the bow is slight, so there is at most one near the plane's).

use obscura_core::Rigid3;
use obscura_core::linalg::{Point3, Vector3};

use crate::scene::Board;

/// A ray-to-board map for one view.
pub trait SurfaceMap: Sync {
    /// The pattern point (u, v) hit by the ray `d` (camera frame, any length), or `None` if the
    /// ray misses the surface.
    fn hit(&self, d: [f64; 3]) -> Option<(f64, f64)>;

    /// [`SurfaceMap::hit`] with NaN for a miss (the renderer's inner loop).
    #[inline(always)]
    fn hit_or_nan(&self, d: [f64; 3]) -> (f64, f64) {
        self.hit(d).unwrap_or((f64::NAN, f64::NAN))
    }
}

/// The flat board of one view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneMap {
    n: [f64; 3],
    h: f64,
    r1: [f64; 3],
    r2: [f64; 3],
    u0: f64,
    v0: f64,
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn column(pose: &Rigid3<f64>, k: usize) -> [f64; 3] {
    let m = pose.rotation.matrix();
    [m[(0, k)], m[(1, k)], m[(2, k)]]
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl PlaneMap {
    /// The board plane z = 0 seen from `camera_from_board`.
    #[must_use]
    pub fn new(camera_from_board: &Rigid3<f64>) -> Self {
        let t = arr(&camera_from_board.translation);
        let (r1, r2, n) = (
            column(camera_from_board, 0),
            column(camera_from_board, 1),
            column(camera_from_board, 2),
        );
        Self {
            n,
            h: dot(n, t),
            r1,
            r2,
            u0: dot(r1, t),
            v0: dot(r2, t),
        }
    }
}

impl SurfaceMap for PlaneMap {
    #[inline]
    fn hit(&self, d: [f64; 3]) -> Option<(f64, f64)> {
        let nd = dot(self.n, d);
        let tau = self.h / nd;
        if !(tau > 0.0) || !tau.is_finite() {
            return None;
        }
        Some((
            tau * dot(self.r1, d) - self.u0,
            tau * dot(self.r2, d) - self.v0,
        ))
    }
}

/// The bowed board of one view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BowedMap {
    /// Rows of Rᵀ (to take d to the board frame).
    rt: [[f64; 3]; 3],
    /// The camera centre in the board frame, relative to the bow's centre.
    o: [f64; 3],
    centre: (f64, f64),
    kappa: f64,
}

impl BowedMap {
    /// `board` (with its bow) seen from `camera_from_board`.
    #[must_use]
    pub fn new(camera_from_board: &Rigid3<f64>, board: &Board) -> Self {
        let rt = [
            column(camera_from_board, 0),
            column(camera_from_board, 1),
            column(camera_from_board, 2),
        ];
        let c = camera_from_board.inverse_transform_point(&Point3::origin());
        let centre = board.centre();
        Self {
            rt,
            o: [c.x - centre.0, c.y - centre.1, c.z],
            centre,
            kappa: board.curvature(),
        }
    }
}

impl SurfaceMap for BowedMap {
    fn hit(&self, d: [f64; 3]) -> Option<(f64, f64)> {
        let e = [dot(self.rt[0], d), dot(self.rt[1], d), dot(self.rt[2], d)];
        let [ox, oy, oz] = self.o;
        let k2 = 0.5 * self.kappa;
        let a = k2 * (e[0] * e[0] + e[1] * e[1]);
        let b = self.kappa * (ox * e[0] + oy * e[1]) - e[2];
        let c = k2 * (ox * ox + oy * oy) - oz;
        let disc = b * b - 4.0 * a * c;
        if !(disc >= 0.0) {
            return None;
        }
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let r1 = if q != 0.0 { c / q } else { f64::NAN };
        let r2 = if a != 0.0 { q / a } else { f64::NAN };
        let tau = match (r1 > 0.0, r2 > 0.0) {
            (true, true) => r1.min(r2),
            (true, false) => r1,
            (false, true) => r2,
            (false, false) => return None,
        };
        if !tau.is_finite() {
            return None;
        }
        Some((
            ox + tau * e[0] + self.centre.0,
            oy + tau * e[1] + self.centre.1,
        ))
    }
}
