"""Running the train-track model: static equilibrium, time integration, recorded outputs.

:func:`simulate` assembles the system (:func:`turnout_wear.dynamics.system.build_system`), finds the
static equilibrium on straight track (Newton's method on the vertical-plane coordinates, creep off),
integrates with the classic fourth-order Runge-Kutta method at a fixed step (see
``docs/decisions/dynamics-integrator.md``) and returns an :class:`xarray.Dataset`.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable

import numpy as np
import xarray as xr

from turnout_wear.dynamics import kernel as K
from turnout_wear.dynamics.system import KIND_CAR, KIND_FRAME, KIND_RAIL, KIND_WS, System, build_system
from turnout_wear.errors import ContactLossError, ConvergenceError, ScenarioError

_LOSS_MESSAGES = {
    1: "wheel lost contact with the rail",
    2: "wheelset left the contact table (flange climb or derailment)",
    3: "the integration diverged (non-finite state)",
}


def _static_dofs(sys_: System) -> np.ndarray:
    """Coordinates solved for in the static equilibrium (vertical plane + rails + boxes)."""
    idx = []
    for b in range(sys_.nbod):
        kind = sys_.bod[b, K.B_KIND]
        o = 6 * b
        if kind == KIND_RAIL:
            idx += [o + 1, o + 2, o + 3]
        elif kind == KIND_CAR:
            idx += [o + 2, o + 3, o + 4]
        elif kind == KIND_FRAME:
            idx += [o + 0, o + 2, o + 3, o + 4]
        elif kind == KIND_WS:
            idx += [o + 0, o + 2, o + 3]
    idx += list(range(6 * sys_.nbod, sys_.nq))
    return np.array(idx, dtype=np.int64)


#: Singular values of the static Jacobian below this fraction of the largest are free motions.
_FREE_MODE_RCOND = 1e-10


def _newton_step(J: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Minimum-norm Newton step ``dq`` with ``J dq = -r`` on the stiff subspace of ``J``.

    A model may have motions without static stiffness: a rig's frame and wheelsets translate
    longitudinally together with nothing holding them, a frame-less wheelset yaws freely. Their
    combinations span the null space of the Jacobian, whose singular values are then round-off
    (1e-11 against 1e4 for a rigid-bogie rig), and whether a plain solve sees a singular matrix or a
    huge step depends on the last digits of one CPU. The step is therefore taken in the space of the
    singular vectors whose singular values exceed ``_FREE_MODE_RCOND`` times the largest (a truncated
    SVD, i.e. ``numpy.linalg.lstsq``): free motions get no step and stay where they are, by
    construction, and the stiff coordinates get the exact Newton step. Measured ratios of the smallest
    to the largest singular value: 1.5e-7 for the 4-car train and 1.3e-7 for one car (stiff
    coordinates), 1e-19 to 1e-14 for a rigid-bogie rig's free translation: the cut lies three orders
    of magnitude from either.

    The SVD runs on one BLAS thread: OpenBLAS starts one thread per CPU, and the 4-car train's
    220 x 220 SVD took 3.4 ms on one thread against 7.6 ms on two, with pauses of 0.1-0.6 s when
    another process (a wear-loop worker, a second run) held the other core; the step is the same to
    the last bit (measured 2026-12-25, AMD EPYC, 2 cores, OpenBLAS 0.3.31).
    """
    with _blas_controller().limit(limits=1, user_api="blas"):
        step, *_ = np.linalg.lstsq(J, -r, rcond=_FREE_MODE_RCOND)
    return step


@functools.lru_cache(maxsize=1)
def _blas_controller():
    """The process's BLAS thread pools (threadpoolctl), found once: a limit through it costs 15 us,
    against 0.4 ms for a fresh ``threadpool_limits``."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def static_equilibrium(sys_: System, tol: float = 1e-9, max_iter: int = 30, y0: float = 0.0,
                       s0: float = 0.0) -> np.ndarray:
    """State vector of the static equilibrium (zero speed, no creep forces); see :func:`_solve_static`.

    Where Newton's method finds no equilibrium of all the coordinates, the co-running rails' lateral
    coordinates are held at zero and the others solved (:func:`_solve_static` with
    ``hold_rail_lateral=True``). On worn profiles a wheel can stand where its contact point jumps with
    the rail's lateral position (two contacts of one wheel), so the light rail body has no lateral
    equilibrium there while the vertical plane has one; the dynamics then settle the rail's lateral
    position within the run-in before the turnout (the rail's lateral mode is stiff and damped).
    Seen on 2 of 15 runs of the 30 Mt study (2026-12-17): both stopped, both pass with the fallback.

    Raises
    ------
    ConvergenceError
        If neither solve converges.
    """
    try:
        return _solve_static(sys_, tol, max_iter, y0, s0)
    except ConvergenceError as exc:
        try:
            return _solve_static(sys_, tol, max_iter, y0, s0, hold_rail_lateral=True)
        except ConvergenceError as exc_held:
            start = getattr(exc_held, "state", None)
            Y = _settle_at_rest(sys_, start if start is not None else getattr(exc, "state", None), s0)
            if Y is None:
                raise exc from None
            return Y


#: Simulated time (s) and step (s) of :func:`_settle_at_rest`: three periods of the slowest vertical
#: mode of the car bodies on their secondary suspension (about 1 Hz; at a damping ratio of 0.2 its
#: amplitude falls to 2 %), at the RK4 step of the 350 km/h passages. The start is the Newton solve's
#: last iterate, within the contact jump of an equilibrium, so the faster modes start small.
SETTLE_TIME = 3.0
SETTLE_DT = 2.0e-4


def _settle_at_rest(sys_: System, Y_start: np.ndarray | None, s0: float) -> np.ndarray | None:
    """The state the standing train settles to from ``Y_start``: the equations of motion at zero speed
    (no creep forces), integrated with RK4 for :data:`SETTLE_TIME` with the suspension's and track's
    own damping; ``None`` if the integration leaves finite values.

    The last fallback of :func:`static_equilibrium`, where neither Newton solve finds a state of zero
    acceleration: on worn profiles a contact point can jump with the position of the wheel or of the
    light rail body, and the accelerations then have no exact zero near the start. The damped motion
    still comes to rest within the jump (the residual acceleration is that of the jump, not of a
    transient), and the passage starts from there. The wheels stand at the train's starting position,
    before the turnout's entry; the run-in settles what remains.
    """
    if Y_start is None:
        return None
    args = _static_args(sys_, s0)
    Y = np.array(Y_start, dtype=float)
    n = int(round(SETTLE_TIME / SETTLE_DT))
    nws, Kc = sys_.n_ws, sys_.tab.shape[3]
    rec = (np.full(1, np.nan), np.zeros((1, sys_.nq)), np.zeros((1, 6 * sys_.nbod)),
           np.zeros((1, nws, 2, Kc, K.NCF)), np.zeros((1, nws, 2, 2)))
    event = np.zeros(3)
    # the passages' own integrator, recording nothing but the first state
    _, _, steps = K.run_rk4(Y, 0.0, SETTLE_DT, n, n + 1, *rec, 0, *args, np.zeros(2 * nws), event)
    if event[0] != 0 or steps < n or not np.all(np.isfinite(Y)):
        return None
    # Without creep forces the traction torques spin the wheelsets up about their axles and the train
    # rolls as one rigid body along the track (free motions the static solve leaves alone): the axle
    # angles go back to the start and each car's longitudinal drift is taken off its bodies, so that
    # the train stands where it stood. The velocities the damping left are dropped.
    kind = sys_.bod[:, K.B_KIND]
    for b in np.flatnonzero(kind == KIND_WS):
        Y[6 * b + 4] = Y_start[6 * b + 4]
    cars = np.flatnonzero(kind == KIND_CAR)
    for i, c in enumerate(cars):
        end = cars[i + 1] if i + 1 < cars.size else sys_.nbod
        drift = Y[6 * c] - Y_start[6 * c]
        for b in range(c, end):
            if kind[b] != KIND_RAIL:
                Y[6 * b] -= drift
    Y[sys_.nq: 2 * sys_.nq] = 0.0
    return Y


def _rail_lateral_dofs(sys_: System) -> set[int]:
    """State indices of the co-running rails' lateral displacement."""
    return {6 * b + 1 for b in range(sys_.nbod) if sys_.bod[b, K.B_KIND] == KIND_RAIL}


def _solve_static(sys_: System, tol: float = 1e-9, max_iter: int = 30, y0: float = 0.0,
                  s0: float = 0.0, hold_rail_lateral: bool = False) -> np.ndarray:
    """State vector of the static equilibrium (zero speed, no creep forces).

    ``y0`` is a lateral offset (m) given to every vehicle body before solving (lateral coordinates are
    held, the vertical-plane ones solved), used to start kinematic oscillations; ``s0`` the route
    position of the train front (m), where the train stands.

    First solves with a linear contact spring (exact in one Newton step), then with Hertz contact by
    Newton's method with a finite-difference Jacobian, until the largest residual acceleration is below
    ``tol`` (m/s^2, rad/s^2); where plain Newton does not converge (it can overshoot on worn profiles
    where a contact opens or the Hertz stiffness changes fast), damped Newton (backtracking on the
    residual) from the same start. Steps are minimum-norm on the stiff subspace (:func:`_newton_step`).

    Raises
    ------
    ConvergenceError
        If Newton's method does not converge.
    """
    par = sys_.par.copy()
    par[K.P_V] = 0.0
    par[K.P_OMEGA] = 0.0
    par[K.P_CREEP] = 0.0
    dofs = _static_dofs(sys_)
    if hold_rail_lateral:
        held = _rail_lateral_dofs(sys_)
        dofs = np.array([d for d in dofs if d not in held], dtype=np.int64)
    Y = np.zeros(sys_.n_state)
    if y0:
        for b in range(sys_.nbod):
            if sys_.bod[b, K.B_KIND] != KIND_RAIL:
                Y[6 * b + 1] = y0
    args = list(sys_.args(s0))
    args[6] = par

    def resid(Yv):
        dY, _, _ = K.rhs_once(0.0, Yv, *args)
        return dY[sys_.nq + dofs]

    def jac(Yv, r0, h=1e-7):
        J = np.empty((dofs.size, dofs.size))
        for j, d in enumerate(dofs):
            Yp = Yv.copy()
            Yp[d] += h
            J[:, j] = (resid(Yp) - r0) / h
        return J

    def newton(Yv, iters: int, damped: bool) -> bool:
        """Newton iterations on ``Yv`` in place; True when converged. Damped: each step is halved until
        the residual's 2-norm falls (Armijo backtracking, at most 30 halvings), which keeps Newton
        from overshooting where Hertz contact stiffens or a contact opens."""
        for _ in range(iters):
            r = resid(Yv)
            if np.max(np.abs(r)) < tol:
                return True
            step = _newton_step(jac(Yv, r), r)
            if not damped:
                Yv[dofs] += step
                continue
            n0, lam = float(np.linalg.norm(r)), 1.0
            for _ in range(30):
                trial = Yv.copy()
                trial[dofs] += lam * step
                if float(np.linalg.norm(resid(trial))) < (1.0 - 1e-4 * lam) * n0:
                    break
                lam *= 0.5
            Yv[dofs] = trial[dofs]
        return bool(np.max(np.abs(resid(Yv))) < tol)

    par[K.P_KLIN] = 2e9
    newton(Y, 2, damped=False)  # linear contact spring: exact in one step
    par[K.P_KLIN] = 0.0
    Y_lin = Y.copy()
    # plain Newton first (the result every converging case has always had); where it fails, damped
    # Newton from the same start
    if not newton(Y, max_iter, damped=False):
        Y = Y_lin
        if not newton(Y, 4 * max_iter, damped=True):
            err = ConvergenceError(f"static equilibrium: residual {np.max(np.abs(resid(Y))):.3e} after "
                                   f"{max_iter} Newton and {4 * max_iter} damped Newton iterations")
            err.state = Y  # the last iterate: where :func:`_settle_at_rest` starts
            raise err
    return Y


def _wheel_x(sys_: System, s0: float, t: np.ndarray) -> np.ndarray:
    """Position along the route of each wheel (time, wheel)."""
    xo = sys_.bod[sys_.ws_i[:, K.W_BODY], K.B_XOFF]
    xw = s0 + sys_.par[K.P_V] * t[:, None] - np.repeat(xo, 2)[None, :]
    return xw


def simulate(
    train,
    tables,
    speed_kmh: float,
    model: str = "traction",
    route: str = "straight",
    kappa: tuple[np.ndarray, np.ndarray] | None = None,
    t_end: float | None = None,
    x_front_start: float | None = None,
    x_end: float | None = None,
    dt: float = 2e-4,
    dt_out: float = 1e-3,
    creep_law: str = "shen_hedrick_elkins",
    mu: float = 0.3,
    track=None,
    n_cars: int | None = None,
    y0: float = 0.0,
    t_loss: float = 0.02,
    tables_label: str = "",
    progress: Callable[[float], None] | None = None,
    chunk_s: float = 0.05,
    irregularity: tuple[np.ndarray, np.ndarray] | None = None,
) -> xr.Dataset:
    """Run the train over the route.

    Parameters
    ----------
    train : turnout_wear.vehicle.params.Train
    tables : StackedTables
        Contact tables along the route (``x`` from the switch toe).
    speed_kmh : float
        Speed (km/h), > 0.
    model : {"traction", "traditional"}
    route : str
        Label stored in the attributes; the curvature comes from ``kappa``.
    kappa : (s, kappa), optional
        Route curvature knots (see :func:`turnout_wear.dynamics.track.route_curvature`).
    t_end : float, optional
        Simulated time (s). Default: until the last wheelset passes ``x_end`` (or 1 s).
    x_front_start : float, optional
        Position of the front wheelset at t = 0 (m). Default: 10 m before the first table section.
    x_end : float, optional
        Route position the last wheelset must pass (default: last table section + 5 m).
    dt, dt_out : float
        Integration step and output interval (s).
    creep_law, mu, track, n_cars, t_loss
        See :func:`turnout_wear.dynamics.system.build_system`.
    y0 : float
        Initial lateral displacement of every wheelset (m), e.g. to start a kinematic oscillation.
    progress : callable, optional
        Called with the simulated time advanced in each chunk (s), e.g. ``tqdm.update``.
    irregularity : (x, irr), optional
        Track irregularities (see :mod:`turnout_wear.dynamics.irregularity`).

    Returns
    -------
    xarray.Dataset
        See :func:`_to_dataset`.

    Raises
    ------
    ContactLossError
        If a wheel is unloaded for longer than ``t_loss``, leaves the table, or the state diverges.
    """
    if not (np.isfinite(speed_kmh) and speed_kmh > 0):
        raise ScenarioError("speed_kmh", f"must be > 0, got {speed_kmh!r}")
    V = speed_kmh / 3.6
    sys_ = build_system(train, tables, V, model=model, kappa=kappa, track=track, creep_law=creep_law,
                        mu=mu, t_loss=t_loss, n_cars=n_cars)
    if irregularity is not None:
        xi_, irr = irregularity
        xi_ = np.ascontiguousarray(xi_, dtype=float)
        irr = np.ascontiguousarray(irr, dtype=float)
        if xi_.ndim != 1 or irr.shape != (xi_.size, 2, 2) or xi_.size < 2 or np.any(np.diff(xi_) <= 0):
            raise ScenarioError("irregularity", "need increasing x (n >= 2) and irr of shape (n, 2, 2)")
        sys_.irr_x, sys_.irr = xi_, irr
    return run_system(sys_, t_end=t_end, x_front_start=x_front_start, x_end=x_end, dt=dt, dt_out=dt_out,
                      y0=y0, route=route, model=model, tables_label=tables_label, progress=progress,
                      chunk_s=chunk_s)


def run_system(
    sys_: System,
    t_end: float | None = None,
    x_front_start: float | None = None,
    x_end: float | None = None,
    dt: float = 2e-4,
    dt_out: float = 1e-3,
    y0: float = 0.0,
    route: str = "",
    model: str = "",
    tables_label: str = "",
    progress: Callable[[float], None] | None = None,
    chunk_s: float = 0.05,
) -> xr.Dataset:
    """Static equilibrium, then time integration of an assembled system (see :func:`simulate`)."""
    if not (dt > 0 and dt_out >= dt):
        raise ScenarioError("dt", "need 0 < dt <= dt_out")
    V = float(sys_.par[K.P_V])
    xo_ws = sys_.bod[sys_.ws_i[:, K.W_BODY], K.B_XOFF]
    first_ws = float(xo_ws.min())
    last_ws = float(xo_ws.max())
    tx0, tx1 = float(sys_.tx[0]), float(sys_.tx[-1])
    if x_front_start is None:
        x_front_start = tx0 - 10.0
    s0 = x_front_start + first_ws
    Y = static_equilibrium(sys_, y0=y0, s0=s0)
    q_static = Y[: sys_.nq].copy()
    _, _, w_static = K.rhs_once(0.0, Y, *_static_args(sys_, s0))
    Q0 = w_static[:, :, 1].reshape(-1)
    if t_end is None:
        if sys_.tx.size > 1 or x_end is not None:
            xe = (tx1 + 5.0) if x_end is None else x_end
            t_end = (xe - (s0 - last_ws)) / V
        else:
            t_end = 1.0
    if not t_end > 0:
        raise ScenarioError("t_end", f"must be > 0, got {t_end!r}")
    n_steps = int(round(t_end / dt))
    rec_every = max(1, int(round(dt_out / dt)))
    n_rec = n_steps // rec_every + 1
    nws = sys_.n_ws
    Kc = sys_.tab.shape[3]
    rec_t = np.full(n_rec, np.nan)
    rec_q = np.zeros((n_rec, sys_.nq))
    rec_acc = np.zeros((n_rec, 6 * sys_.nbod))
    rec_c = np.zeros((n_rec, nws, 2, Kc, K.NCF))
    rec_w = np.zeros((n_rec, nws, 2, 2))
    zero_time = np.zeros(2 * nws)
    event = np.zeros(3)
    args = sys_.args(s0)
    chunk = max(rec_every, int(round(chunk_s / dt)) // rec_every * rec_every)
    t = 0.0
    done = 0
    nrec = 0
    wall0 = time.perf_counter()
    while done < n_steps:
        n = min(chunk, n_steps - done)
        t_new, nr, steps = K.run_rk4(Y, t, dt, n, rec_every, rec_t, rec_q, rec_acc, rec_c, rec_w, nrec,
                                     *args, zero_time, event)
        nrec += nr
        done += steps
        if progress is not None:
            progress(steps * dt)
        t = t_new
        if event[0] != 0:
            code = int(event[0])
            wi = int(event[1])
            label = sys_.wheel_labels[wi] if 0 <= wi < len(sys_.wheel_labels) else "?"
            x = float(s0 + V * event[2] - (xo_ws[wi // 2] if wi >= 0 else first_ws))
            raise ContactLossError(_LOSS_MESSAGES.get(code, "contact event"), float(event[2]), x, label)
    wall = time.perf_counter() - wall0
    sl = slice(0, nrec)
    return _to_dataset(sys_, s0, rec_t[sl], rec_q[sl], rec_acc[sl], rec_c[sl], rec_w[sl], q_static, Q0,
                       route=route, speed_kmh=V * 3.6, model=model or sys_.meta["model"], sim_time=t,
                       wall_time=wall, tables_label=tables_label, dt=dt)


def _static_args(sys_: System, s0: float = 0.0):
    args = list(sys_.args(s0))
    par = sys_.par.copy()
    par[K.P_V] = 0.0
    par[K.P_OMEGA] = 0.0
    par[K.P_CREEP] = 0.0
    args[6] = par
    return tuple(args)


def _to_dataset(sys_, s0, t, q, acc, c, w, q_static, Q0, **attrs) -> xr.Dataset:
    """Pack records into the output Dataset (names with units at this boundary)."""
    nws = sys_.n_ws
    Kc = c.shape[3]
    nt = t.size
    wheel = sys_.wheel_labels
    cw = c.reshape(nt, 2 * nws, Kc, K.NCF)
    wheel_dims = ("time_s", "wheel", "contact")
    wsb = sys_.ws_i[:, K.W_BODY]
    ws_labels = [lab.rsplit("_", 1)[0] for lab in wheel[::2]]
    cars = [f"car{i + 1}" for i in range(sys_.meta["n_cars"])]
    cb = np.array([7 * i for i in range(len(cars))], dtype=np.int64)
    Yw = w[:, :, :, 0].reshape(nt, 2 * nws)
    Qw = w[:, :, :, 1].reshape(nt, 2 * nws)
    with np.errstate(divide="ignore", invalid="ignore"):
        yq = np.where(Qw > 0, Yw / Qw, np.nan)
    dq = (Q0[None, :] - Qw) / Q0[None, :]
    xw = _wheel_x(sys_, s0, t)

    def wsq(k, scale=1.0, relative=True):
        ref = q_static[6 * wsb + k][None, :] if relative else 0.0
        return (q[:, 6 * wsb + k] - ref) * scale

    # lateral position of each wheelset relative to the mean of its two rails
    rl = sys_.ws_i[:, K.W_RAILL]
    rr = sys_.ws_i[:, K.W_RAILR]
    y_rel = q[:, 6 * wsb + 1] - 0.5 * (q[:, 6 * rl + 1] + q[:, 6 * rr + 1])
    data = {
        "N_N": (wheel_dims, cw[..., K.C_N]),
        "Fx_N": (wheel_dims, cw[..., K.C_FX]),
        "Fy_N": (wheel_dims, cw[..., K.C_FY]),
        "xi": (wheel_dims, cw[..., K.C_XI]),
        "eta": (wheel_dims, cw[..., K.C_ETA]),
        "phi_per_m": (wheel_dims, cw[..., K.C_PHI]),
        "y_rail_mm": (wheel_dims, cw[..., K.C_YR] * 1e3),
        "y_wheel_mm": (wheel_dims, cw[..., K.C_YW] * 1e3),
        "contact_angle_rad": (wheel_dims, cw[..., K.C_ANG]),
        "a_mm": (wheel_dims, cw[..., K.C_A] * 1e3),
        "b_mm": (wheel_dims, cw[..., K.C_B] * 1e3),
        "rail_index": (wheel_dims, cw[..., K.C_RI]),
        "in_contact": (wheel_dims, cw[..., K.C_ACT]),
        "Y_N": (("time_s", "wheel"), Yw),
        "Q_N": (("time_s", "wheel"), Qw),
        "Y_over_Q": (("time_s", "wheel"), yq),
        "unloading": (("time_s", "wheel"), dq),
        "x_m": (("time_s", "wheel"), xw),
        "ws_y_mm": (("time_s", "wheelset"), wsq(1, 1e3, relative=False)),
        "ws_y_rel_mm": (("time_s", "wheelset"), y_rel * 1e3),
        "ws_z_mm": (("time_s", "wheelset"), wsq(2, 1e3)),
        "ws_roll_mrad": (("time_s", "wheelset"), wsq(3, 1e3)),
        "ws_yaw_mrad": (("time_s", "wheelset"), wsq(5, 1e3, relative=False)),
        "ws_x_mm": (("time_s", "wheelset"), wsq(0, 1e3)),
        "carbody_ax_m_s2": (("time_s", "car"), acc[:, 6 * cb + 0]),
        "carbody_ay_m_s2": (("time_s", "car"), acc[:, 6 * cb + 1]),
        "carbody_az_m_s2": (("time_s", "car"), acc[:, 6 * cb + 2]),
        "carbody_y_mm": (("time_s", "car"), q[:, 6 * cb + 1] * 1e3),
        "Q_static_N": (("wheel",), Q0),
    }
    ds = xr.Dataset(
        {k: xr.DataArray(v[1], dims=v[0]) for k, v in data.items()},
        coords={"time_s": t, "wheel": wheel, "contact": np.arange(Kc), "wheelset": ws_labels, "car": cars},
    )
    ds.attrs.update(
        route=attrs["route"], speed_kmh=float(attrs["speed_kmh"]), model=attrs["model"],
        sim_time_s=float(attrs["sim_time"]), wall_time_s=float(attrs["wall_time"]),
        creep_law=sys_.meta["creep_law"], mu=float(sys_.meta["mu"]), dt_s=float(attrs["dt"]),
        tables=attrs["tables_label"], powered_cars=np.array(sys_.meta["powered_cars"], dtype=np.int64),
        traction_force_per_powered_ws_N=float(sys_.traction_force_per_ws),
        running_resistance_N=float(sys_.resistance_total),
        car_mass_kg=float(sys_.vehicle_mass_per_car),
        x_front_ws_start_m=float(s0 - sys_.bod[sys_.ws_i[:, K.W_BODY], K.B_XOFF].min()),
        powered_ws=np.array(sys_.powered_ws, dtype=np.int64),
    )
    return ds


def save_result(ds: xr.Dataset, path) -> None:
    """Write a result Dataset to NetCDF (h5netcdf engine)."""
    ds.to_netcdf(path, engine="h5netcdf")


def section_contact_states(result: xr.Dataset, x_sections) -> xr.Dataset:
    """Contact state of every wheel as it crosses each turnout section (input of the wear loop).

    Linear interpolation in the wheel's route position ``x`` between the two records around the
    crossing; ``rail_index`` and ``in_contact``, and every slot quantity where the slot holds different
    points in the two records, from the nearer record. Sections not crossed by a wheel during the run
    are NaN.

    Parameters
    ----------
    result : xarray.Dataset
        Output of :func:`simulate`.
    x_sections : array_like
        Section positions along the route (m).

    Returns
    -------
    xarray.Dataset
        dims ``(section, wheel, contact)``; SI values: ``y_m`` (wheelset lateral displacement relative to
        the track), ``psi_rad`` (yaw), ``N_N``, ``Fx_N``, ``Fy_N`` (contact-local, on the wheel), ``xi``,
        ``eta``, ``phi_per_m``, ``y_rail_m``, ``y_wheel_m``, ``angle_rad``, ``a_m``, ``b_m`` (Hertz
        semi-axes), ``rail_index``, ``in_contact``, ``V_m_s`` (rolling speed).
    """
    xs = np.asarray(x_sections, dtype=float).reshape(-1)
    x = result["x_m"].values
    nt, nw = x.shape
    nk = result.sizes["contact"]
    ns = xs.size
    out = {k: np.full((ns, nw, nk), np.nan) for k in ("N_N", "Fx_N", "Fy_N", "xi", "eta", "phi_per_m",
                                                      "y_rail_m", "y_wheel_m", "angle_rad", "a_m", "b_m",
                                                      "rail_index", "in_contact")}
    y = np.full((ns, nw), np.nan)
    psi = np.full((ns, nw), np.nan)
    src = {"N_N": ("N_N", 1.0), "Fx_N": ("Fx_N", 1.0), "Fy_N": ("Fy_N", 1.0), "xi": ("xi", 1.0),
           "eta": ("eta", 1.0), "phi_per_m": ("phi_per_m", 1.0), "y_rail_m": ("y_rail_mm", 1e-3),
           "y_wheel_m": ("y_wheel_mm", 1e-3), "angle_rad": ("contact_angle_rad", 1.0), "a_m": ("a_mm", 1e-3),
           "b_m": ("b_mm", 1e-3)}
    ws_y = result["ws_y_rel_mm"].values * 1e-3
    ws_psi = result["ws_yaw_mrad"].values * 1e-3
    for j in range(nw):
        xj = x[:, j]
        inside = (xs >= xj[0]) & (xs <= xj[-1])
        if not inside.any() or nt < 2:
            continue
        i1 = np.clip(np.searchsorted(xj, xs[inside]), 1, nt - 1)
        i0 = i1 - 1
        wgt = (xs[inside] - xj[i0]) / (xj[i1] - xj[i0])
        near = np.where(wgt < 0.5, i0, i1)
        # a slot may hold different points in the two records (transfer between rails, point jumps):
        # there the nearer record is taken instead of a blend
        ri = result["rail_index"].values[:, j, :]
        act = result["in_contact"].values[:, j, :]
        same = (ri[i0] == ri[i1]) & (act[i0] == act[i1])
        for key, (var, sc) in src.items():
            v = result[var].values[:, j, :] * sc
            lerp = v[i0] * (1 - wgt)[:, None] + v[i1] * wgt[:, None]
            out[key][inside, j, :] = np.where(same, lerp, v[near])
        for key, var in (("rail_index", "rail_index"), ("in_contact", "in_contact")):
            out[key][inside, j, :] = result[var].values[near, j, :]
        y[inside, j] = ws_y[i0, j // 2] * (1 - wgt) + ws_y[i1, j // 2] * wgt
        psi[inside, j] = ws_psi[i0, j // 2] * (1 - wgt) + ws_psi[i1, j // 2] * wgt
    V = float(result.attrs["speed_kmh"]) / 3.6
    dims = ("section", "wheel", "contact")
    ds = xr.Dataset(
        {k: (dims, v) for k, v in out.items()},
        coords={"section": np.arange(ns), "x_m": ("section", xs), "wheel": result["wheel"].values,
                "contact": result["contact"].values},
    )
    ds["y_m"] = (("section", "wheel"), y)
    ds["psi_rad"] = (("section", "wheel"), psi)
    ds["V_m_s"] = (("section", "wheel"), np.where(np.isnan(y), np.nan, V))
    return ds


def section_contact_arrays(result: xr.Dataset, x_sections) -> dict[str, np.ndarray]:
    """:func:`section_contact_states` as a dict of numpy arrays (same names)."""
    ds = section_contact_states(result, x_sections)
    return {k: ds[k].values for k in ds.data_vars} | {"x_m": ds["x_m"].values}
