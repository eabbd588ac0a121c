#!/usr/bin/env python3
"""Coefficients, error bound and hard-case references for the single-precision sine/cosine
kernels of `obscura_core::math::FpuF32` (core/src/math/fpu_backend.rs).

What it computes (mpmath, 60 significant digits, from the exact binary value of every f32):

1. The three-part Cody-Waite constant  pi/2 = C1 + C2 + C3 + d3  (each Ci the f32 nearest the
   remainder) and the f32 constant 2/pi; the reduction limit L = 2^15 and the largest quadrant
   index K it gives; the largest reduced argument R_MAX = (pi/2)(1/2 + dq), where dq bounds
   |fl(x * fl(2/pi)) - x * 2/pi| over |x| <= L; and, for every k in 1..K, the f32 closest to
   k*pi/2 (the smallest reduced argument that quadrant produces).
2. Minimax polynomials (Remez exchange on a dense grid, relative error) for
       sin r ~ r + r^3 * P(r^2),   P(z) = S1 + S2 z + S3 z^2 + S4 z^3
       cos r ~ 1 - r^2/2 + r^4 * Q(r^2),   Q(z) = Q1 + Q2 z + Q3 z^2 + Q4 z^3
   on |r| <= R_MAX, with coefficients rounded to f32 one at a time, the remaining ones refitted
   after each rounding. The approximation error of the final f32 polynomials is measured on a
   grid of 200 001 points (the error curves are smooth with a handful of extrema, so the grid
   maximum plus a relative margin of 1e-3 bounds the supremum).
3. The a-priori error bound of the kernels in ulp (see the module docs of fpu_backend.rs for the
   derivation): for every binade of the result, the approximation error, the rounding errors of
   the evaluation (each f32 operation contributing at most u = 2^-24 relative) and, on the
   reduction path, the error of the reduced argument, evaluated at the binade's worst end.
4. A table of hard cases for the shared checks: each f32 input's exact sine and cosine rounded
   to the nearest f64.

Outputs, next to this script and in the crate:
    calib-data/references/fpu/fpu_kernels.json        (everything above, values as decimal and
                                                       as IEEE-754 bit patterns)
    core/src/math/fpu_backend/coefficients.rs         (the kernel constants)
    core/checks/src/fpu/data.rs                       (the hard-case table)
The Rust files are what the crates load; the JSON is the record of the error analysis, read by
no test (core/tests/fpu_backend.rs checks the constants by independent arithmetic).

Regenerate (from the repository root; needs mpmath, tested with mpmath 1.3.0, Python 3.11;
takes about a minute):
    python3 calib-data/references/fpu/fpu_kernels.py
"""

import json
import os
import struct

import mpmath as mp

mp.mp.dps = 60
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))

U = mp.mpf(2) ** -24  # unit roundoff of f32 (half an ulp of 1)
REDUCTION_LIMIT = mp.mpf(2) ** 15  # |x| <= L takes the Cody-Waite path
TINY = mp.mpf(2) ** -12  # |x| < TINY: sin x = x, cos x = 1 (correctly rounded)


def f32(x):
    """The f32 nearest x (round to nearest even), as an exact mpf."""
    with mp.workprec(24):
        y = +mp.mpf(x)
    f = float(y)  # exact: 24 bits fit in a double
    assert struct.unpack("<f", struct.pack("<f", f))[0] == f
    return mp.mpf(f)


def bits32(x):
    return struct.unpack("<I", struct.pack("<f", float(x)))[0]


def from_bits32(b):
    return mp.mpf(struct.unpack("<f", struct.pack("<I", b))[0])


def f64(x):
    """The f64 nearest x, as a Python float (mpmath rounds to nearest at 53 bits)."""
    with mp.workprec(53):
        return float(+mp.mpf(x))


def bits64(f):
    return struct.unpack("<Q", struct.pack("<d", f))[0]


def ulp_of_binade(e):
    """ulp of an f32 in [2^e, 2^(e+1))."""
    return mp.mpf(2) ** (e - 23)


# ---------------------------------------------------------------------------------------------
# 1. Reduction constants and their analysis
# ---------------------------------------------------------------------------------------------
PIO2 = mp.pi / 2
C1 = f32(PIO2)
C2 = f32(PIO2 - C1)
C3 = f32(PIO2 - C1 - C2)
D3 = PIO2 - C1 - C2 - C3
TWO_OVER_PI = f32(2 / mp.pi)
FRAC_PI_4_F32 = f32(mp.pi / 4)  # the direct path takes |x| <= this (it is above pi/4)
assert FRAC_PI_4_F32 > mp.pi / 4

# Largest |q| = |fl(x * TWO_OVER_PI)| and k; the round-to-integer trick needs |q| < 2^22.
Q_MAX = f32(REDUCTION_LIMIT * TWO_OVER_PI)
K_MAX = int(mp.nint(Q_MAX))
assert Q_MAX < 2**22
# |q - x*2/pi| <= L |c - 2/pi| + ulp(q)/2 with ulp(q) at Q_MAX's binade.
DQ = REDUCTION_LIMIT * abs(TWO_OVER_PI - 2 / mp.pi) + ulp_of_binade(int(mp.floor(mp.log(Q_MAX, 2)))) / 2
# r1 = x - k C1 is exact when |r1| < 1 (it is a multiple of 2^-23, see the module docs).
R_MAX_EXACT = PIO2 * (mp.mpf(1) / 2 + DQ)
R1_MAX = R_MAX_EXACT + K_MAX * abs(PIO2 - C1)
assert R1_MAX < 1


def reduction_error_coefficients(k):
    """(A, B) with |R - (rh + rl)| <= A |R| + B for quadrant index |k| (module docs, step R5)."""
    k = mp.mpf(k)
    p_hi = k * abs(C2) * (1 + U)
    p_lo = U * p_hi
    kc3 = k * abs(C3)
    kd3 = k * abs(D3)
    # |s| <= |R| + |t| + |p_lo| + |k C3| + |k d3|, |t| <= u |s|  =>  |t| <= u'(|R| + rest)
    up = U / (1 - U)
    t_a, t_b = up, up * (p_lo + kc3 + kd3)
    e1_a, e1_b = U * t_a, U * (t_b + p_lo)  # rounding of t - p_lo
    ep_b = U * kc3  # rounding of k * C3
    # |rest| <= |t| + |p_lo| + |k C3| + e1 + ep, rounding of the subtraction
    rest_a = t_a + e1_a
    rest_b = t_b + p_lo + kc3 + e1_b + ep_b
    e2_a, e2_b = U * rest_a, U * rest_b
    return e1_a + e2_a, kd3 + e1_b + ep_b + e2_b


def nearest_f32_to(y):
    e = int(mp.floor(mp.log(y, 2)))
    ulp = ulp_of_binade(e)
    x = mp.nint(y / ulp) * ulp
    return x


R_MIN = mp.inf
R_MIN_X = None
RED_WORST = []  # (B / ulp(sin R), k, x) per k: the reduction term of the bound
for k in range(1, K_MAX + 1):
    y = k * PIO2
    x = nearest_f32_to(y)
    if x > REDUCTION_LIMIT:
        continue
    r = abs(x - y)
    if r < R_MIN:
        R_MIN, R_MIN_X = r, x
    a, b = reduction_error_coefficients(k)
    e = int(mp.floor(mp.log(mp.sin(r), 2)))
    RED_WORST.append(((a * r + b) / ulp_of_binade(e), k, x, r))
RED_WORST.sort(key=lambda t: -t[0])
R_MAX = R_MAX_EXACT + max(reduction_error_coefficients(K_MAX)) * 2  # + |dR| (tiny)
Z_MAX = R_MAX**2

# ---------------------------------------------------------------------------------------------
# 2. Remez fits
# ---------------------------------------------------------------------------------------------


def sin_target(z):
    r = mp.sqrt(z)
    return (mp.sin(r) - r) / (r**3), r**3 / mp.sin(r)  # g(z), weight


def cos_target(z):
    r = mp.sqrt(z)
    return (mp.cos(r) - 1 + z / 2) / (z**2), z**2 / mp.cos(r)


def grid(n, zmax):
    # Chebyshev-like spacing in r = sqrt(z), denser at both ends.
    pts = []
    for i in range(n):
        t = (1 - mp.cos(mp.pi * (i + mp.mpf(1) / 2) / n)) / 2
        pts.append(zmax * t)
    return pts


def remez(target, fixed, free_powers, zmax, n_grid=3000, iters=30):
    """Minimise max |w (P - g)| over the grid, P = sum fixed[j] z^j + sum a_j z^j (j free).

    Returns the free coefficients and the levelled error."""
    zs = grid(n_grid, zmax)
    gw = [target(z) for z in zs]
    n = len(free_powers)

    def fixed_part(z):
        return sum(c * z**j for j, c in fixed.items())

    # initial reference: Chebyshev extrema spread over the grid
    ref = [int(round((n_grid - 1) * (1 - mp.cos(mp.pi * i / n)) / 2)) for i in range(n + 1)]
    coeffs = None
    for _ in range(iters):
        a = mp.matrix(n + 1, n + 1)
        b = mp.matrix(n + 1, 1)
        for row, idx in enumerate(ref):
            z = zs[idx]
            g, w = gw[idx]
            for col, j in enumerate(free_powers):
                a[row, col] = w * z**j
            a[row, n] = (-1) ** row
            b[row] = w * (g - fixed_part(z))
        sol = mp.lu_solve(a, b)
        coeffs = [sol[i] for i in range(n)]
        lev = abs(sol[n])

        def err(i):
            z = zs[i]
            g, w = gw[i]
            p = fixed_part(z) + sum(c * z**j for c, j in zip(coeffs, free_powers))
            return w * (p - g)

        es = [err(i) for i in range(n_grid)]
        # local extrema with alternating signs
        segs = []
        start = 0
        for i in range(1, n_grid + 1):
            if i == n_grid or mp.sign(es[i]) != mp.sign(es[start]):
                best = max(range(start, i), key=lambda j: abs(es[j]))
                segs.append(best)
                start = i
        while len(segs) > n + 1:
            if abs(es[segs[0]]) < abs(es[segs[-1]]):
                segs.pop(0)
            else:
                segs.pop()
        if len(segs) < n + 1:
            break
        emax = max(abs(e) for e in es)
        ref = segs
        if emax <= lev * (1 + mp.mpf(10) ** -6):
            break
    return coeffs, lev


def fit_rounded(target, fixed0, powers, zmax):
    """Round coefficients to f32 one by one (lowest power first), refitting the others."""
    fixed = dict(fixed0)
    free = list(powers)
    while free:
        coeffs, _ = remez(target, fixed, free, zmax)
        fixed[free[0]] = f32(coeffs[0])
        free = free[1:]
    return [fixed[j] for j in powers]


SIN_POWERS = [0, 1, 2, 3]
COS_POWERS = [0, 1, 2, 3]
SIN_C = fit_rounded(sin_target, {}, SIN_POWERS, Z_MAX)
COS_C = fit_rounded(cos_target, {}, COS_POWERS, Z_MAX)


def horner(cs, z):
    acc = mp.mpf(0)
    for c in reversed(cs):
        acc = acc * z + c
    return acc


def approx_error(kind, n=200001):
    """Max relative error of the f32-coefficient polynomial on (0, R_MAX], per binade of result."""
    worst = mp.mpf(0)
    for i in range(1, n + 1):
        r = R_MAX * i / n
        z = r * r
        if kind == "sin":
            v, y = r + r**3 * horner(SIN_C, z), mp.sin(r)
        else:
            v, y = 1 - z / 2 + z * z * horner(COS_C, z), mp.cos(r)
        worst = max(worst, abs(v - y) / abs(y))
    return worst * (1 + mp.mpf(10) ** -3)


APPROX_SIN = approx_error("sin")
APPROX_COS = approx_error("cos")

# ---------------------------------------------------------------------------------------------
# 3. The a-priori bound (module docs of fpu_backend.rs, steps K1-K4)
# ---------------------------------------------------------------------------------------------


def horner_err(cs, z):
    """(|computed - exact| bound, |exact| bound) for plain-f32 Horner at an exact f32 z >= 0.

    Each step is m = fl(z * acc), acc' = fl(m + c): the running bound grows as
    e' = z e + u z |acc| (1 + u) + u |acc'|."""
    acc_abs = abs(cs[-1])
    e = mp.mpf(0)
    for c in reversed(cs[:-1]):
        m_abs = z * (acc_abs + e)
        e = z * e + U * m_abs
        new_abs = abs(c) + m_abs + e
        e = e + U * new_abs
        acc_abs = abs(c) + z * acc_abs
    return e, acc_abs


def dpoly(cs, z):
    return sum(j * abs(c) * z ** (j - 1) for j, c in enumerate(cs) if j > 0)


def sin_kernel_error(rh, with_rl):
    """Absolute error bound of rh + tail (before the final rounding) against sin(rh + rl)."""
    z = rh * rh
    p_abs = abs(horner(SIN_C, z))
    pe, _ = horner_err(SIN_C, z * (1 + U))
    pe += dpoly(SIN_C, z * (1 + U)) * U * z  # z = fl(rh^2) carries relative error u
    w_rel = (1 + U) ** 2 - 1  # w = fl(fl(rh^2) rh)
    t_abs = rh**3 * p_abs
    e_wp = rh**3 * (w_rel * (p_abs + pe) + pe)
    e = e_wp
    rl = U * rh if with_rl else mp.mpf(0)
    # rlc = fl(rl - fl(rl * hz)) against rl cos(rh): |cos rh - (1 - rh^2/2)| <= rh^4/24
    e_rlc = rl * (rh**4 / 24 + U * z * (1 + U) / 2 + 2 * U)
    e += e_rlc
    e += rl * rl / 2  # second-order term of sin(rh + rl)
    e += U * (t_abs + e_wp + rl * (1 + U))  # rounding of the fused w p + rlc
    return e


def cos_kernel_error(rh, with_rl):
    """Absolute error bound of w + tail (before the final rounding) against cos(rh + rl)."""
    zh = rh * rh * (1 + U)
    rl = U * rh if with_rl else mp.mpf(0)
    q_abs = abs(horner(COS_C, zh))
    qe, _ = horner_err(COS_C, zh)
    zz_abs = zh * zh * (1 + U)
    # zz q: product of zz = fl(zh^2) and q, rounded
    e_zzq = zh * zh * ((1 + U) ** 2 - 1) * (q_abs + qe) + zh * zh * qe
    tzq = zz_abs * (q_abs + qe)
    # eps = fl(zl + fl(2 rh rl)) against R^2 - zh = zl + 2 rh rl + rl^2
    eps_abs = U * zh + 2 * rh * rl
    e_eps = rl * rl + U * 2 * rh * rl + U * (eps_abs + 2 * rh * rl * U)
    # the linearisation: d/dZ [Z^2 Q(Z)] at zh, minus zh/12 used by g, times eps
    twelfth = f32(mp.mpf(1) / 12)
    lin = abs(2 * zh * horner(COS_C, zh) + zh * zh * dpoly(COS_C, zh) - zh * twelfth)
    e_lin = eps_abs * lin + eps_abs**2  # + second order (|d2/dZ2| < 1)
    # g = fl(0.5 - fl(zh twelfth)) ; eps g rounded ; corr = fl(e_w - eps g)
    g_abs = mp.mpf(1) / 2
    e_g = U * (zh * twelfth) + U * g_abs + zh * abs(twelfth - mp.mpf(1) / 12)
    e_epsg = e_eps * g_abs + eps_abs * e_g + U * eps_abs * g_abs
    ew_abs = U / 2
    corr_abs = ew_abs + eps_abs * g_abs
    e_corr = e_epsg + U * corr_abs
    # tail = fl(fl(zz q) + corr)
    e_tail = e_zzq + U * tzq + e_corr + U * (tzq + corr_abs)
    return e_tail + e_lin + e_eps / 2


def bound_table():
    """Max over result binades of 0.5 + (kernel + approximation + reduction error) / ulp."""
    out = {}
    for kind in ("sin", "cos"):
        for path in ("direct", "reduced"):
            rho = FRAC_PI_4_F32 if path == "direct" else R_MAX
            with_rl = path == "reduced"
            worst = (mp.mpf(0), None)
            if kind == "sin":
                # binades [2^e, 2^(e+1)) of sin(rh); the kernel runs for rh >= TINY on the
                # direct path, for rh >= R_MIN on the reduced one.
                lo = TINY if path == "direct" else R_MIN
                e = int(mp.floor(mp.log(mp.sin(lo), 2)))
                while True:
                    y_lo = mp.mpf(2) ** e
                    if y_lo > mp.sin(rho):
                        break
                    rh_hi = min(rho, mp.asin(min(mp.mpf(2) ** (e + 1), 1))) * (1 + 4 * U)
                    ulp = ulp_of_binade(e)
                    err = sin_kernel_error(rh_hi, with_rl) + APPROX_SIN * mp.sin(rh_hi)
                    if with_rl:
                        # reduction: |dR| |cos| <= A |R| + B at the binade's smallest R
                        a, b = reduction_error_coefficients(K_MAX)
                        err += a * rh_hi + b
                    total = mp.mpf(1) / 2 + err / ulp
                    if total > worst[0]:
                        worst = (total, e)
                    e += 1
            else:
                rh_hi = rho * (1 + 4 * U)
                ulp = ulp_of_binade(-1)  # cos in [cos R_MAX, 1) subset of [1/2, 1)
                err = cos_kernel_error(rh_hi, with_rl) + APPROX_COS
                if with_rl:
                    a, b = reduction_error_coefficients(K_MAX)
                    err += (a * rh_hi + b) * mp.sin(rh_hi)
                worst = (mp.mpf(1) / 2 + err / ulp, -1)
            out[f"{kind}_{path}"] = worst
    return out


BOUNDS = bound_table()
BOUND = max(v[0] for v in BOUNDS.values())
BOUND_ULP = float(mp.ceil(BOUND * 100) / 100)  # stated bound, rounded up to 0.01 ulp

# ---------------------------------------------------------------------------------------------
# 4. Hard cases for the shared checks
# ---------------------------------------------------------------------------------------------
CASE_BITS = []


def add(x):
    b = bits32(f32(x))
    if b not in CASE_BITS:
        CASE_BITS.append(b)


for x in [mp.mpf(2) ** -20, mp.mpf(2) ** -12, 1e-3, 0.1, 0.25, 0.5, 0.6, 0.75]:
    add(x)
    add(-x)
add(FRAC_PI_4_F32)
add(-FRAC_PI_4_F32)
CASE_BITS.append(bits32(FRAC_PI_4_F32) - 1)  # largest f32 below pi/4
CASE_BITS.append(bits32(FRAC_PI_4_F32) + 1)  # first f32 on the reduction path
for k in range(1, 9):  # f32 nearest k pi/2 (the reduced argument is tiny)
    add(nearest_f32_to(k * PIO2))
for _, k, x, _ in RED_WORST[:6]:  # quadrants whose reduction error matters most
    add(x)
add(R_MIN_X)
add(-R_MIN_X)
for x in [3.0, 10.0, 100.0, 1000.0, 12345.678, 32767.0]:
    add(x)
CASE_BITS.append(bits32(REDUCTION_LIMIT))  # last f32 on the Cody-Waite path
CASE_BITS.append(bits32(REDUCTION_LIMIT) + 1)  # first f32 of the libm fallback
for x in [1e5, 1e10, 3.4e38]:  # fallback
    add(x)
    add(-x)

CASES = []
for b in CASE_BITS:
    x = from_bits32(b)
    s, c = f64(mp.sin(x)), f64(mp.cos(x))
    CASES.append({"x_bits": f"0x{b:08x}", "x": float(x), "sin_bits": f"0x{bits64(s):016x}",
                  "sin": s, "cos_bits": f"0x{bits64(c):016x}", "cos": c})

# ---------------------------------------------------------------------------------------------
# Outputs
# ---------------------------------------------------------------------------------------------


def const32(x):
    return {"bits": f"0x{bits32(x):08x}", "value": float(x)}


data = {
    "generator": "calib-data/references/fpu/fpu_kernels.py (mpmath %s, 60 digits)" % mp.__version__,
    "reduction": {
        "frac_pi_2_parts": [const32(C1), const32(C2), const32(C3)],
        "frac_pi_2_tail": float(D3),
        "two_over_pi": const32(TWO_OVER_PI),
        "frac_pi_4": const32(FRAC_PI_4_F32),
        "limit": const32(REDUCTION_LIMIT),
        "k_max": K_MAX,
        "r_max": float(R_MAX),
        "r_min": float(R_MIN),
        "r_min_x": float(R_MIN_X),
        "tiny": const32(TINY),
        "twelfth": const32(f32(mp.mpf(1) / 12)),
    },
    "sin_poly": [const32(c) for c in SIN_C],
    "cos_poly": [const32(c) for c in COS_C],
    "approx_rel_error": {"sin": float(APPROX_SIN), "cos": float(APPROX_COS)},
    "bound_ulp_by_kernel": {k: float(v[0]) for k, v in BOUNDS.items()},
    "bound_ulp": BOUND_ULP,
    "cases": CASES,
}
with open(os.path.join(HERE, "fpu_kernels.json"), "w") as fh:
    json.dump(data, fh, indent=1)
    fh.write("\n")

BANNER = ("// Generated by calib-data/references/fpu/fpu_kernels.py -- do not edit; edit the script "
          "and\n// regenerate: `python3 calib-data/references/fpu/fpu_kernels.py` (repository root).\n")


def rs32(name, doc, x):
    return f"/// {doc}\npub(super) const {name}: f32 = f32::from_bits(0x{bits32(x):08x}); // {float(x)!r}\n"


coeff = [BANNER, "//! Constants of the f32 sine/cosine kernels (see the parent module for their use).\n\n"]
coeff.append(rs32("FRAC_PI_2_C1", "π/2 rounded to f32 (first Cody–Waite part).", C1))
coeff.append(rs32("FRAC_PI_2_C2", "f32 nearest π/2 − C1 (second part).", C2))
coeff.append(rs32("FRAC_PI_2_C3", f"f32 nearest π/2 − C1 − C2 (third part; π/2 − C1 − C2 − C3 ≈ {mp.nstr(D3, 3)}).", C3))
coeff.append(rs32("TWO_OVER_PI", "2/π rounded to f32.", TWO_OVER_PI))
coeff.append(rs32("FRAC_PI_4", "π/4 rounded to f32 (above π/4): the largest |x| the kernels take directly.", FRAC_PI_4_F32))
coeff.append(rs32("REDUCTION_LIMIT", "2¹⁵: the largest |x| the Cody–Waite reduction takes (rad).", REDUCTION_LIMIT))
coeff.append(rs32("TWELFTH", "1/12 rounded to f32 (the cosine kernel's first-order correction).", f32(mp.mpf(1) / 12)))
coeff.append(rs32("TINY", "2⁻¹²: below it sin x = x and cos x = 1, correctly rounded.", TINY))
for i, c in enumerate(SIN_C):
    coeff.append(rs32(f"S{i + 1}", f"sin r ≈ r + r³·(S1 + S2 z + S3 z² + S4 z³), z = r²: coefficient {i + 1}.", c))
for i, c in enumerate(COS_C):
    coeff.append(rs32(f"Q{i + 1}", f"cos r ≈ 1 − z/2 + z²·(Q1 + Q2 z + Q3 z² + Q4 z³): coefficient {i + 1}.", c))
coeff.append(f"/// The proven error bound of `sin`/`cos`/`sin_cos` on |x| ≤ 2¹⁵ (ulp).\n"
             f"pub(super) const BOUND_ULP: f64 = {BOUND_ULP!r};\n")
with open(os.path.join(ROOT, "core", "src", "math", "fpu_backend", "coefficients.rs"), "w") as fh:
    fh.write("".join(coeff))

rows = ["//! Hard cases of the f32 sine/cosine kernels: f32 inputs and their exact sine and cosine\n"
        "//! rounded to f64 (mpmath, 60 digits).\n"
        "//!\n"
        "//! Generated by `calib-data/references/fpu/fpu_kernels.py`; do not edit. Regenerate from the\n"
        "//! repository root with:\n"
        "//!\n"
        "//! ```text\n"
        "//! /usr/bin/python3 calib-data/references/fpu/fpu_kernels.py\n"
        "//! ```\n\n",
        "/// (x, sin x, cos x): x as f32 bits, the references as f64 bits.\n",
        f"pub const SIN_COS_CASES: [(u32, u64, u64); {len(CASES)}] = [\n"]
for c in CASES:
    rows.append(f"    ({c['x_bits']}, {c['sin_bits']}, {c['cos_bits']}), // x = {c['x']!r}\n")
rows.append("];\n")
with open(os.path.join(ROOT, "core", "checks", "src", "fpu", "data.rs"), "w") as fh:
    fh.write("".join(rows))

print("C1 C2 C3", [hex(bits32(c)) for c in (C1, C2, C3)], "tail", mp.nstr(D3, 5))
print("K_MAX", K_MAX, "DQ", mp.nstr(DQ, 5), "R_MAX", mp.nstr(R_MAX, 10), "R_MIN", mp.nstr(R_MIN, 5), "at", R_MIN_X)
print("reduction worst (B/ulp, k, x):", [(mp.nstr(t[0], 3), t[1], float(t[2])) for t in RED_WORST[:4]])
print("sin", [float(c) for c in SIN_C], "approx", mp.nstr(APPROX_SIN, 4))
print("cos", [float(c) for c in COS_C], "approx", mp.nstr(APPROX_COS, 4))
for k, v in BOUNDS.items():
    print("bound", k, mp.nstr(v[0], 5), "binade", v[1])
print("BOUND_ULP", BOUND_ULP)
