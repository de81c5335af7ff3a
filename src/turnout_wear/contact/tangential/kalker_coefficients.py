"""Kalker's creep coefficients C11, C22, C23 and C33 of the linear theory of rolling contact.

Table E.3 of Kalker (1990), *Three-dimensional elastic bodies in rolling contact*, interpolated as in
CONTACT's ``linrol`` (Vollebregt): linearly in ``g`` (``g = a/b`` for ``a <= b``, ``g = b/a`` otherwise),
then ``1/C`` by the quadratic through ``nu = 0, 0.25, 0.5`` (Lagrange). Outside the table (``g < 0.101``)
Kalker's slender-ellipse asymptotes (Kalker 1990, App. E; used in CONTACT) are used::

    a/b = g -> 0:  C11 = pi^2 / (4 (1 - nu)),  C22 = pi^2 / 4,
                   C23 = pi sqrt(g) / (3 (1 - nu)) (1 + nu (ln(16/g) - 5)),
                   C33 = pi^2 / (16 (1 - nu) g)
    b/a = g -> 0:  L = ln(16 / g^2),
                   C11 = 2 pi / ((L - 2 nu) g) (1 + (3 - ln 4) / (L - 2 nu)),
                   C22 = 2 pi / g (1 + (1 - nu)(3 - ln 4) / ((1 - nu) L + 2 nu)) / ((1 - nu) L + 2 nu),
                   C23 = 2 pi / (3 g^1.5 ((1 - nu) L - 2 + 4 nu))

C33 (not in CONTACT's table) comes from ``data/kalker/kalker_c33.csv``; for ``b/a < 0.1`` it is held at
its ``b/a = 0.1`` value (simplification: no asymptote used there).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

_NU_NODES = (0.0, 0.25, 0.5)
#: Below this ``g`` (smaller semi-axis over larger) the slender-ellipse asymptotes replace the table.
G_TABLE_MIN = 0.101
_KEY_LE, _KEY_GE = "a_le_b_g_is_a_over_b", "a_ge_b_g_is_b_over_a"


@dataclass(frozen=True)
class CreepCoefficients:
    """Kalker's dimensionless creep coefficients for one ellipse ratio and Poisson's ratio."""

    C11: float
    C22: float
    C23: float
    C33: float


def _read_table(name: str, ncoef: int) -> dict[str, np.ndarray]:
    text = resources.files("turnout_wear.data.kalker").joinpath(name).read_text()
    rows = list(csv.reader(text.splitlines()))[1:]
    out: dict[str, list[list[float]]] = {"a_le_b_g_is_a_over_b": [], "a_ge_b_g_is_b_over_a": []}
    for row in rows:
        if not row:
            continue
        out[row[0]].append([float(v) for v in row[1:]])
    res = {}
    for key, vals in out.items():
        arr = np.array(vals)
        order = np.argsort(arr[:, 0])
        arr = arr[order]
        # shape (ng, ncoef, 3 nu) with g in column 0 removed
        res[key] = arr
    assert all(r.shape[1] == 1 + 3 * ncoef for r in res.values())
    return res


@lru_cache(maxsize=1)
def _tables() -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    return _read_table("kalker_creep_coefficients.csv", 3), _read_table("kalker_c33.csv", 1)


@lru_cache(maxsize=4)
def _rows(name: str, key: str) -> tuple[list[float], list[list[float]]]:
    tab = _tables()[0 if name == "c3" else 1][key]
    return [float(v) for v in tab[:, 0]], [[float(v) for v in row[1:]] for row in tab]


@lru_cache(maxsize=1)
def c3_table_array() -> tuple[np.ndarray, int]:
    """The C11, C22, C23 table as one float array for compiled code: ``(tab, nle)``.

    Rows ``0:nle`` are the ``a <= b`` case (``g = a/b``), rows ``nle:`` the ``a > b`` case (``g = b/a``),
    each ascending in ``g``; column 0 is ``g``, column ``1 + 3 k + j`` coefficient ``k`` (C11, C22, C23)
    at Poisson's ratio ``_NU_NODES[j]``: the values :func:`_interp_table` reads.
    """
    gs_le, vals_le = _rows("c3", _KEY_LE)
    gs_ge, vals_ge = _rows("c3", _KEY_GE)
    tab = np.array([[g, *v] for g, v in zip(gs_le + gs_ge, vals_le + vals_ge)], dtype=np.float64)
    tab.flags.writeable = False  # shared by every caller
    return tab, len(gs_le)


@lru_cache(maxsize=8)
def _nu_weights(nu: float) -> tuple[float, float, float]:
    """Quadratic Lagrange weights of the table's three Poisson ratios at ``nu`` (one material per run)."""
    n0, n1, n2 = _NU_NODES
    return (
        (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2)),
        (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2)),
        (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1)),
    )


def _interp_table(name: str, key: str, g: float, nu: float, ncoef: int) -> list[float]:
    """Linear in ``g``, then quadratic Lagrange in ``nu`` on ``1/C`` (scalar code: called per contact)."""
    gs, vals = _rows(name, key)
    i = 0
    while i < len(gs) - 2 and g > gs[i + 1]:
        i += 1
    f = (g - gs[i]) / (gs[i + 1] - gs[i])
    f = min(max(f, 0.0), 1.0)
    lo, hi = vals[i], vals[i + 1]
    w = _nu_weights(nu)
    out = []
    for k in range(ncoef):
        inv = 0.0
        for j in range(3):
            c = lo[3 * k + j] + f * (hi[3 * k + j] - lo[3 * k + j])
            inv += w[j] / c
        out.append(1.0 / inv)
    return out


def kalker_coefficients(a: float, b: float, nu: float = 0.3, *, c33: bool = True) -> CreepCoefficients:
    """Kalker's creep coefficients for semi-axes ``a`` (rolling) and ``b`` (across).

    Parameters
    ----------
    a, b : float
        Semi-axes (any consistent length unit; only ``a/b`` matters).
    nu : float
        Poisson's ratio, in ``[0, 0.5]``.
    c33 : bool
        False: leave ``C33`` out (NaN), for callers that need only C11, C22, C23 (FASTSIM's
        flexibilities, once per contact).

    Returns
    -------
    CreepCoefficients
        Dimensionless C11, C22, C23, C33 (Kalker 1990, Table E.3; see module docstring).
    """
    a = float(a)
    b = float(b)
    if not (math.isfinite(a) and math.isfinite(b)) or a <= 0.0 or b <= 0.0:
        raise ValueError(f"semi-axes a, b must be positive, got a={a!r}, b={b!r}")
    nu = float(nu)
    if not (0.0 <= nu <= 0.5):
        raise ValueError(f"nu must lie in [0, 0.5] for Kalker's table, got {nu!r}")
    if a <= b:
        g = a / b
        key = _KEY_LE
    else:
        g = b / a
        key = _KEY_GE
    if g < G_TABLE_MIN:
        c11, c22, c23, c33 = _asymptotes(g, nu, a <= b)
        if c33 is None:
            c33 = _interp_table("c33", key, 0.1, nu, 1)[0]
        return CreepCoefficients(c11, c22, c23, c33)
    c11, c22, c23 = _interp_table("c3", key, g, nu, 3)
    if not c33:
        return CreepCoefficients(c11, c22, c23, math.nan)
    (c33_,) = _interp_table("c33", key, g, nu, 1)
    return CreepCoefficients(c11, c22, c23, c33_)


def _asymptotes(g: float, nu: float, a_le_b: bool) -> tuple[float, float, float, float | None]:
    """Kalker's slender-ellipse asymptotes (Kalker 1990, App. E)."""
    pi = math.pi
    if a_le_b:
        c11 = pi**2 / (4.0 * (1.0 - nu))
        c22 = pi**2 / 4.0
        c23 = pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
        c33 = pi**2 / (16.0 * (1.0 - nu) * g)
        return c11, c22, c23, c33
    L = math.log(16.0 / g**2)
    ln4 = math.log(4.0)
    c11 = 2.0 * pi / ((L - 2.0 * nu) * g) * (1.0 + (3.0 - ln4) / (L - 2.0 * nu))
    d = (1.0 - nu) * L + 2.0 * nu
    c22 = 2.0 * pi / g * (1.0 + (1.0 - nu) * (3.0 - ln4) / d) / d
    c23 = 2.0 * pi / (3.0 * g**1.5 * ((1.0 - nu) * L - 2.0 + 4.0 * nu))
    return c11, c22, c23, None
