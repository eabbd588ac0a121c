//! Shading of the board in one view through the core's Phong model
//! ([`obscura_core::shading::PhongModel`]), for one channel (`f64`) or three ([`Rgb`]).
//!
//! Each square colour is a [`PhongMaterial`] with ambient = diffuse reflectance (matte paper
//! reflects ambient light as it does direct light) and the scene's specular reflectance and
//! exponent, lit by the scene's ambient light and its lights moved into the camera frame. The
//! surface point, its normal (towards the camera side) and the direction to the viewer come
//! from the view's pose; shading is evaluated at the centre of each pixel's footprint.
//!
//! When the result cannot vary over the board — no point light, no specular term, a flat board
//! — the plan marks shading *uniform* and it is evaluated once per view and colour.

use obscura_core::Rigid3;
use obscura_core::linalg::{Point3, Vector3};
use obscura_core::shading::{ActiveTerms, Channels, Light, PhongMaterial, PhongModel, Rgb};

use crate::scene::limits::MAX_LIGHTS;
use crate::scene::{Board, LightFrame, LightPlace, Lights, Material};

/// A set of colour channels the renderer shades at once: `f64` (one) or `Rgb<f64>` (three).
pub trait ChannelSet: Channels<f64> + Send + Sync + 'static {
    /// Number of channels.
    const N: usize;
    /// The value of channel `channel` of a per-channel triple (for `f64`), or the triple.
    fn from_triple(v: [f64; 3], channel: usize) -> Self;
    /// The channels as `f32`, first `N` entries meaningful.
    fn to_f32(self) -> [f32; 3];
}

impl ChannelSet for f64 {
    const N: usize = 1;
    #[inline]
    fn from_triple(v: [f64; 3], channel: usize) -> Self {
        v.get(channel).copied().unwrap_or(0.0)
    }
    #[inline]
    fn to_f32(self) -> [f32; 3] {
        [self as f32, 0.0, 0.0]
    }
}

impl ChannelSet for Rgb<f64> {
    const N: usize = 3;
    #[inline]
    fn from_triple(v: [f64; 3], _channel: usize) -> Self {
        Rgb::new(v[0], v[1], v[2])
    }
    #[inline]
    fn to_f32(self) -> [f32; 3] {
        [self.r as f32, self.g as f32, self.b as f32]
    }
}

/// The Phong model of one material for channel `channel` (ignored for RGB), lit by `lights`
/// placed in the camera frame of `camera_from_board`. Lights beyond the model's capacity were
/// refused by the scene checks.
#[must_use]
pub fn phong_model<C: ChannelSet>(
    material: &Material,
    lights: &Lights,
    camera_from_board: &Rigid3<f64>,
    channel: usize,
) -> Option<PhongModel<f64, C, MAX_LIGHTS>> {
    let kd = C::from_triple(material.diffuse, channel);
    let ks = C::from_triple(material.specular, channel);
    let m = PhongMaterial::try_new(kd, kd, ks, material.exponent).ok()?;
    let mut model = PhongModel::try_new(m, C::from_triple(lights.ambient, channel)).ok()?;
    for l in &lights.lights {
        let intensity = C::from_triple(l.intensity, channel);
        let light = match (l.place, l.frame) {
            (LightPlace::Point(p), LightFrame::Camera) => {
                Light::try_point(Point3::new(p[0], p[1], p[2]), intensity)
            }
            (LightPlace::Point(p), LightFrame::Board) => Light::try_point(
                camera_from_board.transform_point(&Point3::new(p[0], p[1], p[2])),
                intensity,
            ),
            (LightPlace::Directional(d), LightFrame::Camera) => {
                Light::try_directional(Vector3::new(d[0], d[1], d[2]), intensity)
            }
            (LightPlace::Directional(d), LightFrame::Board) => Light::try_directional(
                camera_from_board.transform_vector(&Vector3::new(d[0], d[1], d[2])),
                intensity,
            ),
        }
        .ok()?;
        model.add_light(light).ok()?;
    }
    Some(model)
}

/// The union of the active Phong terms of both materials (pose-independent: activity depends
/// only on reflectances and intensities).
#[must_use]
pub fn active_terms(board: &Board, lights: &Lights, channels: usize) -> ActiveTerms {
    let pose = Rigid3::identity();
    let mut any = ActiveTerms::default();
    for m in [&board.dark, &board.light] {
        for ch in 0..channels {
            if let Some(model) = phong_model::<f64>(m, lights, &pose, ch) {
                let t = model.active_terms();
                any.ambient |= t.ambient;
                any.diffuse |= t.diffuse;
                any.specular |= t.specular;
            }
        }
    }
    any
}

/// The shading of one view for the channel set `C`.
#[derive(Clone, Debug)]
pub struct ViewShading<C: ChannelSet> {
    dark: Option<PhongModel<f64, C, MAX_LIGHTS>>,
    light: Option<PhongModel<f64, C, MAX_LIGHTS>>,
    pose: Rigid3<f64>,
    board: Board,
    /// Radiance of the dark and light squares when shading is uniform (evaluated at the
    /// board's centre).
    pub uniform: [C; 2],
    /// Radiance of the background.
    pub background: C,
}

impl<C: ChannelSet> ViewShading<C> {
    /// The shading of `board` under `lights` from `camera_from_board`, channel `channel` (for
    /// `f64`), with background radiance `background`.
    #[must_use]
    pub fn new(
        board: &Board,
        lights: &Lights,
        background: [f64; 3],
        camera_from_board: &Rigid3<f64>,
        channel: usize,
    ) -> Self {
        let mut s = Self {
            dark: phong_model(&board.dark, lights, camera_from_board, channel),
            light: phong_model(&board.light, lights, camera_from_board, channel),
            pose: *camera_from_board,
            board: *board,
            uniform: [C::splat(0.0); 2],
            background: C::from_triple(background, channel),
        };
        let (cx, cy) = board.centre();
        s.uniform = [s.shade(0, cx, cy), s.shade(1, cx, cy)];
        s
    }

    /// The radiance of material `which` (0 dark, 1 light) at pattern point (u, v): the core's
    /// `PhongModel::shade` at the surface point, with the surface normal and the direction to
    /// the camera. A point where the model has no answer (on a point light) is black.
    #[inline]
    #[must_use]
    pub fn shade(&self, which: usize, u: f64, v: f64) -> C {
        let model = if which == 0 { &self.dark } else { &self.light };
        let Some(model) = model else {
            return C::splat(0.0);
        };
        let p = self.pose.transform_point(&self.board.surface_point(u, v));
        let n = self.pose.transform_vector(&self.board.normal(u, v));
        model.shade(&p, &n, &(-p.coords)).unwrap_or(C::splat(0.0))
    }
}
