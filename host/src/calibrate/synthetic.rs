//! Synthetic calibration scenes: a known camera looking at a board in known poses, the
//! corners projected through the core and perturbed by seeded Gaussian noise. Used by the
//! tests, the benchmark and the examples; reproducible bit for bit from the seed.
//!
//! The views are placed by the [`crate::poses::grid`] policy of the one pose generator
//! ([`crate::poses`]): view k aims the board centre at a point of a grid over the central
//! 60 % of the image ([`SceneOptions::aim_fraction`]), at a random distance, tilted by a random
//! angle about a random axis in the image plane and spun slightly about its normal. A view
//! whose corners would leave the image (or the lens model's valid region) is drawn again, a
//! little further away.

use obscura_core::camera::distortion::{LensModel, UndistortOptions};

use super::error::CalibrateError;
use super::lens::CalibrationLens;
use super::observations::{Observations, board_point};
use super::pose::Pose;
use super::problem::Problem;
use crate::detect::BoardSize;
use crate::poses::grid::{self, GridSpec};
use crate::random::{SplitMix64, standard_normal};
use crate::scene::views::inside_image;

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneOptions {
    /// The lens model.
    pub model: LensModel,
    /// The raw intrinsics `[fx, fy, cx, cy, skew, d…]`; `None` for [`default_intrinsics`].
    pub intrinsics: Option<Vec<f64>>,
    /// `[width, height]`.
    pub image_size: [usize; 2],
    /// The board, `[W, H]` inner corners.
    pub board: [usize; 2],
    /// Square size (m).
    pub square: f64,
    /// Number of views.
    pub views: usize,
    /// Per-coordinate Gaussian noise (px).
    pub noise_px: f64,
    /// Seed.
    pub seed: u64,
    /// Range of distances of the board centre (m).
    pub distance: [f64; 2],
    /// Range of tilts (degrees).
    pub tilt_deg: [f64; 2],
    /// Largest spin about the board normal (degrees).
    pub spin_deg: f64,
    /// Margin kept from the image border (px).
    pub margin_px: f64,
    /// Fraction of the image (centred) over which the board centres are aimed.
    pub aim_fraction: f64,
    /// Explicit poses (camera_from_board) instead of random ones; `views` is then ignored.
    pub poses: Option<Vec<Pose>>,
}

impl Default for SceneOptions {
    /// 1280×960, f ≈ 800, moderate barrel distortion, 20 views of a 9×6 board with 40 mm
    /// squares at 0.45–0.9 m, tilted 15–40°, 0.2 px noise.
    fn default() -> Self {
        Self {
            model: LensModel::OpenCv5,
            intrinsics: None,
            image_size: [1280, 960],
            board: [9, 6],
            square: 0.04,
            views: 20,
            noise_px: 0.2,
            seed: 1,
            distance: [0.45, 0.9],
            tilt_deg: [15.0, 40.0],
            spin_deg: 15.0,
            margin_px: 8.0,
            aim_fraction: 0.6,
            poses: None,
        }
    }
}

/// The default camera of a model at 1280×960: f ≈ 800 (fx 800, fy 805) and moderate barrel
/// distortion for the OpenCV models (k1 = −0.25, k2 = 0.08, p1 = 1e-3, p2 = −5e-4, k3 = −0.01;
/// k4…s4 small), a mild fisheye (f = 500) for kb4.
#[must_use]
pub fn default_intrinsics(model: LensModel) -> Vec<f64> {
    let pin = [800.0, 805.0, 641.3, 478.6, 0.0];
    let dist: &[f64] = match model {
        LensModel::OpenCv4 => &[-0.25, 0.08, 1e-3, -5e-4],
        LensModel::OpenCv5 => &[-0.25, 0.08, 1e-3, -5e-4, -0.01],
        LensModel::OpenCv8 => &[-0.25, 0.08, 1e-3, -5e-4, -0.01, 0.02, -0.01, 0.005],
        LensModel::OpenCv12 => &[
            -0.25, 0.08, 1e-3, -5e-4, -0.01, 0.02, -0.01, 0.005, 1e-3, -2e-4, 5e-4, 1e-4,
        ],
        LensModel::KannalaBrandt4 => {
            return vec![500.0, 502.0, 641.3, 478.6, 0.0, 0.05, -0.01, 0.002, -3e-4];
        }
        _ => &[],
    };
    pin.iter().chain(dist).copied().collect()
}

/// A generated scene with its truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The noisy observations.
    pub observations: Observations,
    /// The true raw intrinsics.
    pub intrinsics: Vec<f64>,
    /// The true poses.
    pub poses: Vec<Pose>,
    /// The noise-free pixels of each view (board order).
    pub clean: Vec<Vec<[f64; 2]>>,
}

impl Scene {
    /// Generates the scene (module docs).
    ///
    /// # Errors
    /// [`CalibrateError::InvalidOption`] for an unsupported model, wrong intrinsics or a view
    /// that cannot be placed inside the image.
    pub fn generate(options: &SceneOptions) -> Result<Self, CalibrateError> {
        use obscura_core::camera::distortion::{
            KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12,
        };
        match options.model {
            LensModel::OpenCv4 => generate::<OpenCv4<f64>, 4>(options),
            LensModel::OpenCv5 => generate::<OpenCv5<f64>, 5>(options),
            LensModel::OpenCv8 => generate::<OpenCv8<f64>, 8>(options),
            LensModel::OpenCv12 => generate::<OpenCv12<f64>, 12>(options),
            LensModel::KannalaBrandt4 => generate::<KannalaBrandt4<f64>, 4>(options),
            m => Err(CalibrateError::InvalidOption(format!(
                "no synthetic scenes for {m}"
            ))),
        }
    }

    /// The noise-free pixels of a view (board order).
    #[must_use]
    pub fn view_pixels(&self, view: usize) -> Option<&[[f64; 2]]> {
        self.clean.get(view).map(Vec::as_slice)
    }
}

fn generate<L: CalibrationLens<N>, const N: usize>(
    o: &SceneOptions,
) -> Result<Scene, CalibrateError> {
    let intrinsics = o
        .intrinsics
        .clone()
        .unwrap_or_else(|| default_intrinsics(o.model));
    let board = BoardSize::new(o.board[0], o.board[1])
        .map_err(|e| CalibrateError::InvalidOption(format!("board: {e}")))?;
    let mut obs = Observations::new(board, o.square, o.image_size)?;
    let layout = super::params::Layout::new(o.model, &super::params::Fixes::default())?;
    if intrinsics.len() != layout.n_raw() {
        return Err(CalibrateError::InvalidOption(format!(
            "{} intrinsics given, {} has {}",
            intrinsics.len(),
            o.model,
            layout.n_raw()
        )));
    }
    let problem = Problem::<L, N>::new(&obs, layout);
    let camera = problem
        .camera(&intrinsics)
        .map_err(|e| CalibrateError::InvalidOption(format!("camera: {e}")))?;
    let mut rng = SplitMix64::new(o.seed);
    let n_corners = board.corner_count();
    let centre_b = board_point(
        board,
        o.square,
        (board.rows() - 1) * board.cols() + board.cols() - 1,
    )
    .coords
        * 0.5;
    let project_all = |pose: &Pose| -> Option<Vec<[f64; 2]>> {
        let mut pixels = Vec::with_capacity(n_corners);
        for i in 0..n_corners {
            let p = pose.transform(&board_point(board, o.square, i));
            match camera.project(&p) {
                Ok(px) if inside_image(&px, o.image_size[0], o.image_size[1], o.margin_px) => {
                    pixels.push([px.x, px.y]);
                }
                _ => return None,
            }
        }
        Some(pixels)
    };
    let mut poses = Vec::with_capacity(o.views);
    let mut clean = Vec::with_capacity(o.views);
    if let Some(given) = &o.poses {
        for (k, pose) in given.iter().enumerate() {
            let Some(px) = project_all(pose) else {
                return Err(CalibrateError::InvalidOption(format!(
                    "view {k}: the given pose does not put the board inside the image"
                )));
            };
            poses.push(*pose);
            clean.push(px);
        }
    } else {
        let spec = GridSpec {
            views: o.views,
            image_size: o.image_size,
            distance: o.distance,
            tilt_deg: o.tilt_deg,
            spin_deg: o.spin_deg,
            aim_fraction: o.aim_fraction,
        };
        let placed = grid::place(
            &spec,
            &mut rng,
            &centre_b,
            |aim| camera.unproject(aim, &UndistortOptions::default()).ok(),
            |rotation, translation| {
                project_all(&Pose {
                    rotation: *rotation,
                    translation: *translation,
                })
            },
        )
        .map_err(|k| {
            CalibrateError::InvalidOption(format!("view {k} cannot be placed inside the image"))
        })?;
        for p in placed {
            poses.push(Pose {
                rotation: p.rotation,
                translation: p.translation,
            });
            clean.push(p.value);
        }
    }
    for (k, px) in clean.iter().enumerate() {
        let noisy: Vec<[f64; 2]> = px
            .iter()
            .map(|p| {
                [
                    p[0] + o.noise_px * standard_normal(&mut rng),
                    p[1] + o.noise_px * standard_normal(&mut rng),
                ]
            })
            .collect();
        obs.push_full_view(format!("view{k:02}"), &noisy)?;
    }
    Ok(Scene {
        observations: obs,
        intrinsics,
        poses,
        clean,
    })
}
