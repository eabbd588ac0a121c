//! The output camera of an undistortion, chosen by `--balance`, `--size`, `--projection` and
//! `--fov`.
//!
//! # Balance (OpenCV's `getOptimalNewCameraMatrix` alpha, `cv::fisheye` balance)
//! The source image's border, unprojected through the calibrated camera and projected by the
//! output projection without distortion, is a curved outline `O` in the output's normalised
//! plane (x/z, y/z for the pinhole, θ·(cos φ, sin φ) for the equidistant). Two rectangles
//! matter: the **inner** one, the largest axis-aligned rectangle inside `O` bounded by its four
//! sides (every output pixel then has a source pixel: no black corners), and the **outer** one,
//! `O`'s bounding box (every source pixel lands in the output: nothing is cut off). The output
//! camera maps the rectangle interpolated at `balance` ∈ [0, 1] between them (0: inner,
//! 1: outer) onto the output's pixel centres, [0, W−1] × [0, H−1]: fx = (W−1)/(x₁−x₀),
//! cx = −fx·x₀, and the same for y. The aspect ratio of the rectangle is kept as it is (fx ≠ fy
//! in general), as OpenCV does.
//!
//! `--fov DEG` overrides the balance: a square-pixel output whose horizontal field of view is
//! DEG degrees, centred (fx = fy = ((W−1)/2)/tan(DEG/2) for the pinhole, ((W−1)/2)/(DEG/2) for the
//! equidistant).
//!
//! # Domain
//! A pinhole output cannot show rays at 90° or more off-axis; a source border that reaches
//! beyond [`MAX_PINHOLE_DEG`] makes the outer rectangle meaningless, and `choose_target`
//! refuses such a balance with the advice to use `--projection equidistant` or `--fov`.

use obscura_core::linalg::{Point2, Vector3};

use crate::scene::SceneCamera;

/// Largest off-axis angle (degrees) of a source border point for a pinhole output chosen by
/// balance: at 80°, tan θ = 5.7, so the outer rectangle is already 5.7 focal lengths wide.
pub const MAX_PINHOLE_DEG: f64 = 80.0;

/// Source border points per side unprojected to find the rectangles (every 2 % of a side,
/// plenty to follow a lens's curvature).
const BORDER_POINTS_PER_SIDE: usize = 51;

/// The output projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// x = fx·X/Z + cx: straight lines stay straight.
    Pinhole,
    /// r = f·θ (θ the angle off the optical axis): any field of view up to 180° and beyond.
    Equidistant,
}

impl Projection {
    /// The output plane point of a unit ray, or `None` where the projection has none.
    #[must_use]
    pub fn plane_from_ray(self, ray: &Vector3<f64>) -> Option<Point2<f64>> {
        match self {
            Self::Pinhole => (ray.z > 0.0).then(|| Point2::new(ray.x / ray.z, ray.y / ray.z)),
            Self::Equidistant => {
                let rho = ray.x.hypot(ray.y);
                let theta = rho.atan2(ray.z);
                if rho == 0.0 {
                    return (ray.z > 0.0).then(|| Point2::new(0.0, 0.0));
                }
                Some(Point2::new(theta * ray.x / rho, theta * ray.y / rho))
            }
        }
    }

    /// The ray (not normalised; z may be ≤ 0 for the equidistant beyond 90°) of an output
    /// plane point.
    #[must_use]
    pub fn ray_from_plane(self, p: &Point2<f64>) -> Vector3<f64> {
        match self {
            Self::Pinhole => Vector3::new(p.x, p.y, 1.0),
            Self::Equidistant => {
                let theta = p.x.hypot(p.y);
                if theta == 0.0 {
                    return Vector3::new(0.0, 0.0, 1.0);
                }
                let s = theta.sin() / theta;
                Vector3::new(p.x * s, p.y * s, theta.cos())
            }
        }
    }
}

/// One coordinate of a plane point.
type Coordinate = fn(&Point2<f64>) -> f64;

/// The output camera: projection, size and intrinsics (no distortion, no skew).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The projection.
    pub projection: Projection,
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// Focal lengths (px).
    pub fx: f64,
    /// See `fx`.
    pub fy: f64,
    /// Principal point (px).
    pub cx: f64,
    /// See `cx`.
    pub cy: f64,
}

/// What the user asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetSpec {
    /// The projection.
    pub projection: Projection,
    /// 0 (only valid pixels) … 1 (every source pixel kept).
    pub balance: f64,
    /// Output size; `None`: the source's.
    pub size: Option<(usize, usize)>,
    /// Horizontal field of view (degrees) instead of the balance.
    pub fov_deg: Option<f64>,
}

/// Why no output camera can be chosen.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TargetError {
    /// An option out of its range.
    #[error("{0}")]
    InvalidOption(String),
    /// The lens sees too wide for a pinhole output chosen by balance.
    #[error(
        "the source image reaches {0:.1}° off the optical axis, beyond the {MAX_PINHOLE_DEG}° a \
         pinhole output can show usefully; use --projection equidistant, or --fov DEG for a \
         pinhole view of a chosen field"
    )]
    TooWideForPinhole(f64),
    /// Part of the source border has no ray (outside the lens's valid region).
    #[error(
        "source pixel ({0:.1}, {1:.1}) has no ray through this camera (outside its valid region)"
    )]
    NoRay(f64, f64),
}

/// The output camera for `camera` (source image `width × height`) and `spec` (module docs).
///
/// # Errors
/// [`TargetError`] for an option out of range, a lens too wide for a balanced pinhole, or a
/// source border outside the lens's valid region.
pub fn choose_target(
    camera: &SceneCamera,
    width: usize,
    height: usize,
    spec: &TargetSpec,
) -> Result<Target, TargetError> {
    let bad = |m: String| Err(TargetError::InvalidOption(m));
    if !(0.0..=1.0).contains(&spec.balance) {
        return bad(format!("--balance {} is outside [0, 1]", spec.balance));
    }
    let (w, h) = spec.size.unwrap_or((width, height));
    if w < 2 || h < 2 || w > 1 << 15 || h > 1 << 15 {
        return bad(format!("--size {w}x{h}: each side must be 2 to 32768 px"));
    }
    let (wf, hf) = ((w - 1) as f64, (h - 1) as f64);
    if let Some(fov) = spec.fov_deg {
        let limit = match spec.projection {
            Projection::Pinhole => 179.0,
            Projection::Equidistant => 360.0,
        };
        if !(fov > 0.0 && fov < limit) {
            return bad(format!("--fov {fov}: expected 0 < fov < {limit} degrees"));
        }
        let half = (fov / 2.0).to_radians();
        let f = match spec.projection {
            Projection::Pinhole => (wf / 2.0) / half.tan(),
            Projection::Equidistant => (wf / 2.0) / half,
        };
        return Ok(Target {
            projection: spec.projection,
            width: w,
            height: h,
            fx: f,
            fy: f,
            cx: wf / 2.0,
            cy: hf / 2.0,
        });
    }
    // The source border in the output plane, side by side: top, bottom, left, right.
    let n = BORDER_POINTS_PER_SIDE;
    let along = |k: usize, len: usize| k as f64 * (len - 1) as f64 / (n - 1) as f64;
    let (sw, sh) = ((width - 1) as f64, (height - 1) as f64);
    let mut sides: [Vec<Point2<f64>>; 4] = Default::default();
    let mut widest: f64 = 0.0;
    for k in 0..n {
        let pixels = [
            (along(k, width), 0.0),
            (along(k, width), sh),
            (0.0, along(k, height)),
            (sw, along(k, height)),
        ];
        for (side, (u, v)) in sides.iter_mut().zip(pixels) {
            let ray = camera
                .ray(&Point2::new(u, v))
                .map_err(|_| TargetError::NoRay(u, v))?
                .normalize();
            widest = widest.max(ray.z.clamp(-1.0, 1.0).acos().to_degrees());
            let Some(p) = spec.projection.plane_from_ray(&ray) else {
                return Err(TargetError::TooWideForPinhole(widest));
            };
            side.push(p);
        }
    }
    if spec.projection == Projection::Pinhole && widest > MAX_PINHOLE_DEG {
        return Err(TargetError::TooWideForPinhole(widest));
    }
    let max =
        |v: &[Point2<f64>], f: fn(&Point2<f64>) -> f64| v.iter().map(f).fold(f64::MIN, f64::max);
    let min =
        |v: &[Point2<f64>], f: fn(&Point2<f64>) -> f64| v.iter().map(f).fold(f64::MAX, f64::min);
    let x: Coordinate = |p| p.x;
    let y: Coordinate = |p| p.y;
    let [top, bottom, left, right] = &sides;
    let inner = [max(left, x), max(top, y), min(right, x), min(bottom, y)];
    let all: Vec<Point2<f64>> = sides.iter().flatten().copied().collect();
    let outer = [min(&all, x), min(&all, y), max(&all, x), max(&all, y)];
    if !(inner[2] > inner[0] && inner[3] > inner[1]) {
        return bad(
            "the lens's valid image has no inner rectangle; use --balance 1 or --fov".into(),
        );
    }
    let b = spec.balance;
    let [x0, y0, x1, y1] = std::array::from_fn(|i| inner[i] * (1.0 - b) + outer[i] * b);
    let (fx, fy) = (wf / (x1 - x0), hf / (y1 - y0));
    Ok(Target {
        projection: spec.projection,
        width: w,
        height: h,
        fx,
        fy,
        cx: -fx * x0,
        cy: -fy * y0,
    })
}
