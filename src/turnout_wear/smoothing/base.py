"""Registry, dispatcher and the shared kernels of the smoothing methods.

Every smoother is a frozen dataclass registered in :data:`SMOOTHERS` (the contract:
:mod:`turnout_wear.registry`); its fields are its parameters
(in samples of the equidistant grid unless named otherwise) and ``apply(values, dx)`` returns a new
array. :func:`smooth` is the one entry point: ``smooth(values, dx, method="gaussian", sigma=2.0)``.

Ends of the record. The symmetric filters extend the data beyond each end by **point reflection**
about the end sample (``f[-k] = 2 f[0] - f[k]``). Any symmetric filter then leaves a straight line
exactly unchanged, including at the ends (a mirror reflection would bend a sloped line there); the
price is that the very end sample is returned unsmoothed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from turnout_wear.registry import Registry

#: The smoothing methods, chosen by name (scenario key ``smoothing.method``): every public module of
#: this package.
SMOOTHERS = Registry(
    "smoothing method",
    field="smoothing.method",
    params_field="smoothing.params",
    requires=("apply",),
    sources=("turnout_wear.smoothing",),
)


def check_values(values: Any, dx: float) -> np.ndarray:
    """Validate a curve sampled on an equidistant grid; returns a float64 copy.

    Raises
    ------
    ValueError
        Naming ``values`` (not 1-D, empty, non-finite) or ``dx`` (not positive and finite).
    """
    v = np.array(values, dtype=float, copy=True)
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"values must be a non-empty 1-D array, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"values holds a non-finite entry at index {int(np.flatnonzero(~np.isfinite(v))[0])}")
    if not (np.isfinite(dx) and dx > 0):
        raise ValueError(f"dx must be positive and finite, got {dx!r}")
    return v


def smooth(values: Any, dx: float, method: str = "adaptive_turnout", **params: Any) -> np.ndarray:
    """Smooth a wear curve sampled at spacing ``dx``.

    Parameters
    ----------
    values : array_like, shape (n,)
        Curve on an equidistant grid (any unit; the result has the same unit).
    dx : float
        Grid spacing (m), positive.
    method : str
        One of :data:`SMOOTHERS` (``none``, ``moving_average``, ``median``, ``gaussian``, ``vondrak``,
        ``adaptive_turnout``).
    **params
        Parameters of the method (see its class).

    Returns
    -------
    ndarray
        A new array; the input is not modified.

    Raises
    ------
    ScenarioError
        Unknown method, unknown or bad parameter (named in the message).
    ValueError
        Bad values or dx (named in the message).
    """
    return make_smoother(method, **params).apply(values, dx)


def make_smoother(method: str, **params: Any):
    """Instantiate the smoother ``method`` with ``params`` (:meth:`~turnout_wear.registry.Registry.build`:
    an unknown parameter is named, with the valid ones)."""
    return SMOOTHERS.build(method, params)


def odd_window(n: Any, name: str) -> int:
    """Validate a window length: an odd integer >= 1."""
    if isinstance(n, bool) or int(n) != n or n < 1 or int(n) % 2 == 0:
        raise ValueError(f"{name} must be an odd integer >= 1, got {n!r}")
    return int(n)


def check_bound(value: Any, name: str, low: float, *, strict: bool = True, unit: str = "") -> None:
    """Validate a smoother parameter: finite and ``> low`` (``strict``) or ``>= low``.

    Raises
    ------
    ValueError
        ``"{name} must be > {low}[ ({unit})], got {value!r}"`` (``>=`` when not ``strict``).
    """
    if not (np.isfinite(value) and (value > low if strict else value >= low)):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low:g}{f' ({unit})' if unit else ''}, "
                         f"got {value!r}")


@njit(cache=True)
def reflected(g, j, lo, hi):  # pragma: no cover - compiled
    """``g[j]`` with point reflection about ``g[lo]`` and ``g[hi - 1]`` outside ``[lo, hi)``."""
    if j < lo:
        return 2.0 * g[lo] - g[2 * lo - j]
    if j >= hi:
        return 2.0 * g[hi - 1] - g[2 * (hi - 1) - j]
    return g[j]


@njit(cache=True)
def convolve_range(g, w, lo, hi, out_lo, out_hi, out):  # pragma: no cover - compiled
    """Symmetric weights ``w`` (length 2r+1, summing to 1) applied to ``g`` on ``[out_lo, out_hi)``.

    Data come from ``[lo, hi)`` only, point-reflected at its ends (outputs outside ``[lo, hi)`` are the
    point-reflected extrapolation); every reflected index must fall inside ``[lo, hi)``.
    """
    r = (w.size - 1) // 2
    for i in range(out_lo, out_hi):
        if i - r >= lo and i + r < hi:
            acc = w[r] * g[i]
            for k in range(1, r + 1):
                acc += w[r + k] * (g[i - k] + g[i + k])
        else:
            acc = w[r] * reflected(g, i, lo, hi)
            for k in range(1, r + 1):
                acc += w[r + k] * (reflected(g, i - k, lo, hi) + reflected(g, i + k, lo, hi))
        out[i] = acc


@njit(cache=True)
def moving_average_full(g, window):  # pragma: no cover - compiled
    """Centred moving average of odd ``window`` with point-reflected ends (running sum, O(n))."""
    n = g.size
    out = np.empty(n)
    r = min((window - 1) // 2, n - 1)
    if r <= 0:
        out[:] = g
        return out
    acc = 0.0
    for j in range(-r, r + 1):
        acc += reflected(g, j, 0, n)
    out[0] = acc / (2 * r + 1)
    for i in range(1, n):
        acc += reflected(g, i + r, 0, n) - reflected(g, i - r - 1, 0, n)
        out[i] = acc / (2 * r + 1)
    return out


@njit(cache=True)
def median_full(g, window):  # pragma: no cover - compiled
    """Running median of odd ``window`` with point-reflected ends (sliding sorted buffer, O(n w))."""
    n = g.size
    out = np.empty(n)
    r = min((window - 1) // 2, n - 1)
    m = 2 * r + 1
    buf = np.empty(m)
    for k in range(m):
        buf[k] = reflected(g, k - r, 0, n)
    buf.sort()
    out[0] = buf[r]
    for i in range(1, n):
        old = reflected(g, i - r - 1, 0, n)
        new = reflected(g, i + r, 0, n)
        # remove `old`
        j = 0
        while buf[j] != old:
            j += 1
        while j < m - 1:
            buf[j] = buf[j + 1]
            j += 1
        # insert `new` into the first m - 1 sorted entries
        j = m - 1
        while j > 0 and buf[j - 1] > new:
            buf[j] = buf[j - 1]
            j -= 1
        buf[j] = new
        out[i] = buf[r]
    return out


def gaussian_weights(sigma: float, radius: int) -> np.ndarray:
    """Normalised Gaussian weights ``exp(-k^2 / (2 sigma^2))``, ``k = -radius..radius``."""
    k = np.arange(-radius, radius + 1, dtype=float)
    if sigma <= 0:
        w = (k == 0).astype(float)
    else:
        w = np.exp(-0.5 * (k / sigma) ** 2)
    return w / w.sum()
