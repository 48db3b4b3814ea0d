"""Shared fixtures: the command-line app, small data sets, CSV writing."""
import os
import pathlib

import numpy as np
import pytest

import nullspace

SOURCE_DIR = pathlib.Path(
    os.environ.get("NULLSPACE_SOURCE_DIR",
                   pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def app():
    """The `nullspace` binary of the same build (ctest sets NULLSPACE_APP)."""
    path = os.environ.get("NULLSPACE_APP")
    if path is None:
        path = pathlib.Path(nullspace.__file__).resolve().parents[2] / "nullspace"
    path = pathlib.Path(path)
    if not path.exists():
        pytest.skip("the nullspace app is not built")
    return str(path)


@pytest.fixture(scope="session")
def seed_train():
    return nullspace.generate("seed", trajectories=20, steps=30)


@pytest.fixture(scope="session")
def seed_test():
    return nullspace.generate("seed", trajectories=10, steps=30, seed=2)


def write_csv(path, data):
    """Writes a data dict in the interface's CSV format, values exact."""
    n, dim = data["x"].shape
    columns, blocks = [], []
    if "traj" in data:
        columns.append("traj")
        blocks.append([str(int(v)) for v in data["traj"]])
    if "t" in data:
        columns.append("t")
        blocks.append([repr(float(v)) for v in data["t"]])
    for key in ("x", "u"):
        for d in range(dim):
            columns.append("%s%d" % (key, d + 1))
            blocks.append([repr(float(v)) for v in data[key][:, d]])
    if "N" in data:
        for r in range(dim):
            for c in range(dim):
                columns.append("N%d_%d" % (r + 1, c + 1))
                blocks.append([repr(float(v)) for v in data["N"][:, r, c]])
    with open(path, "w") as out:
        out.write(",".join(columns) + "\n")
        for row in zip(*blocks):
            out.write(",".join(row) + "\n")
