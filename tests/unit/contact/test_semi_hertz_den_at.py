"""The compiled Boussinesq integrals of the semi-Hertz models (``_den_at``, ``_den_at_many``) give the
floats of the plain triple loop bit for bit: the loops are only rearranged for vectorisation, every
value is the same IEEE operation and every sum keeps its order. The reference below is that loop in
pure Python (``math.sqrt`` is correctly rounded, ``math.log`` is the C library's, as in the compiled
code). Where numba uses Intel's SVML (``icc_rt`` installed), the vectorised loop takes SVML's ``log``,
which may differ from the C library's in the last bit: there the comparison is to round-off."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from turnout_wear.contact.normal.semi_hertz import (
    _COS2,
    _COS26,
    _DTHETA,
    _DTHETA6,
    _SIN,
    _SIN6,
    _den_at,
    _den_at_many,
)

QUADRATURES = {"16 nodes": (_SIN, _COS2, _DTHETA), "6 nodes": (_SIN6, _COS26, _DTHETA6)}


def _den_reference(y, dy, a, yev, sin_t, cos2_t, dtheta) -> np.ndarray:
    """``int int sqrt(a^2 - x^2) / r dA`` over the strips at every ``yev`` (m^2): the straightforward
    loop over points, strips and nodes (the formula of ``_den_at``'s docstring)."""
    den = np.zeros(len(yev))
    for e, ye in enumerate(yev):
        s = 0.0
        for yj, aj in zip(y.tolist(), a.tolist()):
            if aj <= 0.0:
                continue
            lo_y = yj - 0.5 * dy - ye
            hi_y = yj + 0.5 * dy - ye
            if lo_y >= 0.0:
                p, q, across = hi_y, lo_y, False
            elif hi_y <= 0.0:
                p, q, across = -lo_y, -hi_y, False
            else:
                p, q, across = hi_y, -lo_y, True
            acc = 0.0
            for st, c2, dt in zip(sin_t.tolist(), cos2_t.tolist(), dtheta.tolist()):
                ax = max(aj * st, 1e-150)
                ax2 = ax * ax
                if across:
                    v = math.log((p + math.sqrt(p * p + ax2)) * (q + math.sqrt(q * q + ax2)) / ax2)
                else:
                    v = math.log((p + math.sqrt(p * p + ax2)) / (q + math.sqrt(q * q + ax2)))
                acc += c2 * v * dt
            s += 2.0 * aj * aj * acc
        den[e] = s
    return den


def _cases(n: int):
    """Random strip patches (some strips of zero length) with evaluation points inside them, on strip
    boundaries and outside."""
    rng = np.random.default_rng(20240518)
    for _ in range(n):
        ns = int(rng.integers(1, 45))
        dy = float(10 ** rng.uniform(-5, -3.5))
        y = float(rng.uniform(-1e-2, 1e-2)) + (np.arange(ns) + 0.5) * dy
        a = np.sqrt(np.maximum(rng.uniform(-0.2, 1.0, ns), 0.0)) * 10 ** rng.uniform(-3.5, -2)
        ne = int(rng.integers(1, 14))
        yev = np.concatenate([y[rng.integers(0, ns, ne)] + rng.choice([0.0, 0.5 * dy, -0.5 * dy, 1e-9], ne),
                              rng.uniform(y[0] - 1e-2, y[-1] + 1e-2, 2)])
        yield y, dy, a, yev


@pytest.mark.parametrize("quad", QUADRATURES.values(), ids=QUADRATURES.keys())
@pytest.mark.parametrize("kernel", [_den_at, _den_at_many], ids=["_den_at", "_den_at_many"])
def test_den_at_is_the_plain_loop_bit_for_bit(kernel, quad):
    for y, dy, a, yev in _cases(150):
        got = kernel(y, dy, a, yev, *quad)
        ref = _den_reference(y, dy, a, yev, *quad)
        if numba.config.USING_SVML:
            np.testing.assert_allclose(got, ref, rtol=1e-13, atol=0.0)
        else:
            assert np.array_equal(got.view(np.uint64), ref.view(np.uint64))


def test_den_at_hertzian_strips_positive_and_symmetric():
    """On a symmetric patch the integral is symmetric about its centre and largest there."""
    ns, b = 40, 4e-3
    dy = 2 * b / ns
    y = -b + (np.arange(ns) + 0.5) * dy
    a = 5e-3 * np.sqrt(np.maximum(1.0 - (y / b) ** 2, 0.0))
    yev = np.array([0.0, -b, b, -2 * b, 2 * b])
    for kernel in (_den_at, _den_at_many):
        d = kernel(y, dy, a, yev, *QUADRATURES["16 nodes"])
        assert np.all(d > 0.0)
        assert d[1] == pytest.approx(d[2], rel=1e-12) and d[3] == pytest.approx(d[4], rel=1e-12)
        assert d[0] > d[1] > d[3]
