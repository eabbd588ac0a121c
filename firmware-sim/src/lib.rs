//! # obscura-firmware-sim
//!
//! `obscura-core` as real Cortex-M firmware, run under `qemu-system-arm` on the Cortex-M4F
//! (`mps2-an386`, `thumbv7em-none-eabihf`) and the FPU-less Cortex-M3 (`mps2-an385`,
//! `thumbv7m-none-eabi`).
//!
//! The programs' logic lives in this library and writes plain text lines to any
//! [`core::fmt::Write`]; each binary is a thin shell that supplies the semihosting console and
//! the exit status on the chip (the `platform` module, compiled for the chip only) or stdout on
//! the host. So the host runs the very same program, and the integration tests compare its
//! lines with the chip's, bit for bit.
//!
//! | binary    | what it does                                                                  |
//! |-----------|-------------------------------------------------------------------------------|
//! | `checks`  | every shared check group of `obscura_checks`, f32 and f64               |
//! | `cost`    | instructions per call of the hot operations of [`ops`], per backend           |
//! | `stack`   | worst-case stack of the same operations and of the checks (stack painting)    |
//! | `remap`   | lens correction of QVGA/VGA frames: compact maps and the exact path ([`lens_correction`]) |
//! | `minimal` | project + undistort (OpenCV 5-coefficient lens, f32/libm), exit status only   |
//! | `full`    | every operation of [`ops`] for the three f32 backends, exit status only       |
//! | `nopanic` | the no-panic proof (feature `nopanic`): links only if no panic is reachable   |
//!
//! See `firmware-sim/README.md` for how to link `obscura-core` into one's own firmware and for
//! the generated cost and memory tables. Case ids such as `hard-cases DIST-3` are sections of
//! `docs/hard-cases.md` in the repository.
//!
//! ## Output protocol
//! One record per line, fields separated by `|`:
//! - `CHECK|PASS or FAIL|scalar|group|name|measured|limit`
//! - `DIGEST|scalar|group|name|hash (16 hex digits)|count`
//! - `COST|operation|scalar|instructions|calls`
//! - `STACK|entry|scalar|bytes` (`overflow` when the painted region was exhausted)
//! - `CALIBRATION|milliticks_per_instruction|n` (the `cost` firmware's timer calibration)
//! - `REMAP|…` and `REMAPMAP|…` (the `remap` firmware, see [`lens_correction`])
//! - `SUMMARY|passed|failed`
//!
//! A run passes when it ends with `SUMMARY|n|0` and a successful semihosting exit. A panic or a
//! HardFault prints `PANIC|…` or `HARDFAULT|…` and exits with failure; a hang is caught by the
//! runner's timeout.

#![cfg_attr(target_os = "none", no_std)]

pub mod cost;
pub mod lens_correction;
pub mod ops;
#[cfg(target_os = "none")]
pub mod platform;
pub mod programs;
