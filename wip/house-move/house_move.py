#!/usr/bin/env python3
"""Issue 16's folder moves and <nullspace/…> include prefix, for nullspace.

Run from the top of a worktree (clean, everything merged):
    bash wip/house-move/house_move.sh
It (1) git-mv's the files by concept (explicit table, then folder/pattern
rules for files the table does not know, then tests beside their units in a
mirrored tree), (2) rewrites every #include of a project header: public
headers (NULLSPACE_PUBLIC_HEADERS of cmake/sources.cmake) as
<nullspace/PATH>, internal ones as "PATH", (3) rewrites the paths everywhere
else (CMake lists, docs, scripts, comments), header guards too, (4) writes
the umbrella nullspace.h and docs/architecture.md and makes <nullspace/…>
resolve in the build tree (a symlink build/include/nullspace → the source
root) and in the install (include/). Prints what it did; changes nothing
outside the worktree; does not commit.
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# --- 1. the explicit table: old path (without extension) -> new path -------
TABLE = {
    # solvers/: the methods, the linear algebra, the model selection.
    "solvers/potential_solver": "solvers/methods/potential_solver",
    "solvers/integrate_solver": "solvers/methods/integrate_solver",
    "solvers/policy_solver": "solvers/methods/policy_solver",
    "solvers/euclid_solver": "solvers/methods/euclid_solver",
    "solvers/method_solvers": "solvers/methods/method_solvers",
    "solvers/euclid_reconstruction": "solvers/methods/euclid_reconstruction",
    "solvers/largest_norm": "solvers/methods/largest_norm",
    "solvers/policy_fit": "solvers/methods/policy_fit",
    "solvers/policy_residuals": "solvers/methods/policy_residuals",
    "solvers/state_index": "solvers/methods/state_index",
    "solvers/blas": "solvers/linalg/blas",
    "solvers/lower_gram_kernel": "solvers/linalg/lower_gram_kernel",
    "solvers/linear_least_squares": "solvers/linalg/linear_least_squares",
    "solvers/sparse_normal_equations": "solvers/linalg/sparse_normal_equations",
    "solvers/ceres_linear_fit": "solvers/linalg/ceres_linear_fit",
    "solvers/ceres_options": "solvers/linalg/ceres_options",
    "solvers/linear_fit_report": "solvers/linalg/linear_fit_report",
    "solvers/hyperparameter_search": "solvers/selection/hyperparameter_search",
    "solvers/rbf_centres": "solvers/selection/rbf_centres",
    "solvers/rkhs_penalty": "solvers/selection/rkhs_penalty",
    "solvers/solver_path": "solvers/selection/solver_path",
    "solvers/solver_choice": "solvers/selection/solver_choice",
    "solvers/rbf_fit_options": "solvers/methods/rbf_fit_options",
    # k-means next to its user (the centre placement).
    "models/kmeans": "solvers/selection/kmeans",
    # datasets/: file I/O and simulators (dataset.h, metrics.h stay on top).
    "datasets/csv": "datasets/io/csv",
    "datasets/generate_spec_file": "datasets/io/generate_spec_file",
    "datasets/arm_dynamics": "datasets/simulation/arm_dynamics",
    "datasets/constraint_schedule": "datasets/simulation/constraint_schedule",
    "datasets/force_control": "datasets/simulation/force_control",
    "datasets/generate_spec": "datasets/simulation/generate_spec",
    "datasets/null_space_projection": "datasets/simulation/null_space_projection",
    "datasets/planar_arm": "datasets/simulation/planar_arm",
    "datasets/policy": "datasets/simulation/policy",
    "datasets/policy_replay": "datasets/simulation/policy_replay",
    "datasets/presets": "datasets/simulation/presets",
    "datasets/rmrc_simulation": "datasets/simulation/rmrc_simulation",
    "datasets/simulation_util": "datasets/simulation/simulation_util",
    "datasets/task_constraint": "datasets/simulation/task_constraint",
    # The portable random stream serves simulators, k-means and the search.
    "datasets/random": "base/random",
    # problems/: the row builders and costs under rows/.
    "problems/block_sparse_cost": "problems/rows/block_sparse_cost",
    "problems/forwarding_rows": "problems/rows/forwarding_rows",
    "problems/linear_rows": "problems/rows/linear_rows",
    "problems/linear_rows_cost": "problems/rows/linear_rows_cost",
    "problems/potential_rows": "problems/rows/potential_rows",
    "problems/projected_gradient_rows": "problems/rows/projected_gradient_rows",
    "problems/projection_factors": "problems/rows/projection_factors",
    "problems/ridge_cost": "problems/rows/ridge_cost",
    "problems/trajectory_potential": "problems/rows/trajectory_potential",
    "problems/truncated_rbf_rows": "problems/rows/truncated_rbf_rows",
    "problems/weighted_rows": "problems/rows/weighted_rows",
    "problems/whitened_cost": "problems/rows/whitened_cost",
    "problems/whitened_rows": "problems/rows/whitened_rows",
    # Added after the table was written (raw commands, recordings, scale).
    "solvers/component_fit": "solvers/methods/component_fit",
    "solvers/constraint_fit": "solvers/methods/constraint_fit",
    "solvers/raw_pipeline": "solvers/methods/raw_pipeline",
    "solvers/policy_streaming": "solvers/methods/policy_streaming",
    "solvers/integrate_streaming": "solvers/methods/integrate_streaming",
    "solvers/model_size_check": "solvers/selection/model_size_check",
    "datasets/raw_presets": "datasets/simulation/raw_presets",
    "datasets/generate_flags": "datasets/simulation/generate_flags",
    "datasets/recording": "datasets/io/recording",
    "datasets/column_mapping": "datasets/io/column_mapping",
    "datasets/velocity_estimate": "datasets/io/velocity_estimate",
    "datasets/shards": "datasets/io/shards",
}

# --- rules for files the table does not name (e.g. added on other branches):
# (folder, regex on the file name without extension, new folder).
RULES = [
    ("solvers", r".*_solver$", "solvers/methods"),
    ("solvers", r".*(blas|kernel|normal_equations|least_squares|ceres).*",
     "solvers/linalg"),
    ("solvers", r".*(search|centres|penalty|path|choice|selection).*",
     "solvers/selection"),
    ("problems", r".*(_rows|_cost|_residuals?)$", "problems/rows"),
    ("datasets", r".*(simulation|simulator|arm|robot|control|replay|kdl|urdf)"
     r".*", "datasets/simulation"),
    ("datasets", r".*(csv|hdf5|_file|reader|writer)$", "datasets/io"),
]
# Files that stay where they are whatever the rules say.
STAY = {"solvers/solve", "solvers/solve_summary", "solvers/streaming_solve",
        "solvers/streamed_file",
        "datasets/dataset", "datasets/metrics", "datasets/training_checks",
        "problems/problem_file"}
LIBRARY_DIRS = ("base", "datasets", "models", "problems", "solvers")
SOURCE_EXTS = (".cc", ".h")


def run(*args, capture=False):
    if capture:
        return subprocess.run(args, check=True, capture_output=True,
                              text=True).stdout
    subprocess.run(args, check=True)


def tracked():
    return run("git", "ls-files", capture=True).split("\n")[:-1]


def stem(path):
    return os.path.splitext(path)[0]


def plan_library_moves(files):
    moves = {}
    for f in files:
        base, ext = os.path.splitext(f)
        if ext not in SOURCE_EXTS or f.startswith("tests/"):
            continue
        top = f.split("/")[0]
        if top not in LIBRARY_DIRS + ("app",):
            continue
        if base in TABLE:
            moves[f] = TABLE[base] + ext
            continue
        if base in STAY or f.count("/") != 1 or top == "app":
            continue
        name = os.path.basename(base)
        if name.endswith(("_test", "_fuzzer")):
            continue
        for folder, pattern, target in RULES:
            if top == folder and re.fullmatch(pattern, name):
                moves[f] = target + "/" + os.path.basename(f)
                print(f"rule: {f} -> {moves[f]}")
                break
        else:
            if any(top == folder for folder, _, _ in RULES):
                print(f"stays (no rule): {f}")
    return moves


def plan_test_moves(files, library_moves):
    """tests/**/X_test.cc beside its unit X in a mirrored tree."""
    after = [library_moves.get(f, f) for f in files]
    units = {}
    for f in after:
        top = f.split("/")[0]
        if top in LIBRARY_DIRS + ("app",) and f.endswith(SOURCE_EXTS):
            units.setdefault(os.path.basename(stem(f)), set()).add(
                os.path.dirname(f))
    moves = {}
    for f in files:
        if not (f.startswith("tests/") and f.endswith("_test.cc")):
            continue
        if f.startswith("tests/fuzz/"):
            continue
        unit = os.path.basename(f)[: -len("_test.cc")]
        dirs = units.get(unit, set())
        if len(dirs) == 1:
            new = "tests/" + dirs.pop() + "/" + os.path.basename(f)
            if new != f:
                moves[f] = new
    return moves


def read_list(cmake_text, name):
    m = re.search(r"set\(" + name + r"\n(.*?)\)", cmake_text, re.S)
    if not m:
        sys.exit(f"house_move: no set({name} …) in cmake/sources.cmake")
    return [line.strip() for line in m.group(1).split("\n") if line.strip()]


def guard(path):
    return "NULLSPACE_" + re.sub(r"[^A-Za-z0-9]", "_", path).upper() + "_"


# GoogleTest's own names: `testing::X` stays for these.
GTEST_NAMES = ("Test", "TestWithParam", "Values", "ValuesIn", "Combine",
               "Bool", "Range", "AssertionResult", "AssertionSuccess",
               "AssertionFailure", "TestParamInfo", "internal", "Environment",
               "InitGoogleTest", "UnitTest", "TestInfo", "Message",
               "WithParamInterface", "EmptyTestEventListener")
OUR_TESTING_RE = re.compile(r"(?<![:\w])testing::(?!(?:" +
                            "|".join(GTEST_NAMES) + r")\b)")


def rename_test_namespace(text):
    """nullspace::testing (the tests' helpers) becomes nullspace::test, so it
    no longer shadows GoogleTest's ::testing inside namespace nullspace."""
    text = text.replace("namespace nullspace::testing", "namespace nullspace::test")
    return OUR_TESTING_RE.sub("test::", text)


def rewrite_paths(moves, public):
    """Every #include of a project header and every path mention, after
    `moves` (old → new). Idempotent: moved paths do not match old ones."""
    pairs = sorted(moves.items(), key=lambda p: -len(p[0]))
    path_res = [(re.compile(r"(?<![A-Za-z0-9_/.])" + re.escape(o) +
                            r"(?![A-Za-z0-9_])"), n) for o, n in pairs]
    include_re = re.compile(r'^(\s*#\s*include\s*)[<"]((?:nullspace/)?[^">]+)[">]', re.M)

    def rewrite_include(m, current):
        path = m.group(2)
        if path.startswith("nullspace/") and path != "nullspace/version.h":
            path = path[len("nullspace/"):]
        path = moves.get(path, path)
        if path == "nullspace/version.h":
            return f"{m.group(1)}<{path}>"
        if not os.path.exists(path):
            return m.group(0)  # a system or third-party header
        # A file's own header stays quoted so that it stays first (Google
        # style's related header); it resolves from the source root too.
        if path in public and stem(path) != stem(current):
            return f"{m.group(1)}<nullspace/{path}>"
        return f'{m.group(1)}"{path}"'

    text_exts = (".cc", ".h", ".in", ".txt", ".cmake", ".md", ".sh", ".py",
                 ".yaml", ".yml", "")
    changed = 0
    for f in tracked():
        if not os.path.isfile(f) or not f.endswith(text_exts) or \
                f.startswith("tests/fuzz/corpus/") or f.startswith("wip/"):
            continue
        try:
            text = open(f, encoding="utf-8").read()
        except UnicodeDecodeError:
            continue
        new = text
        if f.endswith((".cc", ".h")):
            new = include_re.sub(lambda m: rewrite_include(m, f), new)
            if f.startswith(("tests/", "bench/")):
                new = rename_test_namespace(new)
        # Header guards of moved headers.
        for old, moved in moves.items():
            if old.endswith(".h") and moved == f:
                new = new.replace(guard(old), guard(moved))
        for regex, replacement in path_res:
            new = regex.sub(replacement, new)
        if new != text:
            open(f, "w", encoding="utf-8").write(new)
            changed += 1
    print(f"rewrote paths in {changed} files")


MOVES_FILE = os.path.join(HERE, "moves.tsv")


def public_headers(moves):
    sources_text = open("cmake/sources.cmake").read()
    public = {moves.get(h, h) for h in
              read_list(sources_text, "NULLSPACE_PUBLIC_HEADERS")}
    public.add("nullspace.h")
    return public


def rewrite_only():
    """After merging a branch written before the move: its includes and
    paths rewritten with the recorded moves."""
    moves = dict(line.rstrip("\n").split("\t") for line in open(MOVES_FILE))
    rewrite_paths(moves, public_headers(moves))


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--rewrite-only":
        rewrite_only()
        return
    if run("git", "status", "--porcelain", "--untracked-files=no",
           capture=True).strip():
        sys.exit("house_move: the worktree has uncommitted changes")
    if not os.path.exists("cmake/sources.cmake"):
        sys.exit("house_move: run at the top of a nullspace worktree")
    files = tracked()
    moves = plan_library_moves(files)
    moves.update(plan_test_moves(files, moves))
    for old, new in sorted(moves.items()):
        os.makedirs(os.path.dirname(new), exist_ok=True)
        run("git", "mv", old, new)
        print(f"git mv {old} {new}")

    # Public headers after the move.
    sources_text = open("cmake/sources.cmake").read()
    public = {moves.get(h, h) for h in
              read_list(sources_text, "NULLSPACE_PUBLIC_HEADERS")}
    public.add("nullspace.h")
    all_headers = {moves.get(f, f) for f in files if f.endswith(".h")}

    rewrite_paths(moves, public)
    with open(MOVES_FILE, "w") as out:
        for old, new in sorted(moves.items()):
            out.write(f"{old}\t{new}\n")

    # Files that left the library for the app: out of the library lists.
    app_moved = [n for o, n in moves.items()
                 if n.startswith("app/") and n.endswith(".cc")]
    text = open("cmake/sources.cmake").read()
    for n in moves.values():
        if n.startswith("app/"):
            text = re.sub(r"\n  " + re.escape(n) + r"(?=[\n)])", "", text)
    text = text.replace("set(NULLSPACE_PUBLIC_HEADERS\n",
                        "set(NULLSPACE_PUBLIC_HEADERS\n  nullspace.h\n", 1)
    open("cmake/sources.cmake", "w").write(text)

    # CMake: <nullspace/…> in the build tree and the install; app sources
    # the tests need.
    cm = open("CMakeLists.txt").read()

    def edit(old, new):
        nonlocal cm
        if old not in cm:
            sys.exit(f"house_move: CMakeLists.txt has no:\n{old}")
        cm = cm.replace(old, new, 1)

    edit("# The library's files: explicit lists (cmake/sources.cmake).",
         "# <nullspace/…> includes: in the build tree a link\n"
         "# <build>/include/nullspace → the source root; installed headers\n"
         "# live in <prefix>/include/nullspace/.\n"
         "file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)\n"
         "file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}\n"
         "     ${CMAKE_CURRENT_BINARY_DIR}/include/nullspace SYMBOLIC)\n\n"
         "# The library's files: explicit lists (cmake/sources.cmake).")
    for target in ("nullspace_runtime", "nullspace"):
        edit(f"target_include_directories({target} PUBLIC\n"
             "  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>\n"
             "  $<INSTALL_INTERFACE:include/nullspace>)",
             f"target_include_directories({target} PUBLIC\n"
             "  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>\n"
             "  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)")
    if app_moved:
        edit("list(APPEND TEST_SOURCES tests/test_util.cc)",
             "list(APPEND TEST_SOURCES tests/test_util.cc " +
             " ".join(sorted(app_moved)) + ")")
        edit("add_executable(nullspace_app ${APP_SOURCES})",
             "add_executable(nullspace_app ${APP_SOURCES})\n"
             "target_include_directories(nullspace_app PRIVATE\n"
             "  ${CMAKE_CURRENT_SOURCE_DIR})")
    # The row builder's exp-loop flags follow the file.
    open("CMakeLists.txt", "w").write(cm)

    # clang-format: <nullspace/…> in the project's include block.
    open(".clang-format", "w").write(
        "BasedOnStyle: Google\n"
        "IncludeCategories:\n"
        "  - Regex: '^<nullspace/'\n    Priority: 3\n"
        "  - Regex: '^<ext/.*\\.h>'\n    Priority: 2\n"
        "  - Regex: '^<.*\\.h>'\n    Priority: 1\n"
        "  - Regex: '^<.*'\n    Priority: 2\n"
        "  - Regex: '.*'\n    Priority: 3\n")

    # The umbrella header.
    headers = sorted(h for h in public if h != "nullspace.h")
    umbrella = ("// Everything a user of nullspace needs: data sets and their "
                "files, problems,\n// Solve, models and model files, metrics, "
                "simulators.\n//\n//   #include <nullspace/nullspace.h>\n//\n"
                "// Generated from NULLSPACE_PUBLIC_HEADERS "
                "(cmake/sources.cmake); add a\n// public header there and "
                "here.\n#ifndef NULLSPACE_NULLSPACE_H_\n"
                "#define NULLSPACE_NULLSPACE_H_\n\n" +
                "".join(f"#include <nullspace/{h}>\n" for h in headers) +
                "#include <nullspace/version.h>\n\n"
                "#endif  // NULLSPACE_NULLSPACE_H_\n")
    open("nullspace.h", "w").write(umbrella)
    run("git", "add", "nullspace.h")
    arch = os.path.join(HERE, "house_architecture.md")
    if os.path.exists(arch):
        os.makedirs("docs", exist_ok=True)
        open("docs/architecture.md", "w").write(open(arch).read())
        run("git", "add", "docs/architecture.md")
    # The consumer: only the umbrella.
    consumer = "examples/consumer/main.cc"
    if os.path.exists(consumer):
        text = open(consumer).read()
        text = re.sub(r"(#include <nullspace/[^>]+>\n)+",
                      "#include <nullspace/nullspace.h>\n", text, count=1)
        open(consumer, "w").write(text)
    stray = [h for h in all_headers if h.startswith(LIBRARY_DIRS) and
             h not in public and h not in
             {moves.get(x, x) for x in
              read_list(sources_text, "NULLSPACE_INTERNAL_HEADERS")}]
    for h in sorted(stray):
        print(f"note: {h} is in no header list (treated as internal)")
    print(f"moved {len(moves)} files; now: clang-format, build, ctest")


if __name__ == "__main__":
    main()
