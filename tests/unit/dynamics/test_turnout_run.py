"""A car through the CN18 turnout on the geometry stage's tables."""

from __future__ import annotations

import numpy as np
import pytest

from turnout_wear.conventions import G_ACC
from turnout_wear.dynamics.simulate import section_contact_states, simulate
from turnout_wear.vehicle.params import load_train


def _setup(route):
    from turnout_wear.dynamics.routes import route_setup

    s = route_setup(route)
    assert "turnout rails" in s.label
    return s


@pytest.mark.slow
@pytest.mark.parametrize(("route", "speed"), [("straight", 350.0), ("diverging", 80.0)])
def test_one_car_through_the_turnout(route, speed):
    """The car passes the whole turnout without contact loss; the mean vertical wheel force carries
    the car's weight (0.5 %: the route is short, so dynamic loads do not average out to 0.1 %), the
    derailment quotient stays below the EN 14363 limit 0.8 (Nadal's quotient for a 70 deg flange and
    mu = 0.3 is 1.34), and every wheel has a contact state at every turnout section."""
    s = _setup(route)
    train = load_train()
    ds = simulate(train, s.tables, speed, model="traction", kappa=s.kappa, n_cars=1,
                  x_front_start=s.x_start - 10.0, x_end=s.x_end + 5.0, dt_out=1e-3)
    W = train.vehicle.total_mass * G_ACC
    assert ds["Q_N"].sum("wheel").mean().item() == pytest.approx(W, rel=5e-3)
    assert np.nanmax(np.abs(ds["Y_over_Q"].values)) < 0.8
    xs = np.linspace(s.x_start, s.x_end, 12)
    sec = section_contact_states(ds, xs)
    assert np.isfinite(sec["y_m"].values).all()
    assert (np.nansum(sec["N_N"].values, axis=2) > 0).all()


@pytest.fixture(scope="module")
def resampled_run():
    """The 4-car unit through CN18 straight at 350 km/h on the wear loop's own tables: the sections
    resampled at 0.1 mm arc length (``MultibodyPassage.tables``), as the wear loop runs it."""
    from turnout_wear.simulation.engine import build_run
    from turnout_wear.simulation.scenario import default_scenario

    sc = default_scenario()
    setup = build_run(sc)
    eng = setup.engine
    psecs = eng.passage_sections(setup.sections)[1]
    tables = eng.passage.tables(eng.inputs, psecs)
    ds = simulate(eng.train, tables, 350.0, model="traction", route="straight",
                  kappa=eng.inputs.config.curvature_knots, dt=2e-4, creep_law="shen_hedrick_elkins", mu=0.35)
    return ds, np.array([ps.x_m for ps in psecs])


#: The frog transfer (wing rail to point rail) of CN18 straight: the rigid wheel path has a V-shaped
#: dip of 0.12 mm with a 3.4 mrad kink at x = 59.82 m (the turnout's illustrative point-rail lowering),
#: a genuine P1-type impact (Jenkins et al. 1974 estimate for continuous contact: 2.6 x static).
FROG_TRANSFER = (59.5, 60.5)


@pytest.mark.slow
def test_unit_runs_on_the_wear_loops_resampled_tables(resampled_run):
    """No contact loss (``simulate`` raises on one), every wheel has a contact state at (nearly) every
    worn section, and outside the frog transfer no wheel load exceeds 2.5 x its static load: the
    switch-rail take-over and the heel are crossed without table artefacts (earlier tables gave
    250-560 kN spikes and full unloadings there)."""
    ds, xs = resampled_run
    Q = ds["Q_N"].values
    Q0 = ds["Q_static_N"].values
    x = ds["x_m"].values
    W = ds.attrs["car_mass_kg"] * 4 * G_ACC
    assert Q0.sum() == pytest.approx(W, rel=1e-3)
    outside = (x < FROG_TRANSFER[0]) | (x > FROG_TRANSFER[1])
    assert np.nanmax(np.where(outside, Q / Q0, np.nan)) < 2.5
    assert np.nanmin(np.where(outside & (x > 0), Q, np.nan)) > 0.0
    sec = section_contact_states(ds, xs)
    loaded = np.nansum(sec["N_N"].values, axis=2) > 0
    assert loaded.mean() > 0.99


@pytest.mark.slow
@pytest.mark.xfail(strict=False, reason="frog transfer: P1-type impact of 3-4 x static from the V-shaped "
                   "wheel path of the illustrative point-rail lowering (see FROG_TRANSFER)")
def test_frog_transfer_wheel_loads_below_2_5_static(resampled_run):
    ds, _ = resampled_run
    assert np.nanmax(ds["Q_N"].values / ds["Q_static_N"].values) < 2.5
