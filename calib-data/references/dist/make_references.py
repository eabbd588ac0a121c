#!/usr/bin/env python3
"""50-digit references for the distortion hard cases DIST-1..5 and FISH-1..3
(docs/hard-cases.md, sections 5 and 6).

Every reference is computed with mpmath at 50 significant digits from the exact binary value of
each float64 input (mpmath.mpf(float)), then rounded once to float64. Roots are found by
mpmath.findroot on a bracket that contains only the wanted root (the valid branch), and checked
by evaluating the model there.

Outputs (deterministic):
  calib-data/references/dist/dist.json  and  core/checks/src/dist/data.rs   (group DIST)
  calib-data/references/dist/fish.json  and  core/checks/src/fish/data.rs   (group FISH)
The JSON files store every value as the shortest round-trip decimal string (Python repr).
The Rust tables are what the checks load (each group's `pub mod data`); the JSON is the
human-readable record (with the high-precision values), read by no test.

Regenerate from the repository root:

    python3 calib-data/references/dist/make_references.py
"""

import json
import math
import os
import subprocess

import mpmath
from mpmath import mp, mpf

mp.dps = 50

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))


def root_in(f, lo, hi):
    """The root of f in [lo, hi] (f changes sign there), by a bracketing findroot (Illinois)."""
    lo, hi = mpf(lo), mpf(hi)
    assert f(lo) * f(hi) < 0, "no sign change on the bracket"
    r = mpmath.findroot(f, (lo, hi), solver="illinois")
    assert lo <= r <= hi, "root left the bracket"
    assert abs(f(r)) < mpf(10) ** (-45)
    return r


def dist_references():
    out = {}
    # ---- DIST-1: fold of r(1 + k1 r^2) with k1 = -0.6, and a rational pole -----------------
    k1 = -0.6
    K1 = mpf(k1)
    r_star = 1 / mpmath.sqrt(-3 * K1)          # d/dr (r + k1 r^3) = 1 + 3 k1 r^2 = 0
    rd_max = r_star * (1 + K1 * r_star ** 2)
    rd = 0.1632
    g = lambda r: r * (1 + K1 * r ** 2) - mpf(rd)
    pre = root_in(g, 0, r_star)                 # the valid-branch preimage
    far = root_in(g, r_star, 2)                 # the other one (documentation)
    out.update(
        DIST1_K1=k1,
        DIST1_R_STAR=float(r_star),
        DIST1_RD_MAX=float(rd_max),
        DIST1_R_FAR=1.2,
        DIST1_RD=rd,
        DIST1_PREIMAGE=float(pre),
        DIST1_OTHER_PREIMAGE=float(far),
        DIST1_POLE_K4=-1.0,
        # D(u) = 1 + k4 u = 0 at u = -1/k4
        DIST1_POLE_R=float(mpmath.sqrt(-1 / mpf(-1.0))),
    )
    # ---- DIST-2: kornia #4285 and the two-coefficient variant -------------------------------
    fx, cx, pixel = 100.0, 4.0, 304.0
    xd = (pixel - cx) / fx                      # exactly 3.0
    k1 = 0.5
    x = root_in(lambda x: x * (1 + mpf(k1) * x ** 2) - mpf(xd), 0, xd)
    out.update(DIST2_FX=fx, DIST2_CX=cx, DIST2_PIXEL=pixel, DIST2_K1=k1, DIST2_X=float(x))
    k1, k2, xd, yd = 0.45, 0.04, 2.4, 1.1
    rd2 = mpf(xd) ** 2 + mpf(yd) ** 2
    # radially symmetric: x = lam * x_d with lam (1 + k1 lam^2 rd^2 + k2 lam^4 rd^4) = 1
    lam = root_in(lambda l: l * (1 + mpf(k1) * l ** 2 * rd2 + mpf(k2) * l ** 4 * rd2 ** 2) - 1, 0, 1)
    out.update(
        DIST2B_K1=k1, DIST2B_K2=k2, DIST2B_XD=xd, DIST2B_YD=yd,
        DIST2B_X=float(lam * mpf(xd)), DIST2B_Y=float(lam * mpf(yd)),
    )
    # ---- DIST-3: ordinary lens (inputs only; the check is a round-trip property) -------------
    out.update(DIST3_K1=-0.28, DIST3_K2=0.07, DIST3_P1=5e-4, DIST3_P2=-3e-4,
               DIST3_HALF_WIDTH=0.6, DIST3_HALF_HEIGHT=0.45)
    # ---- DIST-4: beyond r_d,max of DIST-1 ---------------------------------------------------
    out.update(DIST4_XD=0.6)
    # ---- DIST-5: tangential fold with p1 = 0.3 alone -----------------------------------------
    p1 = 0.3
    P1 = mpf(p1)
    y = mpf(-0.6)
    out.update(
        DIST5_P1=p1,
        DIST5_Y=-0.6,
        # along x = 0: det J = (1 + 2 p1 y)(1 + 6 p1 y), zero at y = -1/(6 p1)
        DIST5_FOLD_Y=float(-1 / (6 * P1)),
        DIST5_DET_J=float((1 + 2 * P1 * y) * (1 + 6 * P1 * y)),
        # the certified disc of the OpenCV region: 1 - ||E||_F bound = 1 - sqrt(48) p1 rho
        DIST5_REGION_RADIUS=float(1 / (mpmath.sqrt(48) * P1)),
    )
    return out


def fish_references():
    out = {}
    # ---- FISH-1: theta* and theta_d,max for k = (-0.2, 0, 0, 0) ----------------------------
    k1 = -0.2
    K1 = mpf(k1)
    theta_star = 1 / mpmath.sqrt(-3 * K1)       # 1 + 3 k1 theta^2 = 0
    theta_d_max = theta_star * (1 + K1 * theta_star ** 2)
    ray = (0.3, -0.4, 0.5)
    X, Y, Z = (mpf(v) for v in ray)
    rho = mpmath.sqrt(X ** 2 + Y ** 2)
    th = mpmath.atan2(rho, Z)
    thd = th * (1 + K1 * th ** 2)
    out.update(
        FISH1_K1=k1,
        FISH1_THETA_STAR=float(theta_star),
        FISH1_THETA_D_MAX=float(theta_d_max),
        FISH1_RAY=list(ray),
        FISH1_RAY_XD=[float(thd * X / rho), float(thd * Y / rho)],
        FISH1_OUT_THETA=1.35,
    )
    # A model valid up to pi, and a ray behind the image plane (z < 0).
    kb = 0.01
    KB = mpf(kb)
    ray = (1.0, 0.5, -0.5)
    X, Y, Z = (mpf(v) for v in ray)
    rho = mpmath.sqrt(X ** 2 + Y ** 2)
    th = mpmath.atan2(rho, Z)
    thd = th * (1 + KB * th ** 2)
    # OpenCV's fisheye::projectPoints takes theta = atan(r) of (x/z, y/z): the mirror angle
    th_cv = mpmath.atan(mpmath.sqrt((X / Z) ** 2 + (Y / Z) ** 2))
    thd_cv = th_cv * (1 + KB * th_cv ** 2)
    out.update(
        FISH1_BEHIND_K1=kb,
        FISH1_BEHIND_RAY=list(ray),
        FISH1_BEHIND_XD=[float(thd * X / rho), float(thd * Y / rho)],
        FISH1_BEHIND_XD_ATAN=[float(thd_cv * (X / Z) / (rho / abs(Z))),
                              float(thd_cv * (Y / Z) / (rho / abs(Z)))],
    )
    # ---- FISH-2: unprojection root selection ------------------------------------------------
    f = lambda t, td: t * (1 + K1 * t ** 2) - mpf(td)
    out.update(
        FISH2_THETA_D=0.85,
        FISH2_THETA=float(root_in(lambda t: f(t, 0.85), 0, theta_star)),
        FISH2_THETA_FAR=float(root_in(lambda t: f(t, 0.85), theta_star, 2)),
        FISH2_THETA_D_NONE=0.9,
    )
    # ---- FISH-3: rays at 0, 90 and 90 + 5.7 degrees -----------------------------------------
    k = (-0.01, 0.001, 0.0, 0.0)
    K = [mpf(v) for v in k]
    rays, xds, units = [], [], []
    for theta in (0.0, math.pi / 2, math.pi / 2 + 0.1):
        ray = (math.sin(theta), 0.0, math.cos(theta))   # float64 inputs
        X, Y, Z = (mpf(v) for v in ray)
        rho = mpmath.sqrt(X ** 2 + Y ** 2)
        n = mpmath.sqrt(X ** 2 + Y ** 2 + Z ** 2)
        th = mpmath.atan2(rho, Z)
        t = th ** 2
        thd = th * (1 + K[0] * t + K[1] * t ** 2 + K[2] * t ** 3 + K[3] * t ** 4)
        rays.append(list(ray))
        xds.append([float(thd * X / rho) if rho else 0.0, 0.0])
        units.append([float(X / n), float(Y / n), float(Z / n)])
    out.update(FISH3_K=list(k), FISH3_RAYS=rays, FISH3_XD=xds, FISH3_UNIT=units)
    return out


def rust_value(v):
    if isinstance(v, list):
        return "[" + ", ".join(rust_value(x) for x in v) + "]"
    s = repr(float(v))
    if "e" not in s and "." not in s and "inf" not in s:
        s += ".0"
    return s


def rust_type(v):
    if isinstance(v, list):
        return "[%s; %d]" % (rust_type(v[0]), len(v))
    return "f64"


def flatten(name, v, prefix=""):
    """(path, rust expression, value) for every scalar inside v."""
    if isinstance(v, list):
        for i, x in enumerate(v):
            yield from flatten(name, x, prefix + "[%d]" % i)
    else:
        yield name + prefix, float(v)


def json_strings(v):
    if isinstance(v, list):
        return [json_strings(x) for x in v]
    return repr(float(v))


def write(group, refs, json_path, rust_path):
    script = "calib-data/references/dist/make_references.py"
    with open(json_path, "w") as f:
        json.dump(
            {
                "generator": script,
                "command": "python3 " + script,
                "mpmath_dps": mp.dps,
                "mpmath_version": mpmath.__version__,
                "values": {k: json_strings(v) for k, v in refs.items()},
            },
            f,
            indent=1,
        )
        f.write("\n")
    lines = [
        "//! References for the %s hard cases (mpmath, %d digits)." % (group, mp.dps),
        "//!",
        "//! Generated by `%s`; do not edit. Regenerate from the repository root with:" % script,
        "//!",
        "//! ```text",
        "//! /usr/bin/python3 %s" % script,
        "//! ```",
        "//!",
        "//! The same values with their 50-digit decimals are in `calib-data/references/dist/%s.json`."
        % group.lower(),
        "",
    ]
    for k, v in refs.items():
        lines.append("/// `%s`." % k)
        lines.append("pub const %s: %s = %s;" % (k, rust_type(v), rust_value(v)))
    lines.append("")
    lines.append("/// Every scalar of the table with its path, for the consistency test.")
    lines.append("pub const ALL: &[(&str, f64)] = &[")
    for k, v in refs.items():
        for path, _ in flatten(k, v):
            lines.append('    ("%s", %s),' % (path, path))
    lines.append("];")
    with open(rust_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    # Format like the rest of the crate, so `cargo fmt --check` stays clean after regeneration.
    subprocess.run(["rustfmt", "--edition", "2024", rust_path], check=False)


def main():
    write("DIST", dist_references(), os.path.join(HERE, "dist.json"),
          os.path.join(ROOT, "core", "checks", "src", "dist", "data.rs"))
    write("FISH", fish_references(), os.path.join(HERE, "fish.json"),
          os.path.join(ROOT, "core", "checks", "src", "fish", "data.rs"))
    print("wrote dist.json, fish.json and the Rust tables")


if __name__ == "__main__":
    main()
