//! The chip side: semihosting console and exit status, the CMSDK timer used to count
//! instructions, stack painting, and the fault and panic handlers.
//!
//! This is the only module of the workspace's firmware with `unsafe` code: memory-mapped I/O of
//! the timer (volatile reads and writes at documented addresses of the MPS2 boards) and the
//! stack-painting reads and writes below the stack pointer. Each `unsafe` block states why it is
//! sound.
#![allow(unsafe_code)]

use core::fmt;
use cortex_m_semihosting::{debug, hio};

/// The semihosting console (QEMU's stdout).
pub struct Console(hio::HostStream);

impl Console {
    /// Opens the console; `None` if semihosting is unavailable (QEMU started without
    /// `-semihosting-config enable=on`).
    #[must_use]
    pub fn open() -> Option<Self> {
        hio::hstdout().ok().map(Self)
    }
}

impl fmt::Write for Console {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.write_all(s.as_bytes()).map_err(|_| fmt::Error)
    }
}

/// Ends the program with QEMU's exit status 0 (`ok`) or 1.
pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // Semihosting exit does not return under QEMU; if it does (no debugger attached), spin.
    loop {
        cortex_m::asm::nop();
    }
}

/// The CMSDK APB timer 0 of the MPS2 boards: a 32-bit down-counter clocked by the system clock.
/// Under `-icount shift=10` every guest instruction advances virtual time by 2¹⁰ ns, i.e. by
/// 25.6 ticks of the 25 MHz clock, whatever the host is doing.
pub mod timer {
    const BASE: usize = 0x4000_0000;
    const CTRL: *mut u32 = BASE as *mut u32;
    const VALUE: *mut u32 = (BASE + 4) as *mut u32;
    const RELOAD: *mut u32 = (BASE + 8) as *mut u32;
    /// CTRL bit 0: enable.
    const ENABLE: u32 = 1;

    /// Starts the timer counting down from 2³² − 1.
    pub fn start() {
        // SAFETY: these are the documented timer-0 registers of the MPS2 memory map (AN385 and
        // AN386 alike); volatile 32-bit accesses to them have no other effect.
        unsafe {
            CTRL.write_volatile(0);
            RELOAD.write_volatile(u32::MAX);
            VALUE.write_volatile(u32::MAX);
            CTRL.write_volatile(ENABLE);
        }
    }

    /// The current counter value (counts down).
    #[inline(always)]
    #[must_use]
    pub fn read() -> u32 {
        // SAFETY: as in `start`.
        unsafe { VALUE.read_volatile() }
    }
}

/// Measures how much stack a call uses, by painting.
///
/// [`high_water`](stack::high_water) fills the unused stack below the current stack pointer
/// with [`PAINT`](stack::PAINT), calls the function, and finds the deepest word that no longer
/// holds the pattern. The result is the number of bytes below the caller's stack pointer the
/// call touched: its own frame, the frames of everything it called, and the few bytes of the
/// call itself. A call that happens to write the pattern value at its deepest word would be
/// under-reported by that word; the pattern is an unlikely value (not 0, not a small integer,
/// not a float near 1, not a RAM address).
pub mod stack {
    use core::ptr::addr_of;

    /// The painted word.
    pub const PAINT: u32 = 0xC5A5_5A3C;
    /// How far below the stack pointer the paint reaches (bytes). A call that uses all of it
    /// is reported as `None` (at least this much).
    pub const DEPTH: usize = 64 * 1024;

    unsafe extern "C" {
        /// The lowest address the stack may grow to: the end of `.bss`/`.uninit`, from
        /// cortex-m-rt's `link.x`.
        static _stack_end: u32;
    }

    /// The current stack pointer.
    #[inline(always)]
    fn sp() -> usize {
        let sp: usize;
        // SAFETY: reads a register; no memory access, no effect on flags.
        unsafe {
            core::arch::asm!("mov {}, sp", out(reg) sp, options(nomem, nostack, preserves_flags));
        }
        sp
    }

    /// Bytes of stack used by `f()` below this function's stack pointer, or `None` if it used
    /// all of the painted [`DEPTH`] (or the region below the stack pointer is smaller).
    #[inline(never)]
    pub fn high_water(f: &mut dyn FnMut()) -> Option<usize> {
        let top = sp() & !3;
        let floor = addr_of!(_stack_end) as usize;
        let bottom = top.saturating_sub(DEPTH).max(floor);
        if bottom >= top {
            return None;
        }
        let mut a = bottom;
        while a < top {
            // SAFETY: `a` is word-aligned and in [bottom, top) ⊂ [_stack_end, sp): RAM that
            // link.x reserves for the stack and that holds nothing live, because it lies below
            // the stack pointer (the AAPCS has no red zone, so compiled code never keeps data
            // below sp) and these programs run no interrupt handler that could be using it.
            unsafe { (a as *mut u32).write_volatile(PAINT) };
            a += 4;
        }
        f();
        let mut a = bottom;
        while a < top {
            // SAFETY: as above; `f` has returned, so the region is again below the stack
            // pointer and unused.
            if unsafe { (a as *const u32).read_volatile() } != PAINT {
                break;
            }
            a += 4;
        }
        if a == bottom { None } else { Some(top - a) }
    }
}

/// Defines the HardFault and panic handlers for a firmware binary: both print one line and exit
/// with failure, so a fault can never look like a pass.
#[macro_export]
macro_rules! firmware_handlers {
    () => {
        #[cortex_m_rt::exception]
        unsafe fn HardFault(frame: &cortex_m_rt::ExceptionFrame) -> ! {
            if let Some(mut console) = $crate::platform::Console::open() {
                let _ = core::fmt::Write::write_fmt(
                    &mut console,
                    format_args!("HARDFAULT|pc={:#010x}\n", frame.pc()),
                );
            }
            $crate::platform::exit(false)
        }

        #[panic_handler]
        fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
            if let Some(mut console) = $crate::platform::Console::open() {
                let _ = core::fmt::Write::write_fmt(&mut console, format_args!("PANIC|{info}\n"));
            }
            $crate::platform::exit(false)
        }
    };
}

/// Handlers for the firmware that prints nothing (`minimal`, `full`): a HardFault or a panic
/// exits with failure without formatting anything, so no `core::fmt` code is linked in.
#[macro_export]
macro_rules! silent_handlers {
    () => {
        #[cortex_m_rt::exception]
        unsafe fn HardFault(_frame: &cortex_m_rt::ExceptionFrame) -> ! {
            $crate::platform::exit(false)
        }

        #[panic_handler]
        fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
            $crate::platform::exit(false)
        }
    };
}

/// Handlers for the no-panic proof (`nopanic`): the panic handler calls
/// `obscura_reachable_panic`, a function that is defined nowhere. The handler is referenced only
/// if some panic path survives optimisation, so the firmware **links only if the optimiser
/// proved every panic unreachable**; otherwise the linker names the undefined symbol (and, with
/// `-C link-arg=--error-limit=0`, every caller). The HardFault handler exits silently: it must
/// not format, because the formatting code has panic paths of its own.
#[macro_export]
macro_rules! nopanic_handlers {
    () => {
        #[cortex_m_rt::exception]
        unsafe fn HardFault(_frame: &cortex_m_rt::ExceptionFrame) -> ! {
            $crate::platform::exit(false)
        }

        #[panic_handler]
        fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
            unsafe extern "C" {
                /// Defined nowhere, on purpose (see `nopanic_handlers!`).
                fn obscura_reachable_panic() -> !;
            }
            // SAFETY: never executed: the program links only if this call is unreachable
            // (and then removed); if it were reachable, the link fails.
            unsafe { obscura_reachable_panic() }
        }
    };
}

/// Executes exactly [`crate::cost::CALIBRATION_NOPS`] `nop` instructions (plus the call).
#[inline(never)]
pub fn nop_block() {
    // SAFETY: `nop` has no effect on memory, registers or flags.
    unsafe {
        core::arch::asm!(
            ".rept 1024",
            "nop",
            ".endr",
            options(nomem, nostack, preserves_flags)
        );
    }
}

/// Executes exactly 2 × [`crate::cost::CALIBRATION_NOPS`] `nop` instructions (plus the call).
#[inline(never)]
pub fn nop_double_block() {
    // SAFETY: as in `nop_block`.
    unsafe {
        core::arch::asm!(
            ".rept 2048",
            "nop",
            ".endr",
            options(nomem, nostack, preserves_flags)
        );
    }
}
