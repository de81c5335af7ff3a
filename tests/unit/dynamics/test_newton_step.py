"""The static equilibrium's Newton step: minimum-norm on the stiff subspace, and on one BLAS thread."""

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

from turnout_wear.dynamics.simulate import _FREE_MODE_RCOND, _newton_step


def _stiff_with_free_modes(n=220, free=3, seed=0):
    """A symmetric matrix with ``free`` zero singular values (free motions) and its null space."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    s = np.concatenate([np.geomspace(1e4, 1e-2, n - free), np.zeros(free)])
    return (q * s) @ q.T, q[:, n - free:]


def test_step_solves_the_stiff_part_and_gives_free_motions_nothing():
    J, null = _stiff_with_free_modes()
    r = J @ np.random.default_rng(1).normal(size=J.shape[0])  # a residual in the range of J
    step = _newton_step(J, r)
    np.testing.assert_allclose(J @ step, -r, atol=1e-8 * np.abs(r).max())
    assert np.abs(null.T @ step).max() < 1e-10 * np.abs(step).max()
    assert _FREE_MODE_RCOND < 1e-6


def test_step_runs_on_one_blas_thread_and_keeps_the_processs_setting(monkeypatch):
    """The SVD is taken with OpenBLAS limited to one thread (no contention with the wear loop's other
    processes), and the enclosing setting is back afterwards."""
    J, _ = _stiff_with_free_modes(seed=2)
    r = np.random.default_rng(3).normal(size=J.shape[0])
    seen = []
    lstsq = np.linalg.lstsq

    def recording(*args, **kwargs):
        seen.append([p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"])
        return lstsq(*args, **kwargs)

    monkeypatch.setattr(np.linalg, "lstsq", recording)
    with threadpool_limits(limits=2, user_api="blas"):
        before = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
        step = _newton_step(J, r)
        after = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
    assert seen and all(n == 1 for n in seen[0])
    assert after == before
    ref = lstsq(J, -r, rcond=_FREE_MODE_RCOND)[0]
    np.testing.assert_allclose(step, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
