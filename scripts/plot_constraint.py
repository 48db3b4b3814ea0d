#!/usr/bin/env python3
"""A learnt constraint against the truth, as an SVG (no plotting library).

    python3 scripts/plot_constraint.py DATA.csv PREDICTED.csv OUT.svg

DATA.csv: a generated data set with x1, x2 and the true N columns (e.g.
`nullspace generate parabola`); PREDICTED.csv: `nullspace predict` of a
constraint model at the same states (x, N, A columns). D = 2 only. Draws
the states, the true constraint normal (black) and the learnt row A(x)
(red) at every `--every`-th sample: where they coincide only red shows.
The C++ side computes every number; this script only draws.
"""
import argparse
import csv
import math


def read(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(rows)
    return [{k: float(v) for k, v in row.items()} for row in reader]


def normal_of(n11, n12, n22):
    """The unit row spanning I − N for a rank-1 constraint in 2-D."""
    a11, a12, a22 = 1 - n11, -n12, 1 - n22
    if a11 >= a22:
        v = (a11, a12)
    else:
        v = (a12, a22)
    length = math.hypot(*v) or 1.0
    return v[0] / length, v[1] / length


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("data")
    parser.add_argument("predicted")
    parser.add_argument("out")
    parser.add_argument("--every", type=int, default=10)
    args = parser.parse_args()
    data, predicted = read(args.data), read(args.predicted)
    xs = [r["x1"] for r in data]
    ys = [r["x2"] for r in data]
    x0, x1 = min(xs) - 0.3, max(xs) + 0.3
    y0, y1 = min(ys) - 0.3, max(ys) + 0.3
    size = 600
    scale = size / max(x1 - x0, y1 - y0)

    def px(x, y):
        return (x - x0) * scale, size - (y - y0) * scale

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" '
             f'height="{size + 30}" viewBox="0 0 {size} {size + 30}">',
             '<rect width="100%" height="100%" fill="white"/>']
    for r in data:
        cx, cy = px(r["x1"], r["x2"])
        parts.append(f'<circle cx="{cx:.1f}" cy="{cy:.1f}" r="1.2" fill="#999"/>')
    length = 0.15
    for i in range(0, len(data), args.every):
        r, p = data[i], predicted[i]
        for (nx, ny), colour, width in (
                (normal_of(r["N1_1"], r["N1_2"], r["N2_2"]), "black", 3),
                ((p["A1_1"], p["A1_2"]), "red", 1.5)):
            sx, sy = px(r["x1"] - length * nx, r["x2"] - length * ny)
            ex, ey = px(r["x1"] + length * nx, r["x2"] + length * ny)
            parts.append(f'<line x1="{sx:.1f}" y1="{sy:.1f}" x2="{ex:.1f}" '
                         f'y2="{ey:.1f}" stroke="{colour}" '
                         f'stroke-width="{width}"/>')
    parts.append(f'<text x="10" y="{size + 20}" font-family="sans-serif" '
                 'font-size="14">constraint rows: true (black), learnt '
                 '(red); grey: training states</text>')
    parts.append("</svg>")
    with open(args.out, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
