#!/usr/bin/env python3
"""Checks render_curve's PNG against the CPU reference of the curve it drew.

  check_render.py IMAGE.png REFERENCE.csv

REFERENCE.csv: `vkspline sample TRACK --backend cpu -n 64` (the first curve is the one drawn).
The view is render_curve's documented one (examples/render_curve/main.cpp): the x-y box of
these rows, centred, scaled to 90% of the image, y up. Passes when
  - the image has curve pixels (anything not the clear colour),
  - every reference row (of the open curve: between them, the chord is at most a pixel or two)
    has a curve pixel within 1.5 px of where it projects, and
  - every curve pixel lies within 2 px of the reference polyline (nothing drawn elsewhere).
Prints the worst distances; exits 1 on a failure.
"""
import csv
import math
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        (length,) = struct.unpack(">I", data[at:at + 4])
        kind = data[at + 4:at + 8]
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            if (depth, color) != (8, 6):
                sys.exit(f"{path}: expected 8-bit RGBA")
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    stride = width * 4 + 1
    rows = []
    for y in range(height):
        if raw[y * stride] != 0:
            sys.exit(f"{path}: unexpected PNG filter")
        rows.append(raw[y * stride + 1:(y + 1) * stride])
    return width, height, rows


def main():
    image, reference = sys.argv[1], sys.argv[2]
    width, height, rows = read_png(image)
    points = []
    with open(reference) as f:
        for row in csv.DictReader(f):
            if row["curve"] == "0":
                points.append((float(row["x"]), float(row["y"])))
    if len(points) < 2:
        sys.exit(f"{reference}: no rows of curve 0")
    lo_x, hi_x = min(p[0] for p in points), max(p[0] for p in points)
    lo_y, hi_y = min(p[1] for p in points), max(p[1] for p in points)
    s = 0.9 * min(width / max(hi_x - lo_x, 1e-12), height / max(hi_y - lo_y, 1e-12))
    cx, cy = 0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y)
    projected = [(width / 2 + s * (x - cx), height / 2 - s * (y - cy)) for x, y in points]

    background = rows[0][0:4]
    drawn = [(x + 0.5, y + 0.5) for y in range(height) for x in range(width)
             if rows[y][4 * x:4 * x + 4] != background]
    print(f"{image}: {width}x{height}, {len(drawn)} curve pixels, {len(points)} reference rows")
    if not drawn:
        print("FAIL: nothing drawn")
        return 1

    # Every reference row has a drawn pixel near it.
    grid = {}
    for px, py in drawn:
        grid.setdefault((int(px) // 4, int(py) // 4), []).append((px, py))

    def nearest_drawn(x, y):
        best = math.inf
        for gx in range(int(x) // 4 - 1, int(x) // 4 + 2):
            for gy in range(int(y) // 4 - 1, int(y) // 4 + 2):
                for px, py in grid.get((gx, gy), ()):
                    best = min(best, math.hypot(px - x, py - y))
        return best

    worst_row = max(nearest_drawn(x, y) for x, y in projected)

    # Every drawn pixel is near the reference polyline.
    def distance_to_segment(p, a, b):
        ax, ay = a
        bx, by = b
        dx, dy = bx - ax, by - ay
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
        return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)

    chords = {}
    for a, b in zip(projected, projected[1:]):
        for gx in range(int(min(a[0], b[0])) // 4 - 1, int(max(a[0], b[0])) // 4 + 2):
            for gy in range(int(min(a[1], b[1])) // 4 - 1, int(max(a[1], b[1])) // 4 + 2):
                chords.setdefault((gx, gy), []).append((a, b))
    worst_pixel = 0.0
    for p in drawn:
        near = chords.get((int(p[0]) // 4, int(p[1]) // 4), [])
        d = min((distance_to_segment(p, a, b) for a, b in near), default=math.inf)
        worst_pixel = max(worst_pixel, d)
    print(f"worst reference row to a drawn pixel: {worst_row:.2f} px (allowed 1.5)")
    print(f"worst drawn pixel to the reference: {worst_pixel:.2f} px (allowed 2)")
    ok = worst_row <= 1.5 and worst_pixel <= 2.0
    print("OK" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
