//! The no-panic proof: every operation of the cost table, for the three f32 backends and f64,
//! with inputs the optimiser cannot see (`black_box`), in firmware whose panic handler calls a
//! function that is defined nowhere (`nopanic_handlers!`). It **links only if no panic path
//! remains** in the core code it calls. Built with the feature `nopanic` (release, LTO);
//! the feature `deliberate-panic` adds an out-of-bounds index to show that the method catches
//! a real panic path (the link then fails, naming `obscura_reachable_panic`).
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{platform, programs};

    #[cfg(not(feature = "nopanic-locate"))]
    obscura_firmware_sim::nopanic_handlers!();
    #[cfg(feature = "nopanic-locate")]
    obscura_firmware_sim::silent_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        let ok = programs::run_everything(true);
        #[cfg(feature = "deliberate-panic")]
        {
            let table = [1_u32, 2, 3];
            // An index the optimiser cannot bound: the bounds check and its panic stay.
            core::hint::black_box(table[core::hint::black_box(7_usize)]);
        }
        platform::exit(ok)
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    std::process::exit(if obscura_firmware_sim::programs::run_everything(true) {
        0
    } else {
        1
    });
}
