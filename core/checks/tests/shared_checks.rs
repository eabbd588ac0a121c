//! Runs the shared example sets and hard cases (`obscura_checks`) on the host for f32 and
//! f64: the same functions the firmware runs on the emulated chips.

use obscura_checks::{Outcome, Report, run_all};

#[derive(Default)]
struct Collect {
    failures: Vec<String>,
    passed: u32,
}

impl Report for Collect {
    fn outcome(&mut self, o: &Outcome) {
        if o.passed {
            self.passed += 1;
        } else {
            self.failures.push(format!(
                "{} / {}: measured {:e}, limit {:e}",
                o.group, o.name, o.measured, o.limit
            ));
        }
    }
}

fn run<S: obscura_core::Real>() {
    let mut report = Collect::default();
    let summary = run_all::<S>(&mut report);
    assert_eq!(summary.passed, report.passed);
    assert!(
        report.failures.is_empty(),
        "{} of {} {} checks failed:\n{}",
        report.failures.len(),
        summary.passed + summary.failed,
        S::NAME,
        report.failures.join("\n")
    );
}

#[test]
fn shared_checks_f64() {
    run::<f64>();
}

#[test]
fn shared_checks_f32() {
    run::<f32>();
}
