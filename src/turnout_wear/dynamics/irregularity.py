"""Track irregularities: from a file or synthesised from a standard spectrum.

Representation: positions ``x`` (m) and an array ``(n, 2, 2)`` of the lateral (index 0) and vertical
(index 1) deviation of the left (0) and right (1) rail (m). They displace the rails seen by the wheels
(contact lookup and penetration); the support springs are unaffected (the deviation is geometric).

Spectra: the German high-speed track spectra (low and high interference), one-sided PSD in
m^2/(rad/m) of the track's vertical level and lateral alignment, as used throughout Chinese
vehicle-track dynamics (e.g. Zhai, *Vehicle-Track Coupled Dynamics*, 2020, Sec. 3.2)::

    S_v(W) = A_v W_c^2 / ((W^2 + W_r^2)(W^2 + W_c^2)),   S_a(W) = A_a W_c^2 / ((W^2 + W_r^2)(W^2 + W_c^2))

low interference ``A_v = 4.032e-7, A_a = 2.119e-7`` m rad; high interference ``A_v = 1.080e-6,
A_a = 6.125e-7``; ``W_c = 0.8246, W_r = 0.0206`` rad/m. Synthesis by the spectral representation
``u(x) = sum_k sqrt(2 S(W_k) dW) cos(W_k x + phi_k)`` with random phases (variance ``int S dW``).
Simplification: both rails get the same level and alignment (no cross-level or gauge irregularity).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from turnout_wear.errors import ScenarioError

#: Literature of the synthesised spectra (``summary.json`` lists it for runs that use them).
REFERENCES = (
    "Zhai W. (2020) Vehicle-Track Coupled Dynamics: Theory and Applications. Springer, Sec. 3.2 "
    "(German high-speed track irregularity spectra, low and high interference).",
)

#: Positions per block of the harmonic sum in :func:`synthesise`.
SYNTH_BLOCK = 128

SPECTRA = {
    "german_low": {"Av": 4.032e-7, "Aa": 2.119e-7, "Wc": 0.8246, "Wr": 0.0206},
    "german_high": {"Av": 1.080e-6, "Aa": 6.125e-7, "Wc": 0.8246, "Wr": 0.0206},
}


def german_psd(W, kind: str = "german_low", direction: str = "vertical") -> np.ndarray:
    """One-sided PSD (m^2 / (rad/m)) at spatial angular frequencies ``W`` (rad/m)."""
    if kind not in SPECTRA:
        raise ScenarioError("irregularity", f"unknown spectrum {kind!r} (valid: {', '.join(SPECTRA)})")
    p = SPECTRA[kind]
    A = p["Av"] if direction == "vertical" else p["Aa"]
    W = np.asarray(W, float)
    return A * p["Wc"] ** 2 / ((W**2 + p["Wr"] ** 2) * (W**2 + p["Wc"] ** 2))


def synthesise(x, kind: str = "german_low", wavelengths=(1.0, 120.0), n: int = 2000, seed: int = 0):
    """Irregularity of both rails along ``x`` from a standard spectrum.

    Parameters
    ----------
    x : array_like
        Positions (m), increasing.
    kind : {"german_low", "german_high"}
    wavelengths : (float, float)
        Shortest and longest wavelength synthesised (m).
    n : int
        Number of harmonics.
    seed : int
        Random phases.

    Returns
    -------
    x, irr : ndarray, ndarray (n, 2, 2)
    """
    x = np.asarray(x, float)
    lo, hi = wavelengths
    if not (0 < lo < hi):
        raise ScenarioError("irregularity.wavelengths", "need 0 < shortest < longest")
    W = np.linspace(2 * np.pi / hi, 2 * np.pi / lo, n)
    dW = W[1] - W[0]
    rng = np.random.default_rng(seed)
    irr = np.zeros((x.size, 2, 2))
    for d, direction in enumerate(("lateral", "vertical")):
        amp = np.sqrt(2.0 * german_psd(W, kind, direction) * dW)
        ph = rng.uniform(0, 2 * np.pi, n)
        u = np.empty(x.size)
        # in blocks of positions: the same per-position sums (bit for bit) at a fraction of the memory
        # traffic of one (positions x harmonics) array
        for a in range(0, x.size, SYNTH_BLOCK):
            xb = x[a:a + SYNTH_BLOCK]
            u[a:a + SYNTH_BLOCK] = (amp[None, :] * np.cos(np.outer(xb, W) + ph[None, :])).sum(axis=1)
        irr[:, 0, d] = u
        irr[:, 1, d] = u
    return x, irr


def read_irregularity(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a CSV with header ``x_m, left_y_mm, left_z_mm, right_y_mm, right_z_mm``.

    Raises
    ------
    ScenarioError
        On a missing column, a non-numeric value or non-increasing ``x_m``.
    """
    path = Path(path)
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    cols = ("x_m", "left_y_mm", "left_z_mm", "right_y_mm", "right_z_mm")
    if not rows or any(c not in rows[0] for c in cols):
        raise ScenarioError("irregularity", f"needs columns {', '.join(cols)}", str(path))
    try:
        a = np.array([[float(r[c]) for c in cols] for r in rows])
    except ValueError as exc:
        raise ScenarioError("irregularity", f"non-numeric value: {exc}", str(path)) from None
    if a.shape[0] < 2 or np.any(np.diff(a[:, 0]) <= 0):
        raise ScenarioError("irregularity", "x_m must increase", str(path))
    irr = np.zeros((a.shape[0], 2, 2))
    irr[:, 0, 0], irr[:, 0, 1], irr[:, 1, 0], irr[:, 1, 1] = (a[:, 1:5] * 1e-3).T
    return a[:, 0], irr
