#!/usr/bin/env python3
"""High-precision references for the optics checks of obscura-core.

What it computes
    With mpmath at 50 significant digits, from the *exact binary value* of every input
    (mpmath.mpf(float)), the reference results of:
      - the pinhole camera: projection, its Jacobian, back-projected unit rays
        (docs/hard-cases.md PROJ-1, PROJ-2, F32-4);
      - field of view <-> focal length, including the 180 degree limit (PROJ-3);
      - the thin lens: image distance near o = f (F32-1), magnification, circle of confusion,
        hyperfocal distance and depth-of-field limits;
      - the small-angle helpers: angle between vectors, 1 - cos t, (1 - cos t)/t^2 (F32-2);
      - Phong shading: the cosine lobe cos(t)^k and x^k, the reflection s = 2(n.v)n - v, and the
        diffuse and specular terms of full configurations (PHONG-1..4).

    Every input of the shared tables is a float32 value (checked), so one table serves the f32
    and the f64 instantiation with identical binary inputs; tables whose name ends in _F64 hold
    inputs only f64 can represent. A reference is stored as a pair [hi, lo]: hi is the f64
    nearest to the exact value, lo the f64 nearest to the remainder (so hi + lo carries ~106
    bits). A reference of None (JSON null) is "no finite value" (a far depth-of-field limit at
    infinity).

Outputs (all written by this script, never by cargo):
    calib-data/references/optics/optics_refs.json   every table, values as exact decimal
                                                    strings of the f64s plus the 50-digit exact
                                                    references; group "sweeps" holds denser
                                                    sets that only the host tests read
    core/checks/src/proj/data.rs                    the Rust tables of the PROJ checks
    core/checks/src/f32_cases/data.rs               the Rust tables of the F32 checks
    core/checks/src/phong/data.rs                   the Rust tables of the PHONG checks
The Rust tables are what the checks load (each group's `pub mod data`); the host property tests
(core/tests/*_props.rs) read the JSON sweeps.

Regenerate (from the repository root; needs only mpmath, tested with mpmath 1.3.0):
    python3 calib-data/references/optics/optics_refs.py
"""

import json
import math
import os
import random
import struct
import textwrap

import mpmath as mp

mp.mp.dps = 50

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
JSON_PATH = os.path.join(HERE, "optics_refs.json")
SCRIPT_REL = "calib-data/references/optics/optics_refs.py"


# ---------------------------------------------------------------------------------------------
# Binary inputs and references


def f32(x):
    """The float32 nearest to x, as a Python float (exact)."""
    return struct.unpack("<f", struct.pack("<f", float(x)))[0]


def is_f32(x):
    return math.isinf(x) or f32(x) == x


def next_f32(x, k=1):
    """The float32 k steps above (k > 0) or below (k < 0) the float32 x (x > 0)."""
    bits = struct.unpack("<I", struct.pack("<f", x))[0]
    return struct.unpack("<f", struct.pack("<I", bits + k))[0]


def next_f64(x, k=1):
    bits = struct.unpack("<Q", struct.pack("<d", x))[0]
    return struct.unpack("<d", struct.pack("<Q", bits + k))[0]


def M(x):
    """The exact value of a binary float as an mpf."""
    return mp.mpf(x)


def nearest(x):
    """The f64 nearest to the mpf x (through a 60-digit decimal: correct for subnormals)."""
    if x == 0:
        return 0.0
    return float(mp.nstr(x, 60, strip_zeros=False, min_fixed=1, max_fixed=0))


def ref(x):
    """[hi, lo] double-double of the mpf x."""
    hi = nearest(x)
    lo = nearest(x - M(hi))
    return [hi, lo]


def exact_str(x):
    return mp.nstr(x, 50, min_fixed=1, max_fixed=0) if x != 0 else "0"


def norm3(v):
    return mp.sqrt(sum(c * c for c in v))


def unit3(v):
    n = norm3(v)
    return [c / n for c in v]


def dot3(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross3(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


# ---------------------------------------------------------------------------------------------
# Table model: each table is a list of rows; each row an ordered list of (field, value, kind)
# with kind "in" (an input: float or list of floats), "ref" (an mpf, or None for infinity) or
# "refs" (a list of mpf).


class Table:
    def __init__(self, name, struct_name, doc, shared=True, rust=True):
        self.name = name
        self.struct_name = struct_name
        self.doc = doc
        self.shared = shared  # inputs must be float32
        self.rust = rust  # False: a host-test sweep, written to the JSON only
        self.rows = []

    def add(self, **fields):
        row = []
        for key, (kind, value) in fields.items():
            if kind == "in":
                vals = value if isinstance(value, list) else [value]
                for v in vals:
                    assert isinstance(v, float), (self.name, key, v)
                    if self.shared:
                        assert is_f32(v), f"{self.name}.{key} = {v!r} is not a float32"
            row.append((key, kind, value))
        self.rows.append(row)


def I(x):
    return ("in", x)


def R(x):
    return ("ref", x)


def RS(xs):
    return ("refs", xs)


# ---------------------------------------------------------------------------------------------
# PROJ: pinhole, field of view, thin lens examples


def pinhole_tables():
    project = Table(
        "PINHOLE_PROJECT",
        "ProjectCase",
        "Pinhole projection (PROJ-1, PROJ-2 tiny Z): pixel and d(u,v)/d(X,Y,Z) of camera point p.",
    )
    cams = {
        "vga": [500.0, 500.0, 320.0, 240.0, 0.0],
        "hd": [800.5, 799.25, 319.5, 239.5, 0.0],
        "skew": [1200.0, 1190.0, 640.3, 360.7, 0.75],
        "12mp": [3000.0, 3000.0, 2000.0, 1500.0, 0.0],
        "wide": [420.0, 430.0, 300.0, 200.0, 2.5],
        "tele": [50000.0, 50000.0, 1024.0, 768.0, 0.0],
    }
    cams = {k: [f32(x) for x in v] for k, v in cams.items()}
    points = [
        ("vga", [10.0, 10.0, 1000.0]),  # PROJ-1: (325, 245) exactly
        ("vga", [1e-13, 0.0, 1e-12]),  # PROJ-2: tiny Z, finite pixel
        ("hd", [0.3, -0.2, 2.5]),
        ("skew", [-1.7, 0.9, 3.3]),
        ("12mp", [2.0, 1.5, 3.0]),
        ("wide", [5.0, -4.0, 0.01]),
        ("tele", [0.01, 0.02, 100.0]),
        ("vga", [1e20, 1e20, 1e21]),
        ("vga", [1e-30, -1e-30, 1e-29]),
        ("skew", [0.0, 0.0, 7.0]),
    ]
    for cam, p in points:
        k = cams[cam]
        p = [f32(x) for x in p]
        fx, fy, cx, cy, s = map(M, k)
        X, Y, Z = map(M, p)
        x, y = X / Z, Y / Z
        u = fx * x + s * y + cx
        v = fy * y + cy
        jac = [fx / Z, s / Z, -(fx * x + s * y) / Z, M(0), fy / Z, -fy * y / Z]
        project.add(k=I(k), p=I(p), pixel=RS([u, v]), jac=RS(jac))

    rays = Table(
        "PINHOLE_RAYS",
        "RayCase",
        "Back-projection: the exact unit ray through a pixel (F32-4 pixel included).",
    )
    pix = [
        ("12mp", [4000.0, 3000.0]),
        ("12mp", [0.0, 0.0]),
        ("12mp", [2000.0, 1500.0]),
        ("vga", [-0.5, -0.5]),
        ("vga", [639.5, 479.5]),
        ("skew", [17.25, 700.5]),
        ("wide", [1e6, -1e6]),
        ("hd", [319.5, 100.0]),
    ]
    for cam, px in pix:
        k = cams[cam]
        px = [f32(x) for x in px]
        fx, fy, cx, cy, s = map(M, k)
        u, v = map(M, px)
        y = (v - cy) / fy
        x = (u - cx - s * y) / fx
        ray = unit3([x, y, M(1)])
        rays.add(k=I(k), pixel=I(px), ray=RS(ray))
    return [project, rays]


def fov_tables():
    focal = Table(
        "FOCAL_FROM_FOV",
        "FocalCase",
        "Focal length (d/2)/tan(fov/2) for a full field of view fov across extent d (PROJ-3).",
    )
    pi32 = f32(math.pi)  # above pi
    cases = [
        (3.14, 640.0),  # PROJ-3 public variant: 0.2548078 px
        (next_f32(pi32, -1), 640.0),  # the largest f32 below PI: below pi
        (next_f32(pi32, -2), 1.0),
        (f32(math.pi / 2), 640.0),
        (1.0, 36.0),
        (1e-3, 1920.0),
        (2.5, 4000.0),
        (3.1415, 1.0),
        (1e-20, 1.0),
    ]
    for fov, d in cases:
        fov, d = f32(fov), f32(d)
        assert M(fov) < mp.pi
        res = (M(d) / 2) / mp.tan(M(fov) / 2)
        focal.add(fov=I(fov), extent=I(d), focal=R(res))

    focal64 = Table(
        "FOCAL_FROM_FOV_F64",
        "FocalCase",
        "As FOCAL_FROM_FOV with inputs only f64 represents (the largest f64 below PI).",
        shared=False,
    )
    for fov, d in [(next_f64(math.pi, -1), 640.0), (next_f64(math.pi, -16), 640.0)]:
        res = (M(d) / 2) / mp.tan(M(fov) / 2)
        focal64.add(fov=I(fov), extent=I(d), focal=R(res))

    fov = Table(
        "FOV_FROM_FOCAL",
        "FovCase",
        "Full field of view 2 atan(d / 2f) of extent d at focal length f.",
    )
    for f, d in [
        (320.0, 640.0),
        (0.2548078, 640.0),
        (1e-30, 640.0),  # rounds to PI in f32 (above pi); the exact value is below pi
        (50.0, 36.0),
        (1e30, 1.0),
        (3000.0, 4000.0),
    ]:
        f, d = f32(f), f32(d)
        res = 2 * mp.atan(M(d) / (2 * M(f)))
        fov.add(focal=I(f), extent=I(d), fov=R(res))
    return [focal, focal64, fov]


def thin_lens_tables():
    t = Table(
        "THIN_LENS",
        "LensCase",
        "Thin lens f, N focused at o: image distance, magnification, circle of confusion at "
        "depth z, hyperfocal distance and depth of field for the acceptable circle coc.",
    )
    cases = [
        (0.05, 2.0, 2.0, 4.0, 3e-5),
        (0.05, 2.0, 2.0, 1.0, 3e-5),
        (0.008, 1.4, 0.5, 0.25, 3e-6),
        (50.0, 8.0, 3000.0, 10000.0, 0.03),
        (50.0, 8.0, 20000.0, 1e6, 0.03),  # beyond the hyperfocal distance: far = infinity
        (0.035, 2.8, 0.0351, 1.0, 2e-5),  # focused just beyond f
        (0.1, 16.0, 0.15, 0.05, 1e-4),  # a depth inside f (virtual image of the point)
    ]
    for f, n, o, z, c in cases:
        f, n, o, z, c = map(f32, (f, n, o, z, c))
        F, N, O, Z, C = map(M, (f, n, o, z, c))
        A = F / N
        i = F * O / (O - F)
        m = -i / O
        coc = A * abs(Z - O) / Z * F / (O - F)
        H = F * F / (N * C) + F
        near = O * (H - F) / (H + O - 2 * F)
        far = O * (H - F) / (H - O) if O < H else None
        t.add(
            f=I(f),
            n=I(n),
            o=I(o),
            z=I(z),
            coc=I(c),
            image=R(i),
            magnification=R(m),
            blur=R(coc),
            hyperfocal=R(H),
            near=R(near),
            far=R(far),
        )
    return [t]


# ---------------------------------------------------------------------------------------------
# F32: thin lens near o = f, small angles


def f32_tables():
    near = Table(
        "IMAGE_DISTANCE_NEAR_F",
        "ImageCase",
        "F32-1: image distance f o / (o - f) for objects a few float32 ulp from f, and beyond.",
    )
    f = f32(0.035)
    objs = [next_f32(f, k) for k in (1, 5, 100, -1, -5)] + [
        f32(2 * f),
        f32(1000 * f),
        f32(0.5 * f),
        f32(1e-3 * f),
    ]
    for o in objs:
        near.add(f=I(f), o=I(o), image=R(M(f) * M(o) / (M(o) - M(f))))
    for o in (next_f32(1.0, 1), next_f32(1.0, -3)):
        near.add(f=I(1.0), o=I(o), image=R(M(1.0) * M(o) / (M(o) - M(1.0))))

    near64 = Table(
        "IMAGE_DISTANCE_NEAR_F_F64",
        "ImageCase",
        "F32-1 in f64: objects a few float64 ulp from f = 0.035.",
        shared=False,
    )
    f = 0.035
    for k in (1, 5, -5, 1000):
        o = next_f64(f, k)
        near64.add(f=I(f), o=I(o), image=R(M(f) * M(o) / (M(o) - M(f))))

    angles = Table(
        "ANGLE_PAIRS",
        "AnglePairCase",
        "F32-2: angle atan2(|a x b|, a.b) between float32 vectors a, b (b = a rotated by about "
        "the nominal angle, then rounded; the reference is for the rounded inputs).",
    )
    a0 = unit3([M(0.3), M(-0.5), M(0.8)])
    axis = unit3(cross3(a0, [M(0.0), M(1.0), M(0.2)]))
    w = cross3(axis, a0)  # unit, perpendicular to a0, in the rotation plane
    nominal = [0.0, 1e-6, 3e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.1, 0.5, 1.0, 1.5,
               math.pi / 2, 2.0, 2.5, 3.0, 3.14, math.pi - 1e-4, math.pi - 1e-6]
    scales = [(1.0, 1.0), (1e-20, 3e15), (7.5, 0.125)]
    for si, th in enumerate(nominal):
        sa, sb = scales[si % len(scales)]
        t = mp.mpf(th)
        a = [f32(nearest(c * sa)) for c in a0]
        b = [f32(nearest((mp.cos(t) * c + mp.sin(t) * d) * sb)) for c, d in zip(a0, w)]
        A, B = list(map(M, a)), list(map(M, b))
        ang = mp.atan2(norm3(cross3(A, B)), dot3(A, B))
        angles.add(a=I(a), b=I(b), angle=R(ang))
    # Exactly antiparallel.
    a = [f32(x) for x in (0.25, -1.5, 3.0)]
    angles.add(a=I(a), b=I([-x for x in a]), angle=R(mp.pi))

    small = Table(
        "SMALL_ANGLES",
        "SmallAngleCase",
        "F32-2: 1 - cos t and (1 - cos t)/t^2 on [0, pi], including 0 and subnormal t.",
    )
    thetas = [0.0, 1.4e-45, 1e-40, 1.2e-38, 1e-30, 1e-20, 1e-10, 3e-8, 1e-4, 0.01, 0.1,
              0.5, 1.0, 2.0, 3.0, next_f32(f32(math.pi), -1)]
    for th in thetas:
        th = f32(th)
        T = M(th)
        omc = 2 * mp.sin(T / 2) ** 2
        ratio = omc / T**2 if th != 0 else mp.mpf(0.5)
        small.add(theta=I(th), one_minus_cos=R(omc), one_minus_cos_over_sq=R(ratio))

    small64 = Table(
        "SMALL_ANGLES_F64",
        "SmallAngleCase",
        "F32-2 in f64: subnormal f64 angles and the largest f64 below PI.",
        shared=False,
    )
    for th in (5e-324, 1e-310, 2.2250738585072014e-308, 1e-160, next_f64(math.pi, -1)):
        T = M(th)
        omc = 2 * mp.sin(T / 2) ** 2
        small64.add(theta=I(th), one_minus_cos=R(omc), one_minus_cos_over_sq=R(omc / T**2))
    return [near, near64, angles, small, small64]


def sweep_tables():
    """Denser sets for the host tests only (JSON, no Rust table)."""
    small = Table(
        "SMALL_ANGLES_SWEEP",
        "SmallAngleCase",
        "F32-2 host sweep: 1 - cos t and (1 - cos t)/t^2 for float32 t log-spaced on "
        "[1e-44, 1] and uniform on [1, pi).",
        rust=False,
    )
    thetas = [f32(10.0 ** (-44 + 44 * j / 239)) for j in range(240)]
    thetas += [f32(1 + (math.pi - 1) * j / 80) for j in range(80)]
    thetas = sorted(set(t for t in thetas if 0 < t < math.pi))
    for th in thetas:
        T = M(th)
        omc = 2 * mp.sin(T / 2) ** 2
        small.add(theta=I(th), one_minus_cos=R(omc), one_minus_cos_over_sq=R(omc / T**2))

    def pairs(name, doc, nominal, shared, rnd):
        t = Table(name, "AnglePairCase", doc, shared=shared, rust=False)
        for th in nominal:
            # a random direction and a random perpendicular, b = a rotated by th in their plane
            a0 = unit3([M(rnd.uniform(-1, 1)) for _ in range(3)])
            r = [M(rnd.uniform(-1, 1)) for _ in range(3)]
            w = unit3(cross3(a0, r))
            w = unit3(cross3(w, a0))
            sa, sb = 10.0 ** rnd.uniform(-3, 3), 10.0 ** rnd.uniform(-3, 3)
            T = M(th)
            rnd_f = f32 if shared else (lambda x: x)
            a = [rnd_f(nearest(c * sa)) for c in a0]
            b = [rnd_f(nearest((mp.cos(T) * c + mp.sin(T) * d) * sb)) for c, d in zip(a0, w)]
            A, B = list(map(M, a)), list(map(M, b))
            t.add(a=I(a), b=I(b), angle=R(mp.atan2(norm3(cross3(A, B)), dot3(A, B))))
        return t

    rnd = random.Random(20260511)
    angles32 = pairs(
        "ANGLE_SWEEP",
        "F32-2 host sweep: angle between float32 vectors, nominal angles log-spaced on "
        "[1e-6, pi] (reference for the rounded inputs).",
        [10.0 ** (-6 + (6 + math.log10(math.pi)) * j / 199) for j in range(200)],
        True,
        rnd,
    )
    angles64 = pairs(
        "ANGLE_SWEEP_F64",
        "F32-2 host sweep in f64: angle between float64 vectors, nominal angles log-spaced on "
        "[1e-15, pi].",
        [10.0 ** (-15 + (15 + math.log10(math.pi)) * j / 199) for j in range(200)],
        False,
        rnd,
    )
    lobe = Table(
        "LOBE_SWEEP",
        "LobeAngleCase",
        "PHONG-3 host sweep: cos(t)^k for float32 t log-spaced on [1e-5, 1.5] and k on [1, 1e6].",
        rust=False,
    )
    for j in range(300):
        th = f32(10.0 ** rnd.uniform(-5, math.log10(1.5)))
        k = f32(10.0 ** rnd.uniform(0, 6))
        lobe.add(angle=I(th), exponent=I(k), lobe=R(mp.cos(M(th)) ** M(k)))
    return [small, angles32, angles64, lobe]


# ---------------------------------------------------------------------------------------------
# PHONG


def phong_tables():
    lobe_angle = Table(
        "LOBE_ANGLE",
        "LobeAngleCase",
        "PHONG-3: the cosine lobe cos(t)^k for angle t and exponent k.",
    )
    for th in (1e-4, 1e-3, 0.01, 0.1, 0.3, 1.0, 1.5):
        for k in (1.0, 2.0, 32.0, 1e3, 1e4, 1e5, 1e6):
            th32, k32 = f32(th), f32(k)
            lobe_angle.add(angle=I(th32), exponent=I(k32), lobe=R(mp.cos(M(th32)) ** M(k32)))

    lobe_cos = Table(
        "LOBE_COS",
        "LobeCosCase",
        "PHONG-2/3: the lobe x^k of a given binary cosine x (including float32 cos(0.01)).",
    )
    xs = [f32(math.cos(0.01)), 0.5, f32(0.999), next_f32(1.0, -1), f32(0.1), f32(1e-3),
          f32(0.9999)]
    for x in xs:
        for k in (1.0, 12.5, 1e3, 1e4):
            lobe_cos.add(cos=I(x), exponent=I(k), lobe=R(M(x) ** M(k)))

    reflect = Table(
        "REFLECT",
        "ReflectCase",
        "PHONG-4: s = 2 (n.v) n - v with n normalised exactly (non-unit n).",
    )
    for v, n in [
        ([-0.995, 0.0, 0.0995], [0.0, 0.0, 0.9]),  # PHONG-4 measured case
        ([0.3, -0.4, 0.866], [0.1, 0.2, 0.8]),
        ([1.0, 0.0, 0.0], [0.0, 3.0, 4.0]),
        ([0.001, 0.002, -1.0], [1e-3, -2e-3, 1.0]),
        ([0.6, 0.8, 0.0], [-7.0, 0.5, 0.25]),
    ]:
        v, n = [f32(x) for x in v], [f32(x) for x in n]
        N = unit3(list(map(M, n)))
        V = list(map(M, v))
        d = dot3(N, V)
        s = [2 * d * c - x for c, x in zip(N, V)]
        reflect.add(v=I(v), n=I(n), s=RS(s))

    shade = Table(
        "SHADE",
        "ShadeCase",
        "PHONG-1..4: the diffuse factor max(0, n.l) and the specular lobe max(0, v.s)^k "
        "(0 when n.l <= 0 or n.v <= 0) for a directional light l, normal n and view v, all "
        "normalised exactly.",
    )

    def rot(t, base, perp):
        return [mp.cos(t) * a + mp.sin(t) * b for a, b in zip(base, perp)]

    configs = []
    up = [M(0.0), M(0.0), M(1.0)]
    ex = [M(1.0), M(0.0), M(0.0)]
    # PHONG-1: light 5.7 degrees below the horizon, viewer where the naive mirror points.
    configs.append(([0.0, 0.0, 1.0], [1.0, 0.0, -0.1], [-1.0, 0.0, 0.1], 32.0))
    # Light exactly on the horizon.
    configs.append(([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [-1.0, 0.0, 0.5], 1.0))
    # Near-mirror viewing with large exponents (PHONG-3).
    for inc, off, k in [(0.3, 0.01, 1e4), (0.3, 0.002, 1e5), (1.2, 0.004, 1e4), (0.8, 0.0, 1e6),
                        (0.5, 0.03, 500.0)]:
        l = rot(M(inc), up, ex)
        mirror = [-l[0], -l[1], l[2]]
        # rotate the mirror direction by `off` in the plane of incidence
        perp = unit3(cross3([M(0), M(1), M(0)], mirror))
        v = rot(M(off), mirror, perp)
        configs.append((up, l, v, k))
    # Grazing light (89 degrees) with a large exponent.
    l = rot(M(math.radians(89.0)), up, ex)
    mirror = [-l[0], -l[1], l[2]]
    v = rot(M(0.003), mirror, [M(0), M(1), M(0)])
    configs.append((up, l, v, 1e4))
    # Non-unit, tilted normal (|n| = 0.9), moderate exponent.
    configs.append(([0.09, 0.18, 0.873], [0.2, 0.3, 0.9], [-0.1, -0.2, 1.0], 50.0))
    # Back-facing viewer (v.n < 0): no highlight even though v.s > 0.
    configs.append(([0.0, 0.0, 1.0], [0.5, 0.0, 0.5], [-0.9, 0.0, -0.05], 8.0))
    # Light opposite the viewer (l = -v).
    configs.append(([0.0, 0.0, 1.0], [0.3, 0.1, 0.9], [-0.3, -0.1, -0.9], 8.0))
    # Ordinary configurations.
    configs.append(([0.1, -0.2, 1.0], [0.4, 0.4, 0.8], [-0.3, -0.5, 0.8], 10.0))
    configs.append(([0.0, 1.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], 1.0))
    for n, l, v, k in configs:
        n = [f32(nearest(M(x))) for x in n]
        l = [f32(nearest(M(x))) for x in l]
        v = [f32(nearest(M(x))) for x in v]
        k = f32(k)
        Nn, Ll, Vv = (unit3(list(map(M, x))) for x in (n, l, v))
        cos_i = dot3(Nn, Ll)
        cos_v = dot3(Nn, Vv)
        diffuse = max(cos_i, mp.mpf(0))
        if cos_i <= 0 or cos_v <= 0:
            lobe = mp.mpf(0)
        else:
            s = [2 * cos_i * a - b for a, b in zip(Nn, Ll)]
            x = dot3(Vv, s)
            lobe = x ** M(k) if x > 0 else mp.mpf(0)
        shade.add(n=I(n), l=I(l), v=I(v), exponent=I(k), diffuse=R(diffuse), lobe=R(lobe))
    return [lobe_angle, lobe_cos, reflect, shade]


# ---------------------------------------------------------------------------------------------
# Output


def rust_float(x):
    if x is None:
        raise ValueError
    r = repr(float(x))
    if r in ("inf", "-inf", "nan"):
        raise ValueError(r)
    if "e" not in r and "." not in r:
        r += ".0"
    return r


def rust_value(kind, value):
    if kind == "in":
        if isinstance(value, list):
            return "[" + ", ".join(rust_float(v) for v in value) + "]"
        return rust_float(value)
    if kind == "ref":
        if value is None:
            raise ValueError("optional reference outside an optional field")
        hi, lo = ref(value)
        return f"[{rust_float(hi)}, {rust_float(lo)}]"
    if kind == "refs":
        return "[" + ", ".join(rust_value("ref", v) for v in value) + "]"
    raise ValueError(kind)


def optional_fields(table):
    """Fields that are None in some row (rendered as Option)."""
    opt = set()
    for row in table.rows:
        for key, kind, value in row:
            if kind == "ref" and value is None:
                opt.add(key)
    return opt


def rust_table(table):
    opt = optional_fields(table)
    lines = [f"/// {line}" for line in textwrap.wrap(table.doc, 96)]
    lines += [f"pub const {table.name}: [{table.struct_name}; {len(table.rows)}] = ["]
    for row in table.rows:
        lines.append(f"    {table.struct_name} {{")
        for key, kind, value in row:
            if key in opt:
                text = "None" if value is None else f"Some({rust_value(kind, value)})"
            else:
                text = rust_value(kind, value)
            line = f"        {key}: {text},"
            if len(line) > 100 and kind == "refs":
                # One reference per line keeps the table readable.
                lines.append(f"        {key}: [")
                lines.extend(f"            {rust_value('ref', v)}," for v in value)
                lines.append("        ],")
            else:
                lines.append(line)
        lines.append("    },")
    lines.append("];")
    return "\n".join(lines)


def json_value(kind, value):
    if kind == "in":
        if isinstance(value, list):
            return [repr(v) for v in value]
        return repr(value)
    if kind == "ref":
        if value is None:
            return None
        return [repr(x) for x in ref(value)]
    if kind == "refs":
        return [json_value("ref", v) for v in value]
    raise ValueError(kind)


def json_exact(kind, value):
    if kind == "ref":
        return None if value is None else exact_str(value)
    if kind == "refs":
        return [exact_str(v) for v in value]
    return None


def json_table(table):
    rows = []
    for row in table.rows:
        out = {}
        for key, kind, value in row:
            out[key] = json_value(kind, value)
            if kind in ("ref", "refs"):
                out[key + "_exact"] = json_exact(kind, value)
        rows.append(out)
    return {
        "struct": table.struct_name,
        "doc": table.doc,
        "inputs_are_f32": table.shared,
        "fields": [key for key, _, _ in table.rows[0]],
        "in_rust_table": table.rust,
        "rows": rows,
    }


HEADER = """//! {doc}
//!
//! Generated by `{script}`; do not edit. Regenerate from the
//! repository root with:
//!
//! ```text
//! /usr/bin/python3 {script}
//! ```
//!
//! References are [hi, lo] pairs: hi is the f64 nearest to the exact value (mpmath, 50 digits,
//! from the exact binary inputs), lo the f64 nearest to the remainder. The same values, with
//! their 50-digit exact references, are in `calib-data/references/optics/optics_refs.json`.

// Reference values may equal well-known constants (π, 1/√2): they are data, not approximations.
#![allow(clippy::unreadable_literal, clippy::approx_constant)]

use super::{{{structs}}};
"""


def write_rust(path, doc, tables):
    tables = [t for t in tables if t.rust]
    structs = sorted({t.struct_name for t in tables})
    text = HEADER.format(script=SCRIPT_REL, doc=doc, structs=", ".join(structs))
    text += "\n" + "\n\n".join(rust_table(t) for t in tables) + "\n"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def main():
    groups = {
        "proj": (
            "core/checks/src/proj/data.rs",
            "Reference tables of the PROJ checks (pinhole, field of view, thin lens).",
            pinhole_tables() + fov_tables() + thin_lens_tables(),
        ),
        "f32_cases": (
            "core/checks/src/f32_cases/data.rs",
            "Reference tables of the F32 checks (thin lens near o = f, small angles).",
            f32_tables(),
        ),
        "sweeps": (
            None,
            "Host-test sweeps (JSON only).",
            sweep_tables(),
        ),
        "phong": (
            "core/checks/src/phong/data.rs",
            "Reference tables of the PHONG checks (cosine lobe, reflection, shading).",
            phong_tables(),
        ),
    }
    doc = {
        "generator": SCRIPT_REL,
        "mpmath_version": mp.__version__,
        "digits": mp.mp.dps,
        "reference_format": "[hi, lo]: hi = nearest f64 of the exact value, lo = nearest f64 "
        "of the remainder; floats as Python repr strings; null = no finite value",
        "groups": {},
    }
    for group, (path, gdoc, tables) in groups.items():
        if path is not None:
            out = os.path.join(ROOT, path)
            os.makedirs(os.path.dirname(out), exist_ok=True)
            write_rust(out, gdoc, tables)
        doc["groups"][group] = {
            "rust_file": path,
            "tables": {t.name: json_table(t) for t in tables},
        }
    with open(JSON_PATH, "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
