//! Instruction counts per call, measured on the chip with QEMU's deterministic `-icount` clock.
//!
//! The count of one call is `(ticks(op) − ticks(empty)) / ticks_per_instruction`, where both
//! regions are the same code except for the operation, with `black_box` on the input and on the
//! output so the compiler can neither hoist the work out of the timed region nor drop it. The
//! tick rate is calibrated on the chip with a block of exactly [`CALIBRATION_NOPS`] `nop`s.
//! These are *instruction* counts, not cycles: QEMU does not model pipeline timing (a `vdiv` or
//! `vsqrt` counts 1 but takes ≈ 14 cycles on a real M4).

use core::fmt::Write;
use core::hint::black_box;

/// Number of `nop` instructions in the calibration block.
pub const CALIBRATION_NOPS: u32 = 1024;

/// Fewest calls per operation: each count is the mean over at least this many calls, and over
/// every input of the operation's set when it has more (the counts are exact and repeatable;
/// the mean spreads the 1/25.6 tick quantisation and covers every input).
pub const CALLS: u32 = 8;

/// A measuring device: reads a down-counting timer.
pub struct Meter {
    read: fn() -> u32,
    /// Ticks of `CALIBRATION_NOPS` instructions (minus the empty-region overhead).
    ticks_per_block: u32,
    /// Ticks of an empty timed region.
    overhead: u32,
}

impl Meter {
    /// A meter reading `read`, calibrated with two blocks of straight-line `nop`s:
    /// `block` executes [`CALIBRATION_NOPS`] of them and `double_block` twice as many, so the
    /// difference of their tick counts is exactly [`CALIBRATION_NOPS`] instructions, free of
    /// the call and return around each block.
    pub fn calibrate(read: fn() -> u32, block: fn(), double_block: fn()) -> Self {
        let mut m = Self {
            read,
            ticks_per_block: 1,
            overhead: 0,
        };
        m.overhead = m.ticks(|| black_box(()));
        let one = m.ticks(block);
        let two = m.ticks(double_block);
        m.ticks_per_block = two.saturating_sub(one).max(1);
        m
    }

    fn ticks<R>(&self, mut f: impl FnMut() -> R) -> u32 {
        let t0 = (self.read)();
        black_box(f());
        let t1 = (self.read)();
        t0.wrapping_sub(t1)
    }

    /// Mean instructions per call of `op` over max([`CALLS`], `inputs.len()`) calls with
    /// inputs from `inputs` (cycled), rounded to the nearest instruction, and the number of
    /// calls.
    pub fn instructions<I: Copy, R>(&self, inputs: &[I], op: impl Fn(I) -> R) -> (u32, u32) {
        if inputs.is_empty() {
            return (0, 0);
        }
        let calls = inputs.len().max(CALLS as usize);
        let empty = self.ticks(|| {
            for x in inputs.iter().cycle().take(calls) {
                black_box(black_box(*x));
            }
        });
        let full = self.ticks(|| {
            for x in inputs.iter().cycle().take(calls) {
                black_box(op(black_box(*x)));
            }
        });
        let calls = calls as u64;
        let net = u64::from(full.saturating_sub(empty)) * u64::from(CALIBRATION_NOPS);
        let per_call = net / u64::from(self.ticks_per_block);
        (((per_call + calls / 2) / calls) as u32, calls as u32)
    }

    /// Ticks per instruction × 1000 (25 600 under `-icount shift=10` on the 25 MHz MPS2 clock).
    pub fn milliticks_per_instruction(&self) -> u64 {
        u64::from(self.ticks_per_block) * 1000 / u64::from(CALIBRATION_NOPS)
    }
}

/// Writes one `COST` line.
pub fn report<W: Write>(out: &mut W, op: &str, scalar: &str, instructions: u32, calls: u32) {
    let _ = writeln!(out, "COST|{op}|{scalar}|{instructions}|{calls}");
}
