//! The report's colours: a perceptually uniform sequential map for magnitudes (the distortion
//! map) and a categorical palette for groups of points.

use super::svg::Colour;

/// Viridis (van der Walt and Smith's perceptually uniform map, the default of matplotlib)
/// sampled at 9 evenly spaced points, t = 0, 1/8, …, 1. Lightness rises monotonically from dark
/// violet to yellow, so equal steps of the value look like equal steps of colour and the map
/// reads in grey and for the common colour-vision deficiencies; linear interpolation between
/// these 9 samples stays within a few sRGB units of the full 256-entry table.
pub const VIRIDIS_SAMPLES: [Colour; 9] = [
    Colour(68, 1, 84),
    Colour(72, 40, 120),
    Colour(62, 73, 137),
    Colour(49, 104, 142),
    Colour(38, 130, 142),
    Colour(31, 158, 137),
    Colour(53, 183, 121),
    Colour(110, 206, 88),
    Colour(253, 231, 37),
];

/// The viridis colour of `t` ∈ [0, 1] (clamped; NaN maps to 0), linearly interpolated between
/// [`VIRIDIS_SAMPLES`].
#[must_use]
pub fn viridis(t: f64) -> Colour {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let last = VIRIDIS_SAMPLES.len() - 1;
    let x = t * last as f64;
    let i = (x.floor() as usize).min(last - 1);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS_SAMPLES[i], VIRIDIS_SAMPLES[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    Colour(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Relative luminance proxy (Rec. 709 weights on sRGB values, 0–255): used by the tests to
/// check the map is monotone in lightness.
#[must_use]
pub fn luma(c: Colour) -> f64 {
    0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2)
}

/// Categorical colours of groups (the ten of Tableau's "tab10"), cycled beyond ten.
pub const GROUP_COLOURS: [Colour; 10] = [
    Colour(31, 119, 180),
    Colour(255, 127, 14),
    Colour(44, 160, 44),
    Colour(214, 39, 40),
    Colour(148, 103, 189),
    Colour(140, 86, 75),
    Colour(227, 119, 194),
    Colour(127, 127, 127),
    Colour(188, 189, 34),
    Colour(23, 190, 207),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_rises_in_lightness() {
        assert_eq!(viridis(0.0), VIRIDIS_SAMPLES[0]);
        assert_eq!(viridis(1.0), VIRIDIS_SAMPLES[8]);
        assert_eq!(viridis(f64::NAN), VIRIDIS_SAMPLES[0]);
        let mut previous = -1.0;
        for k in 0..=100 {
            let l = luma(viridis(f64::from(k) / 100.0));
            assert!(l > previous, "lightness falls at t = {k}/100");
            previous = l;
        }
    }
}
