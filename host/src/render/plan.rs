//! The effect plan: which stages of the pipeline a scene needs, decided once per scene from its
//! parameters (never per pixel), with the reason for each decision. `obscura render --explain`
//! prints it and `truth.json` records it.
//!
//! An effect the scene does not call for is not computed at all: no defocus pass for a scene
//! without an aperture or within its depth of field, no specular term without a specular
//! coefficient and a light, no per-pixel shading when the shading cannot vary over the board,
//! no noise pass at zero noise, no per-channel geometry for a monochrome camera or one without
//! chromatic aberration, no vignetting pass for a unit factor. A skipped stage leaves the
//! output bit for bit what it would be without that effect's parameters.

use std::fmt::Write as _;

use crate::scene::{ChromaticSpec, Colour, LensSpec, LightPlace, Scene, VignettingSpec};

use super::shading::active_terms;

/// Below this blur radius (pixels) on the whole board a view gets no defocus pass, and a pixel
/// of a blurred view is copied unchanged.
///
/// Why 0.1 px is safe: a uniform disc of radius r is symmetric, so it moves no edge and no
/// corner; its variance per axis is r²/4 = 0.0025 px², 3 % of the 1/12 px² of the pixel's own
/// area sampling, so an edge's rms width grows by 1.5 %; and no pixel changes by more than
/// 0.21·r = 2 % of the local contrast (the largest change, at the kink of an area-sampled edge,
/// is half the disc's mean |x|, 4r/(3π)/2). All of that is below what a corner detector or a
/// calibration can see.
pub const DEFOCUS_MIN_RADIUS_PX: f64 = 0.1;

/// Largest blur radius applied (pixels): larger circles of confusion (a board almost at the
/// lens, a background at infinity behind a close focus) are clamped, which bounds the cost of
/// the gather (≈ 4r evaluations per pixel) and changes nothing a calibration would use.
pub const MAX_BLUR_RADIUS_PX: f64 = 64.0;

/// A stage of the pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Pixel → ray map (once per scene).
    RayMap,
    /// Ray → board intersection and area coverage.
    Board,
    /// Phong shading (ambient and diffuse).
    Shading,
    /// The specular term of the Phong model.
    Specular,
    /// Thin-lens defocus blur.
    Defocus,
    /// Vignetting.
    Vignetting,
    /// Lateral chromatic aberration (per-channel geometry).
    Chromatic,
    /// Shot and read noise.
    Noise,
    /// Exposure, gain and quantisation.
    Quantise,
}

impl Stage {
    /// The stage's name in `--explain` and `truth.json`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::RayMap => "ray_map",
            Self::Board => "board",
            Self::Shading => "shading",
            Self::Specular => "specular",
            Self::Defocus => "defocus",
            Self::Vignetting => "vignetting",
            Self::Chromatic => "chromatic_aberration",
            Self::Noise => "noise",
            Self::Quantise => "quantise",
        }
    }
}

/// One decision of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// The stage.
    pub stage: Stage,
    /// Whether it runs.
    pub run: bool,
    /// Why (or why not), in words.
    pub reason: String,
}

/// The defocus part of a plan.
#[derive(Clone, Debug, PartialEq)]
pub struct DefocusPlan {
    /// The lens.
    pub lens: LensSpec,
    /// Largest blur radius on the board in each view (pixels, unclamped).
    pub view_max_radius_px: Vec<f64>,
}

impl DefocusPlan {
    /// Whether view `k` gets the blur pass.
    #[must_use]
    pub fn runs_in(&self, k: usize) -> bool {
        self.view_max_radius_px
            .get(k)
            .is_some_and(|&r| r >= DEFOCUS_MIN_RADIUS_PX)
    }
}

/// The plan of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct EffectPlan {
    /// Every stage with its decision, in pipeline order.
    pub decisions: Vec<Decision>,
    /// Shading varies over the board (evaluated per pixel).
    pub per_pixel_shading: bool,
    /// The specular term is active.
    pub specular: bool,
    /// The board is bowed.
    pub bowed: bool,
    /// The defocus pass, if any view needs it.
    pub defocus: Option<DefocusPlan>,
    /// Vignetting, if it is not the unit factor.
    pub vignetting: Option<VignettingSpec>,
    /// Chromatic aberration, if the camera is RGB and the shift is not the identity.
    pub chromatic: Option<ChromaticSpec>,
    /// The noise pass runs.
    pub noise: bool,
    /// Largest blur radius on the board in each view (pixels; 0 without a lens).
    pub view_max_radius_px: Vec<f64>,
}

/// The range of camera-frame depths of the board in a view (outline corners for a flat board,
/// where depth is linear; a grid for a bowed one).
fn depth_range(scene: &Scene, k: usize) -> Option<(f64, f64)> {
    let pose = scene.views.get(k)?;
    let board = &scene.board;
    let [x0, x1, y0, y1] = board.outline();
    let n = if board.bow == 0.0 { 2 } else { 9 };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for j in 0..n {
        for i in 0..n {
            let x = x0 + (x1 - x0) * i as f64 / (n - 1) as f64;
            let y = y0 + (y1 - y0) * j as f64 / (n - 1) as f64;
            let z = pose.transform_point(&board.surface_point(x, y)).z;
            lo = lo.min(z);
            hi = hi.max(z);
        }
    }
    Some((lo, hi))
}

/// The largest blur radius (pixels) over depths [lo, hi]: the circle of confusion grows with
/// |Z − o| on either side of the focus distance o, so it is largest at an end.
fn max_radius(lens: &LensSpec, lo: f64, hi: f64) -> f64 {
    let r = |z: f64| {
        if z > 0.0 {
            lens.thin_lens
                .blur_radius_px(z, lens.focus_distance, lens.pixel_pitch)
                .unwrap_or(f64::INFINITY)
        } else {
            f64::INFINITY
        }
    };
    r(lo).max(r(hi))
}

fn decision(stage: Stage, run: bool, reason: impl Into<String>) -> Decision {
    Decision {
        stage,
        run,
        reason: reason.into(),
    }
}

impl EffectPlan {
    /// The plan of `scene`.
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let cam = &scene.camera;
        let channels = cam.colour.channels();
        let mut d = Vec::new();

        // Chromatic aberration first: it decides how many ray maps there are.
        let chromatic = match (cam.colour, cam.chromatic) {
            (Colour::Rgb, Some(ca)) if !ca.is_identity() => Some(ca),
            _ => None,
        };
        let model = cam.camera.model().name();
        let maps = if chromatic.is_some() { 3 } else { 1 };
        d.push(decision(
            Stage::RayMap,
            true,
            format!(
                "{model} unprojection at the {}x{} pixel corners, once for all {} views{}",
                cam.width + 1,
                cam.height + 1,
                scene.views.len(),
                if maps == 3 {
                    " (one map per colour channel)"
                } else {
                    ""
                }
            ),
        ));

        let bowed = scene.board.bow != 0.0;
        d.push(decision(
            Stage::Board,
            true,
            if bowed {
                format!(
                    "bowed board (outer corners {} mm off the plane): ray-paraboloid \
                     intersection; exact area coverage where an edge or corner crosses a pixel",
                    scene.board.bow * 1e3
                )
            } else {
                "flat board: ray-plane intersection; exact area coverage where an edge or \
                 corner crosses a pixel"
                    .to_owned()
            },
        ));

        let terms = active_terms(&scene.board, &scene.lights, channels);
        let lit: Vec<_> = scene
            .lights
            .lights
            .iter()
            .filter(|l| l.intensity.iter().take(channels).any(|&i| i > 0.0))
            .collect();
        let point_lights = lit
            .iter()
            .filter(|l| matches!(l.place, LightPlace::Point(_)))
            .count();
        let per_pixel = terms.specular || (terms.diffuse && (point_lights > 0 || bowed));
        let mut parts = Vec::new();
        if terms.ambient {
            parts.push("ambient".to_owned());
        }
        if terms.diffuse {
            parts.push(format!("diffuse from {} light(s)", lit.len()));
        }
        let what = if parts.is_empty() {
            "no light reaches the board (it renders black)".to_owned()
        } else {
            parts.join(" + ")
        };
        let why = if !per_pixel {
            "uniform per view and colour (directional lights only, no specular term, flat \
             board): evaluated once per view"
                .to_owned()
        } else if terms.specular {
            "per pixel: the specular term depends on the view direction".to_owned()
        } else if point_lights > 0 {
            format!("per pixel: {point_lights} point light(s) make the diffuse term vary")
        } else {
            "per pixel: the bow makes the normal vary".to_owned()
        };
        d.push(decision(Stage::Shading, true, format!("{what}; {why}")));

        d.push(if terms.specular {
            let exps = [scene.board.dark.exponent, scene.board.light.exponent];
            decision(
                Stage::Specular,
                true,
                format!(
                    "k_s > 0 and {} lit light(s); exponents {} (dark), {} (light)",
                    lit.len(),
                    exps[0],
                    exps[1]
                ),
            )
        } else if scene.board.dark.is_matte(channels) && scene.board.light.is_matte(channels) {
            decision(Stage::Specular, false, "k_s = 0 for both square colours")
        } else {
            decision(Stage::Specular, false, "no lit point or directional light")
        });

        let radii: Vec<f64> = (0..scene.views.len())
            .map(|k| match (cam.lens, depth_range(scene, k)) {
                (Some(lens), Some((lo, hi))) => max_radius(&lens, lo, hi),
                _ => 0.0,
            })
            .collect();
        let defocus = match cam.lens {
            None => {
                d.push(decision(
                    Stage::Defocus,
                    false,
                    "no [camera.lens]: an ideal pinhole, everything in focus",
                ));
                None
            }
            Some(lens) => {
                let worst = radii.iter().copied().fold(0.0, f64::max);
                let blurred = radii
                    .iter()
                    .filter(|&&r| r >= DEFOCUS_MIN_RADIUS_PX)
                    .count();
                let optics = format!(
                    "f = {:.2} mm f/{}, focus {} m, pitch {} µm",
                    lens.thin_lens.focal_length() * 1e3,
                    lens.f_number,
                    lens.focus_distance,
                    lens.pixel_pitch * 1e6
                );
                if blurred == 0 {
                    d.push(decision(
                        Stage::Defocus,
                        false,
                        format!(
                            "within the depth of field: largest blur radius on the board \
                             {worst:.3} px < {DEFOCUS_MIN_RADIUS_PX} px ({optics})"
                        ),
                    ));
                    None
                } else {
                    let mut reason = format!(
                        "variable disc blur, radius from each pixel's depth, up to {worst:.2} px \
                         ({optics}); {blurred} of {} views",
                        radii.len()
                    );
                    if blurred < radii.len() {
                        let _ = write!(
                            reason,
                            " (the others stay below {DEFOCUS_MIN_RADIUS_PX} px and are skipped)"
                        );
                    }
                    d.push(decision(Stage::Defocus, true, reason));
                    Some(DefocusPlan {
                        lens,
                        view_max_radius_px: radii.clone(),
                    })
                }
            }
        };

        let vignetting = match cam.vignetting {
            None => {
                d.push(decision(Stage::Vignetting, false, "not configured"));
                None
            }
            Some(v) if v.is_identity() => {
                d.push(decision(
                    Stage::Vignetting,
                    false,
                    "configured with no cos⁴ and a zero polynomial: factor 1 everywhere",
                ));
                None
            }
            Some(v) => {
                let [a1, a2, a3] = v.polynomial;
                d.push(decision(
                    Stage::Vignetting,
                    true,
                    format!(
                        "{}(1 + {a1}ρ² + {a2}ρ⁴ + {a3}ρ⁶), one factor map for the scene",
                        if v.cos4 { "cos⁴θ × " } else { "" }
                    ),
                ));
                Some(v)
            }
        };

        d.push(match (cam.colour, cam.chromatic, chromatic) {
            (_, _, Some(ca)) => decision(
                Stage::Chromatic,
                true,
                format!(
                    "red: focal ×{}, k1 {:+}; blue: focal ×{}, k1 {:+}; each channel rendered \
                     through its own camera",
                    ca.red.scale, ca.red.k1, ca.blue.scale, ca.blue.k1
                ),
            ),
            (Colour::Mono, Some(_), None) => decision(
                Stage::Chromatic,
                false,
                "configured, but the camera is monochrome: no per-channel work",
            ),
            (Colour::Mono, None, None) => decision(
                Stage::Chromatic,
                false,
                "monochrome camera: no per-channel work",
            ),
            (Colour::Rgb, Some(_), None) => decision(
                Stage::Chromatic,
                false,
                "configured with unit scales and zero k1: all channels share one geometry",
            ),
            (Colour::Rgb, None, None) => decision(
                Stage::Chromatic,
                false,
                "not configured: all channels share one geometry",
            ),
        });

        let s = &scene.sensor;
        let noise = !s.is_noiseless();
        d.push(if noise {
            let mut parts = Vec::new();
            if s.shot_noise {
                parts.push(format!("shot noise (full well {} e⁻)", s.full_well));
            }
            if s.read_noise > 0.0 {
                parts.push(format!("read noise {} e⁻ rms", s.read_noise));
            }
            decision(
                Stage::Noise,
                true,
                format!("{}, seed {}", parts.join(" + "), s.seed),
            )
        } else {
            decision(Stage::Noise, false, "read noise 0 and shot noise off")
        });

        d.push(decision(
            Stage::Quantise,
            true,
            format!(
                "{}-bit {}, exposure {}, gain {}",
                cam.bit_depth.bits(),
                cam.colour.name(),
                cam.exposure,
                cam.gain
            ),
        ));

        Self {
            decisions: d,
            per_pixel_shading: per_pixel,
            specular: terms.specular,
            bowed,
            defocus,
            vignetting,
            chromatic,
            noise,
            view_max_radius_px: radii,
        }
    }

    /// The plan as text, one line per stage (`run`/`skip`, name, reason).
    #[must_use]
    pub fn explain(&self) -> String {
        let mut s = String::new();
        for d in &self.decisions {
            let _ = writeln!(
                s,
                "  {:<4}  {:<20}  {}",
                if d.run { "run" } else { "skip" },
                d.stage.name(),
                d.reason
            );
        }
        s
    }

    /// Whether `stage` runs.
    #[must_use]
    pub fn runs(&self, stage: Stage) -> bool {
        self.decisions.iter().any(|d| d.stage == stage && d.run)
    }

    /// A short label of the optional stages that run, e.g. `specular+defocus` (`plain` if none).
    #[must_use]
    pub fn label(&self) -> String {
        let optional = [
            Stage::Specular,
            Stage::Defocus,
            Stage::Vignetting,
            Stage::Chromatic,
            Stage::Noise,
        ];
        let mut parts: Vec<&str> = optional
            .iter()
            .filter(|s| self.runs(**s))
            .map(|s| s.name())
            .collect();
        if self.per_pixel_shading && !self.specular {
            parts.insert(0, "per_pixel_shading");
        }
        if self.bowed {
            parts.insert(0, "bow");
        }
        if parts.is_empty() {
            "plain".to_owned()
        } else {
            parts.join("+")
        }
    }
}
