#!/usr/bin/env python3
"""Figures of a nullspace experiment on a URDF robot (docs/robots.md).

    python3 scripts/plot_robot.py SIM_DIR [--train TRAIN.csv] [--out DIR]

SIM_DIR is what `nullspace simulate --robot ...` writes:

    grid.csv   phi and a of the true and learnt policy over two joints
    rmrc.csv   replays (policy 0 true, 1 learnt, 2 none): t, q, every link's
               origin px{k},py{k},pz{k}, target_x|y|z, task_error
    force.csv  the same in force control (when the URDF has inertias)

The C++ side computes every number; this script only draws, into DIR
(default SIM_DIR):

    robot_potential.png  true and learnt potential over the two grid joints
                         (with the training states projected onto them)
    robot_policy.png     true (black) and learnt (red) policy on the grid
    robot_motion.png     the arm in 3-D as the tip tracks its line, with the
                         true (blue) and the learnt (red) null-space policy
    robot_motion_force.png  the same in force control (from force.csv)

Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: values[:, i] for i, name in enumerate(header)}


def grid_shape(grid):
    n = int(round(np.sqrt(len(grid["qa"]))))
    return lambda name: grid[name].reshape(n, n)


def figure_potential(grid, train, out, dpi):
    shaped = grid_shape(grid)
    fig, axes = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
    for ax, name, title in zip(axes, ["phi_true", "phi_learnt"],
                               ["true potential", "learnt potential"]):
        z = shaped(name)
        z = z - z.mean()
        ax.contourf(shaped("qa"), shaped("qb"), z, 20, cmap="viridis")
        ax.contour(shaped("qa"), shaped("qb"), z, 10, colors="k",
                   linewidths=0.4)
        if train is not None:
            ax.plot(train[0], train[1], ".", color="w", markersize=1.5,
                    alpha=0.5)
        ax.set_title(title)
        ax.set_xlabel("joint a (rad)")
    axes[0].set_ylabel("joint b (rad)")
    save(fig, os.path.join(out, "robot_potential.png"), dpi)


def figure_policy(grid, out, dpi):
    shaped = grid_shape(grid)
    n = shaped("qa").shape[0]
    step = max(1, n // 15)
    s = (slice(None, None, step), slice(None, None, step))
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.quiver(shaped("qa")[s], shaped("qb")[s], shaped("a_true_a")[s],
              shaped("a_true_b")[s], color="k", label="true")
    ax.quiver(shaped("qa")[s], shaped("qb")[s], shaped("a_learnt_a")[s],
              shaped("a_learnt_b")[s], color="r", alpha=0.7, label="learnt")
    ax.set_xlabel("joint a (rad)")
    ax.set_ylabel("joint b (rad)")
    ax.set_title("policy a(q) on the two grid joints")
    ax.legend(loc="upper right")
    save(fig, os.path.join(out, "robot_policy.png"), dpi)


def figure_motion(replay, out, dpi, frames=7, control="RMRC",
                  name="robot_motion.png"):
    links = sorted({int(k[2:]) for k in replay if k.startswith("px")})
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for policy, colour, label in [(0, "tab:blue", "true policy"),
                                  (1, "tab:red", "learnt policy")]:
        rows = np.flatnonzero(replay["policy"] == policy)
        picks = rows[np.linspace(0, len(rows) - 1, frames).astype(int)]
        for i, r in enumerate(picks):
            xs = [replay[f"px{k}"][r] for k in links]
            ys = [replay[f"py{k}"][r] for k in links]
            zs = [replay[f"pz{k}"][r] for k in links]
            ax.plot(xs, ys, zs, "-o", color=colour, markersize=2,
                    alpha=0.3 + 0.7 * i / (frames - 1),
                    label=label if i == frames - 1 else None)
        tip = links[-1]
        ax.plot(replay[f"px{tip}"][rows], replay[f"py{tip}"][rows],
                replay[f"pz{tip}"][rows], color=colour, linewidth=1)
    rows = np.flatnonzero(replay["policy"] == 0)
    ax.plot(replay["target_x"][rows], replay["target_y"][rows],
            replay["target_z"][rows], "k--", linewidth=1, label="tip target")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left")
    ax.set_title(f"the arm tracking a line ({control})")
    save(fig, os.path.join(out, name), dpi)


def save(fig, path, dpi):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    print("wrote", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sim", help="folder written by nullspace simulate --robot")
    parser.add_argument("--train", help="training CSV (states drawn on the "
                        "potential)")
    parser.add_argument("--joints", default="1,2",
                        help="the grid joints, as given to simulate")
    parser.add_argument("--out", help="figure folder (default SIM)")
    parser.add_argument("--dpi", type=int, default=90)
    args = parser.parse_args()
    out = args.out or args.sim
    os.makedirs(out, exist_ok=True)
    grid = read_csv(os.path.join(args.sim, "grid.csv"))
    train = None
    if args.train:
        data = read_csv(args.train)
        a, b = (int(j) for j in args.joints.split(","))
        train = (data[f"x{a}"], data[f"x{b}"])
    figure_potential(grid, train, out, args.dpi)
    figure_policy(grid, out, args.dpi)
    figure_motion(read_csv(os.path.join(args.sim, "rmrc.csv")), out, args.dpi)
    force = os.path.join(args.sim, "force.csv")
    if os.path.exists(force):
        figure_motion(read_csv(force), out, args.dpi, control="force control",
                      name="robot_motion_force.png")


if __name__ == "__main__":
    main()
