//! Shared benchmark harness: criterion drives the sampling; each row of the final table puts the
//! measured time per operation beside the operation's error against a reference, so every
//! accuracy setting shows its price.
//!
//! Timings go through `iter_custom`: the closure runs the operation over a fixed input set
//! (cycled), with `black_box` on input and output. The reported figure is the median over
//! criterion's samples of ns per call. The table is printed and written to
//! `target/bench-results/<suite>.{json,md}`; nothing reads these files back (the `.md` is
//! copied by hand to `calib-data/bench/` for the README, and `obscura report` measures itself).
#![allow(dead_code, unreachable_pub, missing_docs)]

use criterion::Criterion;
use std::cell::RefCell;
use std::fmt::Write as _;
use std::hint::black_box;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// Error of an operation over its input set.
#[derive(Clone, Copy, Debug, Default)]
pub struct ErrorStats {
    pub max: f64,
    pub rms: f64,
    pub count: usize,
}

impl ErrorStats {
    /// Statistics of `errors` (NaN errors count as infinite: a failed evaluation is the worst).
    pub fn of(errors: impl IntoIterator<Item = f64>) -> Self {
        let (mut max, mut sum2, mut count) = (0.0_f64, 0.0_f64, 0usize);
        for e in errors {
            let e = if e.is_nan() { f64::INFINITY } else { e.abs() };
            max = max.max(e);
            sum2 += e * e;
            count += 1;
        }
        let rms = if count > 0 {
            (sum2 / count as f64).sqrt()
        } else {
            0.0
        };
        Self { max, rms, count }
    }
}

/// One row of the table.
#[derive(Clone, Debug)]
pub struct Row {
    pub group: String,
    pub op: String,
    pub variant: String,
    /// Median over criterion's samples of the mean time per call.
    pub ns_per_op: f64,
    /// Fastest sample: the least load-sensitive estimate on a shared machine.
    pub ns_min: f64,
    pub error: Option<ErrorStats>,
    pub error_unit: &'static str,
}

/// A benchmark suite: a criterion instance plus the collected rows.
pub struct Suite {
    name: &'static str,
    criterion: Criterion,
    rows: Vec<Row>,
}

/// Environment variable that shortens every measurement (for a smoke run: `OBSCURA_BENCH_QUICK=1`).
pub const QUICK_ENV: &str = "OBSCURA_BENCH_QUICK";

impl Suite {
    /// A suite with short, fixed measurement settings: the shared 2-core machines are noisy, so
    /// many short samples and a median serve better than a few long ones.
    pub fn new(name: &'static str) -> Self {
        let quick = std::env::var_os(QUICK_ENV).is_some();
        let (warm, measure, samples) = if quick {
            (Duration::from_millis(50), Duration::from_millis(150), 10)
        } else {
            (Duration::from_millis(300), Duration::from_millis(1200), 30)
        };
        let criterion = Criterion::default()
            .warm_up_time(warm)
            .measurement_time(measure)
            .sample_size(samples)
            .without_plots()
            .configure_from_args();
        Self {
            name,
            criterion,
            rows: Vec::new(),
        }
    }

    /// Times `op` over `inputs` (cycled) and records a row with the given error statistics.
    pub fn bench<I, O>(
        &mut self,
        group: &str,
        op: &str,
        variant: &str,
        inputs: &[I],
        f: impl Fn(&I) -> O,
        error: Option<ErrorStats>,
        error_unit: &'static str,
    ) {
        assert!(
            !inputs.is_empty(),
            "{group}/{op}/{variant}: empty input set"
        );
        let samples: Rc<RefCell<Vec<f64>>> = Rc::default();
        let sink = Rc::clone(&samples);
        let id = format!("{group}/{op}/{variant}");
        self.criterion.bench_function(&id, |b| {
            b.iter_custom(|iters| {
                let n = inputs.len() as u64;
                let (full, rest) = (iters / n, (iters % n) as usize);
                let start = Instant::now();
                for _ in 0..full {
                    for x in inputs {
                        black_box(f(black_box(x)));
                    }
                }
                for x in &inputs[..rest] {
                    black_box(f(black_box(x)));
                }
                let elapsed = start.elapsed();
                sink.borrow_mut()
                    .push(elapsed.as_secs_f64() * 1e9 / iters.max(1) as f64);
                elapsed
            });
        });
        let mut s = samples.borrow().clone();
        s.sort_by(f64::total_cmp);
        let ns = if s.is_empty() {
            f64::NAN
        } else {
            s[s.len() / 2]
        };
        let ns_min = s.first().copied().unwrap_or(f64::NAN);
        self.rows.push(Row {
            group: group.into(),
            op: op.into(),
            variant: variant.into(),
            ns_per_op: ns,
            ns_min,
            error,
            error_unit,
        });
    }

    /// Prints the Markdown table (time ratio against the first variant of each (group, op)) and
    /// writes the JSON file.
    pub fn finish(mut self) {
        // Variants of the same operation side by side, in the order they ran.
        let mut order: Vec<(String, String)> = Vec::new();
        for r in &self.rows {
            let key = (r.group.clone(), r.op.clone());
            if !order.contains(&key) {
                order.push(key);
            }
        }
        self.rows
            .sort_by_key(|r| order.iter().position(|k| k.0 == r.group && k.1 == r.op));
        let mut md = String::new();
        let _ = writeln!(md, "\n## {}\n", self.name);
        let _ = writeln!(
            md,
            "| group | operation | variant | ns/op (median) | ns/op (min) | × first | max error | RMS error |"
        );
        let _ = writeln!(md, "|---|---|---|---:|---:|---:|---:|---:|");
        let mut json_rows = Vec::new();
        for (i, r) in self.rows.iter().enumerate() {
            let first = self.rows[..=i]
                .iter()
                .find(|x| x.group == r.group && x.op == r.op)
                .map_or(r.ns_per_op, |x| x.ns_per_op);
            let (max, rms) = r.error.map_or(("—".into(), "—".into()), |e| {
                (
                    format!("{:.2e} {}", e.max, r.error_unit),
                    format!("{:.2e}", e.rms),
                )
            });
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {} |",
                r.group,
                r.op,
                r.variant,
                r.ns_per_op,
                r.ns_min,
                r.ns_per_op / first,
                max,
                rms
            );
            json_rows.push(serde_json::json!({
                "group": r.group, "op": r.op, "variant": r.variant, "ns_per_op": r.ns_per_op, "ns_min": r.ns_min,
                "ratio_to_first": r.ns_per_op / first,
                "error_max": r.error.map(|e| e.max), "error_rms": r.error.map(|e| e.rms),
                "error_count": r.error.map(|e| e.count), "error_unit": r.error_unit,
            }));
        }
        println!("{md}");
        let dir = bench_results_dir();
        let _ = std::fs::create_dir_all(&dir);
        let doc = serde_json::json!({
            "suite": self.name,
            "machine": machine_description(),
            "rows": json_rows,
        });
        let path = dir.join(format!("{}.json", self.name));
        match serde_json::to_string_pretty(&doc) {
            Ok(text) => {
                if let Err(e) = std::fs::write(&path, text) {
                    eprintln!("cannot write {}: {e}", path.display());
                } else {
                    eprintln!("results written to {}", path.display());
                }
            }
            Err(e) => eprintln!("cannot serialise results: {e}"),
        }
        let _ = std::fs::write(dir.join(format!("{}.md", self.name)), md);
    }
}

/// `target/bench-results` of the workspace.
pub fn bench_results_dir() -> std::path::PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
        || std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"),
        std::path::PathBuf::from,
    );
    target.join("bench-results")
}

/// CPU model and core count, for the report header.
pub fn machine_description() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, std::num::NonZero::get);
    format!("{cpu}, {cores} cores")
}
