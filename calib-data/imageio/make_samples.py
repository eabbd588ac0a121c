#!/usr/bin/env python3
"""Writes the two sample images of calib-data/imageio/ (plain Python, no dependencies):

* board-16bit.pgm: 112x84 binary PGM (P5), 16-bit samples (maxval 65535, big-endian);
* board.pbm:       the same board as a binary PBM (P4), 1 bit per pixel (1 = black).

A checkerboard of 5x4 squares of 16 px (4x3 inner corners), rotated by 5 degrees about the
image centre, dark 0.12 / light 0.86 of full scale on a 0.45 background with a light margin of
half a square; each pixel is the mean of 8x8 samples over its area. The PBM is the PGM
thresholded at half scale.

    python3 calib-data/imageio/make_samples.py
"""
import math
import os

W, H = 112, 84
COLS, ROWS = 5, 4          # squares
SQUARE = 16.0              # px
ANGLE = math.radians(5.0)
DARK, LIGHT, BACKGROUND = 0.12, 0.86, 0.45
MARGIN = 0.5               # squares
SUB = 8                    # samples per pixel side


def radiance(x, y):
    # Image point -> board coordinates (squares), board centred on the image centre.
    cx, cy = (W - 1) / 2.0, (H - 1) / 2.0
    dx, dy = x - cx, y - cy
    c, s = math.cos(-ANGLE), math.sin(-ANGLE)
    u = (c * dx - s * dy) / SQUARE + COLS / 2.0
    v = (s * dx + c * dy) / SQUARE + ROWS / 2.0
    if 0.0 <= u < COLS and 0.0 <= v < ROWS:
        return DARK if (int(u) + int(v)) % 2 == 0 else LIGHT
    if -MARGIN <= u < COLS + MARGIN and -MARGIN <= v < ROWS + MARGIN:
        return LIGHT
    return BACKGROUND


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    pixels = []
    for y in range(H):
        for x in range(W):
            acc = 0.0
            for sy in range(SUB):
                for sx in range(SUB):
                    acc += radiance(x - 0.5 + (sx + 0.5) / SUB, y - 0.5 + (sy + 0.5) / SUB)
            pixels.append(acc / (SUB * SUB))
    with open(os.path.join(here, "board-16bit.pgm"), "wb") as f:
        f.write(b"P5\n# calib-data/imageio/make_samples.py\n%d %d\n65535\n" % (W, H))
        f.write(b"".join(round(p * 65535).to_bytes(2, "big") for p in pixels))
    with open(os.path.join(here, "board.pbm"), "wb") as f:
        f.write(b"P4\n# calib-data/imageio/make_samples.py\n%d %d\n" % (W, H))
        for y in range(H):
            row = pixels[y * W:(y + 1) * W]
            for x0 in range(0, W, 8):
                byte = 0
                for k, p in enumerate(row[x0:x0 + 8]):
                    if p < 0.5:
                        byte |= 0x80 >> k
                f.write(bytes([byte]))


if __name__ == "__main__":
    main()
