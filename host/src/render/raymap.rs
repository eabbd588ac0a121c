//! [`RayMap`]: the camera-frame ray of every pixel *corner*, computed once per scene (the map
//! depends only on the camera) and reused for every view.
//!
//! Corner (i, j), i ∈ 0..=w, j ∈ 0..=h, is the image point (i − ½, j − ½): the top-left corner
//! of pixel (i, j) in the convention where pixel centres are integers. Rays come from
//! [`SceneCamera::ray`] (the core's undistortion, or the fisheye's ray unprojection, which
//! reaches 90° and beyond) and are stored as unit `f32` vectors: their rounding (≈ 6e-8 rad) is
//! ≈ 5e-5 px at f = 800 px, far below what the renderer resolves. A corner outside the lens's
//! valid region has no ray (NaN).

use obscura_core::linalg::Point2;
use rayon::prelude::*;

use crate::scene::SceneCamera;

/// Unit rays at the (w + 1) × (h + 1) pixel corners, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct RayMap {
    width: usize,
    height: usize,
    rays: Vec<[f32; 3]>,
}

impl RayMap {
    /// The rays of `camera` for an image of `width × height` pixels, computed in parallel over
    /// corner rows on the current rayon pool (each entry depends only on its corner, so the map
    /// is the same for any number of threads).
    #[must_use]
    pub fn build(camera: &SceneCamera, width: usize, height: usize) -> Self {
        let stride = width + 1;
        let mut rays = vec![[f32::NAN; 3]; stride * (height + 1)];
        rays.par_chunks_mut(stride)
            .enumerate()
            .for_each(|(j, row)| {
                for (i, slot) in row.iter_mut().enumerate() {
                    let p = Point2::new(i as f64 - 0.5, j as f64 - 0.5);
                    if let Ok(r) = camera.ray(&p) {
                        *slot = [r.x as f32, r.y as f32, r.z as f32];
                    }
                }
            });
        Self {
            width,
            height,
            rays,
        }
    }

    /// Image width (pixels; the map has one more corner per row).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height (pixels).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Corner row `j` (w + 1 rays), or an empty slice past the end.
    #[inline]
    #[must_use]
    pub fn row(&self, j: usize) -> &[[f32; 3]] {
        let stride = self.width + 1;
        self.rays.get(j * stride..(j + 1) * stride).unwrap_or(&[])
    }

    /// Number of corners without a ray.
    #[must_use]
    pub fn void_count(&self) -> usize {
        self.rays.iter().filter(|r| r[0].is_nan()).count()
    }
}
