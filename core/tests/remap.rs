//! The frame remap (`obscura_core::remap`): the exact path and the compact map against
//! analytic mappings and against each other, both pixel types, every error path.

use obscura_core::camera::model::Camera;
use obscura_core::linalg::Point2;
use obscura_core::remap::{
    self, CompactMap, Image, ImageMut, MapError, Rgb565, SourceMapping, SourceNode, Undistort,
    build_compact_map, compact_map_error, node_grid,
};
use obscura_core::{Error, OpenCv5, Pinhole};

/// An affine mapping (u, v) = (a·x + b·y + c, d·x + e·y + f): bilinear interpolation of it is
/// exact, so the compact map may differ from it only by the fixed-point roundings.
struct Affine([f64; 6]);

impl SourceMapping<f64> for Affine {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        let [a, b, c, d, e, f] = self.0;
        Ok(Point2::new(a * x + b * y + c, d * x + e * y + f))
    }
}

/// A mapping that has no source on the right half and NaN / huge values on some pixels.
struct Hostile;

impl SourceMapping<f64> for Hostile {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        if x >= 40.0 {
            return Err(Error::OutsideValidRegion);
        }
        Ok(match (x as u32) % 3 {
            0 => Point2::new(f64::NAN, y),
            1 => Point2::new(1e300, y),
            _ => Point2::new(x, y),
        })
    }
}

/// A grey test frame: a ramp of slope ≤ 1 grey level per px along x and y (no wrap), so a
/// position error of e px changes a sampled value by at most 2e (+1 for each rounding).
fn ramp(w: u32, h: u32) -> Vec<u8> {
    let scale = 255.0 / f64::from((w + h).max(2) - 2).max(1.0).max(255.0);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (f64::from(x + y) * scale).round() as u8))
        .collect()
}

/// The demo-like barrel camera at QVGA and its pinhole.
fn qvga_camera() -> (Camera<f64, OpenCv5<f64>>, Pinhole<f64>) {
    let k = Pinhole::try_new(260.0, 261.0, 159.5, 119.5, 0.0).unwrap();
    let d = OpenCv5::try_new([-0.25, 0.08, 1e-3, -5e-4, -0.01]).unwrap();
    (Camera::new(k, d), k)
}

fn map_for<M: SourceMapping<f64>>(m: &M, w: u32, h: u32, k: u32) -> Vec<SourceNode> {
    let (c, r) = node_grid(w, h, k).unwrap();
    let mut nodes = vec![SourceNode::NONE; (c * r) as usize];
    build_compact_map(m, &mut nodes, w, h, k).unwrap();
    nodes
}

#[test]
fn identity_remap_copies_the_frame_on_both_paths() {
    let (w, h) = (37, 23);
    let src = ramp(w, h);
    let image = Image::try_new(&src, w, h, w).unwrap();
    let id = Affine([1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut out = vec![0u8; src.len()];
    let stats = remap::remap_exact(
        &id,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        0,
        0..u32::MAX,
    )
    .unwrap();
    assert_eq!(out, src);
    assert_eq!((stats.sampled, stats.filled), (w * h, 0));
    for k in 1..=6 {
        let nodes = map_for(&id, w, h, k);
        let map = CompactMap::try_new(&nodes, w, h, k).unwrap();
        let mut out = vec![0u8; src.len()];
        remap::remap_with_map(
            &map,
            &image,
            &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
            0,
            0..u32::MAX,
        )
        .unwrap();
        assert_eq!(out, src, "step 2^{k}");
    }
}

#[test]
fn compact_map_of_an_affine_mapping_is_exact_to_the_fixed_point_rounding() {
    let m = Affine([0.9, 0.05, 3.25, -0.04, 1.1, -2.5]);
    for (w, h) in [(321, 7), (1, 1), (1, 50), (64, 64), (65, 65)] {
        for k in 1..=6 {
            let nodes = map_for(&m, w, h, k);
            let map = CompactMap::try_new(&nodes, w, h, k).unwrap();
            let e = compact_map_error(&map, &m);
            assert_eq!(e.compared, w * h);
            assert_eq!(e.disagreeing, 0);
            // Node rounding (1/512 px per axis) plus two interpolation roundings (1/512 each).
            let bound = 3.0 * std::f64::consts::SQRT_2 / 512.0;
            assert!(e.max_px <= bound, "{w}x{h} step 2^{k}: {} px", e.max_px);
        }
    }
}

#[test]
fn sub_pixel_shift_interpolates_a_ramp_bilinearly() {
    // A horizontal ramp 2x: shifting by 0.25 px reads 2·(x + 0.25) = 2x + 0.5, rounded.
    let (w, h) = (32, 4);
    let src: Vec<u8> = (0..h).flat_map(|_| (0..w).map(|x| (x * 2) as u8)).collect();
    let image = Image::try_new(&src, w, h, w).unwrap();
    let shift = Affine([1.0, 0.0, 0.25, 0.0, 1.0, 0.0]);
    let mut out = vec![0u8; src.len()];
    remap::remap_exact(
        &shift,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        0,
        0..u32::MAX,
    )
    .unwrap();
    for x in 0..w - 1 {
        // (2x·0.75 + (2x + 2)·0.25) = 2x + 0.5 → rounds half up to 2x + 1.
        assert_eq!(out[x as usize], (2 * x + 1) as u8, "x = {x}");
    }
    // The last column's right tap is outside: it takes the fill (0): 2x·0.75 = 1.5x.
    let last = (w - 1) as usize;
    assert_eq!(out[last], ((2.0 * last as f64 * 0.75) + 0.5).floor() as u8);
}

#[test]
fn rgb565_channels_are_blended_separately() {
    let (w, h) = (2, 1);
    let red = Rgb565(0x1f << 11);
    let green = Rgb565(0x3f << 5);
    let src = [red, green];
    let image = Image::try_new(&src, w, h, w).unwrap();
    let half = Affine([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]);
    let mut out = [Rgb565(0); 2];
    remap::remap_exact(
        &half,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        Rgb565(0),
        0..u32::MAX,
    )
    .unwrap();
    // Half of 31 is 15.5 → 16; half of 63 is 31.5 → 32; blue stays 0.
    assert_eq!(out[0].0 >> 11, 16);
    assert_eq!((out[0].0 >> 5) & 0x3f, 32);
    assert_eq!(out[0].0 & 0x1f, 0);
    // Grey stays grey (a white/black edge: every channel at the same fraction of its range).
    let white = Rgb565(0xffff);
    let src = [white, white];
    let image = Image::try_new(&src, w, h, w).unwrap();
    remap::remap_exact(
        &half,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        Rgb565(0),
        0..u32::MAX,
    )
    .unwrap();
    assert_eq!(out[0], white);
}

#[test]
fn undistortion_map_error_shrinks_with_the_step_and_the_paths_agree() {
    let (cam, k) = qvga_camera();
    let mapping = Undistort::new(cam, k);
    let (w, h) = (320, 240);
    let src = ramp(w, h);
    let image = Image::try_new(&src, w, h, w).unwrap();
    let mut exact = vec![0u8; src.len()];
    remap::remap_exact(
        &mapping,
        &image,
        &mut ImageMut::try_new(&mut exact, w, h, w).unwrap(),
        0,
        0..u32::MAX,
    )
    .unwrap();
    let mut worst = Vec::new();
    for k in 2..=6 {
        let nodes = map_for(&mapping, w, h, k);
        let map = CompactMap::try_new(&nodes, w, h, k).unwrap();
        let e = compact_map_error(&map, &mapping);
        assert_eq!(e.compared + e.disagreeing, w * h);
        worst.push(e.max_px);
        let mut out = vec![0u8; src.len()];
        remap::remap_with_map(
            &map,
            &image,
            &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
            0,
            0..u32::MAX,
        )
        .unwrap();
        // A ramp of slope ≤ 2 grey levels per px: a position error e changes a value by ≤ 2e
        // (+1 for the rounding of each).
        let max_diff = out
            .iter()
            .zip(&exact)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap();
        assert!(
            f64::from(max_diff) <= 2.0 * e.max_px + 2.0,
            "step 2^{k}: {max_diff} vs {}",
            e.max_px
        );
    }
    // Bilinear interpolation error grows as S²: ≈ 4× per doubling of the step once it
    // dominates the fixed-point roundings (≤ 0.008 px), at least 2× below that.
    for (k, pair) in (2..).zip(worst.windows(2)) {
        let least = if pair[0] > 0.02 { 3.5 } else { 2.0 };
        assert!(pair[1] > least * pair[0], "2^{k} → 2^{}: {worst:?}", k + 1);
    }
    // Step 4 is within 1/50 px of the exact mapping (the roundings contribute ≤ 0.008).
    assert!(worst[0] < 0.02, "step 4: {} px", worst[0]);
}

#[test]
fn pixels_without_a_source_are_filled_and_nothing_panics() {
    let (w, h) = (80, 10);
    let src = ramp(w, h);
    let image = Image::try_new(&src, w, h, w).unwrap();
    let mut out = vec![7u8; src.len()];
    let stats = remap::remap_exact(
        &Hostile,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        200,
        0..u32::MAX,
    )
    .unwrap();
    assert_eq!(stats.sampled + stats.filled, w * h);
    for y in 0..h {
        for x in 0..w {
            let v = out[(y * w + x) as usize];
            if x >= 40 || x % 3 != 2 {
                assert_eq!(v, 200, "({x}, {y})");
            } else {
                assert_eq!(v, src[(y * w + x) as usize]);
            }
        }
    }
    let nodes = map_for(&Hostile, w, h, 2);
    assert!(nodes.iter().any(|n| !n.is_some()));
    let map = CompactMap::try_new(&nodes, w, h, 2).unwrap();
    let stats = remap::remap_with_map(
        &map,
        &image,
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        200,
        0..u32::MAX,
    )
    .unwrap();
    assert_eq!(stats.sampled + stats.filled, w * h);
    assert!(out[(w - 1) as usize] == 200);
}

#[test]
fn bad_buffers_grids_and_maps_are_refused() {
    let buf = [0u8; 100];
    assert_eq!(
        Image::try_new(&buf, 10, 11, 10).unwrap_err(),
        Error::LengthMismatch
    );
    assert_eq!(
        Image::try_new(&buf, 0, 1, 1).unwrap_err(),
        Error::InvalidParameter
    );
    assert_eq!(
        Image::try_new(&buf, 10, 2, 9).unwrap_err(),
        Error::InvalidParameter
    );
    assert_eq!(
        Image::try_new(&buf, u32::MAX, u32::MAX, u32::MAX).unwrap_err(),
        Error::LengthMismatch
    );
    // A stride wider than the width: the last row needs only `width` pixels.
    assert!(Image::try_new(&buf, 10, 5, 22).is_ok());
    assert_eq!(node_grid(10, 10, 0), None);
    assert_eq!(node_grid(10, 10, 7), None);
    assert_eq!(node_grid(0, 10, 3), None);
    assert_eq!(node_grid(320, 240, 4), Some((21, 16)));
    assert_eq!(node_grid(321, 241, 4), Some((21, 16)));
    assert_eq!(node_grid(322, 242, 4), Some((22, 17)));
    let id = Affine([1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut nodes = [SourceNode::NONE; 10];
    assert_eq!(
        build_compact_map(&id, &mut nodes, 320, 240, 4),
        Err(MapError::WrongNodeCount { needed: 336 })
    );
    assert!(
        nodes.iter().all(|n| *n == SourceNode::NONE),
        "nothing written"
    );
    assert_eq!(
        build_compact_map(&id, &mut nodes, 320, 240, 9),
        Err(MapError::InvalidGrid)
    );
    assert_eq!(
        CompactMap::try_new(&nodes, 320, 240, 4).unwrap_err(),
        Error::LengthMismatch
    );
    // A map for another output size.
    let nodes = map_for(&id, 10, 10, 2);
    let map = CompactMap::try_new(&nodes, 10, 10, 2).unwrap();
    let src = ramp(10, 10);
    let image = Image::try_new(&src, 10, 10, 10).unwrap();
    let mut out = vec![0u8; 110];
    let mut dst = ImageMut::try_new(&mut out, 10, 11, 10).unwrap();
    assert_eq!(
        remap::remap_with_map(&map, &image, &mut dst, 0, 0..u32::MAX).unwrap_err(),
        Error::LengthMismatch
    );
}

#[test]
fn a_frame_done_in_strips_equals_the_frame_done_at_once() {
    let (cam, k) = qvga_camera();
    let mapping = Undistort::new(cam, k);
    let (w, h) = (320, 240);
    let src = ramp(w, h);
    let image = Image::try_new(&src, w, h, w).unwrap();
    let nodes = map_for(&mapping, w, h, 4);
    let map = CompactMap::try_new(&nodes, w, h, 4).unwrap();
    let mut whole = vec![0u8; src.len()];
    let mut strips = vec![0u8; src.len()];
    let mut dst = ImageMut::try_new(&mut whole, w, h, w).unwrap();
    remap::remap_with_map(&map, &image, &mut dst, 0, 0..h).unwrap();
    let mut dst = ImageMut::try_new(&mut strips, w, h, w).unwrap();
    let mut total = 0;
    // Strips of any size, the last one beyond the frame (clamped).
    for rows in [0..7, 7..100, 100..999] {
        let s = remap::remap_with_map(&map, &image, &mut dst, 0, rows).unwrap();
        total += s.sampled + s.filled;
    }
    assert_eq!(strips, whole);
    assert_eq!(total, w * h);
    let mut exact_whole = vec![0u8; src.len()];
    let mut exact_strips = vec![0u8; src.len()];
    remap::remap_exact(
        &mapping,
        &image,
        &mut ImageMut::try_new(&mut exact_whole, w, h, w).unwrap(),
        0,
        0..h,
    )
    .unwrap();
    let mut dst = ImageMut::try_new(&mut exact_strips, w, h, w).unwrap();
    for r in [0..13, 13..200, 200..240] {
        remap::remap_exact(&mapping, &image, &mut dst, 0, r).unwrap();
    }
    assert_eq!(exact_strips, exact_whole);
}

#[test]
fn sixteen_bit_and_multichannel_pixels_blend_per_channel() {
    let half = Affine([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]);
    let (w, h) = (2, 1);
    let src = [0u16, u16::MAX];
    let mut out = [0u16; 2];
    remap::remap_exact(
        &half,
        &Image::try_new(&src, w, h, w).unwrap(),
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        0,
        0..1,
    )
    .unwrap();
    // (0 + 65535) / 2 = 32767.5 → 32768; and full weight of the maximum does not overflow.
    assert_eq!(out[0], 32768);
    let full = Affine([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    remap::remap_exact(
        &full,
        &Image::try_new(&src, w, h, w).unwrap(),
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        0,
        0..1,
    )
    .unwrap();
    assert_eq!(out[0], u16::MAX);
    let rgb = [[10u8, 200, 0], [20, 100, 255]];
    let mut out = [[0u8; 3]; 2];
    remap::remap_exact(
        &half,
        &Image::try_new(&rgb, w, h, w).unwrap(),
        &mut ImageMut::try_new(&mut out, w, h, w).unwrap(),
        [0; 3],
        0..1,
    )
    .unwrap();
    assert_eq!(out[0], [15, 150, 128]);
}
