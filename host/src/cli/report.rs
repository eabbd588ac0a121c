//! `obscura report [--quick] --out DIR`: measure what accuracy costs in time for every knob
//! and write report.md, report.json and SVG plots (see [`crate::report`]).

use std::path::PathBuf;

use clap::Args;

use crate::report::{ReportError, ReportOptions};

/// Arguments of `obscura report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Small sample sizes (one scene, few views, few repetitions): under a minute.
    #[arg(long)]
    pub quick: bool,
    /// Output directory (created): report.md, report.json, *.svg.
    #[arg(long)]
    pub out: PathBuf,
    /// The calib-data directory (scenes/ and firmware/costs.json).
    #[arg(long, default_value = default_calib_data())]
    pub calib_data: PathBuf,
}

/// The repository's `calib-data` (where the binary was built from).
fn default_calib_data() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../calib-data")
}

/// Runs the report, printing progress on stderr and the output location on stdout.
///
/// # Errors
/// [`ReportError`] naming what failed.
pub fn run(args: &ReportArgs) -> Result<(), ReportError> {
    let options = ReportOptions {
        quick: args.quick,
        out: args.out.clone(),
        calib_data: args.calib_data.clone(),
    };
    let report = crate::report::run(&options, |line| {
        crate::cli::stdio::note(&format!("report: {line}"))
    })?;
    // The summary line is a diagnostic (the report is in the files): best effort.
    let _ = crate::cli::stdio::write_stdout(&format!(
        "wrote {} ({} tables, {} figures) in {:.1} s\n",
        args.out.join("report.md").display(),
        report.knobs.len(),
        report.figures.len(),
        report.total_seconds
    ));
    Ok(())
}
