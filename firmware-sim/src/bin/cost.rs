//! Counts the instructions per call of the hot operations on the chip (QEMU `-icount`).
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{cost::Meter, platform, programs};

    obscura_firmware_sim::firmware_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        platform::timer::start();
        let meter = Meter::calibrate(
            platform::timer::read,
            platform::nop_block,
            platform::nop_double_block,
        );
        let ok = match platform::Console::open() {
            Some(mut console) => programs::run_cost(&mut console, &meter),
            None => false,
        };
        platform::exit(ok)
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "`cost` counts instructions on the emulated chip: build it with \
         `--target thumbv7em-none-eabihf` (or thumbv7m-none-eabi) and run it under QEMU with \
         -icount (see README). The host has no deterministic instruction counter."
    );
    std::process::exit(2);
}
