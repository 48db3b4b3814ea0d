#!/usr/bin/env python3
"""nullspace's component and constraint learners against the CCL-style numpy
baseline (bench/ccl_baseline.py) on the same data: accuracy on a held-out
test set (other seed) and wall time of the fit.

  bench/raw_learning_benchmark.py [--app build/nullspace] [--repeats 3]
  bench/raw_learning_benchmark.py --seeds 11-30   # component, per seed

Set-ups (CCL's demos): the component toy (500 raw commands, fixed random
constraint with a task part, noise 0.01; linear attractor and limit cycle)
and the parabola constraint on trajectories (40 × 25 = 1000 samples, and
84 × 25 = 2100, the size of CCL's fingertip recording). nullspace's times:
the learner's own (the `fit:` line of the solve report, wall and CPU) and
the whole `nullspace solve` process; the baseline's the fit alone. The
ratios are against the baseline of the same run and against CCL's own
times under Octave as issue 18 gives them (`ccl_learnv_ncl` 15–38 s per 500
raw commands; `ccl_learna_alpha` 1.3–1.9 s per 1000 trajectory samples).
Prints one JSON line per set-up and a markdown table. Both sides run on one
thread (nullspace `solver: {threads: 1}`, one BLAS thread for numpy), so
the CPU seconds compare; "× baseline (CPU)" is the ratio of CPU seconds.

With --seeds A-B: the component set-ups only, trained on each seed from A
to B (test seed 2), one row per seed and policy: nUPE of v for both, the
ratio (the issue's target: at most 0.8), the CPU seconds of both fits and
their ratio.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")  # before numpy loads its BLAS

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ccl_baseline  # noqa: E402
import csv_table  # noqa: E402


def run(app, *args):
    return subprocess.run([app, *args], check=True, capture_output=True,
                          text=True).stdout


# CCL under Octave (issue 18), seconds: (fastest, slowest) per set-up size.
OCTAVE = {"component": (15.0, 38.0),  # per 500 raw commands
          "constraint": (1.3, 1.9)}   # per 1000 samples, ccl_learna_alpha


def fit_seconds(report):
    match = re.search(r"fit: ([0-9.]+) s \(CPU ([0-9.]+) s\)", report)
    return float(match.group(1)), float(match.group(2))


def metrics(app, model, data):
    out = run(app, "evaluate", "--model", model, "--data", data)
    return {line.split()[0]: float(line.split()[1]) for line in out.splitlines()}


def component_seeds(app, first, last, folder):
    """Per-seed component comparison (test seed 2)."""
    rows = []
    for policy in ("linear", "limit_cycle"):
        test = os.path.join(folder, f"test_{policy}.csv")
        run(app, "generate", "component_toy", "--policy", policy, "--seed",
            "2", "--output", test)
        table_test = csv_table.load(test)
        for seed in range(first, last + 1):
            train = os.path.join(folder, "train.csv")
            run(app, "generate", "component_toy", "--policy", policy,
                "--seed", str(seed), "--output", train)
            problem = os.path.join(folder, "problem.yaml")
            model = os.path.join(folder, "model.json")
            with open(problem, "w") as f:
                f.write(f"data: {train}\nmethod: component\noutput: {model}\n"
                        "solver: {threads: 1}\n")
            _, cpu = fit_seconds(run(app, "solve", problem))
            mine = metrics(app, model, test)["nUPE_v"]
            base = ccl_baseline.component(csv_table.load(train), table_test)
            row = {"policy": policy, "seed": seed, "nullspace_nUPE_v": mine,
                   "baseline_nUPE_v": base["nupe_v"],
                   "nupe_ratio": mine / base["nupe_v"],
                   "nullspace_fit_cpu_seconds": cpu,
                   "baseline_cpu_seconds": base["cpu_seconds"],
                   "speed_ratio": base["cpu_seconds"] / cpu}
            print(json.dumps(row), flush=True)
            rows.append(row)
    print("\n| policy | seed | nUPE(v) nullspace / baseline (ratio) | "
          "fit CPU s nullspace / baseline (×) |")
    print("|---|---|---|---|")
    for r in rows:
        print(f"| {r['policy']} | {r['seed']} | {r['nullspace_nUPE_v']:.2e} / "
              f"{r['baseline_nUPE_v']:.2e} ({r['nupe_ratio']:.2f}) | "
              f"{r['nullspace_fit_cpu_seconds']:.3f} / "
              f"{r['baseline_cpu_seconds']:.3f} ({r['speed_ratio']:.1f}×) |")
    wins = sum(r["nupe_ratio"] <= 0.8 for r in rows)
    print(f"\nnUPE ratio <= 0.8 on {wins} of {len(rows)}; speed ratio "
          f"{min(r['speed_ratio'] for r in rows):.1f}–"
          f"{max(r['speed_ratio'] for r in rows):.1f}×")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--app", default=os.path.join(HERE, "..", "build",
                                                      "nullspace"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seeds", help="A-B: per-seed component table")
    args = parser.parse_args()
    folder = tempfile.mkdtemp()
    if args.seeds:
        first, last = (int(v) for v in args.seeds.split("-"))
        component_seeds(args.app, first, last, folder)
        return
    setups = [
        ("component linear", "component", ["component_toy", "--policy", "linear"], "component"),
        ("component limit cycle", "component", ["component_toy", "--policy", "limit_cycle"], "component"),
        ("parabola constraint (1000)", "constraint", ["parabola"],
         "constraint"),
        ("parabola constraint (2100)", "constraint",
         ["parabola", "--trajectories", "84"], "constraint"),
    ]
    rows = []
    for name, method, generate, kind in setups:
        train = os.path.join(folder, "train.csv")
        test = os.path.join(folder, "test.csv")
        run(args.app, "generate", *generate, "--seed", "1", "--output", train)
        run(args.app, "generate", *generate, "--seed", "2", "--output", test)
        problem = os.path.join(folder, "problem.yaml")
        model = os.path.join(folder, "model.json")
        with open(problem, "w") as f:
            f.write(f"data: {train}\nmethod: {method}\noutput: {model}\n"
                    "solver: {threads: 1}\n")
            if method == "constraint":
                f.write("constraint: {form: state, rows: 1}\n")
        ours, fits, cpus, theirs, their_cpus = [], [], [], [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            report = run(args.app, "solve", problem)
            ours.append(time.perf_counter() - start)
            wall, cpu = fit_seconds(report)
            fits.append(wall)
            cpus.append(cpu)
        mine = metrics(args.app, model, test)
        table_train, table_test = csv_table.load(train), csv_table.load(test)
        for _ in range(args.repeats):
            base = (ccl_baseline.component(table_train, table_test)
                    if kind == "component" else
                    ccl_baseline.constraint(table_train, table_test))
            theirs.append(base["seconds"])
            their_cpus.append(base["cpu_seconds"])
        samples = len(table_train["x1"])
        per = 500 if kind == "component" else 1000
        octave = [t * samples / per for t in OCTAVE[kind]]
        row = {"setup": name, "samples": samples,
               "nullspace_process_seconds": min(ours),
               "nullspace_fit_seconds": min(fits),
               "nullspace_fit_cpu_seconds": min(cpus),
               "baseline_seconds": min(theirs),
               "baseline_cpu_seconds": min(their_cpus),
               "ratio_baseline": min(theirs) / min(fits),
               "ratio_baseline_cpu": min(their_cpus) / min(cpus),
               "ratio_octave": [t / min(cpus) for t in octave]}
        if kind == "component":
            row["nullspace_nUPE_v"] = mine.get("nUPE_v")
            row["baseline_nUPE_v"] = base["nupe_v"]
        else:
            row["nullspace_nPPE"] = mine.get("nPPE")
            row["baseline_nPPE"] = base.get("nppe")
            row["nullspace_nPOE"] = mine.get("nPOE")
            row["baseline_nPOE"] = base.get("npoe")
        print(json.dumps(row))
        rows.append(row)
    print("\n| set-up | accuracy (nullspace / baseline) | fit s, wall (CPU) | "
          "process s | baseline s, wall (CPU) | × baseline (CPU) | "
          "× CCL (Octave, our CPU) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        if "nullspace_nUPE_v" in r:
            acc = f"nUPE(v) {r['nullspace_nUPE_v']:.2e} / {r['baseline_nUPE_v']:.2e}"
        else:
            acc = (f"nPPE {r['nullspace_nPPE']:.2e} / {r['baseline_nPPE']:.2e}; "
                   f"nPOE {r['nullspace_nPOE']:.2e} / {r['baseline_nPOE']:.2e}")
        low, high = r["ratio_octave"]
        print(f"| {r['setup']} | {acc} | {r['nullspace_fit_seconds']:.3f} "
              f"({r['nullspace_fit_cpu_seconds']:.3f}) | "
              f"{r['nullspace_process_seconds']:.3f} | "
              f"{r['baseline_seconds']:.3f} ({r['baseline_cpu_seconds']:.3f}) | "
              f"{r['ratio_baseline_cpu']:.1f}× | "
              f"{low:.0f}–{high:.0f}× |")


if __name__ == "__main__":
    main()
