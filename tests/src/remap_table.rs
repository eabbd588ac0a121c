//! The chip's lens-correction table: what each compact-map step costs in accuracy, memory and
//! instructions per pixel, beside the exact path. Measured by the `remap` firmware under QEMU
//! (`obscura_firmware_sim::lens_correction`) on both chips, with the map errors computed on the
//! host against the exact f64 mapping; written to `calib-data/firmware/remap.{json,md}` by
//! `cargo run -p obscura-tests --bin firmware-remap-report`, and pinned by
//! `tests/tests/firmware_remap.rs`.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use obscura_core::remap::{
    CompactMap, SourceMapping, SourceNode, build_compact_map, compact_map_error, fixed, node_grid,
};
use obscura_firmware_sim::lens_correction::{
    self, Buffers, FRAMES, MAX_NODES, MAX_PIXELS, RGB_PIXELS, STEPS_LOG2,
};

use crate::firmware::{self, CHIPS, Chip, records};
use crate::json::Json;

/// The command that regenerates the table.
pub const COMMAND: &str = "cargo run -p obscura-tests --bin firmware-remap-report";

/// The `remap` program's output on the host (no instruction counts).
#[must_use]
pub fn host_output() -> String {
    let mut src = vec![0u8; MAX_PIXELS];
    let mut dst = vec![0u8; MAX_PIXELS];
    let mut nodes = vec![SourceNode::NONE; MAX_NODES];
    let mut rgb_src = vec![obscura_core::remap::Rgb565(0); RGB_PIXELS];
    let mut rgb_dst = vec![obscura_core::remap::Rgb565(0); RGB_PIXELS];
    let mut out = String::new();
    lens_correction::run(
        &mut out,
        Buffers {
            src: &mut src,
            dst: &mut dst,
            nodes: &mut nodes,
            rgb_src: &mut rgb_src,
            rgb_dst: &mut rgb_dst,
        },
        &|_| None,
    );
    out
}

/// Builds (release) and runs the `remap` firmware on `chip`; its standard output.
///
/// # Errors
/// A build or run failure.
pub fn run_on_chip(chip: Chip) -> Result<String, String> {
    let dir = firmware::build(chip, &[])?;
    let run = firmware::run(chip, &dir.join("remap"))?;
    if !run.passed() {
        return Err(format!(
            "remap on {} failed (status {:?}):\n{}\n{}",
            chip.name, run.status, run.stdout, run.stderr
        ));
    }
    Ok(run.stdout)
}

/// The records of `tag` without their last field (the instruction count, `-` on the host):
/// what must be bit-identical between the host and the chips.
#[must_use]
pub fn results_without_counts(output: &str, tag: &str) -> Vec<String> {
    records(output, tag)
        .iter()
        .map(|f| f[..f.len().saturating_sub(1)].join("|"))
        .collect()
}

/// Error (px) of a path against the exact f64 mapping: worst and RMS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathError {
    /// Worst over the frame.
    pub max_px: f64,
    /// RMS over the frame.
    pub rms_px: f64,
}

/// One row of the table: a frame and a path (`step` 0 is the exact path).
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Frame name.
    pub frame: String,
    /// Map step (px), 0 for the exact path.
    pub step: u32,
    /// Map size (bytes), 0 for the exact path.
    pub bytes: u64,
    /// Error against the exact f64 mapping.
    pub error: PathError,
    /// Chip → instructions per output pixel × 1000 (grey8, the middle band).
    pub milli_instructions: BTreeMap<String, u64>,
}

/// The host half of the table: every (frame, path)'s bytes and error, in table order.
#[must_use]
pub fn host_rows() -> Vec<Row> {
    let mut rows = Vec::new();
    for frame in &FRAMES {
        let (Some(exact64), Some(f32_mapping)) = (
            lens_correction::undistortion::<f64>(frame),
            lens_correction::undistortion::<f32>(frame),
        ) else {
            continue;
        };
        // The exact f32 path: its rounded positions against f64.
        let (mut worst, mut sum, mut n) = (0.0_f64, 0.0, 0u64);
        for y in 0..frame.height {
            for x in 0..frame.width {
                let (Ok(p), Ok(e)) = (
                    f32_mapping.source_pixel(x as f32, y as f32),
                    exact64.source_pixel(f64::from(x), f64::from(y)),
                ) else {
                    continue;
                };
                let (Some(u), Some(v)) = (fixed::from_real(p.x), fixed::from_real(p.y)) else {
                    continue;
                };
                let d = (fixed::to_px(u) - e.x).hypot(fixed::to_px(v) - e.y);
                worst = worst.max(d);
                sum += d * d;
                n += 1;
            }
        }
        rows.push(Row {
            frame: frame.name.into(),
            step: 0,
            bytes: 0,
            error: PathError {
                max_px: worst,
                rms_px: (sum / n.max(1) as f64).sqrt(),
            },
            milli_instructions: BTreeMap::new(),
        });
        for k in STEPS_LOG2 {
            let Some((c, r)) = node_grid(frame.width, frame.height, k) else {
                continue;
            };
            let mut nodes = vec![SourceNode::NONE; (c * r) as usize];
            if build_compact_map(&f32_mapping, &mut nodes, frame.width, frame.height, k).is_err() {
                continue;
            }
            let Ok(map) = CompactMap::try_new(&nodes, frame.width, frame.height, k) else {
                continue;
            };
            let e = compact_map_error(&map, &exact64);
            rows.push(Row {
                frame: frame.name.into(),
                step: 1 << k,
                bytes: (nodes.len() * size_of::<SourceNode>()) as u64,
                error: PathError {
                    max_px: e.max_px,
                    rms_px: e.rms_px,
                },
                milli_instructions: BTreeMap::new(),
            });
        }
    }
    rows
}

/// Chip → (frame, step) → instructions × 1000 per pixel, from `REMAP` grey8 records.
///
/// # Errors
/// A malformed record.
pub fn chip_counts(output: &str) -> Result<BTreeMap<(String, u32), u64>, String> {
    let mut out = BTreeMap::new();
    for f in records(output, "REMAP") {
        let [frame, path, pixel, _hash, _s, _f, milli] = f.as_slice() else {
            return Err(format!("malformed REMAP record {f:?}"));
        };
        if *pixel != "grey8" {
            continue;
        }
        let step = match path.strip_prefix("map") {
            Some(s) => s.parse().map_err(|e| format!("{path}: {e}"))?,
            None => 0,
        };
        let n = milli.parse().map_err(|e| format!("{f:?}: {e}"))?;
        out.insert(((*frame).to_owned(), step), n);
    }
    Ok(out)
}

/// The whole table: host errors and sizes, and both chips' counts.
///
/// # Errors
/// A firmware build or run failure.
pub fn measure() -> Result<Vec<Row>, String> {
    let mut rows = host_rows();
    for chip in CHIPS {
        let counts = chip_counts(&run_on_chip(chip)?)?;
        for row in &mut rows {
            if let Some(&n) = counts.get(&(row.frame.clone(), row.step)) {
                row.milli_instructions.insert(chip.name.to_owned(), n);
            }
        }
    }
    Ok(rows)
}

/// The table as JSON.
#[must_use]
pub fn to_json(rows: &[Row]) -> Json {
    Json::Object(vec![
        ("command".into(), Json::String(COMMAND.into())),
        (
            "rows".into(),
            Json::Array(
                rows.iter()
                    .map(|r| {
                        Json::Object(vec![
                            ("frame".into(), Json::String(r.frame.clone())),
                            ("step".into(), Json::Int(r.step.into())),
                            ("bytes".into(), Json::Int(r.bytes.into())),
                            ("max_px".into(), Json::Float(r.error.max_px)),
                            ("rms_px".into(), Json::Float(r.error.rms_px)),
                            (
                                "milli_instructions_per_pixel".into(),
                                Json::Object(
                                    r.milli_instructions
                                        .iter()
                                        .map(|(c, n)| (c.clone(), Json::Int((*n).into())))
                                        .collect(),
                                ),
                            ),
                        ])
                    })
                    .collect(),
            ),
        ),
    ])
}

/// The table as Markdown.
#[must_use]
pub fn to_markdown(rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Lens correction on the chip: compact maps and the exact path\n\n\
         Generated by `{COMMAND}`; pinned by `tests/tests/firmware_remap.rs`.\n\n\
         Undistortion of the demo's barrel lens (OpenCV 5-coefficient, k1 = −0.25) into a pinhole \
         with the same K; grey 8-bit frames, bilinear sampling in 1/256 px. *Error*: distance \
         between the source position used and the exact f64 one, over every output pixel. \
         *Instructions*: per output pixel over the 8 middle rows (QEMU `-icount`; instructions, \
         not cycles), the map built in f32 on the chip. The output frames are bit-identical \
         on the host, the M4F and the M3 (the test compares their hashes).\n"
    );
    let _ = writeln!(
        s,
        "| frame | path | map bytes | worst error (px) | RMS error (px) | M4F instr/px | M3 instr/px |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|");
    for r in rows {
        let path = if r.step == 0 {
            "exact (f32 lens per pixel)".to_owned()
        } else {
            format!("map, step {}", r.step)
        };
        let bytes = if r.step == 0 {
            "—".to_owned()
        } else {
            r.bytes.to_string()
        };
        let count = |c: &str| {
            r.milli_instructions
                .get(c)
                .map_or("—".to_owned(), |n| format!("{:.1}", *n as f64 / 1000.0))
        };
        let _ = writeln!(
            s,
            "| {} | {path} | {bytes} | {:.4} | {:.4} | {} | {} |",
            r.frame,
            r.error.max_px,
            r.error.rms_px,
            count("M4F"),
            count("M3")
        );
    }
    s
}

/// Measures and writes `calib-data/firmware/remap.{json,md}`.
///
/// # Errors
/// A measurement or write failure.
pub fn generate() -> Result<(), String> {
    let rows = measure()?;
    let dir = crate::report::data_dir();
    let write = |name: &str, text: String| {
        std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    write("remap.json", to_json(&rows).pretty())?;
    write("remap.md", to_markdown(&rows))?;
    Ok(())
}
