//! The worst-case stack of every operation of the cost table and of the shared checks, measured
//! on the chip by stack painting (`STACK` lines).
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{platform, programs};

    obscura_firmware_sim::firmware_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        let ok = match platform::Console::open() {
            Some(mut console) => programs::run_stack(&mut console, platform::stack::high_water),
            None => false,
        };
        platform::exit(ok)
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "`stack` paints the stack of the emulated chip: build it with \
         `--target thumbv7em-none-eabihf` (or thumbv7m-none-eabi) and run it under QEMU \
         (see firmware-sim/README.md)."
    );
    std::process::exit(2);
}
