#!/usr/bin/env python3
"""High-precision references for the ROT hard cases (docs/hard-cases.md §1) of obscura-core.

What it computes
----------------
For each table below, inputs are first rounded to the binary precision under test (f64, or
f32 stored as the exactly equal f64), then every reference is computed with mpmath at 50
significant digits *from those exact binary inputs* (mpmath.mpf(float) is exact), and only the
final reference is rounded to f64:

  exp       rotation vector r            -> R = exp([r]x) (Rodrigues at 50 digits)
  log       matrix R (rounded exp)       -> r = log(polar(R)), theta = |r|
  quat      matrix R (half-turns, trace ~ -1) -> canonical quaternion of polar(R)
  qangle    quaternion q (not unit)      -> theta = 2 atan2(|v|, |w|), axis v/|v| sign(w)
  slerp     q0, q1 (normalised here), t  -> slerp on the shorter arc, angle(q0, q(t))
  polar     matrix X                     -> polar factor U V^T (Newton at 50 digits) or "reflection"
  jacobian  r, p                         -> d(exp(r) p)/dr by mpmath.diff (numerical, 50 digits,
                                             independent of the closed form), J_r and J_r^-1
                                             (closed form at 50 digits, inverse by mpmath)
  coef      theta                        -> sin t/t, (1-cos t)/t^2, (t-sin t)/t^3,
                                             (1-(t/2)cot(t/2))/t^2, (t/2)cot(t/2)

Outputs (next to this script and in the crate)
----------------------------------------------
  calib-data/references/rot/rot_refs.json   every input and reference as a shortest-repr
                                            decimal string (parsed exactly by Rust's
                                            str::parse), plus the 50-digit values
  core/checks/src/rot/data.rs               the same numbers as Rust tables for
                                            obscura_checks::rot (no_std, firmware)

The Rust tables are what the checks load (each group's `pub mod data`); the JSON is the
human-readable record (with the high-precision values), read by no test.

Regenerate (from the repository root):
    python3 calib-data/references/rot/rot_refs.py
Requires mpmath (tested with 1.3.0); no numpy.
"""

import json
import os
import random
import struct

import mpmath
from mpmath import mp, mpf

mp.dps = 50
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
JSON_OUT = os.path.join(HERE, "rot_refs.json")
RUST_OUT = os.path.join(ROOT, "core", "checks", "src", "rot", "data.rs")
RNG = random.Random(20240617)


# ---------------------------------------------------------------------------------------------
# Rounding to the binary formats
# ---------------------------------------------------------------------------------------------

def f32(x):
    """Round a Python float (or mpf, via float) to the nearest f32, returned as a float."""
    return struct.unpack("<f", struct.pack("<f", float(x)))[0]


def to_prec(x, prec):
    return float(x) if prec == "f64" else f32(x)


def s(x):
    """Shortest round-trip decimal string of a float (Rust parses it to the same bits)."""
    x = float(x)
    if x == 0.0:
        return "-0.0" if struct.pack("<d", x) != struct.pack("<d", 0.0) else "0.0"
    return repr(x)


def d50(x):
    return mpmath.nstr(mpf(x), 50, min_fixed=-5, max_fixed=5)


# ---------------------------------------------------------------------------------------------
# SO(3) at 50 digits
# ---------------------------------------------------------------------------------------------

def skew(v):
    return mp.matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def vnorm(v):
    return mp.sqrt(sum(mpf(x) ** 2 for x in v))


def guard_digits(th):
    """Digits to add so that 1 - cos t, t - sin t and 1 - (t/2)cot(t/2), which cancel
    ~2*log10(1/t) digits, keep 50 significant digits even at subnormal t."""
    th = abs(mpf(th))
    if th == 0 or th >= 1:
        return 10
    return 10 + int(-3 * mpmath.log10(th)) + 1


def exp_so3(r):
    r = [mpf(x) for x in r]
    th = vnorm(r)
    if th == 0:
        return mp.eye(3)
    with mp.workdps(mp.dps + guard_digits(th)):
        k = skew(r)
        m = mp.eye(3) + (mp.sin(th) / th) * k + ((1 - mp.cos(th)) / th ** 2) * (k * k)
    return m


def mat_rows(m):
    return [m[i, j] for i in range(3) for j in range(3)]


def from_rows(vals):
    return mp.matrix([[mpf(vals[3 * i + j]) for j in range(3)] for i in range(3)])


def polar(x):
    """Orthogonal polar factor by Newton's iteration X <- (X + X^-T)/2 at 50 digits."""
    x = x.copy()
    for _ in range(100):
        nxt = (x + mp.inverse(x).T) / 2
        if mp.mnorm(nxt - x, 1) < mpf(10) ** -45:
            return nxt
        x = nxt
    raise RuntimeError("polar iteration did not converge")


def quat_of(m):
    """Canonical (w >= 0) unit quaternion of a rotation matrix (Shepperd at 50 digits)."""
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    cands = [tr, m[0, 0], m[1, 1], m[2, 2]]
    k = max(range(4), key=lambda i: cands[i])
    if k == 0:
        w = mp.sqrt(1 + tr) / 2
        q = [w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)]
    elif k == 1:
        x = mp.sqrt(1 + m[0, 0] - m[1, 1] - m[2, 2]) / 2
        q = [(m[2, 1] - m[1, 2]) / (4 * x), x, (m[0, 1] + m[1, 0]) / (4 * x), (m[0, 2] + m[2, 0]) / (4 * x)]
    elif k == 2:
        y = mp.sqrt(1 - m[0, 0] + m[1, 1] - m[2, 2]) / 2
        q = [(m[0, 2] - m[2, 0]) / (4 * y), (m[0, 1] + m[1, 0]) / (4 * y), y, (m[1, 2] + m[2, 1]) / (4 * y)]
    else:
        z = mp.sqrt(1 - m[0, 0] - m[1, 1] + m[2, 2]) / 2
        q = [(m[1, 0] - m[0, 1]) / (4 * z), (m[0, 2] + m[2, 0]) / (4 * z), (m[1, 2] + m[2, 1]) / (4 * z), z]
    n = mp.sqrt(sum(c ** 2 for c in q))
    q = [c / n for c in q]
    if q[0] < 0:
        q = [-c for c in q]
    return q


def log_quat(q):
    w, v = q[0], q[1:]
    n = vnorm(v)
    if n == 0:
        return [mpf(0)] * 3
    th = 2 * mp.atan2(n, abs(w))
    sgn = -1 if w < 0 else 1
    return [sgn * th * c / n for c in v]


def right_jacobian(r):
    r = [mpf(x) for x in r]
    th = vnorm(r)
    k = skew(r)
    if th == 0:
        return mp.eye(3)
    with mp.workdps(mp.dps + guard_digits(th)):
        b = (1 - mp.cos(th)) / th ** 2
        c = (th - mp.sin(th)) / th ** 3
        m = mp.eye(3) - b * k + c * (k * k)
    return m


def exp_point_jacobian(r, p):
    """d(exp(r) p)/dr by 50-digit numerical differentiation (independent of the closed form)."""
    r = [mpf(x) for x in r]
    p = mp.matrix([mpf(x) for x in p])
    j = mp.matrix(3, 3)
    for col in range(3):
        for row in range(3):
            def f(h, row=row, col=col):
                rr = list(r)
                rr[col] += h
                return (exp_so3(rr) * p)[row]
            j[row, col] = mp.diff(f, 0)
    return j


def unit(v):
    n = vnorm(v)
    return [mpf(x) / n for x in v]


# ---------------------------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------------------------

def rvec(theta, axis, prec):
    """The rotation vector theta * axis/|axis| rounded to the precision."""
    n = unit(axis)
    return [to_prec(mpf(theta) * c, prec) for c in n]


PI = mp.pi


def exp_table(prec):
    if prec == "f64":
        tiny = [("r=0", [0.0, 0.0, 0.0]),
                ("r=1e-310 x (subnormal)", [1e-310, 0.0, 0.0]),
                ("|r|=1e-160", rvec(mpf("1e-160"), [0.6, 0.0, 0.8], prec)),
                ("|r|=1e-9", rvec(mpf("1e-9"), [1, 2, 3], prec))]
        big = [("|r|=1e10", [1e10, 0.0, 0.0])]
    else:
        tiny = [("r=0", [0.0, 0.0, 0.0]),
                ("r=1e-40 x (subnormal)", [f32(1e-40), 0.0, 0.0]),
                ("r=1e-20 x", [f32(1e-20), 0.0, 0.0]),
                ("|r|=1e-9", rvec(mpf("1e-9"), [1, 2, 3], prec))]
        big = [("|r|=1e20", [f32(1e20), 0.0, 0.0])]
    rest = [("|r|=1e-4 (2nd order)", rvec(mpf("1e-4"), [1, -2, 3], prec)),
            ("|r|=0.5", rvec(mpf("0.5"), [-0.48, 0.6, 0.64], prec)),
            ("|r|=2 (branch)", [0.0, 0.0, 2.0]),
            ("|r|=2+ (branch)", [0.0, to_prec(2.0000003, prec), 0.0]),
            ("|r|=3", rvec(mpf(3), [1, 1, 1], prec)),
            ("|r|=pi-1e-6", rvec(PI - mpf("1e-6"), [-1, 1, 1], prec)),
            ("|r|=100", rvec(mpf(100), [0.36, 0.48, 0.8], prec))]
    out = []
    for name, r in tiny + rest + big:
        m = exp_so3(r)
        out.append({"name": f"ROT-1 exp {name} [{prec}]", "r": r, "matrix": mat_rows(m),
                    "ulp_check": name.startswith("|r|=1e-4"), "exact_identity": name == "r=0"})
    return out


def log_table(prec):
    if prec == "f64":
        near0 = [(mpf("1e-12"), [3, -1, 2]), (mpf("1e-8"), [1, 0, -1]),
                 (mpf("1e-6"), [1, 2, 3]),  # the public variant of ROT-2
                 (mpf("3e-6"), [-2, 1, 0.5]), (mpf("9.99e-6"), [0.3, -0.4, 0.5]),
                 (mpf("1.001e-5"), [0.3, -0.4, 0.5]), (mpf("3e-5"), [1, 1, -1]),
                 (mpf("1e-3"), [0, 1, 0]), (mpf("0.5"), [1, -3, 2]), (mpf(2), [2, 1, -2]),
                 (mpf(3), [-1, -1, 2])]
        ulp_pi = mpf(2) ** -51  # ulp(pi) in f64
        nearpi = [(PI - mpf("1e-4"), [1, -2, 3]), (PI - mpf("1e-6"), [-0.48, 0.6, -0.64]),
                  (PI - mpf("5e-8"), [-1, 1, 1]),  # pytransform3d #43
                  (PI - mpf("1e-8"), [-3, 2, 1]), (PI - mpf("1e-10"), [-2, 1, 2]),
                  (PI - mpf("1e-12"), [-0.6, 0.0, 0.8]), (PI - 8 * ulp_pi, [-1, 1, 1])]
    else:
        near0 = [(mpf("1e-8"), [1, 0, -1]), (mpf("1e-6"), [1, 2, 3]),
                 (mpf("9.99e-6"), [0.3, -0.4, 0.5]), (mpf("1.001e-5"), [0.3, -0.4, 0.5]),
                 (mpf("1e-4"), [1, 1, -1]), (mpf("0.5"), [1, -3, 2]), (mpf(3), [-1, -1, 2])]
        nearpi = [(PI - mpf("1e-2"), [1, -2, 3]), (PI - mpf("1e-3"), [-0.48, 0.6, -0.64]),
                  (PI - mpf("1e-4"), [-1, 1, 1])]
    out = []
    for theta, axis in near0 + nearpi:
        n = unit(axis)
        m_exact = exp_so3([theta * c for c in n])
        m = [to_prec(x, prec) for x in mat_rows(m_exact)]
        r = log_quat(quat_of(polar(from_rows(m))))
        label = "pi-" + mpmath.nstr(PI - theta, 3) if theta > 1 and PI - theta < mpf("0.1") else mpmath.nstr(theta, 4)
        out.append({"name": f"ROT-{'3' if theta > 3 else '2'} log theta={label} [{prec}]",
                    "matrix": m, "r": r, "theta": vnorm(r)})
    return out


def half_turn(axis, prec):
    n = unit(axis)
    m = mp.matrix(3, 3)
    for i in range(3):
        for j in range(3):
            m[i, j] = 2 * n[i] * n[j] - (1 if i == j else 0)
    return [to_prec(x, prec) for x in mat_rows(m)]


def random_axis():
    while True:
        v = [RNG.uniform(-1, 1) for _ in range(3)]
        if 0.1 < sum(x * x for x in v) <= 1:
            return v


def halfturn_table(prec):
    """Exact half-turns: log must return |r| = pi and exp(log R) = R (ROT-3, exactly pi)."""
    out = []
    for axis in ([0.6, 0.8, 0.0], [-1, 1, 1], [0.48, -0.6, 0.64]):
        m = half_turn(axis, prec)
        out.append({"name": f"ROT-3 log half-turn axis={axis} [{prec}]", "matrix": m})
    return out


def quat_table(prec):
    out = []
    for axis in ([0.6, 0.8, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.48, -0.6, 0.64], [-1, 1, 1]):
        m = half_turn(axis, prec)
        out.append({"name": f"ROT-4 quat half-turn axis={axis} [{prec}]", "matrix": m,
                    "q": quat_of(polar(from_rows(m)))})
    dmax = mpf("1e-6") if prec == "f64" else mpf("1e-3")
    for k in range(4):
        delta = dmax * mpf(RNG.random())
        n = unit(random_axis())
        m = [to_prec(x, prec) for x in mat_rows(exp_so3([(PI - delta) * c for c in n]))]
        tr = mpf(m[0]) + mpf(m[4]) + mpf(m[8])
        out.append({"name": f"ROT-4 quat random trace=-1+{mpmath.nstr(tr + 1, 2)} #{k} [{prec}]",
                    "matrix": m, "q": quat_of(polar(from_rows(m)))})
    return out


def qangle_table(prec):
    one_plus = 1.0 + (2.0 ** -52 if prec == "f64" else 2.0 ** -23)
    qs = [("w=1+eps (ROT-5)", [one_plus, 1e-8, 0.0, 0.0]),
          ("|q|=2, identity", [2.0, 0.0, 0.0, 0.0]),
          ("|q|=0.62", [0.5, 0.3, -0.2, 0.1]),
          ("w=-1.9, v=1e-30", [-1.9, 1e-30, 0.0, 0.0]),
          ("|q|=2, half-turn", [0.0, 0.0, 2.0, 0.0]),
          ("w<0, |q|=0.81", [-0.7, 0.1, 0.2, 0.3]),
          ("|q|=1.5, pi-eps", [1e-7, -0.9, 1.2, 0.0])]
    out = []
    for name, q in qs:
        q = [to_prec(x, prec) for x in q]
        w, v = mpf(q[0]), [mpf(x) for x in q[1:]]
        nv = vnorm(v)
        theta = 2 * mp.atan2(nv, abs(w))
        sgn = -1 if w < 0 else 1
        axis = [sgn * c / nv for c in v] if nv != 0 else [mpf(1), mpf(0), mpf(0)]
        out.append({"name": f"ROT-5 angle {name} [{prec}]", "q": q, "theta": theta, "axis": axis})
    return out


def slerp_ref(q0, q1, t):
    a = unit(q0)
    b = unit(q1)
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b = [-x for x in b]
        d = -d
    om = mp.acos(min(d, mpf(1)))
    t = mpf(t)
    if om == 0:
        q = a
    else:
        q = [(mp.sin((1 - t) * om) * x + mp.sin(t * om) * y) / mp.sin(om) for x, y in zip(a, b)]
    # the rotation angle between a and q(t): 2 * (4D angle)
    dq = min(abs(sum(x * y for x, y in zip(a, q))), mpf(1))
    return q, 2 * mp.acos(dq), 2 * om


def qexp(r):
    r = [mpf(x) for x in r]
    th = vnorm(r)
    if th == 0:
        return [mpf(1), mpf(0), mpf(0), mpf(0)]
    k = mp.sin(th / 2) / th
    return [mp.cos(th / 2)] + [k * x for x in r]


def slerp_table(prec):
    # hlslpp #68 pair, given as (x, y, z, w) f32; reordered to (w, x, y, z).
    h0 = [-0.0112188980, -0.0367633253, -0.00361495349, -0.999254525]
    h1 = [-0.0114078531, -0.0367971063, -0.00342923636, -0.999251783]
    pairs = [("hlslpp #68 pair", [h0[3], h0[0], h0[1], h0[2]], [h1[3], h1[0], h1[1], h1[2]], 0.691265166),
             ("2.3 rad apart", [float(x) for x in qexp([0.3, -0.2, 0.1])],
              [float(x) for x in qexp([2.0, 1.0, -0.5])], 0.3),
             ("dot<0 (double cover)", [float(x) for x in qexp([0.1, 0.2, 0.3])],
              [-float(x) for x in qexp([0.15, 0.1, 0.35])], 0.75),
             ("1e-5 rad apart", [float(x) for x in qexp([1.0, 0.0, 0.0])],
              [float(x) for x in qexp([1.0, 1e-5, 0.0])], 0.5)]
    out = []
    for name, q0, q1, t in pairs:
        q0 = [to_prec(x, prec) for x in q0]
        q1 = [to_prec(x, prec) for x in q1]
        t = to_prec(t, prec)
        q, ang, full = slerp_ref(q0, q1, t)
        out.append({"name": f"ROT-6 slerp {name} [{prec}]", "q0": q0, "q1": q1, "t": t, "q": q,
                    "angle": ang, "full_angle": full})
    return out


def sym_perturbation(eps):
    e = mp.matrix(3, 3)
    for i in range(3):
        for j in range(i, 3):
            v = mpf(eps) * mpf(RNG.uniform(-1, 1))
            e[i, j] = v
            e[j, i] = v
    return e


def polar_table(prec):
    out = []
    if prec == "f64":
        spec = [("defect ~3e-7", mpf("1.5e-7"), 1, True), ("defect ~3e-5", mpf("1.5e-5"), 1, False),
                ("scaled 3.7, defect ~1e-3", mpf("5e-4"), mpf("3.7"), False)]
    else:
        spec = [("defect ~3e-4", mpf("1.5e-4"), 1, True), ("defect ~3e-2", mpf("1.5e-2"), 1, False),
                ("scaled 3.7, defect ~1e-2", mpf("5e-3"), mpf("3.7"), False)]
    for name, eps, scale, default_ok in spec:
        r = exp_so3([mpf(x) for x in rvec(mpf("0.8"), random_axis(), "f64")])
        x = scale * r * (mp.eye(3) + sym_perturbation(eps))
        m = [to_prec(v, prec) for v in mat_rows(x)]
        p = polar(from_rows(m))
        out.append({"name": f"ROT-8 polar {name} [{prec}]", "matrix": m, "polar": mat_rows(p),
                    "reflection": False, "default_ok": default_ok})
    # opencv #16778: det = -0.99999999, a reflection.
    cv = [0.02269121, 0.99974055, -0.00198294, -0.99970877, 0.0227067, 0.00817137,
          -0.00821428, -0.00179695, -0.99996465]
    m = [to_prec(v, prec) for v in cv]
    out.append({"name": f"ROT-9 opencv #16778 reflection [{prec}]", "matrix": m,
                "polar": [mpf(0)] * 9, "reflection": True, "default_ok": False})
    return out


def jacobian_table(prec):
    p = [to_prec(x, prec) for x in (0.7, -1.3, 2.1)]
    axis = [0.36, -0.48, 0.8]
    thetas = [("0", mpf(0)), ("1e-9", mpf("1e-9")), ("1e-4", mpf("1e-4")), ("0.5", mpf("0.5")),
              ("2", mpf(2)), ("3", mpf(3)), ("pi-1e-6", PI - mpf("1e-6")), ("5", mpf(5))]
    out = []
    for label, th in thetas:
        r = rvec(th, axis, prec) if th != 0 else [0.0, 0.0, 0.0]
        jr = right_jacobian(r)
        out.append({"name": f"ROT-J theta={label} [{prec}]", "r": r, "p": p,
                    "d_rotate": mat_rows(exp_point_jacobian(r, p)),
                    "jr": mat_rows(jr), "jr_inv": mat_rows(mp.inverse(jr))})
    return out


def coef_table(prec):
    if prec == "f64":
        thetas = [0.0, 5e-324, 1e-300, 1e-20, 1.4e-8, 1.5e-8, 1e-4, 3.45e-4, 0.1, 0.5, 1.0, 1.9,
                  2.0, 2.5, 3.0, float(PI)]
    else:
        thetas = [0.0, f32(1.4e-45), f32(1e-40), f32(1e-20), f32(1e-4), f32(3.4e-4), f32(3.5e-4),
                  f32(0.1), 0.5, 1.0, f32(1.9), 2.0, 2.5, 3.0, f32(float(PI))]
    out = []
    for t in thetas:
        th = mpf(t)
        if th == 0:
            a, b, c, d, e = mpf(1), mpf(1) / 2, mpf(1) / 6, mpf(1) / 12, mpf(1)
        else:
            with mp.workdps(mp.dps + guard_digits(th)):
                a = mp.sin(th) / th
                b = (1 - mp.cos(th)) / th ** 2
                c = (th - mp.sin(th)) / th ** 3
                e = (th / 2) * mp.cot(th / 2)
                d = (1 - e) / th ** 2
        out.append({"name": f"F32-2/ROT-1 coefficients theta={s(t)} [{prec}]", "theta": t,
                    "sinc": a, "versine_sq": b, "sine_defect": c, "jr_inv_coef": d,
                    "half_cot_half": e})
    return out


# ---------------------------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------------------------

# table name -> (builder, Rust struct, [(field, kind)]) ; kind: "vec" (list of floats) or "num"
# or "bool". Inputs ("in") are binary values; references ("ref") are 50-digit values rounded.
TABLES = [
    ("exp", exp_table, "ExpCase", [("r", "vec", "in", "The rotation vector r."),
                                   ("matrix", "vec", "ref", "exp(r), row-major."),
                                   ("ulp_check", "bool", "in", "Check orthonormality and off-diagonals to the ulp (ROT-1, |r| = 1e-4)."),
                                   ("exact_identity", "bool", "in", "r = 0: the result must be I bit for bit.")]),
    ("log", log_table, "LogCase", [("matrix", "vec", "in", "R (rounded from an exact rotation), row-major."),
                                   ("r", "vec", "ref", "log of the polar factor of R."),
                                   ("theta", "num", "ref", "|r|.")]),
    ("halfturn", halfturn_table, "HalfTurnCase", [("matrix", "vec", "in", "2nnᵀ − I rounded, row-major.")]),
    ("quat", quat_table, "QuatCase", [("matrix", "vec", "in", "R, row-major."),
                                      ("q", "vec", "ref", "(w, x, y, z) of the polar factor, w ≥ 0.")]),
    ("qangle", qangle_table, "QuatAngleCase", [("q", "vec", "in", "(w, x, y, z), not unit."),
                                               ("theta", "num", "ref", "2·atan2(‖v‖, |w|)."),
                                               ("axis", "vec", "ref", "sign(w)·v/‖v‖ ((1, 0, 0) for v = 0).")]),
    ("slerp", slerp_table, "SlerpCase", [("q0", "vec", "in", "Start (w, x, y, z), normalised by the code."),
                                         ("q1", "vec", "in", "End (w, x, y, z)."),
                                         ("t", "num", "in", "Interpolation parameter."),
                                         ("q", "vec", "ref", "slerp of the normalised inputs, shorter arc."),
                                         ("angle", "num", "ref", "Rotation angle from q0 to q(t)."),
                                         ("full_angle", "num", "ref", "Rotation angle from q0 to q1 (shorter).")]),
    ("polar", polar_table, "PolarCase", [("matrix", "vec", "in", "X, row-major."),
                                         ("polar", "vec", "ref", "Orthogonal polar factor of X (zeros for a reflection)."),
                                         ("reflection", "bool", "in", "det X < 0: every constructor must refuse X."),
                                         ("default_ok", "bool", "in", "X passes the default orthonormality tolerance.")]),
    ("jacobian", jacobian_table, "JacobianCase", [("r", "vec", "in", "The rotation vector r."),
                                                  ("p", "vec", "in", "The point p."),
                                                  ("d_rotate", "vec", "ref", "∂(exp(r)p)/∂r (numerical, 50 digits), row-major."),
                                                  ("jr", "vec", "ref", "Right Jacobian J_r(r), row-major."),
                                                  ("jr_inv", "vec", "ref", "J_r(r)⁻¹, row-major.")]),
    ("coef", coef_table, "CoefCase", [("theta", "num", "in", "The angle θ."),
                                      ("sinc", "num", "ref", "sin θ/θ."),
                                      ("versine_sq", "num", "ref", "(1 − cos θ)/θ²."),
                                      ("sine_defect", "num", "ref", "(θ − sin θ)/θ³."),
                                      ("jr_inv_coef", "num", "ref", "(1 − (θ/2)cot(θ/2))/θ²."),
                                      ("half_cot_half", "num", "ref", "(θ/2)cot(θ/2).")]),
]


CHECKS = {
    "exp": ["max|R − R_ref|", "agrees with the quaternion exp", "‖RᵀR − I‖_F", "off-diagonals (ulp)",
            "exp(0) is I bit for bit"],
    "log": ["|r − r_ref|/θ"],
    "halfturn": ["||r| − π|", "max|exp(log R) − R|"],
    "quat": ["|‖q‖ − 1|", "max|R(q) − R|", "min|q ∓ q_ref|"],
    "qangle": ["angle, relative error", "axis error"],
    "slerp": ["|‖q‖ − 1|", "max|q − q_ref|", "|angle(q0, q) − angle_ref|"],
    "polar": ["nearest rotation (or refusal)", "default tolerance decision", "orthonormality of the result"],
    "jacobian": ["∂(R(r)p)/∂r, relative error", "J_r, relative error", "J_r⁻¹, relative error"],
    "coef": ["worst ulp error of the coefficients"],
}


def rust_float(x):
    v = float(x)
    r = s(v)
    if "e" not in r and "." not in r and "inf" not in r and "nan" not in r:
        r += ".0"
    return r


def main():
    doc = {
        "generator": "calib-data/references/rot/rot_refs.py",
        "command": "python3 calib-data/references/rot/rot_refs.py",
        "mpmath": mpmath.__version__,
        "dps": mp.dps,
        "note": "Numbers are shortest round-trip decimal strings of f64 values (f32 inputs are exactly "
                "representable); *_50 fields hold the 50-digit references before rounding.",
        "tables": {},
    }
    rust = [
        "//! Reference tables of the ROT hard cases.",
        "//!",
        "//! Generated by `calib-data/references/rot/rot_refs.py`; do not edit. Regenerate from the",
        "//! repository root with:",
        "//!",
        "//! ```text",
        "//! /usr/bin/python3 calib-data/references/rot/rot_refs.py",
        "//! ```",
        "//!",
        "//! Inputs are exact binary values (f32 tables hold f32 values widened to f64); references",
        "//! were computed at 50 digits with mpmath from those inputs and rounded to f64 (the",
        "//! 50-digit values are in `calib-data/references/rot/rot_refs.json`).",
        "",
        "#![allow(clippy::unreadable_literal, clippy::excessive_precision, clippy::approx_constant)]",
        "",
    ]
    for key, builder, struct_name, fields in TABLES:
        rust.append(f"/// One `{key}` reference case.")
        rust.append("#[derive(Clone, Copy, Debug)]")
        rust.append(f"pub struct {struct_name} {{")
        checks = CHECKS[key]
        rust.append("    /// Name of the case (hard-cases id, case, precision).")
        rust.append("    pub name: &'static str,")
        rust.append("    /// Names of the checks run on the case: " + "; ".join(f"{i}: {c}" for i, c in enumerate(checks)) + ".")
        rust.append(f"    pub names: [&'static str; {len(checks)}],")
        for fname, kind, _, fdoc in fields:
            rust.append(f"    /// {fdoc}")
            if kind == "vec":
                rust.append(f"    pub {fname}: &'static [f64],")
            elif kind == "num":
                rust.append(f"    pub {fname}: f64,")
            else:
                rust.append(f"    pub {fname}: bool,")
        rust.append("}")
        rust.append("")
        doc["tables"][key] = {}
        for prec in ("f64", "f32"):
            cases = builder(prec)
            jcases = []
            const = f"{key.upper()}_{prec.upper()}"
            rust.append(f"/// `{key}` cases for {prec}.")
            rust.append(f"pub const {const}: &[{struct_name}] = &[")
            for case in cases:
                names = [f"{case['name']}: {c}" for c in checks]
                jc = {"name": case["name"], "names": names}
                rust.append(f"    {struct_name} {{")
                rust.append(f"        name: {json.dumps(case['name'], ensure_ascii=False)},")
                rust.append("        names: [")
                for n in names:
                    rust.append(f"            {json.dumps(n, ensure_ascii=False)},")
                rust.append("        ],")
                for fname, kind, role, _ in fields:
                    val = case[fname]
                    if kind == "vec":
                        jc[fname] = [s(float(x)) for x in val]
                        if role == "ref":
                            jc[fname + "_50"] = [d50(x) for x in val]
                        rust.append(f"        {fname}: &[{', '.join(rust_float(x) for x in val)}],")
                    elif kind == "num":
                        jc[fname] = s(float(val))
                        if role == "ref":
                            jc[fname + "_50"] = d50(val)
                        rust.append(f"        {fname}: {rust_float(val)},")
                    else:
                        jc[fname] = bool(val)
                        rust.append(f"        {fname}: {'true' if val else 'false'},")
                rust.append("    },")
                jcases.append(jc)
            rust.append("];")
            rust.append("")
            doc["tables"][key][prec] = jcases
    with open(JSON_OUT, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1, ensure_ascii=False)
        f.write("\n")
    with open(RUST_OUT, "w", encoding="utf-8") as f:
        f.write("\n".join(rust))
    print(f"wrote {JSON_OUT}\nwrote {RUST_OUT}")


if __name__ == "__main__":
    main()
