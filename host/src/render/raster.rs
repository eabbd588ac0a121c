//! The raster pass: for a band of rows, each pixel's radiance from its footprint on the board.
//!
//! The four corner rays of a pixel (from the scene's [`RayMap`]) are intersected with the
//! board ([`SurfaceMap`]) and classified ([`Cells::key`]); each corner row is computed once per
//! band and shared by the pixels above and below it. A pixel whose four corners share a cell
//! lies inside one square (or one region off the board) and takes that colour's radiance
//! directly — the vast majority. Only pixels crossed by an edge or holding a corner go through
//! the exact area coverage of [`coverage`], which weighs the dark, light and background
//! radiances by their exact area fractions. Corners without a ray (outside the lens's valid
//! region) or whose ray misses the board's surface contribute a quarter each of black (no ray)
//! or background (miss), the other corners a quarter of their own colour.
//!
//! Shading is either the view's uniform radiances or, when the plan says it varies, the core's
//! Phong model at the centre of the footprint (`PER_PIXEL`): the choice is a type-level
//! constant, so the uniform path carries no per-pixel test for it.

use obscura_core::Rigid3;

use super::coverage::{Cells, Class, KEY_MISS, KEY_VOID, coverage};
use super::raymap::RayMap;
use super::shading::{ChannelSet, ViewShading};
use super::surface::SurfaceMap;
use crate::scene::Board;

/// A pixel corner's board sample.
#[derive(Clone, Copy, Debug)]
pub struct CornerSample {
    u: f64,
    v: f64,
    key: u64,
    class: Class,
}

const VOID: CornerSample = CornerSample {
    u: f64::NAN,
    v: f64::NAN,
    key: KEY_VOID,
    class: Class::Void,
};

const MISS: CornerSample = CornerSample {
    u: f64::NAN,
    v: f64::NAN,
    key: KEY_MISS,
    class: Class::Background,
};

/// The board samples of one corner row.
#[inline(always)]
fn sample_row<S: SurfaceMap>(
    rays: &[[f32; 3]],
    surface: &S,
    cells: &Cells,
    out: &mut Vec<CornerSample>,
) {
    out.clear();
    out.extend(rays.iter().map(|r| {
        if r[0].is_nan() {
            return VOID;
        }
        match surface.hit([f64::from(r[0]), f64::from(r[1]), f64::from(r[2])]) {
            None => MISS,
            Some((u, v)) => {
                let (key, class) = cells.key(u, v);
                CornerSample { u, v, key, class }
            }
        }
    }));
}

/// Depth-map inputs: the pose and board (for the camera z of a footprint's centre) and the
/// background's depth.
#[derive(Clone, Copy, Debug)]
pub struct DepthSource<'a> {
    /// camera_from_board.
    pub pose: &'a Rigid3<f64>,
    /// The board.
    pub board: &'a Board,
    /// Depth of the background (metres, may be infinite).
    pub background: f64,
}

/// What one band of the raster pass needs.
pub struct RasterJob<'a, S, C: ChannelSet> {
    /// The group's rays.
    pub rays: &'a RayMap,
    /// The view's surface.
    pub surface: &'a S,
    /// The board's cells.
    pub cells: &'a Cells,
    /// The view's shading.
    pub shading: &'a ViewShading<C>,
    /// Channels per pixel of the output buffer.
    pub stride: usize,
    /// The first output channel this group writes (`C::N` channels from there).
    pub first_channel: usize,
}

impl<S: SurfaceMap, C: ChannelSet> RasterJob<'_, S, C> {
    #[inline]
    fn radiance<const PER_PIXEL: bool>(&self, class: Class, u: f64, v: f64) -> C {
        match class {
            Class::Dark | Class::Light => {
                let which = class as usize;
                if PER_PIXEL {
                    self.shading.shade(which, u, v)
                } else {
                    self.shading
                        .uniform
                        .get(which)
                        .copied()
                        .unwrap_or(C::splat(0.0))
                }
            }
            Class::Background => self.shading.background,
            Class::Void => C::splat(0.0),
        }
    }

    /// Renders rows `y0 .. y0 + rows` into `out` (`rows × width × stride` radiances,
    /// interleaved) and, if given, their depths into `depth` (`rows × width`).
    pub fn run<const PER_PIXEL: bool>(
        &self,
        y0: usize,
        rows: usize,
        out: &mut [f32],
        mut depth: Option<(&mut [f32], DepthSource<'_>)>,
    ) {
        let width = self.rays.width();
        let mut top = Vec::with_capacity(width + 1);
        let mut bot = Vec::with_capacity(width + 1);
        sample_row(self.rays.row(y0), self.surface, self.cells, &mut top);
        let row_len = width * self.stride;
        for (r, out_row) in out.chunks_exact_mut(row_len).take(rows).enumerate() {
            sample_row(
                self.rays.row(y0 + r + 1),
                self.surface,
                self.cells,
                &mut bot,
            );
            let pairs_top = top.iter().zip(top.iter().skip(1));
            let pairs_bot = bot.iter().zip(bot.iter().skip(1));
            let corners = pairs_top.zip(pairs_bot);
            match depth.as_mut() {
                None => {
                    if C::N == 1 && self.stride == 1 {
                        for (px, ((a, b), (c, d))) in out_row.iter_mut().zip(corners) {
                            *px = self.pixel::<PER_PIXEL>(a, b, c, d).0.to_f32()[0];
                        }
                    } else {
                        for (px, ((a, b), (c, d))) in
                            out_row.chunks_exact_mut(self.stride).zip(corners)
                        {
                            self.store(px, self.pixel::<PER_PIXEL>(a, b, c, d).0);
                        }
                    }
                }
                Some((dst, src)) => {
                    let drow = dst.get_mut(r * width..(r + 1) * width).unwrap_or(&mut []);
                    let targets = out_row.chunks_exact_mut(self.stride).zip(drow.iter_mut());
                    for ((px, z), ((a, b), (c, d))) in targets.zip(corners) {
                        let (value, centre) = self.pixel::<PER_PIXEL>(a, b, c, d);
                        self.store(px, value);
                        *z = match centre {
                            Some((u, v)) => {
                                src.pose.transform_point(&src.board.surface_point(u, v)).z as f32
                            }
                            None => src.background as f32,
                        };
                    }
                }
            }
            std::mem::swap(&mut top, &mut bot);
        }
    }

    /// Writes the `C::N` channels of `value` into a pixel's slots from `first_channel` on.
    #[inline(always)]
    fn store(&self, px: &mut [f32], value: C) {
        let f = value.to_f32();
        for (i, x) in f.iter().take(C::N).enumerate() {
            if let Some(slot) = px.get_mut(self.first_channel + i) {
                *slot = *x;
            }
        }
    }

    /// One pixel from its four corners (a b / c d); also the footprint's centre on the board
    /// when it touches the board.
    #[inline(always)]
    fn pixel<const PER_PIXEL: bool>(
        &self,
        a: &CornerSample,
        b: &CornerSample,
        c: &CornerSample,
        d: &CornerSample,
    ) -> (C, Option<(f64, f64)>) {
        let centre = || {
            (
                0.25 * (a.u + b.u + c.u + d.u),
                0.25 * (a.v + b.v + c.v + d.v),
            )
        };
        if a.key == b.key && a.key == c.key && a.key == d.key {
            return match a.class {
                Class::Dark | Class::Light => {
                    let (u, v) = centre();
                    (self.radiance::<PER_PIXEL>(a.class, u, v), Some((u, v)))
                }
                Class::Background | Class::Void => {
                    (self.radiance::<PER_PIXEL>(a.class, 0.0, 0.0), None)
                }
            };
        }
        let corners = [a, b, d, c];
        if corners
            .iter()
            .any(|s| s.key == KEY_VOID || s.key == KEY_MISS)
        {
            // Point-sample the corners: only at the rim of the lens's valid region or at the
            // board's horizon.
            let mut acc = C::splat(0.0);
            let mut hit = None;
            for s in corners {
                acc = acc + self.radiance::<PER_PIXEL>(s.class, s.u, s.v) * 0.25;
                if matches!(s.class, Class::Dark | Class::Light) {
                    hit = Some((s.u, s.v));
                }
            }
            return (acc, hit);
        }
        let quad = [[a.u, a.v], [b.u, b.v], [d.u, d.v], [c.u, c.v]];
        let cov = coverage(&quad, self.cells);
        let (u, v) = centre();
        let dark = self.radiance::<PER_PIXEL>(Class::Dark, u, v);
        let light = self.radiance::<PER_PIXEL>(Class::Light, u, v);
        let value = dark * cov.dark + light * cov.light + self.shading.background * cov.background;
        let on_board = cov.background < 1.0;
        (value, on_board.then_some((u, v)))
    }
}
