#!/usr/bin/env bash
# Runs every test of the Obscura workspace. On a fresh Debian machine it first installs what the
# tests need (apt packages, rustup targets and components), so CI and a new developer run the
# same thing:  tests/run-all.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

start=$SECONDS
step() { printf '\n==> [%4ds] %s\n' "$((SECONDS - start))" "$*"; }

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
step "cargo clippy (workspace, all targets, warnings denied)"
cargo clippy --workspace --all-targets -- -D warnings
step "cargo clippy (obscura-core, every feature)"
cargo clippy -p obscura-core --all-targets --all-features -- -D warnings
# Release, so the OpenCV bindings generated here serve the tests below as well.
step "cargo clippy (obscura with the opencv feature)"
cargo clippy --release -p obscura --all-targets --features opencv -- -D warnings

# --- tests ---------------------------------------------------------------------------------------
step "cargo test (every package except the integration tests)"
cargo test --workspace --exclude obscura-tests

step "integration tests (tests/: the firmware under QEMU on both chips, end-to-end runs)"
rm -f target/firmware/checks-summary.txt
log=$(mktemp)
set +e
cargo test -p obscura-tests 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
# Totals over the firmware test binaries (tests/tests/firmware*.rs), from cargo's own lines.
read -r fw_passed fw_failed < <(awk '
  /Running tests\/firmware/ { fw = 1; next }
  /Running / { fw = 0 }
  fw && /^test result:/ { p += $4; f += $6 }
  END { print p + 0, f + 0 }' "$log")
rm -f "$log"
chips=$(cat target/firmware/checks-summary.txt 2>/dev/null || echo "no on-chip summary written")
step "firmware tests: ${fw_passed} passed, ${fw_failed} failed (shared checks on the chips: ${chips})"
[ "$status" -eq 0 ] || { echo "integration tests failed"; exit "$status"; }

step "OpenCV and mrcal cross-checks (obscura with the opencv feature, release)"
cargo test --release -p obscura --features opencv --lib --test xcheck_opencv --test xcheck_mrcal --test xcheck_cli

# --- fuzzing (bounded) -------------------------------------------------------------------------
FUZZ_SECONDS=${FUZZ_SECONDS:-10}
step "fuzzing: nightly toolchain and cargo-fuzz"
rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo +nightly install cargo-fuzz --locked
step "fuzzing obscura-core (each target ${FUZZ_SECONDS} s)"
core/fuzz/run-bounded.sh "$FUZZ_SECONDS"
step "fuzzing the obscura parsers (each target ${FUZZ_SECONDS} s)"
host/fuzz/run-bounded.sh "$FUZZ_SECONDS"

step "cargo doc (warnings denied)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

# --- no_std builds -----------------------------------------------------------------------------
for target in thumbv7em-none-eabihf thumbv7m-none-eabi; do
  for features in "--no-default-features" "" "--features micromath,defmt"; do
    step "obscura-core for $target $features"
    cargo build -p obscura-core --target "$target" $features
  done
done

step "all tests passed in $((SECONDS - start)) s"
