//! Firmware that uses everything the cost table measures — every lens model, the 2D and 3D
//! transforms, rotations, shading, the homography fits — for all three f32 backends (libm,
//! FPU, micromath); the exit status is the only output. Its `llvm-size` is the upper figure of
//! the memory table.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{platform, programs};

    obscura_firmware_sim::silent_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        platform::exit(programs::run_everything(false))
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    std::process::exit(if obscura_firmware_sim::programs::run_everything(false) {
        0
    } else {
        1
    });
}
