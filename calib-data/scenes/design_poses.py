#!/usr/bin/python3
"""Explicit board poses of the bundled scenes fisheye-closeup, partial-border and fisheye-twin.

Prints the `[[views.pose]]` blocks of one scene (its camera and board are repeated below). Each
view aims the board centre at a pixel (u, v), at a distance d (metres) along that pixel's ray,
faces the board to the ray, tilts it by `tilt` degrees about the in-plane axis at azimuth `az`
degrees and rolls it by `roll` degrees — the construction of host/src/scene/generator.rs, done
with OpenCV's projection (cv2.projectPoints / cv2.fisheye.projectPoints, the same models as
the core's) so the visible-corner counts and square sizes of the comments can be chosen
before rendering. The last fisheye-closeup view came from a search over random close-up poses
(the one of 40 the detector missed a corner of); its parameters are kept at full precision.

Usage: /usr/bin/python3 calib-data/scenes/design_poses.py fisheye-closeup|partial-border|fisheye-twin
The output is exactly the poses section of calib-data/scenes/<scene>.toml.
"""
import math
import sys

import cv2
import numpy as np

def rot_axis(axis, ang):
    axis = np.asarray(axis, float); axis = axis / np.linalg.norm(axis)
    R, _ = cv2.Rodrigues(axis * ang); return R

def rot_between(a, b):
    a = a / np.linalg.norm(a); b = b / np.linalg.norm(b)
    v = np.cross(a, b); s = np.linalg.norm(v); c = a @ b
    if s < 1e-12: return np.eye(3)
    return rot_axis(v, math.atan2(s, c))

class Cam:
    def __init__(s, w, h, fx, fy, cx, cy, model, dist):
        s.w, s.h = w, h; s.K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1.0]]); s.model = model
        s.D = np.array(dist, float)
    def ray(s, px):
        p = np.array([[px]], float)
        if s.model == "kb4":
            n = cv2.fisheye.undistortPoints(p, s.K, s.D.reshape(4, 1))
        else:
            n = cv2.undistortPointsIter(p, s.K, s.D, None, None, (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-12))
        x, y = n[0, 0]
        v = np.array([x, y, 1.0]); return v / np.linalg.norm(v)
    def project(s, R, t, P):
        rv, _ = cv2.Rodrigues(R)
        if s.model == "kb4":
            out, _ = cv2.fisheye.projectPoints(P.reshape(-1, 1, 3), rv, t, s.K, s.D.reshape(4, 1))
        else:
            out, _ = cv2.projectPoints(P, rv, t, s.K, s.D)
        return out.reshape(-1, 2)

def design(cam, W, H, sq, views):
    """camera_from_board of each (u, v, d, tilt, az, roll), with its corner statistics."""
    c = np.array([(W - 1) * sq / 2, (H - 1) * sq / 2, 0.0])
    P = np.array([[j * sq, i * sq, 0.0] for i in range(H) for j in range(W)])
    out = []
    for (u, v, d, tilt, az, roll) in views:
        ray = cam.ray((u, v))
        face = rot_between(np.array([0, 0, 1.0]), ray)
        R = face @ rot_axis([math.cos(math.radians(az)), math.sin(math.radians(az)), 0], math.radians(tilt)) @ rot_axis([0, 0, 1], math.radians(roll))
        t = ray * d - R @ c
        cam_pts = (R @ P.T).T + t
        px = cam.project(R, t, P)
        vis = (px[:, 0] >= -0.5) & (px[:, 0] <= cam.w - 0.5) & (px[:, 1] >= -0.5) & (px[:, 1] <= cam.h - 0.5) & (cam_pts[:, 2] > 0)
        # inner: visible and 2 px inside the image (what a detector can refine)
        inner = (px[:, 0] >= 1.5) & (px[:, 0] <= cam.w - 2.5) & (px[:, 1] >= 1.5) & (px[:, 1] <= cam.h - 2.5) & vis
        g = px.reshape(H, W, 2)
        dx = np.linalg.norm(np.diff(g, axis=1), axis=2); dy = np.linalg.norm(np.diff(g, axis=0), axis=2)
        rv, _ = cv2.Rodrigues(R)
        # tilt: the angle between the board normal and the ray to the board centre
        out.append(dict(rvec=rv.ravel().tolist(), tvec=t.tolist(), visible=int(vis.sum()), inner=int(inner.sum()),
                        sq_min=float(min(dx.min(), dy.min())), sq_max=float(max(dx.max(), dy.max())),
                        xr=[float(px[:, 0].min()), float(px[:, 0].max())], yr=[float(px[:, 1].min()), float(px[:, 1].max())],
                        tilt=math.degrees(math.acos(abs(R[:, 2] @ ray)))))
    return out

def toml(out):
    s = []
    for o in out:
        s.append("[[views.pose]]   # %d visible, squares %.0f-%.0f px, tilt %.0f deg" % (o['visible'], o['sq_min'], o['sq_max'], o['tilt']))
        s.append("rvec = [%.6f, %.6f, %.6f]" % tuple(o['rvec']))
        s.append("tvec = [%.6f, %.6f, %.6f]" % tuple(o['tvec']))
    return "\n".join(s)


SCENES = {
    "fisheye-closeup": dict(
        cam=Cam(1920, 1208, 696.0, 696.0, 959.5, 603.5, "kb4", [-0.03, -0.02, 0.004, 0.0004]),
        board=(8, 6, 0.06),
        views=[
            (960, 604, 0.30, 8, 20, 0),
            (960, 604, 0.24, 12, 30, 5),
            (960, 604, 0.20, 15, 90, -5),
            (960, 604, 0.17, 10, 0, 0),
            (900, 560, 0.15, 5, 45, 3),
            (1100, 650, 0.27, 30, 10, 8),
            (800, 550, 0.27, 35, 100, -8),
            (1000, 700, 0.24, 40, 180, 0),
            (620, 604, 0.30, 30, 0, 0),
            (1300, 604, 0.30, 30, 180, 6),
            (960, 604, 0.12, 5, 0, 0),
            (960, 604, 0.11, 10, 30, 5),
            (900, 604, 0.13, 20, 90, 10),
            (869.1519249437874, 372.4741624044986, 0.19484162780310088, 49.58422268547628,
             186.81838604414637, -11.998935973939496),
        ]),
    "partial-border": dict(
        cam=Cam(1280, 720, 1156.94, 1152.14, 665.95, 388.79, "cv",
                [-0.23764, -0.08541, -0.00079, -0.00012, 0.10574]),
        board=(9, 6, 0.03),
        views=[
            # full boards
            (640, 360, 0.45, 20, 0, 5),
            (450, 300, 0.50, 35, 90, -8),
            (850, 420, 0.50, 35, 270, 10),
            (640, 360, 0.55, 40, 180, -3),
            (640, 360, 0.42, 30, 45, 15),
            # cut, more than half visible
            (1100, 360, 0.42, 20, 0, 3),
            (640, 80, 0.42, 25, 90, -5),
            (200, 500, 0.45, 30, 0, 8),
            (640, 680, 0.40, 15, 120, 0),
            # cut, fewer than half visible (>= 12)
            (1230, 80, 0.42, 20, 30, 0),
            (40, 360, 0.40, 25, 200, 10),
            (1200, 700, 0.42, 15, 0, -10),
            (60, 40, 0.45, 20, 300, 5),
            (1265, 30, 0.42, 10, 0, 0),
            (1280, 360, 0.42, 10, 0, 0),
            # below min_corners: must not be mislabelled if reported
            (10, 760, 0.42, 10, 0, 0),
        ]),
    "fisheye-twin": dict(
        cam=Cam(800, 503, 289.599, 288.601, 399.678, 273.887, "kb4",
                [-0.03059, -0.02146, 0.00433, 0.00038]),
        board=(8, 6, 0.108),
        views=[
            # close-ups: the board fills most of the view
            (400, 260, 0.55, 10, 0, 3),
            (400, 270, 0.48, 15, 60, -5),
            (380, 250, 0.45, 20, 120, 8),
            (420, 280, 0.42, 10, 200, 0),
            (400, 260, 0.50, 30, 300, -10),
            (350, 280, 0.52, 25, 30, 12),
            (450, 240, 0.50, 25, 150, -6),
            (400, 290, 0.40, 8, 90, 2),
            # steep tilts
            (400, 260, 0.65, 55, 0, 5),
            (320, 250, 0.7, 60, 90, -5),
            (480, 280, 0.7, 60, 270, 10),
            (400, 220, 0.7, 62, 180, 0),
            (400, 310, 0.7, 58, 45, -8),
            (350, 270, 0.6, 50, 135, 6),
            (450, 270, 0.6, 52, 225, -3),
            (400, 260, 0.75, 65, 315, 10),
            # towards the edges of the fisheye view
            (150, 260, 1.0, 30, 0, 0),
            (650, 260, 1.0, 30, 180, 5),
            (400, 90, 1.1, 30, 90, -5),
            (400, 420, 1.1, 30, 270, 8),
            (170, 110, 1.2, 25, 45, 10),
            (630, 110, 1.2, 25, 135, -10),
            (170, 400, 1.2, 25, 315, 4),
            (630, 400, 1.2, 25, 225, -4),
        ]),
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in SCENES:
        sys.exit("usage: design_poses.py " + "|".join(SCENES))
    s = SCENES[sys.argv[1]]
    w, h, sq = s["board"]
    print(toml(design(s["cam"], w, h, sq, s["views"])))
