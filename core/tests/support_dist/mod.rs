//! Shared by the distortion test files: the model families as generic test subjects, their
//! example and invalid coefficient sets, and small f64 helpers.
#![allow(dead_code, unreachable_pub)]

use obscura_core::Real;
use obscura_core::camera::distortion::{
    Distortion, KannalaBrandt4, NoDistortion, OpenCv4, OpenCv5, OpenCv8, OpenCv12,
};
use obscura_core::linalg::Point2;

/// A coefficient set used by the suites, with whether it is an ordinary lens (DIST-3's
/// iteration bound applies) and the largest radius worth sampling.
#[derive(Clone, Copy, Debug)]
pub struct Example {
    pub name: &'static str,
    pub k: &'static [f64],
    pub ordinary: bool,
}

/// A model type as the generic suites see it: built from coefficients, with an f64 twin.
pub trait Model<S: Real, const N: usize>: Distortion<S, N> + Sized {
    /// The same model in f64 (for finite differences and residuals).
    type F64: Model<f64, N>;
    /// Builds from exactly N coefficients.
    fn build(k: &[S]) -> obscura_core::Result<Self>;
    /// Example coefficient sets.
    fn examples() -> &'static [Example];
    /// The map with all coefficients zero, as a closed form (identity or equidistant).
    fn zero_map(x: [f64; 2]) -> [f64; 2];
    /// Largest undistorted normalised radius the round-trip grids sample.
    fn sample_radius(d: &Self) -> f64;
    /// Σ|terms| of the model at x (f64, with coefficients `k`): the size of the numbers whose
    /// rounding limits any evaluation of the model, so the accuracy any precision can reach.
    fn term_magnitude(k: &[f64], x: [f64; 2]) -> f64;
}

/// Σ|terms| of the OpenCV model (independent of the library's own bookkeeping).
pub fn opencv_magnitude(k: &[f64], x: [f64; 2]) -> f64 {
    let mut c = [0.0; 12];
    c[..k.len()].copy_from_slice(k);
    let [k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4] = c;
    let u = x[0] * x[0] + x[1] * x[1];
    let n_abs = 1.0 + k1.abs() * u + k2.abs() * u * u + k3.abs() * u * u * u;
    let d = 1.0 + k4 * u + k5 * u * u + k6 * u * u * u;
    let d_abs = 1.0 + k4.abs() * u + k5.abs() * u * u + k6.abs() * u * u * u;
    let n = 1.0 + k1 * u + k2 * u * u + k3 * u * u * u;
    let radial = u.sqrt() * (n_abs + (n / d).abs() * d_abs) / d.abs();
    let tangential =
        u * (3.0 * (p1.abs() + p2.abs()) + s1.abs() + s3.abs() + (s2.abs() + s4.abs()) * u);
    radial + tangential
}

/// Largest normalised radius sampled for pinhole-based models (θ = 71.6°).
pub const OPENCV_SAMPLE_RADIUS: f64 = 3.0;
/// Largest ray angle sampled for the fisheye (normalised points need θ < 90°).
pub const FISHEYE_SAMPLE_ANGLE: f64 = 1.45;
/// Fraction of the valid region the grids cover.
pub const REGION_FRACTION: f64 = 0.98;

pub const OPENCV4_EXAMPLES: &[Example] = &[
    Example {
        name: "typical",
        k: &[-0.28, 0.07, 5e-4, -3e-4],
        ordinary: true,
    },
    Example {
        name: "pincushion",
        k: &[0.15, 0.02, -1e-3, 2e-3],
        ordinary: true,
    },
    Example {
        name: "DIST-1 fold",
        k: &[-0.6, 0.0, 0.0, 0.0],
        ordinary: false,
    },
    Example {
        name: "DIST-5 tangential",
        k: &[0.0, 0.0, 0.3, 0.0],
        ordinary: false,
    },
];
pub const OPENCV5_EXAMPLES: &[Example] = &[
    Example {
        name: "strong",
        k: &[-0.42, 0.18, 1e-3, -8e-4, -0.03],
        ordinary: false,
    },
    Example {
        name: "kornia",
        k: &[0.5, 0.0, 0.0, 0.0, 0.0],
        ordinary: false,
    },
    Example {
        name: "pincushion",
        k: &[0.45, 0.04, 0.0, 0.0, 0.0],
        ordinary: false,
    },
    Example {
        name: "typical k3",
        k: &[-0.25, 0.08, 2e-4, 1e-4, -0.01],
        ordinary: true,
    },
];
pub const OPENCV8_EXAMPLES: &[Example] = &[
    Example {
        name: "rational wide",
        k: &[1.2, 0.3, 1e-4, -2e-4, 0.005, 1.6, 0.6, 0.02],
        ordinary: false,
    },
    Example {
        name: "DIST-1 pole",
        k: &[0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
        ordinary: false,
    },
    Example {
        name: "mild",
        k: &[-0.3, 0.1, 0.0, 0.0, 0.0, 0.05, 0.0, 0.0],
        ordinary: true,
    },
];
pub const OPENCV12_EXAMPLES: &[Example] = &[
    Example {
        name: "prism",
        k: &[
            -0.3, 0.1, 1e-3, -1e-3, -0.02, 0.1, 0.01, 0.001, 1e-3, -1e-4, 2e-3, 1e-4,
        ],
        ordinary: false,
    },
    Example {
        name: "strong prism",
        k: &[
            0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.05, 0.01, -0.04, 0.02,
        ],
        ordinary: false,
    },
];
pub const KB4_EXAMPLES: &[Example] = &[
    Example {
        name: "typical",
        k: &[0.05, -0.01, 0.002, -3e-4],
        ordinary: true,
    },
    Example {
        name: "strong",
        k: &[-0.08, 0.01, -0.002, 1e-4],
        ordinary: true,
    },
    Example {
        name: "FISH-1 fold",
        k: &[-0.2, 0.0, 0.0, 0.0],
        ordinary: false,
    },
    Example {
        name: "equidistant",
        k: &[0.0, 0.0, 0.0, 0.0],
        ordinary: true,
    },
];
pub const NONE_EXAMPLES: &[Example] = &[Example {
    name: "pinhole",
    k: &[],
    ordinary: true,
}];

fn opencv_sample_radius<S: Real, const N: usize, D: Distortion<S, N>>(d: &D) -> f64 {
    (REGION_FRACTION * d.max_valid_radius().to_f64()).min(OPENCV_SAMPLE_RADIUS)
}

macro_rules! opencv_model {
    ($ty:ident, $n:literal, $examples:ident) => {
        impl<S: Real> Model<S, $n> for $ty<S> {
            type F64 = $ty<f64>;
            fn build(k: &[S]) -> obscura_core::Result<Self> {
                $ty::try_from_slice(k)
            }
            fn examples() -> &'static [Example] {
                $examples
            }
            fn zero_map(x: [f64; 2]) -> [f64; 2] {
                x
            }
            fn sample_radius(d: &Self) -> f64 {
                opencv_sample_radius(d)
            }
            fn term_magnitude(k: &[f64], x: [f64; 2]) -> f64 {
                opencv_magnitude(k, x)
            }
        }
    };
}
opencv_model!(OpenCv4, 4, OPENCV4_EXAMPLES);
opencv_model!(OpenCv5, 5, OPENCV5_EXAMPLES);
opencv_model!(OpenCv8, 8, OPENCV8_EXAMPLES);
opencv_model!(OpenCv12, 12, OPENCV12_EXAMPLES);

impl<S: Real> Model<S, 4> for KannalaBrandt4<S> {
    type F64 = KannalaBrandt4<f64>;
    fn build(k: &[S]) -> obscura_core::Result<Self> {
        KannalaBrandt4::try_from_slice(k)
    }
    fn examples() -> &'static [Example] {
        KB4_EXAMPLES
    }
    /// Equidistant: x_d = atan(r)/r · x.
    fn zero_map(x: [f64; 2]) -> [f64; 2] {
        let r = x[0].hypot(x[1]);
        let s = if r > 0.0 { r.atan() / r } else { 1.0 };
        [s * x[0], s * x[1]]
    }
    fn sample_radius(d: &Self) -> f64 {
        (REGION_FRACTION * d.max_angle().to_f64())
            .min(FISHEYE_SAMPLE_ANGLE)
            .tan()
    }
    /// θ·(1 + Σ|kᵢ|θ²ⁱ) with θ = atan r.
    fn term_magnitude(k: &[f64], x: [f64; 2]) -> f64 {
        let th = x[0].hypot(x[1]).atan();
        let t = th * th;
        th * (1.0 + k.iter().rev().fold(0.0, |acc, v| (acc + v.abs()) * t))
    }
}

impl<S: Real> Model<S, 0> for NoDistortion<S> {
    type F64 = NoDistortion<f64>;
    fn build(k: &[S]) -> obscura_core::Result<Self> {
        if k.is_empty() {
            Ok(NoDistortion::new())
        } else {
            Err(obscura_core::Error::InvalidParameter)
        }
    }
    fn examples() -> &'static [Example] {
        NONE_EXAMPLES
    }
    fn zero_map(x: [f64; 2]) -> [f64; 2] {
        x
    }
    fn sample_radius(_: &Self) -> f64 {
        OPENCV_SAMPLE_RADIUS
    }
    fn term_magnitude(_: &[f64], x: [f64; 2]) -> f64 {
        x[0].hypot(x[1])
    }
}

/// The coefficients of `k` in `S`.
pub fn cast<S: Real>(k: &[f64]) -> Vec<S> {
    k.iter().map(|&v| S::from_f64(v)).collect()
}

/// The f64 twin of a model (same coefficient values, exactly).
pub fn twin<S: Real, const N: usize, D: Model<S, N>>(d: &D) -> D::F64 {
    let k: Vec<f64> = d.coefficients().iter().map(|v| v.to_f64()).collect();
    D::F64::build(&k).expect("the f64 twin of a valid model is valid")
}

pub fn p64<S: Real>(p: &Point2<S>) -> [f64; 2] {
    [p.x.to_f64(), p.y.to_f64()]
}

pub fn pt<S: Real>(x: [f64; 2]) -> Point2<S> {
    Point2::new(S::from_f64(x[0]), S::from_f64(x[1]))
}

/// ‖a − b‖₂.
pub fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Points of an n×n grid over [−r, r]² that lie strictly inside the disc of radius r.
pub fn disc_grid(n: usize, r: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let x = -r + 2.0 * r * i as f64 / (n - 1) as f64;
            let y = -r + 2.0 * r * j as f64 / (n - 1) as f64;
            if x.hypot(y) < r {
                out.push([x, y]);
            }
        }
    }
    out
}
