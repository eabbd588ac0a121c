//! Every committed input of the parsers' fuzz targets — the minimised corpus
//! (`host/fuzz/corpus/TARGET`) and the hand-written seeds (`host/fuzz/seeds/TARGET`) — through
//! the target's property (`host/fuzz/props`: no panic, round trips, the image size limit), in
//! the test build (debug assertions and overflow checks on, as in the instrumented one).
//!
//! This is the regression half of fuzzing: an input a fuzz run found and that was added to the
//! corpus or the seeds is checked on every `cargo test`. Fuzzing on from the corpus (libFuzzer,
//! coverage-guided) is `host/fuzz/run-bounded.sh SECONDS`; it is not part of
//! `tests/run-all.sh`, whose budget cannot hold the instrumented release build of the host's
//! whole dependency tree (≈ 200 s on 2 cores for 35 s of fuzzing).

#[path = "../fuzz/props/mod.rs"]
mod props;

use std::path::Path;
use std::time::{Duration, Instant};

/// libFuzzer's `-timeout` of `run-bounded.sh`: an input that takes longer is a hang.
const INPUT_TIMEOUT: Duration = Duration::from_secs(10);

/// The files of `dir`, sorted (a missing directory is an error: the corpus is committed).
fn inputs(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

#[test]
fn every_committed_fuzz_input_keeps_its_property() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut report = Vec::new();
    for (name, property) in props::TARGETS {
        let mut n = 0;
        for kind in ["corpus", "seeds"] {
            let files = inputs(&root.join(kind).join(name));
            assert!(!files.is_empty(), "{kind}/{name} is empty");
            for file in files {
                let data = std::fs::read(&file).expect("readable input");
                let start = Instant::now();
                let outcome = std::panic::catch_unwind(|| property(&data));
                assert!(outcome.is_ok(), "{name}: finding on {}", file.display());
                let took = start.elapsed();
                assert!(
                    took < INPUT_TIMEOUT,
                    "{name}: {} took {took:?}",
                    file.display()
                );
                n += 1;
            }
        }
        report.push(format!("{name} {n}"));
    }
    println!("inputs replayed: {}", report.join(", "));
}

/// Every fuzz target of `host/fuzz/Cargo.toml` has its property here, so none is left out of
/// the replay.
#[test]
fn every_fuzz_target_is_replayed() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/Cargo.toml");
    let text = std::fs::read_to_string(&manifest).expect("fuzz manifest");
    let mut bins: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("name = \""))
        .filter_map(|l| l.strip_suffix('"'))
        .filter(|n| *n != "obscura-fuzz")
        .collect();
    let mut replayed: Vec<&str> = props::TARGETS.iter().map(|(n, _)| *n).collect();
    bins.sort_unstable();
    replayed.sort_unstable();
    assert_eq!(bins, replayed);
}
