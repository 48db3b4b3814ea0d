"""Learning from raw commands in Python: fit(method='component' |
'constraint'), model.predict (v(x)), model.projection (N(x), (n, D, D)) and
model.constraint (A(x), (n, k, D)), the model file round trip, bad input."""
import numpy as np
import pytest

import nullspace


def constant_constraint_data(dim=3, rows=1, samples=200, seed=4):
    """Noise-free motions u = N a under one constant k-row constraint."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(dim, dim)))
    a_rows = q[:, :rows].T
    projection = np.eye(dim) - a_rows.T @ a_rows
    x = rng.normal(size=(samples, dim))
    u = rng.normal(size=(samples, dim)) @ projection  # N symmetric
    return x, u, projection, a_rows


@pytest.mark.parametrize("dim,rows", [(3, 1), (4, 2)])
def test_constant_constraint_projection_is_exact(dim, rows):
    x, u, projection, a_rows = constant_constraint_data(dim, rows)
    model = nullspace.fit(x, u, method="constraint",
                          constraint={"form": "constant", "rows": rows})
    assert model.method == "constraint"
    assert model.outputs == ["projection", "constraint"]
    n_hat = model.projection(x)
    assert n_hat.shape == (len(x), dim, dim)
    assert np.max(np.abs(n_hat - projection)) < 1e-8
    a_hat = model.constraint(x)
    assert a_hat.shape == (len(x), rows, dim)
    # Orthonormal rows spanning the true rows' space.
    assert np.max(np.abs(a_hat[0] @ a_hat[0].T - np.eye(rows))) < 1e-10
    assert np.max(np.abs(a_hat[0].T @ a_hat[0] - a_rows.T @ a_rows)) < 1e-8
    # One point (D,) gives one (D, D).
    assert model.projection(x[0]).shape == (dim, dim)


def test_rows_auto_finds_two_rows():
    x, u, projection, _ = constant_constraint_data(4, 2)
    model = nullspace.fit(x, u, method="constraint",
                          constraint={"form": "constant", "rows": "auto"})
    assert model.hyperparameters["rows"] == 2
    assert np.max(np.abs(model.projection(x) - projection)) < 1e-8


def test_state_constraint_learns_the_parabola():
    train = nullspace.generate("parabola")
    test = nullspace.generate("parabola", seed=2)
    model = nullspace.fit(train["x"], train["u"], method="constraint",
                          constraint={"form": "state", "rows": 1})
    n_hat = model.projection(test["x"])
    # nPPE as docs/metrics.md: ‖N a − N̂ a‖² over the variance of N a.
    na = np.einsum("nij,nj->ni", test["N"], test["a"])
    error = na - np.einsum("nij,nj->ni", n_hat, test["a"])
    nppe = (error ** 2).sum() / (len(na) * na.var(0).sum())
    assert nppe < 1e-3


def test_component_predicts_v_of_the_ccl_toy():
    train = nullspace.generate("component_toy")
    test = nullspace.generate("component_toy", seed=2)
    assert "v" in train
    model = nullspace.fit(train["x"], train["u"], method="component")
    assert model.method == "component"
    assert "projection" not in model.outputs
    v_hat = model.predict(test["x"])
    assert v_hat.shape == test["v"].shape
    assert nullspace.nupe(test["v"], v_hat) < 0.01
    # v is the null-space part: the raw command's task part is removed.
    assert nullspace.nupe(test["v"], test["u"]) > 0.1


@pytest.mark.parametrize("method", ["component", "constraint"])
def test_model_file_round_trip(tmp_path, method):
    data = nullspace.generate("parabola" if method == "constraint"
                              else "component_toy")
    options = ({"constraint": {"form": "state", "rows": 1}}
               if method == "constraint" else {})
    model = nullspace.fit(data["x"], data["u"], method=method, **options)
    path = str(tmp_path / "model.json")
    model.save(path)
    loaded = nullspace.load(path)
    output = "projection" if method == "constraint" else "predict"
    assert loaded.outputs == model.outputs
    np.testing.assert_array_equal(getattr(loaded, output)(data["x"]),
                                  getattr(model, output)(data["x"]))


def test_bad_raw_input_is_a_value_error():
    x = np.random.default_rng(1).normal(size=(20, 2))
    with pytest.raises(ValueError, match="zero"):
        nullspace.fit(x, np.zeros((20, 2)), method="component")
    with pytest.raises(ValueError, match="zero"):
        nullspace.fit(x, np.zeros((20, 2)), method="constraint",
                      constraint={"form": "constant", "rows": 1})
    u = np.random.default_rng(2).normal(size=(20, 2))
    with pytest.raises(ValueError, match="below D"):
        nullspace.fit(x, u, method="constraint",
                      constraint={"form": "constant", "rows": 2})
    model = nullspace.fit(np.random.default_rng(3).normal(size=(20, 3)),
                          np.random.default_rng(4).normal(size=(20, 3)),
                          method="constraint",
                          constraint={"form": "constant", "rows": 1})
    with pytest.raises(ValueError, match="simulate needs a policy"):
        nullspace.simulate(model, "quadratic")
