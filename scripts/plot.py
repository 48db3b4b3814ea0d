#!/usr/bin/env python3
"""Plots of a nullspace experiment (the seed paper's Figure 3 and the errors).

    python3 scripts/plot.py EXPERIMENT_DIR [--out FIGURE_DIR] [--dpi 90]

EXPERIMENT_DIR holds one folder per potential (quadratic/, sinusoidal/), as
written by scripts/seed_experiment.sh, each with

    train.csv            training data (nullspace generate): traj, x, N, phi
    train_predicted.csv  the learnt model at the training states (predict)
    evaluate.txt         `nullspace evaluate` output (name value lines)
    simulate.txt         `nullspace simulate` output (name value lines)
    sim/grid.csv         phi and a of the true and learnt policy on a grid
    sim/rmrc.csv         arm replays in velocity control (policy 0 true, 1 learnt)
    sim/force.csv        arm replays in force control

The C++ side computes every number; this script only draws. It writes into
FIGURE_DIR (default EXPERIMENT_DIR/figures):

    potential_NAME.png   Fig. 3 left: true and learnt potential over (q1, q2)
                         (colour bar: the true potential)
                         with the training trajectories, and phi along them
    policy_NAME.png      Fig. 3 middle: true (black) and learnt (red) policy
                         under the hand constraint, N a over (q1, q2)
    timelapse_NAME.png   Fig. 3 right: the arm tracking a line with the true
                         and the learnt null-space policy (RMRC, force control)
    errors.png           evaluate metrics and simulate joint differences
    figure3.png          all of Fig. 3 in one image (rows: potentials)

Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TRUE_COLOUR = "black"
LEARNT_COLOUR = "tab:red"
PHI_TRUE_COLOUR = "tab:blue"
PHI_LEARNT_COLOUR = "tab:cyan"
CONSTRAINT_COLOURS = {
    "hand": "tab:purple",
    "wrist": "tab:orange",
    "elbow": "tab:green",
    "none": "tab:gray",
}


def read_csv(path):
    """A CSV with a header line (after '#' comments) as a dict of columns."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return {name: values[:, i] for i, name in enumerate(names)}


def read_metrics(path):
    """`name value` lines (comments '#' skipped) as a dict of floats."""
    metrics = {}
    if not os.path.exists(path):
        return metrics
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) == 2 and not line.startswith("#"):
                try:
                    metrics[parts[0]] = float(parts[1])
                except ValueError:
                    pass
    return metrics


def grid_shape(grid):
    """The grid's q1 and q2 axes and the reshaping of its columns."""
    q1 = np.unique(grid["q1"])
    q2 = np.unique(grid["q2"])

    def shaped(name):
        return grid[name].reshape(len(q1), len(q2)).T  # rows: q2, cols: q1

    return q1, q2, shaped


def constraint_of(data, rows):
    """Names the seed experiment's constraint from N of the first row
    (3-link arm): trace 3 none, elbow leaves q1 fixed (N11 = 0), wrist
    leaves q3 free (N33 = 1), else hand."""
    if "N1_1" not in data:
        return None
    n = rows[0]
    trace = data["N1_1"][n] + data["N2_2"][n] + data["N3_3"][n]
    if trace > 2.5:
        return "none"
    if abs(data["N1_1"][n]) < 1e-9 and trace > 1.5:
        return "elbow"
    if abs(data["N3_3"][n] - 1.0) < 1e-9:
        return "wrist"
    return "hand"


def trajectories(data):
    """Row indices of each trajectory, in file order."""
    if "traj" not in data:
        return [np.arange(len(data["x1"]))]
    ids = data["traj"]
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    ends = np.r_[starts[1:], len(ids)]
    return [np.arange(s, e) for s, e in zip(starts, ends)]


def add_colour_bar(ax, filled, label="true φ"):
    """A colour bar for the filled contours of a potential map."""
    bar = ax.figure.colorbar(filled, ax=ax, fraction=0.046, pad=0.04,
                             format="%.2g")
    bar.set_label(label)
    return bar


def draw_potential_contours(ax, grid, train, title):
    q1, q2, shaped = grid_shape(grid)
    phi_true = shaped("phi_true")
    phi_learnt = shaped("phi_learnt")
    # The learnt potential is known up to a constant: align it.
    phi_learnt = phi_learnt + np.mean(phi_true - phi_learnt)
    levels = np.linspace(phi_true.min(), phi_true.max(), 12)
    filled = ax.contourf(q1, q2, phi_true, levels=levels, cmap="Blues",
                         alpha=0.5)
    ax.contour(q1, q2, phi_true, levels=levels, colors=PHI_TRUE_COLOUR,
               linewidths=0.8)
    if np.ptp(phi_learnt) > 0:  # policy models have no potential (all 0)
        ax.contour(q1, q2, phi_learnt, levels=levels,
                   colors=PHI_LEARNT_COLOUR, linewidths=1.2,
                   linestyles="dashed")
    seen = set()
    if train is not None:
        for rows in trajectories(train):
            kind = constraint_of(train, rows) or "none"
            label = kind if kind not in seen else None
            seen.add(kind)
            ax.plot(train["x1"][rows], train["x2"][rows], "-",
                    color=CONSTRAINT_COLOURS.get(kind, "gray"), lw=0.9,
                    alpha=0.9, label=label)
            ax.plot(train["x1"][rows[0]], train["x2"][rows[0]], ".",
                    color=CONSTRAINT_COLOURS.get(kind, "gray"), ms=3)
    ax.set_xlim(q1[0], q1[-1])
    ax.set_ylim(q2[0], q2[-1])
    ax.set_xlabel("q1 (rad)")
    ax.set_ylabel("q2 (rad)")
    ax.set_title(title, fontsize=12)
    ax.plot([], [], "-", color=PHI_TRUE_COLOUR, lw=0.8, label="true φ")
    ax.plot([], [], "--", color=PHI_LEARNT_COLOUR, lw=1.2, label="learnt φ")
    ax.legend(fontsize=9, loc="lower left", ncol=2, framealpha=0.8)
    add_colour_bar(ax, filled)
    return filled


def draw_phi_along_trajectories(ax, train, predicted, count=8):
    """True (blue) and learnt (cyan) φ along the first trajectories, the
    learnt one shifted by one constant (the best offset over all samples)."""
    if train is None or predicted is None or "phi" not in train or \
            "phi" not in predicted or np.ptp(predicted["phi"]) == 0:
        ax.text(0.5, 0.5, "no potential (true or learnt) to compare",
                ha="center", transform=ax.transAxes)
        return
    offset = np.mean(train["phi"] - predicted["phi"])
    x = 0
    for i, rows in enumerate(trajectories(train)[:count]):
        steps = np.arange(len(rows)) + x
        ax.plot(steps, train["phi"][rows], "-", color=PHI_TRUE_COLOUR, lw=2,
                label="true" if i == 0 else None)
        ax.plot(steps, predicted["phi"][rows] + offset, "--",
                color=PHI_LEARNT_COLOUR, lw=1.5,
                label="learnt" if i == 0 else None)
        kind = constraint_of(train, rows)
        if kind:
            ax.text(steps[len(steps) // 2], train["phi"][rows].max(), kind,
                    fontsize=9, ha="center", va="bottom")
        x += len(rows) + 5
    ax.set_xlabel("sample along trajectories")
    ax.set_ylabel("φ")
    ax.set_title("φ along training trajectories", fontsize=12)
    ax.legend(fontsize=10)


def draw_policy(ax, grid, title, stride=None):
    q1, q2, shaped = grid_shape(grid)
    stride = stride or max(1, len(q1) // 11)
    sub = (slice(None, None, stride), slice(None, None, stride))
    Q1, Q2 = np.meshgrid(q1, q2)
    ax.contour(q1, q2, shaped("phi_true"), levels=10, colors="0.8",
               linewidths=0.6)
    true_u, true_v = shaped("na_true1")[sub], shaped("na_true2")[sub]
    learnt_u, learnt_v = shaped("na_learnt1")[sub], shaped("na_learnt2")[sub]
    # One scale for both fields: the longest true arrow spans 0.9 cells.
    spacing = (q1[-1] - q1[0]) / max(1, len(q1) - 1) * stride
    longest = max(np.hypot(true_u, true_v).max(), 1e-12)
    scale = longest / (0.9 * spacing)
    # The learnt arrows, narrower, on top of the wide true ones: where they
    # agree the red line runs inside the black arrow.
    ax.quiver(Q1[sub], Q2[sub], true_u, true_v, color=TRUE_COLOUR,
              angles="xy", scale_units="xy", scale=scale, width=0.009,
              zorder=3)
    ax.quiver(Q1[sub], Q2[sub], learnt_u, learnt_v, color=LEARNT_COLOUR,
              angles="xy", scale_units="xy", scale=scale, width=0.0035,
              zorder=4)
    ax.set_xlim(q1[0], q1[-1])
    ax.set_ylim(q2[0], q2[-1])
    ax.set_xlabel("q1 (rad)")
    ax.set_ylabel("q2 (rad)")
    ax.set_title(title, fontsize=12)
    ax.plot([], [], "-", color=TRUE_COLOUR, label="true N a")
    ax.plot([], [], "-", color=LEARNT_COLOUR, label="learnt N a")
    ax.legend(fontsize=9, loc="lower left", framealpha=0.8)


def draw_arm(ax, replay, which, colour, frames=9, label=None):
    rows = np.flatnonzero(replay["policy"] == which)
    links = sum(1 for k in replay if k.startswith("px")) - 1
    picks = rows[np.linspace(0, len(rows) - 1, frames).round().astype(int)]
    for i, r in enumerate(picks):
        xs = [replay["px%d" % j][r] for j in range(links + 1)]
        ys = [replay["py%d" % j][r] for j in range(links + 1)]
        alpha = 0.25 + 0.75 * i / max(1, frames - 1)
        ax.plot(xs, ys, "-o", color=colour, alpha=alpha, lw=1.6, ms=2.5,
                label=label if i == frames - 1 else None)
    ax.plot(replay["target_x"][rows], replay["target_y"][rows], "-",
            color="tab:green", lw=1.0)
    ax.plot(replay["px%d" % links][rows], replay["py%d" % links][rows], ":",
            color=colour, lw=1.0)
    ax.plot([0], [0], "ks", ms=5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def timelapse_limits(replays):
    xs, ys = [0.0], [0.0]
    for replay in replays:
        for k, v in replay.items():
            if k.startswith("px"):
                xs.extend([v.min(), v.max()])
            if k.startswith("py"):
                ys.extend([v.min(), v.max()])
    pad = 0.15
    return (min(xs) - pad, max(xs) + pad), (min(ys) - pad, max(ys) + pad)


def figure_potential(folder, name, out, dpi):
    grid = read_csv(os.path.join(folder, "sim", "grid.csv"))
    train = maybe_csv(os.path.join(folder, "train.csv"))
    predicted = maybe_csv(os.path.join(folder, "train_predicted.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    q3 = grid["q3"][0]
    draw_potential_contours(
        axes[0], grid, train,
        "%s potential over (q1, q2), q3 = %.2f;\ntraining trajectories "
        "(projected) by constraint" % (name, q3))
    draw_phi_along_trajectories(axes[1], train, predicted)
    fig.tight_layout()
    save(fig, os.path.join(out, "potential_%s.png" % name), dpi)


def figure_policy(folder, name, out, dpi):
    grid = read_csv(os.path.join(folder, "sim", "grid.csv"))
    fig, ax = plt.subplots(figsize=(5, 4.5))
    draw_policy(ax, grid, "%s: policy under the hand constraint,\n(N a)1,2 "
                "over (q1, q2), q3 = %.2f" % (name, grid["q3"][0]))
    fig.tight_layout()
    save(fig, os.path.join(out, "policy_%s.png" % name), dpi)


def figure_timelapse(folder, name, out, dpi):
    tasks = [t for t in ("rmrc", "force")
             if os.path.exists(os.path.join(folder, "sim", t + ".csv"))]
    replays = [read_csv(os.path.join(folder, "sim", t + ".csv")) for t in tasks]
    metrics = read_metrics(os.path.join(folder, "simulate.txt"))
    xlim, ylim = timelapse_limits(replays)
    fig, axes = plt.subplots(len(tasks), 3, figsize=(13, 4.4 * len(tasks)),
                             squeeze=False)
    for row, (task, replay) in enumerate(zip(tasks, replays)):
        for col, (which, colour, who) in enumerate(
                [(0, TRUE_COLOUR, "true"), (1, LEARNT_COLOUR, "learnt"),
                 (2, "0.55", "none")]):
            ax = axes[row][col]
            draw_arm(ax, replay, which, colour)
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            ax.set_aspect("equal")
            task_name = {"rmrc": "RMRC", "force": "force control"}[task]
            if who == "none":
                effect = metrics.get(task + "_policy_effect_max")
                ax.set_title("%s, no null-space policy (a = 0)\nmax |q − q_true|"
                             " %s" % (task_name, "%.2f rad" % effect
                                      if effect is not None else "?"),
                             fontsize=12)
                continue
            error = metrics.get("%s_max_task_error_%s" % (task, who))
            ax.set_title("%s, %s policy\nmax hand error %s" % (
                task_name, who,
                "%.1e m" % error if error is not None else "?"), fontsize=12)
        diff = metrics.get(task + "_max_joint_difference")
        if diff is not None:
            axes[row][1].text(0.02, 0.02, "max |Δq| = %.1e rad" % diff,
                              transform=axes[row][1].transAxes, fontsize=10)
    fig.suptitle("%s potential: hand tracking a line (green)" % name,
                 fontsize=13)
    fig.tight_layout()
    save(fig, os.path.join(out, "timelapse_%s.png" % name), dpi)


def figure_errors(root, names, out, dpi):
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    metric_names = ["nUPE", "nCPE", "potential_error"]
    width = 0.8 / max(1, len(names))
    largest = 0.0
    for i, name in enumerate(names):
        m = read_metrics(os.path.join(root, name, "evaluate.txt"))
        values = [m.get(k, np.nan) for k in metric_names]
        bars = axes[0].bar(np.arange(3) + i * width, values, width, label=name)
        largest = max([largest] + [v for v in values if np.isfinite(v)])
        for bar, v in zip(bars, values):
            if np.isfinite(v):
                axes[0].text(bar.get_x() + bar.get_width() / 2, v, "%.1e" % v,
                             ha="center", va="bottom", fontsize=9)
    axes[0].set_xticks(np.arange(3) + 0.4 - width / 2)
    axes[0].set_xticklabels(metric_names)
    axes[0].set_yscale("log")
    if largest > 0:
        axes[0].set_ylim(top=largest * 30)  # room for the labels and legend
    axes[0].set_title("nullspace evaluate (test set)", fontsize=12)
    axes[0].legend(fontsize=10, loc="upper left", ncol=2)
    styles = {"rmrc": "-", "force": "--"}
    for i, name in enumerate(names):
        colour = "C%d" % i
        for task in ("rmrc", "force"):
            path = os.path.join(root, name, "sim", task + ".csv")
            if not os.path.exists(path):
                continue
            r = read_csv(path)
            truth, learnt = r["policy"] == 0, r["policy"] == 1
            q = [k for k in r if k.startswith("q") and k[1:].isdigit()]
            dq = np.sqrt(sum((r[k][truth] - r[k][learnt]) ** 2 for k in q))
            t = r["t"][truth]
            later = t > 0  # both start at the same state: 0 at t = 0
            axes[1].plot(t[later], np.maximum(dq[later], 1e-16), styles[task],
                         color=colour, label="%s, %s" % (name, task))
            none = r["policy"] == 2
            if none.any():
                effect = np.sqrt(sum((r[k][truth] - r[k][none]) ** 2
                                     for k in q))
                axes[1].plot(t[later], np.maximum(effect[later], 1e-16),
                             styles[task],
                             color=colour, lw=0.7, alpha=0.4)
            axes[2].plot(t[later],
                         np.maximum(r["task_error"][learnt][later], 1e-16),
                         styles[task], color=colour,
                         label="%s, %s" % (name, task))
    axes[1].set_yscale("log")
    axes[1].set_title("|q_true(t) − q_learnt(t)| (faint: |q_true − q_no "
                      "policy|)", fontsize=12)
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("rad")
    axes[1].legend(fontsize=10)
    axes[2].set_yscale("log")
    axes[2].axhline(1e-6, color="0.5", lw=0.8, ls=":")
    axes[2].set_title("hand error with the learnt policy", fontsize=12)
    axes[2].set_xlabel("t (s)")
    axes[2].set_ylabel("m")
    axes[2].legend(fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(out, "errors.png"), dpi)


def figure_three(root, names, out, dpi):
    """The seed paper's Figure 3: per potential, φ contours with training
    trajectories, the policy under hand constraints, and the time-lapse of
    the arm (true black, learnt red, in one panel)."""
    fig, axes = plt.subplots(len(names), 4, figsize=(19, 4.8 * len(names)),
                             squeeze=False)
    for row, name in enumerate(names):
        folder = os.path.join(root, name)
        grid = read_csv(os.path.join(folder, "sim", "grid.csv"))
        train = maybe_csv(os.path.join(folder, "train.csv"))
        draw_potential_contours(axes[row][0], grid, train,
                                "%s: true (blue) and learnt (cyan) φ,\n"
                                "training trajectories" % name)
        draw_policy(axes[row][1], grid,
                    "%s: true (black) and learnt (red)\npolicy under hand "
                    "constraints" % name)
        replay = read_csv(os.path.join(folder, "sim", "rmrc.csv"))
        m = read_metrics(os.path.join(folder, "simulate.txt"))
        xlim, ylim = timelapse_limits([replay])
        for col, (which, colour, who) in enumerate(
                [(0, TRUE_COLOUR, "true"), (1, LEARNT_COLOUR, "learnt")]):
            ax = axes[row][2 + col]
            draw_arm(ax, replay, which, colour)
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            ax.set_aspect("equal")
            ax.set_title("%s: line tracking (RMRC), %s\nmax hand error "
                         "%.0e m" % (name, who, m.get(
                             "rmrc_max_task_error_" + who, np.nan)),
                         fontsize=12)
        axes[row][3].text(
            0.02, 0.02, "max |q_true − q_learnt| = %.1e rad" %
            m.get("rmrc_max_joint_difference", np.nan),
            transform=axes[row][3].transAxes, fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(out, "figure3.png"), dpi)


def maybe_csv(path):
    return read_csv(path) if os.path.exists(path) else None


def save(fig, path, dpi):
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    try:  # a 256-colour palette keeps the files small (docs/images/)
        from PIL import Image
        with Image.open(path) as image:
            small = image.convert("RGB").quantize(
                colors=256, method=Image.Quantize.FASTOCTREE)
        small.save(path, optimize=True)
    except ImportError:
        pass
    print("wrote %s (%d KB)" % (path, (os.path.getsize(path) + 1023) // 1024))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("experiment", help="folder with quadratic/, sinusoidal/")
    parser.add_argument("--out", help="figure folder (default EXPERIMENT/figures)")
    parser.add_argument("--dpi", type=int, default=90)
    args = parser.parse_args()
    out = args.out or os.path.join(args.experiment, "figures")
    os.makedirs(out, exist_ok=True)
    names = [n for n in ("quadratic", "sinusoidal")
             if os.path.exists(os.path.join(args.experiment, n, "sim",
                                            "grid.csv"))]
    if not names:
        sys.exit("error: %s: no quadratic/sim/grid.csv or sinusoidal/sim/"
                 "grid.csv (run scripts/seed_experiment.sh)" % args.experiment)
    for name in names:
        folder = os.path.join(args.experiment, name)
        figure_potential(folder, name, out, args.dpi)
        figure_policy(folder, name, out, args.dpi)
        figure_timelapse(folder, name, out, args.dpi)
    figure_errors(args.experiment, names, out, args.dpi)
    figure_three(args.experiment, names, out, args.dpi)


if __name__ == "__main__":
    main()
