//! The raw TOML schema: `serde` structs that mirror the file field by field. Every struct
//! denies unknown keys; ranges are checked afterwards by [`super::validate`], which turns this
//! into a [`super::Scene`].

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

/// A value per colour channel as written in the file: one number (grey, or the same for every
/// channel) or an `[r, g, b]` array.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum ChannelValue {
    /// One number.
    Grey(f64),
    /// `[r, g, b]`.
    Rgb([f64; 3]),
}

impl<'de> Deserialize<'de> for ChannelValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ChannelValue;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number or an [r, g, b] array of three numbers")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ChannelValue, E> {
                Ok(ChannelValue::Grey(v))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ChannelValue, E> {
                Ok(ChannelValue::Grey(v as f64))
            }
            #[allow(clippy::cast_precision_loss)]
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ChannelValue, E> {
                Ok(ChannelValue::Grey(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ChannelValue, A::Error> {
                let mut out = [0.0; 3];
                for (i, slot) in out.iter_mut().enumerate() {
                    *slot = seq
                        .next_element::<f64>()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<f64>()?.is_some() {
                    return Err(de::Error::invalid_length(4, &self));
                }
                Ok(ChannelValue::Rgb(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// What an array of the wrong length was expected to be.
struct ArrayOf(usize);

impl de::Expected for ArrayOf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "an array of {} values", self.0)
    }
}

/// A fixed-size array that must have exactly `N` elements (serde's own array impl lets the
/// TOML deserialiser drop extra elements silently).
fn exact<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v = Vec::<T>::deserialize(d)?;
    let n = v.len();
    v.try_into()
        .map_err(|_| de::Error::invalid_length(n, &ArrayOf(N)))
}

/// [`exact`] for an optional field (use with `#[serde(default)]`).
fn exact_opt<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    exact(d).map(Some)
}

/// Mono or RGB.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawColour {
    Mono,
    Rgb,
}

/// The frame a light is fixed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawFrame {
    Camera,
    Board,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    pub camera: RawCamera,
    pub board: RawBoard,
    pub background: Option<RawBackground>,
    pub lights: Option<RawLights>,
    pub sensor: Option<RawSensor>,
    pub views: RawViews,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCamera {
    #[serde(deserialize_with = "exact")]
    pub image_size: [i64; 2],
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub skew: Option<f64>,
    pub model: String,
    #[serde(default)]
    pub distortion: Vec<f64>,
    pub colour: Option<RawColour>,
    pub bit_depth: Option<i64>,
    pub exposure: Option<f64>,
    pub gain: Option<f64>,
    pub lens: Option<RawLens>,
    pub vignetting: Option<RawVignetting>,
    pub chromatic_aberration: Option<RawChromatic>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLens {
    pub pixel_pitch: f64,
    pub f_number: f64,
    pub focus_distance: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVignetting {
    pub cos4: Option<bool>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub polynomial: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawChromatic {
    pub red_scale: Option<f64>,
    pub blue_scale: Option<f64>,
    pub red_k1: Option<f64>,
    pub blue_k1: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBoard {
    #[serde(deserialize_with = "exact")]
    pub inner_corners: [i64; 2],
    pub square_size: f64,
    pub margin: Option<f64>,
    pub dark: RawMaterial,
    pub light: RawMaterial,
    pub bow: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMaterial {
    pub diffuse: ChannelValue,
    pub specular: Option<ChannelValue>,
    pub exponent: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBackground {
    pub radiance: ChannelValue,
    pub distance: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLights {
    pub ambient: Option<ChannelValue>,
    #[serde(default)]
    pub point: Vec<RawPointLight>,
    #[serde(default)]
    pub directional: Vec<RawDirectionalLight>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPointLight {
    #[serde(deserialize_with = "exact")]
    pub position: [f64; 3],
    pub intensity: ChannelValue,
    pub frame: Option<RawFrame>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDirectionalLight {
    #[serde(deserialize_with = "exact")]
    pub towards_light: [f64; 3],
    pub intensity: ChannelValue,
    pub frame: Option<RawFrame>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSensor {
    pub full_well: Option<f64>,
    pub read_noise: Option<f64>,
    pub shot_noise: Option<bool>,
    pub seed: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawViews {
    pub pose: Option<Vec<RawPose>>,
    pub generate: Option<RawGenerate>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPose {
    #[serde(deserialize_with = "exact")]
    pub rvec: [f64; 3],
    #[serde(deserialize_with = "exact")]
    pub tvec: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGenerate {
    pub count: i64,
    #[serde(deserialize_with = "exact")]
    pub distance: [f64; 2],
    #[serde(deserialize_with = "exact")]
    pub tilt_deg: [f64; 2],
    pub roll_deg: Option<f64>,
    pub seed: Option<u64>,
    pub edge_margin_px: Option<f64>,
}
