"""Fixed-window smoothers: none, moving average, median, Gaussian.

Windows are in samples of the equidistant grid (the paper's convention); ends are point-reflected
(see :mod:`turnout_wear.smoothing.base`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from turnout_wear.errors import ScenarioError
from turnout_wear.smoothing.base import (
    SMOOTHERS,
    check_bound,
    check_values,
    convolve_range,
    gaussian_weights,
    median_full,
    moving_average_full,
    odd_window,
)

#: Largest accepted window (samples) of the fixed-window smoothers: a wear record has hundreds to
#: thousands of samples, so a wider window is a typo (and beyond 2^63 the compiled kernels cannot take it).
MAX_WINDOW = 20001


def _bounded_window(window) -> int:
    """An odd window of at most :data:`MAX_WINDOW` samples; beyond, a :class:`ScenarioError` (a typed
    ``ValueError``) naming the parameter."""
    w = odd_window(window, "window")
    if w > MAX_WINDOW:
        raise ScenarioError("window", f"{w:g} samples is wider than any wear record; at most {MAX_WINDOW} samples")
    return w


@SMOOTHERS.register("none")
@dataclass(frozen=True)
class NoSmoothing:
    """Return a copy of the data."""

    name: ClassVar[str] = "none"
    #: what it stands in for: the raw wear distribution, whose noise the paper's smoothing removes
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'Smoothing methods for turnout rail wear' "
        "(the unsmoothed, jagged wear distribution that the smoothing methods are compared against).",
    )

    def apply(self, values, dx: float) -> np.ndarray:
        """A copy of ``values``."""
        return check_values(values, dx)


@SMOOTHERS.register("moving_average")
@dataclass(frozen=True)
class MovingAverage:
    """Centred moving average over ``window`` samples (odd): ``v_i = mean(u_{i-r..i+r})``.

    Reference: Smith S.W. (1997) The Scientist and Engineer's Guide to Digital Signal Processing,
    ch. 15 (moving average filters) - the paper's ref. 36 class of method.
    """

    window: int = 9

    name: ClassVar[str] = "moving_average"
    references: ClassVar[tuple[str, ...]] = (
        "Smith S.W. (1997) The Scientist and Engineer's Guide to Digital Signal Processing, ch. 15.",
    )

    def __post_init__(self) -> None:
        _bounded_window(self.window)

    def apply(self, values, dx: float) -> np.ndarray:
        """Smoothed copy of ``values``."""
        v = check_values(values, dx)
        return moving_average_full(v, int(self.window))


@SMOOTHERS.register("median")
@dataclass(frozen=True)
class Median:
    """Running median over ``window`` samples (odd).

    Reference: Tukey J.W. (1977) Exploratory Data Analysis, Addison-Wesley (running medians).
    """

    window: int = 9

    name: ClassVar[str] = "median"
    references: ClassVar[tuple[str, ...]] = ("Tukey J.W. (1977) Exploratory Data Analysis. Addison-Wesley.",)

    def __post_init__(self) -> None:
        _bounded_window(self.window)

    def apply(self, values, dx: float) -> np.ndarray:
        """Smoothed copy of ``values``."""
        v = check_values(values, dx)
        return median_full(v, int(self.window))


@SMOOTHERS.register("gaussian")
@dataclass(frozen=True)
class Gaussian:
    """Gaussian kernel smoothing: weights ``exp(-k^2 / (2 sigma^2))`` for ``|k| <= truncate sigma``.

    ``sigma`` is in samples; the weights are normalised to sum to one.
    Reference: Haddad R.A., Akansu A.N. (1991) A class of fast Gaussian binomial filters for speech
    and image processing. IEEE Trans. Signal Process. 39, 723-727.
    """

    sigma: float = 2.0
    truncate: float = 3.0

    #: Largest accepted ``sigma`` (samples). A wear record has hundreds to thousands of samples; a kernel
    #: wider than the record flattens it to its mean (``sigma = 1e9`` is a typo, not a smoothing).
    MAX_SIGMA: ClassVar[float] = 1e4

    name: ClassVar[str] = "gaussian"
    references: ClassVar[tuple[str, ...]] = (
        "Haddad R.A., Akansu A.N. (1991) A class of fast Gaussian binomial filters for speech and "
        "image processing. IEEE Trans. Signal Process. 39, 723-727.",
    )

    def __post_init__(self) -> None:
        if isinstance(self.sigma, bool) or not isinstance(self.sigma, int | float | np.number):
            raise ValueError(f"sigma must be a number of samples, got {self.sigma!r}")
        check_bound(self.sigma, "sigma", 0.0, strict=False, unit="samples")
        if self.sigma > self.MAX_SIGMA:
            raise ScenarioError("sigma", f"{self.sigma:g} samples is wider than any wear record; at most "
                                f"{self.MAX_SIGMA:g} samples (the record itself has hundreds to thousands)")
        if isinstance(self.truncate, bool) or not isinstance(self.truncate, int | float | np.number):
            raise ValueError(f"truncate must be a number, got {self.truncate!r}")
        check_bound(self.truncate, "truncate", 0.0)

    def apply(self, values, dx: float) -> np.ndarray:
        """Smoothed copy of ``values``."""
        v = check_values(values, dx)
        n = v.size
        r = min(int(self.truncate * self.sigma + 0.5), n - 1)
        out = np.empty(n)
        convolve_range(v, gaussian_weights(float(self.sigma), r), 0, n, 0, n, out)
        return out
