#!/usr/bin/env python3
"""Generates the bundled tracks in the native JSON format (see include/vkspline/core/track.hpp).

    python3 tracks/generate.py          # rewrites tracks/*.json beside this script

The showcase ride is built like a coaster designer's sketch: a turtle walks the plan view
(straights and arcs), each piece carrying a smooth height profile, with a vertical loop and a
helix as special pieces. The dense path is then resampled at equal arc length, because a
uniform Catmull-Rom spline moves at an even pace only when its points are evenly spaced.
Units are metres, z is up, the ground is z = 0.
"""

import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = 0.05  # dense sampling of the sketch (m)


def smootherstep(t):
    """0 -> 1 with zero slope and curvature at both ends, so height pieces join C2."""
    t = min(max(t, 0.0), 1.0)
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0)


class Turtle:
    def __init__(self, x, y, z, heading_deg):
        self.x, self.y, self.z = x, y, z
        self.heading = math.radians(heading_deg)
        self.path = [(x, y, z)]

    def _forward(self):
        return math.cos(self.heading), math.sin(self.heading)

    def _emit(self, x, y, z):
        self.x, self.y, self.z = x, y, z
        self.path.append((x, y, z))

    def straight(self, length, z_end=None):
        z0 = self.z
        z1 = z0 if z_end is None else z_end
        fx, fy = self._forward()
        x0, y0 = self.x, self.y
        n = max(1, int(math.ceil(length / STEP)))
        for i in range(1, n + 1):
            t = i / n
            self._emit(x0 + fx * length * t, y0 + fy * length * t, z0 + (z1 - z0) * smootherstep(t))

    def arc(self, radius, angle_deg, z_end=None):
        """Turns left for a positive angle, right for a negative one."""
        z0 = self.z
        z1 = z0 if z_end is None else z_end
        side = 1.0 if angle_deg > 0 else -1.0
        fx, fy = self._forward()
        cx, cy = self.x - side * fy * radius, self.y + side * fx * radius
        start = math.atan2(self.y - cy, self.x - cx)
        sweep = math.radians(angle_deg)
        h0 = self.heading
        n = max(1, int(math.ceil(abs(sweep) * radius / STEP)))
        for i in range(1, n + 1):
            t = i / n
            a = start + sweep * t
            self._emit(cx + radius * math.cos(a), cy + radius * math.sin(a),
                       z0 + (z1 - z0) * smootherstep(t))
        self.heading = h0 + sweep

    def loop(self, half_length, half_height, shift):
        """A vertical loop in the plane of travel, taller than long like a clothoid loop,
        drifting `shift` metres to the left so that its exit passes beside its entry."""
        fx, fy = self._forward()
        lx, ly = -fy, fx
        x0, y0, z0 = self.x, self.y, self.z
        n = int(math.ceil(2.0 * math.pi * max(half_length, half_height) / STEP))
        for i in range(1, n + 1):
            t = i / n
            a = 2.0 * math.pi * t
            along = half_length * math.sin(a)
            side = shift * smootherstep(t)
            self._emit(x0 + fx * along + lx * side, y0 + fy * along + ly * side,
                       z0 + half_height * (1.0 - math.cos(a)))


def resample(path, spacing):
    """Points at equal arc length along a closed dense path (its last point is its first)."""
    lengths = [0.0]
    for a, b in zip(path, path[1:]):
        lengths.append(lengths[-1] + math.dist(a, b))
    total = lengths[-1]
    count = max(4, round(total / spacing))
    out, j = [], 0
    for i in range(count):
        s = total * i / count
        while lengths[j + 1] < s:
            j += 1
        t = (s - lengths[j]) / (lengths[j + 1] - lengths[j])
        a, b = path[j], path[j + 1]
        out.append(tuple(round(a[k] + (b[k] - a[k]) * t, 3) for k in range(3)))
    return out, total


def showcase():
    station_z = 3.0
    t = Turtle(0.0, 0.0, station_z, 0.0)
    # Outbound along +x: station, lift hill, first drop, vertical loop.
    t.straight(20.0)                    # station
    t.straight(5.0)
    t.straight(60.0, z_end=36.0)        # lift hill, up to 45 degrees
    t.straight(32.0, z_end=2.0)         # the big drop, about 63 degrees at its steepest
    t.straight(8.0)                     # pull-out
    t.loop(10.0, 12.0, 4.0)             # 24 m tall, exits 4 m to the left
    t.straight(8.0)
    # A climbing 180-degree left turn (the banked turn) onto the return line.
    t.arc(20.0, 180.0, z_end=14.0)
    # Camel-back hills, each smaller than the last.
    t.straight(22.0, z_end=5.0)
    t.straight(26.0, z_end=16.0)
    t.straight(26.0, z_end=5.0)
    t.straight(22.0, z_end=13.0)
    t.straight(22.0, z_end=5.0)
    t.straight(20.0, z_end=12.0)
    # A descending helix: one full right turn outside the circuit, 9 m between its levels.
    t.arc(13.0, -360.0, z_end=3.0)
    # Brake run, then the final left turn back to the station line.
    final_straight = 20.0
    t.straight(t.x + final_straight)
    t.arc(t.y / 2.0, 180.0, z_end=station_z)
    t.straight(-t.x)
    assert math.dist(t.path[-1], t.path[0]) < 1e-9, t.path[-1]
    points, total = resample(t.path, 5.0)
    return points, total


def bezier_s():
    # Two cubic segments making an S; points 3, 4, 5 are collinear so the join is C1.
    return [(0, 0, 0), (1, 2, 0), (3, 2, 0.5), (4, 0, 1), (5, -2, 1.5), (7, -2, 2), (8, 0, 2)]


def hermite_wave():
    # Position, tangent pairs: a wave that rises and falls along x.
    return [(0, 0, 0), (3, 0, 3), (3, 0, 2), (3, 0, -3), (6, 0, 0), (3, 0, 3), (9, 0, 2), (3, 0, 0)]


def natural_closed():
    # Six points on a ring that rises and falls: a closed natural cubic is C2 all round.
    points = []
    for i in range(6):
        a = 2.0 * math.pi * i / 6
        points.append((round(4.0 * math.cos(a), 3), round(4.0 * math.sin(a), 3),
                       1.0 if i % 2 == 0 else 0.0))
    return points


def nurbs_circle_9():
    """The standard exact circle (The NURBS Book, chapter 7): degree 2, nine points on the square
    around the unit circle, four quarter arcs with corner weights cos 45 = sqrt(2)/2."""
    c = math.sqrt(0.5)
    points = [(1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0), (-1, 0, 0), (-1, -1, 0), (0, -1, 0),
              (1, -1, 0), (1, 0, 0)]
    weights = [1, c, 1, c, 1, c, 1, c, 1]
    knots = [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1]
    return points, weights, knots


def nurbs_circle_7():
    """The exact circle on the circumscribed triangle (The NURBS Book, chapter 7): degree 2, three
    120-degree arcs with corner weights cos 60 = 1/2."""
    r3 = math.sqrt(3.0)
    points = [(1, 0, 0), (1, r3, 0), (-0.5, r3 / 2, 0), (-2, 0, 0), (-0.5, -r3 / 2, 0),
              (1, -r3, 0), (1, 0, 0)]
    weights = [1, 0.5, 1, 0.5, 1, 0.5, 1]
    knots = [0, 0, 0, 1 / 3, 1 / 3, 2 / 3, 2 / 3, 1, 1, 1]
    return points, weights, knots


def uneven_zigzag():
    """Points with very uneven spacing: pairs 0.1 apart between jumps of 3. The uniform
    Catmull-Rom curve overshoots into loops at the close pairs; the centripetal one (alpha 1/2)
    does not (Yuksel, Schaefer and Keyser 2011)."""
    return [(0, 0, 0), (1, 2, 0), (1.1, 2.05, 0), (3, 0, 0), (5, 2, 0), (5.1, 2.05, 0), (7, 0, 0),
            (8, 1, 0)]


def number(v):
    """Integral values as 1.0 like the engine's writer; repr is the shortest round-trip form."""
    return repr(float(v))


def write(filename, name, curves):
    lines = ['{', '  "format": "vkspline-track",', '  "version": 1,',
             '  "name": %s,' % json.dumps(name), '  "up": "z",', '  "curves": [']
    for i, c in enumerate(curves):
        lines.append('    {')
        lines.append('      "name": %s,' % json.dumps(c["name"]))
        lines.append('      "basis": %s,' % json.dumps(c["basis"]))
        if c["basis"] == "catmull-rom":
            lines.append('      "tension": %s,' % number(c.get("tension", 0.5)))
            if "alpha" in c:
                lines.append('      "alpha": %s,' % number(c["alpha"]))
        lines.append('      "closed": %s,' % ("true" if c["closed"] else "false"))
        if "degree" in c:
            lines.append('      "degree": %d,' % c["degree"])
        if "knots" in c:
            lines.append('      "knots": [%s],' % ", ".join(number(k) for k in c["knots"]))
        if "weights" in c:
            lines.append('      "weights": [%s],' % ", ".join(number(w) for w in c["weights"]))
        lines.append('      "points": [')
        pts = c["points"]
        for k, p in enumerate(pts):
            sep = "," if k + 1 < len(pts) else ""
            lines.append('        [%s, %s, %s]%s' % (number(p[0]), number(p[1]), number(p[2]), sep))
        lines.append('      ]')
        lines.append('    }' + ("," if i + 1 < len(curves) else ""))
    lines += ['  ]', '}']
    with open(os.path.join(HERE, filename), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def main():
    points, total = showcase()
    for a, b in zip(points, points[1:] + points[:1]):
        assert a != b, "consecutive duplicate points"
    write("showcase.json", "showcase",
          [{"name": "showcase ride", "basis": "catmull-rom", "closed": True, "points": points}])
    write("bezier_s.json", "bezier s-curve",
          [{"name": "s-curve", "basis": "bezier", "closed": False, "points": bezier_s()}])
    write("hermite_wave.json", "hermite wave",
          [{"name": "wave", "basis": "hermite", "closed": False, "points": hermite_wave()}])
    write("natural_closed.json", "natural closed ring",
          [{"name": "ring", "basis": "natural", "closed": True, "points": natural_closed()}])
    for filename, name, (circle, weights, knots) in (
            ("nurbs_circle.json", "nurbs circle", nurbs_circle_9()),
            ("nurbs_circle_7.json", "nurbs circle, 7 points", nurbs_circle_7())):
        write(filename, name, [{"name": "unit circle", "basis": "nurbs", "closed": False,
                                "degree": 2, "knots": knots, "weights": weights,
                                "points": circle}])
    write("centripetal_zigzag.json", "catmull-rom parameterizations on uneven points",
          [{"name": "uniform", "basis": "catmull-rom", "closed": False, "points": uneven_zigzag()},
           {"name": "centripetal", "basis": "catmull-rom", "closed": False, "alpha": 0.5,
            "points": uneven_zigzag()},
           {"name": "chordal", "basis": "catmull-rom", "closed": False, "alpha": 1.0,
            "points": uneven_zigzag()}])
    xs, ys, zs = zip(*points)
    print("showcase: %d points, %.0f m long, x %.0f..%.0f, y %.0f..%.0f, z %.0f..%.0f"
          % (len(points), total, min(xs), max(xs), min(ys), max(ys), min(zs), max(zs)))


if __name__ == "__main__":
    main()
