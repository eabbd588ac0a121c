//! Model misfit: where and by how much the fitted model fails to explain the corners, from the
//! residuals at the solution. Misfit is reported, never "fixed" by dropping the views where
//! it shows (issue 13): those are the steep and edge views that carry the distortion.
//!
//! Measured, over the used corners (weight > 0) with residual e = projected − detected:
//! * **Noise level** σ_n (per coordinate) from differences of grid neighbours, one step right
//!   or down on the board in the same view: for independent noise E‖eᵢ − eⱼ‖² = 4σ², while a
//!   smooth misfit field (the same error at neighbouring corners) cancels to first order, so
//!   σ_n² = Σ‖eᵢ − eⱼ‖²/(4·pairs) is the noise without the misfit. (Corners on real photos
//!   have slightly correlated errors; σ_n is then an underestimate and the tests below more
//!   sensitive, which is the conservative side for a diagnosis.)
//! * **Radius bands**: the corners sorted by their distance r from the principal point into
//!   [`N_BANDS`] bands of equal count; per band the RMS √(mean ‖e‖²) and the mean radial
//!   component b = mean(e·r̂) with its standard error sd(e·r̂)/√n. The model **underfits
//!   beyond r = X** when every band from X outwards has an RMS above [`UNDERFIT_RATIO`] times
//!   the innermost band's (a misfit that grows with radius: the fit follows the centre, where
//!   most corners are, and not the edge); a **radial bias** is |b| > [`BIAS_Z`]·se and
//!   |b| > [`BIAS_FRACTION`]·RMS in a band (the model images those corners too far out, b > 0,
//!   or too far in, b < 0): least squares spreads a radial-profile misfit over the radii as
//!   alternating biases, which this sees even when the RMS does not grow.
//! * **Per view** χ² = Σ‖e‖²/σ_n² with 2n − 6 degrees of freedom (its pose; the shared
//!   intrinsics are neglected, < 1 per view), z = (χ² − dof)/√(2·dof) (the χ² tail by its
//!   normal approximation): z > [`VIEW_Z`] is a view whose residuals noise does not explain;
//!   its neighbour correlation ρ = 1 − mean‖eᵢ − eⱼ‖²/(2·mean‖e‖²) (0 for independent noise,
//!   → 1 for a smooth field) says whether the excess is smooth (model misfit) or rough
//!   (corner errors).

use super::observations::View;

/// Radius bands of equal corner count.
pub const N_BANDS: usize = 4;
/// Smallest band worth a comparison: 20 corners give the band's mean square a relative
/// standard error of √(2/(2·20)) ≈ 22 % for Gaussian noise.
pub const MIN_BAND_CORNERS: usize = 20;
/// An outer band's RMS over the centre's above this is underfit: 1.5× in RMS is 2.25× in mean
/// square, more than 5 standard errors of the ratio for bands of ≥ 20 corners.
pub const UNDERFIT_RATIO: f64 = 1.5;
/// A radial bias must exceed this many standard errors of the mean radial residual.
pub const BIAS_Z: f64 = 3.0;
/// … and this fraction of the band's RMS (a bias far below the scatter is not worth a line).
pub const BIAS_FRACTION: f64 = 0.2;
/// A view's χ² more than this many standard deviations above its dof is not noise (one-sided
/// Gaussian tail 3e-7: no false alarm among thousands of views).
pub const VIEW_Z: f64 = 5.0;
/// Neighbour correlation above which a view's excess residual is called smooth (misfit).
pub const SMOOTH_CORRELATION: f64 = 0.5;

/// One radius band.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusBand {
    /// Inner radius (px from the principal point).
    pub r_min_px: f64,
    /// Outer radius (px).
    pub r_max_px: f64,
    /// Corners in the band.
    pub n: usize,
    /// √(mean ‖e‖²) (px).
    pub rms_px: f64,
    /// mean(e·r̂) (px): > 0 the model images these points too far out.
    pub radial_mean_px: f64,
    /// Standard error of `radial_mean_px`.
    pub radial_se_px: f64,
}

/// One view's fit against the noise.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewMisfit {
    /// The image.
    pub image: String,
    /// Corners used.
    pub n: usize,
    /// √(mean ‖e‖²) (px).
    pub rms_px: f64,
    /// χ²/dof with σ_n.
    pub chi2_per_dof: f64,
    /// (χ² − dof)/√(2·dof).
    pub z: f64,
    /// Neighbour correlation ρ (module docs).
    pub neighbour_correlation: f64,
}

/// The misfit diagnosis (module docs).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Misfit {
    /// σ_n from neighbour differences (px per coordinate); 0 without neighbours.
    pub noise_px: f64,
    /// The radius bands, inside out.
    pub bands: Vec<RadiusBand>,
    /// Per view.
    pub views: Vec<ViewMisfit>,
    /// The radius from which the model underfits (px), if it does.
    pub underfit_from_px: Option<f64>,
    /// The radial bias of the outermost band (px), if significant.
    pub edge_radial_bias_px: Option<f64>,
    /// Whether some band has a significant radial bias (the radial profile misfits).
    pub radial_profile_misfit: bool,
    /// Findings as sentences with their numbers (also among the calibration's warnings).
    pub messages: Vec<String>,
}

fn rms(sum_sq: f64, n: usize) -> f64 {
    if n > 0 {
        (sum_sq / n as f64).sqrt()
    } else {
        0.0
    }
}

/// The diagnosis of residuals `res` (per view, per corner in the view's order) of `views`
/// on a board with `cols` corners per row, for the principal point `pp`.
#[must_use]
#[allow(clippy::too_many_lines)]
pub fn diagnose(views: &[View], res: &[Vec<[f64; 2]>], cols: usize, pp: [f64; 2]) -> Misfit {
    let cols = cols.max(1);
    // Noise from neighbour differences, and per view sums.
    let (mut d_sum, mut pairs) = (0.0, 0usize);
    let mut per_view = Vec::with_capacity(views.len());
    for (v, r) in views.iter().zip(res) {
        let mut by_index = std::collections::HashMap::with_capacity(v.corners.len());
        for (c, e) in v.corners.iter().zip(r) {
            if c.weight > 0.0 {
                by_index.insert(c.index, *e);
            }
        }
        let (mut vd, mut vp) = (0.0, 0usize);
        for (&i, e) in &by_index {
            let right = (i % cols + 1 < cols).then_some(i + 1);
            for j in [right, Some(i + cols)].into_iter().flatten() {
                if let Some(f) = by_index.get(&j) {
                    vd += (e[0] - f[0]).powi(2) + (e[1] - f[1]).powi(2);
                    vp += 1;
                }
            }
        }
        let sq: f64 = by_index.values().map(|e| e[0] * e[0] + e[1] * e[1]).sum();
        d_sum += vd;
        pairs += vp;
        per_view.push((v.image.clone(), by_index.len(), sq, vd, vp));
    }
    let noise = if pairs > 0 {
        (d_sum / (4.0 * pairs as f64)).sqrt()
    } else {
        0.0
    };
    let views_out: Vec<ViewMisfit> = per_view
        .into_iter()
        .map(|(image, n, sq, vd, vp)| {
            let dof = (2 * n).saturating_sub(6).max(1) as f64;
            let chi2 = if noise > 0.0 {
                sq / (noise * noise)
            } else {
                0.0
            };
            let mean_sq = if n > 0 { sq / n as f64 } else { 0.0 };
            let rho = if vp > 0 && mean_sq > 0.0 {
                1.0 - (vd / vp as f64) / (2.0 * mean_sq)
            } else {
                0.0
            };
            ViewMisfit {
                image,
                n,
                rms_px: rms(sq, n),
                chi2_per_dof: chi2 / dof,
                z: (chi2 - dof) / (2.0 * dof).sqrt(),
                neighbour_correlation: rho,
            }
        })
        .collect();

    // Radius bands.
    let mut pts: Vec<(f64, f64, f64)> = views
        .iter()
        .zip(res)
        .flat_map(|(v, r)| v.corners.iter().zip(r))
        .filter(|(c, _)| c.weight > 0.0)
        .map(|(c, e)| {
            let (dx, dy) = (c.pixel[0] - pp[0], c.pixel[1] - pp[1]);
            let rad = dx.hypot(dy);
            let radial = if rad > 0.0 {
                (e[0] * dx + e[1] * dy) / rad
            } else {
                0.0
            };
            (rad, e[0] * e[0] + e[1] * e[1], radial)
        })
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let per_band = pts.len() / N_BANDS;
    let mut bands = Vec::new();
    if per_band >= MIN_BAND_CORNERS {
        for b in 0..N_BANDS {
            let lo = b * per_band;
            let hi = if b + 1 == N_BANDS {
                pts.len()
            } else {
                lo + per_band
            };
            let Some(slice) = pts.get(lo..hi) else {
                continue;
            };
            let n = slice.len();
            let sq: f64 = slice.iter().map(|p| p.1).sum();
            let mean_r = slice.iter().map(|p| p.2).sum::<f64>() / n as f64;
            let var_r =
                slice.iter().map(|p| (p.2 - mean_r).powi(2)).sum::<f64>() / (n as f64 - 1.0);
            bands.push(RadiusBand {
                r_min_px: slice.first().map_or(0.0, |p| p.0),
                r_max_px: slice.last().map_or(0.0, |p| p.0),
                n,
                rms_px: rms(sq, n),
                radial_mean_px: mean_r,
                radial_se_px: (var_r / n as f64).sqrt(),
            });
        }
    }
    let mut messages = Vec::new();
    let mut underfit_from_px = None;
    if let Some(centre) = bands.first() {
        // The innermost band from which every band outwards exceeds the ratio.
        let mut from = None;
        for (i, b) in bands.iter().enumerate().skip(1).rev() {
            if b.rms_px > UNDERFIT_RATIO * centre.rms_px {
                from = Some(i);
            } else {
                break;
            }
        }
        if let Some(i) = from
            && let (Some(b), Some(last)) = (bands.get(i), bands.last())
        {
            underfit_from_px = Some(b.r_min_px);
            messages.push(format!(
                "the model underfits beyond r = {:.0} px from the principal point: RMS {:.3} px \
                 at r = {:.0}–{:.0} px vs {:.3} px in the centre (r < {:.0} px), {:.1}× (noise \
                 σ ≈ {:.3} px per coordinate from neighbouring corners); the residuals grow with \
                 radius — a lens model with more radial freedom may fit better",
                b.r_min_px,
                last.rms_px,
                last.r_min_px,
                last.r_max_px,
                centre.rms_px,
                centre.r_max_px,
                last.rms_px / centre.rms_px,
                noise
            ));
        }
    }
    // Radial bias per band; the outermost band's is the edge bias.
    let significant = |b: &RadiusBand| {
        b.radial_mean_px.abs() > BIAS_Z * b.radial_se_px
            && b.radial_mean_px.abs() > BIAS_FRACTION * b.rms_px
    };
    let edge_radial_bias_px = bands
        .last()
        .filter(|b| significant(b))
        .map(|b| b.radial_mean_px);
    let radial_profile_misfit = bands.iter().any(significant);
    if radial_profile_misfit {
        let list: Vec<String> = bands
            .iter()
            .map(|b| {
                format!(
                    "{:+.3} px at r = {:.0}–{:.0} px ({:+.1} se)",
                    b.radial_mean_px,
                    b.r_min_px,
                    b.r_max_px,
                    b.radial_mean_px / b.radial_se_px.max(f64::MIN_POSITIVE)
                )
            })
            .collect();
        messages.push(format!(
            "the model's radial profile does not fit the lens: the mean radial residual \
             (> 0: imaged too far out) is {}{}",
            list.join(", "),
            edge_radial_bias_px.map_or_else(String::new, |b| format!(
                "; near the edge the corners are imaged {:.3} px too far {}",
                b.abs(),
                if b > 0.0 { "out" } else { "in" }
            ))
        ));
    }
    let unexplained: Vec<&ViewMisfit> = views_out.iter().filter(|v| v.z > VIEW_Z).collect();
    if !unexplained.is_empty() {
        let smooth = unexplained
            .iter()
            .filter(|v| v.neighbour_correlation > SMOOTH_CORRELATION)
            .count();
        let list: Vec<String> = unexplained
            .iter()
            .map(|v| {
                format!(
                    "{} (RMS {:.3} px, χ²/dof {:.1}, ρ {:.2})",
                    v.image, v.rms_px, v.chi2_per_dof, v.neighbour_correlation
                )
            })
            .collect();
        messages.push(format!(
            "{} of {} views have residuals that noise (σ ≈ {:.3} px) does not explain, {} of \
             them smooth across the board (a systematic error — the lens model, or the board's \
             flatness — not outliers; kept): {}",
            unexplained.len(),
            views_out.len(),
            noise,
            smooth,
            list.join(", ")
        ));
    }
    Misfit {
        noise_px: noise,
        bands,
        views: views_out,
        underfit_from_px,
        edge_radial_bias_px,
        radial_profile_misfit,
        messages,
    }
}
