//! The `remap` program: lens correction of whole frames on the chip, through the compact map
//! and through the exact per-pixel lens, with `obscura_core::remap`.
//!
//! For each frame size of [`FRAMES`] it renders the test pattern ([`pattern`]) as the
//! distorted source, builds the compact map of [`undistortion`] for every step of
//! [`STEPS_LOG2`] (in f32, on the chip), remaps the frame through each map and through the
//! exact path, and prints per result the FNV-1a hash of the output frame and its pixel counts
//! — the host runs the same function and the integration test compares the lines bit for bit
//! — and, on the chip, the instructions per output pixel over the [`BAND_ROWS`] rows at the
//! middle of the frame (where every pixel has a source, so the figure is the steady-state
//! cost; filled pixels are cheaper).
//!
//! Records (besides the common `SUMMARY`):
//! - `REMAP|frame|path|pixel|hash|sampled|filled|milli_instructions_per_pixel` (path `exact`
//!   or `map4` … `map64`; pixel `grey8` or `rgb565`; the last field `-` on the host)
//! - `REMAPMAP|frame|step|nodes|bytes|missing|milli_instructions_per_node` (the map build; `-`
//!   where not measured: on the host, and for frames whose build would outrun the chip's
//!   32-bit timer under `-icount`)

use core::cell::RefCell;
use core::fmt::Write;

use obscura_core::camera::model::Camera;
use obscura_core::remap::{
    self, CompactMap, Image, ImageMut, Rgb565, SourceNode, Undistort, build_compact_map, node_grid,
};
use obscura_core::{OpenCv5, Pinhole, Real};

/// An output frame size.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Name in the records.
    pub name: &'static str,
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// Whether the map build is timed on the chip (its instruction count must stay below the
    /// timer's wrap, 2³² ticks ≈ 1.7·10⁸ instructions at 25.6 ticks per instruction).
    pub time_build: bool,
}

/// QVGA and VGA.
pub const FRAMES: [Frame; 2] = [
    Frame {
        name: "qvga",
        width: 320,
        height: 240,
        time_build: true,
    },
    Frame {
        name: "vga",
        width: 640,
        height: 480,
        time_build: false,
    },
];

/// Pixels of the largest frame.
pub const MAX_PIXELS: usize = 640 * 480;
/// Nodes of the largest map (VGA, step 4): 161 × 121.
pub const MAX_NODES: usize = 161 * 121;
/// Pixels of the RGB565 frame (QVGA only: the grey frames show the cost per frame size).
pub const RGB_PIXELS: usize = 320 * 240;
/// Map steps, as log₂: 4, 8, 16, 32 and 64 px.
pub const STEPS_LOG2: [u32; 5] = [2, 3, 4, 5, 6];
/// Rows at the middle of the frame over which instructions per pixel are counted.
pub const BAND_ROWS: u32 = 8;
/// The output value of a pixel without a source.
pub const FILL: u8 = 0;

/// The distorted camera of a frame and its undistortion into a pinhole with the same K: the
/// demo's barrel lens (k1 = −0.25, k2 = 0.08, p1 = 10⁻³, p2 = −5·10⁻⁴, k3 = −0.01) with
/// f = 260·W/320 px and the principal point at the image centre. The parameters are computed
/// in f32 (what the chip uses) and widened to `S` exactly, so the f64 camera the host measures
/// errors against is the same camera.
#[must_use]
pub fn undistortion<S: Real>(frame: &Frame) -> Option<Undistort<S, OpenCv5<S>, 5>> {
    let s = frame.width as f32 / 320.0;
    let (cx, cy) = (
        (frame.width as f32 - 1.0) * 0.5,
        (frame.height as f32 - 1.0) * 0.5,
    );
    let w = |v: f32| S::from_f64(f64::from(v));
    let k = Pinhole::try_new(w(260.0 * s), w(261.0 * s), w(cx), w(cy), S::ZERO).ok()?;
    let d = OpenCv5::try_new([-0.25_f32, 0.08, 1e-3, -5e-4, -0.01].map(w)).ok()?;
    Some(Undistort::new(Camera::new(k, d), k))
}

/// The test pattern: 16-px checkers (48 and 208) with a diagonal ramp added, so that every
/// interpolation weight shows in the output.
#[must_use]
pub fn pattern(x: u32, y: u32) -> u8 {
    let checker = if ((x >> 4) + (y >> 4)) & 1 == 0 {
        48
    } else {
        208
    };
    // ≤ 208 + 31 = 239: no overflow.
    #[allow(clippy::cast_possible_truncation)]
    let v = (checker + ((x + y) & 31)) as u8;
    v
}

/// The RGB565 test pattern: the grey pattern in red and blue, its complement in green.
#[must_use]
pub fn pattern_rgb565(x: u32, y: u32) -> Rgb565 {
    let g = u16::from(pattern(x, y));
    Rgb565(((g >> 3) << 11) | (((255 - g) >> 2) << 5) | (g >> 3))
}

/// FNV-1a over bytes.
#[must_use]
pub fn fnv1a(bytes: impl Iterator<Item = u8>) -> u64 {
    bytes.fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The caller's buffers (the chip's live on its stack, the host's on the heap).
pub struct Buffers<'a> {
    /// ≥ [`MAX_PIXELS`] pixels.
    pub src: &'a mut [u8],
    /// ≥ [`MAX_PIXELS`] pixels.
    pub dst: &'a mut [u8],
    /// ≥ [`MAX_NODES`] nodes.
    pub nodes: &'a mut [SourceNode],
    /// ≥ [`RGB_PIXELS`] pixels.
    pub rgb_src: &'a mut [Rgb565],
    /// ≥ [`RGB_PIXELS`] pixels.
    pub rgb_dst: &'a mut [Rgb565],
}

/// Counts the instructions of one run of a closure (on the chip), or `None` (the host).
pub type Counter<'a> = &'a dyn Fn(&mut dyn FnMut()) -> Option<u64>;

/// Writes `-` or the count in thousandths per unit.
fn milli(n: Option<u64>, units: u64) -> heapless::String<24> {
    let mut s = heapless::String::new();
    match n {
        Some(n) if units > 0 => {
            let _ = write!(s, "{}", (n * 1000 + units / 2) / units);
        }
        _ => {
            let _ = s.push('-');
        }
    }
    s
}

/// Runs the program (module docs); `false` if a buffer is too small or a camera invalid.
pub fn run<W: Write>(out: &mut W, buffers: Buffers<'_>, count: Counter<'_>) -> bool {
    let mut ok = true;
    for frame in &FRAMES {
        ok &= run_frame(out, frame, buffers.src, buffers.dst, buffers.nodes, count);
    }
    ok &= run_rgb565(out, buffers.rgb_src, buffers.rgb_dst, buffers.nodes, count);
    let _ = writeln!(out, "SUMMARY|{}|{}", u32::from(ok), u32::from(!ok));
    ok
}

fn band(frame: &Frame) -> core::ops::Range<u32> {
    let mid = frame.height / 2;
    mid - BAND_ROWS / 2..mid + BAND_ROWS / 2
}

fn run_frame<W: Write>(
    out: &mut W,
    frame: &Frame,
    src: &mut [u8],
    dst: &mut [u8],
    nodes: &mut [SourceNode],
    count: Counter<'_>,
) -> bool {
    let (w, h) = (frame.width, frame.height);
    let n = (w * h) as usize;
    let (Some(mapping), Some(src), Some(dst)) = (
        undistortion::<f32>(frame),
        src.get_mut(..n),
        dst.get_mut(..n),
    ) else {
        return false;
    };
    for (i, p) in src.iter_mut().enumerate() {
        *p = pattern(i as u32 % w, i as u32 / w);
    }
    let Ok(image) = Image::try_new(&*src, w, h, w) else {
        return false;
    };
    let band_pixels = u64::from(BAND_ROWS * w);
    // The exact path.
    {
        let Ok(view) = ImageMut::try_new(&mut *dst, w, h, w) else {
            return false;
        };
        let view = RefCell::new(view);
        let per = count(&mut || {
            let _ = remap::remap_exact(&mapping, &image, &mut view.borrow_mut(), FILL, band(frame));
        });
        let Ok(stats) = remap::remap_exact(&mapping, &image, &mut view.borrow_mut(), FILL, 0..h)
        else {
            return false;
        };
        let _ = writeln!(
            out,
            "REMAP|{}|exact|grey8|{:016x}|{}|{}|{}",
            frame.name,
            fnv1a(dst.iter().copied()),
            stats.sampled,
            stats.filled,
            milli(per, band_pixels)
        );
    }
    for k in STEPS_LOG2 {
        let Some((cols, rows)) = node_grid(w, h, k) else {
            return false;
        };
        let count_nodes = (cols * rows) as usize;
        let Some(nodes) = nodes.get_mut(..count_nodes) else {
            return false;
        };
        let cell = RefCell::new(&mut *nodes);
        let build = if frame.time_build {
            count(&mut || {
                let _ = build_compact_map(&mapping, &mut cell.borrow_mut(), w, h, k);
            })
        } else {
            None
        };
        let Ok(missing) = build_compact_map(&mapping, &mut cell.borrow_mut(), w, h, k) else {
            return false;
        };
        let _ = writeln!(
            out,
            "REMAPMAP|{}|{}|{}|{}|{}|{}",
            frame.name,
            1u32 << k,
            count_nodes,
            count_nodes * size_of::<SourceNode>(),
            missing,
            milli(build, count_nodes as u64)
        );
        let Ok(map) = CompactMap::try_new(&*nodes, w, h, k) else {
            return false;
        };
        let Ok(view) = ImageMut::try_new(&mut *dst, w, h, w) else {
            return false;
        };
        let view = RefCell::new(view);
        let per = count(&mut || {
            let _ = remap::remap_with_map(&map, &image, &mut view.borrow_mut(), FILL, band(frame));
        });
        let Ok(stats) = remap::remap_with_map(&map, &image, &mut view.borrow_mut(), FILL, 0..h)
        else {
            return false;
        };
        let _ = writeln!(
            out,
            "REMAP|{}|map{}|grey8|{:016x}|{}|{}|{}",
            frame.name,
            1u32 << k,
            fnv1a(dst.iter().copied()),
            stats.sampled,
            stats.filled,
            milli(per, band_pixels)
        );
    }
    true
}

/// RGB565 through the step-16 map of QVGA.
fn run_rgb565<W: Write>(
    out: &mut W,
    src: &mut [Rgb565],
    dst: &mut [Rgb565],
    nodes: &mut [SourceNode],
    count: Counter<'_>,
) -> bool {
    const STEP_LOG2: u32 = 4;
    let frame = &FRAMES[0];
    let (w, h) = (frame.width, frame.height);
    let n = (w * h) as usize;
    let (Some(mapping), Some(src), Some(dst), Some((cols, rows))) = (
        undistortion::<f32>(frame),
        src.get_mut(..n),
        dst.get_mut(..n),
        node_grid(w, h, STEP_LOG2),
    ) else {
        return false;
    };
    let Some(nodes) = nodes.get_mut(..(cols * rows) as usize) else {
        return false;
    };
    for (i, p) in src.iter_mut().enumerate() {
        *p = pattern_rgb565(i as u32 % w, i as u32 / w);
    }
    if build_compact_map(&mapping, nodes, w, h, STEP_LOG2).is_err() {
        return false;
    }
    let (Ok(image), Ok(map)) = (
        Image::try_new(&*src, w, h, w),
        CompactMap::try_new(&*nodes, w, h, STEP_LOG2),
    ) else {
        return false;
    };
    let Ok(view) = ImageMut::try_new(&mut *dst, w, h, w) else {
        return false;
    };
    let view = RefCell::new(view);
    let per = count(&mut || {
        let _ = remap::remap_with_map(&map, &image, &mut view.borrow_mut(), Rgb565(0), band(frame));
    });
    let Ok(stats) = remap::remap_with_map(&map, &image, &mut view.borrow_mut(), Rgb565(0), 0..h)
    else {
        return false;
    };
    let _ = writeln!(
        out,
        "REMAP|{}|map{}|rgb565|{:016x}|{}|{}|{}",
        frame.name,
        1u32 << STEP_LOG2,
        fnv1a(dst.iter().flat_map(|p| p.0.to_le_bytes())),
        stats.sampled,
        stats.filled,
        milli(per, u64::from(BAND_ROWS * w))
    );
    true
}
