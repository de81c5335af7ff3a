"""The paper's comparison of the wear models (its Table 2), computed as the paper computes it.

The case (paper, "Comparison of the turnout wear models" and "Wear models"): ONE contact, the LMA wheel
tread on the STRAIGHT SWITCH RAIL of the built-in CN18 turnout at the section where that rail's top is
30 mm wide (straight route), normal load ``N = 62.64 kN`` and friction ``f = 0.35`` ("the normal load
between the wheel and rail is N = 62.64kN, and the allowable adhesion coefficient is f = 0.35"), wear in
the sliding zone of that patch only. Steps:

1. **Section and patch.** :meth:`~turnout_wear.turnout.model.Turnout.section_at_top_width` gives the
   section; the wheelset is placed at lateral shift ``yw`` (default 0) toward the switch rail on the
   track section the dynamics and the wear engine use
   (:func:`turnout_wear.contact.geometry.tables.turnout_section`); of the guided wheel's contact points
   the one carrying most of the wheel load (Hertz load split) must be on the switch rail, else
   :class:`PaperCaseError` (the design guarantees tread contact on the straight switch rail at
   ``yw = 0`` and 3 mm, ``docs/decisions/turnout-geometry.md``). That patch carries the whole ``N``
   (the paper's "normal load between the wheel and rail"), built with Kik-Piotrowski (normal) and solved
   with FASTSIM (tangential), the models the wear engine uses by default.
2. **Creepages** ``(xi, eta, phi)`` from the project's vehicle dynamics at that section
   (:func:`dynamics_creepages`): one CRH380A-type car, straight route, 350 km/h, traction model, no
   track irregularity, friction 0.35; the creepages of the switch-rail contact of the guided wheel of
   each wheelset as it crosses the section (:func:`turnout_wear.dynamics.simulate.section_contact_arrays`),
   averaged over the car's wheelsets. Or given explicitly (``PaperCase.creepages``).
3. **Per model** (``archard``, ``wear_index``, ``wear_work``, ``zobory``;
   :func:`turnout_wear.wear.base.patch_wear`): the 2-D maximum depth (largest ``depth_cell``, m per
   passage); the wear range, as the area of the cells (and the lateral width of the strips) whose depth
   exceeds ONE absolute threshold shared by all models, ``threshold_rel`` (1 %) of the largest 2-D
   maximum of the four models (a per-model relative threshold makes every range ratio 1 for a single
   patch; the paper's range ratios grow with its depth ratios, which fits one shared threshold); and the
   wear computation time (best of ``repeats`` timings of ``calls`` calls of ``patch_wear``).
4. **Ratios** Archard / model beside the paper's (:data:`PAPER_TABLE2`).

What still differs from the paper, and why (also written into the outputs, :func:`differences`):

* the wear-work coefficient is derived (the USFD mild-regime slope) and Zobory's coefficients are
  provisional placeholders (``docs/decisions/wear-models.md``); with them, wherever
  ``T gamma / A < 10.4 N/mm^2`` (the USFD mild regime) wear index, wear work and Zobory give the same
  depth, so their three ratios coincide unless the patch reaches the severe regime;
* Archard's coefficient comes from Jendel's map as transcribed from the secondary literature;
* time ratios measure our numpy implementations of a few array operations on a 40 x 40 patch (tens of
  microseconds), not the paper's MATLAB programs; they depend on the implementation, not the physics;
* the creepages are the project's dynamics (our vehicle model and contact tables), not SIMPACK's, and
  the paper does not state its creepages.
"""

from __future__ import annotations

import csv
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from turnout_wear.contact.geometry import WheelsetGeometry, contact_points
from turnout_wear.contact.geometry.tables import turnout_section
from turnout_wear.contact.mechanics import normal_patch, solve_point
from turnout_wear.contact.normal import NORMAL_MODELS, split_load
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.conventions import E_STEEL, KMH, MM, NU_STEEL
from turnout_wear.dynamics.routes import route_setup
from turnout_wear.dynamics.simulate import section_contact_arrays, simulate
from turnout_wear.errors import TurnoutWearError
from turnout_wear.plotting import figure
from turnout_wear.profiles import builtin_profile
from turnout_wear.tables import write_csv
from turnout_wear.turnout import builtin_turnout
from turnout_wear.vehicle.params import load_train
from turnout_wear.wear.base import RAIL_U71MN, PatchWear, cell_state, patch_wear, sliding_mask
from turnout_wear.wear.models import make_wear_model

#: The four models of the paper's Table 2, Archard first (the reference of the ratios).
MODELS = ("archard", "wear_index", "wear_work", "zobory")

#: The paper's Archard / model ratios (section "Comparison of the turnout wear models"): maximum wear
#: ("4.97 times, 4.67 times, and 10.95 times higher"), wear range ("1.44 times, 1.33 times, and 1.72
#: times higher") and computation time ("1.5 times, 5.4 times, and 1.9 times longer").
PAPER_TABLE2 = {
    "wear_index": {"max": 4.97, "range": 1.44, "time": 1.5},
    "wear_work": {"max": 4.67, "range": 1.33, "time": 5.4},
    "zobory": {"max": 10.95, "range": 1.72, "time": 1.9},
}

#: Bounds on explicitly given creepages: |xi|, |eta| (dimensionless) and |phi| (1/m).
MAX_CREEPAGE = 1.0
MAX_SPIN = 1000.0
#: Largest lateral wheelset shift of the case (m): the contact tables of the dynamics span +-15 mm.
MAX_SHIFT = 15e-3


class PaperCaseError(TurnoutWearError, ValueError):
    """The inputs do not give the paper's case (e.g. the patch is not on the switch rail).

    ``option`` names the :class:`PaperCase` field at fault ("top_width", "yw", "creepages", ...) or is
    empty.
    """

    def __init__(self, message: str, option: str = ""):
        super().__init__(message)
        self.option = option


@dataclass(frozen=True)
class PaperCase:
    """Inputs of the paper's Table 2 case (SI units).

    Attributes
    ----------
    turnout, route, wheel : str
        Built-in turnout, route and wheel profile (CN18, straight, LMA).
    top_width : float
        Switch-rail top width of the section (m); the paper's 30 mm.
    yw : float
        Lateral wheelset shift toward the switch rail (m); 0 as the paper's tread contact.
    N : float
        Normal load of the patch (N), the paper's 62.64 kN.
    mu : float
        Friction coefficient, the paper's allowable adhesion 0.35 (also used in the dynamics).
    speed : float
        Rolling speed (m/s), 350 km/h.
    creepages : (xi, eta, phi) or None
        Longitudinal and lateral creepage (dimensionless) and spin (1/m) of the patch; None: from the
        dynamics (:func:`dynamics_creepages`).
    normal, tangential : str
        Contact models (the wear engine's defaults: Kik-Piotrowski and FASTSIM).
    threshold_rel : float
        Shared wear-range threshold as a fraction of the largest 2-D maximum depth of the four models.
    repeats, calls : int
        Timing: best of ``repeats`` measurements of ``calls`` calls of ``patch_wear`` per model.
    vehicle, vehicle_model : str
        Vehicle parameter set and longitudinal model of the dynamics run (crh380a, traction).
    """

    turnout: str = "CN18"
    route: str = "straight"
    wheel: str = "LMA"
    top_width: float = 30e-3
    yw: float = 0.0
    N: float = 62.64e3
    mu: float = 0.35
    speed: float = 350.0 * KMH
    creepages: tuple[float, float, float] | None = None
    normal: str = "kik_piotrowski"
    tangential: str = "fastsim"
    threshold_rel: float = 0.01
    repeats: int = 7
    calls: int = 50
    vehicle: str = "crh380a"
    vehicle_model: str = "traction"

    def __post_init__(self) -> None:
        checks = (
            ("top_width", self.top_width > 0, "must be positive"),
            ("yw", abs(self.yw) <= MAX_SHIFT, f"must lie within +-{MAX_SHIFT / MM:.0f} mm"),
            ("N", self.N > 0, "must be positive"),
            ("mu", 0 < self.mu <= 1, "must lie in (0, 1]"),
            ("speed", self.speed > 0, "must be positive"),
            ("threshold_rel", 0 < self.threshold_rel < 1, "must lie in (0, 1)"),
        )
        for name, ok, why in checks:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and ok):
                raise PaperCaseError(f"PaperCase.{name} {why}, got {v!r}", name)
        for name in ("repeats", "calls"):
            if int(getattr(self, name)) < 1:
                raise PaperCaseError(f"PaperCase.{name} must be >= 1", name)
        if self.route not in ("straight", "diverging"):
            raise PaperCaseError(f"PaperCase.route must be 'straight' or 'diverging', got {self.route!r}", "route")
        if self.creepages is not None:
            check_creepages(self.creepages)


def check_creepages(creepages) -> tuple[float, float, float]:
    """Validate ``(xi, eta, phi)``: three finite numbers, ``|xi|, |eta| <= 1``, ``|phi| <= 1000 1/m``."""
    try:
        xi, eta, phi = (float(c) for c in creepages)
    except (TypeError, ValueError):
        raise PaperCaseError(f"creepages must be three numbers xi, eta, phi, got {creepages!r}",
                             "creepages") from None
    if not all(math.isfinite(c) for c in (xi, eta, phi)):
        raise PaperCaseError(f"creepages must be finite, got {(xi, eta, phi)!r}", "creepages")
    if abs(xi) > MAX_CREEPAGE or abs(eta) > MAX_CREEPAGE or abs(phi) > MAX_SPIN:
        raise PaperCaseError(f"creepages out of range (|xi|, |eta| <= {MAX_CREEPAGE:g}, |phi| <= {MAX_SPIN:g} "
                             f"1/m), got {(xi, eta, phi)!r}", "creepages")
    return xi, eta, phi


@dataclass(frozen=True)
class Creepages:
    """Creepages of the case's patch and where they come from.

    Attributes
    ----------
    xi, eta : float
        Longitudinal and lateral creepage (dimensionless).
    phi : float
        Spin creepage (1/m).
    source : str
        "given" or a description of the dynamics run.
    per_wheelset : list of dict
        Dynamics only: per wheelset the guided wheel's switch-rail contact (``wheel``, ``N_N``, ``xi``,
        ``eta``, ``phi_per_m``, ``y_rail_mm``).
    """

    xi: float
    eta: float
    phi: float
    source: str = "given"
    per_wheelset: list = field(default_factory=list)


def _machined_index(section) -> int:
    idx = [i for i, lab in enumerate(section.labels) if lab == "switch rail"]
    if not idx:
        raise PaperCaseError(f"the section at x = {section.x:.3f} m has no switch rail ({', '.join(section.labels)})",
                             "top_width")
    return idx[0]


def paper_section(case: PaperCase, turnout=None):
    """The section of the case: the guided side where the switch rail of ``case.route`` has
    ``case.top_width`` (``turnout.section_at_top_width``)."""
    turnout = turnout or builtin_turnout(case.turnout)
    try:
        section = turnout.section_at_top_width(case.top_width, route=case.route)
    except ValueError as exc:
        raise PaperCaseError(str(exc), "top_width") from None
    _machined_index(section)
    return section


@dataclass(frozen=True)
class CasePoint:
    """The case's contact point and the load split among the guided wheel's points at ``yw``."""

    point: object  # ContactPoint
    switch_index: int
    share: float  # fraction of the wheel load on the chosen point (Hertz split)
    points: tuple  # all (rail label, y_rail (m), angle (rad), share) of the guided wheel


def switch_rail_point(case: PaperCase, turnout, section) -> CasePoint:
    """The contact point of the guided wheel that carries most of the load at ``case.yw``; it must be on
    the switch rail.

    The wheelset (LMA, the dynamics' :class:`~turnout_wear.contact.geometry.WheelsetGeometry`) is placed
    on :func:`~turnout_wear.contact.geometry.tables.turnout_section` at track ``y = -yw`` for a right-hand
    guided side (track ``y`` is positive to the left). Loads: Hertz split of ``case.N``
    (:func:`turnout_wear.contact.normal.split_load`).

    Raises
    ------
    PaperCaseError
        No contact, or the most loaded point is not on the switch rail.
    """
    k = _machined_index(section)
    ws = WheelsetGeometry(builtin_profile(case.wheel))
    ts = turnout_section(turnout, section.x, case.route)
    y = -case.yw if section.side == "right" else case.yw
    pts = contact_points(ws, ts, float(y)).side(section.side)
    if not pts:
        raise PaperCaseError(f"no contact of the {section.side} wheel at yw = {case.yw / MM:g} mm", "yw")
    loads = np.asarray(split_load(pts, case.N, E_STEEL, NU_STEEL), float)
    best = int(np.argmax(loads))
    rows = tuple((section.labels[p.rail_index], float(p.y_rail), float(p.angle), float(n / case.N))
                 for p, n in zip(pts, loads))
    if pts[best].rail_index != k:
        raise PaperCaseError(
            f"at yw = {case.yw / MM:g} mm on the {section.top_width / MM:.1f} mm section (x = {section.x:.3f} m) "
            f"the {section.side} wheel bears on the {section.labels[pts[best].rail_index]} "
            f"({loads[best] / case.N:.0%} of the load), not on the switch rail: not the paper's case", "yw")
    return CasePoint(point=pts[best], switch_index=k, share=float(loads[best] / case.N), points=rows)


def dynamics_creepages(case: PaperCase, section) -> Creepages:
    """Creepages of the switch-rail contact of the guided wheel at ``section`` from a dynamics run.

    One car of ``case.vehicle`` (:func:`turnout_wear.vehicle.params.load_train`), ``case.vehicle_model``,
    at ``case.speed`` over ``case.route`` of ``case.turnout`` on the contact tables of
    :func:`turnout_wear.dynamics.routes.route_setup`, no track irregularity, Shen-Hedrick-Elkins creep law
    (the dynamics' default) with ``mu = case.mu``, as ``turnout-wear dynamics --cars 1`` runs it. Every
    wheelset's guided wheel is read where it crosses the section
    (:func:`turnout_wear.dynamics.simulate.section_contact_arrays`); of its loaded contacts the one on
    the switch rail (the one with the largest load if several); the result is the mean over the
    wheelsets.

    Raises
    ------
    PaperCaseError
        No wheelset's guided wheel touches the switch rail at the section.
    """
    train = load_train(case.vehicle)
    setup = route_setup(case.route, turnout=case.turnout)
    x_front = setup.x_start - 10.0
    # until the car's last wheelset is 5 m past the section
    t_end = (section.x + 5.0 - x_front + train.vehicle.geometry.car_length) / case.speed
    ds = simulate(train, setup.tables, case.speed / KMH, model=case.vehicle_model, route=case.route,
                  kappa=setup.kappa, t_end=t_end, x_front_start=x_front, mu=case.mu, n_cars=1,
                  tables_label=setup.label)
    st = section_contact_arrays(ds, [section.x])
    k = _machined_index(section)
    labels = [str(w) for w in ds["wheel"].values]
    rows = []
    for j, lab in enumerate(labels):
        if not lab.endswith(section.side):
            continue
        N = st["N_N"][0, j]
        ok = (np.isfinite(N) & (N > 0) & (st["in_contact"][0, j] > 0) & (st["rail_index"][0, j] == k))
        if not ok.any():
            continue
        c = int(np.flatnonzero(ok)[np.argmax(N[ok])])
        rows.append({"wheel": lab, "N_N": float(N[c]), "xi": float(st["xi"][0, j, c]),
                     "eta": float(st["eta"][0, j, c]), "phi_per_m": float(st["phi_per_m"][0, j, c]),
                     "y_rail_mm": float(st["y_rail_m"][0, j, c] / MM)})
    if not rows:
        raise PaperCaseError(
            f"in the dynamics no {section.side} wheel touches the switch rail at x = {section.x:.3f} m; give the "
            "creepages explicitly", "creepages")
    mean = {key: float(np.mean([r[key] for r in rows])) for key in ("xi", "eta", "phi_per_m")}
    source = (f"dynamics: 1 car {case.vehicle}, {case.vehicle_model} model, {case.route} route, "
              f"{case.speed / KMH:g} km/h, no irregularity, mu {case.mu:g}, {setup.label}; switch-rail contact "
              f"of the {section.side} wheel at x = {section.x:.3f} m, mean over {len(rows)} wheelsets")
    return Creepages(mean["xi"], mean["eta"], mean["phi_per_m"], source, rows)


@dataclass(frozen=True)
class ModelWear:
    """Wear of one model on the case's patch in one passage.

    Attributes
    ----------
    model : str
    wear : PatchWear
        ``depth_cell`` (ns, nx) and ``depth_strip`` (ns,), m per passage.
    time : float
        Wear computation time per ``patch_wear`` call (s), best of the repeats.
    law_time : float
        Time of the wear law alone, ``model.depth_increment`` on the patch's cell state (s), best of the
        repeats: ``patch_wear`` also builds the cell state and the sliding mask, the same for every model.
    """

    model: str
    wear: PatchWear
    time: float
    law_time: float = math.nan

    @property
    def max_depth(self) -> float:
        """2-D maximum depth: the largest ``depth_cell`` (m)."""
        return float(self.wear.depth_cell.max())


def wear_range(wear: PatchWear, patch, threshold: float) -> tuple[float, float]:
    """Area (m^2) of the cells whose depth exceeds ``threshold`` (m), and lateral width (m) of the strips
    holding such a cell: ``(sum dx_j dy, n_strips dy)``."""
    mask = wear.depth_cell > threshold
    area = float(np.sum(mask * np.asarray(patch.dx)[:, None]) * patch.dy)
    width = float(np.count_nonzero(mask.any(axis=1)) * patch.dy)
    return area, width


def shared_threshold(results: list[ModelWear], rel: float) -> float:
    """The one wear-range threshold of all models: ``rel`` times the largest 2-D maximum (m)."""
    return rel * max(r.max_depth for r in results)


def _best_time(fn, repeats: int, calls: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def model_wear(name: str, solution, speed: float, repeats: int = 7, calls: int = 50) -> ModelWear:
    """Wear of model ``name`` on ``solution`` (a PatchSolution), timed (best of ``repeats`` x ``calls``):
    the whole ``patch_wear`` call and the wear law alone."""
    model = make_wear_model(name)
    wear = patch_wear(model, solution.patch, solution.forces, speed, RAIL_U71MN)  # also the warm-up
    full = _best_time(lambda: patch_wear(model, solution.patch, solution.forces, speed, RAIL_U71MN), repeats, calls)
    cells = cell_state(solution.patch, solution.forces, speed)
    law = _best_time(lambda: model.depth_increment(cells, RAIL_U71MN), repeats, calls)
    return ModelWear(name, wear, full, law)


@dataclass
class Table2:
    """Everything the comparison computed (SI)."""

    case: PaperCase
    section: object
    point: CasePoint
    creepages: Creepages
    solution: object  # PatchSolution
    results: list
    threshold: float
    rows: list
    notes: list


def differences(creep: Creepages, solution, results: list[ModelWear], speed: float) -> list[str]:
    """What still differs from the paper, and why, with the case's own numbers."""
    cells = cell_state(solution.patch, solution.forces, speed)
    mask = sliding_mask(solution.patch, solution.forces)
    tga = float(cells.friction_per_length[mask].max()) / 1e6 if mask.any() else 0.0
    vs = cells.slip_velocity[mask] if mask.any() else np.zeros(1)
    hard = RAIL_U71MN.hardness
    seizure = float(np.mean(cells.p[mask] > 0.8 * hard)) if mask.any() else 0.0
    energy = {r.model: r.max_depth for r in results if r.model != "archard"}
    same = max(energy.values()) - min(energy.values()) <= 1e-9 * max(energy.values())
    notes = [
        f"Sliding cells: {mask.sum()} of {int((solution.patch.p > 0).sum())}; largest T gamma / A "
        f"{tga:.2f} N/mm^2 (USFD mild regime below 10.4); slip speed {vs.min():.3f}-{vs.max():.3f} m/s; "
        f"{seizure:.0%} of the sliding cells above 0.8 H (Jendel's seizure band).",
        "Wear-work coefficient DERIVED (USFD mild slope 5.3 ug/J over the density) and Zobory's coefficients "
        "PROVISIONAL (k_severe = 10 k_mild unsourced, pf1 from the USFD transition at the rolling speed); "
        "see docs/decisions/wear-models.md. "
        + ("Here every sliding cell is in the mild regime, so wear index, wear work and Zobory give the same "
           "depth and the same ratios; the paper's differ (4.97 / 4.67 / 10.95) because its coefficients do."
           if same else "Wear index, wear work and Zobory differ only where cells leave the mild regime."),
        "Archard: Jendel's wear map as transcribed from the secondary literature (dry contact mid-range k).",
        f"Time ratios: our numpy implementations on a {solution.patch.ns} x {solution.patch.nx} patch "
        f"({min(r.time for r in results) * 1e6:.0f}-{max(r.time for r in results) * 1e6:.0f} us per patch_wear "
        f"call, of which the wear law alone takes {min(r.law_time for r in results) * 1e6:.0f}-"
        f"{max(r.law_time for r in results) * 1e6:.0f} us; the cell state and sliding mask are shared), best "
        "of the repeats on a shared machine; they measure a few array operations, not the paper's programs, "
        "and depend on the implementation, not the physics.",
        f"Creepages: {creep.source}. The paper does not state its creepages (SIMPACK dynamics).",
    ]
    return notes


def compute_table2(case: PaperCase | None = None, turnout=None) -> Table2:
    """Compute the case (see the module docstring); no files written."""
    case = case or PaperCase()
    turnout = turnout or builtin_turnout(case.turnout)
    section = paper_section(case, turnout)
    cp = switch_rail_point(case, turnout, section)
    if case.creepages is None:
        creep = dynamics_creepages(case, section)
    else:
        xi, eta, phi = check_creepages(case.creepages)
        creep = Creepages(xi, eta, phi, "given")
    nmodel = NORMAL_MODELS.build(case.normal)
    tmodel = TANGENTIAL_MODELS.build(case.tangential)
    patch, _ = normal_patch(nmodel, cp.point, case.N)
    sol = solve_point(cp.point, case.N, creep.xi, creep.eta, creep.phi, case.mu, nmodel, tmodel, V=case.speed,
                      patch=patch)
    if sol.patch.rail_index != cp.switch_index:
        raise PaperCaseError("the solved patch is not on the switch rail", "yw")
    results = [model_wear(m, sol, case.speed, case.repeats, case.calls) for m in MODELS]
    thr = shared_threshold(results, case.threshold_rel)
    ranges = {r.model: wear_range(r.wear, sol.patch, thr) for r in results}
    ref = results[0]
    a_area, a_width = ranges[ref.model]

    def ratio(a, b):
        return a / b if b > 0 else math.inf

    rows = []
    for r in results:
        area, width = ranges[r.model]
        paper = PAPER_TABLE2.get(r.model, {})
        rows.append({
            "model": r.model,
            "max_depth_m": r.max_depth,
            "max_strip_depth_m": float(r.wear.depth_strip.max()),
            "range_area_mm2": area / MM**2,
            "range_width_mm": width / MM,
            "time_s": r.time,
            "law_time_s": r.law_time,
            "archard_max_over_model": ratio(ref.max_depth, r.max_depth),
            "archard_range_over_model": ratio(a_area, area),
            "archard_width_over_model": ratio(a_width, width),
            "archard_time_over_model": ratio(ref.time, r.time),
            "archard_law_time_over_model": ratio(ref.law_time, r.law_time),
            "paper_max": paper.get("max", 1.0),
            "paper_range": paper.get("range", 1.0),
            "paper_time": paper.get("time", 1.0),
            "threshold_m": thr,
        })
    notes = differences(creep, sol, results, case.speed)
    return Table2(case, section, cp, creep, sol, results, thr, rows, notes)


def compare_wear_models(out_dir: Path, case: PaperCase | None = None) -> Table2:
    """Compute the case and write ``wear_models.csv``, ``wear_models_strips.csv``, ``wear_models_case.json``,
    ``wear_models.md`` and ``wear_models.png`` to ``out_dir``."""
    t = compute_table2(case)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_csv(out_dir / "wear_models.csv", t.rows)
    _write_strips(out_dir / "wear_models_strips.csv", t)
    (out_dir / "wear_models_case.json").write_text(json.dumps(case_description(t), indent=2) + "\n")
    (out_dir / "wear_models.md").write_text(markdown(t))
    _plot(out_dir / "wear_models.png", t)
    return t


def case_description(t: Table2) -> dict:
    """The case's inputs and patch in boundary units (mm, km/h, N, MPa), for the JSON and Markdown files."""
    c, sec, sol = t.case, t.section, t.solution
    return {
        "turnout": c.turnout, "route": c.route, "wheel": c.wheel, "side": sec.side,
        "section_x_m": float(sec.x), "top_width_mm": float(sec.top_width / MM),
        "lowering_mm": float((sec.lowering or 0.0) / MM), "yw_mm": c.yw / MM,
        "rail": sec.labels[t.point.switch_index], "load_share_of_point": t.point.share,
        "guided_wheel_points": [{"rail": lab, "y_rail_mm": y / MM, "angle_deg": math.degrees(a), "share": s}
                                for lab, y, a, s in t.point.points],
        "N_N": c.N, "mu": c.mu, "speed_kmh": c.speed / KMH,
        "normal_model": c.normal, "tangential_model": c.tangential,
        "creepages": {"xi": t.creepages.xi, "eta": t.creepages.eta, "phi_per_m": t.creepages.phi,
                      "source": t.creepages.source, "per_wheelset": t.creepages.per_wheelset},
        "patch": {"y_rail_mm": float(t.point.point.y_rail / MM), "angle_deg": math.degrees(sol.point.angle),
                  "a_mm": sol.patch.a / MM, "b_mm": sol.patch.b / MM, "area_mm2": sol.patch.area / MM**2,
                  "pmax_MPa": sol.patch.pmax / 1e6, "Fx_N": sol.forces.Fx, "Fy_N": sol.forces.Fy,
                  "cells": list(sol.patch.p.shape)},
        "threshold_m": t.threshold, "threshold_rel": c.threshold_rel,
        "timing": {"repeats": c.repeats, "calls": c.calls},
        "differences_from_paper": t.notes,
    }


def table_lines(rows: list[dict]) -> list[str]:
    """Markdown table of the ratios, ours beside the paper's."""
    lines = [
        "| model | 2-D max depth (m) | range area (mm^2) | range width (mm) | time (us) | Archard/model: max "
        "(paper) | range area (paper) | range width | time (paper) | law time |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['model']} | {r['max_depth_m']:.3e} | {r['range_area_mm2']:.2f} | {r['range_width_mm']:.2f} | "
            f"{r['time_s'] * 1e6:.1f} | {r['archard_max_over_model']:.2f} ({r['paper_max']:.2f}) | "
            f"{r['archard_range_over_model']:.2f} ({r['paper_range']:.2f}) | {r['archard_width_over_model']:.2f} | "
            f"{r['archard_time_over_model']:.2f} ({r['paper_time']:.1f}) | {r['archard_law_time_over_model']:.2f} |")
    return lines


def markdown(t: Table2) -> str:
    """The Markdown report: case, creepages, table, differences."""
    d = case_description(t)
    cr = t.creepages
    lines = [
        "# Wear models compared: the paper's Table 2 case",
        "",
        f"One patch: {d['wheel']} tread on the {d['rail']} of the {d['turnout']} {d['route']} route at the section "
        f"where its top is {d['top_width_mm']:.1f} mm wide (x = {d['section_x_m']:.3f} m, {d['side']} side, "
        f"lowering {d['lowering_mm']:.2f} mm), wheelset shift yw = {d['yw_mm']:g} mm toward the switch rail; "
        f"contact point y = {d['patch']['y_rail_mm']:.2f} mm on the rail frame, angle "
        f"{d['patch']['angle_deg']:.2f} deg, carrying {t.point.share:.0%} of the wheel load in the geometric "
        f"load split. Patch loaded with N = {d['N_N']:.0f} N, f = {d['mu']:g}, V = {d['speed_kmh']:g} km/h, "
        f"{d['normal_model']} + {d['tangential_model']}: semi-axes {d['patch']['a_mm']:.2f} x "
        f"{d['patch']['b_mm']:.2f} mm, area {d['patch']['area_mm2']:.1f} mm^2, pmax {d['patch']['pmax_MPa']:.0f} MPa, "
        f"Fx {d['patch']['Fx_N']:.0f} N, Fy {d['patch']['Fy_N']:.0f} N.",
        "",
        f"Creepages: xi = {cr.xi:.4e}, eta = {cr.eta:.4e}, phi = {cr.phi:.4e} 1/m ({cr.source}).",
    ]
    if cr.per_wheelset:
        lines += ["", "| wheel | N (N) | xi | eta | phi (1/m) | y rail (mm) |", "|---|---|---|---|---|---|"]
        lines += [f"| {r['wheel']} | {r['N_N']:.0f} | {r['xi']:.4e} | {r['eta']:.4e} | {r['phi_per_m']:.4e} | "
                  f"{r['y_rail_mm']:.2f} |" for r in cr.per_wheelset]
    lines += [
        "",
        f"Per model: 2-D maximum depth (largest cell depth, m per passage); wear range = area of the cells "
        f"(and lateral width of the strips) deeper than ONE threshold shared by all models, "
        f"{t.case.threshold_rel:.0%} of the largest 2-D maximum = {t.threshold:.3e} m; time = one patch_wear "
        f"call, best of {t.case.repeats} x {t.case.calls}. Ratios Archard / model, the paper's in brackets.",
        "",
        *table_lines(t.rows),
        "",
        "What still differs from the paper, and why:",
        "",
        *[f"- {n}" for n in t.notes],
        "",
    ]
    return "\n".join(lines)


def _write_strips(path: Path, t: Table2) -> None:
    pw = t.results[0].wear
    s = pw.s_rail if pw.s_rail.size == pw.y.size else np.full(pw.y.size, np.nan)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["strip", "y_local_mm", "s_rail_mm"] + [f"depth_{r.model}_m" for r in t.results])
        for j in range(pw.y.size):
            w.writerow([j, f"{pw.y[j] / MM:.4f}", f"{s[j] / MM:.4f}"]
                       + [f"{r.wear.depth_strip[j]:.6e}" for r in t.results])


def _plot(path: Path, t: Table2) -> None:
    patch = t.solution.patch
    x = patch.x / MM
    y = np.broadcast_to(patch.y[:, None], x.shape) / MM
    vmax = max(r.max_depth for r in t.results) / MM * 1e6  # nm
    fig = figure(figsize=(10, 9))
    gs = fig.add_gridspec(3, 2, height_ratios=[1, 1, 0.9])
    for k, r in enumerate(t.results):
        ax = fig.add_subplot(gs[k // 2, k % 2])
        d = r.wear.depth_cell / MM * 1e6
        m = ax.scatter(x[patch.p > 0], y[patch.p > 0], c=d[patch.p > 0], s=6, marker="s", cmap="viridis",
                       vmin=0.0, vmax=vmax)
        above = r.wear.depth_cell > t.threshold
        ax.scatter(x[above], y[above], s=10, facecolors="none", edgecolors="r", linewidths=0.4)
        ax.set_title(f"{r.model}: max {r.max_depth / MM * 1e6:.2f} nm (red: > shared threshold)", fontsize=9)
        ax.set_xlabel("x rolling (mm)")
        ax.set_ylabel("y lateral (mm)")
        fig.colorbar(m, ax=ax, label="depth per passage (nm)")
    ax = fig.add_subplot(gs[2, :])
    for r in t.results:
        ax.plot(r.wear.y / MM, r.wear.depth_strip / MM * 1e6, label=r.model)
    ax.set_xlabel("y lateral in the patch (mm)")
    ax.set_ylabel("depth per strip (nm)")
    ax.set_title("depth per strip (sum over the strip's cells)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
