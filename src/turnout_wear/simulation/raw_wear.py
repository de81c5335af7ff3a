"""Raw (unsmoothed) per-section wear of one multibody passage: the input of the paper's Table 3.

The paper applies its filters to "the jagged simulated wear" of "all the sections used in the switch
model". Here that is one call of the wear engine (:meth:`turnout_wear.simulation.engine.WearEngine.
wear_per_passage`, update 0, new profiles) for a scenario (default: the built-in default scenario, i.e.
the CN18 straight route at 350 km/h, traction model, 4-car multibody passage over the ``german_low``
irregularity of seed 0, Kik-Piotrowski + FASTSIM, wear work) with ``smoothing.method = "none"``, on the
switch-panel sections: every worn section of the run with ``x_min <= x <= x_max`` (default 0 to the end
of the switch rail, ``layout.switch_heel``), on both sides of the track unless told otherwise. The result
is the depth per train passage (m) at the 0.1 mm arc-length base points of every rail component that
wears, as :class:`turnout_wear.smoothing.WearCurve` objects.

The dynamics of a passage runs over the whole route whatever the sections (about 20 s on one core, the
contact tables of the route included); restricting the sections (``x_min``, ``x_max``,
``max_positions``) only saves the contact and wear work, so a test on a few sections still takes that.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.engine import build_run
from turnout_wear.simulation.scenario import Scenario, default_scenario
from turnout_wear.simulation.state import BASE_STEP
from turnout_wear.smoothing.curves import WearCurve

SIDES = ("left", "right")


@dataclass
class RawWear:
    """Raw wear curves of one passage and where they come from.

    Attributes
    ----------
    curves : list of WearCurve
        One per worn component of each selected section (depth per train passage, m).
    scenario : Scenario
        The scenario that ran (smoothing ``none``).
    positions : list of float
        Section positions used (m).
    sections : list of str
        Names of the sections used (worn or not).
    timings, info : dict
        From the engine (wall time per stage, s; patch counts).
    wall_time : float
        Wall time of the passage (s).
    notes : list of str
        The run's notes (:class:`~turnout_wear.simulation.engine.RunSetup`) and ours.
    """

    curves: list
    scenario: Scenario
    positions: list
    sections: list
    timings: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    wall_time: float = 0.0
    notes: list = field(default_factory=list)

    def describe(self) -> str:
        """One paragraph on the source of the curves (for the reports)."""
        sc = self.scenario
        irr = sc["dynamics.irregularity"]
        return (f"Raw wear (smoothing none) of one {sc['dynamics.model']} passage of the wear engine, update 0 "
                f"(new profiles): {sc['turnout.name']} {sc['turnout.route']} route, {sc.speed_kmh:g} km/h, "
                f"{sc['vehicle.model']} model, irregularity {irr}"
                + (f" (seed {sc['dynamics.seed']})" if irr in ("german_low", "german_high") else "")
                + f", {sc['contact.normal']} + {sc['contact.tangential']}, wear model {sc['wear.model']}; "
                f"depth per train passage; {len(self.sections)} switch-panel sections "
                f"({len(self.positions)} positions x = {min(self.positions):.3f} ... {max(self.positions):.3f} m), "
                f"{len(self.curves)} worn rail components; passage wall time {self.wall_time:.1f} s.")


def raw_wear_scenario(scenario: Scenario | None = None, speed_kmh: float | None = None) -> Scenario:
    """``scenario`` (default: the default scenario) with smoothing ``none`` (and ``speed_kmh`` if given).

    Raises
    ------
    ScenarioError
        The scenario's passage model is not ``multibody``.
    """
    sc = scenario if scenario is not None else default_scenario()
    over = {"smoothing.method": "none", "smoothing.params": {}}
    if speed_kmh is not None:
        over["vehicle.speed_kmh"] = float(speed_kmh)
    sc = sc.with_overrides(over)
    if sc["dynamics.model"] != "multibody":
        raise ScenarioError("dynamics.model", f"the raw wear of the paper's Table 3 comes from multibody passages, "
                                              f"not {sc['dynamics.model']!r}")
    return sc


def select_positions(xs, x_min: float = 0.0, x_max: float | None = None, max_positions: int | None = None
                     ) -> list[float]:
    """Positions of ``xs`` within ``[x_min, x_max]`` (m); at most ``max_positions`` of them, evenly spread
    (first and last kept)."""
    xs = sorted({float(x) for x in xs if x >= x_min - 1e-9 and (x_max is None or x <= x_max + 1e-9)})
    if max_positions is not None:
        if max_positions < 1:
            raise ValueError("max_positions must be >= 1")
        if len(xs) > max_positions:
            idx = np.unique(np.linspace(0, len(xs) - 1, max_positions).round().astype(int))
            xs = [xs[i] for i in idx]
    return xs


def raw_switch_panel_wear(scenario: Scenario | None = None, *, x_min: float = 0.0, x_max: float | None = None,
                          max_positions: int | None = None, sides=SIDES, speed_kmh: float | None = None
                          ) -> RawWear:
    """Raw per-section wear of one passage on the switch panel (see the module docstring).

    Parameters
    ----------
    scenario : Scenario, optional
        Default: :func:`~turnout_wear.simulation.scenario.default_scenario`. Its smoothing is replaced by
        ``none``; it must use the multibody passage model.
    x_min, x_max : float
        Range of section positions (m); ``x_max`` defaults to the end of the switch rail.
    max_positions : int, optional
        Use at most this many positions of the range, evenly spread.
    sides : iterable of str
        Track sides of the sections ("left", "right", or the route's guided side only).
    speed_kmh : float, optional
        Running speed replacing the scenario's.

    Raises
    ------
    ValueError
        Bad range or sides, or no section in the range.
    """
    sides = tuple(sides)
    if not sides or any(s not in SIDES for s in sides):
        raise ValueError(f"sides must be a non-empty subset of {SIDES}, got {sides!r}")
    sc = raw_wear_scenario(scenario, speed_kmh)
    setup = build_run(sc)
    engine = setup.engine
    heel = float(engine.turnout.layout.switch_heel)
    x_max = heel if x_max is None else float(x_max)
    if not (0.0 <= x_min <= x_max <= heel):
        raise ValueError(f"need 0 <= x_min <= x_max <= {heel:g} m (the switch panel), got {x_min:g}, {x_max:g}")
    xs = select_positions([s.x for s in setup.sections], x_min, x_max, max_positions)
    keep = {round(x, 9) for x in xs}
    # the engine needs both sides of every position (it builds the track section from them)
    run_sections = [s for s in setup.sections if round(s.x, 9) in keep]
    sections = [s for s in run_sections if s.side in sides]
    if not sections:
        raise ValueError(f"no wear section between x = {x_min:g} and {x_max:g} m")
    t0 = time.perf_counter()
    pw = engine.wear_per_passage(run_sections, update_index=0)
    wall = time.perf_counter() - t0
    curves = []
    for s in sections:
        for j, c in enumerate(s.components):
            d = np.asarray(pw.depth[s.name][j], float)
            if np.any(d > 0):
                curves.append(WearCurve(s.name, float(s.x), s.side, c.label, np.asarray(c.s, float).copy(), d.copy(),
                                        grid_step=BASE_STEP))
    notes = [f"run setup: {n}" for n in setup.notes]
    notes.append(f"used: {len(sections)} sections of the switch panel (x = {x_min:g} to {x_max:g} m), sides "
                 f"{', '.join(sides)}")
    if curves:
        spacing = [float(np.mean(np.diff(c.s))) for c in curves]
        notes.append(f"samples at the {BASE_STEP * 1e3:g} mm base step of the wear loop (mean spacing "
                     f"{min(spacing) * 1e3:.4f}-{max(spacing) * 1e3:.4f} mm: the base grids keep the kink vertices of "
                     "the machined profiles as extra samples); treated as equidistant at the base step")
    return RawWear(curves, sc, xs, [s.name for s in sections], dict(pw.timings), dict(pw.info), wall, notes)
