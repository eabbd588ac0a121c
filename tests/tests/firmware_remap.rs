//! Lens correction on the chips (the `remap` firmware under QEMU): the output frames are bit
//! for bit the host's, and the committed table `calib-data/firmware/remap.json` still holds —
//! errors exactly (they are computed on the host, deterministically), instruction counts within
//! 10 % (regenerate with `cargo run -p obscura-tests --bin firmware-remap-report`).

use obscura_tests::firmware::CHIPS;
use obscura_tests::json::Json;
use obscura_tests::remap_table::{
    COMMAND, chip_counts, host_output, host_rows, results_without_counts, run_on_chip,
};
use obscura_tests::report::{REGRESSION, read_committed};

#[test]
fn frames_remapped_on_the_chips_are_the_hosts_bit_for_bit_and_the_table_holds() {
    let host = host_output();
    assert!(host.contains("SUMMARY|1|0"), "{host}");
    let committed = read_committed("remap.json").expect("the committed remap table");
    let Some(Json::Array(rows)) = committed.get("rows") else {
        panic!("remap.json has no rows");
    };
    let field = |r: &Json, k: &str| r.get(k).cloned();
    for chip in CHIPS {
        let out = run_on_chip(chip).unwrap_or_else(|e| panic!("{}: {e}", chip.name));
        for tag in ["REMAP", "REMAPMAP"] {
            let (c, h) = (
                results_without_counts(&out, tag),
                results_without_counts(&host, tag),
            );
            assert!(!h.is_empty());
            assert_eq!(c, h, "{}: {tag} records differ from the host's", chip.name);
        }
        let counts = chip_counts(&out).unwrap();
        let mut compared = 0;
        for row in rows {
            let (Some(Json::String(frame)), Some(Json::Int(step))) =
                (field(row, "frame"), field(row, "step"))
            else {
                panic!("malformed row {row:?}");
            };
            let Some(Json::Int(was)) = row
                .get("milli_instructions_per_pixel")
                .and_then(|m| m.get(chip.name))
                .cloned()
            else {
                panic!("{frame} step {step}: no count for {}", chip.name);
            };
            let now = counts[&(frame.clone(), step as u32)];
            let ratio = now as f64 / was as f64;
            assert!(
                ratio <= 1.0 + REGRESSION,
                "{} {frame} step {step}: {was} -> {now} milli-instructions per pixel \
                 ({ratio:.2}x); regenerate with `{COMMAND}` if intended",
                chip.name
            );
            if ratio < 1.0 / (1.0 + REGRESSION) {
                println!(
                    "note: {} {frame} step {step} got faster ({ratio:.2}x): `{COMMAND}`",
                    chip.name
                );
            }
            compared += 1;
        }
        assert_eq!(
            compared,
            counts.len(),
            "{}: table and firmware disagree on the paths",
            chip.name
        );
    }
    // The errors and sizes, recomputed on the host, are the committed ones exactly.
    let fresh = host_rows();
    assert_eq!(fresh.len(), rows.len());
    for (r, c) in fresh.iter().zip(rows) {
        assert_eq!(
            field(c, "bytes"),
            Some(Json::Int(r.bytes.into())),
            "{}",
            r.frame
        );
        for (k, v) in [("max_px", r.error.max_px), ("rms_px", r.error.rms_px)] {
            let Some(Json::Float(x)) = field(c, k) else {
                panic!("{} step {}: {k} missing", r.frame, r.step);
            };
            assert_eq!(
                x.to_bits(),
                v.to_bits(),
                "{} step {} {k}: {x} vs {v}",
                r.frame,
                r.step
            );
        }
    }
    // What the table claims: error grows with the step, the map costs far less than the lens.
    for w in fresh.windows(2) {
        if w[0].frame == w[1].frame && w[0].step > 0 {
            assert!(w[1].error.max_px > w[0].error.max_px, "{w:?}");
        }
    }
}
