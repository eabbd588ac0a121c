//! What the twins say about the calibration: each free parameter's bias and spread against the
//! twin's truth beside the calibration's σ, the projection error over the image beside the
//! linearised projection uncertainty, and the verdict.
//!
//! # Parameters
//! For each parameter the calibration estimated, over the R runs that calibrated: bias = the
//! mean of (estimate − truth), spread = their standard deviation (R − 1 in the denominator),
//! σ = the calibration's standard deviation (the camera file's, else the re-calibration's).
//! The twin predicts the calibration's own error to lie in the 95 % prediction interval
//! bias ± t·spread·√(1 + 1/R), t the 97.5 % quantile of Student's t with R − 1 degrees of
//! freedom ([`t_quantile_975`]): the interval of one more draw from the runs' (Gaussian)
//! distribution whose mean and spread are themselves estimated from R runs — with R = 8 it is
//! 2.52·spread wide each way where 1.96·spread would cover only ≈ 89 %. As far as the twin is
//! the photos' world.
//!
//! # Projection error
//! On the [`ComparisonGrid`] of the image (every pixel centre of a 64-column lattice, corner
//! to corner), each run's error at pixel q is where the fixed point of q lands in the run's
//! calibration minus q: q's ray through the twin's camera (at infinity), carried into every
//! board's frame by the twin's poses, back by the run's poses, averaged over the boards and
//! projected by the run's camera ([`reprojected_pixel`]: the gauge of mrcal's mean-frames
//! uncertainty, so that it can be set beside it). Over the runs: the RMS over the image, the
//! largest per-pixel RMS and at the image's worst corner, and the RMS of the per-pixel mean
//! (the bias). Beside it the linearised prediction at the same pixels from the calibration's
//! covariance ([`pixel_covariances`]): √tr Cov(q), the RMS length of the 2-D error it predicts,
//! RMS over the image and at its worst. Their ratio is what σ misses: detector bias under the
//! photos' blur and lighting, noise that is not Gaussian and independent — but never a lens
//! model that does not fit, because the twin renders the fitted model.
//!
//! A view whose pose in a run differs from the twin's by more than [`POSE_MISMATCH_RAD`] or
//! [`POSE_MISMATCH_SQUARES`] (a partial board labelled at another offset of the board, a
//! rigid shift its pose absorbs) is left out of that run's mean over the boards.

use std::fmt::Write as _;

use serde::Serialize;
use serde::ser::{SerializeMap as _, Serializer};

use crate::calibrate::Calibration;
use crate::calibrate::pose::Pose;
use crate::calibrate::problem::State;
use crate::calibrate::uncertainty::{
    UncertaintyError, pixel_covariances, poses_of, reprojected_pixel,
};
use crate::compare::ComparisonGrid;

/// A run's pose of a view differing from the twin's by more than this rotation (rad) is a
/// relabelled partial board, not an estimate of the same pose.
pub const POSE_MISMATCH_RAD: f64 = 0.1;
/// … or by more than this many squares of translation.
pub const POSE_MISMATCH_SQUARES: f64 = 0.5;
/// The normal quantile of a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;
/// The 97.5 % quantiles of Student's t with 1 to 4 degrees of freedom (tabulated: the
/// expansion of [`t_quantile_975`] is good to 1e-3 only from 5 on).
const T975_SMALL: [f64; 4] = [12.706_204_736, 4.302_652_730, 3.182_446_305, 2.776_445_105];

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom (two-sided 95 %): exact
/// values for 1–4, else the Cornish–Fisher expansion in 1/ν around the normal quantile z,
/// t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴ with g₁ = (z³ + z)/4, g₂ = (5z⁵ + 16z³ + 3z)/96,
/// g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384, g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160
/// (error < 3e-4 at ν = 5, falling as ν⁻⁵). `dof` 0 gives infinity.
///
/// ```
/// use obscura::twin::summary::{Z95, t_quantile_975};
/// assert!((t_quantile_975(5) - 2.570_582).abs() < 5e-4);
/// assert!((t_quantile_975(15) - 2.131_450).abs() < 1e-5);
/// assert!((t_quantile_975(1_000_000) - Z95).abs() < 1e-5);
/// ```
#[must_use]
pub fn t_quantile_975(dof: usize) -> f64 {
    if dof == 0 {
        return f64::INFINITY;
    }
    if let Some(t) = T975_SMALL.get(dof - 1) {
        return *t;
    }
    let z = Z95;
    let nu = dof as f64;
    let z2 = z * z;
    let g1 = (z2 + 1.0) * z / 4.0;
    let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    z + g1 / nu + g2 / (nu * nu) + g3 / nu.powi(3) + g4 / nu.powi(4)
}

/// The half-width factor of the 95 % prediction interval from `runs` runs (module docs):
/// t(R − 1)·√(1 + 1/R); infinite with fewer than 2 runs.
#[must_use]
pub fn prediction_factor(runs: usize) -> f64 {
    if runs < 2 {
        return f64::INFINITY;
    }
    t_quantile_975(runs - 1) * (1.0 + 1.0 / runs as f64).sqrt()
}

/// The two-sided miss probability of the 95 % intervals and ellipses.
const ALPHA95: f64 = 0.05;

/// The squared radius r² of the 95 % prediction ellipse of one more 2-D draw from `runs`
/// Gaussian draws whose mean m and covariance S (R − 1 in the denominator) are estimated from
/// those draws: the new draw x satisfies (x − m)ᵀ S⁻¹ (x − m) ≤ r² with probability 0.95.
/// Hotelling's prediction region, r² = 2(R − 1)(R + 1)/(R(R − 2)) · F₂,R−2(0.95), with the
/// closed-form quantile of F with 2 numerator degrees of freedom F₂,k(1 − α) =
/// (k/2)(α^(−2/k) − 1), so r² = (R² − 1)/R · (α^(−2/(R − 2)) − 1). It falls to χ²₂(0.95) =
/// 2 ln 20 ≈ 5.99 for many runs (20.3 at R = 6: the ellipse of few runs is wide); infinite
/// with fewer than 3 runs (a 2-D spread needs 3).
///
/// ```
/// use obscura::twin::summary::prediction_radius2_2d;
/// assert!((prediction_radius2_2d(8) - 13.501_039).abs() < 1e-5);
/// assert!((prediction_radius2_2d(1_000_000) - 2.0 * 20f64.ln()).abs() < 1e-3);
/// assert!(prediction_radius2_2d(2).is_infinite());
/// ```
#[must_use]
pub fn prediction_radius2_2d(runs: usize) -> f64 {
    if runs < 3 {
        return f64::INFINITY;
    }
    let r = runs as f64;
    (r * r - 1.0) / r * (ALPHA95.powf(-2.0 / (r - 2.0)) - 1.0)
}

/// Whether `actual` lies inside the 95 % prediction ellipse of the 2-D `draws`
/// ([`prediction_radius2_2d`]); `None` with fewer than 3 draws or a singular covariance.
#[must_use]
pub fn inside_prediction_ellipse(draws: &[[f64; 2]], actual: [f64; 2]) -> Option<bool> {
    let n = draws.len();
    if n < 3 {
        return None;
    }
    let k = n as f64;
    let m = draws
        .iter()
        .fold([0.0; 2], |a, d| [a[0] + d[0] / k, a[1] + d[1] / k]);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for d in draws {
        let (x, y) = (d[0] - m[0], d[1] - m[1]);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    let (sxx, sxy, syy) = (sxx / (k - 1.0), sxy / (k - 1.0), syy / (k - 1.0));
    let det = sxx * syy - sxy * sxy;
    if !(det > f64::EPSILON * sxx * syy) {
        return None;
    }
    let (x, y) = (actual[0] - m[0], actual[1] - m[1]);
    // (x, y) S⁻¹ (x, y)ᵀ with S⁻¹ = [[syy, −sxy], [−sxy, sxx]] / det.
    let d2 = (syy * x * x - 2.0 * sxy * x * y + sxx * y * y) / det;
    Some(d2 <= prediction_radius2_2d(n))
}

/// One parameter over the runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterStats {
    /// Its name.
    #[serde(skip)]
    pub name: &'static str,
    /// The twin's truth (the calibration's value).
    pub truth: f64,
    /// Mean of (estimate − truth).
    pub bias: f64,
    /// Standard deviation of the estimates.
    pub spread: f64,
    /// The calibration's σ.
    pub sigma: Option<f64>,
    /// spread/σ.
    pub spread_over_sigma: Option<f64>,
    /// bias ± t·spread·√(1 + 1/R): where the calibration's own error lies with 95 %
    /// probability (module docs).
    pub interval95: [f64; 2],
    /// Runs that estimated it.
    pub runs: usize,
}

/// The projection error over the image (module docs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProjectionStats {
    /// Grid columns and rows.
    pub grid: [usize; 2],
    /// Grid pixels with an error in at least one run.
    pub pixels: usize,
    /// RMS over runs and pixels (px).
    pub rms: f64,
    /// Largest per-pixel RMS (px).
    pub worst: f64,
    /// Where.
    pub worst_at: [f64; 2],
    /// Largest per-pixel RMS of the image's four corners (px): at each corner the grid pixel
    /// nearest to it that has an error (the corner pixel itself, unless the lens cannot see
    /// it, as a fisheye's).
    pub worst_corner: f64,
    /// Where.
    pub worst_corner_at: [f64; 2],
    /// RMS over the pixels of the mean error (px): the systematic part.
    pub bias_rms: f64,
    /// Linearised: RMS over the pixels of √tr Cov(q) (px).
    pub linearised_rms: f64,
    /// Linearised: largest √tr Cov(q) (px).
    pub linearised_worst: f64,
    /// Linearised at the worst corner's pixel (px).
    pub linearised_worst_corner: f64,
    /// rms / linearised_rms.
    pub ratio: f64,
    /// Run views left out as relabelled partial boards (module docs).
    pub views_left_out: usize,
}

/// The parameters of the runs' calibrations `runs` against the twin's truth: the free
/// parameters of `reference`, truth from `truth` (raw intrinsics `[fx, fy, cx, cy, skew, d…]`
/// named as `reference.names`), σ from `sigma` (the same layout) or else the reference's.
#[must_use]
pub fn parameter_stats(
    reference: &Calibration,
    truth: &[f64],
    sigma: Option<&[f64]>,
    runs: &[&Calibration],
) -> Vec<ParameterStats> {
    reference
        .free
        .iter()
        .filter_map(|&name| {
            let i = reference.names.iter().position(|n| *n == name)?;
            let t = *truth.get(i)?;
            let errors: Vec<f64> = runs
                .iter()
                .filter_map(|c| c.value_of(name))
                .map(|v| v - t)
                .collect();
            let n = errors.len();
            let bias = crate::stats::mean(&errors);
            let spread = if n > 1 {
                (errors.iter().map(|e| (e - bias).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
            } else {
                f64::NAN
            };
            let sigma = sigma
                .and_then(|s| s.get(i).copied())
                .or_else(|| reference.stddev_of(name))
                .filter(|s| *s > 0.0);
            Some(ParameterStats {
                name,
                truth: t,
                bias,
                spread,
                sigma,
                spread_over_sigma: sigma.map(|s| spread / s),
                interval95: {
                    let half = prediction_factor(n) * spread;
                    [bias - half, bias + half]
                },
                runs: n,
            })
        })
        .collect()
}

/// The angle (rad) between two rotations and the distance between two translations.
fn pose_difference(a: &Pose, b: &Pose) -> (f64, f64) {
    let r = a.rotation.angle_to(&b.rotation);
    (r, (a.translation - b.translation).norm())
}

/// The reference state and a run's state over the views they share (by image), leaving out
/// relabelled views; and how many were left out.
fn shared_states(
    truth: &State,
    names: &[String],
    run: &Calibration,
    square: f64,
) -> (State, State, usize) {
    let run_poses = poses_of(run);
    let (mut a, mut b, mut left_out) = (Vec::new(), Vec::new(), 0);
    for (v, p) in run.views.iter().zip(&run_poses) {
        let Some(k) = names.iter().position(|n| *n == v.image) else {
            continue;
        };
        let Some(t) = truth.poses.get(k) else {
            continue;
        };
        let (dr, dt) = pose_difference(t, p);
        if dr > POSE_MISMATCH_RAD || dt > POSE_MISMATCH_SQUARES * square {
            left_out += 1;
            continue;
        }
        a.push(*t);
        b.push(*p);
    }
    (
        State {
            intrinsics: truth.intrinsics.clone(),
            poses: a,
        },
        State {
            intrinsics: run.intrinsics.clone(),
            poses: b,
        },
        left_out,
    )
}

/// A projection error (px) at each pixel of a list, `None` where it has none.
pub type PixelErrors = Vec<Option<[f64; 2]>>;

/// The projection error at each of `pixels` of the `moved` calibration against `truth` (module
/// docs): where the fixed point of q (q's ray through `truth`'s camera at infinity, carried
/// into the boards' frames by `truth`'s poses, back by `moved`'s, averaged over the boards)
/// lands through `moved`'s camera, minus q; `None` where a camera cannot see it. `names` are
/// the images of `truth`'s views, matched to `moved`'s by image; views whose poses differ by
/// more than [`POSE_MISMATCH_RAD`] or [`POSE_MISMATCH_SQUARES`] are left out, and counted.
/// All `None` when the two share no view.
///
/// # Errors
/// [`UncertaintyError`] from the reprojection (a model without uncertainty support).
pub fn pixel_errors(
    truth: &State,
    names: &[String],
    square: f64,
    moved: &Calibration,
    pixels: &[[f64; 2]],
) -> Result<(PixelErrors, usize), UncertaintyError> {
    let (a, b, left_out) = shared_states(truth, names, moved, square);
    if a.poses.is_empty() {
        return Ok((vec![None; pixels.len()], left_out));
    }
    let errors = pixels
        .iter()
        .map(|q| {
            Ok(reprojected_pixel(moved.model, &a, &b, *q, None)?
                .map(|p| [p[0] - q[0], p[1] - q[1]]))
        })
        .collect::<Result<Vec<_>, UncertaintyError>>()?;
    Ok((errors, left_out))
}

/// The projection error of the runs and the linearised uncertainty of `reference` (module
/// docs); `truth` is the twin's camera and poses, `names` its views' images.
///
/// # Errors
/// [`UncertaintyError`] from the covariance propagation or the reprojection.
pub fn projection_stats(
    reference: &Calibration,
    truth: &State,
    names: &[String],
    square: f64,
    runs: &[&Calibration],
) -> Result<ProjectionStats, UncertaintyError> {
    let grid = ComparisonGrid::for_image(reference.image_size);
    let pixels: Vec<[f64; 2]> = grid.pixels().map(|p| [p.x, p.y]).collect();
    let n = pixels.len();
    let (mut sum2, mut sum, mut count) = (vec![0.0; n], vec![[0.0; 2]; n], vec![0usize; n]);
    let mut views_left_out = 0;
    for run in runs {
        let (errors, left) = pixel_errors(truth, names, square, run, &pixels)?;
        views_left_out += left;
        for (i, e) in errors.iter().enumerate() {
            if let Some(e) = e {
                sum2[i] += e[0] * e[0] + e[1] * e[1];
                sum[i][0] += e[0];
                sum[i][1] += e[1];
                count[i] += 1;
            }
        }
    }
    let covs = pixel_covariances(reference, &pixels, None)?;
    let [w, h] = reference.image_size.map(|v| v.max(1) as f64 - 1.0);
    let (mut total2, mut total_n, mut bias2, mut lin2, mut used) = (0.0, 0usize, 0.0, 0.0, 0usize);
    let (mut worst, mut worst_at) = (0.0f64, [0.0; 2]);
    let mut lin_worst = 0.0f64;
    // Per pixel with an error: (its RMS, its linearised value).
    let mut per_pixel: Vec<Option<(f64, f64)>> = vec![None; n];
    for i in 0..n {
        let (Some(c), true) = (covs[i], count[i] > 0) else {
            continue;
        };
        let k = count[i] as f64;
        let rms_i = (sum2[i] / k).sqrt();
        let lin_i = (c[(0, 0)] + c[(1, 1)]).max(0.0).sqrt();
        total2 += sum2[i];
        total_n += count[i];
        bias2 += (sum[i][0] / k).powi(2) + (sum[i][1] / k).powi(2);
        lin2 += lin_i * lin_i;
        used += 1;
        if rms_i > worst {
            worst = rms_i;
            worst_at = pixels[i];
        }
        lin_worst = lin_worst.max(lin_i);
        per_pixel[i] = Some((rms_i, lin_i));
    }
    // At each image corner, the nearest pixel with an error.
    let (mut worst_corner, mut worst_corner_at, mut lin_corner) =
        (f64::NAN, [f64::NAN; 2], f64::NAN);
    for corner in [[0.0, 0.0], [w, 0.0], [0.0, h], [w, h]] {
        let nearest = per_pixel
            .iter()
            .zip(&pixels)
            .filter_map(|(v, q)| v.map(|v| (v, *q)))
            .min_by(|a, b| {
                let d = |q: &[f64; 2]| (q[0] - corner[0]).hypot(q[1] - corner[1]);
                d(&a.1).total_cmp(&d(&b.1))
            });
        if let Some(((rms_i, lin_i), q)) = nearest
            && !(rms_i <= worst_corner)
        {
            worst_corner = rms_i;
            worst_corner_at = q;
            lin_corner = lin_i;
        }
    }
    let rms = (total2 / total_n.max(1) as f64).sqrt();
    let linearised_rms = (lin2 / used.max(1) as f64).sqrt();
    Ok(ProjectionStats {
        grid: [grid.cols, grid.rows],
        pixels: used,
        rms,
        worst,
        worst_at,
        worst_corner,
        worst_corner_at,
        bias_rms: (bias2 / used.max(1) as f64).sqrt(),
        linearised_rms,
        linearised_worst: lin_worst,
        linearised_worst_corner: lin_corner,
        ratio: rms / linearised_rms,
        views_left_out,
    })
}

/// The one-line verdict: "your calibration is good to X px over the image (Y px at the worst
/// corner); σ underestimates it by Z×" (or overestimates it by 1/Z× when Z < 1).
///
/// X = [`ProjectionStats::rms`], the twins' projection error against the twin's truth, RMS
/// over the runs and the grid; Y = [`ProjectionStats::worst_corner`]; Z =
/// [`ProjectionStats::ratio`] = X / [`ProjectionStats::linearised_rms`], where the denominator
/// is the *original* calibration's σ carried to the image: the RMS over the same grid of
/// √tr Cov(q), the RMS length of the 2-D projection error that the calibration's covariance
/// predicts, in the same gauge (points at infinity, through the boards' frames). Both sides
/// are RMS lengths of a 2-D error, so Z = 1 when σ tells the whole story. The covariance is
/// that of the photos' corners calibrated again with the camera file's options (a camera file
/// stores σ, not the covariance), which is the original calibration when the two agree
/// (`reference.agrees` in the JSON; otherwise the text says so). Z does not include what the
/// twin does not render (a lens the model does not fit, JPEG compression, demosaicing, …):
/// there the twin's X, and so Z, is a lower bound (module docs of [`crate::twin`]).
#[must_use]
pub fn verdict(p: &ProjectionStats) -> String {
    let how = if p.ratio >= 1.0 {
        format!("σ underestimates it by {:.2}×", p.ratio)
    } else {
        format!("σ overestimates it by {:.2}×", 1.0 / p.ratio)
    };
    format!(
        "your calibration is good to {:.3} px over the image ({:.3} px at the worst corner); {how}",
        p.rms, p.worst_corner
    )
}

/// The photos' corners scattering more than this many times the twins' (reprojection RMS) say
/// that the photos have an error source the twin does not render.
pub const RESIDUAL_MISMATCH: f64 = 1.5;

/// The photos' reprojection RMS beside the twins': the one check of the twin against the
/// photos themselves. A twin whose corners fit much better than the photos' lacks what makes
/// the photos' corners scatter (a lens the model does not fit, compression, demosaicing, a
/// board that is not flat, …), and its verdict is then a lower bound of the error.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResidualCheck {
    /// The calibration's reprojection RMS on the photos (px).
    pub photos_rms_px: f64,
    /// The median over the runs of the twins' reprojection RMS (px).
    pub twins_rms_px: f64,
    /// photos / twins.
    pub ratio: f64,
    /// Set when the ratio exceeds [`RESIDUAL_MISMATCH`].
    pub warning: Option<String>,
}

/// The residual check of the photos' RMS against the runs' calibrations.
#[must_use]
pub fn residual_check(photos_rms_px: f64, runs: &[&Calibration]) -> ResidualCheck {
    let mut rms: Vec<f64> = runs.iter().map(|c| c.rms_px).collect();
    let twins_rms_px = if rms.is_empty() {
        f64::NAN
    } else {
        crate::stats::median(&mut rms)
    };
    compare_residuals(photos_rms_px, twins_rms_px)
}

/// The residual check of two reprojection RMS values (px).
#[must_use]
pub fn compare_residuals(photos_rms_px: f64, twins_rms_px: f64) -> ResidualCheck {
    let ratio = photos_rms_px / twins_rms_px;
    let warning = (ratio > RESIDUAL_MISMATCH).then(|| {
        format!(
            "the photos' corners fit {ratio:.1}× worse than the twins' (reprojection RMS \
             {photos_rms_px:.4} px against {twins_rms_px:.4} px): the photos have an error the \
             twin does not render (a lens the model does not fit, compression, demosaicing, a \
             board that is not flat, …), so the verdict is a lower bound of the error"
        )
    });
    ResidualCheck {
        photos_rms_px,
        twins_rms_px,
        ratio,
        warning,
    }
}

/// What a twin cannot see, in the output's words.
pub const LIMITS: &str = "a twin renders the fitted lens model, so it cannot reveal a lens \
     model that does not fit the real lens: check `obscura calibrate`'s misfit diagnosis (RMS \
     and radial bias by radius, χ²/dof and neighbour correlation per view) and \
     `--cross-validate`; nor does it model JPEG compression or demosaicing, so on JPEG or \
     Bayer-sensor photos its error is a lower bound and the σ ratio understates what σ misses; \
     effects the twin does not estimate are listed under effects.not_estimated";

/// The parameters as a JSON object in the calibration's order.
pub struct ParameterMap<'a>(pub &'a [ParameterStats]);

impl Serialize for ParameterMap<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for p in self.0 {
            map.serialize_entry(p.name, p)?;
        }
        map.end()
    }
}

/// The text table of the parameters.
#[must_use]
pub fn parameters_text(params: &[ParameterStats]) -> String {
    let mut s = String::from(
        "  param            truth         bias       spread      σ (cal)  spread/σ   95 % of the error\n",
    );
    for p in params {
        let sigma = p
            .sigma
            .map_or_else(|| "—".to_owned(), |v| format!("{v:.3e}"));
        let ratio = p
            .spread_over_sigma
            .map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"));
        let _ = writeln!(
            s,
            "  {:<6} {:>14.8} {:>+12.3e} {:>12.3e} {:>12} {:>9}   [{:+.3e}, {:+.3e}]",
            p.name, p.truth, p.bias, p.spread, sigma, ratio, p.interval95[0], p.interval95[1]
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn pose(r: [f64; 3], t: [f64; 3]) -> Pose {
        Pose::from_rvec_tvec(&Vector3::from(r), &Vector3::from(t))
    }

    /// The t quantile against values computed independently (scipy.stats.t.ppf(0.975, ν)).
    #[test]
    fn t_quantiles_match_the_distribution() {
        let reference = [
            (5, 2.570_581_836),
            (6, 2.446_911_851),
            (7, 2.364_624_252),
            (10, 2.228_138_852),
            (30, 2.042_272_456),
            (100, 1.983_971_519),
        ];
        for (dof, t) in reference {
            assert!(
                (t_quantile_975(dof) - t).abs() < 3e-4,
                "{dof}: {}",
                t_quantile_975(dof)
            );
        }
        assert!(prediction_factor(1).is_infinite());
        assert!((prediction_factor(8) - 2.364_624_252 * 1.125f64.sqrt()).abs() < 3e-4);
    }

    /// The ellipse's boundary where it is known exactly, and its coverage of fresh Gaussian
    /// draws (correlated, unequal axes) by simulation: 95 % within the simulation's 3σ.
    #[test]
    fn the_prediction_ellipse_covers_95_percent_of_new_draws() {
        // Four draws at (±1, ±1): mean 0, S = (4/3)·I, so d² = 3a²/4 for (a, 0) and the
        // boundary is at a² = 4·71.25/3 = 95.
        let square = [[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]];
        assert!((prediction_radius2_2d(4) - 71.25).abs() < 1e-9);
        assert_eq!(inside_prediction_ellipse(&square, [9.7, 0.0]), Some(true));
        assert_eq!(inside_prediction_ellipse(&square, [9.8, 0.0]), Some(false));
        assert_eq!(inside_prediction_ellipse(&square[..2], [0.0, 0.0]), None);
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert_eq!(inside_prediction_ellipse(&line, [1.0, 1.0]), None);

        let mut rng = crate::random::SplitMix64::new(16);
        let draw = |rng: &mut crate::random::SplitMix64| {
            let (a, b) = (
                crate::random::standard_normal(rng),
                crate::random::standard_normal(rng),
            );
            [3.0 + 2.0 * a, -1.0 + 0.6 * a + 0.3 * b]
        };
        let trials = 20_000;
        let mut inside = 0usize;
        for _ in 0..trials {
            let draws: Vec<[f64; 2]> = (0..6).map(|_| draw(&mut rng)).collect();
            let next = draw(&mut rng);
            inside += usize::from(inside_prediction_ellipse(&draws, next) == Some(true));
        }
        let coverage = inside as f64 / trials as f64;
        let tolerance = 3.0 * (0.95f64 * 0.05 / trials as f64).sqrt();
        assert!((coverage - 0.95).abs() < tolerance, "{coverage}");
    }

    #[test]
    fn a_twin_that_fits_much_better_than_the_photos_is_flagged() {
        let none = residual_check(0.03, &[]);
        assert!(none.twins_rms_px.is_nan() && none.warning.is_none());
        assert_eq!(compare_residuals(0.05, 0.04).warning, None);
        let w = compare_residuals(0.2, 0.02).warning.expect("flagged");
        assert!(w.contains("10.0×") && w.contains("lower bound"), "{w}");
    }

    #[test]
    fn pose_differences_are_the_angle_and_the_distance() {
        let a = pose([0.0, 0.0, 0.1], [1.0, 2.0, 3.0]);
        let b = pose([0.0, 0.0, 0.25], [1.0, 2.0, 3.5]);
        let (dr, dt) = pose_difference(&a, &b);
        assert!((dr - 0.15).abs() < 1e-12 && (dt - 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_verdict_names_the_ratio_either_way() {
        let mut p = ProjectionStats {
            grid: [64, 48],
            pixels: 3072,
            rms: 0.2,
            worst: 0.9,
            worst_at: [0.0, 0.0],
            worst_corner: 0.8,
            worst_corner_at: [0.0, 0.0],
            bias_rms: 0.05,
            linearised_rms: 0.1,
            linearised_worst: 0.5,
            linearised_worst_corner: 0.5,
            ratio: 2.0,
            views_left_out: 0,
        };
        assert_eq!(
            verdict(&p),
            "your calibration is good to 0.200 px over the image (0.800 px at the worst corner); \
             σ underestimates it by 2.00×"
        );
        p.ratio = 0.8;
        assert!(verdict(&p).ends_with("σ overestimates it by 1.25×"));
    }
}
