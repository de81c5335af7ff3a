"""The static equilibrium's fallback: the rails' lateral coordinates held where no full equilibrium exists."""

from __future__ import annotations

import numpy as np
import pytest

from turnout_wear.dynamics import kernel as K
from turnout_wear.dynamics import simulate as S
from turnout_wear.dynamics.analytic_tables import conical_tables
from turnout_wear.dynamics.system import build_system
from turnout_wear.errors import ConvergenceError
from turnout_wear.vehicle.params import load_train


@pytest.fixture(scope="module")
def one_car():
    return build_system(load_train("crh380a"), conical_tables(0.05, y=np.array([-0.03, 0.03])), 350 / 3.6,
                        n_cars=1)


def _residual(sys_, Y, dofs):
    par = sys_.par.copy()
    par[K.P_V] = 0.0
    par[K.P_OMEGA] = 0.0
    par[K.P_CREEP] = 0.0
    args = list(sys_.args(0.0))
    args[6] = par
    dY, _, _ = K.rhs_once(0.0, Y, *args)
    return dY[sys_.nq + dofs]


def test_held_rails_stay_put_and_the_rest_is_in_equilibrium(one_car):
    held = sorted(S._rail_lateral_dofs(one_car))
    assert held  # the 3-DOF track has co-running rails
    Y = S._solve_static(one_car, hold_rail_lateral=True)
    assert np.all(Y[held] == 0.0)
    solved = np.array([d for d in S._static_dofs(one_car) if d not in set(held)])
    assert np.abs(_residual(one_car, Y, solved)).max() < 1e-9
    # what holding costs: the full equilibrium moves the rails laterally by the lateral component of
    # the contact force over the support stiffness (0.1 mm here), a start the dynamics settle at once
    full = S._solve_static(one_car)
    assert 0.0 < np.abs(full[held]).max() < 1e-3


def test_the_fallback_is_taken_only_where_the_full_solve_fails(one_car, monkeypatch):
    calls = []
    real = S._solve_static

    def failing_full(sys_, tol=1e-9, max_iter=30, y0=0.0, s0=0.0, hold_rail_lateral=False):
        calls.append(hold_rail_lateral)
        if not hold_rail_lateral:
            raise ConvergenceError("static equilibrium: residual 81.5 (no full equilibrium)")
        return real(sys_, tol, max_iter, y0, s0, hold_rail_lateral)

    monkeypatch.setattr(S, "_solve_static", failing_full)
    Y = S.static_equilibrium(one_car)
    assert calls == [False, True]
    assert np.all(Y[sorted(S._rail_lateral_dofs(one_car))] == 0.0)

    def always_failing(sys_, tol=1e-9, max_iter=30, y0=0.0, s0=0.0, hold_rail_lateral=False):
        raise ConvergenceError(f"no equilibrium (held: {hold_rail_lateral})")

    monkeypatch.setattr(S, "_solve_static", always_failing)
    with pytest.raises(ConvergenceError, match=r"held: False"):  # the full solve's reason is reported
        S.static_equilibrium(one_car)


def test_where_no_solve_converges_the_standing_train_settles_to_rest(one_car, monkeypatch):
    """Last fallback: the damped equations of motion at zero speed, from the solves' last iterate, come
    to rest at the equilibrium (here one exists, so it is the reference): the car body dropped 2 mm
    out of its equilibrium returns to it, with accelerations near zero and the velocities zeroed."""
    real = S._solve_static
    eq = real(one_car)
    body_z = 2  # the car body's vertical displacement (body 0)
    start = eq.copy()
    start[body_z] += 2e-3

    def failing(sys_, tol=1e-9, max_iter=30, y0=0.0, s0=0.0, hold_rail_lateral=False):
        err = ConvergenceError(f"no equilibrium (held: {hold_rail_lateral})")
        err.state = start.copy()
        raise err

    monkeypatch.setattr(S, "_solve_static", failing)
    Y = S.static_equilibrium(one_car)
    nq = one_car.nq
    assert np.all(Y[nq:2 * nq] == 0.0)
    # the 1 Hz body mode at about 0.2 damping keeps some per cent of its start after 3 s
    assert abs(Y[body_z] - eq[body_z]) < 0.1 * 2e-3
    dofs = S._static_dofs(one_car)
    # every solved coordinate back within 0.2 mm / mrad (the axle spin and the train's roll along the
    # track, free motions, are undone), the accelerations a small fraction of g
    assert np.abs(Y[dofs[dofs < nq]] - eq[dofs[dofs < nq]]).max() < 2e-4
    assert np.abs(_residual(one_car, Y, dofs)).max() < 0.5
    # a start the integration cannot continue from is not settled: the full solve's reason is raised
    start[:] = np.nan
    with pytest.raises(ConvergenceError, match=r"held: False"):
        S.static_equilibrium(one_car)
