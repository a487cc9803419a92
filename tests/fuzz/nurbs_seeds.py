#!/usr/bin/env python3
"""Writes the seeds of corpus/nurbs in nurbs_fuzz.cpp's encoding (run from tests/fuzz)."""
import math
import struct


def value(v):
    grid = v * 8 + 120
    if grid == int(grid) and 0 <= grid < 0xF0:
        return bytes([int(grid)])
    return b"\xf0" + struct.pack("<d", v)


def seed(degree, closed, form, points, weights=None, knots=()):
    forms = {"explicit": 0, "clamped": 1, "uniform": 2, "periodic": 3}
    flags = int(closed) | forms[form] << 1 | (8 if weights else 0)
    out = bytes([degree + 1, flags, len(points), len(knots)])
    for p in points:
        out += b"".join(value(c) for c in p)
    for w in weights or ():
        out += value(w)
    for u in knots:
        out += value(u)
    return out


square = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 1, 1)]
r = math.sqrt(0.5)
circle = [(1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0), (-1, 0, 0), (-1, -1, 0), (0, -1, 0),
          (1, -1, 0), (1, 0, 0)]
seeds = {
    "clamped_cubic": seed(3, False, "clamped", square),
    "uniform_quadratic": seed(2, False, "uniform", square),
    "periodic_cubic": seed(3, True, "periodic", square),
    "explicit_double_knot": seed(2, False, "explicit", square, knots=(0, 0, 0, 1, 1, 2, 2, 2)),
    "circle_weights": seed(2, False, "explicit", circle, [1, r, 1, r, 1, r, 1, r, 1],
                           (0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4)),
    "periodic_explicit": seed(3, True, "explicit", square[:4], [1, 2, 0.5, 1], (0, 1, 1.5, 3, 4)),
    "degree_7": seed(7, False, "clamped", square + square[::-1]),
    "linear": seed(1, False, "explicit", square[:2], knots=(0, 0, 1, 1)),
}
for name, data in seeds.items():
    with open(f"corpus/nurbs/{name}", "wb") as f:
        f.write(data)
