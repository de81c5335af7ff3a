"""Assembly of the train-track system into the plain arrays of :mod:`turnout_wear.dynamics.kernel`.

Bodies per car (front to rear): car body, frame 1, frame 2, wheelsets 1-4; after all cars the
co-running rail bodies (two per wheelset). Axle boxes (two per wheelset, left then right) carry one
pitch coordinate each. Car ``c`` (1-based) has its centre ``(c - 1/2) L`` behind the front of the train
(``L`` = car length); body offsets are measured backwards from the train front.

Elements per bogie: two air springs, two lateral dampers, two anti-yaw dampers (Maxwell), anti-roll
bar (roll), traction rod (longitudinal), bump stop (lateral, with clearance); per axle box: coil spring,
vertical damper, arm node. Couplers between adjacent car bodies; rail bodies on ground springs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from turnout_wear.conventions import G_ACC, shear_modulus, wheel_label
from turnout_wear.dynamics import kernel as K
from turnout_wear.dynamics.contact_law import DYNAMICS_CREEP_LAWS, hertz_constants, kalker_table
from turnout_wear.dynamics.track import TrackSupport
from turnout_wear.errors import ScenarioError
from turnout_wear.vehicle.params import Train

KIND_CAR, KIND_FRAME, KIND_WS, KIND_RAIL = 0, 1, 2, 3
MODELS = ("traction", "traditional")


@dataclass
class System:
    """Everything the kernel needs, plus labels. The table arrays (``tx, ty, troll, tdz, tab``) may be
    shared with other systems built from the same tables (:func:`_table_arrays`): do not write to them."""

    bod: np.ndarray
    boxI: np.ndarray
    ele_i: np.ndarray
    ele_f: np.ndarray
    ws_i: np.ndarray
    fext: np.ndarray
    par: np.ndarray
    kap_s: np.ndarray
    kap_v: np.ndarray
    tx: np.ndarray
    ty: np.ndarray
    troll: np.ndarray
    tdz: np.ndarray
    tab: np.ndarray
    ktab: np.ndarray
    n_mx: int
    body_names: list[str]
    wheel_labels: list[str]
    car_of_ws: np.ndarray
    powered_ws: np.ndarray
    traction_force_per_ws: float
    resistance_total: float
    vehicle_mass_per_car: float
    meta: dict = field(default_factory=dict)
    #: track irregularities: positions (m) and per rail (left, right) lateral and vertical deviation (m)
    irr_x: np.ndarray = field(default_factory=lambda: np.zeros(1))
    irr: np.ndarray = field(default_factory=lambda: np.zeros((1, 2, 2)))

    @property
    def nbod(self) -> int:
        return self.bod.shape[0]

    @property
    def nq(self) -> int:
        return 6 * self.nbod + self.boxI.shape[0]

    @property
    def n_state(self) -> int:
        return 2 * self.nq + self.n_mx

    @property
    def n_ws(self) -> int:
        return self.ws_i.shape[0]

    def args(self, s0: float):
        """Positional arguments shared by the kernel functions after the state/time arguments."""
        return (self.bod, self.boxI, self.ele_i, self.ele_f, self.ws_i, self.fext, self.par,
                self.kap_s, self.kap_v, float(s0), self.tx, self.ty, self.troll, self.tdz, self.tab,
                self.ktab, self.irr_x, self.irr)

    def body_xoff(self, b: int) -> float:
        return float(self.bod[b, K.B_XOFF])


class _Builder:
    def __init__(self):
        self.bodies: list[tuple] = []
        self.names: list[str] = []
        self.boxI: list[float] = []
        self.ei: list[list[int]] = []
        self.ef: list[np.ndarray] = []
        self.n_mx = 0

    def body(self, name, mass6, locked, xoff, kind):
        m = np.asarray(mass6, float)
        inv = np.where(np.asarray(locked, bool), 0.0, 1.0 / np.where(m > 0, m, 1.0))
        self.bodies.append((m, inv, xoff, kind))
        self.names.append(name)
        return len(self.bodies) - 1

    def box(self, Iyy):
        self.boxI.append(1.0 / Iyy)
        return len(self.boxI) - 1

    def element(self, a, ra, b, rb, k=(0,) * 6, c=(0,) * 6, boxa=-1, boxb=-1, typ=0, par=(0,) * 6):
        row = np.zeros(24)
        row[0:3] = ra
        row[3:6] = rb
        row[6:12] = k
        row[12:18] = c
        row[18:24] = par
        mx = -1
        if typ == 2:
            mx = self.n_mx
            self.n_mx += 1
        self.ei.append([a, b, boxa, boxb, typ, mx])
        self.ef.append(row)


def _compress_curvature(s, k, tol: float = 1e-12):
    """Drop curvature knots through which the piecewise-linear curvature is straight (the kernel
    integrates the curvature over each body's length, so fewer knots are cheaper; exact)."""
    s = np.asarray(s, float).reshape(-1)
    k = np.asarray(k, float).reshape(-1)
    if s.size != k.size or s.size == 0:
        raise ScenarioError("kappa", "curvature knots and values must have the same, non-zero length")
    if s.size > 1 and np.any(np.diff(s) <= 0):
        raise ScenarioError("kappa", "curvature knots must be strictly increasing")
    if np.all(k == k[0]):
        return s[:1].copy(), k[:1].copy()
    slope = np.diff(k) / np.diff(s)
    keep = np.r_[True, np.abs(np.diff(slope)) > tol * (1.0 + np.abs(slope[1:])), True]
    return s[keep].copy(), k[keep].copy()


#: Smallest curvature sum (1/m) used for the Hertz constants of a table point (see _table_arrays).
CURVATURE_FLOOR = 0.25


def slot_mode(tables) -> float:
    """Kernel slot mode of a table object: consistent slots (``consistent_slots`` true, e.g.
    :class:`~turnout_wear.contact.geometry.component_tables.ComponentStackedTables`) or per node."""
    return float(K.SLOTS_CONSISTENT if bool(getattr(tables, "consistent_slots", False)) else K.SLOTS_PER_NODE)


#: The last packed tables: ``(tables, E, nu, arrays)``. The realisations of one update run on the same
#: table object, and packing the route's 532 x 61 x 2 x 4 table costs about 0.2 s per passage; the
#: kernel only reads the arrays, so systems built from the same tables share them.
_LAST_PACKED: list = []


def _table_arrays(tables, E, nu):
    """The kernel's arrays of a ``StackedTables`` (:func:`_pack_tables`), reused for the same table
    object and material as the last call."""
    if _LAST_PACKED and _LAST_PACKED[0] is tables and _LAST_PACKED[1] == E and _LAST_PACKED[2] == nu:
        return _LAST_PACKED[3]
    arrays = _pack_tables(tables, E, nu)
    _LAST_PACKED[:] = [tables, E, nu, arrays]
    return arrays


def _pack_tables(tables, E, nu):
    """Pack a ``StackedTables`` (any object with its fields) into the kernel's arrays."""
    tx = np.ascontiguousarray(np.asarray(tables.x, float))
    ty = np.ascontiguousarray(np.asarray(tables.y, float))
    shape = np.asarray(tables.active).shape
    if len(shape) != 4 or shape[0] != tx.size or shape[1] != ty.size or shape[2] != 2:
        raise ValueError(f"contact tables have inconsistent shapes: {shape} for x {tx.size}, y {ty.size}")
    tab = np.zeros(shape + (K.NTF,))
    # conformal or locally concave contact (curvature sum <= 0, e.g. a conical tread on a flat or
    # machined rail head) has no Hertz solution; it is treated as Hertzian with the curvature sum
    # floored at CURVATURE_FLOOR, i.e. an equivalent radius of at most 2 m (simplification), instead of
    # dropping the point (which unloads the wheel)
    act0 = np.asarray(tables.active, float) > 0
    A = np.where(act0, np.maximum(np.asarray(tables.A, float), CURVATURE_FLOOR), tables.A)
    Bc = np.where(act0, np.maximum(np.asarray(tables.B, float), CURVATURE_FLOOR), tables.B)
    CH, ka, kb = hertz_constants(A, Bc, E, nu)
    act = np.asarray(tables.active, float) * (CH > 0)
    tab[..., K.F_ACTIVE] = act
    tab[..., K.F_YW] = tables.y_wheel
    tab[..., K.F_YR] = tables.y_rail
    tab[..., K.F_ZR] = tables.z_rail
    tab[..., K.F_ANG] = tables.angle
    tab[..., K.F_RR] = tables.rolling_radius
    tab[..., K.F_GAP] = tables.gap
    tab[..., K.F_CH] = CH
    tab[..., K.F_KA] = ka
    tab[..., K.F_KB] = kb
    tab[..., K.F_RI] = tables.rail_index
    # per-component tables: each rail component rolls about its own head centre (crown), not about
    # the side's reference rail (a wing or switch rail 25-70 mm from it would otherwise get a lever
    # that rolls the co-running rail body by several mrad); legacy tables: about the profile origin
    centre = getattr(tables, "y_centre", None)
    tab[..., K.F_YC] = np.asarray(tables.y_rail, float) - (np.asarray(centre, float) if centre is not None else 0.0)
    tab = np.where(act[..., None] > 0, tab, 0.0)
    troll = np.ascontiguousarray(np.asarray(tables.roll, float).reshape(tx.size, ty.size))
    tdz = np.ascontiguousarray(np.asarray(tables.dz, float).reshape(tx.size, ty.size))
    return tx, ty, troll, tdz, np.ascontiguousarray(tab)


def _add_track_rails(B, rows, track, name) -> None:
    """One co-running 3-DOF rail body per wheelset row and side, on the track's spring/damper to ground;
    its index goes into ``row[4 + side]``. ``name(w, side)`` labels the body."""
    for w, row in enumerate(rows):
        xoff = B.bodies[row[0]][2]
        for s, side in enumerate(("left", "right")):
            ir = B.body(name(w, side), [1.0, track.m_y, track.m_z, track.I_phi, 1.0, 1.0],
                        [True, False, False, False, True, True], xoff, KIND_RAIL)
            B.element(-1, (0, 0, 0), ir, (0, 0, 0), k=(0, track.Ky, track.Kz, track.K_phi, 0, 0),
                      c=(0, track.Cy, track.Cz, track.C_phi, 0, 0))
            row[4 + s] = ir


def _body_array(B) -> np.ndarray:
    """Body table of the kernel: masses and inertias, held coordinates, x offset, kind."""
    bod = np.zeros((len(B.bodies), 14))
    for i, (m, inv, xoff, kind) in enumerate(B.bodies):
        bod[i, 0:6] = m
        bod[i, 6:12] = inv
        bod[i, K.B_XOFF] = xoff
        bod[i, K.B_KIND] = kind
    return bod


def build_system(
    train: Train,
    tables,
    speed: float,
    model: str = "traction",
    kappa: tuple[np.ndarray, np.ndarray] | None = None,
    track: TrackSupport | None = None,
    creep_law: str = "shen_hedrick_elkins",
    mu: float = 0.3,
    E: float = 206e9,
    nu: float = 0.3,
    t_loss: float = 0.02,
    n_cars: int | None = None,
) -> System:
    """Assemble the train on its co-running track.

    Parameters
    ----------
    train : Train
        Vehicle parameters, powered flags, coupler, resistance.
    tables : StackedTables
        Contact tables (nx = 1 for a single section).
    speed : float
        Train speed V (m/s), > 0.
    model : {"traction", "traditional"}
        ``traction``: running resistance ``w0 (V) * weight`` applied evenly to the car bodies, balanced
        by equal torques on the powered wheelsets (reaction on their frames); ``traditional``: coasting,
        neither.
    kappa : (s, kappa) arrays, optional
        Route curvature knots; default straight.
    track : TrackSupport, optional
        Default :meth:`TrackSupport.from_rail_and_fasteners`.
    creep_law : str
        ``"kalker_linear"``, ``"shen_hedrick_elkins"`` or ``"polach"``.
    mu : float
        Coefficient of friction.
    E, nu : float
        Elastic constants of wheel and rail.
    t_loss : float
        A wheel unloaded for longer than this (s) stops the run with a contact-loss event.
    n_cars : int, optional
        Use only the first ``n_cars`` cars of the train (tests use 1).
    """
    if not (np.isfinite(speed) and speed > 0):
        raise ScenarioError("speed_kmh", f"must be > 0, got {speed * 3.6!r}")
    if model not in MODELS:
        raise ScenarioError("model", f"unknown model {model!r} (valid: {', '.join(MODELS)})")
    law = DYNAMICS_CREEP_LAWS.get(creep_law)
    if not (0 < mu < 2):
        raise ScenarioError("mu", f"must be in (0, 2), got {mu!r}")
    track = track or TrackSupport.from_rail_and_fasteners()
    veh = train.vehicle
    powered = list(train.powered)[: (n_cars or train.n_cars)]
    ncar = len(powered)
    g = veh.geometry
    cb, fr, wsp, bx = veh.car_body, veh.frame, veh.wheelset, veh.axle_box
    p, s2 = veh.primary, veh.secondary
    L = g.car_length
    lb = 0.5 * g.bogie_distance
    lw = 0.5 * g.wheelbase
    r0 = g.wheel_radius
    dp = p.spring_half_span
    B = _Builder()
    ws_rows = []
    car_of_ws = []
    pow_ws = []
    for c in range(ncar):
        xc = (c + 0.5) * L
        icb = B.body(f"car{c + 1}_body", [cb.mass] * 3 + [cb.Ixx, cb.Iyy, cb.Izz], [False] * 6, xc, KIND_CAR)
        for j, xb in enumerate((lb, -lb)):
            ifr = B.body(f"car{c + 1}_frame{j + 1}", [fr.mass] * 3 + [fr.Ixx, fr.Iyy, fr.Izz], [False] * 6,
                         xc - xb, KIND_FRAME)
            zcf = cb.z_cg
            zff = fr.z_cg
            for sg in (1.0, -1.0):
                B.element(icb, (xb, sg * s2.half_span, s2.z_top - zcf), ifr, (0, sg * s2.half_span, s2.z_bottom - zff),
                          k=(s2.kx, s2.ky, s2.kz, 0, 0, 0), c=(0, 0, s2.cz, 0, 0, 0))
                B.element(icb, (xb, sg * s2.half_span, s2.z_lateral_damper - zcf), ifr,
                          (0, sg * s2.half_span, s2.z_lateral_damper - zff), c=(0, s2.cy, 0, 0, 0, 0))
                B.element(icb, (xb, sg * s2.anti_yaw_half_span, s2.z_anti_yaw - zcf), ifr,
                          (0, sg * s2.anti_yaw_half_span, s2.z_anti_yaw - zff), typ=2,
                          par=(0, 0, s2.anti_yaw_k_series, s2.anti_yaw_c, s2.anti_yaw_blowoff_force,
                               s2.anti_yaw_c_blowoff))
            B.element(icb, (xb, 0, 0), ifr, (0, 0, 0), k=(0, 0, 0, s2.anti_roll_k, 0, 0))
            B.element(icb, (xb, 0, s2.z_traction_rod - zcf), ifr, (0, 0, s2.z_traction_rod - zff),
                      k=(s2.traction_rod_k, 0, 0, 0, 0, 0))
            B.element(icb, (xb, 0, 0.5 * (s2.z_top + s2.z_bottom) - zcf), ifr,
                      (0, 0, 0.5 * (s2.z_top + s2.z_bottom) - zff),
                      k=(0, s2.bump_stop_k, 0, 0, 0, 0), typ=1, par=(s2.bump_stop_clearance, 0, 0, 0, 0, 0))
            for i, xw in enumerate((lw, -lw)):
                m_t = wsp.mass + 2 * bx.mass
                I_rx = wsp.Ixx + 2 * bx.mass * dp * dp
                I_rz = wsp.Izz + 2 * bx.mass * dp * dp
                iws = B.body(f"car{c + 1}_ws{2 * j + i + 1}", [m_t] * 3 + [I_rx, wsp.Iyy, I_rz], [False] * 6,
                             xc - xb - xw, KIND_WS)
                boxes = []
                for sg in (1.0, -1.0):
                    ib = B.box(bx.Iyy)
                    boxes.append(ib)
                    sx = 1.0 if xw > 0 else -1.0
                    B.element(ifr, (xw, sg * dp, p.z_spring_top - zff), iws, (0, sg * dp, p.z_spring_bottom - r0),
                              k=(p.kx, p.ky, p.kz, 0, 0, 0), boxb=ib)
                    xd = sx * p.damper_dx
                    B.element(ifr, (xd, sg * dp, p.z_damper_top - zff), iws,
                              (xd - xw, sg * dp, p.z_damper_bottom - r0), c=(0, 0, p.cz, 0, 0, 0), boxb=ib)
                    xn = sx * p.node_dx
                    B.element(ifr, (xn, sg * dp, p.z_node - zff), iws, (xn - xw, sg * dp, p.z_node - r0),
                              k=(p.node_kx, p.node_ky, p.node_kz, 0, 0, 0),
                              c=(p.node_cx, p.node_cx, p.node_cx, 0, 0, 0), boxb=ib)
                ws_rows.append([iws, ifr, boxes[0], boxes[1], -1, -1])
                car_of_ws.append(c)
                pow_ws.append(bool(powered[c]))
    nveh = len(B.bodies)
    # couplers
    cp = train.coupler
    for c in range(ncar - 1):
        a = 7 * c
        b = 7 * (c + 1)
        B.element(a, (-0.5 * L, 0, g.z_coupler - cb.z_cg), b, (0.5 * L, 0, g.z_coupler - cb.z_cg),
                  k=(cp.kx, cp.ky, cp.kz, 0, 0, 0), c=(cp.cx, cp.cy, cp.cz, 0, 0, 0))
    # co-running rails
    _add_track_rails(B, ws_rows, track, lambda w, side: f"rail_{w}_{side}")
    bod = _body_array(B)
    nb_ = len(B.bodies)
    # external constant loads: gravity, resistance, traction
    fext = np.zeros((nb_, 6))
    fext[:, 2] = -bod[:, 0] * G_ACC
    fext[nveh:, 2] = -track.m_z * G_ACC
    car_mass = veh.total_mass
    weight = ncar * car_mass * G_ACC
    R = train.resistance.force(speed, weight) if model == "traction" else 0.0
    n_pow = int(sum(pow_ws))
    Ft = R / n_pow if (model == "traction" and n_pow > 0) else 0.0
    if model == "traction" and n_pow == 0:
        raise ScenarioError("train.powered", "the traction model needs at least one powered car")
    for c in range(ncar):
        fext[7 * c, 0] -= R / ncar
    for w, row in enumerate(ws_rows):
        if pow_ws[w]:
            T = Ft * r0
            fext[row[0], 4] += T
            fext[row[1], 4] -= T
    par = np.zeros(K.NPAR)
    par[K.P_V] = speed
    par[K.P_G] = G_ACC
    par[K.P_B0] = g.contact_half_span
    par[K.P_R0] = r0
    par[K.P_HR] = track.h_rail
    par[K.P_MU] = mu
    par[K.P_GMOD] = shear_modulus(E, nu)
    par[K.P_LAW] = law.code
    par[K.P_TLOSS] = t_loss
    par[K.P_KLIN] = 0.0
    par[K.P_CREEP] = 1.0
    par[K.P_OMEGA] = speed / r0
    par[K.P_NU] = nu
    par[K.P_SLOTS] = slot_mode(tables)
    ks, kv = _compress_curvature(*(kappa if kappa is not None else (np.array([0.0]), np.array([0.0]))))
    tx, ty, troll, tdz, tab = _table_arrays(tables, E, nu)
    labels = []
    for w in range(len(ws_rows)):
        c = car_of_ws[w]
        wi = w - 4 * c + 1
        labels += [wheel_label(c + 1, wi, "left"), wheel_label(c + 1, wi, "right")]
    return System(
        bod=bod, boxI=np.array(B.boxI), ele_i=np.array(B.ei, dtype=np.int64), ele_f=np.array(B.ef),
        ws_i=np.array(ws_rows, dtype=np.int64), fext=fext, par=par,
        kap_s=np.ascontiguousarray(ks, dtype=float), kap_v=np.ascontiguousarray(kv, dtype=float),
        tx=tx, ty=ty, troll=troll, tdz=tdz, tab=tab, ktab=kalker_table(nu), n_mx=B.n_mx,
        body_names=B.names, wheel_labels=labels, car_of_ws=np.array(car_of_ws),
        powered_ws=np.array(pow_ws), traction_force_per_ws=Ft, resistance_total=R,
        vehicle_mass_per_car=car_mass,
        meta={"n_cars": ncar, "model": model, "creep_law": creep_law, "mu": mu, "speed": speed,
              "powered_cars": [i + 1 for i, p_ in enumerate(powered) if p_]},
    )


def build_rig(
    vehicle,
    tables,
    speed: float,
    layout: str = "wheelset",
    extra_load: float = 0.0,
    track: TrackSupport | None = None,
    creep_law: str = "kalker_linear",
    mu: float = 0.3,
    E: float = 206e9,
    nu: float = 0.3,
    k_rigid: float = 2e8,
) -> System:
    """A validation rig: one free wheelset, or two wheelsets joined rigidly to a frame.

    Parameters
    ----------
    vehicle : Vehicle
        Source of wheelset/frame masses and of the geometry (wheelbase, r0, b0).
    tables : StackedTables
        Contact tables.
    speed : float
        Speed (m/s).
    layout : {"wheelset", "rigid_bogie"}
        ``rigid_bogie``: the wheelsets sit at +-wheelbase/2 on a frame through stiff springs
        ``k_rigid`` (N/m, all directions, at +-b0 laterally), a rigid bogie for frequencies far below
        ``sqrt(k_rigid / m)``.
    extra_load : float
        Additional vertical force on each wheelset (N), e.g. the car-body share of an axle load.
    """
    if layout not in ("wheelset", "rigid_bogie"):
        raise ScenarioError("layout", f"unknown rig layout {layout!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise ScenarioError("speed_kmh", f"must be > 0, got {speed * 3.6!r}")
    track = track or TrackSupport.from_rail_and_fasteners()
    g = vehicle.geometry
    wsp, fr = vehicle.wheelset, vehicle.frame
    b0 = g.contact_half_span
    B = _Builder()
    rows = []
    if layout == "wheelset":
        iws = B.body("ws1", [wsp.mass] * 3 + [wsp.Ixx, wsp.Iyy, wsp.Izz], [False] * 6, 0.0, KIND_WS)
        rows.append([iws, -1, -1, -1, -1, -1])
    else:
        ifr = B.body("frame", [fr.mass] * 3 + [fr.Ixx, fr.Iyy, fr.Izz], [False] * 6, 0.0, KIND_FRAME)
        for i, xw in enumerate((0.5 * g.wheelbase, -0.5 * g.wheelbase)):
            iws = B.body(f"ws{i + 1}", [wsp.mass] * 3 + [wsp.Ixx, wsp.Iyy, wsp.Izz], [False] * 6, -xw, KIND_WS)
            for sg in (1.0, -1.0):
                B.element(ifr, (xw, sg * b0, g.wheel_radius - fr.z_cg), iws, (0, sg * b0, 0),
                          k=(k_rigid,) * 3 + (0, 0, 0), c=(1e-3 * k_rigid,) * 3 + (0, 0, 0))
            rows.append([iws, ifr, -1, -1, -1, -1])
    _add_track_rails(B, rows, track, lambda w, side: f"rail_{side}")
    bod = _body_array(B)
    nb_ = len(B.bodies)
    fext = np.zeros((nb_, 6))
    fext[:, 2] = -bod[:, 0] * G_ACC
    for i in range(nb_):
        if bod[i, K.B_KIND] == KIND_RAIL:
            fext[i, 2] = -track.m_z * G_ACC
    for row in rows:
        fext[row[0], 2] -= extra_load
    par = np.zeros(K.NPAR)
    par[K.P_V] = speed
    par[K.P_G] = G_ACC
    par[K.P_B0] = b0
    par[K.P_R0] = g.wheel_radius
    par[K.P_HR] = track.h_rail
    par[K.P_MU] = mu
    par[K.P_GMOD] = shear_modulus(E, nu)
    par[K.P_LAW] = DYNAMICS_CREEP_LAWS.get(creep_law).code
    par[K.P_TLOSS] = 0.02
    par[K.P_CREEP] = 1.0
    par[K.P_OMEGA] = speed / g.wheel_radius
    par[K.P_NU] = nu
    par[K.P_SLOTS] = slot_mode(tables)
    tx, ty, troll, tdz, tab = _table_arrays(tables, E, nu)
    labels = []
    for w in range(len(rows)):
        labels += [f"ws{w + 1}_left", f"ws{w + 1}_right"]
    mass = sum(B.bodies[i][0][0] for i in range(nb_) if B.bodies[i][3] != KIND_RAIL)
    return System(
        bod=bod, boxI=np.zeros(0), ele_i=np.array(B.ei, dtype=np.int64).reshape(-1, 6),
        ele_f=np.array(B.ef).reshape(-1, 24), ws_i=np.array(rows, dtype=np.int64), fext=fext, par=par,
        kap_s=np.zeros(1), kap_v=np.zeros(1), tx=tx, ty=ty, troll=troll, tdz=tdz, tab=tab,
        ktab=kalker_table(nu), n_mx=B.n_mx, body_names=B.names, wheel_labels=labels,
        car_of_ws=np.zeros(len(rows), dtype=np.int64), powered_ws=np.zeros(len(rows), bool),
        traction_force_per_ws=0.0, resistance_total=0.0, vehicle_mass_per_car=mass,
        meta={"n_cars": 0, "model": "traditional", "creep_law": creep_law, "mu": mu, "speed": speed,
              "powered_cars": []},
    )
