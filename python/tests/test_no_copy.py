"""fit reads float64, C-contiguous X, U, N in place (no copy) and copies other
layouts and dtypes once, with the same model either way."""
import sys

import numpy as np
import pytest

import nullspace
from nullspace import _nullspace


def address(array):
    return array.__array_interface__["data"][0]


def same_model(a, b, points):
    """Equal predictions and settings (the model files differ only in the
    solve's timings)."""
    return (np.array_equal(a.predict(points), b.predict(points))
            and a.hyperparameters == b.hyperparameters)


def test_float64_c_contiguous_arrays_are_read_in_place(seed_train):
    x, u, n = seed_train["x"], seed_train["u"], seed_train["N"]
    assert x.flags.c_contiguous and x.dtype == np.float64
    held = _nullspace._dataset_addresses(x, u, n)
    assert held == {"X": address(x), "U": address(u), "N": address(n)}


def test_other_layouts_and_dtypes_are_copied(seed_train):
    x, u, n = seed_train["x"], seed_train["u"], seed_train["N"]
    wide = np.zeros((len(x), 2 * x.shape[1]))
    wide[:, ::2] = x
    for name, array in [("float32", x.astype(np.float32)),
                        ("fortran", np.asfortranarray(x)),
                        ("strided", wide[:, ::2]),
                        ("big-endian", x.astype(">f8")),
                        ("int", np.rint(x * 100).astype(np.int64))]:
        held = _nullspace._dataset_addresses(array, u, n)
        assert held["X"] != address(array), name
        assert held["U"] == address(u) and held["N"] == address(n), name


def test_copied_inputs_give_the_model_of_in_place_ones(seed_train, seed_test):
    # float32 values are exact in float64, so both fits see the same numbers.
    x = seed_train["x"].astype(np.float32).astype(np.float64)
    u, n = seed_train["u"], seed_train["N"]
    options = {"model": {"centres": 20}}
    in_place = nullspace.fit(x, u, N=n, **options)
    converted = nullspace.fit(x.astype(np.float32), np.asfortranarray(u),
                              N=np.swapaxes(np.swapaxes(n, 1, 2).copy(), 1, 2),
                              **options)
    assert same_model(in_place, converted, seed_test["x"])


@pytest.mark.parametrize("method,options", [
    ("potential", {"projection": "known"}),
    ("potential", {"projection": "unknown"}),
    ("policy", {"projection": "known"}),
    ("euclid", {"solver": {"threads": 1}}),
])
def test_fit_never_writes_to_the_arrays_it_reads(tmp_path, seed_train, method,
                                                 options):
    # Read-only memory maps (PROT_READ): a write through the data set's
    # view would crash this test; fit must also find them in place.
    arrays = {}
    for key in ("x", "u", "N"):
        np.save(tmp_path / (key + ".npy"), seed_train[key])
        arrays[key] = np.load(tmp_path / (key + ".npy"), mmap_mode="r")
    x, u, n = arrays["x"], arrays["u"], arrays["N"]
    assert _nullspace._dataset_addresses(x, u, n) == {
        "X": address(x), "U": address(u), "N": address(n)}
    model = nullspace.fit(x, u, N=n, method=method,
                          model={"centres": 20} if method != "euclid" else None,
                          **options)
    reference = nullspace.fit(seed_train["x"], seed_train["u"],
                              N=seed_train["N"], method=method,
                              model={"centres": 20} if method != "euclid"
                              else None, **options)
    assert same_model(model, reference, seed_train["x"])
    for key in ("x", "u", "N"):
        assert np.array_equal(arrays[key], seed_train[key])


def test_the_arrays_are_released_after_fit(seed_train):
    x, u, n = (seed_train[k].copy() for k in ("x", "u", "N"))
    before = [sys.getrefcount(a) for a in (x, u, n)]
    model = nullspace.fit(x, u, N=n, model={"centres": 10})
    assert [sys.getrefcount(a) for a in (x, u, n)] == before
    del x, u, n  # the model holds no reference to its training data
    assert model.predict(seed_train["x"][:3]).shape == (3, 3)


def test_non_finite_values_name_the_argument_either_way(seed_train):
    x, u = seed_train["x"].copy(), seed_train["u"]
    x[7, 2] = np.nan
    for array in (x, np.asfortranarray(x), x.astype(np.float32)):
        with pytest.raises(ValueError,
                           match=r"^X\[7, 2\]: 'nan' is not a finite"):
            nullspace.fit(array, u)
    n = seed_train["N"].copy()
    n[4, 1, 2] = -np.inf
    with pytest.raises(ValueError, match=r"^N\[4, 1, 2\]: '-inf' is not"):
        nullspace.fit(seed_train["x"], u, N=n)
