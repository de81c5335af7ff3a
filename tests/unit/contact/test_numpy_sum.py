"""``numpy_sum`` (compiled) is pairwise summation as numpy's ``loops_utils.h`` defines it (the plain
loop below 8 values, eight interleaved partial sums up to 128, the two halves split at a multiple of 8
beyond), bit for bit against a pure-Python transcription of that algorithm, and within round-off of the
exactly rounded sum (``math.fsum``); the patch fields that use it equal the numpy expressions they
replace, summed the same way.

The reference is the algorithm, not the installed numpy: a numpy release that sums differently would
not make these tests fail (the wear results rest on ``numpy_sum``, not on ``np.sum``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from turnout_wear.contact.normal._numpy_sum import numpy_sum
from turnout_wear.contact.normal.semi_hertz import _patch_cells, _patch_fields

LENGTHS = [*range(0, 300), 383, 384, 385, 1023, 1024, 1600, 1936, 4096, 8191, 8192, 8193, 20000, 100003]


def pairwise_reference(a) -> float:
    """Pairwise summation of a float64 sequence (numpy's ``pairwise_sum``), in Python floats."""
    a = [float(v) for v in np.asarray(a, dtype=np.float64).ravel()]

    def block(lo: int, n: int) -> float:
        if n < 8:
            res = 0.0
            for v in a[lo:lo + n]:
                res += v
            return res
        if n <= 128:
            r = a[lo:lo + 8]
            m = n - n % 8
            for i in range(8, m, 8):
                for j in range(8):
                    r[j] += a[lo + i + j]
            res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
            for v in a[lo + m:lo + n]:
                res += v
            return res
        n2 = n // 2
        n2 -= n2 % 8
        return block(lo, n2) + block(lo + n2, n - n2)

    return 0.0 + block(0, len(a))


def _bits(v) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def test_numpy_sum_is_pairwise_summation_at_every_length():
    rng = np.random.default_rng(12)
    for n in LENGTHS:
        for k in range(2 if n > 10000 else 4):
            x = rng.standard_normal(n) * 10 ** rng.uniform(-6, 6, n)
            if k == 1:
                x = np.abs(x)
            got = numpy_sum(x)
            assert _bits(got) == _bits(pairwise_reference(x)), n
            # pairwise summation errs by O(log n) roundings of the magnitudes summed
            assert abs(got - math.fsum(x)) <= 1e-15 * max(1.0, math.log2(max(n, 1))) * float(np.abs(x).sum()), n


@pytest.mark.parametrize("shape", [(40, 40), (44, 44), (7, 13), (1, 1), (25, 60), (300, 41)])
def test_numpy_sum_of_a_2d_array_sums_its_c_order(shape):
    rng = np.random.default_rng(shape[0] * 1000 + shape[1])
    for _ in range(30):
        x = np.abs(rng.standard_normal(shape)) * 1e6
        assert _bits(numpy_sum(x)) == _bits(pairwise_reference(x))


def test_numpy_sum_special_values():
    assert numpy_sum(np.zeros(0)) == 0.0
    assert math.isnan(numpy_sum(np.array([1.0, np.nan, 2.0])))
    assert numpy_sum(np.full(200, np.inf)) == np.inf


def test_patch_cells_equal_numpy_code():
    """The semi-Hertz patch pressure and area as the numpy code computed them from ``_patch_fields``
    (``shape * (N / (sum(shape dx) dy))`` and ``sum(2a) dy``, with pairwise sums)."""
    rng = np.random.default_rng(5)
    for ns, nx in ((40, 40), (7, 13), (1, 1), (60, 25)):
        for _ in range(20):
            a = rng.uniform(0.0, 8e-3, ns) * (rng.random(ns) > 0.2)
            a[0] = max(a[0], 1e-4)
            y = np.sort(rng.uniform(-5e-3, 5e-3, ns))
            dy, N = float(rng.uniform(1e-5, 5e-4)), float(rng.uniform(1e3, 1e5))
            shape, shape_dx, two_a, amax, nwide, x_trail, s_rail, y_rail = _patch_fields(a, y, nx, 0.02, 0.01,
                                                                                         math.cos(0.3))
            load = float(pairwise_reference(shape_dx) * dy)
            ref = (shape * (N / load), float(pairwise_reference(two_a) * dy), amax, nwide, x_trail, s_rail, y_rail)
            got = _patch_cells(a, y, nx, 0.02, 0.01, math.cos(0.3), N, dy)
            for r, g in zip(ref, got):
                assert np.array_equal(_bits(r), _bits(g))
