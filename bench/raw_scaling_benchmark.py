#!/usr/bin/env python3
"""Time of the component and constraint learners against the number of
samples, at a fixed model size (so that the cost per sample should be
constant): 16 k-means centres, width and λ given (no search), one start;
or, with --auto, the component learner with every setting automatic (the
search runs on at most 2000 samples and the centre count follows them, so
the cost above that should grow linearly: the final fit on every sample).

  bench/raw_scaling_benchmark.py [--app build/nullspace] [--min 1000]
      [--max 1000000] [--threads 1] [--auto]

Data: `generate component_toy --samples N` and `generate parabola
--trajectories N/25 --steps 25`. The time is the learner's own (`fit:` line
of the solve report: wall and CPU); prints one JSON line per run and a
markdown table with the CPU microseconds per sample.
"""
import argparse
import json
import os
import re
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(app, *args):
    return subprocess.run([app, *args], check=True, capture_output=True,
                          text=True).stdout


def fit_seconds(report):
    match = re.search(r"fit: ([0-9.]+) s \(CPU ([0-9.]+) s\)", report)
    return float(match.group(1)), float(match.group(2))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--app", default=os.path.join(HERE, "..", "build",
                                                      "nullspace"))
    parser.add_argument("--min", type=int, default=1000)
    parser.add_argument("--max", type=int, default=1000000)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--auto", action="store_true",
                        help="component learner, automatic settings only")
    args = parser.parse_args()
    folder = tempfile.mkdtemp()
    data = os.path.join(folder, "data.csv")
    problem = os.path.join(folder, "problem.yaml")
    model = os.path.join(folder, "model.json")
    setups = [
        ("component", lambda n: ["component_toy", "--samples", str(n)],
         "model: {centres: 16, width: 0.9, regularization: 1e-9}\n"),
        ("constraint", lambda n: ["parabola", "--trajectories", str(n // 25),
                                  "--steps", "25"],
         "model: {centres: 16, width: 0.45, regularization: 1e-6}\n"
         "constraint: {form: state, rows: 1, starts: 1}\n"),
    ]
    if args.auto:
        setups = [("component", setups[0][1], "")]
    rows = []
    n = args.min
    sizes = []
    while n <= args.max:
        sizes.append(n)
        n *= 10
    for method, generate, options in setups:
        for n in sizes:
            run(args.app, "generate", *generate(n), "--output", data)
            with open(problem, "w") as f:
                f.write(f"data: {data}\nmethod: {method}\noutput: {model}\n"
                        f"solver: {{threads: {args.threads}}}\n{options}")
            wall, cpu = fit_seconds(run(args.app, "solve", problem))
            row = {"method": method, "samples": n, "fit_seconds": wall,
                   "fit_cpu_seconds": cpu,
                   "cpu_us_per_sample": 1e6 * cpu / n}
            print(json.dumps(row), flush=True)
            rows.append(row)
    print("\n| learner | samples | fit s (wall) | fit s (CPU) | CPU µs per sample |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['method']} | {r['samples']:,} | {r['fit_seconds']:.3f} | "
              f"{r['fit_cpu_seconds']:.3f} | {r['cpu_us_per_sample']:.1f} |")


if __name__ == "__main__":
    main()
