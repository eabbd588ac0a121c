//! Shading: Phong's reflection model for monochrome and RGB light.
//!
//! - [`channels`]: what a light intensity or a reflectance is — a scalar (monochrome) or an
//!   [`Rgb`] triple — through the [`Channels`] trait.
//! - [`light`]: point and directional [`Light`]s.
//! - [`lobe`]: the numerics of the specular term — mirror reflection and the cosine lobe
//!   max(0, cos α)ᵏ without `pow` of a negative base, accurate for large exponents.
//! - [`phong`]: the model itself, a [`PhongMaterial`] lit by a fixed-capacity set of lights
//!   in a [`PhongModel`], which reports which terms are active so a renderer can skip work.
//!
//! Directions are in whatever frame the caller uses consistently (world or camera); they need
//! not be unit length: the model normalises them.

pub mod channels;
pub mod light;
pub mod lobe;
pub mod phong;

pub use channels::{Channels, Rgb};
pub use light::{Light, LightKind};
pub use phong::{ActiveTerms, PhongMaterial, PhongModel};
