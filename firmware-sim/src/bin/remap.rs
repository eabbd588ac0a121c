//! Lens correction of whole frames on the chip (`obscura_firmware_sim::lens_correction`):
//! output hashes and instructions per pixel, under QEMU `-icount`.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod chip {
    use core::hint::black_box;

    use obscura_core::remap::{Rgb565, SourceNode};
    use obscura_firmware_sim::cost::Meter;
    use obscura_firmware_sim::lens_correction::{self, Buffers, MAX_NODES, MAX_PIXELS, RGB_PIXELS};
    use obscura_firmware_sim::platform;

    obscura_firmware_sim::firmware_handlers!();

    #[cortex_m_rt::entry]
    fn main() -> ! {
        platform::timer::start();
        let meter = Meter::calibrate(
            platform::timer::read,
            platform::nop_block,
            platform::nop_double_block,
        );
        // The frames live on the stack (≈ 1.1 MB of the 4 MB data SRAM).
        let mut src = [0u8; MAX_PIXELS];
        let mut dst = [0u8; MAX_PIXELS];
        let mut nodes = [SourceNode::NONE; MAX_NODES];
        let mut rgb_src = [Rgb565(0); RGB_PIXELS];
        let mut rgb_dst = [Rgb565(0); RGB_PIXELS];
        // Instructions of one run of the closure: the meter runs it `cost::CALLS` times and
        // reports the mean.
        let count = |f: &mut dyn FnMut()| {
            let cell = core::cell::RefCell::new(f);
            let (n, _) = meter.instructions(&[()], |()| (cell.borrow_mut())());
            Some(u64::from(black_box(n)))
        };
        let ok = match platform::Console::open() {
            Some(mut console) => lens_correction::run(
                &mut console,
                Buffers {
                    src: &mut src,
                    dst: &mut dst,
                    nodes: &mut nodes,
                    rgb_src: &mut rgb_src,
                    rgb_dst: &mut rgb_dst,
                },
                &count,
            ),
            None => false,
        };
        platform::exit(ok)
    }
}

/// On the host: the same program without instruction counts, on heap buffers.
#[cfg(not(target_os = "none"))]
fn main() {
    use obscura_core::remap::{Rgb565, SourceNode};
    use obscura_firmware_sim::lens_correction::{self, Buffers, MAX_NODES, MAX_PIXELS, RGB_PIXELS};
    let mut src = vec![0u8; MAX_PIXELS];
    let mut dst = vec![0u8; MAX_PIXELS];
    let mut nodes = vec![SourceNode::NONE; MAX_NODES];
    let mut rgb_src = vec![Rgb565(0); RGB_PIXELS];
    let mut rgb_dst = vec![Rgb565(0); RGB_PIXELS];
    let mut out = String::new();
    let ok = lens_correction::run(
        &mut out,
        Buffers {
            src: &mut src,
            dst: &mut dst,
            nodes: &mut nodes,
            rgb_src: &mut rgb_src,
            rgb_dst: &mut rgb_dst,
        },
        &|_| None,
    );
    print!("{out}");
    std::process::exit(i32::from(!ok));
}
