//! Batch projection and undistortion: caller-provided slices in and out, a status per point, no
//! allocation, inner loops written for the vectoriser.
//!
//! | method | per-point equivalent | agreement with it |
//! |---|---|---|
//! | [`Camera::project_points`] | [`Camera::project`] | bit for bit (pinhole, OpenCV 4/5/8/12); fisheye ≤ (3κ + 4) ulp of the pixel offset (below) |
//! | [`Camera::project_world_points`] | [`Camera::project_world`] | as above |
//! | [`Camera::project_world_points_with_jacobians`] | [`Camera::project_world_with_jacobians`] | bit for bit, every model |
//! | [`Camera::undistort_pixels`], [`Camera::undistort_pixels_with`] | [`Camera::undistort_pixel`] | the same tolerance met (a different Newton start) |
//! | [`Camera::unproject_pixels`] | [`Camera::unproject`] | as above |
//!
//! Statuses ([`PointStatus`]) are the per-point ones, with one documented exception: a pixel
//! next to the edge of the valid region on which the per-point solver gives up
//! (`OutsideValidRegion`/`NotConverged`, its line search stalled against the edge) may be
//! solved by the batch's Newton from its better start; such a result is a preimage inside the
//! valid region meeting the tolerance (the tests check both, and count these pixels: at most a
//! handful per 5000, f32 only so far).
//!
//! ## How the loops are built
//!
//! Each model's kernel ([`BatchDistortion`]) evaluates its formula as straight-line code: no
//! branch on a point's value, validity computed as a flag beside the value (`select` instead
//! of `if`). Projection calls the kernel's one-point form ([`DistortionKernel::distort_point`])
//! in one counted loop over the slices, which LLVM's loop vectoriser widens to the instruction
//! set the caller is compiled for, the AoS → SoA shuffles of the loads and stores included.
//! For the OpenCV and fisheye kernels ([`DistortionKernel::INTERLEAVED`]) the loop takes one
//! point from each quarter of the batch per iteration and runs the four through the kernel's
//! group form ([`DistortionKernel::distort_ray_group`]) step by step, so each vector iteration
//! holds four independent dependency chains (LLVM does not interleave a body this large itself,
//! and one chain leaves the core waiting on the √, divisions and polynomials in sequence); the
//! operations per point are the one-point form's, so the pixels are the same bits, wherever a
//! point sits in the batch (tested). Undistortion (Newton steps with a per-lane stop) takes
//! points [`LANES`] (16) at a time into structure-of-arrays lanes (`[S; LANES]` per quantity;
//! the tail padded with a harmless point) and runs each step as a loop over the lanes: two
//! AVX-512 registers per step, again two independent chains. A lane the kernel cannot decide
//! cheaply — behind the camera, NaN, outside the valid region or within
//! [`kernel::REGION_MARGIN_ULPS`] ulps of its edge, a non-finite pixel, an undistortion that
//! has not met its tolerance after [`kernel::FAST_NEWTON_STEPS`] steps — is flagged, and after
//! the loop each flagged point is recomputed by the per-point method, which returns its value
//! and its error. Invalid points therefore cost a per-point call each, valid ones never do.
//!
//! **Bit identity.** The OpenCV and pinhole kernels perform the per-point operations in the
//! same order (Rust never contracts `a·b + c` into a fused multiply-add), R·P + t is summed in
//! nalgebra's order, so their pixels are the per-point pixels bit for bit
//! (`core/tests/batch_projection.rs` asserts it for every model in f64 and f32). The fisheye
//! kernel needs atan and √: the scalar backends' atan is a branchy call that does not
//! vectorise, so the kernel uses its own branch-free arctangent ([`ATAN_MAX_ULPS`] ulps from
//! libm) and √(x² + y²) for the backend's hypot (≤ 1 ulp); the pixel offset from the principal
//! point then differs from the per-point one by at most (3κ + 4) ulps of its magnitude, with
//! κ = θ·θ_d′(θ)/θ_d(θ) the condition number of the fisheye polynomial at the point's angle (1
//! for an equidistant lens; the arctangent's 3 ulps of θ become 3κ ulps of θ_d), plus one ulp of
//! the pixel (asserted, with random lenses by proptest).
//!
//! **Vector width.** The core is compiled for the portable target (x86_64: SSE2, 2 f64 per
//! instruction). The public batch methods are `#[inline(always)]`, so a caller that enables a
//! wider instruction set on one function (`#[target_feature(enable = "avx2")]` after runtime
//! detection, as `host/benches/xcheck.rs` does) gets the same code compiled for it (the core's
//! only `unsafe` is the scalar √ of `math::fpu_instructions`, which LLVM widens with the rest;
//! `core/tests/batch_widths.rs` asserts the AVX2 and AVX-512 builds equal to the portable
//! one): Rust never contracts into FMAs, so the results are the same bits.
//!
//! **Undistortion** starts Newton from a fitted inverse of the radial map
//! ([`inverse_start`]), so most pixels need two steps (the fisheye's radial map is the whole
//! model, so its start usually meets the tolerance at the first test and no step is computed:
//! a step is taken only while some lane of the chunk misses it); the per-pixel status stays
//! honest (module docs of `undistort`). The per-point solver starts from x_d and takes 3–6
//! steps.
//!
//! **Jacobians** (2×3 for r, t, δ and P_w, 2×5 intrinsics, 2×N distortion per point) are
//! computed per point with the pose's exp(r) and J_r(r) hoisted out of the loop.
//!
//! ## The physical limit
//!
//! Floating-point operations per point of the fast path, counted from the kernels' source
//! (a multiply, an add and a compare count one each; a division and a square root count one
//! but take 4–20 cycles per vector where an FMA-able pair takes one):
//!
//! | kernel | + − × | ÷ | √ | other |
//! |---|---:|---:|---:|---|
//! | world → pixel, pinhole (R·P + t 18, X/Z and Y/Z 2, K 6) | 26 | 1 | 0 | 2 compares, 1 finiteness test |
//! | world → pixel, opencv5 (as above + D 27) | 53 | 1 | 0 | 3 compares, 1 finiteness test |
//! | world → pixel, opencv8 (+ the rational and prism terms) | 68 | 2 | 0 | as above |
//! | world → pixel, kannala_brandt4 (R·P + t 18, K 6, ρ² 3, ray-form atan 32 and one ÷, θ_d 10 and ÷ ρ, scale 2, fast test 2; no 1/Z) | 73 | 2 | 1 | selects of the atan bands |
//! | undistortion, opencv5: K⁻¹ 5 + 2 ÷, start 40, per Newton step ≈ 66 + 2 ÷ | 3 steps: 238 | 8 | 0 | |
//! | undistortion, kannala_brandt4: K⁻¹ 5 + 2 ÷, start 40, the residual test ≈ 48 + 1 ÷ (atan), x 5 + 1 ÷; a Newton step ≈ 30 + 1 ÷ only where needed | no step: 98 | 4 | 1 | |
//!
//! Measured on the development machine (AMD EPYC, f64, the portable build and AVX-512;
//! `calib-data/bench/batch-limit.md`, regenerated by `cargo bench -p obscura-core --bench
//! batch`, which measures the add/multiply and division peaks at each width): the fraction of
//! the time their operations take at those peaks that each kernel reaches, and, out of cache,
//! the share of the opencv5 kernel's time that the memory traffic alone costs (about half at
//! AVX-512, where 10⁶ points take ≈ 2.3 ns each against a traffic floor of ≈ 1.3 ns).

mod atan;
pub mod inverse_start;
mod jacobians;
pub mod kernel;
mod lanes;
mod project;
pub mod status;
mod undistort;

pub use atan::{ATAN_MAX_ULPS, atan_lanes, atan_ratio_select, atan_select};
pub use kernel::{BatchDistortion, DistortionKernel};
pub use lanes::{LANES, Lane, Mask};
pub use status::{BatchSummary, PointStatus};
pub use undistort::BatchUndistorter;

#[allow(unused_imports)]
use crate::camera::model::Camera;
