#!/usr/bin/env python3
"""The issue-6 target case, measured repeatedly: N = 10⁵, D = 7, K = 200,
`nullspace solve` (whole process) against the numpy baseline, alternating,
so that both see the same load on a shared machine. Reports per run the wall
and CPU seconds of both and the load average, and the median ratios.

  /usr/bin/python3 bench/headline_benchmark.py --nullspace build/nullspace \\
      --workdir /tmp/scale_bench --runs 5 [--projection unknown]

Uses the data and problem files bench/scale_benchmark.py wrote in workdir.
"""
import argparse
import json
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import scale_benchmark  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--nullspace", default="build/nullspace")
    parser.add_argument("--workdir", default="/tmp/scale_bench")
    parser.add_argument("--projection", default="known")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    nullspace = os.path.abspath(args.nullspace)
    name = f"n100000_k200_{args.projection}"
    problem = os.path.join(args.workdir, name + ".yaml")
    model = os.path.join(args.workdir, name + ".json")
    train = os.path.join(args.workdir, "train_100000.csv")
    test = os.path.join(args.workdir, "test.csv")
    rows = []
    for _ in range(args.runs):
        load = os.getloadavg()[0]
        seconds, _, _, err, status = scale_benchmark.run_measured(
            [nullspace, "solve", problem])
        if status != 0:
            sys.exit(err)
        cpu = scale_benchmark.run_measured.cpu_seconds
        command = ["/usr/bin/python3", os.path.join(HERE, "numpy_baseline.py"),
                   "--train", train, "--test", test, "--model", model,
                   "--projection", args.projection]
        _, _, out, err, status = scale_benchmark.run_measured(command)
        if status != 0:
            sys.exit(err)
        baseline = json.loads(out.strip().splitlines()[-1])
        row = {"load_average": load, "seconds": seconds, "cpu_seconds": cpu,
               "numpy_seconds": baseline["seconds"],
               "numpy_cpu_seconds": baseline["cpu_seconds"],
               "ratio": baseline["seconds"] / seconds,
               "cpu_ratio": baseline["cpu_seconds"] / cpu}
        rows.append(row)
        print(json.dumps(row), flush=True)
    print(json.dumps({
        "median_ratio": statistics.median(r["ratio"] for r in rows),
        "median_cpu_ratio": statistics.median(r["cpu_ratio"] for r in rows),
        "median_seconds": statistics.median(r["seconds"] for r in rows),
        "median_numpy_seconds": statistics.median(r["numpy_seconds"]
                                                  for r in rows)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
