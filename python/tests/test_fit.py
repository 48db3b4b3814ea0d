"""fit on arrays against `nullspace solve` on the same data as CSV, model
files, and input errors."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import nullspace
from conftest import write_csv


def solve_on_csv(app, tmp_path, data, method, options_yaml):
    write_csv(tmp_path / "train.csv", data)
    (tmp_path / "problem.yaml").write_text(
        "data: train.csv\nmethod: %s\n%soutput: model.json\n"
        % (method, options_yaml))
    run = subprocess.run([app, "solve", str(tmp_path / "problem.yaml")],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return nullspace.load(str(tmp_path / "model.json"))


def relative_difference(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


CASES = [
    # method, fit's options, the same options in the problem file, arrays
    ("potential", {}, "", ("x", "u", "N")),
    ("potential", {"projection": "unknown", "model": {"centres": 40}},
     "projection: unknown\nmodel: {centres: 40}\n", ("x", "u")),
    ("policy", {"projection": "known", "model": {"centres": 40}},
     "projection: known\nmodel: {centres: 40}\n", ("x", "u", "N")),
    # One solver thread: integrate's Ceres solve with several threads sums
    # in a varying order and stops after 19 or 21 iterations from one run of
    # `nullspace solve` to the next (1 in 8 differs at ~3e-8).
    ("integrate", {"integration": "euler", "solver": {"threads": 1}},
     "integration: euler\nsolver: {threads: 1}\n", ("x", "u", "traj", "t")),
    ("euclid", {"solver": {"threads": 1}}, "solver: {threads: 1}\n",
     ("x", "u", "N")),
]


@pytest.mark.parametrize("method,options,yaml,keys", CASES,
                         ids=[c[0] + "-" + "".join(c[3]) for c in CASES])
def test_fit_gives_the_model_of_solve(app, tmp_path, seed_train, seed_test,
                                      method, options, yaml, keys):
    data = {k: seed_train[k] for k in keys}
    model = nullspace.fit(data["x"], data["u"], N=data.get("N"),
                          method=method, traj=data.get("traj"),
                          t=data.get("t"), **options)
    reference = solve_on_csv(app, tmp_path, data, method, yaml)
    assert model.method == reference.method == method
    assert model.hyperparameters == reference.hyperparameters
    x = seed_test["x"]
    assert relative_difference(model.predict(x), reference.predict(x)) < 1e-8
    if "potential" in reference.outputs:
        phi, phi_ref = model.potential(x), reference.potential(x)
        assert relative_difference(phi - phi.mean(),
                                   phi_ref - phi_ref.mean()) < 1e-8


def test_save_and_load_round_trip_exactly(tmp_path, seed_train, seed_test):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"])
    model.save(str(tmp_path / "model.json"))
    loaded = nullspace.load(str(tmp_path / "model.json"))
    x = seed_test["x"]
    assert np.array_equal(loaded.predict(x), model.predict(x))
    assert np.array_equal(loaded.potential(x), model.potential(x))
    assert loaded.to_json() == model.to_json()
    assert loaded.hyperparameters == model.hyperparameters
    assert loaded.training == model.training
    assert json.loads(loaded.to_json())["format"] == "nullspace-model"


def test_pickle_round_trips(seed_train, seed_test):
    import pickle
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"])
    again = pickle.loads(pickle.dumps(model))
    assert np.array_equal(again.predict(seed_test["x"]),
                          model.predict(seed_test["x"]))
    assert again.report == model.report


def test_model_attributes(seed_train):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          model={"centres": 30})
    assert model.hyperparameters["centres"] == 30
    assert model.hyperparameters["width_auto"] is True
    assert model.projection_mode == "known"
    assert model.dim == 3 and model.type == "rbf_potential"
    assert model.converged
    assert "method: potential" in model.report
    assert model.outputs == ["predict", "potential"]
    # Outputs by name: the generic dispatch other model kinds extend.
    x = seed_train["x"][:5]
    assert np.array_equal(model.evaluate("predict", x), model.predict(x))
    assert model.predict(x[0]).shape == (3,)
    assert model.potential(x).shape == (5,)
    with pytest.raises(ValueError, match="has no projection"):
        model.projection(x)
    with pytest.raises(AttributeError):
        model.constraint


def test_policy_model_has_no_potential(seed_train):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          method="policy", model={"centres": 20, "width": 1})
    assert model.outputs == ["predict"]
    with pytest.raises(ValueError, match="has no potential"):
        model.potential(seed_train["x"])


def test_euclid_returns_its_reconstruction(seed_train):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          method="euclid")
    r = model.reconstruction
    assert r["columns"][:2] == ["x1", "x2"]
    assert r["x"].shape[1] == 3 and r["a"].shape == r["x"].shape


def test_nan_in_x_raises_value_error(seed_train):
    X = seed_train["x"].copy()
    X[7, 2] = np.nan
    with pytest.raises(ValueError, match=r"^X\[7, 2\]: 'nan' is not a finite"):
        nullspace.fit(X, seed_train["u"])
    U = seed_train["u"].copy()
    U[3, 0] = np.inf
    with pytest.raises(ValueError, match=r"^U\[3, 0\]: 'inf'"):
        nullspace.fit(seed_train["x"], U)
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          model={"centres": 10})
    with pytest.raises(ValueError, match=r"^X\[7, 2\]"):
        model.predict(X)


def test_shapes_and_dtypes_name_the_argument(seed_train):
    x, u, n = seed_train["x"], seed_train["u"], seed_train["N"]
    with pytest.raises(ValueError, match=r"^U: must have shape \(n, D\) = "):
        nullspace.fit(x, u[:, :2])
    with pytest.raises(ValueError, match=r"^N: must have shape \(n, D, D\)"):
        nullspace.fit(x, u, N=n[:10])
    with pytest.raises(ValueError, match=r"^X: must have shape \(n, D\)"):
        nullspace.fit(x[:, 0], u)
    with pytest.raises(ValueError, match=r"^X: must be an array of real"):
        nullspace.fit(x.astype(str), u)
    with pytest.raises(ValueError, match=r"^traj: is required by method"):
        nullspace.fit(x, u, method="integrate")
    with pytest.raises(ValueError, match=r"^traj\[0\]: '0.5' is not an int"):
        nullspace.fit(x, u, method="integrate", traj=np.full(len(x), 0.5))
    model = nullspace.fit(x, u, N=n, model={"centres": 10})
    with pytest.raises(ValueError, match=r"^X: must have shape \(n, D\)"):
        model.predict(x[:, :2])


def test_degenerate_inputs_are_value_errors():
    with pytest.raises(ValueError, match="^data: no samples to learn from"):
        nullspace.fit(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"^X: must have at least one column"):
        nullspace.fit(np.zeros((5, 0)), np.zeros((5, 0)))
    with pytest.raises(ValueError, match=r"^X: must have shape \(n, D\), not \(\)"):
        nullspace.fit(3.0, 1.0)
    with pytest.raises(ValueError, match=r"^X: must have shape \(n, D\), not \(\)"):
        nullspace.fit(np.array(3.0), np.array(1.0))
    with pytest.raises(ValueError, match="^X: must be an array of real"):
        nullspace.fit(np.ones((3, 3)) * 1j, np.ones((3, 3)))
    with pytest.raises(ValueError, match="^options: 'projection' must be"):
        # A value cannot smuggle in other keys.
        nullspace.fit(np.ones((3, 3)), np.ones((3, 3)),
                      projection="known\nmethod: policy")


def test_integer_trajectory_ids_of_any_dtype(seed_train):
    data = {k: seed_train[k] for k in ("x", "u", "traj")}
    models = [nullspace.fit(data["x"], data["u"], method="integrate",
                            traj=data["traj"].astype(dtype),
                            solver={"threads": 1}, model={"centres": 20})
              for dtype in (np.int64, np.int32, np.uint16, float)]
    for m in models[1:]:
        assert np.array_equal(m.predict(data["x"]), models[0].predict(data["x"]))


def test_other_layouts_and_dtypes_are_converted(seed_train):
    x, u, n = seed_train["x"], seed_train["u"], seed_train["N"]
    model = nullspace.fit(x, u, N=n, model={"centres": 20})
    fortran = nullspace.fit(np.asfortranarray(x), u[::1], N=n,
                            model={"centres": 20})
    assert np.array_equal(model.predict(x), fortran.predict(x))
    assert np.array_equal(model.predict(x), model.predict(x.T.copy().T))
    assert np.array_equal(model.predict(x.astype(np.float32)),
                          model.predict(x.astype(np.float32).astype(float)))
    assert np.array_equal(model.predict(x.tolist()), model.predict(x))


def cli_error(app, tmp_path, problem, data=None):
    if data is not None:
        write_csv(tmp_path / "train.csv", data)
    (tmp_path / "problem.yaml").write_text(problem)
    run = subprocess.run([app, "solve", str(tmp_path / "problem.yaml")],
                         capture_output=True, text=True)
    assert run.returncode == 1
    return run.stderr.strip()


@pytest.mark.parametrize("options,yaml", [
    ({"model": {"width": -1}}, "model: {width: -1}\n"),
    ({"solver": {"loss": "l1"}}, "solver: {loss: l1}\n"),
    ({"projection": "sometimes"}, "projection: sometimes\n"),
    ({"modle": {"width": 1}}, "modle: {width: 1}\n"),
    ({"model": {"centres": 0}}, "model: {centres: 0}\n"),
])
def test_option_errors_are_the_command_lines(app, tmp_path, seed_train,
                                             options, yaml):
    with pytest.raises(ValueError) as error:
        nullspace.fit(seed_train["x"], seed_train["u"], **options)
    cli = cli_error(app, tmp_path,
                    "data: train.csv\nmethod: potential\n" + yaml)
    # error: /…/problem.yaml:3:9: 'model.width' must be … — the same text
    # after the place (fit's options are not a file with lines).
    assert str(error.value).startswith("options: ")
    assert cli.endswith(str(error.value)[len("options: "):]), cli


def test_data_errors_are_the_command_lines(app, tmp_path, seed_train):
    data = {k: seed_train[k] for k in ("x", "u")}
    data["u"] = np.zeros_like(data["u"])
    with pytest.raises(ValueError) as error:
        nullspace.fit(data["x"], data["u"])
    cli = cli_error(app, tmp_path, "data: train.csv\nmethod: potential\n", data)
    assert str(error.value).startswith("data: every action u is zero")
    assert cli.endswith(str(error.value)[len("data: "):]), cli


def test_data_key_is_refused(seed_train):
    with pytest.raises(ValueError, match="the data are the arrays"):
        nullspace.fit(seed_train["x"], seed_train["u"], data="train.csv")


def test_output_option_writes_the_model_file(tmp_path, seed_train):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          model={"centres": 10},
                          output=str(tmp_path / "m.json"))
    assert nullspace.load(str(tmp_path / "m.json")).to_json() == model.to_json()


def test_report_goes_to_logging_not_stdout(seed_train, caplog, capfd):
    with caplog.at_level("INFO", logger="nullspace"):
        nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                      model={"centres": 10})
    messages = [r.getMessage() for r in caplog.records if r.name == "nullspace"]
    assert any(m.startswith("method: potential") for m in messages)
    assert any(m.startswith("training fit:") for m in messages)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_metrics(seed_test):
    a = seed_test["a"]
    assert nullspace.nupe(a, a) == 0.0
    assert nullspace.nupe(a, np.zeros_like(a)) == pytest.approx(
        np.sum(a * a) / (len(a) * np.sum(a.var(axis=0))))
    assert nullspace.ncpe(a, a, seed_test["N"]) == 0.0
    phi = seed_test["phi"]
    assert nullspace.potential_error(phi, phi + 3.0) == pytest.approx(0, abs=1e-12)
    with pytest.raises(ValueError, match="^estimate: must have shape"):
        nullspace.nupe(a, a[:5])
    with pytest.raises(ValueError):
        nullspace.nupe(np.ones((10, 3)), np.zeros((10, 3)))  # zero variance


def test_evaluate_gives_the_command_lines_metrics(app, tmp_path, seed_train,
                                                  seed_test):
    model = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                          model={"centres": 30})
    model.save(str(tmp_path / "m.json"))
    test = dict(seed_test)
    columns = write_test_csv(tmp_path / "test.csv", test)
    run = subprocess.run([app, "evaluate", "--model", str(tmp_path / "m.json"),
                          "--data", str(tmp_path / "test.csv")],
                         capture_output=True, text=True, check=True)
    cli = dict(line.split() for line in run.stdout.splitlines())
    ours = nullspace.evaluate(model, test["x"], A=test["a"], N=test["N"],
                              phi=test["phi"])
    assert ours["samples"] == int(cli["samples"]) == len(columns[0])
    for name in ("nUPE", "nCPE", "potential_error"):
        assert ours[name] == pytest.approx(float(cli[name]), rel=1e-6)
    with pytest.raises(ValueError, match="has no ground truth"):
        nullspace.evaluate(model, test["x"])


def write_test_csv(path, data):
    """x, N, a, phi columns (exact values)."""
    n, dim = data["x"].shape
    names, columns = [], []
    for key in ("x", "a"):
        for d in range(dim):
            names.append("%s%d" % (key, d + 1))
            columns.append(data[key][:, d])
    for r in range(dim):
        for c in range(dim):
            names.append("N%d_%d" % (r + 1, c + 1))
            columns.append(data["N"][:, r, c])
    names.append("phi")
    columns.append(data["phi"])
    with open(path, "w") as out:
        out.write(",".join(names) + "\n")
        for row in zip(*columns):
            out.write(",".join(repr(float(v)) for v in row) + "\n")
    return columns


def test_progress_lines_go_to_logging(tmp_path):
    # In a fresh interpreter: the first-draw delay is read once per process.
    script = tmp_path / "progress.py"
    script.write_text(
        "import logging, nullspace\n"
        "records = []\n"
        "class Keep(logging.Handler):\n"
        "    def emit(self, record):\n"
        "        records.append((record.levelname, record.getMessage()))\n"
        "log = logging.getLogger('nullspace')\n"
        "log.addHandler(Keep())\n"
        "log.setLevel(logging.DEBUG)\n"
        "d = nullspace.generate('seed', trajectories=20, steps=30)\n"
        "nullspace.fit(d['x'], d['u'], N=d['N'])\n"
        "for level, message in records:\n"
        "    print(level, message)\n")
    env = dict(os.environ, NULLSPACE_PROGRESS_DELAY="0")
    run = subprocess.run([sys.executable, str(script)], env=env,
                         capture_output=True, text=True, check=True)
    lines = run.stdout.splitlines()
    assert any(line.startswith("INFO solve: hyper-parameter search")
               for line in lines), run.stdout
    assert "\r" not in run.stderr and "search" not in run.stderr, run.stderr
