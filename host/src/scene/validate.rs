//! From TOML text to a checked [`Scene`]: deserialisation with field paths in the errors, then
//! range checks that name each field, then the resource guard, the views and their visibility.

use std::path::Path;

use obscura_core::linalg::Vector3;
use obscura_core::{AnyDistortion, Error as CoreError, LensModel, Pinhole, Rigid3, ThinLens};

use super::board::{Board, Material};
use super::camera::SceneCamera;
use super::error::{SceneError, SceneErrorKind};
use super::limits::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, MAX_LIGHTS, MAX_TOTAL_CORNERS, MAX_VIEWS};
use super::schema::{
    ChannelValue, RawBoard, RawCamera, RawColour, RawFrame, RawGenerate, RawLights, RawMaterial,
    RawScene, RawSensor, RawViews,
};
use super::views::observe;
use super::{
    Background, BitDepth, CameraSpec, ChannelShift, ChromaticSpec, Colour, LensSpec, LightFrame,
    LightPlace, LightSpec, Lights, Scene, Sensor, ViewSource, VignettingSpec,
};
use crate::detect::BoardSize;
use crate::poses::cover::{self as generator, GeneratorSpec};

/// Smallest image side accepted (pixels): a board needs a few squares of several pixels.
const MIN_IMAGE_SIDE: i64 = 8;
/// Largest |bow| as a fraction of the board's half-diagonal: "slight" (5 % is already a strongly
/// bowed board; beyond it the orthographic print model stops being meaningful).
const MAX_BOW_FRACTION: f64 = 0.05;
/// Largest tilt of generated views (degrees): beyond it the board is seen nearly edge-on.
const MAX_TILT_DEG: f64 = 85.0;
/// Default background radiance.
const DEFAULT_BACKGROUND: f64 = 0.1;
/// Default full well (electrons).
const DEFAULT_FULL_WELL: f64 = 10_000.0;
/// Default largest roll of generated views (degrees).
const DEFAULT_ROLL_DEG: f64 = 15.0;
/// Default distance of the squares from the image border in generated views (pixels): enough
/// for a corner detector's window around the outer corners.
const DEFAULT_EDGE_MARGIN_PX: f64 = 4.0;

/// Line and column (1-based) of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The name inside the first pair of backticks of `message`.
fn backticked(message: &str) -> Option<&str> {
    let start = message.find('`')? + 1;
    let len = message.get(start..)?.find('`')?;
    message.get(start..start + len)
}

/// Deserialises the raw schema, mapping every serde error to a [`SceneError`] with its field
/// path and position.
pub(crate) fn deserialize(text: &str, path: &Path) -> Result<RawScene, SceneError> {
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let mut err = SceneError::new(path, "", SceneErrorKind::Syntax, e.message().to_owned());
        err.position = e.span().map(|s| line_col(text, s.start));
        err
    })?;
    serde_path_to_error::deserialize::<_, RawScene>(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let message = inner.message().to_owned();
        let position = inner.span().map(|s| line_col(text, s.start));
        let root = if field == "." { String::new() } else { field };
        let join = |name: &str| {
            if root.is_empty() {
                name.to_owned()
            } else {
                format!("{root}.{name}")
            }
        };
        let (kind, field) = if message.starts_with("missing field") {
            let f = backticked(&message).map_or_else(|| root.clone(), join);
            (SceneErrorKind::MissingField, f)
        } else if message.starts_with("unknown field") {
            // serde_path_to_error already ends the path with the unknown key.
            (SceneErrorKind::UnknownField, root.clone())
        } else if message.starts_with("invalid")
            || message.starts_with("unknown variant")
            || message.contains("expected")
        {
            (SceneErrorKind::WrongType, root.clone())
        } else {
            (SceneErrorKind::Syntax, root.clone())
        };
        SceneError {
            file: path.to_path_buf(),
            position,
            field,
            kind,
            message,
        }
    })
}

/// The checks of one file, with the file name at hand.
struct Checker<'a> {
    file: &'a Path,
}

impl Checker<'_> {
    fn invalid(&self, field: &str, message: impl Into<String>) -> SceneError {
        SceneError::invalid(self.file, field, message)
    }

    fn finite(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("must be finite, got {v}")))
        }
    }

    fn positive(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("must be positive and finite, got {v}")))
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if v >= 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("must be ≥ 0 and finite, got {v}")))
        }
    }

    fn unit_interval(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("must be in [0, 1], got {v}")))
        }
    }

    fn vec3(&self, field: &str, v: [f64; 3]) -> Result<Vector3<f64>, SceneError> {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x)?;
        }
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    /// A per-channel value: one number for any camera, `[r, g, b]` only for an RGB one; each
    /// channel checked by `check`.
    fn channels(
        &self,
        field: &str,
        v: ChannelValue,
        colour: Colour,
        check: impl Fn(&Self, &str, f64) -> Result<f64, SceneError>,
    ) -> Result<[f64; 3], SceneError> {
        match v {
            ChannelValue::Grey(x) => {
                let x = check(self, field, x)?;
                Ok([x; 3])
            }
            ChannelValue::Rgb(rgb) => {
                if colour == Colour::Mono {
                    return Err(self.invalid(
                        field,
                        "an [r, g, b] value needs camera.colour = \"rgb\"; give one number for a \
                         monochrome camera",
                    ));
                }
                let mut out = [0.0; 3];
                for (i, (o, x)) in out.iter_mut().zip(rgb).enumerate() {
                    *o = check(self, &format!("{field}[{i}]"), x)?;
                }
                Ok(out)
            }
        }
    }

    fn camera(&self, c: &RawCamera) -> Result<CameraSpec, SceneError> {
        let [w, h] = c.image_size;
        for (i, v) in [w, h].into_iter().enumerate() {
            if v < MIN_IMAGE_SIDE {
                return Err(self.invalid(
                    &format!("camera.image_size[{i}]"),
                    format!("must be at least {MIN_IMAGE_SIDE} pixels, got {v}"),
                ));
            }
            if v as u64 > MAX_IMAGE_SIDE as u64 {
                return Err(SceneError::new(
                    self.file,
                    format!("camera.image_size[{i}]"),
                    SceneErrorKind::TooLarge,
                    format!("{v} pixels is more than the limit of {MAX_IMAGE_SIDE}"),
                ));
            }
        }
        let (width, height) = (w as usize, h as usize);
        if width * height > MAX_IMAGE_PIXELS {
            return Err(SceneError::new(
                self.file,
                "camera.image_size",
                SceneErrorKind::TooLarge,
                format!(
                    "{width}x{height} = {} pixels is more than the limit of {MAX_IMAGE_PIXELS}",
                    width * height
                ),
            ));
        }
        let fx = self.positive("camera.fx", c.fx)?;
        let fy = self.positive("camera.fy", c.fy)?;
        let cx = self.finite("camera.cx", c.cx)?;
        let cy = self.finite("camera.cy", c.cy)?;
        let skew = self.finite("camera.skew", c.skew.unwrap_or(0.0))?;
        let pinhole = Pinhole::try_new(fx, fy, cx, cy, skew)
            .map_err(|e| self.invalid("camera", format!("invalid intrinsics: {e}")))?;
        let model = LensModel::from_name(&c.model).map_err(|_| {
            let names: Vec<&str> = LensModel::ALL.iter().map(|m| m.name()).collect();
            self.invalid(
                "camera.model",
                format!(
                    "unknown lens model {:?}; one of {}",
                    c.model,
                    names.join(", ")
                ),
            )
        })?;
        if c.distortion.len() != model.n_distortion() {
            return Err(self.invalid(
                "camera.distortion",
                format!(
                    "the {} model has {} coefficients, got {}",
                    model.name(),
                    model.n_distortion(),
                    c.distortion.len()
                ),
            ));
        }
        for (i, k) in c.distortion.iter().enumerate() {
            self.finite(&format!("camera.distortion[{i}]"), *k)?;
        }
        let distortion = AnyDistortion::try_new(model, &c.distortion).map_err(|e| {
            self.invalid(
                "camera.distortion",
                format!("not a valid {} lens: {e}", model.name()),
            )
        })?;
        let camera = SceneCamera::new(pinhole, distortion);
        let colour = match c.colour {
            None | Some(RawColour::Mono) => Colour::Mono,
            Some(RawColour::Rgb) => Colour::Rgb,
        };
        let bit_depth = match c.bit_depth {
            None | Some(8) => BitDepth::Eight,
            Some(16) => BitDepth::Sixteen,
            Some(other) => {
                return Err(
                    self.invalid("camera.bit_depth", format!("must be 8 or 16, got {other}"))
                );
            }
        };
        let exposure = self.positive("camera.exposure", c.exposure.unwrap_or(1.0))?;
        let gain = self.positive("camera.gain", c.gain.unwrap_or(1.0))?;
        let lens = match &c.lens {
            None => None,
            Some(l) => {
                let pixel_pitch = self.positive("camera.lens.pixel_pitch", l.pixel_pitch)?;
                let f_number = self.positive("camera.lens.f_number", l.f_number)?;
                let focus_distance =
                    self.positive("camera.lens.focus_distance", l.focus_distance)?;
                let focal = fx * pixel_pitch;
                if !(focus_distance > focal) {
                    return Err(self.invalid(
                        "camera.lens.focus_distance",
                        format!(
                            "{focus_distance} m is not longer than the focal length \
                             fx·pixel_pitch = {focal} m (nothing can be in focus)"
                        ),
                    ));
                }
                let thin_lens = ThinLens::try_new(focal, f_number).map_err(|e| {
                    self.invalid("camera.lens", format!("not a valid thin lens: {e}"))
                })?;
                Some(LensSpec {
                    pixel_pitch,
                    f_number,
                    focus_distance,
                    thin_lens,
                })
            }
        };
        let vignetting = match &c.vignetting {
            None => None,
            Some(v) => {
                let polynomial = v.polynomial.unwrap_or([0.0; 3]);
                for (i, a) in polynomial.iter().enumerate() {
                    self.finite(&format!("camera.vignetting.polynomial[{i}]"), *a)?;
                }
                let spec = VignettingSpec {
                    cos4: v.cos4.unwrap_or(false),
                    polynomial,
                };
                self.vignetting_positive(&spec, &pinhole, width, height)?;
                Some(spec)
            }
        };
        let chromatic = match &c.chromatic_aberration {
            None => None,
            Some(ca) => {
                let shift = |name: &str, scale: Option<f64>, k1: Option<f64>| {
                    let s = self.positive(
                        &format!("camera.chromatic_aberration.{name}_scale"),
                        scale.unwrap_or(1.0),
                    )?;
                    let field = format!("camera.chromatic_aberration.{name}_k1");
                    let k = self.finite(&field, k1.unwrap_or(0.0))?;
                    camera
                        .shifted(s, k)
                        .map_err(|e| self.invalid(&field, channel_camera_message(model, e)))?;
                    Ok::<_, SceneError>(ChannelShift { scale: s, k1: k })
                };
                Some(ChromaticSpec {
                    red: shift("red", ca.red_scale, ca.red_k1)?,
                    blue: shift("blue", ca.blue_scale, ca.blue_k1)?,
                })
            }
        };
        Ok(CameraSpec {
            width,
            height,
            camera,
            colour,
            bit_depth,
            exposure,
            gain,
            lens,
            vignetting,
            chromatic,
        })
    }

    /// The vignetting factor must stay positive over the image (a negative one is not a lens).
    fn vignetting_positive(
        &self,
        v: &VignettingSpec,
        pinhole: &Pinhole<f64>,
        width: usize,
        height: usize,
    ) -> Result<(), SceneError> {
        let half_diag = 0.5 * (width as f64).hypot(height as f64);
        let corners = [
            (-0.5, -0.5),
            (width as f64 - 0.5, -0.5),
            (-0.5, height as f64 - 0.5),
            (width as f64 - 0.5, height as f64 - 0.5),
        ];
        let rho_max = corners
            .iter()
            .map(|&(x, y)| (x - pinhole.cx()).hypot(y - pinhole.cy()) / half_diag)
            .fold(0.0, f64::max);
        const SAMPLES: usize = 256;
        for k in 0..=SAMPLES {
            let rho = rho_max * k as f64 / SAMPLES as f64;
            let poly = VignettingSpec { cos4: false, ..*v }.factor(1.0, rho);
            if !(poly > 0.0) {
                return Err(self.invalid(
                    "camera.vignetting.polynomial",
                    format!("the fall-off factor is {poly} ≤ 0 at ρ = {rho:.3} inside the image"),
                ));
            }
        }
        Ok(())
    }

    fn material(
        &self,
        field: &str,
        m: &RawMaterial,
        colour: Colour,
    ) -> Result<Material, SceneError> {
        let diffuse = self.channels(
            &format!("{field}.diffuse"),
            m.diffuse,
            colour,
            Self::unit_interval,
        )?;
        let specular = match m.specular {
            None => [0.0; 3],
            Some(v) => {
                self.channels(&format!("{field}.specular"), v, colour, Self::unit_interval)?
            }
        };
        let exponent =
            self.non_negative(&format!("{field}.exponent"), m.exponent.unwrap_or(1.0))?;
        Ok(Material {
            diffuse,
            specular,
            exponent,
        })
    }

    fn board(&self, b: &RawBoard, colour: Colour) -> Result<Board, SceneError> {
        let [w, h] = b.inner_corners;
        let size = match (usize::try_from(w), usize::try_from(h)) {
            (Ok(w), Ok(h)) => BoardSize::new(w, h).map_err(|e| e.to_string()),
            _ => Err(format!("must be positive integers, got [{w}, {h}]")),
        }
        .map_err(|m| self.invalid("board.inner_corners", m))?;
        let square = self.positive("board.square_size", b.square_size)?;
        let margin = self.non_negative("board.margin", b.margin.unwrap_or(square))?;
        let dark = self.material("board.dark", &b.dark, colour)?;
        let light = self.material("board.light", &b.light, colour)?;
        let mut board = Board {
            cols: size.cols(),
            rows: size.rows(),
            square,
            margin,
            bow: 0.0,
            dark,
            light,
        };
        let bow = self.finite("board.bow", b.bow.unwrap_or(0.0))?;
        let [x0, _, y0, _] = board.outline();
        let (cx, cy) = board.centre();
        let half_diag = (cx - x0).hypot(cy - y0);
        if bow.abs() > MAX_BOW_FRACTION * half_diag {
            return Err(self.invalid(
                "board.bow",
                format!(
                    "{bow} m is not a slight bow: at most {MAX_BOW_FRACTION} of the board's \
                     half-diagonal ({:.4} m)",
                    MAX_BOW_FRACTION * half_diag
                ),
            ));
        }
        board.bow = bow;
        Ok(board)
    }

    fn lights(&self, l: Option<&RawLights>, colour: Colour) -> Result<Lights, SceneError> {
        let Some(l) = l else {
            return Ok(Lights {
                ambient: [1.0; 3],
                lights: Vec::new(),
            });
        };
        let ambient = match l.ambient {
            None => [0.0; 3],
            Some(v) => self.channels("lights.ambient", v, colour, Self::non_negative)?,
        };
        let n = l.point.len() + l.directional.len();
        if n > MAX_LIGHTS {
            return Err(SceneError::new(
                self.file,
                "lights",
                SceneErrorKind::TooLarge,
                format!("{n} lights; at most {MAX_LIGHTS}"),
            ));
        }
        let frame = |f: Option<RawFrame>| match f {
            None | Some(RawFrame::Camera) => LightFrame::Camera,
            Some(RawFrame::Board) => LightFrame::Board,
        };
        let mut lights = Vec::with_capacity(n);
        for (i, p) in l.point.iter().enumerate() {
            let field = format!("lights.point[{i}]");
            let pos = self.vec3(&format!("{field}.position"), p.position)?;
            lights.push(LightSpec {
                place: LightPlace::Point([pos.x, pos.y, pos.z]),
                intensity: self.channels(
                    &format!("{field}.intensity"),
                    p.intensity,
                    colour,
                    Self::non_negative,
                )?,
                frame: frame(p.frame),
            });
        }
        for (i, d) in l.directional.iter().enumerate() {
            let field = format!("lights.directional[{i}]");
            let dir = self.vec3(&format!("{field}.towards_light"), d.towards_light)?;
            let len = dir.norm();
            if !(len > 0.0) || !len.is_finite() {
                return Err(self.invalid(
                    &format!("{field}.towards_light"),
                    "must be a non-zero direction",
                ));
            }
            let u = dir / len;
            lights.push(LightSpec {
                place: LightPlace::Directional([u.x, u.y, u.z]),
                intensity: self.channels(
                    &format!("{field}.intensity"),
                    d.intensity,
                    colour,
                    Self::non_negative,
                )?,
                frame: frame(d.frame),
            });
        }
        Ok(Lights { ambient, lights })
    }

    fn sensor(&self, s: Option<&RawSensor>) -> Result<Sensor, SceneError> {
        let Some(s) = s else {
            return Ok(Sensor {
                full_well: DEFAULT_FULL_WELL,
                read_noise: 0.0,
                shot_noise: false,
                seed: 0,
            });
        };
        Ok(Sensor {
            full_well: self
                .positive("sensor.full_well", s.full_well.unwrap_or(DEFAULT_FULL_WELL))?,
            read_noise: self.non_negative("sensor.read_noise", s.read_noise.unwrap_or(0.0))?,
            shot_noise: s.shot_noise.unwrap_or(false),
            seed: s.seed.unwrap_or(0),
        })
    }

    fn generator(&self, g: &RawGenerate) -> Result<GeneratorSpec, SceneError> {
        let f = "views.generate";
        if g.count < 1 {
            return Err(self.invalid(
                &format!("{f}.count"),
                format!("must be ≥ 1, got {}", g.count),
            ));
        }
        if g.count as u64 > MAX_VIEWS as u64 {
            return Err(SceneError::new(
                self.file,
                format!("{f}.count"),
                SceneErrorKind::TooLarge,
                format!("{} views is more than the limit of {MAX_VIEWS}", g.count),
            ));
        }
        let dmin = self.positive(&format!("{f}.distance[0]"), g.distance[0])?;
        let dmax = self.positive(&format!("{f}.distance[1]"), g.distance[1])?;
        if dmax < dmin {
            return Err(self.invalid(
                &format!("{f}.distance"),
                format!("[min, max] with max ≥ min, got [{dmin}, {dmax}]"),
            ));
        }
        let tilt = |i: usize| {
            let field = format!("{f}.tilt_deg[{i}]");
            let t = self.non_negative(&field, g.tilt_deg[i])?;
            if t > MAX_TILT_DEG {
                return Err(
                    self.invalid(&field, format!("at most {MAX_TILT_DEG} degrees, got {t}"))
                );
            }
            Ok(t)
        };
        let (tmin, tmax) = (tilt(0)?, tilt(1)?);
        if tmax < tmin {
            return Err(self.invalid(
                &format!("{f}.tilt_deg"),
                format!("[min, max] with max ≥ min, got [{tmin}, {tmax}]"),
            ));
        }
        let roll = self.non_negative(
            &format!("{f}.roll_deg"),
            g.roll_deg.unwrap_or(DEFAULT_ROLL_DEG),
        )?;
        if roll > 180.0 {
            return Err(self.invalid(&format!("{f}.roll_deg"), format!("at most 180, got {roll}")));
        }
        let edge = self.non_negative(
            &format!("{f}.edge_margin_px"),
            g.edge_margin_px.unwrap_or(DEFAULT_EDGE_MARGIN_PX),
        )?;
        Ok(GeneratorSpec {
            count: g.count as usize,
            distance: [dmin, dmax],
            tilt_deg: [tmin, tmax],
            roll_deg: roll,
            seed: g.seed.unwrap_or(0),
            edge_margin_px: edge,
        })
    }

    fn views(
        &self,
        v: &RawViews,
        camera: &CameraSpec,
        board: &Board,
    ) -> Result<(Vec<Rigid3<f64>>, ViewSource), SceneError> {
        match (&v.pose, &v.generate) {
            (Some(_), Some(_)) => Err(self.invalid(
                "views",
                "give either [[views.pose]] or [views.generate], not both",
            )),
            (None, None) => Err(SceneError::new(
                self.file,
                "views",
                SceneErrorKind::MissingField,
                "no views: give [[views.pose]] entries or a [views.generate] table",
            )),
            (Some(poses), None) => {
                if poses.is_empty() {
                    return Err(SceneError::new(
                        self.file,
                        "views.pose",
                        SceneErrorKind::MissingField,
                        "an empty list of poses renders nothing",
                    ));
                }
                if poses.len() > MAX_VIEWS {
                    return Err(SceneError::new(
                        self.file,
                        "views.pose",
                        SceneErrorKind::TooLarge,
                        format!(
                            "{} views is more than the limit of {MAX_VIEWS}",
                            poses.len()
                        ),
                    ));
                }
                let mut out = Vec::with_capacity(poses.len());
                for (i, p) in poses.iter().enumerate() {
                    let field = format!("views.pose[{i}]");
                    let r = self.vec3(&format!("{field}.rvec"), p.rvec)?;
                    let t = self.vec3(&format!("{field}.tvec"), p.tvec)?;
                    out.push(Rigid3::from_rvec_tvec(&r, &t));
                }
                Ok((out, ViewSource::Explicit))
            }
            (None, Some(g)) => {
                let spec = self.generator(g)?;
                let poses =
                    generator::generate(&spec, &camera.camera, camera.width, camera.height, board)
                        .map_err(|u| {
                            SceneError::new(
                                self.file,
                                "views.generate",
                                SceneErrorKind::Unplaceable,
                                u.message,
                            )
                        })?;
                Ok((poses, ViewSource::Generated(spec)))
            }
        }
    }
}

fn channel_camera_message(model: LensModel, e: CoreError) -> String {
    if model == LensModel::Pinhole {
        "the pinhole model has no k1 to shift; use model = \"opencv4\" with zero coefficients"
            .to_owned()
    } else {
        format!(
            "the shifted channel is not a valid {} lens: {e}",
            model.name()
        )
    }
}

/// Checks a deserialised scene and resolves its views.
pub(crate) fn scene(raw: RawScene, file: &Path) -> Result<Scene, SceneError> {
    let c = Checker { file };
    let camera = c.camera(&raw.camera)?;
    let colour = camera.colour;
    let board = c.board(&raw.board, colour)?;
    let background = match &raw.background {
        None => Background {
            radiance: [DEFAULT_BACKGROUND; 3],
            distance: f64::INFINITY,
        },
        Some(b) => Background {
            radiance: c.channels(
                "background.radiance",
                b.radiance,
                colour,
                Checker::non_negative,
            )?,
            distance: match b.distance {
                None => f64::INFINITY,
                Some(d) if d > 0.0 => d,
                Some(d) => {
                    return Err(
                        c.invalid("background.distance", format!("must be positive, got {d}"))
                    );
                }
            },
        },
    };
    let lights = c.lights(raw.lights.as_ref(), colour)?;
    let sensor = c.sensor(raw.sensor.as_ref())?;
    let (views, view_source) = c.views(&raw.views, &camera, &board)?;
    let corners = board.cols * board.rows;
    if views.len().saturating_mul(corners) > MAX_TOTAL_CORNERS {
        return Err(SceneError::new(
            file,
            "views",
            SceneErrorKind::TooLarge,
            format!(
                "{} views of {corners} corners is more than the limit of {MAX_TOTAL_CORNERS} \
                 corners in all",
                views.len()
            ),
        ));
    }
    for (i, pose) in views.iter().enumerate() {
        let field = match view_source {
            ViewSource::Explicit => format!("views.pose[{i}]"),
            ViewSource::Generated(_) => format!("views.generate (view {i})"),
        };
        let seen = observe(&camera.camera, camera.width, camera.height, &board, pose);
        if !seen.front_facing {
            return Err(SceneError::new(
                file,
                field,
                SceneErrorKind::NotVisible,
                format!("board not visible in view {i}: the camera sees the back of the board"),
            ));
        }
        if seen.visible_count() == 0 {
            return Err(SceneError::new(
                file,
                field,
                SceneErrorKind::NotVisible,
                format!(
                    "board not visible in view {i}: none of its {corners} inner corners projects \
                     into the {}x{} image",
                    camera.width, camera.height
                ),
            ));
        }
    }
    Ok(Scene {
        source: file.to_path_buf(),
        camera,
        board,
        background,
        lights,
        sensor,
        views,
        view_source,
    })
}
