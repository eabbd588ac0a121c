//! `cargo bench -p obscura --features opencv --bench undistort`: `obscura undistort`'s parts
//! beside OpenCV, in process, one thread each (`cv::setNumThreads(1)`, a one-thread rayon
//! pool), on a 1280×960 grey frame of the default camera (`default_intrinsics(opencv5)`)
//! undistorted into a pinhole with the same K.
//!
//! | case | Obscura | OpenCV |
//! |------|---------|--------|
//! | map build, every pixel | `OutputToSource::source_row` (the core's batch projection, f64) into an f32 map | `initUndistortRectifyMap` (CV_32FC1) |
//! | remap with that map | `remap::remap_exact` reading the map (bilinear, 1/256 px) | `remap` INTER_LINEAR, float maps |
//! | remap, compact map S = 16 | `remap::remap_with_map` (integer) | `remap` INTER_LINEAR, CV_16SC2 maps (`convertMaps`) |
//! | whole undistortion | `undistort::resample` (lens per pixel, bilinear) | `undistort` |
//!
//! Medians over `OBSCURA_BENCH_REPS` (default 7) repetitions, ms; the ratio is OpenCV ÷ Obscura.

use std::time::Instant;

use image::{DynamicImage, GrayImage};
use obscura::calibrate::synthetic::default_intrinsics;
use obscura::scene::SceneCamera;
use obscura::stats::median;
use obscura::undistort::{Interpolation, OutputToSource, Projection, Target, resample};
use obscura_core::Pinhole;
use obscura_core::camera::batch::PointStatus;
use obscura_core::camera::distortion::{AnyDistortion, LensModel};
use obscura_core::linalg::Point2;
use obscura_core::remap::{
    self, CompactMap, Image, ImageMut, SourceMapping, SourceNode, build_compact_map, node_grid,
};
use opencv::core::{Mat, MatTraitConst, Size, no_array};

const W: usize = 1280;
const H: usize = 960;

fn time_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        f();
        t.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    median(&mut t)
}

/// A precomputed per-pixel map read as a mapping (what `cv::remap` gets).
struct DenseMap<'a> {
    width: usize,
    xy: &'a [[f32; 2]],
}

impl SourceMapping<f64> for DenseMap<'_> {
    fn source_pixel(&self, x: f64, y: f64) -> obscura_core::Result<Point2<f64>> {
        let p = self.xy[y as usize * self.width + x as usize];
        Ok(Point2::new(f64::from(p[0]), f64::from(p[1])))
    }
}

fn main() {
    let reps: usize = std::env::var("OBSCURA_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    opencv::core::set_num_threads(1).expect("setNumThreads");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let p = default_intrinsics(LensModel::OpenCv5);
    let pinhole = Pinhole::try_new(p[0], p[1], p[2], p[3], p[4]).expect("K");
    let camera = SceneCamera::new(
        pinhole,
        AnyDistortion::try_new(LensModel::OpenCv5, &p[5..]).expect("D"),
    );
    let target = Target {
        projection: Projection::Pinhole,
        width: W,
        height: H,
        fx: p[0],
        fy: p[1],
        cx: p[2],
        cy: p[3],
    };
    let mapping = OutputToSource {
        camera,
        target,
        row_offset: 0.0,
    };
    let pixels: Vec<u8> = (0..W * H)
        .map(|i| {
            let (x, y) = (i % W, i / W);
            (if ((x / 40) + (y / 40)) % 2 == 0 {
                40
            } else {
                210
            }) as u8
                + ((x + y) % 32) as u8
        })
        .collect();
    let k = Mat::from_slice_2d(&[[p[0], p[4], p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]]).unwrap();
    let d = Mat::from_slice(&p[5..]).unwrap().try_clone().unwrap();
    let src_mat = Mat::new_rows_cols_with_data(H as i32, W as i32, &pixels)
        .unwrap()
        .try_clone()
        .unwrap();
    let size = Size::new(W as i32, H as i32);
    let mut rows = Vec::new();

    // 1. Map build.
    let mut xy = vec![[0f32; 2]; W * H];
    let mut rays = vec![obscura_core::linalg::Point3::origin(); W];
    let mut row = vec![Point2::origin(); W];
    let mut status = vec![PointStatus::Valid; W];
    let ours = time_ms(reps, || {
        for (y, out_row) in xy.chunks_mut(W).enumerate() {
            mapping.source_row(y, &mut rays, &mut row, &mut status);
            for ((v, q), st) in out_row.iter_mut().zip(&row).zip(&status) {
                *v = if *st == PointStatus::Valid {
                    [q.x as f32, q.y as f32]
                } else {
                    [f32::NAN; 2]
                };
            }
        }
        std::hint::black_box(&mut xy);
    });
    let (mut mapx, mut mapy) = (Mat::default(), Mat::default());
    let theirs = time_ms(reps, || {
        opencv::calib3d::init_undistort_rectify_map(
            &k,
            &d,
            &no_array(),
            &k,
            size,
            opencv::core::CV_32FC1,
            &mut mapx,
            &mut mapy,
        )
        .unwrap();
    });
    // The two maps agree (the test suite checks this to 1e-3 px; here a sanity bound).
    let mut worst = 0f64;
    for y in (0..H).step_by(37) {
        for x in (0..W).step_by(41) {
            let u = f64::from(*mapx.at_2d::<f32>(y as i32, x as i32).unwrap());
            let v = f64::from(*mapy.at_2d::<f32>(y as i32, x as i32).unwrap());
            let q = xy[y * W + x];
            worst = worst.max((u - f64::from(q[0])).hypot(v - f64::from(q[1])));
        }
    }
    assert!(worst < 1e-3, "maps differ by {worst} px");
    rows.push(("map build, 1280×960 (f32 map)", ours, theirs));

    // 2. Remap through the precomputed map.
    let image = Image::try_new(&pixels, W as u32, H as u32, W as u32).unwrap();
    let mut out = vec![0u8; W * H];
    let dense = DenseMap { width: W, xy: &xy };
    let ours = time_ms(reps, || {
        let mut dst = ImageMut::try_new(&mut out, W as u32, H as u32, W as u32).unwrap();
        remap::remap_exact(&dense, &image, &mut dst, 0, 0..H as u32).unwrap();
        std::hint::black_box(&mut out);
    });
    let mut dst_mat = Mat::default();
    let theirs = time_ms(reps, || {
        opencv::imgproc::remap(
            &src_mat,
            &mut dst_mat,
            &mapx,
            &mapy,
            opencv::imgproc::INTER_LINEAR,
            opencv::core::BORDER_CONSTANT,
            opencv::core::Scalar::default(),
        )
        .unwrap();
    });
    rows.push(("remap, precomputed float map", ours, theirs));

    // 3. Compact map S = 16 (integer) vs OpenCV's fixed-point maps.
    let (c, r) = node_grid(W as u32, H as u32, 4).unwrap();
    let mut nodes = vec![SourceNode::NONE; (c * r) as usize];
    build_compact_map(&mapping, &mut nodes, W as u32, H as u32, 4).unwrap();
    let map = CompactMap::try_new(&nodes, W as u32, H as u32, 4).unwrap();
    let ours = time_ms(reps, || {
        let mut dst = ImageMut::try_new(&mut out, W as u32, H as u32, W as u32).unwrap();
        remap::remap_with_map(&map, &image, &mut dst, 0, 0..H as u32).unwrap();
        std::hint::black_box(&mut out);
    });
    let (mut m1, mut m2) = (Mat::default(), Mat::default());
    opencv::imgproc::convert_maps(
        &mapx,
        &mapy,
        &mut m1,
        &mut m2,
        opencv::core::CV_16SC2,
        false,
    )
    .unwrap();
    let theirs = time_ms(reps, || {
        opencv::imgproc::remap(
            &src_mat,
            &mut dst_mat,
            &m1,
            &m2,
            opencv::imgproc::INTER_LINEAR,
            opencv::core::BORDER_CONSTANT,
            opencv::core::Scalar::default(),
        )
        .unwrap();
    });
    rows.push(("remap, compact map S=16 vs CV_16SC2 maps", ours, theirs));

    // 4. The whole undistortion of a frame.
    let dynamic =
        DynamicImage::ImageLuma8(GrayImage::from_raw(W as u32, H as u32, pixels.clone()).unwrap());
    let ours = time_ms(reps, || {
        pool.install(|| {
            let _ = resample(&dynamic, &mapping, Interpolation::Bilinear).unwrap();
        });
    });
    let theirs = time_ms(reps, || {
        opencv::calib3d::undistort(&src_mat, &mut dst_mat, &k, &d, &k).unwrap();
    });
    rows.push((
        "whole undistortion (lens per pixel vs cv::undistort)",
        ours,
        theirs,
    ));

    println!("| case | Obscura (ms) | OpenCV (ms) | OpenCV ÷ Obscura |");
    println!("|---|---:|---:|---:|");
    for (case, o, t) in rows {
        println!("| {case} | {o:.2} | {t:.2} | {:.2}× |", t / o);
    }
}
