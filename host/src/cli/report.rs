//! `obscura report [--quick] --out DIR [--force] [-q]`: measure what accuracy costs in time for every knob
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
    /// Replace an existing report in DIR (report.md, report.json and the plots).
    #[arg(long)]
    pub force: bool,
    /// Print nothing on standard error but errors (no progress).
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Also print each table's verdict (its sweet spot) when the report is done.
    #[arg(short, long)]
    pub verbose: bool,
    /// Print a summary as JSON on standard output (instead of the summary line): the files
    /// written, each table with its row count and verdict, the run's time.
    #[arg(long)]
    pub json: bool,
    /// The calib-data directory (scenes/, firmware/costs.json, firmware/remap.json). Default:
    /// `./calib-data`, else the source tree the binary was built from, if either exists.
    #[arg(long, value_name = "DIR")]
    pub calib_data: Option<PathBuf>,
}

/// The source tree's `calib-data` (where the binary was built from; gone after `cargo install`
/// on another machine).
const BUILT_CALIB_DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../calib-data");

/// `--calib-data`, or the first of `./calib-data` and [`BUILT_CALIB_DATA`] that is a
/// directory with `scenes/` in it.
///
/// # Errors
/// [`ReportError::NoScenes`] naming where it looked.
fn calib_data(arg: Option<&PathBuf>) -> Result<PathBuf, ReportError> {
    if let Some(dir) = arg {
        return Ok(dir.clone());
    }
    let candidates = [PathBuf::from("calib-data"), PathBuf::from(BUILT_CALIB_DATA)];
    candidates
        .iter()
        .find(|d| d.join("scenes").is_dir())
        .cloned()
        .ok_or_else(|| {
            ReportError::NoScenes(format!(
                "./calib-data or {BUILT_CALIB_DATA} (the report needs the repository's \
                 calib-data: give --calib-data DIR)"
            ))
        })
}

/// The `--json` summary of a report written to `out`: the files, each table with its row
/// count and verdict, the twin coverage (pooled fractions, null when nothing was checked, and
/// its time), the run's time.
#[must_use]
pub fn summary_json(report: &crate::report::Report, out: &std::path::Path) -> serde_json::Value {
    use crate::cli::verbosity::path_json;
    let t = &report.twin_coverage;
    let [params, params_sigma] = t.parameter_coverage(None, None);
    let [pixels, pixels_sigma] = t.pixel_coverage(None);
    let twin_coverage = serde_json::json!({
        "photo_sets": t.points.len(),
        "parameters": params.fraction(),
        "parameters_sigma": params_sigma.fraction(),
        "pixels": pixels.fraction(),
        "pixels_sigma": pixels_sigma.fraction(),
        "seconds": t.seconds,
    });
    serde_json::json!({
        "out": path_json(out),
        "report_md": path_json(&out.join("report.md")),
        "report_json": path_json(&out.join("report.json")),
        "quick": report.quick,
        "seconds": report.total_seconds,
        "tables": report.knobs.iter().map(|k| serde_json::json!({
            "id": k.id,
            "title": k.title,
            "rows": k.rows.len(),
            "verdict": k.verdict,
        })).collect::<Vec<_>>(),
        "figures": report.figures,
        "twin_coverage": twin_coverage,
    })
}

/// Runs the report, printing progress on stderr and the output location on stdout.
///
/// # Errors
/// [`ReportError`] naming what failed.
pub fn run(args: &ReportArgs) -> Result<(), ReportError> {
    let options = ReportOptions {
        quick: args.quick,
        out: args.out.clone(),
        calib_data: calib_data(args.calib_data.as_ref())?,
        overwrite: crate::atomic_write::Overwrite::from_force(args.force),
    };
    let report = crate::report::run(&options, |line| {
        if !args.quiet {
            crate::cli::stdio::note(&format!("report: {line}"));
        }
    })?;
    let verbosity = crate::cli::verbosity::Verbosity::from_flags(args.quiet, args.verbose);
    for k in &report.knobs {
        verbosity.detail(&format!("report: {}: {}", k.title, k.verdict));
    }
    if args.json {
        let doc = summary_json(&report, &args.out);
        // The report is written; a summary that cannot be printed is still a failure here,
        // because --json asked for it as the result.
        return crate::cli::stdio::write_stdout(&crate::cli::verbosity::json_text(&doc)).map_err(
            |source| {
                ReportError::Output(crate::atomic_write::WriteError::Io {
                    path: PathBuf::from("-"),
                    source,
                })
            },
        );
    }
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
