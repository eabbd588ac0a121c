//! # obscura-firmware-sim
//!
//! `obscura-core` as real Cortex-M firmware, run under `qemu-system-arm` on the Cortex-M4F
//! (`mps2-an386`, `thumbv7em-none-eabihf`) and the FPU-less Cortex-M3 (`mps2-an385`,
//! `thumbv7m-none-eabi`).
//!
//! The programs' logic lives in this library and writes plain text lines to any
//! [`core::fmt::Write`]; each binary is a thin shell that supplies the semihosting console and
//! the exit status on the chip (the `platform` module, compiled for the chip only) or stdout on the host. So the host runs the very
//! same program, and the integration tests compare its lines with the chip's, bit for bit.
//!
//! ## Output protocol
//! One record per line, fields separated by `|`:
//! - `CHECK|PASS or FAIL|scalar|group|name|measured|limit`
//! - `DIGEST|scalar|group|name|hash (16 hex digits)|count`
//! - `COST|operation|scalar|instructions|calls`
//! - `SUMMARY|passed|failed`
//!
//! A run passes when it ends with `SUMMARY|n|0` and a successful semihosting exit. A panic or a
//! HardFault prints `PANIC|…` or `HARDFAULT|…` and exits with failure; a hang is caught by the
//! runner's timeout.

#![cfg_attr(target_os = "none", no_std)]

pub mod cost;
pub mod ops;
#[cfg(target_os = "none")]
pub mod platform;
pub mod programs;
