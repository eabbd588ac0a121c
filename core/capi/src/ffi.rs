//! The `extern "C"` functions of `obscura.h`: the only `unsafe` code of the crate.
//!
//! Each function first checks every pointer (NULL → `OBSCURA_ERR_NULL`, misaligned for its type
//! → `OBSCURA_ERR_MISALIGNED`), then copies the inputs, rejects a non-finite point or pixel
//! (`OBSCURA_ERR_NOT_FINITE`: the one place where the interface is stricter than the Rust API,
//! which projects Z = +∞ to the principal point, the limit of X/Z, Y/Z), computes with safe code
//! ([`crate::camera`]) and writes the outputs only on success. The inputs are read completely
//! before anything is written, so an output may overlap an input (`obscura_project(&cam, p, p)`);
//! the batch forms (`obscura_project_n`, …) read and write point by point, and their outputs
//! must not overlap their inputs.
//!
//! What the checks cannot see is the caller's part of the contract, stated in each function's
//! `# Safety`: a non-NULL pointer points to live memory of the documented size (three doubles
//! for `xyz`, …) that no other thread writes during the call. All the pointed-to types are
//! plain numbers, for which every bit pattern is a valid value, so reading them is sound for
//! any initialised memory (a model number that names no model is a status, not undefined
//! behaviour).
#![allow(unsafe_code)] // the FFI boundary: raw pointers from C, checked here and nowhere else

use core::ffi::c_char;

use obscura_core::Real;

use crate::camera::{
    CameraOp, CameraParams, Check, Project, ProjectEach, Unproject, UnprojectEach, with_camera,
};
use crate::status::{message, status_of};
use crate::types::obscura_status_code::{self, *};
use crate::types::{obscura_camera, obscura_camera_f32, obscura_status};

/// A pointer failure of the boundary.
fn check<T>(ptr: *const T) -> Result<(), obscura_status_code> {
    if ptr.is_null() {
        Err(OBSCURA_ERR_NULL)
    } else if !ptr.is_aligned() {
        Err(OBSCURA_ERR_MISALIGNED)
    } else {
        Ok(())
    }
}

/// `*ptr`, after [`check`]. Used only with the interface's plain-number types (the camera
/// structs, arrays of `f64` or `f32`), whose every bit pattern is a valid value.
///
/// # Safety
/// If `ptr` is non-NULL and aligned it must point to a live, initialised `T` that no one writes
/// during the call.
unsafe fn read<T: Copy>(ptr: *const T) -> Result<T, obscura_status_code> {
    check(ptr)?;
    // SAFETY: `check` proved `ptr` non-NULL and aligned; the caller guarantees it points to a
    // live, initialised `T` (the function's documented contract). `T` is `Copy` plain data.
    Ok(unsafe { ptr.read() })
}

/// Runs `op` on the camera behind `cam` and converts the outcome to a status.
///
/// # Safety
/// As [`read`] for `cam`.
unsafe fn run<C: CameraParams + Copy, O: CameraOp<C::Scalar>>(
    cam: *const C,
    op: O,
    out: impl FnOnce(O::Output),
) -> obscura_status {
    // SAFETY: forwarded contract of the caller.
    let camera = match unsafe { read(cam) } {
        Ok(c) => c,
        Err(s) => return failed(s),
    };
    match with_camera(&camera, op) {
        Ok(result) => {
            out(result);
            OBSCURA_OK as obscura_status
        }
        Err(e) => status_of(e) as obscura_status,
    }
}

/// The status of a failure of the boundary or of the core.
fn failed(s: obscura_status_code) -> obscura_status {
    s as obscura_status
}

/// Whether `cam` describes a camera the interface can use: image size ≥ 1, focal lengths
/// positive and finite, principal point and skew finite, a known model whose coefficients (the
/// ones it uses) are finite and have a computable valid region. Every other function makes the
/// same check on each call.
///
/// Returns `OBSCURA_OK`, `OBSCURA_ERR_NULL`, `OBSCURA_ERR_MISALIGNED` or
/// `OBSCURA_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `cam` is NULL or points to a live `obscura_camera`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_camera_check(cam: *const obscura_camera) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { run(cam, Check, |()| {}) }
}

/// `obscura_camera_check` for an `obscura_camera_f32`.
///
/// # Safety
/// `cam` is NULL or points to a live `obscura_camera_f32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_camera_check_f32(
    cam: *const obscura_camera_f32,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { run(cam, Check, |()| {}) }
}

/// The pixel `uv` = (u, v) of the camera-frame point `xyz` = (X, Y, Z): u = K·D(X/Z, Y/Z).
///
/// Returns `OBSCURA_OK` (and writes `uv`), `OBSCURA_ERR_NULL`, `OBSCURA_ERR_MISALIGNED`,
/// `OBSCURA_ERR_INVALID_ARGUMENT` (the camera), `OBSCURA_ERR_BEHIND_CAMERA` (Z ≤ 0),
/// `OBSCURA_ERR_OUTSIDE_VALID_REGION` (beyond the lens' valid region) or
/// `OBSCURA_ERR_NOT_FINITE` (NaN or ±∞ in `xyz` — Z = +∞ included, which the Rust API
/// projects to the principal point —, an overflowing pixel).
///
/// # Safety
/// Each pointer is NULL or points to live memory: an `obscura_camera`, 3 doubles, 2 doubles.
/// cbindgen:ptrs-as-arrays=[[xyz; 3], [uv; 2]]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_project(
    cam: *const obscura_camera,
    xyz: *const f64,
    uv: *mut f64,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { project(cam, xyz, uv) }
}

/// `obscura_project` in single precision.
///
/// # Safety
/// Each pointer is NULL or points to live memory: an `obscura_camera_f32`, 3 floats, 2 floats.
/// cbindgen:ptrs-as-arrays=[[xyz; 3], [uv; 2]]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_project_f32(
    cam: *const obscura_camera_f32,
    xyz: *const f32,
    uv: *mut f32,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { project(cam, xyz, uv) }
}

/// The unit ray `ray` = (x, y, z)/‖(x, y, 1)‖ of the pixel `uv`, (x, y) its undistorted
/// normalised point (safeguarded Newton, to the precision of the scalar, at most 32 steps).
///
/// Returns `OBSCURA_OK` (and writes `ray`), `OBSCURA_ERR_NULL`, `OBSCURA_ERR_MISALIGNED`,
/// `OBSCURA_ERR_INVALID_ARGUMENT` (the camera), `OBSCURA_ERR_NOT_FINITE` (NaN or ±∞ in `uv`),
/// `OBSCURA_ERR_OUTSIDE_VALID_REGION` (no preimage in the lens' valid region),
/// `OBSCURA_ERR_NOT_CONVERGED` or, for the fisheye, `OBSCURA_ERR_BEHIND_CAMERA` (a ray at 90°
/// or more).
///
/// # Safety
/// Each pointer is NULL or points to live memory: an `obscura_camera`, 2 doubles, 3 doubles.
/// cbindgen:ptrs-as-arrays=[[uv; 2], [ray; 3]]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_unproject(
    cam: *const obscura_camera,
    uv: *const f64,
    ray: *mut f64,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { unproject(cam, uv, ray) }
}

/// `obscura_unproject` in single precision.
///
/// # Safety
/// Each pointer is NULL or points to live memory: an `obscura_camera_f32`, 2 floats, 3 floats.
/// cbindgen:ptrs-as-arrays=[[uv; 2], [ray; 3]]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_unproject_f32(
    cam: *const obscura_camera_f32,
    uv: *const f32,
    ray: *mut f32,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { unproject(cam, uv, ray) }
}

/// The message of a status: a static NUL-terminated English string, never NULL
/// (`"unknown status code"` for a value that is no code).
#[unsafe(no_mangle)]
pub extern "C" fn obscura_status_str(s: obscura_status) -> *const c_char {
    message(s).as_ptr()
}

/// Project for either scalar: checks all three pointers, then reads, computes, writes.
///
/// # Safety
/// As `obscura_project`.
unsafe fn project<C>(cam: *const C, xyz: *const C::Scalar, uv: *mut C::Scalar) -> obscura_status
where
    C: CameraParams + Copy,
{
    let (xyz, uv) = (xyz.cast::<[C::Scalar; 3]>(), uv.cast::<[C::Scalar; 2]>());
    if let Err(s) = check(cam).and(check(xyz)).and(check(uv.cast_const())) {
        return failed(s);
    }
    // SAFETY: `cam` and `xyz` are checked and, by the caller's contract, point to a camera and
    // three scalars.
    let point = match unsafe { read(xyz) } {
        Ok(p) if p.iter().all(|v| v.is_finite()) => p,
        Ok(_) => return failed(OBSCURA_ERR_NOT_FINITE),
        Err(s) => return failed(s),
    };
    // SAFETY: as above. The output write: `uv` is checked non-NULL and aligned and, by the
    // contract, points to two writable scalars; `point` and the camera are copies, so an
    // overlap with the inputs is harmless.
    unsafe { run(cam, Project(point), |p| uv.write(p)) }
}

/// Unproject for either scalar: checks all three pointers, then reads, computes, writes.
///
/// # Safety
/// As `obscura_unproject`.
unsafe fn unproject<C>(cam: *const C, uv: *const C::Scalar, ray: *mut C::Scalar) -> obscura_status
where
    C: CameraParams + Copy,
{
    let (uv, ray) = (uv.cast::<[C::Scalar; 2]>(), ray.cast::<[C::Scalar; 3]>());
    if let Err(s) = check(cam).and(check(uv)).and(check(ray.cast_const())) {
        return failed(s);
    }
    // SAFETY: `cam` and `uv` are checked and, by the caller's contract, point to a camera and
    // two scalars.
    let pixel = match unsafe { read(uv) } {
        Ok(p) if p.iter().all(|v| v.is_finite()) => p,
        Ok(_) => return failed(OBSCURA_ERR_NOT_FINITE),
        Err(s) => return failed(s),
    };
    // SAFETY: as above; `ray` is checked non-NULL and aligned and points to three writable
    // scalars by the contract; the inputs are copies already.
    unsafe { run(cam, Unproject(pixel), |r| ray.write(r)) }
}

/// The batch form of `obscura_project`: projects the `n` points `xyz[3i..3i+3]` into
/// `uv[2i..2i+2]`, validating and building the camera once (which is most of the cost of a
/// single call on a microcontroller: core/capi/README.md), and writes each point's status to
/// `statuses[i]` when `statuses` is not NULL. A point that fails leaves its pixel untouched.
///
/// Returns the failure of the boundary or of the camera (nothing written), else `OBSCURA_OK`
/// if every point succeeded, else the status of the first point that failed.
///
/// # Safety
/// `cam` is NULL or points to a live `obscura_camera`; `xyz` is NULL or points to 3·n doubles,
/// `uv` to 2·n doubles and `statuses` (may be NULL) to n statuses, the outputs not overlapping
/// the inputs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_project_n(
    cam: *const obscura_camera,
    n: usize,
    xyz: *const f64,
    uv: *mut f64,
    statuses: *mut obscura_status,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { project_each(cam, n, xyz, uv, statuses) }
}

/// `obscura_project_n` in single precision.
///
/// # Safety
/// As `obscura_project_n`, with an `obscura_camera_f32` and floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_project_n_f32(
    cam: *const obscura_camera_f32,
    n: usize,
    xyz: *const f32,
    uv: *mut f32,
    statuses: *mut obscura_status,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { project_each(cam, n, xyz, uv, statuses) }
}

/// The batch form of `obscura_unproject`: the `n` pixels `uv[2i..2i+2]` to the unit rays
/// `ray[3i..3i+3]`, the camera validated once; statuses and return value as
/// `obscura_project_n`.
///
/// # Safety
/// `cam` is NULL or points to a live `obscura_camera`; `uv` is NULL or points to 2·n doubles,
/// `ray` to 3·n doubles and `statuses` (may be NULL) to n statuses, the outputs not overlapping
/// the inputs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_unproject_n(
    cam: *const obscura_camera,
    n: usize,
    uv: *const f64,
    ray: *mut f64,
    statuses: *mut obscura_status,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { unproject_each(cam, n, uv, ray, statuses) }
}

/// `obscura_unproject_n` in single precision.
///
/// # Safety
/// As `obscura_unproject_n`, with an `obscura_camera_f32` and floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn obscura_unproject_n_f32(
    cam: *const obscura_camera_f32,
    n: usize,
    uv: *const f32,
    ray: *mut f32,
    statuses: *mut obscura_status,
) -> obscura_status {
    // SAFETY: the caller's contract above.
    unsafe { unproject_each(cam, n, uv, ray, statuses) }
}

/// Whether `n` elements of `T` fit the address space (a requirement of pointer offsets).
fn fits<T>(n: usize) -> bool {
    n.checked_mul(size_of::<T>())
        .is_some_and(|bytes| bytes <= isize::MAX as usize)
}

/// The statuses pointer: NULL (not wanted) or checked.
fn check_optional<T>(ptr: *const T) -> Result<(), obscura_status_code> {
    if ptr.is_null() { Ok(()) } else { check(ptr) }
}

/// Batch project for either scalar.
///
/// # Safety
/// As [`obscura_project_n`].
unsafe fn project_each<C: CameraParams + Copy>(
    cam: *const C,
    n: usize,
    xyz: *const C::Scalar,
    uv: *mut C::Scalar,
    statuses: *mut obscura_status,
) -> obscura_status {
    let (xyz, uv) = (xyz.cast::<[C::Scalar; 3]>(), uv.cast::<[C::Scalar; 2]>());
    if let Err(s) = check(cam)
        .and(check(xyz))
        .and(check(uv.cast_const()))
        .and(check_optional(statuses.cast_const()))
    {
        return failed(s);
    }
    if !fits::<[C::Scalar; 3]>(n) {
        return failed(OBSCURA_ERR_INVALID_ARGUMENT);
    }
    let mut first_failure = OBSCURA_OK as obscura_status;
    let op = ProjectEach {
        n,
        // SAFETY: i < n, and `xyz` points to n checked, aligned points (the contract).
        input: |i: usize| unsafe { xyz.add(i).read() },
        output: |i: usize, r: Result<[C::Scalar; 2], obscura_core::Error>| {
            let s = match r {
                Ok(p) => {
                    // SAFETY: i < n; `uv` points to n writable pixels that overlap no input.
                    unsafe { uv.add(i).write(p) };
                    OBSCURA_OK as obscura_status
                }
                Err(e) => status_of(e) as obscura_status,
            };
            if first_failure == OBSCURA_OK as obscura_status {
                first_failure = s;
            }
            if !statuses.is_null() {
                // SAFETY: i < n; `statuses` is non-NULL, checked, and points to n statuses.
                unsafe { statuses.add(i).write(s) };
            }
        },
    };
    // SAFETY: `cam` checked; the caller's contract.
    let s = unsafe { run(cam, op, |()| {}) };
    if s == OBSCURA_OK as obscura_status {
        first_failure
    } else {
        s
    }
}

/// Batch unproject for either scalar.
///
/// # Safety
/// As [`obscura_unproject_n`].
unsafe fn unproject_each<C: CameraParams + Copy>(
    cam: *const C,
    n: usize,
    uv: *const C::Scalar,
    ray: *mut C::Scalar,
    statuses: *mut obscura_status,
) -> obscura_status {
    let (uv, ray) = (uv.cast::<[C::Scalar; 2]>(), ray.cast::<[C::Scalar; 3]>());
    if let Err(s) = check(cam)
        .and(check(uv))
        .and(check(ray.cast_const()))
        .and(check_optional(statuses.cast_const()))
    {
        return failed(s);
    }
    if !fits::<[C::Scalar; 3]>(n) {
        return failed(OBSCURA_ERR_INVALID_ARGUMENT);
    }
    let mut first_failure = OBSCURA_OK as obscura_status;
    let op = UnprojectEach {
        n,
        // SAFETY: i < n, and `uv` points to n checked, aligned pixels (the contract).
        input: |i: usize| unsafe { uv.add(i).read() },
        output: |i: usize, r: Result<[C::Scalar; 3], obscura_core::Error>| {
            let s = match r {
                Ok(p) => {
                    // SAFETY: i < n; `ray` points to n writable rays that overlap no input.
                    unsafe { ray.add(i).write(p) };
                    OBSCURA_OK as obscura_status
                }
                Err(e) => status_of(e) as obscura_status,
            };
            if first_failure == OBSCURA_OK as obscura_status {
                first_failure = s;
            }
            if !statuses.is_null() {
                // SAFETY: i < n; `statuses` is non-NULL, checked, and points to n statuses.
                unsafe { statuses.add(i).write(s) };
            }
        },
    };
    // SAFETY: `cam` checked; the caller's contract.
    let s = unsafe { run(cam, op, |()| {}) };
    if s == OBSCURA_OK as obscura_status {
        first_failure
    } else {
        s
    }
}

/// A reachable panic, for the test that the `nopanic` proof catches one (feature
/// `deliberate-panic`, never in a product): indexes a table of three out of bounds for
/// `index` ≥ 3.
///
/// cbindgen:ignore
#[cfg(feature = "deliberate-panic")]
#[unsafe(no_mangle)]
pub extern "C" fn obscura_capi_deliberate_panic(index: usize) -> u32 {
    const TABLE: [u32; 3] = [1, 2, 3];
    TABLE[index]
}
