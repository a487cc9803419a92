#!/usr/bin/env python3
"""Writes a track of N control points for the scale measurements (scripts/scale.sh).

    scripts/make_large_track.py N sp|json OUT

The points lie on a slowly rising helix of radius 100 (about 50 points a turn), six decimals
each, so that no two points repeat (repeats would add a warning per point) and the files look
like the course's: "N" then "x y z" lines for .sp, the layout to_json writes for .json (one
point a line). Never commit the output: 10 million points are 400 to 500 MB.
"""
import math
import sys


def main() -> int:
    if len(sys.argv) != 4 or sys.argv[2] not in ("sp", "json"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    count, kind, out = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    if count < 1:
        print("make_large_track: N must be at least 1", file=sys.stderr)
        return 2
    step = 2.0 * math.pi / 50.0
    with open(out, "w", encoding="ascii", newline="\n") as f:
        if kind == "sp":
            f.write(f"{count} 0\n")
            line = "{:.6f} {:.6f} {:.6f}\n"
        else:
            f.write('{\n  "format": "vkspline-track",\n  "version": 1,\n  "name": "large",\n'
                    '  "up": "z",\n  "curves": [\n    {\n      "name": "large",\n'
                    '      "basis": "catmull-rom",\n      "points": [\n')
            line = "        [{:.6f}, {:.6f}, {:.6f}],\n"
        block = 100_000
        for start in range(0, count, block):
            rows = []
            for i in range(start, min(start + block, count)):
                t = i * step
                rows.append(line.format(100.0 * math.cos(t), 100.0 * math.sin(t), 0.001 * i))
            text = "".join(rows)
            if kind == "json" and start + block >= count:
                text = text[:-2] + "\n"  # no comma after the last point
            f.write(text)
        if kind == "json":
            f.write("      ]\n    }\n  ]\n}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
