//! Runs the HOMO group of the shared checks on the host for f32 and f64 and prints every
//! measured value (`cargo test -p obscura-checks --test homo_checks -- --nocapture`), so the
//! margins against the hard-cases tolerances are visible. `shared_checks.rs` runs all groups.

use obscura_checks::{Checker, Outcome, Report, homo};
use obscura_core::Real;

#[derive(Default)]
struct Collect {
    outcomes: Vec<Outcome>,
}

impl Report for Collect {
    fn outcome(&mut self, o: &Outcome) {
        self.outcomes.push(*o);
    }
}

fn run<S: Real>() -> Vec<Outcome> {
    let mut report = Collect::default();
    let mut checker = Checker::new(&mut report, "HOMO");
    homo::run::<S>(&mut checker);
    let summary = checker.summary();
    assert_eq!(
        summary.passed + summary.failed,
        report.outcomes.len() as u32
    );
    report.outcomes
}

fn check<S: Real>(min_checks: usize) {
    let outcomes = run::<S>();
    for o in &outcomes {
        println!(
            "{:>10} {} {}: measured {:e}, limit {:e}",
            S::NAME,
            if o.passed { "ok  " } else { "FAIL" },
            o.name,
            o.measured,
            o.limit
        );
    }
    let failed: Vec<_> = outcomes
        .iter()
        .filter(|o| !o.passed)
        .map(|o| o.name)
        .collect();
    assert!(failed.is_empty(), "failed: {failed:?}");
    // Every table entry contributes its checks; a silently skipped table would show here.
    assert!(
        outcomes.len() >= min_checks,
        "only {} checks ran",
        outcomes.len()
    );
    // Every check name is unique, so a report line identifies its check.
    let mut names: Vec<_> = outcomes.iter().map(|o| o.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), outcomes.len(), "duplicate check names");
}

#[test]
fn homo_checks_f64() {
    check::<f64>(62);
}

#[test]
fn homo_checks_f32() {
    check::<f32>(55);
}

#[test]
fn homo_checks_micromath() {
    // The accurate kernels use only + − × and comparisons, so the micromath backend meets the
    // same accuracy tiers (only the normalisations use its approximate square root, and those
    // checks are excluded here).
    let outcomes = run::<obscura_core::math::MicromathF32>();
    let failed: Vec<_> = outcomes
        .iter()
        .filter(|o| !o.passed && !o.name.contains("normalise"))
        .map(|o| o.name)
        .collect();
    assert!(failed.is_empty(), "failed: {failed:?}");
}
