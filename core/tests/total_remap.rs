//! Totality of `remap`: frame views, fixed-point positions, the sampler, the compact map and
//! both remap paths on adversarial input — arbitrary sizes, strides, buffer lengths, steps
//! (valid and not), row ranges, coordinates, and mappings that return arbitrary f64 bit
//! patterns (NaN, ±∞, huge) or errors.
//!
//! Contract: no call panics; bad sizes are `InvalidParameter`/`LengthMismatch` (a map build
//! with a wrong buffer writes nothing); every remap accounts for each pixel of the rows it was
//! given (`sampled + filled`), and a filled pixel holds the fill value; a 2×2 block read equals
//! its four single reads; a position is stored iff it is finite and within
//! `fixed::MAX_ABS_PX`, and reads back within 1/512 px; blending four equal taps gives the tap.
//!
//! Entry points (properties in parentheses):
//!
//! - views (`views_are_total`): `Image::try_new`, `Image::width`, `Image::height`,
//!   `Image::get`, `Image::block`, `ImageMut::try_new`, `ImageMut::width`, `ImageMut::height`,
//!   `ImageMut::set`.
//! - positions and sampling (`positions_and_sampling_are_total`): `fixed::from_real`,
//!   `fixed::to_px`, `sample::bilinear`, `Sample::blend`, `u8::blend`, `u16::blend`,
//!   `Rgb565::blend`.
//! - maps and remaps (`remaps_are_total`): `compact_map::node_grid`,
//!   `compact_map::build_compact_map`, `compact_map::compact_map_error`, `CompactMap::try_new`,
//!   `CompactMap::width`, `CompactMap::height`, `CompactMap::step_log2`, `CompactMap::nodes`,
//!   `CompactMap::for_each_source`, `SourceNode::is_some`, `SourceMapping::source_pixel`,
//!   `remap::remap_exact`, `remap::remap_with_map`.
//! - undistortion mapping (`undistort_mapping_is_total`): `Undistort::new`,
//!   `Undistort::source_pixel`.

use obscura_core::camera::model::Camera;
use obscura_core::linalg::Point2;
use obscura_core::remap::{
    self, CompactMap, Image, ImageMut, Rgb565, Sample, SourceMapping, SourceNode, Undistort,
    build_compact_map, compact_map_error, fixed, node_grid, sample,
};
use obscura_core::{Error, OpenCv5, Pinhole};
use proptest::prelude::*;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        -100.0f64..100.0,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300),
    ]
}

/// A mapping from a table of arbitrary answers, indexed by the pixel.
struct Arbitrary(Vec<Option<(f64, f64)>>);

impl SourceMapping<f64> for Arbitrary {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        let k = (x.abs() as usize)
            .wrapping_mul(31)
            .wrapping_add(y.abs() as usize)
            % self.0.len().max(1);
        match self.0.get(k).copied().flatten() {
            Some((u, v)) => Ok(Point2::new(u, v)),
            None => Err(Error::OutsideValidRegion),
        }
    }
}

fn check_remaps<P: Sample + PartialEq + std::fmt::Debug>(
    src: &[P],
    (w, h): (u32, u32),
    mapping: &Arbitrary,
    k: u32,
    rows: std::ops::Range<u32>,
    fill: P,
) {
    let image = Image::try_new(src, w, h, w).unwrap();
    let n_rows = rows.end.min(h).saturating_sub(rows.start);
    let mut out = vec![fill; (w * h) as usize];
    let mut dst = ImageMut::try_new(&mut out, w, h, w).unwrap();
    let s = remap::remap_exact(mapping, &image, &mut dst, fill, rows.clone()).unwrap();
    assert_eq!(s.sampled + s.filled, n_rows * w);
    if let Some((c, r)) = node_grid(w, h, k) {
        let mut nodes = vec![SourceNode::NONE; (c * r) as usize];
        let missing = build_compact_map(mapping, &mut nodes, w, h, k).unwrap();
        assert_eq!(
            missing as usize,
            nodes.iter().filter(|n| !n.is_some()).count()
        );
        let map = CompactMap::try_new(&nodes, w, h, k).unwrap();
        assert_eq!(
            (
                map.width(),
                map.height(),
                map.step_log2(),
                map.nodes().len()
            ),
            (w, h, k, nodes.len())
        );
        let mut count = 0;
        map.for_each_source(rows.clone(), |x, y, _| {
            assert!(x < w && y < h);
            count += 1;
        });
        assert_eq!(count, n_rows * w);
        let s = remap::remap_with_map(&map, &image, &mut dst, fill, rows).unwrap();
        assert_eq!(s.sampled + s.filled, n_rows * w);
        let e = compact_map_error(&map, mapping);
        assert!(e.compared + e.disagreeing <= w * h);
        assert!(!(e.max_px < 0.0) && !(e.rms_px < 0.0));
        // A map for another size is refused.
        let mut other = vec![fill; ((w + 1) * h) as usize];
        let mut wrong = ImageMut::try_new(&mut other, w + 1, h, w + 1).unwrap();
        assert_eq!(
            remap::remap_with_map(&map, &image, &mut wrong, fill, 0..h).unwrap_err(),
            Error::LengthMismatch
        );
        // A wrong node buffer writes nothing.
        let mut short = vec![SourceNode { u: 7, v: 7 }; nodes.len() + 1];
        assert!(build_compact_map(mapping, &mut short, w, h, k).is_err());
        assert!(short.iter().all(|n| *n == SourceNode { u: 7, v: 7 }));
    } else {
        assert!(!(1..=6).contains(&k));
        let mut nodes = vec![SourceNode::NONE; 4];
        assert!(build_compact_map(mapping, &mut nodes, w, h, k).is_err());
        assert_eq!(
            CompactMap::try_new(&nodes, w, h, k).unwrap_err(),
            Error::InvalidParameter
        );
    }
}

proptest! {
    #[test]
    fn views_are_total(w in 0u32..20, h in 0u32..20, stride in 0u32..30, len in 0usize..700,
                       x in any::<i32>(), y in any::<i32>(), sx in -3i32..25, sy in -3i32..25) {
        let data: Vec<u8> = (0..len).map(|i| i as u8).collect();
        match Image::try_new(&data, w, h, stride) {
            Ok(img) => {
                prop_assert_eq!((img.width(), img.height()), (w, h));
                for (px, py) in [(x, y), (sx, sy)] {
                    let get = img.get(px, py);
                    prop_assert_eq!(get.is_some(), px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h);
                    if let Some(b) = img.block(px, py) {
                        prop_assert_eq!(
                            [Some(b[0]), Some(b[1]), Some(b[2]), Some(b[3])],
                            [img.get(px, py), img.get(px + 1, py), img.get(px, py + 1), img.get(px + 1, py + 1)]
                        );
                    }
                }
            }
            Err(e) => prop_assert!(e == Error::InvalidParameter || e == Error::LengthMismatch),
        }
        let mut buf = vec![0u8; len];
        if let Ok(mut img) = ImageMut::try_new(&mut buf, w, h, stride) {
            prop_assert_eq!((img.width(), img.height()), (w, h));
            img.set(x as u32, y as u32, 9);
            img.set(sx as u32, sy as u32, 9);
        }
    }

    #[test]
    fn positions_and_sampling_are_total(u in any_f64(), v32 in any::<u32>(), qu in any::<i32>(), qv in any::<i32>(),
                                        a in 0u32..256, b in 0u32..256, g in any::<u8>(), g16 in any::<u16>(), c in any::<u16>()) {
        match fixed::from_real(u) {
            Some(q) => {
                prop_assert!(u.is_finite() && u.abs() <= fixed::MAX_ABS_PX + 1.0);
                prop_assert!((fixed::to_px(q) - u).abs() <= 1.0 / 512.0 + 1e-9);
            }
            None => prop_assert!(!u.is_finite() || u.abs() > fixed::MAX_ABS_PX - 1.0),
        }
        let _ = fixed::from_real(f32::from_bits(v32));
        prop_assert_eq!(u8::blend([g; 4], a, b), g);
        prop_assert_eq!(u16::blend([g16; 4], a, b), g16);
        prop_assert_eq!(Rgb565::blend([Rgb565(c); 4], a, b), Rgb565(c));
        prop_assert_eq!(<[u8; 3]>::blend([[g, 1, 2]; 4], a, b), [g, 1, 2]);
        let data: Vec<u8> = (0..12).collect();
        let img = Image::try_new(&data, 4, 3, 4).unwrap();
        let r = sample::bilinear(&img, qu, qv, 0);
        let (i, j) = (qu >> 8, qv >> 8);
        let inside = |x: i32, y: i32| (0..4).contains(&x) && (0..3).contains(&y);
        let any_inside = inside(i, j) || inside(i.saturating_add(1), j) || inside(i, j.saturating_add(1))
            || inside(i.saturating_add(1), j.saturating_add(1));
        prop_assert_eq!(r.is_some(), any_inside);
    }

    #[test]
    fn remaps_are_total(w in 1u32..24, h in 1u32..24, k in 0u32..8, r0 in 0u32..30, r1 in 0u32..30,
                        answers in prop::collection::vec(prop::option::of((any_f64(), any_f64())), 1..40)) {
        let mapping = Arbitrary(answers);
        let grey: Vec<u8> = (0..w * h).map(|i| (i * 7) as u8).collect();
        check_remaps(&grey, (w, h), &mapping, k, r0..r1, 3u8);
        let deep: Vec<u16> = (0..w * h).map(|i| (i * 977) as u16).collect();
        check_remaps(&deep, (w, h), &mapping, k, 0..h, 5u16);
        let rgb: Vec<Rgb565> = (0..w * h).map(|i| Rgb565((i * 1231) as u16)).collect();
        check_remaps(&rgb, (w, h), &mapping, k, 0..r1, Rgb565(1));
        let colour: Vec<[u8; 3]> = (0..w * h).map(|i| [i as u8, 2, 3]).collect();
        check_remaps(&colour, (w, h), &mapping, k, r0..h, [0u8; 3]);
        // A filled pixel holds the fill value: a mapping with no source anywhere.
        let none = Arbitrary(vec![None]);
        let img = Image::try_new(&grey, w, h, w).unwrap();
        let mut out = vec![0u8; grey.len()];
        let s = remap::remap_exact(&none, &img, &mut ImageMut::try_new(&mut out, w, h, w).unwrap(), 77, 0..h).unwrap();
        prop_assert_eq!(s.filled, w * h);
        prop_assert!(out.iter().all(|&p| p == 77));
    }

    #[test]
    fn undistort_mapping_is_total(x in any_f64(), y in any_f64(), k1 in -1.0f64..1.0, f in 1.0f64..2000.0) {
        let k = Pinhole::try_new(f, f, 320.0, 240.0, 0.0).unwrap();
        if let Ok(d) = OpenCv5::try_new([k1, 0.05, 1e-3, -1e-3, 0.0]) {
            let m = Undistort::new(Camera::new(k, d), k);
            if let Ok(p) = m.source_pixel(x, y) {
                prop_assert!(p.x.is_finite() && p.y.is_finite());
            }
            let m32 = Undistort::new(
                Camera::new(
                    Pinhole::try_new(f as f32, f as f32, 320.0, 240.0, 0.0).unwrap(),
                    OpenCv5::try_new([k1 as f32, 0.05, 1e-3, -1e-3, 0.0]).unwrap(),
                ),
                Pinhole::try_new(f as f32, f as f32, 320.0, 240.0, 0.0).unwrap(),
            );
            let _ = m32.source_pixel(x as f32, y as f32);
        }
    }
}
