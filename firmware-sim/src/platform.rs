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
