//! The pointwise end of the pipeline: vignetting, exposure, noise, gain and quantisation.
//!
//! For a radiance L at a pixel with vignetting factor V (1 without vignetting), the fraction of
//! the full well reached is s = exposure·L·V. With noise, the s·FW photo-electrons become a
//! Poisson count (shot noise) and read noise N(0, σ_r²) electrons is added; the code value is
//! then round(gain·s′·(2ᵇ − 1)) clipped to [0, 2ᵇ − 1] (saturation), s′ the noisy fraction.
//! Without noise the code is round(L·V·exposure·gain·(2ᵇ − 1)).

use rayon::prelude::*;

use super::noise::PixelRng;
use super::raymap::RayMap;
use crate::scene::{Scene, VignettingSpec};

/// The per-pixel vignetting factor map of a scene (row-major, `width × height`): the factor of
/// [`VignettingSpec::factor`] at the pixel's ray (the normalised mean of its four corner rays)
/// and its distance from the principal point over half the image diagonal. A pixel without a
/// ray gets 0.
#[must_use]
pub fn vignetting_map(spec: &VignettingSpec, scene: &Scene, rays: &RayMap) -> Vec<f32> {
    let cam = &scene.camera;
    let (w, h) = (cam.width, cam.height);
    let (cx, cy) = (cam.camera.pinhole.cx(), cam.camera.pinhole.cy());
    let half_diag = 0.5 * (w as f64).hypot(h as f64);
    let mut map = vec![0.0f32; w * h];
    map.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let (top, bot) = (rays.row(y), rays.row(y + 1));
        for (x, slot) in row.iter_mut().enumerate() {
            let mut d = [0.0f64; 3];
            let mut ok = true;
            for r in [top.get(x), top.get(x + 1), bot.get(x), bot.get(x + 1)] {
                match r {
                    Some(r) if !r[0].is_nan() => {
                        for (acc, c) in d.iter_mut().zip(r) {
                            *acc += f64::from(*c);
                        }
                    }
                    _ => ok = false,
                }
            }
            if !ok {
                continue;
            }
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let cos_theta = if len > 0.0 { d[2] / len } else { 0.0 };
            let rho = (x as f64 - cx).hypot(y as f64 - cy) / half_diag;
            *slot = spec.factor(cos_theta, rho).max(0.0) as f32;
        }
    });
    map
}

/// The pointwise stage of one scene.
#[derive(Clone, Copy, Debug)]
pub struct SensorStage<'a> {
    width: usize,
    stride: usize,
    exposure: f64,
    gain: f64,
    max_code: f64,
    full_well: f64,
    read_noise: f64,
    shot: bool,
    noise: bool,
    seed: u64,
    vignette: Option<&'a [f32]>,
}

impl<'a> SensorStage<'a> {
    /// The stage of `scene`; `noise` and `vignette` as the plan decided.
    #[must_use]
    pub fn new(scene: &Scene, noise: bool, vignette: Option<&'a [f32]>) -> Self {
        let cam = &scene.camera;
        Self {
            width: cam.width,
            stride: cam.colour.channels(),
            exposure: cam.exposure,
            gain: cam.gain,
            max_code: f64::from(cam.bit_depth.max_code()),
            full_well: scene.sensor.full_well,
            read_noise: scene.sensor.read_noise,
            shot: scene.sensor.shot_noise,
            noise,
            seed: scene.sensor.seed,
            vignette,
        }
    }

    /// Converts the radiances of rows `y0..` of view `view` (`radiance`, interleaved) to code
    /// values in `codes` (same layout).
    pub fn run(&self, view: usize, y0: usize, radiance: &[f32], codes: &mut [u16]) {
        let scale = self.exposure * self.gain * self.max_code;
        let first = y0 * self.width;
        if !self.noise {
            // The common case: a pure scale per sample (and the vignetting factor per pixel).
            match self.vignette {
                None => {
                    for (c, &l) in codes.iter_mut().zip(radiance) {
                        *c = quantise(f64::from(l) * scale, self.max_code);
                    }
                }
                Some(map) => {
                    let factors = map.get(first..).unwrap_or(&[]);
                    let pixels = radiance
                        .chunks_exact(self.stride)
                        .zip(codes.chunks_exact_mut(self.stride));
                    for ((l, c), &f) in pixels.zip(factors) {
                        for (c, &l) in c.iter_mut().zip(l) {
                            *c = quantise(f64::from(l) * f64::from(f) * scale, self.max_code);
                        }
                    }
                }
            }
            return;
        }
        let pixels = radiance
            .chunks_exact(self.stride)
            .zip(codes.chunks_exact_mut(self.stride))
            .enumerate();
        for (i, (l, c)) in pixels {
            let index = first + i;
            let v = self
                .vignette
                .and_then(|m| m.get(index))
                .map_or(1.0, |&f| f64::from(f));
            for (ch, (&l, code)) in l.iter().zip(c.iter_mut()).enumerate() {
                let lv = f64::from(l) * v;
                let mut rng = PixelRng::new(self.seed, view as u64, ch as u64, index as u64);
                let mean = self.exposure * lv * self.full_well;
                let e = if self.shot {
                    rng.shot_plus_read(mean, self.read_noise)
                } else {
                    mean + self.read_noise * rng.gaussian()
                };
                *code = quantise(
                    e / self.full_well * self.gain * self.max_code,
                    self.max_code,
                );
            }
        }
    }
}

/// round(clamp(dn, 0, max)) (halves up), NaN → 0; `x + ½` truncated, as `f64::round` is a
/// library call on baseline x86-64.
#[inline(always)]
fn quantise(dn: f64, max: f64) -> u16 {
    // f64::max returns the other operand for NaN.
    (dn.max(0.0).min(max) + 0.5) as u16
}
