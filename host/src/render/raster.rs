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

use super::coverage::{Cells, Class, KEY_MISS, KEY_VOID, class_of, coverage};
use super::raymap::RayMap;
use super::shading::{ChannelSet, ViewShading};
use super::surface::SurfaceMap;
use crate::scene::Board;

/// A pixel corner's board sample: its pattern point and its cell key.
#[derive(Clone, Copy, Debug)]
pub struct CornerSample {
    u: f64,
    v: f64,
    key: u64,
}

impl CornerSample {
    #[inline(always)]
    fn class(&self) -> Class {
        class_of(self.key)
    }
}

/// The board samples of one corner row, in two passes: the intersections (no branches, so the
/// loop pipelines well), then the cell keys.
#[inline(always)]
fn sample_row<S: SurfaceMap>(
    rays: &[[f32; 3]],
    surface: &S,
    cells: &Cells,
    out: &mut Vec<CornerSample>,
) {
    out.clear();
    out.extend(rays.iter().map(|r| {
        let (u, v) = surface.hit_or_nan([f64::from(r[0]), f64::from(r[1]), f64::from(r[2])]);
        CornerSample { u, v, key: 0 }
    }));
    for (s, r) in out.iter_mut().zip(rays) {
        s.key = if s.u.is_nan() || s.v.is_nan() {
            if r[0].is_nan() { KEY_VOID } else { KEY_MISS }
        } else {
            cells.key(s.u, s.v)
        };
    }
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
    /// Pixels outside `[x0, x1) × [y0, y1)` see only background (see [`board_span`]); `None`
    /// renders every pixel.
    pub span: Option<[usize; 4]>,
}

/// Outline points per side projected to bound the board's image.
const SPAN_POINTS_PER_SIDE: usize = 64;
/// Pixels added around the projected outline: far more than the outline's bulge between two
/// of the projected points, so the box is conservative.
const SPAN_MARGIN_PX: f64 = 2.0;

/// The pixel box `[x0, x1) × [y0, y1)` outside which a flat board cannot be seen by `camera`
/// from `pose` in a `width × height` image: the image of the board is bounded by the image of
/// its outline (the projection is a homeomorphism on the lens's valid region), sampled densely
/// and padded. `None` if an outline point has no projection (the box would not be safe).
#[must_use]
pub fn board_span(
    camera: &crate::scene::SceneCamera,
    board: &Board,
    pose: &Rigid3<f64>,
    width: usize,
    height: usize,
) -> Option<[usize; 4]> {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in board.outline_points(board.outline(), SPAN_POINTS_PER_SIDE) {
        let px = camera.project_world(pose, &p).ok()?;
        x0 = x0.min(px.x);
        x1 = x1.max(px.x);
        y0 = y0.min(px.y);
        y1 = y1.max(px.y);
    }
    let clamp = |v: f64, hi: usize| v.max(0.0).min(hi as f64) as usize;
    // Pixel x covers [x − ½, x + ½]: it can touch the box iff x + ½ ≥ x0 and x − ½ ≤ x1.
    Some([
        clamp((x0 - SPAN_MARGIN_PX).floor(), width),
        clamp((x1 + SPAN_MARGIN_PX).ceil() + 1.0, width),
        clamp((y0 - SPAN_MARGIN_PX).floor(), height),
        clamp((y1 + SPAN_MARGIN_PX).ceil() + 1.0, height),
    ])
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
        let [sx0, sx1, sy0, sy1] = self.span.unwrap_or([0, width, 0, self.rays.height()]);
        let (sx0, sx1) = (sx0.min(width), sx1.min(width).max(sx0.min(width)));
        let mut top = Vec::with_capacity(width + 1);
        let mut bot = Vec::with_capacity(width + 1);
        let corner_span = |j: usize| self.rays.row(j).get(sx0..=sx1).unwrap_or(&[]);
        let mut have_top = false;
        let row_len = width * self.stride;
        let background = self.shading.background;
        for (r, out_row) in out.chunks_exact_mut(row_len).take(rows).enumerate() {
            let y = y0 + r;
            let mut drow = depth.as_mut().map(|(dst, src)| {
                (
                    dst.get_mut(r * width..(r + 1) * width).unwrap_or(&mut []),
                    *src,
                )
            });
            // Background outside the span (the whole row outside its rows).
            let inside_rows = y >= sy0 && y < sy1 && sx1 > sx0;
            let (lo, hi) = if inside_rows {
                (sx0, sx1)
            } else {
                (width, width)
            };
            for (x, px) in out_row.chunks_exact_mut(self.stride).enumerate() {
                if x < lo || x >= hi {
                    self.store(px, background);
                }
            }
            if let Some((d, src)) = drow.as_mut() {
                for (x, z) in d.iter_mut().enumerate() {
                    if x < lo || x >= hi {
                        *z = src.background as f32;
                    }
                }
            }
            if !inside_rows {
                have_top = false;
                continue;
            }
            if !have_top {
                sample_row(corner_span(y), self.surface, self.cells, &mut top);
                have_top = true;
            }
            sample_row(corner_span(y + 1), self.surface, self.cells, &mut bot);
            let pairs_top = top.iter().zip(top.iter().skip(1));
            let pairs_bot = bot.iter().zip(bot.iter().skip(1));
            let corners = pairs_top.zip(pairs_bot);
            let span_row = out_row
                .get_mut(lo * self.stride..hi * self.stride)
                .unwrap_or(&mut []);
            match drow {
                None => {
                    if C::N == 1 && self.stride == 1 {
                        for (px, ((a, b), (c, d))) in span_row.iter_mut().zip(corners) {
                            *px = self.pixel::<PER_PIXEL>(a, b, c, d).0.to_f32()[0];
                        }
                    } else {
                        for (px, ((a, b), (c, d))) in
                            span_row.chunks_exact_mut(self.stride).zip(corners)
                        {
                            self.store(px, self.pixel::<PER_PIXEL>(a, b, c, d).0);
                        }
                    }
                }
                Some((d, src)) => {
                    let dspan = d.get_mut(lo..hi).unwrap_or(&mut []);
                    let targets = span_row.chunks_exact_mut(self.stride).zip(dspan.iter_mut());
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
            let class = a.class();
            return match class {
                Class::Dark | Class::Light => {
                    let (u, v) = centre();
                    (self.radiance::<PER_PIXEL>(class, u, v), Some((u, v)))
                }
                Class::Background | Class::Void => {
                    (self.radiance::<PER_PIXEL>(class, 0.0, 0.0), None)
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
                let class = s.class();
                acc = acc + self.radiance::<PER_PIXEL>(class, s.u, s.v) * 0.25;
                if matches!(class, Class::Dark | Class::Light) {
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
