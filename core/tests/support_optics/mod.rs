//! Shared helpers of the optics host tests (pinhole, FOV, thin lens, Phong): the reference
//! JSON written by `calib-data/references/optics/optics_refs.py` (its sweeps are the references
//! of the property tests), double-double arithmetic for high-precision identities, and central
//! differences for Jacobian checks.
//!
//! Each test binary uses only part of this module.
#![allow(dead_code, unreachable_pub)]

use std::sync::OnceLock;

use obscura_core::Real;
use serde_json::Value;

/// The parsed reference JSON (read once per test binary).
pub fn refs() -> &'static Value {
    static REFS: OnceLock<Value> = OnceLock::new();
    REFS.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../calib-data/references/optics/optics_refs.json"
        );
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
    })
}

/// The JSON object of table `name` in `group`.
pub fn table(group: &str, name: &str) -> &'static Value {
    let t = &refs()["groups"][group]["tables"][name];
    assert!(t.is_object(), "table {group}/{name} missing from the JSON");
    t
}

/// The rows of a table.
pub fn rows(group: &str, name: &str) -> &'static [Value] {
    table(group, name)["rows"]
        .as_array()
        .map(Vec::as_slice)
        .unwrap_or_else(|| panic!("{group}/{name}: no rows"))
}

/// A float stored as a decimal string (parsed by Rust's correctly rounded parser).
pub fn num(v: &Value) -> f64 {
    let s = v
        .as_str()
        .unwrap_or_else(|| panic!("expected a decimal string, got {v}"));
    s.parse::<f64>()
        .unwrap_or_else(|e| panic!("{s:?} is not a float: {e}"))
}

/// A JSON array of decimal strings.
pub fn nums<const N: usize>(v: &Value) -> [f64; N] {
    let a = v
        .as_array()
        .unwrap_or_else(|| panic!("expected an array, got {v}"));
    assert_eq!(a.len(), N, "{v}");
    std::array::from_fn(|i| num(&a[i]))
}

/// A reference [hi, lo] pair, or `None` for JSON null (infinity).
pub fn reference(v: &Value) -> Option<[f64; 2]> {
    if v.is_null() {
        None
    } else {
        Some(nums::<2>(v))
    }
}

// ---------------------------------------------------------------------------------------------
// Double-double arithmetic (for identities checked far beyond f64)

/// An unevaluated sum hi + lo with |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug)]
pub struct Dd {
    /// Leading part.
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

/// Knuth's TwoSum.
pub fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

/// Exact product via fused multiply-add.
pub fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: a.mul_add(b, -p),
    }
}

impl Dd {
    /// The value of an f64.
    pub fn from(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// self + other (≈ 2⁻¹⁰⁴ relative).
    pub fn add(self, other: Self) -> Self {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let s = two_sum(s.hi, s.lo + t.hi);
        two_sum(s.hi, s.lo + t.lo)
    }

    /// −self.
    pub fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    /// self − other.
    pub fn sub(self, other: Self) -> Self {
        self.add(other.neg())
    }

    /// self · other.
    pub fn mul(self, other: Self) -> Self {
        let p = two_prod(self.hi, other.hi);
        two_sum(p.hi, p.lo + (self.hi * other.lo + self.lo * other.hi))
    }

    /// self / other.
    pub fn div(self, other: Self) -> Self {
        let q1 = self.hi / other.hi;
        let r = self.sub(other.mul(Self::from(q1)));
        let q2 = r.hi / other.hi;
        let r = r.sub(other.mul(Self::from(q2)));
        let q3 = r.hi / other.hi;
        Self::from(q1).add(Self::from(q2)).add(Self::from(q3))
    }

    /// √self for self ≥ 0 (one Newton step from the f64 root).
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Self::from(0.0);
        }
        let s = self.hi.sqrt();
        let r = self.sub(two_prod(s, s));
        Self::from(s).add(Self::from(r.hi / (2.0 * s)))
    }

    /// The value rounded to f64.
    pub fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// The correctly rounded sum of `terms` (Shewchuk's exact partials, as Python's `math.fsum`):
/// every partial sum is kept exactly as a non-overlapping expansion.
pub fn fsum(terms: &[f64]) -> f64 {
    let mut partials: Vec<f64> = Vec::new();
    for &x in terms {
        let mut x = x;
        let mut kept = 0;
        for i in 0..partials.len() {
            let y = partials[i];
            let (big, small) = if x.abs() < y.abs() { (y, x) } else { (x, y) };
            let hi = big + small;
            let lo = small - (hi - big);
            if lo != 0.0 {
                partials[kept] = lo;
                kept += 1;
            }
            x = hi;
        }
        partials.truncate(kept);
        partials.push(x);
    }
    // Summing the non-overlapping partials from the top is exact up to the final rounding
    // (the half-way correction of fsum is omitted: it changes the result by at most 1 ulp
    // in rare ties, far below every tolerance that uses this).
    partials.iter().rev().fold(0.0, |acc, &p| acc + p)
}

// ---------------------------------------------------------------------------------------------
// Numbers and reports

/// |got − (hi + lo)|.
pub fn abs_err(got: f64, r: [f64; 2]) -> f64 {
    ((got - r[0]) - r[1]).abs()
}

/// |got − (hi + lo)| / |hi| (absolute when hi = 0).
pub fn rel_err(got: f64, r: [f64; 2]) -> f64 {
    let e = abs_err(got, r);
    if r[0] == 0.0 { e } else { e / r[0].abs() }
}

/// The error of `got` in ulps of the reference rounded to `S`.
pub fn ulps<S: Real>(got: S, r: [f64; 2]) -> f64 {
    abs_err(got.to_f64(), r) / S::from_f64(r[0]).ulp().to_f64()
}

/// Central-difference derivative of `f` at `x` along coordinate `i` with step
/// h = ε^(1/3)·max(|xᵢ|, scale) (the step that balances truncation and rounding error).
pub fn central_difference<const N: usize, const M: usize>(
    f: impl Fn(&[f64; N]) -> Option<[f64; M]>,
    x: &[f64; N],
    i: usize,
    scale: f64,
) -> Option<[f64; M]> {
    let h = f64::EPSILON.cbrt() * x[i].abs().max(scale);
    let mut xp = *x;
    let mut xm = *x;
    xp[i] += h;
    xm[i] -= h;
    let (fp, fm) = (f(&xp)?, f(&xm)?);
    let step = xp[i] - xm[i];
    Some(std::array::from_fn(|k| (fp[k] - fm[k]) / step))
}

/// Keeps the maximum of a named error across a test and prints it at the end (visible with
/// `cargo test -- --nocapture`), as Ceres' gradient checker reports its worst relative error.
pub struct Worst {
    name: String,
    value: f64,
    limit: f64,
}

impl Worst {
    /// A tracker for an error that must stay ≤ `limit`.
    pub fn new(name: impl Into<String>, limit: f64) -> Self {
        Self {
            name: name.into(),
            value: 0.0,
            limit,
        }
    }

    /// Records one measurement (NaN fails immediately).
    pub fn add(&mut self, e: f64, context: impl std::fmt::Debug) {
        assert!(
            e <= self.limit,
            "{}: {e:e} > {:e} at {context:?}",
            self.name,
            self.limit
        );
        self.value = self.value.max(e);
    }

    /// The worst value so far.
    pub fn value(&self) -> f64 {
        self.value
    }
}

impl Drop for Worst {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            println!(
                "{}: worst {:e} (limit {:e})",
                self.name, self.value, self.limit
            );
        }
    }
}
