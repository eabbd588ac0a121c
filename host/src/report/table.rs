//! One knob's measurements: rows of (setting, cost, error) with extra columns, its Pareto front
//! and its sweet spot. Every knob module returns [`Knob`]s; the Markdown, the JSON and the
//! plots are all written from them.

use serde::{Deserialize, Deserializer, Serialize};

use super::pareto::pareto_front;

/// An extra cell of a row: a number (printed with 3 significant digits) or a text.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cell {
    /// A measured number (NaN is written as `null` and read back as NaN).
    #[serde(deserialize_with = "nan_if_null")]
    Num(f64),
    /// A label or a count.
    Text(String),
}

impl Cell {
    /// The cell as Markdown table text.
    #[must_use]
    pub fn markdown(&self) -> String {
        match self {
            Self::Num(x) => format_number(*x),
            Self::Text(s) => s.clone(),
        }
    }
}

impl From<f64> for Cell {
    fn from(x: f64) -> Self {
        Self::Num(x)
    }
}

impl From<usize> for Cell {
    fn from(n: usize) -> Self {
        Self::Text(n.to_string())
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Self {
        Self::Text(s)
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Self::Text(s.to_string())
    }
}

/// Reads a number written by `serde_json`, where NaN and infinities become `null`: `null`
/// reads back as NaN (the report's "not measured").
///
/// # Errors
/// The deserializer's error when the value is neither a number nor `null`.
pub fn nan_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// [`nan_if_null`] for a list.
///
/// # Errors
/// The deserializer's error when an element is neither a number nor `null`.
pub fn nans_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

/// `x` with 3 significant digits, in scientific notation outside [1e-3, 1e5); "—" for NaN.
#[must_use]
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else if x == 0.0 {
        "0".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        }
    } else if (1e-3..1e5).contains(&x.abs()) {
        let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

/// One measured setting of a knob.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The comparison group (e.g. the distortion model or the scene): Pareto fronts and sweet
    /// spots are per group, since settings of different groups do not do the same work.
    pub group: String,
    /// The setting, e.g. `"f32/libm"` or `"window 9, 30 iterations"`.
    pub label: String,
    /// The cost (unit in [`Knob::cost_name`]); NaN when not measured.
    #[serde(deserialize_with = "nan_if_null")]
    pub cost: f64,
    /// The error (unit in [`Knob::error_name`]); NaN when the knob has no error measure.
    #[serde(deserialize_with = "nan_if_null")]
    pub error: f64,
    /// Further columns, named by [`Knob::columns`].
    pub extra: Vec<Cell>,
}

/// A knob's table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Knob {
    /// Stable identifier, also the plot's file name (`pareto-<id>.svg`).
    pub id: String,
    /// Section title.
    pub title: String,
    /// What was measured, how, and with which seed.
    pub method: String,
    /// Name and unit of the cost column.
    pub cost_name: String,
    /// Name and unit of the error column.
    pub error_name: String,
    /// Names of the extra columns.
    pub columns: Vec<String>,
    /// The rows in the order measured.
    pub rows: Vec<Row>,
    /// One Pareto front per group, in the order the groups first appear.
    pub fronts: Vec<Front>,
    /// One line naming the sweet spot(s) and why.
    pub verdict: String,
}

/// The Pareto front and sweet spot of one group of rows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Front {
    /// The group.
    pub group: String,
    /// Indices (into the knob's rows) of the group's Pareto-optimal rows by increasing cost;
    /// empty without an error measure.
    pub indices: Vec<usize>,
    /// Index of the group's sweet spot, if any.
    pub sweet_spot: Option<usize>,
}

impl Knob {
    /// A knob with its rows; computes each group's Pareto front and picks its sweet spot: the
    /// cheapest Pareto point whose error is at most [`SWEET_ERROR_FACTOR`] × the group's best
    /// error or at most `good_enough` (in the error's unit), whichever is larger.
    #[must_use]
    pub fn new(
        id: &str,
        title: &str,
        method: String,
        cost_name: &str,
        error_name: &str,
        columns: &[&str],
        rows: Vec<Row>,
        good_enough: f64,
    ) -> Self {
        let mut groups: Vec<&str> = Vec::new();
        for r in &rows {
            if !groups.contains(&r.group.as_str()) {
                groups.push(&r.group);
            }
        }
        let fronts: Vec<Front> = groups
            .iter()
            .map(|&g| {
                let members: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].group == g).collect();
                let points: Vec<(f64, f64)> = members
                    .iter()
                    .map(|&i| (rows[i].cost, rows[i].error))
                    .collect();
                let indices: Vec<usize> = pareto_front(&points)
                    .into_iter()
                    .map(|j| members[j])
                    .collect();
                let best = indices.last().map(|&i| rows[i].error);
                let sweet_spot = best.and_then(|best| {
                    let limit = (SWEET_ERROR_FACTOR * best).max(good_enough);
                    indices.iter().copied().find(|&i| rows[i].error <= limit)
                });
                Front {
                    group: g.to_string(),
                    indices,
                    sweet_spot,
                }
            })
            .collect();
        let spots: Vec<String> = fronts
            .iter()
            .filter_map(|f| {
                let i = f.sweet_spot?;
                let group = if f.group.is_empty() {
                    String::new()
                } else {
                    format!("{}: ", f.group)
                };
                Some(format!(
                    "{group}**{}** ({} {}, {} {})",
                    rows[i].label,
                    format_number(rows[i].error),
                    error_name,
                    format_number(rows[i].cost),
                    cost_name
                ))
            })
            .collect();
        let verdict = if spots.is_empty() {
            "No error measure: the table is a cost comparison.".into()
        } else {
            format!(
                "Sweet spot — the cheapest setting within {SWEET_ERROR_FACTOR}× of the best error or below {}: {}.",
                format_number(good_enough),
                spots.join("; ")
            )
        };
        Self {
            id: id.into(),
            title: title.into(),
            method,
            cost_name: cost_name.into(),
            error_name: error_name.into(),
            columns: columns.iter().map(|c| (*c).to_string()).collect(),
            rows,
            fronts,
            verdict,
        }
    }

    /// Whether row `i` is on its group's Pareto front.
    #[must_use]
    pub fn is_pareto(&self, i: usize) -> bool {
        self.fronts.iter().any(|f| f.indices.contains(&i))
    }

    /// Whether row `i` is its group's sweet spot.
    #[must_use]
    pub fn is_sweet_spot(&self, i: usize) -> bool {
        self.fronts.iter().any(|f| f.sweet_spot == Some(i))
    }

    /// The `(cost, error)` pairs of the rows.
    #[must_use]
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.rows.iter().map(|r| (r.cost, r.error)).collect()
    }

    /// Whether the knob has an error measure (and so a Pareto front and a plot).
    #[must_use]
    pub fn has_error(&self) -> bool {
        self.rows.iter().any(|r| r.error.is_finite())
    }

    /// The row labelled `label`.
    #[must_use]
    pub fn row(&self, label: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.label == label)
    }
}

/// A setting whose error is within this factor of the best is "as good" for the sweet spot.
pub const SWEET_ERROR_FACTOR: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    fn row(label: &str, cost: f64, error: f64) -> Row {
        Row {
            group: String::new(),
            label: label.into(),
            cost,
            error,
            extra: vec![],
        }
    }

    #[test]
    fn sweet_spot_is_the_cheapest_near_best_point() {
        let rows = vec![row("a", 1.0, 10.0), row("b", 2.0, 0.15), row("c", 9.0, 0.1)];
        let k = Knob::new("k", "K", String::new(), "ms", "px", &[], rows.clone(), 0.0);
        assert_eq!(k.fronts[0].indices, vec![0, 1, 2]);
        assert_eq!(k.fronts[0].sweet_spot, Some(1));
        let k = Knob::new("k", "K", String::new(), "ms", "px", &[], rows, 20.0);
        assert_eq!(k.fronts[0].sweet_spot, Some(0));
    }

    #[test]
    fn fronts_are_per_group() {
        let mut rows = vec![row("a", 1.0, 1.0), row("b", 2.0, 0.5), row("c", 0.5, 0.1)];
        rows[2].group = "other".into();
        let k = Knob::new("k", "K", String::new(), "ms", "px", &[], rows, 0.0);
        // Without groups, c would dominate both a and b.
        assert_eq!(k.fronts.len(), 2);
        assert_eq!(k.fronts[0].indices, vec![0, 1]);
        assert_eq!(k.fronts[1].indices, vec![2]);
        assert!(k.is_pareto(0) && k.is_sweet_spot(2));
    }

    #[test]
    fn numbers_format_with_three_digits() {
        assert_eq!(format_number(1234.5), "1234");
        assert_eq!(format_number(0.012345), "0.0123");
        assert_eq!(format_number(1.5e-7), "1.50e-7");
        assert_eq!(format_number(f64::NAN), "—");
    }
}
