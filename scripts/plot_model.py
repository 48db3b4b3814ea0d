#!/usr/bin/env python3
"""Plots any nullspace model (potential or policy) over a slice of its states.

    python3 scripts/plot_model.py MODEL.json [DATA.csv] [--out FIGURE.png]
        [--dims 1,2] [--at X1,X2,...] [--units rad] [--grid 25] [--dpi 110]

The C++ side computes every value (`nullspace predict` on a grid); this
script only draws. The slice spans x_i and x_j (--dims, default 1,2) over the
range of DATA's states (or [-1, 1] without DATA), the other coordinates held
at --at (default: DATA's mean, else 0). It draws

    potential models   phi on the slice as filled contours with a colour bar,
                       and the policy a = grad phi as arrows
    policy models      the policy's arrows on the slice
    with DATA          DATA's states (dots); where DATA has a1..aD (the true
                       policy, `nullspace generate`), the true a at those
                       states in black under the learnt a in red, both
                       projected on the slice

Axes are labelled x_i [units] (--units, e.g. rad for joint angles). Writes
FIGURE.png (default MODEL.png beside the model). Needs numpy and matplotlib
(Debian: python3-numpy python3-matplotlib); the `nullspace` binary is
build/nullspace or $NULLSPACE.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot import read_csv  # noqa: E402  (scripts/plot.py)

TRUE_COLOUR = "black"
LEARNT_COLOUR = "tab:red"
FIELD_COLOUR = "tab:blue"
FONT_SIZE = 12


def write_csv(path, columns):
    names = list(columns)
    table = np.column_stack([columns[n] for n in names])
    np.savetxt(path, table, delimiter=",", header=",".join(names),
               comments="", fmt="%.17g")


def nullspace_binary():
    if os.environ.get("NULLSPACE"):
        return os.environ["NULLSPACE"]
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(here, "..", "build", "nullspace")


def predict(model, states):
    """`nullspace predict` at the rows of `states` (N x D)."""
    with tempfile.TemporaryDirectory() as folder:
        points = os.path.join(folder, "points.csv")
        out = os.path.join(folder, "predicted.csv")
        write_csv(points, {"x%d" % (d + 1): states[:, d]
                           for d in range(states.shape[1])})
        result = subprocess.run(
            [nullspace_binary(), "predict", "--model", model, "--input",
             points, "--output", out], capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit(result.stderr.strip() or "nullspace predict failed")
        return read_csv(out)


def model_dim(model):
    with open(model) as f:
        data = json.load(f)
    centres = np.asarray(data["model"]["centres"], dtype=float)
    return centres.shape[1] if centres.ndim == 2 else 1


def axis_label(index, units):
    return "$x_{%d}$" % index + (" [%s]" % units if units else "")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("model", help="model file (nullspace solve)")
    parser.add_argument("data", nargs="?", help="CSV whose states set the "
                        "range (and whose a1..aD are the true policy)")
    parser.add_argument("--out", help="PNG to write (default MODEL.png)")
    parser.add_argument("--dims", default="1,2", help="the two state "
                        "coordinates of the slice, 1-based (1,2)")
    parser.add_argument("--at", help="the other coordinates, D values")
    parser.add_argument("--units", default="", help="state units, e.g. rad")
    parser.add_argument("--grid", type=int, default=25)
    parser.add_argument("--dpi", type=int, default=110)
    args = parser.parse_args()
    plt.rcParams.update({"font.size": FONT_SIZE})

    dim = model_dim(args.model)
    data = read_csv(args.data) if args.data else None
    if data is not None and "x%d" % dim not in data:
        sys.exit("error: %s: has no x%d column (the model has D = %d)"
                 % (args.data, dim, dim))
    dims = [int(v) - 1 for v in args.dims.split(",")]
    if dim == 1:
        dims = [0, 0]
    if len(dims) != 2 or not all(0 <= d < dim for d in dims):
        sys.exit("error: --dims must name two coordinates in 1..%d" % dim)
    if data is not None:
        states = np.column_stack([data["x%d" % (d + 1)] for d in range(dim)])
        low, high = states.min(axis=0), states.max(axis=0)
        pad = 0.05 * np.maximum(high - low, 1e-9)
        low, high = low - pad, high + pad
        centre = states.mean(axis=0)
    else:
        states = None
        low, high, centre = -np.ones(dim), np.ones(dim), np.zeros(dim)
    if args.at:
        centre = np.array([float(v) for v in args.at.split(",")])
        if centre.size != dim:
            sys.exit("error: --at needs %d values" % dim)

    i, j = dims
    g1 = np.linspace(low[i], high[i], args.grid)
    g2 = np.linspace(low[j], high[j], args.grid) if dim > 1 else np.zeros(1)
    G1, G2 = np.meshgrid(g1, g2)
    grid = np.tile(centre, (G1.size, 1))
    grid[:, i] = G1.ravel()
    if dim > 1:
        grid[:, j] = G2.ravel()
    predicted = predict(args.model, grid)

    fig, ax = plt.subplots(figsize=(7.5, 6.0))
    is_potential = "phi" in predicted
    if is_potential and dim > 1:
        phi = predicted["phi"].reshape(G1.shape)
        filled = ax.contourf(G1, G2, phi, levels=20, cmap="viridis")
        bar = fig.colorbar(filled, ax=ax)
        bar.set_label("learnt potential $\\hat\\phi$")
    if dim > 1:
        stride = max(1, args.grid // 12)
        sub = (slice(None, None, stride), slice(None, None, stride))
        a1 = predicted["a%d" % (i + 1)].reshape(G1.shape)
        a2 = predicted["a%d" % (j + 1)].reshape(G1.shape)
        ax.quiver(G1[sub], G2[sub], a1[sub], a2[sub],
                  color="white" if is_potential else FIELD_COLOUR,
                  alpha=0.6, width=0.004, zorder=3,
                  label="learnt policy on the slice")
    else:
        ax.plot(g1, predicted["a1"], color=LEARNT_COLOUR, lw=2,
                label="learnt policy $\\hat a$")
        if is_potential:
            ax.plot(g1, predicted["phi"], color="tab:blue", lw=2,
                    label="learnt potential $\\hat\\phi$")

    if states is not None and dim > 1:
        ax.scatter(states[:, i], states[:, j], s=6, color="0.35", alpha=0.5,
                   zorder=2, label="data states")
        if "a%d" % dim in data:
            # The true a (black, wide) under the learnt a (red, narrow) at
            # up to 150 of the data's states, on one scale.
            pick = np.linspace(0, len(states) - 1,
                               min(150, len(states))).astype(int)
            truth = np.column_stack([data["a%d" % (d + 1)] for d in range(dim)])
            learnt = predict(args.model, states[pick])
            la = np.column_stack([learnt["a%d" % (d + 1)] for d in range(dim)])
            scale = np.abs(truth[pick][:, [i, j]]).max() * 12.0 or 1.0
            ax.quiver(states[pick, i], states[pick, j], truth[pick, i],
                      truth[pick, j], color=TRUE_COLOUR, width=0.007,
                      scale=scale, zorder=4, label="true policy $a$ at the data")
            ax.quiver(states[pick, i], states[pick, j], la[:, i], la[:, j],
                      color=LEARNT_COLOUR, width=0.003, scale=scale,
                      zorder=5, label="learnt policy $\\hat a$ at the data")
    ax.set_xlabel(axis_label(i + 1, args.units))
    ax.set_ylabel(axis_label(j + 1, args.units) if dim > 1 else "value")
    others = [d for d in range(dim) if d not in (i, j)]
    title = "%s model, D = %d" % ("potential" if is_potential else "policy",
                                  dim)
    if others:
        title += ", slice at " + ", ".join(
            "$x_{%d}$ = %.3g" % (d + 1, centre[d]) for d in others)
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=FONT_SIZE - 2, framealpha=0.85)
    fig.tight_layout()
    out = args.out or os.path.splitext(args.model)[0] + ".png"
    fig.savefig(out, dpi=args.dpi)
    print("wrote " + out)


if __name__ == "__main__":
    main()
