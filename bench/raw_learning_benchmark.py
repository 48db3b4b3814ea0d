#!/usr/bin/env python3
"""nullspace's component and constraint learners against the CCL-style numpy
baseline (bench/ccl_baseline.py) on the same data: accuracy on a held-out
test set (other seed) and wall time of the fit.

  bench/raw_learning_benchmark.py [--app build/nullspace] [--repeats 3]

Set-ups (CCL's demos): the component toy (500 raw commands, fixed random
constraint with a task part, noise 0.01; linear attractor and limit cycle)
and the parabola constraint on trajectories (40 × 25 samples). Prints one
JSON line per set-up and a markdown table.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ccl_baseline  # noqa: E402


def run(app, *args):
    return subprocess.run([app, *args], check=True, capture_output=True,
                          text=True).stdout


def metrics(app, model, data):
    out = run(app, "evaluate", "--model", model, "--data", data)
    return {line.split()[0]: float(line.split()[1]) for line in out.splitlines()}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--app", default=os.path.join(HERE, "..", "build",
                                                      "nullspace"))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    folder = tempfile.mkdtemp()
    setups = [
        ("component linear", "component", ["component_toy", "--policy", "linear"], "component"),
        ("component limit cycle", "component", ["component_toy", "--policy", "limit_cycle"], "component"),
        ("parabola constraint", "constraint", ["parabola"], "constraint"),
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
            f.write(f"data: {train}\nmethod: {method}\noutput: {model}\n")
            if method == "constraint":
                f.write("constraint: {form: state, rows: 1}\n")
        ours, theirs = [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            run(args.app, "solve", problem)
            ours.append(time.perf_counter() - start)
        mine = metrics(args.app, model, test)
        table_train, table_test = ccl_baseline.load(train), ccl_baseline.load(test)
        for _ in range(args.repeats):
            base = (ccl_baseline.component(table_train, table_test)
                    if kind == "component" else
                    ccl_baseline.constraint(table_train, table_test))
            theirs.append(base["seconds"])
        row = {"setup": name, "nullspace_seconds": min(ours),
               "baseline_seconds": min(theirs),
               "speed_ratio": min(theirs) / min(ours)}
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
    print("\n| set-up | accuracy (nullspace / baseline) | time s (nullspace / baseline) | speed ratio |")
    print("|---|---|---|---|")
    for r in rows:
        if "nullspace_nUPE_v" in r:
            acc = f"nUPE(v) {r['nullspace_nUPE_v']:.3e} / {r['baseline_nUPE_v']:.3e}"
        else:
            acc = (f"nPPE {r['nullspace_nPPE']:.3e} / {r['baseline_nPPE']:.3e}; "
                   f"nPOE {r['nullspace_nPOE']:.3e} / {r['baseline_nPOE']:.3e}")
        print(f"| {r['setup']} | {acc} | {r['nullspace_seconds']:.3f} / "
              f"{r['baseline_seconds']:.3f} | {r['speed_ratio']:.1f}× |")


if __name__ == "__main__":
    main()
