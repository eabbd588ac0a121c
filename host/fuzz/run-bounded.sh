#!/usr/bin/env bash
# Runs every fuzz target of the obscura parsers (or the targets named) for SECONDS each.
#   host/fuzz/run-bounded.sh SECONDS [TARGET...]
# Built with the stable toolchain by tests/libfuzzer.sh (no cargo-fuzz, no nightly; why, there).
# Each target starts
# from its committed inputs — the hand-written seeds (seeds/TARGET) and the corpus minimised
# with `cargo fuzz cmin` (corpus/TARGET); libFuzzer replays them all before mutating — plus
# the inputs grown by earlier runs ($OBSCURA_FUZZ_CORPUS/TARGET, default
# target/corpus-grown/TARGET, not committed: a run never rewrites the committed corpus). Per
# target it prints the executions run and whether it found anything. Exits non-zero if any
# target crashed, hung (> 10 s on one input), ran out of memory (> 2 GB) or failed to build;
# the reproducer is in artifacts/TARGET/ — add it to seeds/TARGET, where every `cargo test`
# replays it (host/tests/fuzz_corpus_replay.rs), and, for a named case, to
# host/tests/parsers_props.rs.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 1 || ! "$1" =~ ^[0-9]+$ ]]; then
    echo "usage: $0 SECONDS [TARGET...]" >&2
    exit 2
fi
seconds="$1"
shift
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
    targets=(scene_toml corners_json camera_json opencv_yaml cameramodel corners_vnl image_decode)
fi
target_dir="${CARGO_TARGET_DIR:-$here/target}/fuzz"
mkdir -p "$target_dir"
cd "$here"
source "$here/../../tests/libfuzzer.sh"
if ! libfuzzer_build "$here/Cargo.toml" "$target_dir" >"$target_dir.build.log" 2>&1; then
    cat "$target_dir.build.log" >&2
    echo "fuzz: build failed" >&2
    exit 1
fi
failed=0
for t in "${targets[@]}"; do
    grown="${OBSCURA_FUZZ_CORPUS:-$here/target/corpus-grown}/$t"
    mkdir -p "$grown" "corpus/$t" "artifacts/$t"
    log="$(mktemp)"
    status=0
    # libFuzzer writes new inputs to the first corpus directory only.
    "$(libfuzzer_bin "$target_dir" "$t")" "$grown" "corpus/$t" "seeds/$t" \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="artifacts/$t/" >"$log" 2>&1 || status=$?
    execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)"
    if [[ $status -ne 0 ]]; then
        failed=1
        echo "fuzz $t: FINDING after ${execs:-?} executions (exit $status); artifacts/$t/:"
        ls "artifacts/$t" >&2 || true
        grep -E 'panicked|ERROR|SUMMARY' "$log" | head -5 >&2 || true
    else
        echo "fuzz $t: $(find "corpus/$t" "seeds/$t" -type f | wc -l) committed inputs replayed, ${execs:-?} executions in ${seconds} s, no findings"
    fi
    rm -f "$log"
done
exit $failed
