"""FASTSIM's entry points give the same floats bit for bit: the public ``Fastsim().solve`` (one compiled
call with the pressure check and the flexibilities), ``fastsim_batch``, and the bare kernel fed with the
Python ``flexibilities``; and the same typed errors on bad patches."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from turnout_wear.contact.normal.hertz import elliptic_strip_patch
from turnout_wear.contact.patch import ContactPatch
from turnout_wear.contact.tangential.fastsim import (
    _FLEX,
    _SCHEMES,
    Fastsim,
    _fastsim_kernel,
    _flex_table,
    _in_table,
    fastsim_batch,
    flexibilities,
)
from turnout_wear.contact.tangential.kalker_coefficients import c3_table_array

N = 62640.0
MODELS = [Fastsim(), Fastsim(bound="elliptic"), Fastsim(flexibility="three"), Fastsim(scheme="contact")]


def _random_patch(rng, ns: int, nx: int) -> ContactPatch:
    """Strips of random length with random pressure and holes (strips leaving and re-entering contact)."""
    xl = rng.uniform(1e-4, 8e-3, ns)
    p = rng.uniform(0.0, 2e9, (ns, nx)) * (rng.random((ns, nx)) > 0.2)
    p[0, 0] = 1e9
    return ContactPatch(N=N, y=np.sort(rng.uniform(-1e-2, 1e-2, ns)), dy=float(rng.uniform(1e-5, 1e-3)),
                        x_lead=xl, x_trail=xl - rng.uniform(0.0, 1.5e-2, ns), p=p,
                        a=float(rng.uniform(5e-4, 2e-2)), b=float(rng.uniform(5e-4, 2e-2)))


def _patches():
    rng = np.random.default_rng(14)
    # a/b = 20 and 1/20: Kalker's slender-ellipse asymptotes (flexibilities in Python)
    out = [elliptic_strip_patch(a, b, N, ns=ns, nx=nx) for a, b, ns, nx in
           [(6e-3, 4e-3, 40, 40), (3e-3, 7e-3, 20, 50), (1e-3, 20e-3, 30, 30), (20e-3, 1e-3, 7, 3)]]
    return out + [_random_patch(rng, int(rng.integers(1, 30)), int(rng.integers(1, 30))) for _ in range(6)]


def _bare_kernel(pt, xi, eta, phi, mu, model, E=206e9, nu=0.3):
    """The kernel fed as the code before issue 14 fed it: Python flexibilities, ``patch.dx``."""
    L = flexibilities(pt.a, pt.b, xi, eta, phi, E, nu, model.flexibility)
    ns, nx = pt.p.shape
    out = (np.zeros((1, 3)), *(np.zeros(ns * nx) for _ in range(4)), np.zeros(ns * nx, dtype=np.bool_))
    _fastsim_kernel(np.array([0, ns]), pt.y, pt.x_lead, pt.dx, np.full(ns, nx), np.arange(ns) * nx,
                    np.array([pt.dy]), pt.p.ravel(), model.bound == "parabolic", np.array([xi]), np.array([eta]),
                    np.array([phi]), np.array([mu]), np.array([L[0]]), np.array([L[1]]), np.array([L[2]]),
                    np.int64(_SCHEMES[model.scheme]), *out)
    return out


CREEP = [(1e-3, 5e-4, 0.3), (0.0, 0.0, 0.0), (0.0, 0.0, 0.7), (-3e-3, 2e-3, -1.1), (0.1, 0.1, 3.0)]


@pytest.mark.parametrize("model", MODELS, ids=lambda m: f"{m.bound}-{m.flexibility}-{m.scheme}")
def test_public_solve_batch_and_bare_kernel_bit_identical(model):
    pts = _patches()
    for k, cr in enumerate(CREEP):
        batch = fastsim_batch(pts, *cr, 0.35, E=206e9, nu=0.3, bound=model.bound, flexibility=model.flexibility,
                              scheme=model.scheme)
        for j, pt in enumerate(pts):
            r = model.solve(pt, *cr, 0.35, E=206e9, nu=0.3)
            F, px, py, sx, sy, slip = _bare_kernel(pt, *cr, 0.35, model)
            assert np.array_equal(np.array([r.Fx, r.Fy, r.Mz]), F[0]), (k, j)
            assert np.array_equal(batch.F[j], F[0]), (k, j)
            sl = slice(batch.cell_offsets[j], batch.cell_offsets[j + 1])
            for name, ref in zip(("px", "py", "sx", "sy", "slip"), (px, py, sx, sy, slip)):
                assert np.array_equal(getattr(r, name).ravel(), ref), (k, j, name)
                assert np.array_equal(getattr(batch, name)[sl], ref), (k, j, name)


def test_compiled_flexibilities_equal_python_bit_for_bit():
    """Random ellipses, creepages and materials, table nodes included; ``(c phi) ** 2`` is ``pow`` in
    Python, which differs from ``x * x`` in the last bit for about 1 value in 1000."""
    tab, nle = c3_table_array()
    rng = np.random.default_rng(5)
    nodes = np.concatenate([tab[:, 0], [0.101, 1.0]])
    n = 0
    for k in range(6000):
        b = 10 ** rng.uniform(-4, -2)
        a = b * (rng.choice(nodes) ** rng.choice([1, -1]) if k % 4 == 0 else 10 ** rng.uniform(-1, 1))
        if not _in_table(a, b):
            continue
        nu = (0.0, 0.25, 0.3, 0.5 * rng.random())[k % 4]
        xi, eta, phi = rng.normal(0, 1e-3, 3) * (rng.random(3) > 0.3) * 10 ** rng.uniform(-3, 3)
        E = 2.06e11 * (1 + rng.random())
        for f in _FLEX:
            n += 1
            assert _flex_table(a, b, xi, eta, phi, E, nu, f == "three", 2.0, tab, nle) == flexibilities(
                a, b, xi, eta, phi, E, nu, f), (a, b, xi, eta, phi, E, nu, f)
    assert n > 8000


@pytest.mark.parametrize("a, b, xi, eta, phi", [
    (0.0007905811378795153, 0.002560212065027139, -1.823014221596752e-06, 1.8469828118472452e-06, 0.394599594573365),
    (0.0007601243404825418, 0.0028352314540966623, 1.3610866904516195e-07, -4.6550803433497194e-07, -1.7221948036518306),
    (0.0009283848238918854, 0.002978772269323888, 1.738920687192369e-07, -1.2359153967617239e-06, -0.38461728369391646),
])
def test_compiled_flexibility_squares_with_pow(a, b, xi, eta, phi):
    """Cases where ``(c phi) * (c phi)`` instead of Python's ``(c phi) ** 2`` (``pow``) changes the single
    flexibility in the last bit (found by search with the exponent folded to a constant)."""
    tab, nle = c3_table_array()
    assert _flex_table(a, b, xi, eta, phi, 206e9, 0.3, False, 2.0, tab, nle) == flexibilities(a, b, xi, eta, phi)
    pt = dataclasses.replace(elliptic_strip_patch(a, b, N, ns=20, nx=20), a=a, b=b)
    r = Fastsim().solve(pt, xi, eta, phi, 0.3, E=206e9, nu=0.3)
    assert np.array_equal(r.px.ravel(), _bare_kernel(pt, xi, eta, phi, 0.3, Fastsim())[1])


@pytest.mark.parametrize("value, word", [(np.nan, "finite"), (np.inf, "finite"), (-1.0, "finite"), (0.0, "area")])
def test_bad_pressure_raises_in_solve_and_batch(value, word):
    pt = elliptic_strip_patch(6e-3, 4e-3, N, ns=10, nx=10)
    p = pt.p.copy()
    if value == 0.0:
        p[:] = 0.0
    else:
        p[3, 4] = value
    bad = dataclasses.replace(pt, p=p)
    with pytest.raises(ValueError, match=word):
        Fastsim().solve(bad, 1e-3, 0.0, 0.0, 0.3)
    with pytest.raises(ValueError, match=word):
        fastsim_batch([pt, bad], 1e-3, 0.0, 0.0, 0.3)
    with pytest.raises(ValueError, match="mu"):  # a bad scalar of an earlier contact is reported first
        fastsim_batch([pt, bad], 1e-3, 0.0, 0.0, [2.0, 0.3])
