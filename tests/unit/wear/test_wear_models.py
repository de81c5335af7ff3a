"""Wear laws against closed forms on hand-built patches.

A rectangular patch of ``ns x nx`` cells with uniform pressure ``p = N / (4 a b)`` where every cell
slides at the same slip ``s`` (traction ``mu p`` opposing it) is the textbook case of Archard's law:
the volume removed per metre rolled is ``k N |s| / H`` (Archard 1953), i.e. ``k N d / H`` with the
sliding distance ``d = |s| L`` over a rolled length ``L``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from turnout_wear.contact.patch import ContactPatch, TangentialResult
from turnout_wear.conventions import RHO_STEEL, brinell_to_pa
from turnout_wear.errors import ScenarioError
from turnout_wear.wear import (
    RAIL_U71MN,
    WEAR_MODELS,
    Archard,
    WearIndex,
    WearWork,
    Zobory,
    make_wear_model,
    patch_wear,
)

H = brinell_to_pa(300.0)


def test_archard_uniform_sliding_patch_gives_k_N_s_over_H(make_patch):
    """Archard (1953): V = k N d / H; slip 0.004 at V = 10 m/s is 0.04 m/s, Jendel region K2."""
    N, s, V = 60e3, 0.004, 10.0
    patch, tr = make_patch(N=N, sx=s)
    model = Archard()
    w = patch_wear(model, patch, tr, V, RAIL_U71MN)
    expected = model.k2 * N * s / H  # per metre rolled
    assert w.volume_per_length == pytest.approx(expected, rel=1e-12)
    # the depth is uniform across strips: k p |s| 2a / H
    np.testing.assert_allclose(w.depth_strip, model.k2 * (N / (4 * 6e-3 * 4e-3)) * s * 12e-3 / H, rtol=1e-12)


@pytest.mark.parametrize(
    ("V", "s", "region"),
    [(10.0, 0.004, "k2"), (50.0, 0.008, "k3"), (80.0, 0.02, "k4")],
)
def test_archard_jendel_velocity_regions(V, s, region, make_patch):
    """Jendel (2002) map: v_s < 0.2 -> K2, 0.2-0.7 -> K3, > 0.7 m/s -> K4 (p < 0.8 H)."""
    N = 60e3
    patch, tr = make_patch(N=N, sx=s)
    model = Archard()
    w = patch_wear(model, patch, tr, V)
    assert w.volume_per_length == pytest.approx(getattr(model, region) * N * s / H, rel=1e-12)


def test_archard_seizure_region_above_0p8_H(make_patch):
    """Jendel (2002): p > 0.8 H selects K1 whatever the slip velocity."""
    a = b = 2e-3
    N = 0.9 * H * 4 * a * b
    patch, tr = make_patch(N=N, a=a, b=b, sx=0.004)
    model = Archard()
    w = patch_wear(model, patch, tr, 10.0)
    assert w.volume_per_length == pytest.approx(model.k1 * N * 0.004 / H, rel=1e-12)


def test_wear_index_uniform_patch_matches_usfd_closed_form(make_patch):
    """USFD: T gamma/A = mu p |s| in N/mm^2; mild branch K = 5.3 T gamma/A ug/(m mm^2); depth = K L / rho."""
    N, a, b, s, mu = 60e3, 6e-3, 4e-3, 0.004, 0.35
    patch, tr = make_patch(N=N, a=a, b=b, sx=s, mu=mu)
    tga = mu * N / (4 * a * b) * s / 1e6
    assert tga < 10.4
    K = 5.3 * tga * 1e-3  # kg/m^3
    w = patch_wear(WearIndex(), patch, tr, 30.0)
    np.testing.assert_allclose(w.depth_strip, K * 2 * a / RHO_STEEL, rtol=1e-12)


def test_wear_index_severe_plateau_is_independent_of_slip(make_patch):
    """USFD severe regime (10.4-77.2 N/mm^2): constant 55 ug/(m mm^2)."""
    patch1, tr1 = make_patch(sx=0.06)  # T gamma/A = 0.35 * 625 MPa * 0.06 = 13 N/mm^2
    patch2, tr2 = make_patch(sx=0.12)  # 26 N/mm^2
    w1 = patch_wear(WearIndex(), patch1, tr1, 30.0)
    w2 = patch_wear(WearIndex(), patch2, tr2, 30.0)
    np.testing.assert_allclose(w1.depth_strip, 55.0e-3 * 12e-3 / RHO_STEEL, rtol=1e-12)
    np.testing.assert_allclose(w1.depth_strip, w2.depth_strip, rtol=1e-12)


def test_wear_work_volume_is_k_times_frictional_work(make_patch):
    """Wear work: V = k_w W_f with W_f = mu N |s| per metre rolled (energy balance)."""
    N, s, mu = 60e3, 0.01, 0.35
    patch, tr = make_patch(N=N, sx=0.6 * s, sy=0.8 * s, mu=mu)
    model = WearWork()
    w = patch_wear(model, patch, tr, 40.0)
    assert w.volume_per_length == pytest.approx(model.k_w * mu * N * s, rel=1e-12)


def test_zobory_mass_rate_from_power_density_and_threshold(make_patch):
    """Zobory form: dm/dt = k P_f A; below pf0 nothing is worn."""
    N, a, b, s, mu, V = 60e3, 6e-3, 4e-3, 0.004, 0.35, 2.0
    patch, tr = make_patch(N=N, a=a, b=b, sx=s, mu=mu)
    pf = mu * N / (4 * a * b) * s * V
    model = Zobory()
    assert pf < model.threshold(V)
    w = patch_wear(model, patch, tr, V)
    # volume per metre rolled = (mass rate / rho) / V
    assert w.volume_per_length == pytest.approx(model.k_mild * mu * N * s * V / RHO_STEEL / V, rel=1e-12)
    w0 = patch_wear(Zobory(pf0=2 * pf, pf1=4 * pf), patch, tr, V)
    assert w0.volume_per_length == 0.0
    ws = patch_wear(Zobory(pf1=0.5 * pf), patch, tr, V)
    assert ws.volume_per_length == pytest.approx(Zobory().k_severe * mu * N * s / RHO_STEEL, rel=1e-12)


@pytest.mark.parametrize("name", WEAR_MODELS.names())
def test_no_wear_in_full_stick(name, make_patch):
    """Contract: wear only where the patch slips; a fully sticking patch is not worn."""
    patch, tr = make_patch(sx=0.004, slipping=False)
    w = patch_wear(make_wear_model(name), patch, tr, 30.0)
    assert w.volume_per_length == 0.0
    assert not w.depth_cell.any()


@pytest.mark.parametrize("name", WEAR_MODELS.names())
def test_zero_creepage_gives_zero_wear(name, make_patch):
    """Contract: no slip, no sliding distance, no frictional work, no wear."""
    patch, tr = make_patch(sx=0.0, sy=0.0)
    w = patch_wear(make_wear_model(name), patch, tr, 30.0)
    assert w.volume_per_length == 0.0


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    V=st.floats(1.0, 100.0),
    name=st.sampled_from(WEAR_MODELS.names()),
)
def test_wear_is_nonnegative_and_zero_in_stick_cells(seed, V, name, make_patch):
    """Contract over random patches: wear >= 0 everywhere, exactly 0 in every sticking cell."""
    rng = np.random.default_rng(seed)
    ns, nx = 12, 15
    patch, tr = make_patch(ns=ns, nx=nx)
    p = rng.uniform(0, 2e9, (ns, nx))
    sx, sy = rng.normal(0, 0.01, (2, ns, nx))
    slip = rng.random((ns, nx)) < 0.5
    tr = TangentialResult(
        Fx=0.0, Fy=0.0, Mz=0.0, px=-0.3 * p * np.sign(sx), py=-0.3 * p * np.sign(sy), sx=sx, sy=sy, slip=slip
    )
    patch = ContactPatch(N=1.0, y=patch.y, dy=patch.dy, x_lead=patch.x_lead, x_trail=patch.x_trail, p=p,
                         a=patch.a, b=patch.b)
    w = patch_wear(make_wear_model(name), patch, tr, V)
    assert np.all(w.depth_cell >= 0)
    assert not w.depth_cell[~slip].any()


def test_unknown_model_and_unknown_coefficient_are_typed_errors():
    with pytest.raises(ScenarioError, match="did you mean 'archard'"):
        make_wear_model("archerd")
    with pytest.raises(ValueError, match="k9"):
        make_wear_model("archard", k9=1.0)
    with pytest.raises(ValueError, match="k1"):
        make_wear_model("archard", k1=-1.0)


def test_coefficients_overridable_and_cited():
    m = make_wear_model("archard", k2=1e-4)
    assert m.k2 == 1e-4
    for name in WEAR_MODELS:
        assert len(WEAR_MODELS.get(name).references) >= 1


def test_unresolved_tangential_result_is_rejected(make_patch):
    patch, _ = make_patch()
    with pytest.raises(ValueError, match="resolves the cells"):
        patch_wear(Archard(), patch, TangentialResult(Fx=0.0, Fy=0.0, Mz=0.0), 30.0)
    patch, tr = make_patch()
    with pytest.raises(ValueError, match="V"):
        patch_wear(Archard(), patch, tr, 0.0)



def test_zobory_default_threshold_is_the_usfd_transition_at_the_rolling_speed(make_patch):
    """Default pf1 = 10.4 N/mm^2 * V: a cell is 'severe' exactly where T gamma / A = P_f / V passes
    USFD's mild/severe transition, at any speed (Lewis & Dwyer-Joyce 2004)."""
    N, a, b, mu = 60e3, 6e-3, 4e-3, 0.35
    tga = mu * N / (4 * a * b)  # traction per area of full sliding (N/m^2), times the slip s gives T gamma / A
    for V in (2.0, 97.2):
        assert Zobory().threshold(V) == pytest.approx(10.4e6 * V)
        for s_slip, regime in ((0.5 * 10.4e6 / tga, "mild"), (2.0 * 10.4e6 / tga, "severe")):
            patch, tr = make_patch(N=N, a=a, b=b, sx=s_slip, mu=mu)
            w = patch_wear(Zobory(), patch, tr, V)
            k = Zobory().k_mild if regime == "mild" else Zobory().k_severe
            assert w.volume_per_length == pytest.approx(k * mu * N * s_slip / RHO_STEEL, rel=1e-12), (V, regime)
