//! The per-model lane kernels: distortion of [`LANES`] normalised points at once (the same
//! operations, in the same order, as the model's per-point `distort`), and the vectorised
//! Newton iteration of the batch undistortion.
//!
//! A kernel also returns a *fast* mask: lanes it could decide without the per-point API. A
//! lane that is not fast (outside, or within a few ulps of, the valid region; non-finite input
//! or result; an undistortion that did not meet its tolerance) is recomputed by the per-point
//! API afterwards, so the kernels never need to classify an error.

use crate::camera::distortion::{
    Distortion, KannalaBrandt4, NoDistortion, OpenCvDistortion, UndistortOptions,
};
use crate::math::{Real, c};

use super::atan::{atan_lanes, atan_ratio_select_lanes};
use super::inverse_start::InverseStart;
use super::lanes::{LANES, Lane, Mask, all, select, splat};

/// Relative margin, in ulps, inside which a lane next to the boundary of the valid region is
/// left to the per-point API: the batch does not see the region's exact squared radius (only
/// its radius, whose square may differ from it by 2 ulps), and the fisheye kernel's angle
/// differs from the backend's by up to [`super::atan::ATAN_MAX_ULPS`].
pub const REGION_MARGIN_ULPS: f64 = 16.0;

/// Largest |x|² the fisheye kernel decides itself: beyond it r = √(x² + y²) would overflow
/// (the per-point API uses an overflow-free hypot), 10³⁰ is an 89.99999999999994° ray.
const FISHEYE_FAST_U_MAX: f64 = 1e30;

/// Fixed Newton steps of the batch undistortion before a lane is handed to the per-point
/// solver. From the fitted start two steps reach 1e-12 for ordinary lenses (module docs of
/// [`super::inverse_start`]); the fourth covers strong tangential terms. Each step is taken
/// only while some lane of the chunk still misses its tolerance.
pub const FAST_NEWTON_STEPS: u32 = 4;

/// Rounding floor of the batch's residual test, in units of ε·(|x_d|∞ + |x|∞): a residual
/// this small is at the resolution of the scalar type (the per-point solver accepts between 2
/// and 64 such units of its own, slightly larger, scale).
pub const FAST_FLOOR_ULPS: f64 = 8.0;

/// A lens model with a vectorised batch kernel. Implemented for every model of the crate:
/// [`NoDistortion`], [`OpenCvDistortion`] (4, 5, 8, 12 coefficients) and [`KannalaBrandt4`].
pub trait BatchDistortion<S: Real, const N: usize>: Distortion<S, N> {
    /// The kernel with the coefficients laid out for the lanes.
    type Kernel: DistortionKernel<S>;
    /// The kernel of this model (copied once per batch).
    fn kernel(&self) -> Self::Kernel;
}

/// The lane operations of a lens model (see the module docs for the fast mask).
pub trait DistortionKernel<S: Real>: Copy {
    /// x_d = D(x) for one point, and whether it is fast: straight-line code with no branch on
    /// the point's value (selects only), so that a loop over many points calling it is
    /// vectorised by LLVM's loop vectoriser at whatever width the caller is compiled for.
    fn distort_point(&self, x: S, y: S) -> (S, S, bool);

    /// x_d = D(X/Z, Y/Z) for one camera-frame point (X, Y, Z) with Z > 0 (the caller flags
    /// the others), and whether it is fast. The default divides as the per-point projection
    /// does — x = X·(1/Z), y = Y·(1/Z), then [`Self::distort_point`] — which keeps the OpenCV
    /// and pinhole kernels bit for bit; a kernel within a stated bound of the per-point API may
    /// use a form with fewer divisions.
    #[inline(always)]
    fn distort_ray(&self, x: S, y: S, z: S) -> (S, S, bool) {
        let iz = z.recip();
        self.distort_point(x * iz, y * iz)
    }

    /// Whether the batch projection should run this kernel on several interleaved streams of
    /// points ([`Self::distort_ray_group`]). Worth it for a kernel whose one-ray form is a long
    /// dependency chain (the fisheye's √, division, arctangent, polynomial, division): LLVM's
    /// loop vectoriser does not interleave a loop body that large itself, and one chain per
    /// vector leaves the out-of-order core waiting on latencies.
    const INTERLEAVED: bool = false;

    /// [`Self::distort_ray`] of `M` rays at once: the same operations on each (so the same
    /// bits), which a kernel with [`Self::INTERLEAVED`] orders step by step over all `M`.
    #[inline(always)]
    fn distort_ray_group<const M: usize>(
        &self,
        x: [S; M],
        y: [S; M],
        z: [S; M],
    ) -> ([S; M], [S; M], [bool; M]) {
        let (mut xd, mut yd, mut ok) = (x, y, [false; M]);
        for i in 0..M {
            (xd[i], yd[i], ok[i]) = self.distort_ray(x[i], y[i], z[i]);
        }
        (xd, yd, ok)
    }

    /// x_d = D(x) for every lane, and which lanes are fast: [`Self::distort_point`] lane by
    /// lane.
    #[inline(always)]
    fn distort(&self, x: &Lane<S>, y: &Lane<S>) -> (Lane<S>, Lane<S>, Mask) {
        let mut xd = *x;
        let mut yd = *y;
        let mut ok = [false; LANES];
        for i in 0..LANES {
            (xd[i], yd[i], ok[i]) = self.distort_point(x[i], y[i]);
        }
        (xd, yd, ok)
    }

    /// The radial map r ↦ r_d along the x axis (no tangential terms) and the largest r on
    /// which it is increasing, for the Newton start.
    fn radial(&self, r: S) -> S;

    /// Upper end of the radial map's increasing range (inside the valid region).
    fn radial_limit(&self) -> S;

    /// Newton from the fitted start for every lane: the undistorted point and which lanes met
    /// `tolerance` (≥ the rounding floor) inside the valid region.
    fn undistort(
        &self,
        start: &InverseStart<S>,
        xd: &Lane<S>,
        yd: &Lane<S>,
        tolerance: S,
    ) -> (Lane<S>, Lane<S>, Mask);
}

/// Per-lane rounding floor of the residual test, FAST_FLOOR_ULPS·ε·(|target|∞ + |x|∞).
#[inline(always)]
fn floor_tolerance<S: Real>(tolerance: S, tx: S, ty: S, x: S, y: S) -> S {
    let f = c::<S>(FAST_FLOOR_ULPS) * S::EPSILON * (tx.abs().max(ty.abs()) + x.abs().max(y.abs()));
    tolerance.max(f)
}

/// The options' tolerance as the batch uses it (NaN and negative values act as 0).
#[inline]
pub(crate) fn batch_tolerance<S: Real>(options: &UndistortOptions<S>) -> S {
    if options.tolerance > S::ZERO {
        options.tolerance
    } else {
        S::ZERO
    }
}

// ---------------------------------------------------------------------------------------------
// No distortion.

/// The kernel of [`NoDistortion`]: x_d = x.
#[derive(Clone, Copy, Debug)]
pub struct IdentityKernel;

impl<S: Real> BatchDistortion<S, 0> for NoDistortion<S> {
    type Kernel = IdentityKernel;
    #[inline]
    fn kernel(&self) -> IdentityKernel {
        IdentityKernel
    }
}

impl<S: Real> DistortionKernel<S> for IdentityKernel {
    #[inline(always)]
    fn distort_point(&self, x: S, y: S) -> (S, S, bool) {
        (x, y, x.both_finite(y))
    }
    #[inline]
    fn radial(&self, r: S) -> S {
        r
    }
    #[inline]
    fn radial_limit(&self) -> S {
        S::ONE
    }
    #[inline(always)]
    fn undistort(
        &self,
        _start: &InverseStart<S>,
        xd: &Lane<S>,
        yd: &Lane<S>,
        _tolerance: S,
    ) -> (Lane<S>, Lane<S>, Mask) {
        self.distort(xd, yd)
    }
}

// ---------------------------------------------------------------------------------------------
// OpenCV radial-tangential.

/// The kernel of [`OpenCvDistortion`] with `N` coefficients: the twelve coefficients by name
/// (absent ones 0) and the squared radius below which a lane is decided in the loop.
#[derive(Clone, Copy, Debug)]
pub struct OpenCvKernel<S, const N: usize> {
    k: [S; 12],
    /// r_valid²·(1 − [`REGION_MARGIN_ULPS`]·ε).
    u_fast: S,
    /// r_valid, the radius of the valid disc.
    r_valid: S,
}

impl<S: Real, const N: usize> BatchDistortion<S, N> for OpenCvDistortion<S, N>
where
    OpenCvDistortion<S, N>: Distortion<S, N>,
{
    type Kernel = OpenCvKernel<S, N>;
    fn kernel(&self) -> OpenCvKernel<S, N> {
        let mut k = [S::ZERO; 12];
        for (dst, src) in k.iter_mut().zip(self.coefficients()) {
            *dst = src;
        }
        let r = self.max_valid_radius();
        OpenCvKernel {
            k,
            u_fast: r * r * (S::ONE - c::<S>(REGION_MARGIN_ULPS) * S::EPSILON),
            r_valid: r,
        }
    }
}

impl<S: Real, const N: usize> OpenCvKernel<S, N> {
    /// The model's distortion at one lane, operation for operation as the per-point code
    /// (`distort_polynomial` for N ≤ 5, the full rational + prism form otherwise).
    #[inline(always)]
    fn distort_one(&self, x: S, y: S) -> (S, S, S) {
        let [k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4] = self.k;
        let two = S::TWO;
        let u = x * x + y * y;
        if N <= 5 {
            let radial = S::ONE + u * (k1 + u * (k2 + u * k3));
            let a1 = two * x * y;
            (
                x * radial + p1 * a1 + p2 * (u + two * x * x),
                y * radial + p1 * (u + two * y * y) + p2 * a1,
                u,
            )
        } else {
            // The per-point code divides by D only when some of k4…k6 is non-zero; with all
            // three zero D evaluates to exactly 1 and N/1 = N, so dividing always is the same.
            let n = S::ONE + u * (k1 + u * (k2 + u * k3));
            let d = S::ONE + u * (k4 + u * (k5 + u * k6));
            let radial = n / d;
            let a1 = two * x * y;
            let a2 = u + two * x * x;
            let a3 = u + two * y * y;
            (
                x * radial + p1 * a1 + p2 * a2 + u * (s1 + s2 * u),
                y * radial + p1 * a3 + p2 * a1 + u * (s3 + s4 * u),
                u,
            )
        }
    }

    /// Value and Jacobian of the model at one lane (the formulas of the per-point
    /// `evaluate`).
    #[inline(always)]
    fn evaluate_one(&self, x: S, y: S) -> ([S; 2], [[S; 2]; 2], S) {
        let [k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4] = self.k;
        let two = S::TWO;
        let three = c::<S>(3.0);
        let six = c::<S>(6.0);
        let u = x * x + y * y;
        let n = S::ONE + u * (k1 + u * (k2 + u * k3));
        let dn = k1 + u * (two * k2 + three * k3 * u);
        let (radial, d_radial) = if N > 5 {
            let d = S::ONE + u * (k4 + u * (k5 + u * k6));
            let dd = k4 + u * (two * k5 + three * k6 * u);
            let r = n / d;
            (r, (dn - r * dd) / d)
        } else {
            (n, dn)
        };
        let a1 = two * x * y;
        let a2 = u + two * x * x;
        let a3 = u + two * y * y;
        let (sx, sy, px, py) = if N > 8 {
            (
                s1 + two * s2 * u,
                s3 + two * s4 * u,
                u * (s1 + s2 * u),
                u * (s3 + s4 * u),
            )
        } else {
            (S::ZERO, S::ZERO, S::ZERO, S::ZERO)
        };
        let value = [
            x * radial + p1 * a1 + p2 * a2 + px,
            y * radial + p1 * a3 + p2 * a1 + py,
        ];
        let cross = a1 * d_radial + two * (p1 * x + p2 * y);
        let jacobian = [
            [
                radial + two * x * x * d_radial + two * p1 * y + six * p2 * x + two * x * sx,
                cross + two * y * sx,
            ],
            [
                cross + two * x * sy,
                radial + two * y * y * d_radial + six * p1 * y + two * p2 * x + two * y * sy,
            ],
        ];
        (value, jacobian, u)
    }
}

impl<S: Real, const N: usize> DistortionKernel<S> for OpenCvKernel<S, N> {
    #[inline(always)]
    fn distort_point(&self, x: S, y: S) -> (S, S, bool) {
        let (a, b, u) = self.distort_one(x, y);
        (a, b, u < self.u_fast)
    }

    /// Interleaved too: at AVX-512 the opencv5 projection ran 1.4 ns per point in cache
    /// against 2.0 on one stream (development machine).
    const INTERLEAVED: bool = true;

    /// The default [`DistortionKernel::distort_ray`] (1/Z, X·(1/Z), Y·(1/Z), the model) for
    /// `M` rays, each step for all of them before the next: the same operations, so the same
    /// bits.
    #[inline(always)]
    fn distort_ray_group<const M: usize>(
        &self,
        x: [S; M],
        y: [S; M],
        z: [S; M],
    ) -> ([S; M], [S; M], [bool; M]) {
        let mut iz = z;
        for i in 0..M {
            iz[i] = z[i].recip();
        }
        let (mut xn, mut yn) = (x, y);
        for i in 0..M {
            xn[i] = x[i] * iz[i];
            yn[i] = y[i] * iz[i];
        }
        let (mut xd, mut yd, mut ok) = (x, y, [false; M]);
        for i in 0..M {
            (xd[i], yd[i], ok[i]) = self.distort_point(xn[i], yn[i]);
        }
        (xd, yd, ok)
    }

    /// r·N(r²)/D(r²).
    fn radial(&self, r: S) -> S {
        let [k1, k2, _, _, k3, k4, k5, k6, ..] = self.k;
        let u = r * r;
        let n = S::ONE + u * (k1 + u * (k2 + u * k3));
        let d = S::ONE + u * (k4 + u * (k5 + u * k6));
        r * (n / d)
    }

    fn radial_limit(&self) -> S {
        self.r_valid
    }

    #[inline(always)]
    fn undistort(
        &self,
        start: &InverseStart<S>,
        xd: &Lane<S>,
        yd: &Lane<S>,
        tolerance: S,
    ) -> (Lane<S>, Lane<S>, Mask) {
        let mut q = splat(S::ZERO);
        for i in 0..LANES {
            q[i] = xd[i] * xd[i] + yd[i] * yd[i];
        }
        let s = start.eval(&q);
        let mut x = splat(S::ZERO);
        let mut y = splat(S::ZERO);
        for i in 0..LANES {
            x[i] = s[i] * xd[i];
            y[i] = s[i] * yd[i];
        }
        let mut done = [false; LANES];
        for _ in 0..=FAST_NEWTON_STEPS {
            let mut nx = x;
            let mut ny = y;
            for i in 0..LANES {
                let (v, j, u) = self.evaluate_one(x[i], y[i]);
                let (fx, fy) = (v[0] - xd[i], v[1] - yd[i]);
                let residual = fx.abs().max(fy.abs());
                done[i] = (residual <= floor_tolerance(tolerance, xd[i], yd[i], x[i], y[i]))
                    & (u < self.u_fast);
                let [[a, b], [cc, d]] = j;
                let det = a * d - b * cc;
                nx[i] = x[i] - (d * fx - b * fy) / det;
                ny[i] = y[i] - (a * fy - cc * fx) / det;
            }
            if all(&done) {
                break;
            }
            x = select(&done, &x, &nx);
            y = select(&done, &y, &ny);
        }
        (x, y, done)
    }
}

// ---------------------------------------------------------------------------------------------
// Kannala-Brandt fisheye.

/// The kernel of [`KannalaBrandt4`]: its coefficients and the largest angle decided in the
/// loop.
#[derive(Clone, Copy, Debug)]
pub struct FisheyeKernel<S> {
    k: [S; 4],
    /// θ_max·(1 − [`REGION_MARGIN_ULPS`]·ε).
    theta_fast: S,
    /// Largest undistorted radius r = tan θ the batch undistortion accepts: the smaller of
    /// tan θ_fast and [`FISHEYE_FRONT_R_MAX`].
    r_front: S,
}

/// Largest undistorted radius the fisheye batch undistortion decides itself, r = 10³
/// (θ = 89.94°). Nearer 90° θ_d(atan r) is so flat in r that a residual within the tolerance
/// no longer tells a ray in front of the camera (a normalised point) from one at or beyond 90°
/// (the per-point solver's `BehindCamera`); those pixels go to the per-point solver, which
/// solves for θ itself.
const FISHEYE_FRONT_R_MAX: f64 = 1e3;

impl<S: Real> BatchDistortion<S, 4> for KannalaBrandt4<S> {
    type Kernel = FisheyeKernel<S>;
    fn kernel(&self) -> FisheyeKernel<S> {
        let theta_fast = self.max_angle() * (S::ONE - c::<S>(REGION_MARGIN_ULPS) * S::EPSILON);
        let r_max = c::<S>(FISHEYE_FRONT_R_MAX);
        let r_front = if theta_fast < S::FRAC_PI_2 {
            theta_fast.tan().min(r_max)
        } else {
            r_max
        };
        FisheyeKernel {
            k: self.coefficients(),
            theta_fast,
            r_front,
        }
    }
}

impl<S: Real> FisheyeKernel<S> {
    /// [`DistortionKernel::distort_ray`] for `L` rays, each step done for all of them before
    /// the next (the same operations on every ray, so every `L` gives the same bits; `L` > 1
    /// gives the out-of-order core `L` independent chains).
    ///
    /// θ = atan(ρ/Z) with ρ = √(X² + Y²), x_d = (θ·P(θ²)/ρ)·X: the same x_d as
    /// (θ_d/r)·(X/Z) with r = ρ/Z, since θ_d/r·X/Z = θ_d·X/ρ. Two divisions
    /// ([`super::atan_ratio_select`]'s and the one by ρ) where the normalised form takes three
    /// (1/Z, the arctangent's, θ/r).
    #[inline(always)]
    fn distort_rays<const L: usize>(
        &self,
        x: [S; L],
        y: [S; L],
        z: [S; L],
    ) -> ([S; L], [S; L], [bool; L]) {
        let [k1, k2, k3, k4] = self.k;
        let mut q = x;
        for i in 0..L {
            q[i] = x[i] * x[i] + y[i] * y[i];
        }
        // Never 0, so 1/ρ needs no branch: for ρ this small θ = ρ/Z to the last bit and
        // θ_d/ρ = 1/Z whatever ρ's rounding.
        let mut rho = q;
        for i in 0..L {
            rho[i] = q[i].sqrt().max(S::MIN_POSITIVE);
        }
        let th = atan_ratio_select_lanes(rho, z);
        // P(θ²) by Horner's rule as [`Self::poly`], one step for every ray at a time.
        let mut t = th;
        for i in 0..L {
            t[i] = th[i] * th[i];
        }
        let mut p = t;
        for i in 0..L {
            p[i] = k3 + t[i] * k4;
        }
        for i in 0..L {
            p[i] = k2 + t[i] * p[i];
        }
        for i in 0..L {
            p[i] = k1 + t[i] * p[i];
        }
        for i in 0..L {
            p[i] = S::ONE + t[i] * p[i];
        }
        let (mut xd, mut yd, mut ok) = (x, y, [false; L]);
        for i in 0..L {
            let s = (th[i] * p[i]) / rho[i];
            xd[i] = s * x[i];
            yd[i] = s * y[i];
            // |x|² = ρ²/Z² < FISHEYE_FAST_U_MAX, multiplied through by Z² (Z > 0).
            ok[i] = (q[i] < c::<S>(FISHEYE_FAST_U_MAX) * (z[i] * z[i])) & (th[i] < self.theta_fast);
        }
        (xd, yd, ok)
    }

    #[inline(always)]
    fn poly(&self, t: S) -> S {
        let [k1, k2, k3, k4] = self.k;
        S::ONE + t * (k1 + t * (k2 + t * (k3 + t * k4)))
    }
    #[inline(always)]
    fn dpoly(&self, t: S) -> S {
        let [k1, k2, k3, k4] = self.k;
        S::ONE
            + t * (c::<S>(3.0) * k1
                + t * (c::<S>(5.0) * k2 + t * (c::<S>(7.0) * k3 + t * c::<S>(9.0) * k4)))
    }
}

impl<S: Real> DistortionKernel<S> for FisheyeKernel<S> {
    /// θ = atan r, x_d = (θ·P(θ²)/r)·x as the per-point `distort`, with √(x² + y²) for its
    /// hypot (≤ 1 ulp apart) and the branch-free arctangent (≤
    /// [`super::atan::ATAN_MAX_ULPS`]).
    #[inline(always)]
    fn distort_point(&self, x: S, y: S) -> (S, S, bool) {
        self.distort_ray(x, y, S::ONE)
    }

    /// θ = atan(ρ/Z) with ρ = √(X² + Y²), x_d = (θ·P(θ²)/ρ)·X: the same x_d as
    /// (θ_d/r)·(X/Z) with r = ρ/Z, since θ_d/r·X/Z = θ_d·X/ρ. Two divisions
    /// ([`super::atan_ratio_select`]'s and the one by ρ) where the normalised form takes three
    /// (1/Z, the arctangent's, θ/r). The one-ray case of the kernel's step-by-step form for
    /// several rays, which [`DistortionKernel::distort_ray_group`] runs.
    #[inline(always)]
    fn distort_ray(&self, x: S, y: S, z: S) -> (S, S, bool) {
        let (a, b, ok) = self.distort_rays([x], [y], [z]);
        (a[0], b[0], ok[0])
    }

    const INTERLEAVED: bool = true;

    #[inline(always)]
    fn distort_ray_group<const M: usize>(
        &self,
        x: [S; M],
        y: [S; M],
        z: [S; M],
    ) -> ([S; M], [S; M], [bool; M]) {
        self.distort_rays(x, y, z)
    }

    /// θ(r)·P(θ²) with θ = atan r.
    fn radial(&self, r: S) -> S {
        let th = r.atan();
        th * self.poly(th * th)
    }

    fn radial_limit(&self) -> S {
        self.r_front
    }

    /// Newton on g(r) = θ(r)·P(θ(r)²) = |x_d| in the undistorted radius r (g′ = P′(θ)/(1 + r²)),
    /// then x = (r/|x_d|)·x_d; the residual is |θ_d(θ) − |x_d||, the per-point solver's.
    #[inline(always)]
    fn undistort(
        &self,
        start: &InverseStart<S>,
        xd: &Lane<S>,
        yd: &Lane<S>,
        tolerance: S,
    ) -> (Lane<S>, Lane<S>, Mask) {
        let mut rd = splat(S::ZERO);
        let mut q = splat(S::ZERO);
        for i in 0..LANES {
            q[i] = xd[i] * xd[i] + yd[i] * yd[i];
            // Never 0, so r/|x_d| below needs no branch (the start and Newton give r ≈ |x_d|
            // for a radius this small, and x = (r/|x_d|)·x_d ≈ x_d).
            rd[i] = q[i].sqrt().max(S::MIN_POSITIVE);
        }
        let s = start.eval(&q);
        let mut r = splat(S::ZERO);
        for i in 0..LANES {
            r[i] = s[i] * rd[i];
        }
        let mut done = [false; LANES];
        for step in 0..=FAST_NEWTON_STEPS {
            let theta = atan_lanes(&r);
            let mut f = r;
            let mut t = r;
            for i in 0..LANES {
                let th = theta[i];
                t[i] = th * th;
                f[i] = th * self.poly(t[i]) - rd[i];
                let tol = floor_tolerance(tolerance, rd[i], S::ZERO, th, S::ZERO);
                done[i] = (f[i].abs() <= tol) & (r[i] < self.r_front) & (r[i] >= S::ZERO);
            }
            // The step is computed only when a lane needs it (from the fitted start most chunks
            // meet the tolerance at once), and never after the last test.
            if all(&done) || step == FAST_NEWTON_STEPS {
                break;
            }
            for i in 0..LANES {
                // r − f/g′ with g′ = P′(θ)/(1 + r²): one division.
                let nr = r[i] - f[i] * (S::ONE + r[i] * r[i]) / self.dpoly(t[i]);
                r[i] = if done[i] { r[i] } else { nr };
            }
        }
        let mut x = *xd;
        let mut y = *yd;
        for i in 0..LANES {
            let ratio = r[i] / rd[i];
            x[i] = ratio * xd[i];
            y[i] = ratio * yd[i];
            done[i] &= x[i].both_finite(y[i]);
        }
        (x, y, done)
    }
}
