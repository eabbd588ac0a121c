//! Exhaustive accuracy run of `FpuF32::sin`/`cos`/`sin_cos`: every f32 in [0, 2¹⁵] (≈ 1.19·10⁹
//! inputs: the tiny range, the whole kernel interval [0, π/4] and the whole Cody–Waite range),
//! plus every 256th negative input for the symmetry, against libm's f64 sine and cosine
//! (within 1 f64 ulp, i.e. 2⁻²⁹ f32 ulp: far below what is measured).
//!
//! Reports per path the maximum error in ulp of the reference (and where), the fraction of
//! results equal to the reference rounded to f32 (correctly rounded, up to references that
//! fall within an f64 ulp of a midpoint) for `FpuF32` and for `libm::sinf`/`cosf`, and fails
//! (exit code 1) if any error exceeds `FpuF32::SIN_COS_MAX_ULP`, if `sin_cos` differs from
//! (`sin`, `cos`) or if a symmetry fails.
//!
//! ```text
//! cargo run --release -p obscura-core --example fpu_exhaustive [threads [stride]]
//! ```
//!
//! Takes about a minute on two cores (the default is 2 threads).

use obscura_core::Real;
use obscura_core::math::FpuF32;
use std::process::ExitCode;

/// ulp of the f32 binade containing the exact value `v` (2⁻¹⁴⁹ below 2⁻¹²⁶).
fn ulp32(v: f64) -> f64 {
    let e = ((v.abs().to_bits() >> 52) & 0x7ff) as i32 - 1023;
    2f64.powi(e.max(-126) - 23)
}

fn ulp_error(got: f32, reference: f64) -> f64 {
    if got.is_nan() {
        return f64::INFINITY;
    }
    (f64::from(got) - reference).abs() / ulp32(reference)
}

/// Which branch of the implementation an input takes.
#[derive(Clone, Copy)]
enum Path {
    Tiny = 0,
    Kernel = 1,
    Reduced = 2,
}
const PATHS: [&str; 3] = [
    "tiny |x| < 2^-12",
    "kernel |x| <= pi/4",
    "reduced |x| <= 2^15",
];

#[derive(Clone, Copy, Default)]
struct Stat {
    count: u64,
    max_sin: f64,
    max_sin_x: f32,
    max_cos: f64,
    max_cos_x: f32,
    cr_sin: u64,
    cr_cos: u64,
    libm_cr_sin: u64,
    libm_cr_cos: u64,
    libm_max_sin: f64,
    libm_max_cos: f64,
}

impl Stat {
    fn merge(&mut self, o: &Stat) {
        self.count += o.count;
        if o.max_sin > self.max_sin {
            self.max_sin = o.max_sin;
            self.max_sin_x = o.max_sin_x;
        }
        if o.max_cos > self.max_cos {
            self.max_cos = o.max_cos;
            self.max_cos_x = o.max_cos_x;
        }
        self.cr_sin += o.cr_sin;
        self.cr_cos += o.cr_cos;
        self.libm_cr_sin += o.libm_cr_sin;
        self.libm_cr_cos += o.libm_cr_cos;
        self.libm_max_sin = self.libm_max_sin.max(o.libm_max_sin);
        self.libm_max_cos = self.libm_max_cos.max(o.libm_max_cos);
    }
}

#[derive(Default)]
struct Tally {
    stats: [Stat; 3],
    inconsistent: u64,
    asymmetric: u64,
}

fn path_of(x: f32) -> Path {
    let a = x.abs();
    if a < FpuF32::TINY {
        Path::Tiny
    } else if a <= FpuF32::KERNEL_LIMIT {
        Path::Kernel
    } else {
        Path::Reduced
    }
}

fn sweep(lo: u32, hi: u32, stride: usize) -> Tally {
    let mut t = Tally::default();
    for bits in (lo..hi).step_by(stride) {
        let x = f32::from_bits(bits);
        let fx = FpuF32(x);
        let (s, c) = fx.sin_cos();
        if s.0.to_bits() != fx.sin().0.to_bits() || c.0.to_bits() != fx.cos().0.to_bits() {
            t.inconsistent += 1;
        }
        if bits % 256 == 0 {
            let (sn, cn) = (-fx).sin_cos();
            if sn.0.to_bits() != (-s.0).to_bits() || cn.0.to_bits() != c.0.to_bits() {
                t.asymmetric += 1;
            }
        }
        let xd = f64::from(x);
        let (rs, rc) = (libm::sin(xd), libm::cos(xd));
        let st = &mut t.stats[path_of(x) as usize];
        st.count += 1;
        let es = ulp_error(s.0, rs);
        let ec = ulp_error(c.0, rc);
        if es > st.max_sin {
            st.max_sin = es;
            st.max_sin_x = x;
        }
        if ec > st.max_cos {
            st.max_cos = ec;
            st.max_cos_x = x;
        }
        st.cr_sin += u64::from(s.0 == rs as f32);
        st.cr_cos += u64::from(c.0 == rc as f32);
        let (ls, lc) = (libm::sinf(x), libm::cosf(x));
        st.libm_cr_sin += u64::from(ls == rs as f32);
        st.libm_cr_cos += u64::from(lc == rc as f32);
        st.libm_max_sin = st.libm_max_sin.max(ulp_error(ls, rs));
        st.libm_max_cos = st.libm_max_cos.max(ulp_error(lc, rc));
    }
    t
}

fn main() -> ExitCode {
    let threads: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2)
        .max(1);
    // Optional: test every n-th input only (a quick look; the full run is the result).
    let stride: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1)
        .max(1);
    let end = FpuF32::REDUCTION_LIMIT.to_bits() + 1;
    let start = std::time::Instant::now();
    let chunk = end.div_ceil(threads);
    let handles: Vec<_> = (0..threads)
        .map(|i| {
            let lo = i * chunk;
            let hi = end.min(lo + chunk);
            std::thread::spawn(move || sweep(lo, hi, stride))
        })
        .collect();
    let mut total = Tally::default();
    for h in handles {
        let Ok(t) = h.join() else {
            eprintln!("a worker thread panicked");
            return ExitCode::FAILURE;
        };
        for (a, b) in total.stats.iter_mut().zip(t.stats.iter()) {
            a.merge(b);
        }
        total.inconsistent += t.inconsistent;
        total.asymmetric += t.asymmetric;
    }
    println!(
        "FpuF32 sin/cos, every {stride}. f32 in [0, 2^15] ({} inputs, {:.0} s); bound {} ulp",
        end.div_ceil(stride as u32),
        start.elapsed().as_secs_f64(),
        FpuF32::SIN_COS_MAX_ULP
    );
    println!(
        "{:<22} {:>11} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "path",
        "inputs",
        "max sin",
        "max cos",
        "CR sin",
        "CR cos",
        "libm sin",
        "libm cos",
        "libm CRs",
        "libm CRc"
    );
    let mut worst = 0.0f64;
    for (name, st) in PATHS.iter().zip(total.stats.iter()) {
        let n = st.count.max(1) as f64;
        println!(
            "{:<22} {:>11} {:>9.4} {:>9.4} {:>8.4}% {:>8.4}% {:>9.4} {:>9.4} {:>8.4}% {:>8.4}%",
            name,
            st.count,
            st.max_sin,
            st.max_cos,
            100.0 * st.cr_sin as f64 / n,
            100.0 * st.cr_cos as f64 / n,
            st.libm_max_sin,
            st.libm_max_cos,
            100.0 * st.libm_cr_sin as f64 / n,
            100.0 * st.libm_cr_cos as f64 / n,
        );
        println!(
            "{:<22} worst sin at x = {:e} ({:#010x}), worst cos at x = {:e} ({:#010x})",
            "",
            st.max_sin_x,
            st.max_sin_x.to_bits(),
            st.max_cos_x,
            st.max_cos_x.to_bits()
        );
        worst = worst.max(st.max_sin).max(st.max_cos);
    }
    println!(
        "sin_cos != (sin, cos): {}; symmetry failures (every 256th negative): {}",
        total.inconsistent, total.asymmetric
    );
    if worst <= FpuF32::SIN_COS_MAX_ULP && total.inconsistent == 0 && total.asymmetric == 0 {
        println!(
            "PASS: max error {worst:.4} ulp <= {}",
            FpuF32::SIN_COS_MAX_ULP
        );
        ExitCode::SUCCESS
    } else {
        println!("FAIL: max error {worst:.4} ulp");
        ExitCode::FAILURE
    }
}
