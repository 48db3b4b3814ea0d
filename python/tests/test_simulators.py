"""generate and simulate: the command line's simulators, arrays out."""
import subprocess

import numpy as np
import pytest

import nullspace


def read_csv(path):
    with open(path) as f:
        columns = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    return {name: table[:, i] for i, name in enumerate(columns)}


@pytest.mark.parametrize("preset,flags,cli", [
    ("seed", {"trajectories": 5, "steps": 7, "seed": 4},
     ["--trajectories", "5", "--steps", "7", "--seed", "4"]),
    ("arm", {"links": 4, "constraints": ["hand_x", "none"], "noise": 0.01},
     ["--links", "4", "--constraints", "hand_x,none", "--noise", "0.01"]),
    ("toy", {"samples": 50, "policy": "limit_cycle"},
     ["--samples", "50", "--policy", "limit_cycle"]),
])
def test_generate_gives_the_data_of_the_command_line(app, tmp_path, preset,
                                                     flags, cli):
    data = nullspace.generate(preset, **flags)
    subprocess.run([app, "generate", preset, "--output",
                    str(tmp_path / "d.csv")] + cli, check=True,
                   capture_output=True)
    table = read_csv(tmp_path / "d.csv")
    n, dim = data["x"].shape
    for d in range(dim):
        assert np.array_equal(data["x"][:, d], table["x%d" % (d + 1)])
        assert np.array_equal(data["u"][:, d], table["u%d" % (d + 1)])
        assert np.array_equal(data["a"][:, d], table["a%d" % (d + 1)])
        for c in range(dim):
            assert np.array_equal(data["N"][:, d, c],
                                  table["N%d_%d" % (d + 1, c + 1)])
    if "traj" in table:
        assert np.array_equal(data["traj"], table["traj"])
        assert data["traj"].dtype == np.int64


def test_generate_errors_are_the_command_lines(app, tmp_path):
    for preset, flags, cli in [
            ("toy", {"trajectories": 3}, ["--trajectories", "3"]),
            ("seed", {"links": 4}, ["--links", "4"]),
            ("plane", {}, []),
            ("arm", {"gravity": 9.8}, ["--gravity", "9.8"])]:
        with pytest.raises(ValueError) as error:
            nullspace.generate(preset, **flags)
        run = subprocess.run([app, "generate", preset, "--output",
                              str(tmp_path / "d.csv")] + cli,
                             capture_output=True, text=True)
        assert run.returncode == 1
        assert run.stderr.strip() == "error: " + str(error.value)
    with pytest.raises(ValueError, match="--trajectorie is not a flag"):
        nullspace.generate("seed", trajectorie=3)
    with pytest.raises(ValueError, match="needs a preset"):
        nullspace.generate()


def test_generate_from_a_spec_file(app, tmp_path):
    spec = tmp_path / "arm.yaml"
    spec.write_text("arm: {lengths: [1, 0.8, 0.5, 0.3]}\ntrajectories: 3\n"
                    "steps: 5\n")
    run = subprocess.run([app, "generate", "--spec", str(spec), "--seed", "7",
                          "--output", str(tmp_path / "d.csv")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    data = nullspace.generate(spec=spec, seed=7)
    table = read_csv(tmp_path / "d.csv")
    assert data["x"].shape == (15, 4)
    assert np.array_equal(data["u"][:, 3], table["u4"])


def test_simulate_replays_the_learnt_policy(seed_train):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"])
    result = nullspace.simulate(model, tasks="rmrc", duration=0.5)
    run = result["rmrc"]
    assert set(result) == {"rmrc"}
    assert run["task_met"]
    # The quadratic is learnt exactly: the arm moves as with the truth.
    assert run["max_joint_difference"] < 1e-4
    assert run["policy_effect_max"] > 0.1
    assert run["true"]["q"].shape == (51, 3)
    assert np.max(np.abs(run["learnt"]["q"] - run["true"]["q"])) == \
        pytest.approx(run["max_joint_difference"], rel=1, abs=1e-4)
    with pytest.raises(ValueError, match="unknown task 'walk'"):
        nullspace.simulate(model, tasks=["walk"])
    toy = nullspace.generate("toy", samples=100)
    with pytest.raises(ValueError, match="has dimension 2"):
        nullspace.simulate(nullspace.fit(toy["x"], toy["u"], method="policy"))
