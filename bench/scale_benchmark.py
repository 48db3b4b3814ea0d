#!/usr/bin/env python3
"""Scale benchmark (issue 6): time, peak memory and nUPE of `nullspace solve`
against a plain numpy least-squares fit of the same model.

Data: a 7-link planar arm (`nullspace generate arm --links 7`), quadratic
potential, trajectories of 100 steps; a 5000-sample test set from another
seed. For each (N, K, projection) it writes a problem file, runs
`nullspace solve` as a child process (wall time, and peak RSS from wait4's
rusage), evaluates nUPE with `nullspace evaluate`, then runs
bench/numpy_baseline.py on the same data with the centres and width of our
model file (its timed part excludes loading the CSV; ours includes it). The
numpy command alone runs with OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset.

  python3 bench/scale_benchmark.py --nullspace build/nullspace \
      --workdir /tmp/scale_bench --output docs/performance.md

Writes the results as JSON (workdir/results.json), a markdown table and a
log-log plot (docs/images/performance.png).

--method policy (issue 21): the same for `method: policy` on a 7-link arm
with a limit-cycle policy (`--policy limit_cycle`, not a gradient), K = 100
centres, projection known and unknown (the unknown-projection training
file has no N columns, as a user's would not), against
`numpy_baseline.py --method policy` (the ccl_learnp_pi objective with a
dense Kronecker design matrix); --repeat R runs the target case N = 10⁵
R times, ours and numpy alternating. Results in workdir/policy.json.

  python3 bench/scale_benchmark.py --method policy --workdir /tmp/policy \
      --only 1e4,1e5,1e6 --repeat 5 --plot docs/images/policy_performance.png

--method integrate (arm, quadratic potential, K = 200) and --method euclid
(`generate revisit`, D = 7, limit cycle, 8 visits per point, K = 100) time
our solve alone (workdir/integrate.json, euclid.json); --plot-all PNG draws
time against N for every method measured in --workdir:

  python3 bench/scale_benchmark.py --method integrate --workdir /tmp/policy
  python3 bench/scale_benchmark.py --method euclid --workdir /tmp/policy
  python3 bench/scale_benchmark.py --workdir /tmp/policy \
      --plot-all docs/images/methods_performance.png
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# (N, K, projection, run numpy): N = 10³ … 10⁶ at K = 200 (numpy where it
# fits in memory), K = 50 … 1000 at N = 10⁵, both projections, and K = 5000
# at N = 10⁴ (numpy would need 8 GiB there).
DEFAULT_GRID = [
    (1000, 200, "known", True),
    (10000, 200, "known", True),
    (100000, 200, "known", True),
    (1000000, 200, "known", True),
    (1000, 200, "unknown", True),
    (10000, 200, "unknown", True),
    (100000, 200, "unknown", True),
    (1000000, 200, "unknown", True),
    (100000, 50, "known", True),
    (100000, 1000, "known", True),
    (100000, 50, "unknown", True),
    (100000, 1000, "unknown", True),
    (10000, 5000, "known", True),
]


def run_measured(command, env=None):
    """Like run() but with the child's own peak RSS (os.wait4)."""
    start = time.perf_counter()
    out_path = "/tmp/_scale_bench_out.txt"
    err_path = "/tmp/_scale_bench_err.txt"
    with open(out_path, "w") as out, open(err_path, "w") as err:
        pid = os.fork()
        if pid == 0:
            os.dup2(out.fileno(), 1)
            os.dup2(err.fileno(), 2)
            try:
                os.execvpe(command[0], command, env or os.environ)
            finally:
                os._exit(127)
        _, status, usage = os.wait4(pid, 0)
    seconds = time.perf_counter() - start
    run_measured.cpu_seconds = usage.ru_utime + usage.ru_stime
    return (seconds, usage.ru_maxrss / 1024.0, open(out_path).read(),
            open(err_path).read(), os.waitstatus_to_exitcode(status))


def generate(nullspace, path, samples, seed):
    if os.path.exists(path):
        return
    trajectories = max(1, samples // 100)
    subprocess.run([nullspace, "generate", "arm", "--links", "7", "--policy",
                    "quadratic", "--trajectories", str(trajectories),
                    "--steps", str(min(samples, 100)), "--seed", str(seed),
                    "--output", path], check=True, stdout=subprocess.DEVNULL)


def generate_policy(nullspace, path, samples, seed, with_projection):
    if os.path.exists(path):
        return
    full = path if with_projection else path + ".full.csv"
    if not os.path.exists(full):
        subprocess.run([nullspace, "generate", "arm", "--links", "7",
                        "--policy", "limit_cycle", "--trajectories",
                        str(max(1, samples // 100)), "--steps",
                        str(min(samples, 100)), "--seed", str(seed),
                        "--output", full], check=True,
                       stdout=subprocess.DEVNULL)
    if not with_projection:
        # traj, t, x1…x7, u1…u7 only.
        with open(path, "w") as out:
            subprocess.run(["cut", "-d,", "-f1-16", full], stdout=out,
                           check=True)
        os.remove(full)


def run_case(nullspace, workdir, name, problem_text, test, numpy_command=None,
             numpy_env=None, numpy_bytes=0, numpy_limit=6 << 30):
    """Writes workdir/name.yaml (with `output:` added), runs `nullspace solve`
    on it and evaluates the model on `test`; then, when numpy_command is
    given and its arrays (numpy_bytes) fit under numpy_limit, the numpy
    baseline on the model file (numpy_command + ["--model", model]).
    Returns the result row, or None when solve failed."""
    problem = os.path.join(workdir, name + ".yaml")
    model = os.path.join(workdir, name + ".json")
    with open(problem, "w") as f:
        f.write(problem_text + f"output: {model}\n")
    load = os.getloadavg()[0]
    seconds, peak, out, err, status = run_measured([nullspace, "solve", problem])
    if status != 0:
        print(f"{name}: solve failed: {err}", file=sys.stderr)
        return None
    training = json.load(open(model))["training"]
    row = {"name": name, "seconds": seconds,
           "cpu_seconds": run_measured.cpu_seconds, "load_average": load,
           "peak_mb": peak, "nupe": nupe(nullspace, model, test),
           "path": training.get("path", training.get("solver", "?")),
           "phases": re.findall(r"(?:time|passes): .*", out)[-1:] or [""],
           "report": out}
    if numpy_command and numpy_bytes > numpy_limit:
        print(f"{name}: numpy skipped (would need ~{numpy_bytes >> 30} GiB)",
              file=sys.stderr)
    elif numpy_command:
        command = numpy_command + ["--model", model]
        n_seconds, n_peak, n_out, n_err, n_status = run_measured(command,
                                                                 numpy_env)
        if n_status == 0:
            baseline = json.loads(n_out.strip().splitlines()[-1])
            row.update({"numpy_seconds": baseline["seconds"],
                        "numpy_cpu_seconds": baseline["cpu_seconds"],
                        "numpy_process_seconds": n_seconds,
                        "numpy_peak_mb": n_peak, "numpy_nupe": baseline["nupe"],
                        "numpy_load_average": os.getloadavg()[0]})
        else:
            print(f"{name}: numpy failed: {n_err[-500:]}", file=sys.stderr)
    print(json.dumps({k: v for k, v in row.items() if k != "report"}),
          flush=True)
    return row


def numpy_baseline(method, train, test, projection):
    return ["/usr/bin/python3", os.path.join(HERE, "numpy_baseline.py"),
            "--method", method, "--train", train, "--test", test,
            "--projection", projection]


def run_policy_case(nullspace, workdir, samples, centres, projection, test,
                    with_numpy):
    train = os.path.join(workdir, f"train_{projection}_{samples}.csv")
    known = projection == "known"
    generate_policy(nullspace, train, samples, 1, known)
    # numpy's dense design is N·D·K·D (known) or N·K·D (unknown) doubles,
    # held about twice.
    row = run_case(
        nullspace, workdir, f"policy_n{samples}_k{centres}_{projection}",
        f"data: {train}\nmethod: policy\nprojection: {projection}\n"
        f"model:\n  centres: {centres}\n", test,
        numpy_baseline("policy", train, test, projection) if with_numpy
        else None,
        numpy_bytes=16 * samples * centres * 7 * (7 if known else 1),
        numpy_limit=8 << 30)
    if row:
        row.update({"method": "policy", "samples": samples,
                    "centres": centres, "projection": projection})
        row.pop("report")
    return row


def policy_main(args, nullspace):
    test = os.path.join(args.workdir, "policy_test.csv")
    generate_policy(nullspace, test, 5000, 2, True)
    sizes = [int(float(v)) for v in (args.only or "1e4,1e5,1e6").split(",")]
    results_path = os.path.join(args.workdir, "policy.json")
    results = json.load(open(results_path)) if os.path.exists(results_path) else []
    for samples in sizes:
        for projection in ("unknown", "known"):
            row = run_policy_case(nullspace, args.workdir, samples, 100,
                                  projection, test, not args.no_numpy)
            if row:
                results.append(row)
                json.dump(results, open(results_path, "w"), indent=1)
    for r in range(args.repeat):
        for projection in ("unknown", "known"):
            row = run_policy_case(nullspace, args.workdir, 100000, 100,
                                  projection, test, True)
            if row:
                row["repeat"] = r
                results.append(row)
                json.dump(results, open(results_path, "w"), indent=1)
    print(policy_markdown(results))
    if args.plot:
        policy_plot(results, args.plot)
    return 0


def policy_markdown(results):
    lines = ["| N | projection | ours s (whole process) | ours CPU s | ours MiB "
             "| ours nUPE | numpy fit s | numpy CPU s | numpy MiB | numpy nUPE "
             "| numpy / ours (wall) | load |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        if r.get("method") != "policy":
            continue
        numpy = ("| %.2f | %.2f | %.0f | %.3e | %.1f× " % (
            r["numpy_seconds"], r["numpy_cpu_seconds"], r["numpy_peak_mb"],
            r["numpy_nupe"], r["numpy_seconds"] / r["seconds"])
            if "numpy_seconds" in r else "| – | – | – | – | – ")
        lines.append("| %d | %s | %.2f | %.2f | %.0f | %.3e %s| %.1f |" % (
            r["samples"], r["projection"], r["seconds"], r["cpu_seconds"],
            r["peak_mb"], r["nupe"], numpy, r["load_average"]))
    return "\n".join(lines) + "\n"


def policy_plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for projection, marker in (("known", "o"), ("unknown", "^")):
        best = {}
        for r in results:
            if r.get("method") == "policy" and r["projection"] == projection:
                best.setdefault(r["samples"], []).append(r)
        ns = sorted(best)
        if not ns:
            continue
        med = lambda rs, key: sorted(x[key] for x in rs)[len(rs) // 2]
        ax.loglog(ns, [med(best[n], "seconds") for n in ns], marker + "-",
                  label=f"nullspace solve, policy, {projection} (whole process)")
        with_numpy = [n for n in ns
                      if any("numpy_seconds" in x for x in best[n])]
        ax.loglog(with_numpy,
                  [med([x for x in best[n] if "numpy_seconds" in x],
                       "numpy_seconds") for n in with_numpy],
                  marker + "--", label=f"numpy fit, {projection} (loading excluded)")
        ref = ns[-1]
        ax.loglog(ns, [med(best[ref], "seconds") * n / ref for n in ns], ":",
                  color="gray")
    ax.set_xlabel("samples N (7-link arm, limit cycle, D = 7, K = 100)")
    ax.set_ylabel("seconds (shared machine, medians)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def generate_revisits(nullspace, path, samples, seed):
    """`generate revisit`, D = 7, limit cycle: samples/8 points, 8 visits."""
    if os.path.exists(path):
        return
    subprocess.run([nullspace, "generate", "revisit", "--dim", "7",
                    "--policy", "limit_cycle", "--trajectories",
                    str(max(1, samples // 8)), "--steps", "8", "--seed",
                    str(seed), "--output", path], check=True,
                   stdout=subprocess.DEVNULL)


def method_main(args, nullspace):
    """--method integrate (7-link arm, quadratic potential, K = 200) or
    --method euclid (revisit preset, D = 7, limit cycle, K = 100): our solve
    alone at each N (no numpy baseline), results in workdir/METHOD.json."""
    method = args.method
    test = os.path.join(args.workdir, f"{method}_test.csv")
    if method == "integrate":
        generate(nullspace, test, 5000, 2)
    else:
        generate_revisits(nullspace, test, 5000, 2)
    sizes = [int(float(v)) for v in (args.only or "1e4,1e5,1e6").split(",")]
    results_path = os.path.join(args.workdir, f"{method}.json")
    results = json.load(open(results_path)) if os.path.exists(results_path) else []
    centres = 200 if method == "integrate" else 100
    for samples in sizes:
        train = os.path.join(args.workdir, f"{method}_train_{samples}.csv")
        if method == "integrate":
            generate(nullspace, train, samples, 1)
        else:
            generate_revisits(nullspace, train, samples, 1)
        row = run_case(nullspace, args.workdir, f"{method}_n{samples}",
                       f"data: {train}\nmethod: {method}\n"
                       f"model:\n  centres: {centres}\n", test)
        if row:
            row.update({"method": method, "samples": samples,
                        "centres": centres, "projection": "–"})
            row.pop("report")
            results.append(row)
            json.dump(results, open(results_path, "w"), indent=1)
    print(method_markdown(results))
    return 0


def method_markdown(results):
    lines = ["| method | N | K | path | s (whole process) | CPU s | MiB | nUPE "
             "| s per 10⁶ | load |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        lines.append("| %s | %d | %d | %s | %.2f | %.2f | %.0f | %.3e | %.2f | "
                     "%.1f |" % (r["method"], r["samples"], r["centres"],
                                 r["path"], r["seconds"], r["cpu_seconds"],
                                 r["peak_mb"], r["nupe"],
                                 r["seconds"] * 1e6 / r["samples"],
                                 r["load_average"]))
    return "\n".join(lines) + "\n"


def plot_all(workdir, path):
    """CPU time vs N of every method measured in workdir (log-log, medians;
    CPU seconds, as the shared machine's load stretches the wall clock)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    series = {}
    for name in ("results", "policy", "integrate", "euclid"):
        file = os.path.join(workdir, name + ".json")
        if not os.path.exists(file):
            continue
        for r in json.load(open(file)):
            method = r.get("method", "potential")
            if method == "potential" and r.get("centres") != 200:
                continue
            key = method + ("" if r.get("projection", "–") == "–"
                            else ", " + r["projection"])
            series.setdefault(key, {}).setdefault(r["samples"], []).append(
                r["cpu_seconds"])
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for key, by_n in sorted(series.items()):
        ns = sorted(by_n)
        times = [sorted(by_n[n])[len(by_n[n]) // 2] for n in ns]
        line, = ax.loglog(ns, times, "o-", label=key)
        ax.loglog(ns, [times[-1] * n / ns[-1] for n in ns], ":",
                  color=line.get_color(), alpha=0.5)
    ax.set_xlabel("samples N (D = 7)")
    ax.set_ylabel("CPU seconds, whole `nullspace solve` (dotted: linear)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def nupe(nullspace, model, test):
    out = subprocess.run([nullspace, "evaluate", "--model", model, "--data",
                          test], check=True, capture_output=True, text=True)
    return float(re.search(r"nUPE\s+(\S+)", out.stdout).group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--nullspace", default="build/nullspace")
    parser.add_argument("--workdir", default="/tmp/scale_bench")
    parser.add_argument("--output", default="")
    parser.add_argument("--plot", default="")
    parser.add_argument("--large", default="",
                        help="extra N values with K = 200, known, no numpy "
                             "(10^7 is 10 GB of CSV)")
    parser.add_argument("--only", default="",
                        help="comma-separated N values to run")
    parser.add_argument("--method", default="potential",
                        choices=["potential", "policy", "integrate",
                                 "euclid"])
    parser.add_argument("--plot-all", default="",
                        help="only draw time vs N of every method measured "
                             "in --workdir into this PNG")
    parser.add_argument("--repeat", type=int, default=0,
                        help="policy: the N = 1e5 case this many more times")
    parser.add_argument("--no-numpy", action="store_true")
    args = parser.parse_args()
    nullspace = os.path.abspath(args.nullspace)
    os.makedirs(args.workdir, exist_ok=True)
    if args.plot_all:
        plot_all(args.workdir, args.plot_all)
        return 0
    if args.method == "policy":
        return policy_main(args, nullspace)
    if args.method in ("integrate", "euclid"):
        return method_main(args, nullspace)
    grid = list(DEFAULT_GRID)
    for value in filter(None, args.large.split(",")):
        grid.append((int(float(value)), 200, "known", False))
    if args.only:
        keep = {int(float(v)) for v in args.only.split(",")}
        grid = [g for g in grid if g[0] in keep]
    test = os.path.join(args.workdir, "test.csv")
    generate(nullspace, test, 5000, 2)
    results_path = os.path.join(args.workdir, "results.json")
    results = json.load(open(results_path)) if os.path.exists(results_path) else []
    numpy_env = dict(os.environ)
    numpy_env.pop("OPENBLAS_CORETYPE", None)
    numpy_env.pop("OPENBLAS_L2_SIZE", None)
    for samples, centres, projection, with_numpy in grid:
        train = os.path.join(args.workdir, f"train_{samples}.csv")
        generate(nullspace, train, samples, 1)
        # numpy holds N·K·D doubles several times over (gradients, design):
        # skip it where that would crowd a shared 24 GiB machine.
        row = run_case(
            nullspace, args.workdir, f"n{samples}_k{centres}_{projection}",
            f"data: {train}\nmethod: potential\nprojection: {projection}\n"
            f"model:\n  centres: {centres}\n", test,
            numpy_baseline("potential", train, test, projection)
            if with_numpy else None, numpy_env,
            numpy_bytes=8 * samples * centres * 7 * 3)
        if row is None:
            continue
        row.update({"samples": samples, "centres": centres,
                    "projection": projection})
        results = [r for r in results if not (r["samples"] == samples and
                   r["centres"] == centres and r["projection"] == projection)]
        results.append(row)
        json.dump(results, open(results_path, "w"), indent=1)
    table = markdown(results)
    print(table)
    if args.output:
        with open(args.output + ".table", "w") as f:
            f.write(table)
    if args.plot:
        plot(results, args.plot)
    return 0


def markdown(results):
    lines = ["| N | K | projection | path | ours s | ours CPU s | ours MiB | "
             "ours nUPE | numpy fit s | numpy MiB | numpy nUPE | speed-up |",
             "|---:|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(results, key=lambda r: (r["projection"], r["centres"], r["samples"])):
        numpy = ("| %.2f | %.0f | %.3e | %.1f× " % (
            r["numpy_seconds"], r["numpy_peak_mb"], r["numpy_nupe"],
            r["numpy_seconds"] / r["seconds"])) if "numpy_seconds" in r else "| – | – | – | – "
        lines.append("| %d | %d | %s | %s | %.2f | %.2f | %.0f | %.3e %s|" % (
            r["samples"], r["centres"], r["projection"], r["path"], r["seconds"],
            r.get("cpu_seconds", float("nan")), r["peak_mb"], r["nupe"], numpy))
    return "\n".join(lines) + "\n"


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for projection, marker in (("known", "o"), ("unknown", "^")):
        series = [r for r in results
                  if r["centres"] == 200 and r["projection"] == projection]
        series.sort(key=lambda r: r["samples"])
        if not series:
            continue
        ns = [r["samples"] for r in series]
        ax.loglog(ns, [r["seconds"] for r in series], marker + "-",
                  label=f"nullspace solve, projection {projection} "
                        "(whole process)")
        with_numpy = [r for r in series if "numpy_seconds" in r]
        ax.loglog([r["samples"] for r in with_numpy],
                  [r["numpy_seconds"] for r in with_numpy], marker + "--",
                  label=f"numpy fit, projection {projection} "
                        "(loading excluded)")
        if projection == "known":
            ref = series[-1]
            ax.loglog(ns, [ref["seconds"] * n / ref["samples"] for n in ns],
                      ":", color="gray", label="linear in N")
    ax.set_xlabel("samples N (7-link arm, D = 7, K = 200)")
    ax.set_ylabel("seconds")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
