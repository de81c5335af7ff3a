"""Variable sections: CONTACT ``.slcs`` files load as the same kind of object as the design rails.

Reference data: CONTACT test bank (Vollebregt, Apache-2.0) in ``../shared/profiles/contact`` (the
``shared_dir`` fixture); ``cross_nose.slcs`` is documented there as an artificial crossing nose rising
at 1:10 (its 21 slices are one shape lifted 1 mm every 10 mm), so the section between two slices is
known in closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

from turnout_wear.profiles import read_slices
from turnout_wear.turnout import VariableSection, read_variable_section


def _bank(shared_dir, name):
    p = shared_dir / "profiles" / "contact" / "testbank" / "profiles" / name
    if not p.is_file():
        pytest.skip(f"{p} not available")
    return p


def test_cross_nose_rises_at_1_in_10_between_slices(shared_dir):
    v = read_variable_section(_bank(shared_dir, "cross_nose.slcs"))
    assert isinstance(v, VariableSection)
    assert v.x[0] == pytest.approx(-0.1) and v.x[-1] == pytest.approx(0.1)
    tops = np.array([p.z.max() for p in v.profiles])
    np.testing.assert_allclose(np.diff(tops) / np.diff(v.x), 0.1, atol=1e-9)
    for u in (-0.095, -0.0033, 0.047):
        expect = np.interp(u, v.x, tops)
        assert v.at(u).z.max() == pytest.approx(expect, abs=1e-9)
        # the same shape, lifted: the lateral extent does not change
        k = int(np.searchsorted(v.x, u)) - 1
        assert v.at(u).y.min() == pytest.approx(v.profiles[k].y.min(), abs=1e-9)


def test_uk_crossing_loads_with_the_positions_of_read_slices(shared_dir):
    path = _bank(shared_dir, "uk_crossing.slcs")
    v = read_variable_section(path)
    ref = read_slices(path)
    assert len(v.profiles) == len(ref.profiles) == 148
    np.testing.assert_allclose(v.x, ref.positions)
    for k in (0, 50, 147):
        assert v.at(float(v.x[k])) is v.profiles[k]
    # between two slices: a rail profile within the lateral range of its neighbours
    k = 60
    u = 0.5 * (v.x[k] + v.x[k + 1])
    p = v.at(u)
    assert p.kind == "rail"
    lo = min(v.profiles[k].y.min(), v.profiles[k + 1].y.min())
    hi = max(v.profiles[k].y.max(), v.profiles[k + 1].y.max())
    assert lo - 1e-9 <= p.y.min() and p.y.max() <= hi + 1e-9
    # outside the slices: the end slices
    assert v.at(float(v.x[0]) - 1.0) is v.profiles[0]


def test_variable_section_validates_and_mirrors(head):
    with pytest.raises(ValueError):
        VariableSection(np.array([0.0, 0.0]), (head, head))
    with pytest.raises(ValueError):
        VariableSection(np.array([0.0]), (head, head))
    with pytest.raises(ValueError):
        VariableSection(np.array([0.0, 1.0]), (head, head), method="spline")
    v = VariableSection(np.array([0.0, 1.0]), (head, head.shift(0.01, 0.0)))
    m = v.mirror()
    assert m.at(0.5).y.max() == pytest.approx(-v.at(0.5).y.min(), abs=1e-12)
    assert v.at(0.5, method="pointwise").y.min() == pytest.approx(v.at(0.5).y.min(), abs=1e-9)
