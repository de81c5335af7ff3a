"""The distinct attachment points of the kernel's elements (``kernel.element_points``).

The track offset of an element end depends only on its body and its longitudinal offset, so the kernel
evaluates it once per distinct (body, offset) point. The map must send every element end to a point of
the same body and offset, hold no point twice, and leave ground ends unmapped; and the offsets it gives
must be those of each end evaluated on its own (:func:`kernel.track_offset`), on a curved route.
"""

from __future__ import annotations

import numpy as np

from turnout_wear.dynamics import kernel as K
from turnout_wear.dynamics.analytic_tables import conical_tables
from turnout_wear.dynamics.system import build_system
from turnout_wear.vehicle.params import load_train


def _unit():
    # a curve with a transition (piecewise-linear curvature), so that offsets differ along each body
    kappa = (np.array([0.0, 40.0, 120.0]), np.array([0.0, 1 / 1100.0, 1 / 1100.0]))
    return build_system(load_train("crh380a"), conical_tables(0.05, y=np.array([-0.03, 0.03])), 350 / 3.6,
                        kappa=kappa, n_cars=4)


def test_every_element_end_maps_to_its_own_body_and_offset():
    s = _unit()
    pt_b, pt_d, e_pt = K.element_points(s.ele_i, s.ele_f)
    assert len(set(zip(pt_b.tolist(), pt_d.tolist(), strict=True))) == pt_b.size  # no point twice
    assert pt_b.size < 2 * s.ele_i.shape[0]  # ends share points (else there is nothing to save)
    for e in range(s.ele_i.shape[0]):
        for end in range(2):
            b = s.ele_i[e, end]
            p = e_pt[e, end]
            if b < 0:
                assert p == -1
            else:
                assert pt_b[p] == b and pt_d[p] == s.ele_f[e, 3 * end]


def test_point_offsets_equal_the_offsets_of_each_end():
    s = _unit()
    pt_b, pt_d, e_pt = K.element_points(s.ele_i, s.ele_f)
    s_b = 60.0 - s.bod[:, K.B_XOFF]  # the unit's front at 60 m: its bodies on the transition and curve
    poff = np.empty((pt_b.size, 2))
    K._point_offsets(pt_b, pt_d, s.kap_s, s.kap_v, s_b, poff)
    assert np.any(poff[:, 0] != 0.0)
    for e in range(s.ele_i.shape[0]):
        for end in range(2):
            b = s.ele_i[e, end]
            if b >= 0:
                want = K.track_offset(s.kap_s, s.kap_v, s_b[b], s.ele_f[e, 3 * end])
                assert tuple(poff[e_pt[e, end]]) == want


def test_systems_on_the_same_tables_share_packed_arrays_equal_to_a_fresh_pack():
    from turnout_wear.dynamics.system import _pack_tables, _table_arrays

    tables = conical_tables(0.05, y=np.array([-0.03, 0.03]))
    first = _table_arrays(tables, 206e9, 0.3)
    again = _table_arrays(tables, 206e9, 0.3)
    fresh = _pack_tables(tables, 206e9, 0.3)
    assert all(a is b for a, b in zip(first, again, strict=True))
    assert all(np.array_equal(a, b) for a, b in zip(first, fresh, strict=True))
    # another material is packed anew: the Hertz constant C_H scales with E / (1 - nu^2)
    other = _table_arrays(tables, 2 * 206e9, 0.3)
    act = first[4][..., K.F_ACTIVE] > 0
    np.testing.assert_allclose(other[4][..., K.F_CH][act], 2 * first[4][..., K.F_CH][act], rtol=1e-12)
