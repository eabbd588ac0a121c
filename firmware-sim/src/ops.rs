//! The hot operations whose cost the firmware measures, each with its input set, defined once.
//!
//! [`visit_all`] walks every operation for one scalar type and hands a [`Visitor`] the
//! operation's name, the unit its error is measured in, its inputs and the operation itself.
//! On the chip the visitor is the instruction counter ([`crate::cost`]); on the host it is the
//! error meter (the host-only module `errors`), which runs the same operations on the same inputs in `f64` and in
//! each f32 backend and reports the worst difference. So the cost table puts instructions and
//! error side by side for exactly the same work.
//!
//! **Inputs.** Every input is defined as an f64 literal and rounded to the nearest f32 (see
//! [`input`]); every backend, `f64` included, computes from those identical values. Inputs
//! that are rotations or poses are built from one f32 matrix (`Rotation3::<f32>::exp`) without
//! re-projection ([`Rotation3::from_matrix_unchecked`]). The errors therefore measure the backend's
//! arithmetic and transcendental functions only, not the quantisation of the inputs.

use core::fmt::Write;

use crate::cost::{Meter, report};
use obscura_core::camera::model::Camera;
use obscura_core::linalg::{Matrix3, Point2, Point3, Vector2, Vector3, try_inverse};
use obscura_core::shading::{Light, PhongMaterial, PhongModel, Rgb};
use obscura_core::{
    Distortion, Homography2, KannalaBrandt4, Line2, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole,
    Real, Rigid2, Rigid3, Rotation2, Rotation3, Transform2, UndistortOptions, fit,
};

/// How an operation's error against the f64 reference is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorUnit {
    /// Pixels: the largest Euclidean distance between corresponding image points (the
    /// outputs are (u, v) pairs; undistortion outputs are scaled by the focal length).
    Px,
    /// Radians: the largest absolute difference of angle-valued outputs.
    Rad,
    /// Absolute, in the units of the output (metres for points; rotation-matrix entries, which
    /// for small errors are radians).
    Abs,
    /// Relative: the largest absolute difference over the largest magnitude of the reference
    /// output of the same call.
    Rel,
}

impl ErrorUnit {
    /// The unit as written in the tables.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Px => "px",
            Self::Rad => "rad",
            Self::Abs => "abs",
            Self::Rel => "rel",
        }
    }
}

/// The outputs of one call, flattened to f64 for the error comparison (`None`: the call
/// returned an error).
pub type Flat = heapless::Vec<f64, 12>;

/// Receives the operations of [`visit_all`].
pub trait Visitor {
    /// One operation: `run` applied to each of `inputs` (the same values for every scalar),
    /// and `flat`, which turns a result into the numbers its error is measured on.
    fn visit<I: Copy, R>(
        &mut self,
        op: &'static str,
        unit: ErrorUnit,
        inputs: &[I],
        run: impl Fn(I) -> R,
        flat: impl Fn(&R) -> Option<Flat>,
    );
}

/// The f32 value nearest `x`, as an `S`: the common input value of every backend.
///
/// The value is opaque to the optimiser (`black_box`), so no operation is specialised for its
/// constant inputs or parameters: the instruction counts are those of the general code, and
/// the no-panic proof (`nopanic`) covers every input value, not just these.
#[inline]
#[must_use]
pub fn input<S: Real>(x: f64) -> S {
    // `as f32` rounds to nearest; f32 → f64 is exact, and so is the conversion to any S with
    // at least 24 significand bits.
    core::hint::black_box(S::from_f64(f64::from(x as f32)))
}

fn flat(xs: &[f64]) -> Option<Flat> {
    Flat::from_slice(xs).ok()
}

fn flat_point2<S: Real>(p: &Point2<S>) -> Option<Flat> {
    flat(&[p.x.to_f64(), p.y.to_f64()])
}

fn flat_point3<S: Real>(p: &Point3<S>) -> Option<Flat> {
    flat(&[p.x.to_f64(), p.y.to_f64(), p.z.to_f64()])
}

fn flat_matrix3<S: Real>(m: &Matrix3<S>) -> Option<Flat> {
    let mut out = Flat::new();
    for v in m.iter() {
        out.push(v.to_f64()).ok()?;
    }
    Some(out)
}

fn flat_rigid3<S: Real>(t: &Rigid3<S>) -> Option<Flat> {
    let mut out = flat_matrix3(t.rotation.matrix())?;
    for v in t.translation.iter() {
        out.push(v.to_f64()).ok()?;
    }
    Some(out)
}

/// Visits every operation for the scalar `S`.
pub fn visit_all<S: Real, V: Visitor>(v: &mut V) {
    elementary::<S, V>(v);
    geometry_2d::<S, V>(v);
    geometry_3d::<S, V>(v);
    cameras::<S, V>(v);
    shading::<S, V>(v);
    fits::<S, V>(v);
}

/// Scalar inputs in [0.1, 3): arguments for the elementary functions.
pub const SCALARS: [f64; 8] = [0.1, 0.37, 0.5, 0.93, 1.2, 1.7, 2.4, 2.9];

fn elementary<S: Real, V: Visitor>(v: &mut V) {
    let xs: [S; 8] = SCALARS.map(input::<S>);
    let one = |x: &S| flat(&[x.to_f64()]);
    v.visit("sqrt", ErrorUnit::Rel, &xs, |x: S| x.sqrt(), one);
    v.visit(
        "sin_cos",
        ErrorUnit::Abs,
        &xs,
        |x: S| x.sin_cos(),
        |(s, c): &(S, S)| flat(&[s.to_f64(), c.to_f64()]),
    );
    v.visit(
        "atan2",
        ErrorUnit::Rad,
        &xs,
        |x: S| x.atan2(S::ONE - x),
        one,
    );
    v.visit("hypot", ErrorUnit::Rel, &xs, |x: S| x.hypot(S::TWO), one);
    let ms: [Matrix3<S>; 2] = [
        [2.0, 0.5, 0.1, -0.3, 1.5, 0.2, 0.05, -0.4, 1.0],
        [1.0, 0.2, 0.0, 0.1, 3.0, 0.7, 0.0, 0.3, 0.5],
    ]
    .map(|m| Matrix3::from_row_slice(&m.map(input::<S>)));
    v.visit(
        "matrix3_inverse",
        ErrorUnit::Rel,
        &ms,
        |m| try_inverse(&m),
        |r| r.as_ref().ok().and_then(flat_matrix3),
    );
}

/// The mild homography of the board (row-major).
const BOARD_H: [[f64; 3]; 3] = [
    [1.9, 0.12, 310.0],
    [-0.08, 2.05, 205.0],
    [1.2e-4, -0.9e-4, 1.0],
];

/// A 9×6 board of 30 mm squares seen through [`BOARD_H`]: the DLT's input.
fn board<S: Real>() -> ([Point2<S>; 54], [Point2<S>; 54]) {
    let h = BOARD_H;
    let mut src = [Point2::new(S::ZERO, S::ZERO); 54];
    let mut dst = src;
    for (k, (s, d)) in src.iter_mut().zip(dst.iter_mut()).enumerate() {
        let (x, y) = (30.0 * (k % 9) as f64, 30.0 * (k / 9) as f64);
        let w = h[2][0] * x + h[2][1] * y + h[2][2];
        *s = Point2::new(input(x), input(y));
        *d = Point2::new(
            input((h[0][0] * x + h[0][1] * y + h[0][2]) / w),
            input((h[1][0] * x + h[1][1] * y + h[1][2]) / w),
        );
    }
    (src, dst)
}

/// Points of the 2D transform inputs.
fn points_2d<S: Real>() -> [Point2<S>; 4] {
    [(0.1, 2.0), (-3.0, 0.5), (7.0, -1.0), (0.0, 4.5)].map(|(x, y)| Point2::new(input(x), input(y)))
}

fn geometry_2d<S: Real, V: Visitor>(v: &mut V) {
    let lines: [(Line2<S>, Line2<S>); 2] = [
        ((0.955, 0.2955, -2.0), (0.9553, 0.2956, -2.5)),
        ((1.0, -2.0, 3.0), (0.5, 1.5, -1.0)),
    ]
    .map(|(l, m)| {
        (
            Line2::new(input(l.0), input(l.1), input(l.2)),
            Line2::new(input(m.0), input(m.1), input(m.2)),
        )
    });
    let homog = |r: &obscura_core::Result<obscura_core::Homog2<S>>| {
        r.as_ref().ok().and_then(|h| {
            flat(&[
                h.coords.x.to_f64(),
                h.coords.y.to_f64(),
                h.coords.z.to_f64(),
            ])
        })
    };
    v.visit(
        "line2_meet",
        ErrorUnit::Rel,
        &lines,
        |(l, m)| l.meet(&m),
        homog,
    );
    v.visit(
        "line2_meet_plain",
        ErrorUnit::Rel,
        &lines,
        |(l, m)| l.meet_plain(&m),
        homog,
    );
    let rigid = Rigid2::new(
        Rotation2::from_angle(input(0.3)),
        Vector2::new(input(1.5), input(-2.0)),
    );
    let pts = points_2d::<S>();
    v.visit(
        "rigid2_transform_point",
        ErrorUnit::Abs,
        &pts,
        |p| rigid.transform_point(&p),
        flat_point2,
    );
    v.visit(
        "rigid2_compose",
        ErrorUnit::Abs,
        &[rigid],
        |r| r.compose(&rigid),
        |r| flat_matrix3(&r.matrix()),
    );
    // The board's homography (the one `board` generates its points with), rounded to f32:
    // the same matrix for every backend.
    let h = BOARD_H.map(|row| row.map(input::<S>));
    let Ok(h) = Homography2::<S>::try_from_matrix(&Matrix3::from_fn(|i, j| h[i][j])) else {
        return;
    };
    v.visit(
        "homography2_apply_point",
        ErrorUnit::Px,
        &pts,
        |p| h.try_apply_point(&p),
        |r| r.as_ref().ok().and_then(flat_point2),
    );
    // Compared by its action (the images of the input points): a homography's matrix is
    // defined up to scale.
    v.visit(
        "homography2_compose",
        ErrorUnit::Px,
        &[h],
        |g| g.compose(&h),
        move |r| {
            let mut out = Flat::new();
            for p in &pts {
                let q = r.try_apply_point(p).ok()?;
                out.push(q.x.to_f64()).ok()?;
                out.push(q.y.to_f64()).ok()?;
            }
            Some(out)
        },
    );
}

/// Rotation vectors from tiny to near π: the inputs of exp, and (through an f32 exp) of log
/// and the poses.
const RVECS: [[f64; 3]; 8] = [
    [1e-4, -2e-4, 5e-5],
    [0.1, -0.05, 0.02],
    [0.3, 0.2, -0.1],
    [-0.6, 0.4, 0.9],
    [1.2, -0.3, 0.5],
    [0.2, 2.1, -0.7],
    [-1.9, 1.4, 1.1],
    [2.2, -2.0, 0.9],
];

/// R = exp(r) evaluated in plain f32 (libm), as an `S` rotation used as is: the same f32
/// matrix for every backend (orthonormal to a few ulp), and no f64 code in the firmware.
fn rotation_input<S: Real>(r: [f64; 3]) -> Rotation3<S> {
    let m = Rotation3::<f32>::exp(&Vector3::new(input(r[0]), input(r[1]), input(r[2])));
    Rotation3::from_matrix_unchecked(m.matrix().map(|x| input::<S>(f64::from(x))))
}

fn rigid_input<S: Real>(r: [f64; 3], t: [f64; 3]) -> Rigid3<S> {
    Rigid3::new(
        rotation_input(r),
        Vector3::new(input(t[0]), input(t[1]), input(t[2])),
    )
}

fn geometry_3d<S: Real, V: Visitor>(v: &mut V) {
    let rvecs: [Vector3<S>; 8] = RVECS.map(|r| Vector3::new(input(r[0]), input(r[1]), input(r[2])));
    v.visit(
        "rotation3_exp",
        ErrorUnit::Abs,
        &rvecs,
        |r| Rotation3::exp(&r),
        |r| flat_matrix3(r.matrix()),
    );
    let rotations: [Rotation3<S>; 8] = RVECS.map(rotation_input);
    v.visit(
        "rotation3_log",
        ErrorUnit::Rad,
        &rotations,
        |r| r.log(),
        |r| flat(&[r.x.to_f64(), r.y.to_f64(), r.z.to_f64()]),
    );
    let pose = rigid_input::<S>([0.12, -0.21, 0.05], [0.1, -0.05, 2.0]);
    let points: [Point3<S>; 8] = [
        [0.3, -0.2, 1.5],
        [-1.1, 0.4, 3.0],
        [2.5, 1.7, -0.8],
        [0.0, 0.0, 0.0],
        [-0.45, -1.3, 2.2],
        [4.0, -3.0, 6.5],
        [0.01, 0.02, 0.03],
        [-2.2, 2.9, 1.1],
    ]
    .map(|p| Point3::new(input(p[0]), input(p[1]), input(p[2])));
    v.visit(
        "rigid3_transform_point",
        ErrorUnit::Abs,
        &points,
        |p| pose.transform_point(&p),
        flat_point3,
    );
    let others: [Rigid3<S>; 4] = [
        ([0.3, 0.2, -0.1], [1.0, -0.5, 0.25]),
        ([-1.9, 1.4, 1.1], [-0.2, 0.7, 3.0]),
        ([1e-4, -2e-4, 5e-5], [0.0, 0.0, 1.0]),
        ([2.2, -2.0, 0.9], [5.0, 1.0, -2.0]),
    ]
    .map(|(r, t)| rigid_input(r, t));
    v.visit(
        "rigid3_compose",
        ErrorUnit::Abs,
        &others,
        |t| pose.compose(&t),
        flat_rigid3,
    );
}

/// The VGA camera of the cost table: f = 500 px, principal point at the image centre.
pub const FOCAL_PX: f64 = 500.0;
const PRINCIPAL: (f64, f64) = (319.5, 239.5);

/// Camera-frame points whose pixels cover the 640×480 image (|x| ≤ 0.62, |y| ≤ 0.46).
const CAMERA_POINTS: [[f64; 3]; 8] = [
    [0.05, -0.02, 1.0],
    [0.4, 0.29, 1.3],
    [-0.47, 0.15, 0.9],
    [1.5, -1.35, 3.5],
    [-2.4, -1.8, 3.9],
    [0.9, 1.1, 2.4],
    [-0.2, 0.6, 1.6],
    [0.002, 0.001, 0.8],
];

/// Pixels over the whole image, corners included.
const PIXELS: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [639.0, 0.0],
    [0.0, 479.0],
    [639.0, 479.0],
    [320.0, 240.0],
    [100.0, 400.0],
    [500.0, 100.0],
    [250.0, 300.0],
];

/// k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 of the OpenCV lenses: the typical lens of hard-cases
/// DIST-3 (k1 = −0.28, k2 = 0.07, p1 = 5e-4, p2 = −3e-4) with small higher-order terms.
const OPENCV_K: [f64; 12] = [
    -0.28, 0.07, 5e-4, -3e-4, -0.01, 0.02, -0.004, 0.001, 1e-4, -2e-4, 5e-5, 1e-5,
];
/// The fisheye lens of `calib-data/opencv` (`fisheye_typical`).
const KB4_K: [f64; 4] = [0.05, -0.01, 0.002, -3e-4];

/// Project+distort (`Camera::project`) and undistort (`Camera::undistort_pixel`) at pixel
/// level for one lens.
fn camera_ops<S: Real, V: Visitor, const N: usize, D: Distortion<S, N>>(
    v: &mut V,
    names: (&'static str, &'static str),
    distortion: D,
) {
    let Ok(pinhole) = Pinhole::try_new(
        input(FOCAL_PX),
        input(FOCAL_PX),
        input(PRINCIPAL.0),
        input(PRINCIPAL.1),
        S::ZERO,
    ) else {
        return;
    };
    let cam = Camera::new(pinhole, distortion);
    let points = CAMERA_POINTS.map(|p| Point3::new(input(p[0]), input(p[1]), input(p[2])));
    v.visit(
        names.0,
        ErrorUnit::Px,
        &points,
        |p| cam.project(&p),
        |r| r.as_ref().ok().and_then(flat_point2),
    );
    let pixels = PIXELS.map(|p| Point2::new(input(p[0]), input(p[1])));
    let options = UndistortOptions::default();
    v.visit(
        names.1,
        ErrorUnit::Px,
        &pixels,
        |p| cam.undistort_pixel(&p, &options),
        |r| {
            r.as_ref()
                .ok()
                .and_then(|u| flat(&[u.point.x.to_f64() * FOCAL_PX, u.point.y.to_f64() * FOCAL_PX]))
        },
    );
}

fn cameras<S: Real, V: Visitor>(v: &mut V) {
    let k: [S; 12] = OPENCV_K.map(input::<S>);
    let first = |n: usize| {
        let mut out = [S::ZERO; 12];
        for (o, x) in out.iter_mut().zip(k.iter()).take(n) {
            *o = *x;
        }
        out
    };
    let [k1, k2, p1, p2, k3, ..] = first(5);
    if let Ok(d) = OpenCv4::try_new([k1, k2, p1, p2]) {
        camera_ops(v, ("project_opencv4", "undistort_opencv4"), d);
    }
    if let Ok(d) = OpenCv5::try_new([k1, k2, p1, p2, k3]) {
        camera_ops(v, ("project_opencv5", "undistort_opencv5"), d);
    }
    let [a, b, c, d, e, f, g, h, ..] = first(8);
    if let Ok(d) = OpenCv8::try_new([a, b, c, d, e, f, g, h]) {
        camera_ops(v, ("project_opencv8", "undistort_opencv8"), d);
    }
    if let Ok(d) = OpenCv12::try_new(k) {
        camera_ops(v, ("project_opencv12", "undistort_opencv12"), d);
    }
    if let Ok(d) = KannalaBrandt4::try_new(KB4_K.map(input::<S>)) {
        camera_ops(
            v,
            ("project_kannala_brandt4", "undistort_kannala_brandt4"),
            d,
        );
    }
}

/// One point light, diffuse + specular (k_e = 32) + ambient, on RGB.
fn shading<S: Real, V: Visitor>(v: &mut V) {
    let rgb = |r: f64, g: f64, b: f64| Rgb::new(input::<S>(r), input(g), input(b));
    let Ok(material) = PhongMaterial::try_new(
        rgb(0.05, 0.05, 0.06),
        rgb(0.6, 0.3, 0.2),
        rgb(0.3, 0.3, 0.3),
        input(32.0),
    ) else {
        return;
    };
    let Ok(mut model) = PhongModel::<S, Rgb<S>, 1>::try_new(material, rgb(1.0, 1.0, 1.0)) else {
        return;
    };
    let Ok(lamp) = Light::try_point(
        Point3::new(input(0.4), input(-1.5), input(-2.0)),
        rgb(0.9, 0.85, 0.8),
    ) else {
        return;
    };
    if model.add_light(lamp).is_err() {
        return;
    }
    let v3 = |x: [f64; 3]| Vector3::new(input::<S>(x[0]), input(x[1]), input(x[2]));
    // (surface point, normal, towards the viewer): lit from the front, highlights near and
    // far from the mirror direction.
    let pixels: [(Point3<S>, Vector3<S>, Vector3<S>); 8] = [
        ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, -1.0]),
        ([0.1, -0.2, 1.2], [0.1, -0.3, -1.0], [-0.08, 0.17, -1.0]),
        ([-0.3, 0.1, 0.9], [-0.2, 0.1, -1.0], [0.33, -0.11, -1.0]),
        ([0.2, 0.25, 1.5], [0.3, -0.6, -0.7], [-0.13, -0.17, -1.0]),
        ([0.05, -0.4, 1.1], [0.0, -0.8, -0.6], [-0.05, 0.36, -1.0]),
        ([0.4, 0.0, 2.0], [0.5, 0.0, -0.9], [-0.2, 0.0, -1.0]),
        ([-0.15, -0.15, 0.7], [0.05, -0.5, -0.85], [0.21, 0.21, -1.0]),
        ([0.3, 0.3, 1.0], [-0.1, -0.2, -1.0], [-0.3, -0.3, -1.0]),
    ]
    .map(|(p, n, e)| (Point3::from(v3(p)), v3(n), v3(e)));
    v.visit(
        "phong_shade",
        ErrorUnit::Rel,
        &pixels,
        |(p, n, e)| model.shade(&p, &n, &e),
        |r| {
            r.as_ref()
                .ok()
                .and_then(|c| flat(&[c.r.to_f64(), c.g.to_f64(), c.b.to_f64()]))
        },
    );
}

fn fits<S: Real, V: Visitor>(v: &mut V) {
    let (src, dst) = board::<S>();
    // The fitted homography, compared where it matters: the images of the board's corners.
    let corners = [src[0], src[8], src[53], src[45]];
    let mapped = move |r: &obscura_core::Result<fit::HomographyFit<S>>| {
        let h = r.as_ref().ok()?.transform;
        let mut out = Flat::new();
        for p in &corners {
            let q = h.try_apply_point(p).ok()?;
            out.push(q.x.to_f64()).ok()?;
            out.push(q.y.to_f64()).ok()?;
        }
        Some(out)
    };
    v.visit(
        "homography2_fit_dlt_54",
        ErrorUnit::Px,
        &[()],
        |()| fit::homography2(&src, &dst),
        mapped,
    );
    let four = (
        [src[0], src[8], src[53], src[45]],
        [dst[0], dst[8], dst[53], dst[45]],
    );
    v.visit(
        "homography2_fit_4",
        ErrorUnit::Px,
        &[four],
        |(s, d)| fit::homography2_from_4(&s, &d),
        mapped,
    );
}

/// The chip's visitor: one `COST` line per operation.
struct CostVisitor<'a, W: Write> {
    out: &'a mut W,
    meter: &'a Meter,
    scalar: &'static str,
}

impl<W: Write> Visitor for CostVisitor<'_, W> {
    fn visit<I: Copy, R>(
        &mut self,
        op: &'static str,
        _unit: ErrorUnit,
        inputs: &[I],
        run: impl Fn(I) -> R,
        _flat: impl Fn(&R) -> Option<Flat>,
    ) {
        let (instructions, calls) = self.meter.instructions(inputs, run);
        report(self.out, op, self.scalar, instructions, calls);
    }
}

/// Measures every operation for the scalar `S`, writing `COST` lines.
pub fn measure_all<S: Real, W: Write>(out: &mut W, meter: &Meter) {
    let mut visitor = CostVisitor {
        out,
        meter,
        scalar: S::NAME,
    };
    visit_all::<S, _>(&mut visitor);
}

#[cfg(not(target_os = "none"))]
pub mod errors {
    //! Host side: the worst error of each f32 backend against f64 on the inputs of
    //! [`visit_all`].

    use super::{ErrorUnit, Flat, Visitor, visit_all};
    use obscura_core::Real;
    use obscura_core::math::{FpuF32, MicromathF32};

    /// The outputs of one operation for one scalar: per input, the flattened result.
    struct Outputs {
        op: &'static str,
        unit: ErrorUnit,
        results: Vec<Option<Flat>>,
    }

    #[derive(Default)]
    struct Collector(Vec<Outputs>);

    impl Visitor for Collector {
        fn visit<I: Copy, R>(
            &mut self,
            op: &'static str,
            unit: ErrorUnit,
            inputs: &[I],
            run: impl Fn(I) -> R,
            flat: impl Fn(&R) -> Option<Flat>,
        ) {
            let results = inputs.iter().map(|&x| flat(&run(x))).collect();
            self.0.push(Outputs { op, unit, results });
        }
    }

    fn collect<S: Real>() -> Vec<Outputs> {
        let mut c = Collector::default();
        visit_all::<S, _>(&mut c);
        c.0
    }

    /// The worst error of one operation for one backend.
    #[derive(Clone, Debug, PartialEq)]
    pub struct OpError {
        /// Operation name (as in the `COST` lines).
        pub op: &'static str,
        /// Backend (`Real::NAME`).
        pub scalar: &'static str,
        /// Unit of [`worst`](Self::worst).
        pub unit: ErrorUnit,
        /// The worst error over the inputs; +∞ if the backend failed where f64 succeeded.
        pub worst: f64,
        /// Inputs compared (where f64 succeeded).
        pub compared: usize,
        /// Inputs where f64 itself returned an error (left out).
        pub reference_failed: usize,
    }

    fn error(unit: ErrorUnit, got: &[f64], want: &[f64]) -> f64 {
        let nan_max = |a: f64, b: f64| {
            if a.is_nan() || b.is_nan() {
                f64::NAN
            } else {
                a.max(b)
            }
        };
        if got.len() != want.len() {
            return f64::INFINITY;
        }
        match unit {
            ErrorUnit::Px => got
                .chunks(2)
                .zip(want.chunks(2))
                .map(|(g, w)| {
                    let dv = match (g.get(1), w.get(1)) {
                        (Some(a), Some(b)) => a - b,
                        _ => 0.0,
                    };
                    (g[0] - w[0]).hypot(dv)
                })
                .fold(0.0, nan_max),
            ErrorUnit::Rad | ErrorUnit::Abs => got
                .iter()
                .zip(want)
                .map(|(g, w)| (g - w).abs())
                .fold(0.0, nan_max),
            ErrorUnit::Rel => {
                let scale = want.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
                let diff = got
                    .iter()
                    .zip(want)
                    .map(|(g, w)| (g - w).abs())
                    .fold(0.0, nan_max);
                if scale > 0.0 { diff / scale } else { diff }
            }
        }
    }

    fn compare<S: Real>(reference: &[Outputs]) -> Vec<OpError> {
        let mine = collect::<S>();
        assert_eq!(
            mine.len(),
            reference.len(),
            "same operations for every scalar"
        );
        mine.iter()
            .zip(reference)
            .map(|(m, r)| {
                assert_eq!(m.op, r.op);
                let mut worst = 0.0_f64;
                let (mut compared, mut reference_failed) = (0, 0);
                for (got, want) in m.results.iter().zip(&r.results) {
                    let Some(want) = want else {
                        reference_failed += 1;
                        continue;
                    };
                    compared += 1;
                    let e = got
                        .as_ref()
                        .map_or(f64::INFINITY, |g| error(r.unit, g, want));
                    worst = if e.is_nan() || worst.is_nan() {
                        f64::NAN
                    } else {
                        worst.max(e)
                    };
                }
                OpError {
                    op: m.op,
                    scalar: S::NAME,
                    unit: m.unit,
                    worst,
                    compared,
                    reference_failed,
                }
            })
            .collect()
    }

    /// The worst error of every operation for `f32` (libm), [`FpuF32`] and [`MicromathF32`]
    /// against `f64`, in the order of [`visit_all`], backend by backend.
    #[must_use]
    pub fn worst_errors() -> Vec<OpError> {
        let reference = collect::<f64>();
        let mut out = compare::<f32>(&reference);
        out.extend(compare::<FpuF32>(&reference));
        out.extend(compare::<MicromathF32>(&reference));
        out
    }

    /// The operations in the order of [`visit_all`], with their error units.
    #[must_use]
    pub fn operations() -> Vec<(&'static str, ErrorUnit)> {
        collect::<f64>().iter().map(|o| (o.op, o.unit)).collect()
    }
}
