"""The compiled pieces of the Hertz model give the floats of the Python/numpy code they replace, bit for
bit: the Newton iteration for the axis ratio (with scipy's elliptic integrals called from compiled code)
against :func:`_elliptic_factors_reference`, and the strip patch (``elliptic_strip_patch``, the
``hertz`` normal model) against the numpy expressions kept below."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

# pairwise summation transcribed from its definition (not the installed numpy's np.sum)
from test_numpy_sum import pairwise_reference  # same directory: pytest puts it on the path

from turnout_wear.contact.normal import NORMAL_MODELS
from turnout_wear.contact.normal.hertz import (
    _elliptic_factors,
    _elliptic_factors_reference,
    elliptic_strip_patch,
    hertz,
)
from turnout_wear.contact.patch import ContactPatch, ContactPoint


def _bits(v) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).view(np.uint64)


def _same(p: ContactPatch, q: ContactPatch) -> None:
    for f in dataclasses.fields(ContactPatch):
        u, v = getattr(p, f.name), getattr(q, f.name)
        if isinstance(u, np.ndarray):
            assert u.shape == v.shape and np.array_equal(_bits(u), _bits(v)), f.name
        elif isinstance(u, float):
            assert _bits(u) == _bits(v), f.name
        else:
            assert u == v, f.name


def _strip_patch_numpy(a, b, N, ns, nx, pressure, angle=0.0, model="hertz", penetration=0.0) -> ContactPatch:
    """``elliptic_strip_patch`` as numpy expressions (the implementation before it was compiled)."""
    dy = 2.0 * b / ns
    y = -b + (np.arange(ns) + 0.5) * dy
    half = a * np.sqrt(np.maximum(1.0 - (y / b) ** 2, 0.0))
    i = (np.arange(nx) + 0.5) / nx
    x = -half[:, None] + 2.0 * half[:, None] * i[None, :]
    rho2 = (x / a) ** 2 + (y[:, None] / b) ** 2
    inside = np.maximum(1.0 - rho2, 0.0)
    shape = np.sqrt(inside) if pressure == "hertz" else inside
    dxs = 2.0 * half / nx
    load = float(pairwise_reference(shape * dxs[:, None]) * dy)
    p = shape * (N / load)
    return ContactPatch(N=N, y=y, dy=dy, x_lead=half.copy(), x_trail=-half, p=p, a=a, b=b, angle=angle,
                        model=model, penetration=penetration)


def test_elliptic_factors_compiled_equal_reference():
    rng = np.random.default_rng(7)
    A = 10 ** rng.uniform(-3, 4, 3000)
    B = np.concatenate([10 ** rng.uniform(-3, 4, 2000), A[2000:] * (1.0 + 10 ** rng.uniform(-11, -1, 1000))])
    for a_, b_ in zip(A.tolist(), B.tolist()):
        assert np.array_equal(_bits(_elliptic_factors(a_, b_)), _bits(_elliptic_factors_reference(a_, b_)))


def test_elliptic_factors_closed_form_limits():
    """Circle: ``g = 1``, ``K = E = pi/2``; Hertz's defining ratio ``(E/g^2 - K)/(K - E) = B/A``."""
    assert _elliptic_factors(3.0, 3.0) == (1.0, math.pi / 2.0, math.pi / 2.0)
    for r in (1.5, 4.0, 30.0, 500.0):
        g, K, E = _elliptic_factors(1.0, r)
        assert (E / g**2 - K) / (K - E) == pytest.approx(r, rel=1e-10)


@pytest.mark.parametrize("pressure", ["hertz", "parabolic"])
@pytest.mark.parametrize("ns, nx", [(40, 40), (1, 1), (7, 13), (44, 44), (25, 60)])
def test_strip_patch_equals_numpy(pressure, ns, nx):
    rng = np.random.default_rng(ns * 100 + nx)
    for _ in range(20):
        a, b = (float(v) for v in 10 ** rng.uniform(-4, -1.5, 2))
        N = float(rng.uniform(1e2, 2e5))
        _same(elliptic_strip_patch(a, b, N, ns=ns, nx=nx, pressure=pressure, angle=0.2, penetration=1e-5),
              _strip_patch_numpy(a, b, N, ns, nx, pressure, angle=0.2, penetration=1e-5))


def test_hertz_model_equals_strip_patch_with_rail_coordinates():
    """The ``hertz`` model builds its patch at once; before, the strip patch was copied with the rail
    coordinates by ``dataclasses.replace``."""
    model = NORMAL_MODELS.build("hertz")
    rng = np.random.default_rng(11)
    for _ in range(50):
        cp = ContactPoint(side="right", rail_index=int(rng.integers(0, 2)), y_wheel=0.0, z_wheel=0.0,
                          y_rail=float(rng.uniform(-0.04, 0.04)), z_rail=0.0, s_rail=float(rng.uniform(-0.05, 0.05)),
                          angle=float(rng.uniform(-0.3, 1.2)), rolling_radius=0.46, gap=0.0,
                          curv_wheel_lat=float(rng.uniform(-2.0, 30.0)), curv_rail_lat=float(rng.uniform(3.0, 100.0)),
                          curv_wheel_roll=float(rng.uniform(1.5, 2.5)))
        N = float(rng.uniform(5e3, 1.5e5))
        h = hertz(cp.A, cp.B, N)
        pt = _strip_patch_numpy(h.a, h.b, h.N, 40, 40, "hertz", angle=cp.angle, penetration=h.approach)
        old = dataclasses.replace(pt, s_rail=cp.s_rail + pt.y, y_rail=cp.y_rail + pt.y * math.cos(cp.angle),
                                  rail_index=cp.rail_index)
        _same(model.solve(cp, N), old)


def test_strip_patch_keeps_its_errors():
    with pytest.raises(ValueError, match="ns and nx"):
        elliptic_strip_patch(1e-3, 1e-3, 1e4, ns=0)
    with pytest.raises(ValueError, match="pressure"):
        elliptic_strip_patch(1e-3, 1e-3, 1e4, pressure="flat")
    with pytest.raises(ValueError, match="b must be"):
        elliptic_strip_patch(1e-3, -1.0, 1e4)
