#!/usr/bin/env bash
# Runs every test of the Obscura workspace. On a fresh Debian machine it first installs what the
# tests need (apt packages, rustup targets and components), so CI and a new developer run the
# same thing:  tests/run-all.sh
#
# Each configuration is compiled once: clippy checks the plain build and the build with every
# test gate (GATES below), then ONE `cargo test --workspace` in the dev profile (which
# optimises at opt-level 2) runs every suite, the QEMU, python3-opencv, mrcal, real-photo and
# in-process OpenCV ones included, and the replay of the parsers' fuzz corpora; the core's fuzz
# targets replay their committed corpora and fuzz on for a few seconds. Every step
# prints its start time, and the run ends with the duration of each step.
#
# Time: the previous layout took 1435 s in CI (2 cores), of which the release build of
# `obscura` with OpenCV (clippy --release, then test --release: a second copy of every crate,
# codegen-units = 1 with LTO) was the duplicated part; this layout drops it, and the fuzz targets
# start from their corpora instead of rediscovering them. The per-step durations printed at the
# end are the measurement; compare them with the 20 min budget (issue 18, item 8).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

start=$SECONDS
step_name=""
step_start=$SECONDS
timings=()
# Records how long the current step took (called when the next step starts, and at exit).
end_step() {
  if [[ -n $step_name ]]; then
    timings+=("$(printf '%5d s  %s' "$((SECONDS - step_start))" "$step_name")")
  fi
  step_name=""
}
step() {
  end_step
  step_name="$*"
  step_start=$SECONDS
  printf '\n==> [%4ds] %s\n' "$((SECONDS - start))" "$*"
}
# The duration of every step, also when a step fails.
print_timings() {
  local status=$?
  end_step
  printf '\n==> step durations (total %d s):\n' "$((SECONDS - start))"
  if ((${#timings[@]})); then printf '  %s\n' "${timings[@]}"; fi
  exit "$status"
}
trap print_timings EXIT

# The test gates of host/Cargo.toml and tests/Cargo.toml: every suite that needs QEMU,
# python3-opencv, mrcal, the real photos (../shared/datasets) or the system OpenCV. Without
# them `cargo test` lists those suites as ignored (one line each); here they all run.
GATES="obscura/external-tools,obscura-tests/external-tools"

# --- system packages --------------------------------------------------------------------------
APT_PACKAGES=(
  qemu-system-arm      # runs the firmware on emulated Cortex-M4F (mps2-an386) and M3 (mps2-an385)
  python3-opencv       # cv2: the independent detector/calibrator of the render and calibrate tests
  python3-numpy
  libopencv-dev        # the `opencv` feature of `obscura` (xcheck): headers and libraries,
  clang                #   and the clang the opencv crate's binding generator runs
  libclang-dev
  pkg-config
  mrcal                # mrcal-calibrate-cameras and friends (xcheck --mrcal)
  python3-mrcal
  gcc                  # cc and c++: the C interface's host program and header (tests/tests/capi_c.rs)
  g++
  gcc-arm-none-eabi    # arm-none-eabi-gcc: the C firmware linking obscura-capi, run under QEMU
  librsvg2-bin         # rsvg-convert: the report's plots rendered to PNG (host/tests/plots_png.rs)
  fonts-dejavu-core    #   and the font the plots name first
)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  step "installing apt packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# --- Rust toolchain pieces (rust-toolchain.toml pins the version) -----------------------------
step "rustup targets and components"
rustup target add thumbv7em-none-eabihf thumbv7m-none-eabi
rustup component add rustfmt clippy llvm-tools

# --- static checks -----------------------------------------------------------------------------
step "cargo fmt --check"
cargo fmt --all --check
step "cargo clippy (workspace, all targets, warnings denied: the plain cargo test build)"
cargo clippy --workspace --all-targets -- -D warnings
# The dev profile and the features of the test run below, so the OpenCV bindings generated
# here serve it as well.
step "cargo clippy (workspace, all targets, with every test gate and opencv)"
cargo clippy --workspace --all-targets --features "$GATES" -- -D warnings
# The features add code to the library only (the defmt derives, the micromath scalar); its
# tests and benches are linted above with the features the workspace enables.
step "cargo clippy (obscura-core's library, every feature)"
cargo clippy -p obscura-core --lib --all-features -- -D warnings

# --- tests ---------------------------------------------------------------------------------------
# One build, one run: the unit and integration tests of every package, the firmware under QEMU
# on both chips, the python3-opencv, mrcal and real-photo suites, the OpenCV cross-checks.
step "cargo test (the whole workspace with every test gate, dev profile)"
rm -f target/firmware/checks-summary.txt
log=$(mktemp)
set +e
cargo test --workspace --no-fail-fast --features "$GATES" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
# Totals over the firmware test binaries (tests/tests/firmware*.rs), from cargo's own lines.
read -r fw_passed fw_failed < <(awk '
  /Running tests\/firmware/ { fw = 1; next }
  /Running / { fw = 0 }
  fw && /^test result:/ { p += $4; f += $6 }
  END { print p + 0, f + 0 }' "$log")
# No suite may be left out of this run: an ignored test is one whose gate is missing from GATES.
ignored=$(awk '/^test result:/ { n += $8 } END { print n + 0 }' "$log")
rm -f "$log"
chips=$(cat target/firmware/checks-summary.txt 2>/dev/null || echo "no on-chip summary written")
echo "==> firmware tests: ${fw_passed} passed, ${fw_failed} failed (shared checks on the chips: ${chips})"
[ "$status" -eq 0 ] || { echo "tests failed"; exit "$status"; }
[ "$ignored" -eq 0 ] || { echo "$ignored tests were ignored: a test gate is missing from GATES"; exit 1; }

# --- fuzzing (bounded) -------------------------------------------------------------------------
# The core's targets first replay their committed corpus (core/fuzz/corpus), then fuzz on from
# there for FUZZ_SECONDS. Built with the stable toolchain (tests/libfuzzer.sh: SanitizerCoverage
# without cargo-fuzz, nightly or AddressSanitizer). The parsers' corpora and seeds are replayed
# by the test step above (host/tests/fuzz_corpus_replay.rs); fuzzing the parsers on from them
# needs an instrumented release build of the host's whole dependency tree (≈ 200 s on 2 cores
# for 35 s of fuzzing), which the 20-minute budget cannot hold: host/fuzz/run-bounded.sh SECONDS.
FUZZ_SECONDS=${FUZZ_SECONDS:-5}
step "fuzzing obscura-core (each target: its corpus, then ${FUZZ_SECONDS} s)"
CARGO_TARGET_DIR="$PWD/target/libfuzzer" core/fuzz/run-bounded.sh "$FUZZ_SECONDS"

step "cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

# --- no_std builds -----------------------------------------------------------------------------
# Type-checked for both chips in every feature set; the code generation and linking for them is
# proven by the firmware tests above (firmware-sim links the core for the M4F and the M3).
for target in thumbv7em-none-eabihf thumbv7m-none-eabi; do
  for features in "--no-default-features" "" "--features micromath,defmt"; do
    step "obscura-core for $target $features"
    cargo check -p obscura-core --target "$target" $features
  done
done

end_step
echo
echo "==> all tests passed in $((SECONDS - start)) s"
