"""Validation of the vehicle-track model against closed forms (not against its own earlier output)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from turnout_wear.contact.tangential.kalker_coefficients import kalker_coefficients
from turnout_wear.conventions import G_ACC
from turnout_wear.dynamics.analytic_tables import arc_tables, conical_tables, table_conicity
from turnout_wear.dynamics.simulate import run_system, simulate
from turnout_wear.dynamics.system import build_rig, build_system
from turnout_wear.dynamics.track import route_curvature
from turnout_wear.vehicle.params import load_train

LAM = 0.05


@pytest.fixture(scope="module")
def train():
    return load_train("crh380a")


@pytest.fixture(scope="module")
def arc():
    """Two-circle tread/rail model (wheel R 0.5 m, rail crown R 0.3 m, 0.02 rad): conicity ~0.051,
    close to LMA on CHN60 1:40 at small amplitude; no flange."""
    return arc_tables(0.5, 0.3, 0.02, y=np.arange(-0.02, 0.02001, 0.0005))


def _crest_spacing(x, y):
    """Distances between successive upward zero crossings of y(x) (linear interpolation)."""
    i = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    xc = x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i])
    return np.diff(xc)


def test_static_wheel_loads_sum_to_the_train_weight(train, arc):
    """Static equilibrium: the vertical wheel-rail forces carry the weight of the 4 cars (0.1 %), also
    on average while running at 350 km/h on straight track."""
    ds = simulate(train, arc, 350.0, model="traction", t_end=0.3, dt_out=1e-3)
    W = 4 * train.vehicle.total_mass * G_ACC
    assert ds["Q_static_N"].sum().item() == pytest.approx(W, rel=1e-3)
    assert ds["Q_N"].sum("wheel").mean().item() == pytest.approx(W, rel=1e-3)


def test_free_wheelset_oscillates_with_klingels_wavelength(train):
    """Klingel (1883): a free conical wheelset rolls on a sinusoid of wavelength
    2 pi sqrt(r0 b0 / lambda). Within 3 %; and within 0.5 % of the same kinematics including the lateral
    slip of the contact point from the wheelset's geometric roll (theta = lambda y / b0 gives
    y'(1 + r0 lambda / b0) = V psi, so the wavelength grows by sqrt(1 + r0 lambda / b0))."""
    g = train.vehicle.geometry
    tab = conical_tables(LAM, y=np.arange(-0.03, 0.0301, 0.001))
    V = 10.0
    sys_ = build_rig(train.vehicle, tab, V, layout="wheelset", extra_load=60e3)
    ds = run_system(sys_, t_end=4.0, y0=0.002, dt=2e-4, dt_out=2e-3)
    L = _crest_spacing(ds["x_m"].values[:, 0], ds["ws_y_rel_mm"].values[:, 0])
    assert L.size >= 1
    klingel = 2 * math.pi * math.sqrt(g.wheel_radius * g.contact_half_span / LAM)
    assert L.mean() == pytest.approx(klingel, rel=0.03)
    eps = g.wheel_radius * LAM / g.contact_half_span
    assert L.mean() == pytest.approx(klingel * math.sqrt(1 + eps), rel=0.005)


def test_rigid_bogie_wavelength(train):
    """Rigid bogie of semi-wheelbase a: 2 pi sqrt(r0 b0 (1 + a^2/b0^2) / lambda) (Wickens 2003,
    derived for equal longitudinal and lateral creep coefficients) within 3 %. With Kalker's unequal
    coefficients the quasi-static creep balance gives
    2 pi sqrt(r0 b0 (1 + eps) (1 + (f22/f11)(1 + eps) a^2/b0^2) / lambda), eps = r0 lambda / b0
    (same derivation, keeping f22 / f11 = C22 / C11 and the roll slip): within 1 %."""
    g = train.vehicle.geometry
    tab = conical_tables(LAM, y=np.arange(-0.03, 0.0301, 0.001))
    sys_ = build_rig(train.vehicle, tab, 8.0, layout="rigid_bogie", extra_load=60e3)
    ds = run_system(sys_, t_end=9.0, y0=0.002, dt=2e-4, dt_out=2e-3)
    L = _crest_spacing(ds["x_m"].values[:, 0], ds["ws_y_rel_mm"].values[:, 0])
    assert L.size >= 1
    a, b0, r0 = 0.5 * g.wheelbase, g.contact_half_span, g.wheel_radius
    ref = 2 * math.pi * math.sqrt(r0 * b0 * (1 + a * a / b0 / b0) / LAM)
    assert L.mean() == pytest.approx(ref, rel=0.03)
    am = ds["a_mm"].values[-1, 0, 0]
    bm = ds["b_mm"].values[-1, 0, 0]
    c = kalker_coefficients(am, bm, 0.3)
    rho = c.C22 / c.C11
    eps = r0 * LAM / b0
    ref2 = 2 * math.pi * math.sqrt(r0 * b0 * (1 + eps) * (1 + rho * (1 + eps) * a * a / b0 / b0) / LAM)
    assert L.mean() == pytest.approx(ref2, rel=0.01)


def test_steady_curving_lateral_forces_balance_centrifugal_force(train, arc):
    """Diverging route R = 1100 m, 80 km/h, no cant: in steady curving the lateral wheel-rail forces
    on a car balance m V^2 / R (Newton), within 2 %."""
    V = 80 / 3.6
    R = 1100.0
    kap = route_curvature("curve", radius=R, start=-200.0)
    ds = simulate(train, arc, 80.0, model="traditional", kappa=kap, n_cars=1, t_end=5.0, dt_out=5e-3,
                  x_front_start=0.0)
    sg = np.array([1.0 if w.endswith("left") else -1.0 for w in ds["wheel"].values])
    Fy_on_wheels = -(ds["Y_N"].values * sg[None, :]).sum(axis=1)
    late = ds["time_s"].values > 3.5
    m = train.vehicle.total_mass
    assert Fy_on_wheels[late].mean() == pytest.approx(m * V * V / R, rel=0.02)


@pytest.fixture(scope="module")
def straight_runs(train, arc):
    return {m: simulate(train, arc, 350.0, model=m, t_end=1.0, dt_out=2e-3) for m in ("traction", "traditional")}


def test_traction_share_on_powered_wheelsets(straight_runs):
    """Traction model: the running resistance w0 (paper eq. 1) of the train is balanced by equal
    torques on the 12 powered wheelsets: each one's mean longitudinal creep force equals
    w0 * weight / 12 within 2 %; the trailer's wheelsets carry (almost) none."""
    ds = straight_runs["traction"]
    late = ds["time_s"].values > 0.4
    Fx = ds["Fx_N"].values[late].sum(axis=2)
    Fws = (Fx[:, 0::2] + Fx[:, 1::2]).mean(axis=0)
    share = ds.attrs["running_resistance_N"] / 12
    assert ds.attrs["traction_force_per_powered_ws_N"] == pytest.approx(share)
    powered = ds.attrs["powered_ws"].astype(bool)
    assert powered.sum() == 12
    assert np.allclose(Fws[powered], share, rtol=0.02)
    assert np.all(np.abs(Fws[~powered]) < 0.02 * share)


def test_traditional_model_has_no_longitudinal_forces(straight_runs):
    ds = straight_runs["traditional"]
    assert ds.attrs["running_resistance_N"] == 0.0
    late = ds["time_s"].values > 0.4
    Fx = ds["Fx_N"].values[late].sum(axis=2)
    share = straight_runs["traction"].attrs["running_resistance_N"] / 12
    assert np.all(np.abs(Fx.mean(axis=0)) < 0.01 * share)


def test_no_hunting_at_350_kmh_analytic_profiles(train, arc):
    """A 3 mm lateral disturbance dies out at 350 km/h on straight track (no hunting). Analytic
    two-circle profiles (conicity ~0.051, of the order of LMA on CHN60 1:40 at small amplitude)."""
    assert table_conicity(arc) == pytest.approx(0.051, abs=0.002)
    ds = simulate(train, arc, 350.0, n_cars=1, t_end=3.0, y0=0.003, dt_out=2e-3)
    y = np.abs(ds["ws_y_rel_mm"].values)
    t = ds["time_s"].values
    assert y[t > 2.5].max() < 0.1 * y[t < 0.5].max()


def test_step_size_convergence_is_fourth_order(train):
    """Classic Runge-Kutta: halving dt divides the error by ~16. Smooth problem (conical tables
    interpolated linearly over one cell), one car at 350 km/h after a 2 mm lateral release; results
    change by less than 1e-6 mm / 1e-6 kN when dt is halved from the default 2e-4 s."""
    tab = conical_tables(LAM, y=np.array([-0.03, 0.03]))
    res = {}
    for dt in (4e-4, 2e-4, 1e-4):
        s = build_system(train, tab, 350 / 3.6, n_cars=1)
        ds = run_system(s, t_end=0.2, y0=0.002, dt=dt, dt_out=4e-4)
        res[dt] = np.concatenate([ds["ws_y_rel_mm"].values[-1], ds["N_N"].values[-1, :, 0] / 1e3])
    e1 = np.abs(res[4e-4] - res[2e-4]).max()
    e2 = np.abs(res[2e-4] - res[1e-4]).max()
    assert e2 < 1e-6
    assert 8.0 < e1 / e2 < 32.0


def test_no_hunting_at_350_kmh_lma_on_chn60(train):
    """LMA wheels on CHN60 rails at 1:40 (tables from the geometry stage's contact search, plain
    track), 350 km/h, 3 mm lateral release: no hunting in the sense of EN 14363 - the rms of the
    wheelset's sum of lateral forces over the last 100 m stays below (10 + 2 P0/3) / 2 kN (P0 static
    axle load in kN) - and the motion stays far from flange contact (|y| < 3 mm after the release).
    Observed: a residual small-amplitude (~1 mm) car-body oscillation at ~1.7 Hz that neither grows
    nor decays (low small-amplitude conicity of the real profile pair; see the issue-7 report)."""
    from turnout_wear.dynamics.geometry_bridge import plain_track_tables

    tab = plain_track_tables("LMA", "CHN60")
    ds = simulate(train, tab, 350.0, n_cars=1, t_end=5.0, y0=0.003, dt_out=2e-3)
    t = ds["time_s"].values
    y = np.abs(ds["ws_y_rel_mm"].values)
    assert y[t > 3.0].max() < 3.0
    sg = np.array([1.0 if w.endswith("left") else -1.0 for w in ds["wheel"].values])
    Fy = -(ds["Y_N"].values * sg[None, :])
    sumY = Fy[:, 0::2] + Fy[:, 1::2]
    last = t > t[-1] - 100.0 / (350 / 3.6)
    rms = np.sqrt(np.mean(sumY[last] ** 2, axis=0))
    P0 = 2 * ds["Q_static_N"].values[0] / 1e3
    assert np.all(rms / 1e3 < (10 + 2 * P0 / 3) / 2)


def test_newton_step_ignores_free_motions_whatever_the_round_off():
    """A Jacobian with a free motion (null vector n) plus round-off of either sign, at any level from 0
    to 1e-12 of its norm: the step solves the stiff part and has (almost) no component along n, where a
    plain solve divides by the round-off, so the static solution cannot depend on one CPU's last
    digits. The component along n is bounded by the perturbation over the smallest stiff singular value
    (Wedin's theorem: 1e-5 / 2 here)."""
    from turnout_wear.dynamics.simulate import _newton_step

    rng = np.random.default_rng(7)
    Q, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    s = np.array([1e7, 3e6, 1e5, 40.0, 2.0, 0.0])
    J0 = (Q * s) @ Q.T
    n = Q[:, -1]
    r = J0 @ rng.normal(size=6)  # a residual the stiff coordinates can cancel
    for level in (0.0, 1e-16, 1e-12):
        J = J0 + level * 1e7 * rng.normal(size=(6, 6))
        dq = _newton_step(J, r)
        assert abs(dq @ n) < 1e-4 * np.linalg.norm(dq)
        assert np.linalg.norm(J0 @ dq + r) < 1e-8 * np.linalg.norm(r)


def test_rigid_bogie_static_equilibrium_carries_its_weight(train):
    """Rigid-bogie rig (its frame and wheelsets translate longitudinally with nothing holding them):
    the static wheel loads carry the frame, the wheelsets and the extra loads exactly (0.01 %), and the
    free longitudinal translation is not moved."""
    from turnout_wear.dynamics import kernel as K
    from turnout_wear.dynamics.simulate import static_equilibrium
    from turnout_wear.dynamics.system import KIND_RAIL

    tab = conical_tables(LAM, y=np.arange(-0.03, 0.0301, 0.001))
    sys_ = build_rig(train.vehicle, tab, 8.0, layout="rigid_bogie", extra_load=60e3)
    Y = static_equilibrium(sys_)
    vehicle = [b for b in range(sys_.nbod) if sys_.bod[b, K.B_KIND] != KIND_RAIL]
    assert np.allclose(Y[[6 * b for b in vehicle]], 0.0, atol=1e-12)
    # weight from the rig's own external forces: gravity on the bodies plus the extra loads
    W = -sys_.fext[vehicle, 2].sum()
    assert W == pytest.approx(train.vehicle.frame.mass * G_ACC + 2 * (train.vehicle.wheelset.mass * G_ACC + 60e3))
    ds = run_system(sys_, t_end=0.01, dt=2e-4, dt_out=2e-3)
    assert ds["Q_static_N"].sum().item() == pytest.approx(W, rel=1e-4)


def test_static_equilibrium_falls_back_to_damped_newton_and_reports_both(train, monkeypatch):
    """Plain Newton stopped after one iteration cannot converge; the damped fallback runs from the same
    start, and when it too runs out of iterations (and the last fallback, letting the standing train
    settle, is switched off) the typed error names both. With enough iterations both reach the same
    equilibrium (the damped step is the Newton step where the residual falls)."""
    from turnout_wear.dynamics import simulate as S
    from turnout_wear.dynamics.simulate import static_equilibrium
    from turnout_wear.errors import ConvergenceError

    tab = conical_tables(LAM, y=np.arange(-0.03, 0.0301, 0.001))
    sys_ = build_rig(train.vehicle, tab, 8.0, layout="rigid_bogie", extra_load=60e3)
    with monkeypatch.context() as m:
        m.setattr(S, "_settle_at_rest", lambda sys_, Y, s0: None)
        with pytest.raises(ConvergenceError, match="1 Newton and 4 damped Newton iterations"):
            static_equilibrium(sys_, max_iter=1)
    # with the last fallback the rig comes to rest: finite, velocities zero
    Y = static_equilibrium(sys_, max_iter=1)
    assert np.all(np.isfinite(Y)) and np.all(Y[sys_.nq:2 * sys_.nq] == 0.0)
    assert np.allclose(static_equilibrium(sys_, max_iter=30), static_equilibrium(sys_), atol=1e-12)
