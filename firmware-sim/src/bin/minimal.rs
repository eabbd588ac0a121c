//! The smallest useful firmware: an OpenCV 5-coefficient camera in f32 (libm) projects points
//! and undistorts their pixels; the exit status is the only output (no formatting is linked).
//! Its `llvm-size` is the flash and RAM figure of the memory table.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{platform, programs};

    obscura_firmware_sim::silent_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        platform::exit(programs::project_and_undistort())
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    std::process::exit(if obscura_firmware_sim::programs::project_and_undistort() {
        0
    } else {
        1
    });
}
