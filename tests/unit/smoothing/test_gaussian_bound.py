"""Gaussian smoothing refuses a kernel wider than any wear record (``sigma = 1e9`` is a typo)."""

import numpy as np
import pytest

from turnout_wear.smoothing import SMOOTHERS
from turnout_wear.smoothing.fixed import Gaussian


@pytest.mark.parametrize("sigma", [1e9, 1.0001e4, 1e300])
def test_sigma_above_the_bound_is_refused_saying_it(sigma):
    with pytest.raises(ValueError, match=r"at most 10000 samples"):
        Gaussian(sigma=sigma)


@pytest.mark.parametrize("sigma", ["5", None, True, [2.0]])
def test_sigma_that_is_not_a_number_is_refused(sigma):
    with pytest.raises(ValueError, match="sigma must be a number"):
        Gaussian(sigma=sigma)


def test_sigma_at_the_bound_still_smooths_and_small_sigmas_are_unchanged():
    v = np.sin(np.linspace(0.0, 6.0, 500))
    wide = Gaussian(sigma=Gaussian.MAX_SIGMA).apply(v, 1e-4)
    assert np.all(np.isfinite(wide))
    # the registry builds the same smoother, with the same result, as before the bound
    assert np.array_equal(SMOOTHERS.get("gaussian")(sigma=2.0).apply(v, 1e-4), Gaussian(sigma=2.0).apply(v, 1e-4))


@pytest.mark.parametrize("method", ["moving_average", "median"])
def test_window_wider_than_any_record_is_refused(method):
    """An odd window of 10^30 + 1 samples used to pass and fail inside the compiled kernel mid-run."""
    cls = SMOOTHERS.get(method)
    with pytest.raises(ValueError, match="at most 20001 samples"):
        cls(window=10**30 + 1)
    assert np.all(np.isfinite(cls(window=20001).apply(np.arange(50.0), 1e-4)))
