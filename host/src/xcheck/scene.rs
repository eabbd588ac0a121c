//! `--scene`: a scene (`calib-data/scenes/*.toml`) rendered in memory, its views detected by
//! Obscura's detector, with the scene's true camera as one more reference.
//!
//! The rendered views are kept as 8-bit grey images ([`GreyImage`], the PNG that `obscura
//! render` writes, read back as grey) so that OpenCV's detector sees the same pixels.

use std::path::Path;

use obscura_core::camera::distortion::LensModel;

use super::error::XcheckError;
use crate::cli::render::image_name;
use crate::detect::{BoardSize, Detector, DetectorSettings};
use crate::formats::camera_json::CameraFile;
use crate::formats::corners_json::{CornersFile, ImageEntry};
use crate::formats::truth_json::build;
use crate::imageio::ImageF32;
use crate::render::Renderer;
use crate::scene::load_scene;

/// Full scale of an 8-bit sample.
const MAX_CODE_8: f32 = 255.0;

/// An 8-bit grey image in memory.
#[derive(Clone, Debug, PartialEq)]
pub struct GreyImage {
    /// Its name (`view_000.png`, as `obscura render` would write it).
    pub name: String,
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// Row-major samples.
    pub pixels: Vec<u8>,
}

impl GreyImage {
    /// The 8-bit image of a grey image with full scale 1.0 (rounded, clamped to [0, 255]).
    #[must_use]
    pub fn from_f32(name: String, img: &ImageF32) -> Self {
        Self {
            name,
            width: img.width(),
            height: img.height(),
            pixels: img
                .data()
                .iter()
                .map(|&v| (v * MAX_CODE_8).round().clamp(0.0, MAX_CODE_8) as u8)
                .collect(),
        }
    }
}

/// A rendered and detected scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderedScene {
    /// Obscura's corners of every view.
    pub corners: CornersFile,
    /// The views.
    pub images: Vec<GreyImage>,
    /// The scene's camera (the truth).
    pub truth: CameraFile,
    /// The true corner pixels of every view (W·H each, `None` where not visible).
    pub true_corners: Vec<Vec<Option<[f64; 2]>>>,
    /// The board's square (m).
    pub square: f64,
}

fn scene_err(path: &Path, message: impl Into<String>) -> XcheckError {
    XcheckError::Parse {
        file: path.to_path_buf(),
        message: message.into(),
    }
}

/// Renders every view of the scene at `path`, detects the board in each with Obscura's
/// detector, and returns the corners, the images and the true camera. `progress` is told
/// about each view.
///
/// # Errors
/// [`XcheckError::Parse`] for a scene that does not load or render.
pub fn render_and_detect(
    path: &Path,
    mut progress: impl FnMut(&str),
) -> Result<RenderedScene, XcheckError> {
    let scene = load_scene(path).map_err(|e| scene_err(path, e.to_string()))?;
    let renderer = Renderer::new(&scene).map_err(|e| scene_err(path, e.to_string()))?;
    let board = BoardSize::new(scene.board.cols, scene.board.rows)
        .map_err(|e| scene_err(path, e.to_string()))?;
    let names: Vec<String> = (0..scene.views.len()).map(image_name).collect();
    let truth =
        build(&scene, renderer.plan(), &names).map_err(|e| scene_err(path, e.to_string()))?;
    let tc = &truth.camera;
    let model = LensModel::from_name(&tc.model)
        .map_err(|_| scene_err(path, format!("unknown lens model {}", tc.model)))?;
    let [fx, fy, cx, cy] = tc.intrinsics;
    let true_camera = CameraFile {
        model,
        image_size: tc.image_size,
        pinhole: [fx, fy, cx, cy, tc.skew],
        distortion: tc.distortion.clone(),
        stddev: None,
        rms_px: None,
    };
    let mut detector = Detector::new(DetectorSettings::default());
    let mut images = Vec::with_capacity(names.len());
    let mut entries = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let view = renderer
            .render_view(k, &|_| {})
            .map_err(|e| scene_err(path, e.to_string()))?;
        let grey = GreyImage::from_f32(name.clone(), &view.to_grey());
        // Detect on the 8-bit image, exactly what a PNG of the view would give.
        let img = ImageF32::from_fn(grey.width, grey.height, |x, y| {
            f32::from(grey.pixels.get(y * grey.width + x).copied().unwrap_or(0)) / MAX_CODE_8
        });
        let outcome = detector.detect(&img, board);
        progress(&format!(
            "[{}/{}] {name}: {}",
            k + 1,
            names.len(),
            match &outcome {
                Ok(_) => "board found".to_owned(),
                Err(e) => format!("not found: {e}"),
            }
        ));
        entries.push(ImageEntry {
            image: name.clone(),
            image_size: Some([grey.width, grey.height]),
            outcome,
        });
        images.push(grey);
    }
    Ok(RenderedScene {
        corners: CornersFile {
            board,
            images: entries,
        },
        images,
        truth: true_camera,
        true_corners: truth.views.iter().map(|v| v.corners.clone()).collect(),
        square: scene.board.square,
    })
}
