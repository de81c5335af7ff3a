"""Synthetic turnout-like wear curves, with a known truth, for testing and tuning the smoothers.

A switch-rail wear distribution across the rail head is a few smooth bumps (the contact bands of the
different wheels and passages) cut off by a step where the switch rail's top is machined (the cut
side is lower and not touched). Simulated wear adds jagged noise inside the worn band, from the
discretisation of the contact patches; outside it the simulated wear is exactly zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SyntheticCurve:
    """A synthetic wear curve.

    Attributes
    ----------
    x : ndarray
        Equidistant abscissa (m).
    truth : ndarray
        Noise-free wear depth (m).
    noisy : ndarray
        ``truth`` plus noise (m).
    edge_index : int or None
        Index of the first sample after the machined step (None if no step).
    sigma : float
        Noise standard deviation (m).
    """

    x: np.ndarray
    truth: np.ndarray
    noisy: np.ndarray
    edge_index: int | None
    sigma: float

    @property
    def dx(self) -> float:
        """Grid spacing (m)."""
        return float(self.x[1] - self.x[0])


def turnout_wear_curve(
    rng: np.random.Generator,
    n: int = 800,
    width: float = 0.07,
    peak: float = 1e-4,
    noise: float = 0.03,
    n_bumps: int | None = None,
    step: bool = True,
    cut_level: tuple[float, float] = (0.4, 1.0),
    band_start_step: bool = False,
) -> SyntheticCurve:
    """Draw one synthetic curve.

    Parameters
    ----------
    rng : numpy.random.Generator
        Random source.
    n : int
        Number of samples.
    width : float
        Length of the record (m).
    peak : float
        Largest depth (m).
    noise : float
        Noise standard deviation relative to ``peak``, applied inside the worn band.
    n_bumps : int, optional
        Number of wear bumps (default: 1-3 at random).
    step : bool
        Cut the wear off with a machined step.
    cut_level : (float, float)
        The step sits where the wear lies in this range of its maximum (so the step height is drawn
        from it).
    band_start_step : bool
        Also start the worn band abruptly (the end of a contact band): the wear before a point drawn
        in the first half of the worn band is set to zero.
    """
    x = np.linspace(0.0, width, n)
    k = int(rng.integers(1, 4)) if n_bumps is None else int(n_bumps)
    truth = np.zeros(n)
    for _ in range(k):
        c = rng.uniform(0.25, 0.75) * width
        w = rng.uniform(0.04, 0.15) * width
        truth += rng.uniform(0.3, 1.0) * np.exp(-0.5 * ((x - c) / w) ** 2)
    edge = None
    if step:
        # The cut sits where the wear is still substantial, so the step is a real feature.
        lo, hi = cut_level
        cand = np.flatnonzero((truth >= lo * truth.max()) & (truth <= hi * truth.max()))
        edge = int(cand[int(rng.integers(0, cand.size))]) if cand.size else n // 2
        edge = min(max(edge, n // 10), n - n // 10)
        truth[edge:] = 0.0
    if band_start_step:
        worn = np.flatnonzero(truth > 0.05 * truth.max())
        start = int(worn[0] + rng.uniform(0.1, 0.5) * (worn[-1] - worn[0]))
        truth[:start] = 0.0
    truth *= peak / truth.max()
    band = truth > 1e-3 * peak
    noisy = truth + np.where(band, noise * peak * rng.standard_normal(n), 0.0)
    noisy = np.maximum(noisy, 0.0)
    return SyntheticCurve(x=x, truth=truth, noisy=noisy, edge_index=edge, sigma=noise * peak)


def edge_position(values: np.ndarray, edge_index: int, search: int = 20) -> float:
    """Fractional index where ``values`` falls through the mid-level of a step down at ``edge_index``.

    The mid-level is half the value just before the step (``values`` is a curve cut to zero after
    the step). Returns the linearly interpolated crossing nearest to ``edge_index`` (NaN if none).
    """
    lo = max(edge_index - search, 1)
    hi = min(edge_index + search, values.size - 1)
    level = 0.5 * np.median(values[max(edge_index - 6, 0) : edge_index - 1])
    best = np.nan
    for i in range(lo, hi):
        a, b = values[i - 1], values[i]
        if a >= level > b:
            pos = (i - 1) + (a - level) / (a - b)
            if np.isnan(best) or abs(pos + 0.5 - edge_index) < abs(best + 0.5 - edge_index):
                best = pos
    # The true step lies between samples edge_index - 1 and edge_index: its crossing is at edge - 0.5.
    return best + 0.5 if not np.isnan(best) else np.nan


def edge_width(values: np.ndarray, edge_index: int, search: int = 30) -> float:
    """Width (samples) over which ``values`` falls from 90 % to 10 % of the level before the step."""
    top = np.median(values[max(edge_index - 6, 0) : edge_index - 1])
    seg = values[max(edge_index - search, 0) : min(edge_index + search, values.size)]
    idx = np.arange(seg.size)
    above90 = idx[seg >= 0.9 * top]
    below10 = idx[seg <= 0.1 * top]
    if above90.size == 0 or below10.size == 0:
        return np.nan
    last90 = above90[above90 < search].max() if np.any(above90 < search) else 0
    first10 = below10[below10 >= last90].min() if np.any(below10 >= last90) else seg.size
    return float(first10 - last90)
