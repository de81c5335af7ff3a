"""``numpy_sum`` (compiled) is numpy's ``np.sum`` of a float64 array bit for bit, for every length
(the plain loop below 8 values, the eight partial sums up to 128, the splits beyond, the 8192-value
buffers of numpy's reduction) and 2-D C-contiguous arrays; and the patch fields that use it equal the
numpy code they replace."""

from __future__ import annotations

import math

import numpy as np
import pytest

from turnout_wear.contact.normal._numpy_sum import numpy_sum
from turnout_wear.contact.normal.semi_hertz import _patch_cells, _patch_fields

LENGTHS = [*range(0, 300), 383, 384, 385, 1023, 1024, 1600, 1936, 4096, 8191, 8192, 8193, 20000, 100003]


def _bits(v) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def test_numpy_sum_equals_np_sum_every_length():
    rng = np.random.default_rng(12)
    for n in LENGTHS:
        for k in range(4):
            x = rng.standard_normal(n) * 10 ** rng.uniform(-6, 6, n)
            if k == 1:
                x = np.abs(x)
            assert _bits(numpy_sum(x)) == _bits(np.sum(x)), n


@pytest.mark.parametrize("shape", [(40, 40), (44, 44), (7, 13), (1, 1), (25, 60), (300, 41)])
def test_numpy_sum_equals_np_sum_2d(shape):
    rng = np.random.default_rng(shape[0] * 1000 + shape[1])
    for _ in range(30):
        x = np.abs(rng.standard_normal(shape)) * 1e6
        assert _bits(numpy_sum(x)) == _bits(x.sum()) == _bits(np.sum(x))


def test_numpy_sum_special_values():
    assert numpy_sum(np.zeros(0)) == 0.0
    assert math.isnan(numpy_sum(np.array([1.0, np.nan, 2.0])))
    assert numpy_sum(np.full(200, np.inf)) == np.inf


def test_patch_cells_equal_numpy_code():
    """The semi-Hertz patch pressure and area as the numpy code computed them from ``_patch_fields``."""
    rng = np.random.default_rng(5)
    for ns, nx in ((40, 40), (7, 13), (1, 1), (60, 25)):
        for _ in range(20):
            a = rng.uniform(0.0, 8e-3, ns) * (rng.random(ns) > 0.2)
            a[0] = max(a[0], 1e-4)
            y = np.sort(rng.uniform(-5e-3, 5e-3, ns))
            dy, N = float(rng.uniform(1e-5, 5e-4)), float(rng.uniform(1e3, 1e5))
            shape, shape_dx, two_a, amax, nwide, x_trail, s_rail, y_rail = _patch_fields(a, y, nx, 0.02, 0.01,
                                                                                         math.cos(0.3))
            load = float(shape_dx.sum() * dy)
            ref = (shape * (N / load), float(two_a.sum() * dy), amax, nwide, x_trail, s_rail, y_rail)
            got = _patch_cells(a, y, nx, 0.02, 0.01, math.cos(0.3), N, dy)
            for r, g in zip(ref, got):
                assert np.array_equal(_bits(r), _bits(g))
