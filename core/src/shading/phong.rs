//! Phong's reflection model: [`PhongMaterial`] and [`PhongModel`].
//!
//! At a surface point with normal n, seen from the direction v_r (towards the viewer) and lit
//! by lights i of intensity L_i from the directions v_i (towards each light):
//!
//! ```text
//! I = k_a·L_a + Σᵢ L_i·( k_d·max(0, v_i·n) + k_s·max(0, v_r·s_i)^k_e ),   s_i = (2nnᵀ − I)·v_i
//! ```
//!
//! with unit n, v_i, v_r (the model normalises them); products of channel values are
//! channel-wise. Rules that keep it physical and NaN-free (hard-cases PHONG-1…4):
//!
//! - a light below the surface (v_i·n ≤ 0) contributes **nothing**, neither diffuse nor
//!   specular: the mirror direction of a light below the horizon can point at the viewer, which
//!   would light the unlit side;
//! - a viewer below the surface (v_r·n ≤ 0) sees no specular highlight: the model is
//!   one-sided (a renderer of two-sided surfaces flips n towards the viewer first);
//! - v_i·n is clamped to ≤ 1 and the lobe is evaluated without `pow` of a negative or
//!   overshooting base (see [`crate::shading::lobe`]), so each term is in
//!   [0, k·L]: the output is in [0, k_a·L_a + Σ (k_d + k_s)·L_i], and with k_a ≤ 1 and
//!   k_d + k_s ≤ 1 in [0, total light];
//! - the light opposite the viewer (v_i = −v_r) gives no highlight (it is below the surface
//!   whenever the viewer is above it), and no half-vector is ever formed (Blinn's
//!   normalize(v_i + v_r) is 0/0 there).
//!
//! **Cost.** A [`PhongModel`] knows which terms can be non-zero ([`ActiveTerms`]): the
//! ambient term needs k_a ≠ 0 and L_a ≠ 0, the diffuse and specular terms need k_d ≠ 0 or
//! k_s ≠ 0 and at least one light that is not dark. [`PhongModel::shade`] skips inactive
//! terms entirely (no reflection, no lobe, no normalisation of the view direction without a
//! specular term), and a renderer can ask [`PhongModel::active_terms`] to skip a whole pass.

use crate::error::{Error, Result};
use crate::linalg::{Point3, Vector3, all_finite, max_abs, try_normalize};
use crate::math::Real;
use crate::shading::channels::Channels;
use crate::shading::light::Light;
use crate::shading::lobe::{one_minus_cos_unit, reflect_unit, specular_lobe};

/// The reflectances of a Phong surface and its shininess.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PhongMaterial<S: Real, C: Channels<S>> {
    ambient: C,
    diffuse: C,
    specular: C,
    exponent: S,
}

impl<S: Real, C: Channels<S>> PhongMaterial<S, C> {
    /// A material with ambient, diffuse and specular reflectances k_a, k_d, k_s (per channel)
    /// and the specular exponent (shininess) k_e.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a reflectance channel that is negative or not finite,
    /// or an exponent that is negative or not finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::shading::{PhongMaterial, Rgb};
    /// let plastic = PhongMaterial::try_new(
    ///     Rgb::gray(0.05_f32), Rgb::new(0.6, 0.1, 0.1), Rgb::gray(0.3), 32.0,
    /// ).unwrap();
    /// assert!(plastic.has_specular());
    /// assert!(PhongMaterial::try_new(0.1_f32, 0.5, 0.2, -1.0).is_err());
    /// ```
    pub fn try_new(ambient: C, diffuse: C, specular: C, exponent: S) -> Result<Self> {
        let valid = ambient.is_non_negative_finite()
            && diffuse.is_non_negative_finite()
            && specular.is_non_negative_finite()
            && exponent >= S::ZERO
            && exponent.is_finite();
        if !valid {
            return Err(Error::InvalidParameter);
        }
        Ok(Self {
            ambient,
            diffuse,
            specular,
            exponent,
        })
    }

    /// k_a.
    #[inline]
    #[must_use]
    pub fn ambient(&self) -> C {
        self.ambient
    }

    /// k_d.
    #[inline]
    #[must_use]
    pub fn diffuse(&self) -> C {
        self.diffuse
    }

    /// k_s.
    #[inline]
    #[must_use]
    pub fn specular(&self) -> C {
        self.specular
    }

    /// k_e.
    #[inline]
    #[must_use]
    pub fn exponent(&self) -> S {
        self.exponent
    }

    /// `true` unless k_a = 0 in every channel.
    #[inline]
    #[must_use]
    pub fn has_ambient(&self) -> bool {
        !self.ambient.is_all_zero()
    }

    /// `true` unless k_d = 0 in every channel.
    #[inline]
    #[must_use]
    pub fn has_diffuse(&self) -> bool {
        !self.diffuse.is_all_zero()
    }

    /// `true` unless k_s = 0 in every channel.
    #[inline]
    #[must_use]
    pub fn has_specular(&self) -> bool {
        !self.specular.is_all_zero()
    }
}

/// Which terms of a [`PhongModel`] can contribute (a `false` term is exactly 0 everywhere and
/// is skipped).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ActiveTerms {
    /// k_a·L_a ≠ 0.
    pub ambient: bool,
    /// k_d ≠ 0 and some light is not dark.
    pub diffuse: bool,
    /// k_s ≠ 0 and some light is not dark.
    pub specular: bool,
}

impl ActiveTerms {
    /// `true` if any per-light term is active (the light loop is needed).
    #[inline]
    #[must_use]
    pub const fn any_light_term(&self) -> bool {
        self.diffuse || self.specular
    }
}

/// A material lit by an ambient light and up to `N` point or directional lights.
#[derive(Clone, Debug, PartialEq)]
pub struct PhongModel<S: Real, C: Channels<S>, const N: usize> {
    material: PhongMaterial<S, C>,
    ambient_light: C,
    lights: heapless::Vec<Light<S, C>, N>,
    active: ActiveTerms,
}

impl<S: Real, C: Channels<S>, const N: usize> PhongModel<S, C, N> {
    /// A model with `material`, the ambient light L_a = `ambient_light` and no lights yet.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an ambient channel that is negative or not finite.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::shading::{PhongMaterial, PhongModel};
    /// let m = PhongMaterial::try_new(0.1_f32, 0.6, 0.3, 20.0).unwrap();
    /// let model = PhongModel::<f32, f32, 4>::try_new(m, 1.0).unwrap();
    /// assert!(model.active_terms().ambient && !model.has_specular()); // no lights yet
    /// ```
    pub fn try_new(material: PhongMaterial<S, C>, ambient_light: C) -> Result<Self> {
        if !ambient_light.is_non_negative_finite() {
            return Err(Error::InvalidParameter);
        }
        let mut model = Self {
            material,
            ambient_light,
            lights: heapless::Vec::new(),
            active: ActiveTerms::default(),
        };
        model.update_active();
        Ok(model)
    }

    /// Adds a light; when all `N` slots are taken, hands the light back.
    ///
    /// # Errors
    /// `Err(light)` when the model is full.
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::Vector3;
    /// use obscura_core::shading::{Light, PhongMaterial, PhongModel};
    /// let m = PhongMaterial::try_new(0.1_f64, 0.6, 0.3, 20.0).unwrap();
    /// let mut model = PhongModel::<f64, f64, 1>::try_new(m, 1.0).unwrap();
    /// let sun = Light::try_directional(Vector3::new(0.0, 0.0, 1.0), 1.0).unwrap();
    /// assert!(model.add_light(sun).is_ok());
    /// assert_eq!(model.add_light(sun), Err(sun)); // capacity 1
    /// assert!(model.has_specular());
    /// ```
    pub fn add_light(&mut self, light: Light<S, C>) -> core::result::Result<(), Light<S, C>> {
        self.lights.push(light)?;
        self.update_active();
        Ok(())
    }

    /// Removes every light.
    pub fn clear_lights(&mut self) {
        self.lights.clear();
        self.update_active();
    }

    /// Replaces the material.
    pub fn set_material(&mut self, material: PhongMaterial<S, C>) {
        self.material = material;
        self.update_active();
    }

    /// The material.
    #[inline]
    #[must_use]
    pub fn material(&self) -> &PhongMaterial<S, C> {
        &self.material
    }

    /// L_a.
    #[inline]
    #[must_use]
    pub fn ambient_light(&self) -> C {
        self.ambient_light
    }

    /// The lights, in the order they were added.
    #[inline]
    #[must_use]
    pub fn lights(&self) -> &[Light<S, C>] {
        &self.lights
    }

    /// Which terms can contribute.
    #[inline]
    #[must_use]
    pub fn active_terms(&self) -> ActiveTerms {
        self.active
    }

    /// `true` if the specular term can contribute (k_s ≠ 0 and some light is not dark):
    /// when `false`, the view direction does not matter and the caller may skip computing
    /// it.
    #[inline]
    #[must_use]
    pub fn has_specular(&self) -> bool {
        self.active.specular
    }

    /// `true` if the diffuse term can contribute (k_d ≠ 0 and some light is not dark).
    #[inline]
    #[must_use]
    pub fn has_diffuse(&self) -> bool {
        self.active.diffuse
    }

    fn update_active(&mut self) {
        let lit = self.lights.iter().any(|l| !l.intensity().is_all_zero());
        self.active = ActiveTerms {
            ambient: self.material.has_ambient() && !self.ambient_light.is_all_zero(),
            diffuse: lit && self.material.has_diffuse(),
            specular: lit && self.material.has_specular(),
        };
    }

    /// The reflected intensity at `position` with surface normal `normal`, seen from the
    /// direction `to_viewer` (both any non-zero length), by the formula and rules of the
    /// [module docs](self). Each active term is computed; inactive ones are skipped.
    ///
    /// Accuracy: the light and view directions are normalised once; 1 − cos α of the lobe is
    /// formed as ‖v_r − s_i‖²/2 (no cancellation), so the specular term keeps a relative
    /// error of a few ε·(1 + k_e·α) even for large exponents (hard-cases PHONG-3).
    ///
    /// # Errors
    /// - [`Error::NotFinite`] for a non-finite input.
    /// - [`Error::ZeroVector`] for a zero normal or view direction, or a `position` that
    ///   coincides with an active point light (its direction is undefined).
    ///
    /// # Examples
    /// ```
    /// use obscura_core::linalg::{Point3, Vector3};
    /// use obscura_core::shading::{Light, PhongMaterial, PhongModel, Rgb};
    /// let m = PhongMaterial::try_new(Rgb::gray(0.1_f32), Rgb::gray(0.5), Rgb::gray(0.4), 10.0)
    ///     .unwrap();
    /// let mut model = PhongModel::<f32, Rgb<f32>, 2>::try_new(m, Rgb::gray(1.0)).unwrap();
    /// model.add_light(Light::try_directional(Vector3::new(0.0, 0.0, 1.0), Rgb::gray(1.0))
    ///     .unwrap()).unwrap();
    /// let n = Vector3::new(0.0, 0.0, 1.0);
    /// // Light, normal and viewer aligned: ambient + diffuse + full highlight.
    /// let c = model.shade(&Point3::origin(), &n, &n).unwrap();
    /// assert!((c.r - 1.0).abs() < 1e-6);
    /// // The light below the surface: only the ambient term remains.
    /// let below = model.shade(&Point3::origin(), &(-n), &(-n)).unwrap();
    /// assert_eq!(below, Rgb::gray(0.1));
    /// ```
    pub fn shade(
        &self,
        position: &Point3<S>,
        normal: &Vector3<S>,
        to_viewer: &Vector3<S>,
    ) -> Result<C> {
        if !all_finite(&position.coords) || !all_finite(normal) || !all_finite(to_viewer) {
            return Err(Error::NotFinite);
        }
        if max_abs(normal) == S::ZERO || max_abs(to_viewer) == S::ZERO {
            return Err(Error::ZeroVector);
        }
        let ambient = self.material.ambient.modulate(self.ambient_light);
        let mut total = if self.active.ambient {
            ambient
        } else {
            C::splat(S::ZERO)
        };
        if !self.active.any_light_term() {
            return Ok(total);
        }
        let n = try_normalize(normal)?;
        let view = if self.active.specular {
            let v = try_normalize(to_viewer)?;
            // One-sided surface: no highlight seen from below (hard-cases PHONG-4).
            if n.dot(&v) > S::ZERO { Some(v) } else { None }
        } else {
            None
        };
        for light in &self.lights {
            let intensity = light.intensity();
            if intensity.is_all_zero() {
                continue;
            }
            let l = light.direction_from(position)?;
            let cos_i = n.dot(&l);
            // A light on or below the horizon lights nothing (hard-cases PHONG-1).
            if !(cos_i > S::ZERO) {
                continue;
            }
            let cos_i = cos_i.min(S::ONE);
            let mut weight = if self.active.diffuse {
                self.material.diffuse * cos_i
            } else {
                C::splat(S::ZERO)
            };
            let mut lobe = S::ZERO;
            if let Some(v) = view.as_ref() {
                let s = reflect_unit(&l, &n);
                lobe = specular_lobe(one_minus_cos_unit(v, &s), self.material.exponent);
                weight = weight + self.material.specular * lobe;
            }
            total = total
                + if weight.max_channel().is_finite() {
                    intensity.modulate(weight)
                } else {
                    // k_d·cos + k_s·lobe overflowed (reflectances near MAX): a zero channel of the
                    // light times that ∞ would be NaN. Scale the light first; each product is then
                    // finite or +∞, never 0·∞, and the sum of non-negative terms is never NaN.
                    let diffuse = if self.active.diffuse {
                        (intensity * cos_i).modulate(self.material.diffuse)
                    } else {
                        C::splat(S::ZERO)
                    };
                    diffuse + (intensity * lobe).modulate(self.material.specular)
                };
        }
        Ok(total)
    }
}

#[cfg(feature = "defmt")]
impl<S: Real, C: Channels<S>, const N: usize> defmt::Format for PhongModel<S, C, N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "PhongModel {{ material: {}, ambient_light: {}, lights: {}, active: {} }}",
            self.material,
            self.ambient_light,
            self.lights.as_slice(),
            self.active
        );
    }
}
