//! [`Board`]: the checkerboard's geometry (squares, margin, optional bow) and its two materials.
//!
//! # Board frame and colours
//! A board of W×H inner corners has (W+1)×(H+1) squares of side s in the plane z = 0 of its
//! own frame. Inner corner (row i, col j) is the point (j·s, i·s, 0) (mrcal's convention and
//! the detector's order, [`crate::detect`]). Square (a, b) — the one spanning
//! [a·s, (a+1)·s] × [b·s, (b+1)·s], with a ∈ −1..=W−1 and b ∈ −1..=H−1 — is **dark when a + b
//! is even**: the square between corners 0, 1, W and W+1 is dark, and so is the corner square
//! diagonally outside corner 0, which is the detector's rule 3 (so a rendered board is read in
//! the truth's order). Around the squares runs a margin of width m in the light material; the
//! whole board spans [−s−m, W·s+m] × [−s−m, H·s+m].
//!
//! The printed side faces −z: a camera sees the pattern from the half-space z < 0, and the
//! board's x axis turned towards its y axis is then clockwise on the screen (detector rule 2).
//!
//! # Bow
//! A bowed board is the paraboloid z(x, y) = bow·ρ²/ρ_max², ρ the distance from the centre of
//! the corner grid ((W−1)s/2, (H−1)s/2) and ρ_max the distance from there to the board's outer
//! corner: the centre stays at z = 0 and the outer corners move by `bow` along +z (away from
//! the camera for bow > 0, so the board bulges towards it). The pattern is printed
//! orthographically: the pattern point (x, y) sits at (x, y, z(x, y)).

use obscura_core::linalg::{Point3, Vector3};

/// A surface's reflectances per channel (only the first is used by a monochrome camera).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Diffuse (Lambertian) reflectance k_d per channel, in [0, 1]; also the ambient
    /// reflectance (matte paper reflects ambient light as it does direct light).
    pub diffuse: [f64; 3],
    /// Specular reflectance k_s per channel, in [0, 1].
    pub specular: [f64; 3],
    /// Phong exponent (shininess) k_e ≥ 0.
    pub exponent: f64,
}

impl Material {
    /// `true` if k_s = 0 in every channel of `channels` (1 or 3).
    #[must_use]
    pub fn is_matte(&self, channels: usize) -> bool {
        self.specular.iter().take(channels).all(|&k| k == 0.0)
    }
}

/// The checkerboard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Board {
    /// Inner corners per row, W.
    pub cols: usize,
    /// Rows of inner corners, H.
    pub rows: usize,
    /// Square side s (metres).
    pub square: f64,
    /// Margin m around the squares (metres, light material).
    pub margin: f64,
    /// Displacement of the outer corners along +z (metres); 0 for a flat board.
    pub bow: f64,
    /// The dark squares.
    pub dark: Material,
    /// The light squares and the margin.
    pub light: Material,
}

impl Board {
    /// The centre of the inner-corner grid, ((W−1)s/2, (H−1)s/2) (also the centre of the
    /// whole board).
    #[must_use]
    pub fn centre(&self) -> (f64, f64) {
        (
            (self.cols as f64 - 1.0) * self.square * 0.5,
            (self.rows as f64 - 1.0) * self.square * 0.5,
        )
    }

    /// The board's outline [x0, x1] × [y0, y1] = [−s−m, W·s+m] × [−s−m, H·s+m].
    #[must_use]
    pub fn outline(&self) -> [f64; 4] {
        let (s, m) = (self.square, self.margin);
        [
            -s - m,
            self.cols as f64 * s + m,
            -s - m,
            self.rows as f64 * s + m,
        ]
    }

    /// The checker area (squares only, no margin): [−s, W·s] × [−s, H·s].
    #[must_use]
    pub fn checker_area(&self) -> [f64; 4] {
        let s = self.square;
        [-s, self.cols as f64 * s, -s, self.rows as f64 * s]
    }

    /// Curvature κ of the bow, z = κ/2·ρ² (0 for a flat board).
    #[must_use]
    pub fn curvature(&self) -> f64 {
        if self.bow == 0.0 {
            return 0.0;
        }
        let [x0, _, y0, _] = self.outline();
        let (cx, cy) = self.centre();
        let rho_max_sq = (cx - x0).powi(2) + (cy - y0).powi(2);
        2.0 * self.bow / rho_max_sq
    }

    /// The height z(x, y) of the surface at the pattern point (x, y).
    #[must_use]
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let k = self.curvature();
        if k == 0.0 {
            return 0.0;
        }
        let (cx, cy) = self.centre();
        0.5 * k * ((x - cx).powi(2) + (y - cy).powi(2))
    }

    /// The surface point (board frame) of the pattern point (x, y).
    #[must_use]
    pub fn surface_point(&self, x: f64, y: f64) -> Point3<f64> {
        Point3::new(x, y, self.height(x, y))
    }

    /// The unit normal (board frame) of the printed side at the pattern point (x, y), pointing
    /// out of the printed side (towards −z).
    #[must_use]
    pub fn normal(&self, x: f64, y: f64) -> Vector3<f64> {
        let k = self.curvature();
        let (cx, cy) = self.centre();
        let n = Vector3::new(k * (x - cx), k * (y - cy), -1.0);
        n / n.norm()
    }

    /// Inner corner (row i, col j): (j·s, i·s, z) on the surface.
    #[must_use]
    pub fn corner(&self, row: usize, col: usize) -> Point3<f64> {
        self.surface_point(col as f64 * self.square, row as f64 * self.square)
    }

    /// All W·H inner corners, row-major (W per row).
    #[must_use]
    pub fn corners(&self) -> Vec<Point3<f64>> {
        (0..self.rows)
            .flat_map(|i| (0..self.cols).map(move |j| (i, j)))
            .map(|(i, j)| self.corner(i, j))
            .collect()
    }

    /// Points along the board's outline (`per_side` per side, corners included), on the
    /// surface: what must be inside the image for the whole board to be seen.
    #[must_use]
    pub fn outline_points(&self, area: [f64; 4], per_side: usize) -> Vec<Point3<f64>> {
        let [x0, x1, y0, y1] = area;
        let n = per_side.max(2);
        let mut pts = Vec::with_capacity(4 * n);
        for k in 0..n {
            let t = k as f64 / (n - 1) as f64;
            let x = x0 + t * (x1 - x0);
            let y = y0 + t * (y1 - y0);
            pts.push(self.surface_point(x, y0));
            pts.push(self.surface_point(x, y1));
            pts.push(self.surface_point(x0, y));
            pts.push(self.surface_point(x1, y));
        }
        pts
    }
}
