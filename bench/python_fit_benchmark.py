#!/usr/bin/env python3
"""nullspace.fit on arrays against `nullspace solve` on the same data as CSV:
N = 10⁵, D = 7 (the 7-link arm of bench/scale_benchmark.py), K = 200,
method potential, projection known and unknown.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_fit_benchmark.py \\
      --nullspace build/nullspace --workdir /tmp/python_bench [--runs 1] \\
      [--projection known,unknown]

Each run and projection mode, alternating so all see the same load on a
shared machine:
  - the command line in its own process: wall seconds, the CSV reading it
    reports ("data: … read in S s"), its CPU seconds and peak RSS;
  - fit in a fresh Python process that loads the arrays (.npy) first:
    wall and CPU seconds of fit(), the RSS before fit (interpreter, numpy,
    the input arrays) and the peak RSS during it; X, U, N are float64 and
    C-contiguous, so fit reads them in place;
  - the same fit on Fortran-ordered X, U, N (converted before the RSS
    before fit is taken), which fit must copy once: the difference of the
    two peak growths is what the copy of the input costs, so an in-place
    fit shows about one input size less.
Prints one JSON line per run and mode and the medians: fit wall seconds /
(solve wall seconds − CSV reading); fit's peak growth, in place and
copied, against the size of X, U, N. The CPU seconds are printed too: on
a busy machine the wall times are mostly waiting for a core; the command
line's CPU includes its CSV parsing, which it does not time separately.
Fit and solve give the same model (checked: predictions to 1e-8).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

SAMPLES, LINKS, CENTRES = 100000, 7, 200

CHILD = r"""
import json, os, resource, sys, time
import numpy as np
import nullspace

def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0

work, projection, layout = sys.argv[1:4]
X, U, N, traj, t = (np.load(os.path.join(work, k + ".npy"))
                    for k in ("x", "u", "N", "traj", "t"))
if layout == "fortran":  # not readable in place: fit copies them once
    X, U, N = (np.asfortranarray(a) for a in (X, U, N))
arrays = (X, U, N) if projection == "known" else (X, U)
before = rss_mib()
start = time.perf_counter()
cpu = time.process_time()
model = nullspace.fit(*arrays[:2], N=arrays[2] if len(arrays) > 2 else None,
                      traj=traj, t=t, projection=projection,
                      model={"centres": %d})
seconds = time.perf_counter() - start
cpu = time.process_time() - cpu
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
model.save(os.path.join(work, "fit_%%s_%%s.json" %% (projection, layout)))
print(json.dumps({"seconds": seconds, "cpu_seconds": cpu,
                  "rss_before_mib": before,
                  "peak_mib": peak,
                  "input_mib": sum(a.nbytes for a in arrays) / 2**20}))
""" % CENTRES


def run_measured(command, env=None):
    """Wall seconds, peak RSS (MiB), stdout of a child process; its CPU
    seconds (user + system, all threads) in run_measured.cpu_seconds."""
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, env=env, text=True)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    run_measured.cpu_seconds = usage.ru_utime + usage.ru_stime
    out, err = child.stdout.read(), child.stderr.read()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("%s failed: %s" % (command[0], err))
    return seconds, usage.ru_maxrss / 1024.0, out


def fit_in_child(work, projection, layout, env):
    _, _, out = run_measured(
        ["/usr/bin/python3", "-c", CHILD, work, projection, layout], env=env)
    return json.loads(out.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--nullspace", default="build/nullspace")
    parser.add_argument("--workdir", default="/tmp/python_bench")
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--projection", default="known,unknown",
                        help="comma-separated modes (known, unknown)")
    args = parser.parse_args()
    import nullspace
    app = os.path.abspath(args.nullspace)
    work = args.workdir
    os.makedirs(work, exist_ok=True)
    flags = dict(links=LINKS, policy="quadratic",
                 trajectories=SAMPLES // 100, steps=100, seed=1)
    csv = os.path.join(work, "train.csv")
    if not os.path.exists(os.path.join(work, "t.npy")):
        command = [app, "generate", "arm", "--output", csv]
        for key, value in flags.items():
            command += ["--" + key, str(value)]
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        # The same flags give the same numbers (python/tests/
        # test_simulators.py checks it against the CSV).
        data = nullspace.generate("arm", **flags)
        for key in ("x", "u", "N", "traj", "t"):
            np.save(os.path.join(work, key + ".npy"), data[key])
    env = dict(os.environ)
    modes = args.projection.split(",")
    rows = []
    for _ in range(args.runs):
        for projection in modes:
            problem = os.path.join(work, "problem_%s.yaml" % projection)
            with open(problem, "w") as f:
                f.write("data: train.csv\nmethod: potential\n"
                        "projection: %s\nmodel: {centres: %d}\n"
                        "output: solve_%s.json\n"
                        % (projection, CENTRES, projection))
            load = os.getloadavg()[0]
            wall, cli_peak, out = run_measured([app, "solve", problem])
            read = float(out.split(" read in ")[1].split()[0])
            cli_cpu = run_measured.cpu_seconds
            fit = fit_in_child(work, projection, "c", env)
            fit_cpu = run_measured.cpu_seconds
            copied = fit_in_child(work, projection, "fortran", env)
            row = {
                "projection": projection,
                "load_average": round(load, 2),
                "cli_wall_s": round(wall, 3), "cli_csv_read_s": read,
                "cli_solve_s": round(wall - read, 3),
                "cli_cpu_s_with_csv": round(cli_cpu, 3),
                "cli_peak_mib": round(cli_peak, 1),
                "fit_s": round(fit["seconds"], 3),
                "fit_cpu_s": round(fit["cpu_seconds"], 3),
                "fit_process_cpu_s": round(fit_cpu, 3),
                "input_mib": round(fit["input_mib"], 1),
                "fit_rss_before_mib": round(fit["rss_before_mib"], 1),
                "fit_peak_mib": round(fit["peak_mib"], 1),
                "fit_peak_growth_mib": round(
                    fit["peak_mib"] - fit["rss_before_mib"], 1),
                "copied_fit_s": round(copied["seconds"], 3),
                "copied_fit_peak_growth_mib": round(
                    copied["peak_mib"] - copied["rss_before_mib"], 1),
            }
            row["time_ratio_fit_over_cli_solve"] = round(
                row["fit_s"] / row["cli_solve_s"], 3)
            row["growth_saved_by_reading_in_place_mib"] = round(
                row["copied_fit_peak_growth_mib"] - row["fit_peak_growth_mib"],
                1)
            rows.append(row)
            print(json.dumps(row), flush=True)
    x = np.load(os.path.join(work, "x.npy"))[:5000]
    for projection in modes:
        a = nullspace.load(os.path.join(work, "fit_%s_c.json" % projection))
        b = nullspace.load(os.path.join(work, "solve_%s.json" % projection))
        c = nullspace.load(
            os.path.join(work, "fit_%s_fortran.json" % projection))
        pa, pb = a.predict(x), b.predict(x)
        mine = [r for r in rows if r["projection"] == projection]
        print(json.dumps({
            "projection": projection,
            "median_time_ratio": float(np.median(
                [r["time_ratio_fit_over_cli_solve"] for r in mine])),
            "median_fit_peak_growth_mib": float(np.median(
                [r["fit_peak_growth_mib"] for r in mine])),
            "median_copied_fit_peak_growth_mib": float(np.median(
                [r["copied_fit_peak_growth_mib"] for r in mine])),
            "input_mib": mine[0]["input_mib"],
            "prediction_relative_difference": float(
                np.max(np.abs(pa - pb)) / np.max(np.abs(pb))),
            "in_place_equals_copied": bool(
                np.array_equal(pa, c.predict(x)))}))


if __name__ == "__main__":
    main()
