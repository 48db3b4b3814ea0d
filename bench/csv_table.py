"""Reading nullspace CSV files into numpy columns, for the Python baselines
(bench/numpy_baseline.py, bench/ccl_baseline.py).

  table = load("train.csv")          # {column name: 1-D array}
  x = columns(table, "x", dim)       # (n, dim) from x1 … x{dim}
"""
import numpy as np


def load(path):
    """Reads a nullspace CSV into a dict of columns (comments skipped)."""
    with open(path) as f:
        for header_index, line in enumerate(f):
            if not line.startswith("#"):
                break
    names = [name.strip() for name in line.strip().split(",")]
    data = np.loadtxt(path, delimiter=",", skiprows=header_index + 1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(names)}


def columns(table, prefix, dim):
    """The (n, dim) array of columns prefix1 … prefix{dim}."""
    return np.stack([table[f"{prefix}{d + 1}"] for d in range(dim)], axis=1)
