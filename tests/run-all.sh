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

# --- tests ---------------------------------------------------------------------------------------
step "cargo test --workspace (includes the firmware under QEMU: tests/tests/firmware.rs)"
rm -f target/firmware/checks-summary.txt
cargo test --workspace
step "firmware tests: $(cat target/firmware/checks-summary.txt 2>/dev/null || echo 'no summary written')"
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
