"""Thread-safety: models are immutable, evaluations and solves release the
GIL (docs/python.md)."""
import threading

import numpy as np

import nullspace


def run_in_threads(functions):
    results = [None] * len(functions)
    barrier = threading.Barrier(len(functions))

    def run(i):
        barrier.wait()
        results[i] = functions[i]()

    threads = [threading.Thread(target=run, args=(i,))
               for i in range(len(functions))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def test_two_models_evaluated_at_once_match_one_at_a_time(seed_train):
    potential = nullspace.fit(seed_train["x"], seed_train["u"],
                              N=seed_train["N"])
    policy = nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"],
                           method="policy", model={"centres": 40})
    rng = np.random.default_rng(3)
    x = rng.uniform(-1, 1, size=(50000, 3))
    alone = [potential.predict(x), potential.potential(x), policy.predict(x)]
    together = run_in_threads([
        lambda: potential.predict(x), lambda: potential.potential(x),
        lambda: policy.predict(x), lambda: potential.predict(x)])
    assert np.array_equal(together[0], alone[0])
    assert np.array_equal(together[1], alone[1])
    assert np.array_equal(together[2], alone[2])
    assert np.array_equal(together[3], alone[0])


def test_two_fits_at_once_match_one_at_a_time(seed_train, seed_test):
    args = (seed_train["x"], seed_train["u"])
    alone = [nullspace.fit(*args, N=seed_train["N"]),
             nullspace.fit(*args, method="policy", projection="unknown")]
    together = run_in_threads([
        lambda: nullspace.fit(*args, N=seed_train["N"]),
        lambda: nullspace.fit(*args, method="policy", projection="unknown")])
    for a, b in zip(alone, together):
        assert a.hyperparameters == b.hyperparameters
        assert np.array_equal(a.predict(seed_test["x"]),
                              b.predict(seed_test["x"]))


def test_fit_releases_the_gil(seed_train):
    """Python code keeps running in another thread while a solve runs."""
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        nullspace.fit(seed_train["x"], seed_train["u"], N=seed_train["N"])
        during = ticks[0]
    finally:
        done.set()
        counter.join()
    assert during > 1000
