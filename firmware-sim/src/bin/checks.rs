//! Runs the shared checks (`obscura-checks`) (f32 and f64) and exits with their verdict.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use obscura_firmware_sim::{platform, programs};

    obscura_firmware_sim::firmware_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        let ok = match platform::Console::open() {
            Some(mut console) => programs::run_checks(&mut console),
            None => false,
        };
        platform::exit(ok)
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    let mut out = String::new();
    let ok = obscura_firmware_sim::programs::run_checks(&mut out);
    print!("{out}");
    std::process::exit(if ok { 0 } else { 1 });
}
