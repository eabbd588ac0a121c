//! The FPU instructions of hard-float ARM that portable Rust cannot reach: `vsqrt.f32` and
//! `vfma.f32`. The only `unsafe` in `obscura-core`.
//!
//! # Why inline assembly
//!
//! On the Cortex-M4F (FPv4-SP) a correctly rounded f32 square root and a fused multiply-add are
//! single instructions, but `core` has no stable way to ask for them: `f32::sqrt` and
//! `f32::mul_add` live in `std`, the `core::intrinsics` versions are unstable, and libm's
//! portable `sqrtf` (an integer digit-by-digit loop, ≈ 52 instructions) and `fmaf` (emulated
//! with integer arithmetic) do not use the hardware on this target. So these two wrappers emit
//! the instructions directly. [`FpuF32`](super::FpuF32) calls them on hard-float ARM and the
//! portable `libm::sqrtf` / `libm::fmaf` everywhere else; **the portable functions are the
//! reference**: both sides are correctly rounded IEEE-754 operations, so they agree bit for bit
//! on every input except the payload of a NaN result, and the shared checks
//! (`obscura_checks::fpu`) verify exactly that on the chip.
//!
//! # Soundness
//!
//! Each block:
//!
//! - reads its operands from general-purpose registers, moves them into `s0`–`s2`, computes,
//!   and moves the result back. The moves are only there because Rust 1.95 rejects `sreg`
//!   operands on `thumbv7em-none-eabihf` ("requires the `vfp2` target feature": the M4F has
//!   the single-precision subset `vfp2sp`, which the compiler does not expose yet). `s0`–`s2`
//!   are declared clobbered (`out("s0") _`, …), so the compiler keeps nothing live in them
//!   across the block; they are caller-saved in the AAPCS anyway;
//! - touches no memory and no stack (`nomem`, `nostack`) and has no effect but its output
//!   (`pure`): the result depends only on the inputs under the floating-point environment Rust
//!   requires (round to nearest, no trapping, flush-to-zero off — the reset state of FPSCR),
//!   exactly like the compiler's own `vadd.f32`/`vmul.f32`;
//! - is *not* marked `preserves_flags`: the instructions set FPSCR's cumulative exception bits
//!   (inexact, invalid), which Rust counts as flags.
//!
//! The module is compiled only for `target_arch = "arm"` with the `eabihf` ABI (math/mod.rs),
//! i.e. with an FPU. `vfma.f32` needs VFPv4, which every Cortex-M hard-float core has (M4F,
//! M7, M33, M55); a VFPv3 Cortex-R/A core would reject the instruction at assembly time (a
//! build error, never a wrong result).

// The crate denies `unsafe_code`; this module is the documented exception (see above).
#![allow(unsafe_code)]
// The only caller is `FpuF32` (feature `libm`); without it the wrappers are unused.
#![cfg_attr(not(feature = "libm"), allow(dead_code))]

/// √x, correctly rounded (IEEE-754 `squareRoot`): `vsqrt.f32`. NaN for x < 0, −0 for −0.
#[inline(always)]
#[must_use]
pub(super) fn sqrt(x: f32) -> f32 {
    let y: f32;
    // SAFETY: register-only arithmetic on the FPU this target is built for (eabihf); the
    // scratch register s0 is declared clobbered; no memory, stack or control flow is involved.
    unsafe {
        core::arch::asm!(
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {y}, s0",
            x = in(reg) x,
            y = lateout(reg) y,
            out("s0") _,
            options(pure, nomem, nostack),
        );
    }
    y
}

/// a·b + c rounded once (IEEE-754 `fusedMultiplyAdd`): `vfma.f32`.
#[inline(always)]
#[must_use]
pub(super) fn fma(a: f32, b: f32, c: f32) -> f32 {
    let y: f32;
    // SAFETY: as for `sqrt`: register-only FPU arithmetic, scratch registers s0-s2 declared
    // clobbered, no memory, stack or control flow.
    unsafe {
        core::arch::asm!(
            "vmov s0, {a}",
            "vmov s1, {b}",
            "vmov s2, {c}",
            "vfma.f32 s2, s0, s1",
            "vmov {y}, s2",
            a = in(reg) a,
            b = in(reg) b,
            c = in(reg) c,
            y = lateout(reg) y,
            out("s0") _,
            out("s1") _,
            out("s2") _,
            options(pure, nomem, nostack),
        );
    }
    y
}
