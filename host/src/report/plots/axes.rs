//! Axis scales of the report's plots: logarithmic (a tick at each decade, 1-2-5 ticks when the
//! axis spans under [`FEW_DECADES`] decades) and linear (1-2-5 steps), mapping values to pixels,
//! and the outlier rule that keeps a few far values from stretching an axis.

/// Below this many decades a log axis also labels 2× and 5× each decade (one label per decade
/// would leave one or two ticks).
pub const FEW_DECADES: f64 = 2.5;

/// Values more than this many decades beyond the rest of the data are outliers: drawn on the
/// axis edge with their value instead of stretching the axis.
pub const OUTLIER_GAP_DECADES: f64 = 2.0;

/// At most this fraction of the values may be outliers (more is not "a few", it is the data).
pub const OUTLIER_MAX_FRACTION: f64 = 0.1;

/// Extra room (decades) between the data and the edge the outliers are drawn on.
const OUTLIER_EDGE_DECADES: f64 = 0.3;

/// Padding of a log axis beyond its data (decades each side), so markers are not cut.
const LOG_PAD_DECADES: f64 = 0.12;

/// A tick: its value, its label (empty for an unlabelled minor tick).
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// Value in data units.
    pub value: f64,
    /// Label (empty: minor tick).
    pub label: String,
}

/// A scale mapping data values in `[lo, hi]` to pixels `[p0, p1]` (p1 < p0 for a y axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Lowest value shown.
    pub lo: f64,
    /// Highest value shown.
    pub hi: f64,
    /// Pixel of `lo`.
    pub p0: f64,
    /// Pixel of `hi`.
    pub p1: f64,
    /// Logarithmic.
    pub log: bool,
}

impl Scale {
    /// Pixel of `v` (values outside the range map outside the pixel range).
    #[must_use]
    pub fn px(&self, v: f64) -> f64 {
        let t = if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        self.p0 + t * (self.p1 - self.p0)
    }

    /// Whether `v` is inside the shown range.
    #[must_use]
    pub fn contains(&self, v: f64) -> bool {
        v >= self.lo && v <= self.hi
    }

    /// The ticks of the scale.
    #[must_use]
    pub fn ticks(&self) -> Vec<Tick> {
        if self.log {
            log_ticks(self.lo, self.hi)
        } else {
            linear_ticks(self.lo, self.hi, 6)
        }
    }
}

/// The range of a log axis showing `values` (finite, positive), with the outliers apart: the
/// values beyond a gap of more than [`OUTLIER_GAP_DECADES`] at the top, if at most
/// [`OUTLIER_MAX_FRACTION`] of the values (at least one) lie beyond it. Returns `(lo, hi)` of
/// the axis and the outlier threshold (values above it are outliers; `∞` without outliers).
#[must_use]
pub fn log_range_with_outliers(values: &[f64]) -> (f64, f64, f64) {
    let mut v: Vec<f64> = values
        .iter()
        .copied()
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
    if v.is_empty() {
        return (1e-3, 1.0, f64::INFINITY);
    }
    v.sort_by(f64::total_cmp);
    let max_outliers = ((v.len() as f64 * OUTLIER_MAX_FRACTION).floor() as usize).max(1);
    let mut threshold = f64::INFINITY;
    let mut kept = v.len();
    // The largest gap among the top `max_outliers` + 1 values decides.
    let first = v.len().saturating_sub(max_outliers + 1);
    let mut widest = OUTLIER_GAP_DECADES;
    for i in first..v.len().saturating_sub(1) {
        let gap = v[i + 1].log10() - v[i].log10();
        if gap > widest && v.len() - (i + 1) <= max_outliers && i + 1 >= 2 {
            widest = gap;
            threshold = v[i];
            kept = i + 1;
        }
    }
    let (lo, hi) = padded_log(v[0], v[kept - 1]);
    // With outliers on the top edge, keep them apart from the data below.
    let hi = if threshold.is_finite() {
        hi * 10f64.powf(OUTLIER_EDGE_DECADES)
    } else {
        hi
    };
    (lo, hi, threshold)
}

/// `[lo, hi]` widened by [`LOG_PAD_DECADES`] each side, at least half a decade wide.
fn padded_log(lo: f64, hi: f64) -> (f64, f64) {
    let (mut a, mut b) = (lo.log10(), hi.log10());
    if b - a < 0.5 {
        let mid = (a + b) / 2.0;
        a = mid - 0.25;
        b = mid + 0.25;
    }
    (
        10f64.powf(a - LOG_PAD_DECADES),
        10f64.powf(b + LOG_PAD_DECADES),
    )
}

/// A decade's label: plain digits from 0.01 to 10 000, `10⁻⁵`-style superscripts beyond.
#[must_use]
pub fn decade_label(exponent: i32) -> String {
    if (-2..=4).contains(&exponent) {
        plain(10f64.powi(exponent))
    } else {
        format!("10{}", superscript(exponent))
    }
}

/// `n` in Unicode superscript digits (with a superscript minus).
fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        let d = c.to_digit(10).unwrap_or(0) as usize;
        s.push(DIGITS[d]);
    }
    s
}

/// A round number in plain digits (no exponent), trailing zeros dropped.
fn plain(v: f64) -> String {
    let digits = (-(v.abs().log10().floor()) as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Ticks of a log axis over `[lo, hi]`: a labelled tick at each decade; below [`FEW_DECADES`]
/// decades 2× and 5× labelled too; minor ticks (2…9 × each decade) while the axis spans at
/// most 6 decades.
#[must_use]
pub fn log_ticks(lo: f64, hi: f64) -> Vec<Tick> {
    let (a, b) = (lo.log10(), hi.log10());
    let span = b - a;
    let mut ticks = Vec::new();
    let (first, last) = (a.floor() as i32, b.ceil() as i32);
    for e in first..=last {
        let decade = 10f64.powi(e);
        for m in 1..10 {
            let v = decade * f64::from(m);
            if v < lo || v > hi {
                continue;
            }
            let label = if m == 1 {
                decade_label(e)
            } else if span < FEW_DECADES && (m == 2 || m == 5) {
                if (-2..=4).contains(&e) {
                    plain(v)
                } else {
                    format!("{m}·{}", decade_label(e))
                }
            } else if span <= 6.0 {
                String::new()
            } else {
                continue;
            };
            ticks.push(Tick { value: v, label });
        }
    }
    ticks
}

/// Ticks of a linear axis over `[lo, hi]`: about `target` labelled ticks at a 1-2-5 step.
#[must_use]
pub fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<Tick> {
    let span = hi - lo;
    if !(span > 0.0) || !span.is_finite() {
        return Vec::new();
    }
    let step = nice_step(span / target.max(1) as f64);
    let mut ticks = Vec::new();
    let mut k = (lo / step).ceil();
    while k * step <= hi + step * 1e-9 {
        let v = k * step;
        let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
        ticks.push(Tick {
            value: v,
            label: format_step(v, step),
        });
        k += 1.0;
    }
    ticks
}

/// The 1-2-5 × 10ᵏ step nearest `raw` (on a log scale: 1 up to 1.5, 2 up to 3.5, 5 up to
/// 7.5).
#[must_use]
pub fn nice_step(raw: f64) -> f64 {
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let m = raw / base;
    let nice = if m <= 1.5 {
        1.0
    } else if m <= 3.5 {
        2.0
    } else if m <= 7.5 {
        5.0
    } else {
        10.0
    };
    nice * base
}

/// `v` with as many decimals as the step needs.
fn format_step(v: f64, step: f64) -> String {
    let decimals = (-(step.log10().floor()) as i32).clamp(0, 12) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_axis_has_a_labelled_tick_at_each_decade() {
        let t = log_ticks(2e-13, 30.0);
        let labels: Vec<&str> = t
            .iter()
            .filter(|t| !t.label.is_empty())
            .map(|t| t.label.as_str())
            .collect();
        assert_eq!(labels.len(), 14, "{labels:?}"); // 1e-12 … 10
        assert_eq!(labels[0], "10⁻¹²");
        assert_eq!(labels[10], "0.01");
        assert_eq!(labels[13], "10");
    }

    #[test]
    fn a_short_log_axis_labels_two_and_five() {
        let labels: Vec<String> = log_ticks(8.0, 60.0)
            .into_iter()
            .filter(|t| !t.label.is_empty())
            .map(|t| t.label)
            .collect();
        assert_eq!(labels, ["10", "20", "50"]);
    }

    #[test]
    fn far_values_are_outliers_and_the_data_is_not() {
        // The model knob: 0.0126…2.37 px, then 43.8, 68, 91 px and two fits at 4e4–1e5 px.
        let mut v: Vec<f64> = (0..40).map(|i| 0.0126 * 1.14f64.powi(i)).collect();
        v.extend([68.3, 90.9, 43818.0, 97401.0]);
        let (lo, hi, threshold) = log_range_with_outliers(&v);
        assert!((90.9..43818.0).contains(&threshold), "{threshold}");
        assert!(hi < 300.0 && lo < 0.0126, "{lo} {hi}");
        // The firmware undistortion: f64 at 1e-13, f32 at 3e-4, one backend at 11.5 px. The
        // lone 11.5 px is 4.5 decades beyond the rest: on the edge. The f64 values are half
        // the data: the axis reaches down to them.
        let v = [
            3.6e-13, 6.4e-13, 9.3e-13, 9.7e-13, 4.5e-13, 3e-4, 2.7e-4, 3.6e-4, 3.7e-4, 11.5,
        ];
        let (lo, hi, threshold) = log_range_with_outliers(&v);
        assert_eq!(threshold, 3.7e-4);
        assert!(lo < 3.6e-13 && hi < 1e-2, "{lo} {hi}");
        // Two far values of ten are not "a few" (at most 10 %): no outlier.
        let v = [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1e4, 2e4];
        assert_eq!(log_range_with_outliers(&v).2, f64::INFINITY);
    }

    #[test]
    fn linear_ticks_are_round() {
        let labels: Vec<String> = linear_ticks(0.0, 1279.5, 6)
            .into_iter()
            .map(|t| t.label)
            .collect();
        assert_eq!(labels, ["0", "200", "400", "600", "800", "1000", "1200"]);
        assert_eq!((nice_step(0.13), nice_step(0.3)), (0.1, 0.2));
    }
}
