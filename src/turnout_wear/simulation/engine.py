"""The physics of one passage, orchestrated: passage model -> contact -> wear -> smoothing, on every worn
section.

:func:`build_run` turns a :class:`~turnout_wear.simulation.scenario.Scenario` into a
:class:`RunSetup`: the worn sections of the turnout (new profiles, :mod:`~turnout_wear.simulation.sections`),
the reported ones, and a :class:`WearEngine` whose :meth:`~WearEngine.wear_per_passage` the wear loop
calls after every profile update. The scenario is parsed once, here, into the plain data of the stages
(:mod:`turnout_wear.simulation.models`): the contact, wear and smoothing models (``Models``), the passage
model of the dynamics stage (:data:`~turnout_wear.dynamics.passages.PASSAGE_MODELS`) and what
its passages share (:class:`~turnout_wear.dynamics.passages.PassageInputs`: the train, the wheelset, the
:class:`~turnout_wear.dynamics.passages.PassageConfig`, the contact stage's normal patch, the route's
contact tables).

Per call the data flows down the stages once:

1. the worn sections of both sides at every position become the contact stage's
   :class:`~turnout_wear.contact.geometry.TrackSection` of their current profiles;
2. the passage model (dynamics stage) gives, per section, the wheel records: lateral position and yaw of
   every wheelset, load and creepages of every contact;
3. per section and record, contact search, patch, tangential solution and wear
   (:func:`turnout_wear.simulation.passage_wear.wheelset_wear`).

The wear of all wheels of the simulated unit is summed, scaled from the unit's passes to the train
passage, smoothed (default: the adaptive turnout filter) and returned per section and component.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.contact.geometry.route_tables import RouteTables
from turnout_wear.contact.mechanics import normal_patch
from turnout_wear.conventions import RAIL_CANT_1_40
from turnout_wear.dynamics.passages import PASSAGE_MODELS, PassageInputs, PassageSection
from turnout_wear.profiles import builtin_profile
from turnout_wear.simulation.loop import PassageWear
from turnout_wear.simulation.models import (
    Models,
    passage_config,
    passage_parameters,
    run_metadata,
    run_references,
    unit_passes_per_train,
)
from turnout_wear.simulation.passage_wear import wheelset_wear
from turnout_wear.simulation.scenario import Scenario, load_rail, load_wheel
from turnout_wear.simulation.sections import reported_names, run_sections
from turnout_wear.simulation.state import ComponentState, SectionState
from turnout_wear.simulation.workers import fork_map
from turnout_wear.smoothing import smooth
from turnout_wear.turnout import load_turnout
from turnout_wear.vehicle.params import load_train


@dataclass
class RunSetup:
    """What :func:`build_run` prepares for the loop."""

    engine: object
    sections: list[SectionState]
    primary: dict[str, int]
    reported: list[str]
    models: dict
    references: dict
    notes: list[str] = field(default_factory=list)


class WearEngine:
    """Wear of one passage on all worn sections (see the module docstring).

    Parameters
    ----------
    passage : a model of :data:`~turnout_wear.dynamics.passages.PASSAGE_MODELS`
    inputs : PassageInputs
    models : Models
    turnout : Turnout
        For the route curvature at the worn sections.
    mass_factor : float
        Passes of the simulated unit per train passage (:func:`unit_passes_per_train`).
    workers : int
        Processes sharing the independent pieces of one call (sections, tables, realisations), the
        caller included; results are bit-identical for any number (:mod:`turnout_wear.simulation.workers`).

    Attributes
    ----------
    last_records : PassageRecords or None
        What the passage model gave in the last call (seeds, and the dynamics' record of a multibody
        passage).
    status : callable or None
        ``status(text)`` says what a call is doing, e.g. "passages 2 of 4 done" (progress
        bars); it is called in this process only and changes no result.
    """

    def __init__(self, passage, inputs: PassageInputs, models: Models, turnout, mass_factor: float,
                 workers: int = 1):
        self.passage = passage
        self.inputs = inputs
        self.models = models
        self.turnout = turnout
        self.mass_factor = mass_factor
        self.workers = int(workers)
        self.last_records = None
        self.status = None
        self._curvature: dict[float, float] = {}

    @property
    def train(self):
        return self.inputs.train

    @property
    def wheelset(self):
        return self.inputs.wheelset

    def map(self, fn, items, label: str | None = None) -> list:
        """``[fn(item) for item in items]`` shared among :attr:`workers` processes; with a ``label`` and a
        :attr:`status`, says "<label> k of n done" as the items finish (``label`` plural)."""
        on_done = None
        if label is not None and self.status is not None:
            status = self.status

            def on_done(k: int, n: int) -> None:
                status(f"{label} {k} of {n} done")

        return fork_map(fn, items, self.workers, on_done=on_done)

    def passage_sections(self, sections: list[SectionState]):
        """``(by_x, sections of the passage model)``: position -> {side: SectionState}, and per position
        (sorted) a :class:`~turnout_wear.dynamics.passages.PassageSection` of the current profiles."""

        by_x: dict[float, dict[str, SectionState]] = {}
        for s in sections:
            by_x.setdefault(s.x, {})[s.side] = s
        one_sided = [x for x, pair in by_x.items() if set(pair) != {"left", "right"}]
        if one_sided:
            # the track section of a position is built from both rails (the wheelset touches both)
            raise ValueError(f"the wear of a passage needs the sections of both sides at every position; "
                             f"x = {', '.join(f'{x:.3f}' for x in sorted(one_sided))} m has only "
                             f"{', '.join(sorted(by_x[one_sided[0]]))}")
        offset, route = self.inputs.config.rail_offset_m, self.inputs.config.route
        out = []
        for x in sorted(by_x):
            left, right = by_x[x]["left"], by_x[x]["right"]
            # every component is placed like a plain rail on the running line (the turnout's "route"
            # frame), so the placement does not jump along the switch
            track = TrackSection(right.current_profiles(), left.current_profiles(), cant=RAIL_CANT_1_40,
                                 offset_right=offset, offset_left=offset)
            if x not in self._curvature:
                self._curvature[x] = float(self.turnout.curvature(float(x), route))
            labels = tuple(tuple(c.label for c in by_x[x][s].components) for s in ("left", "right"))
            out.append(PassageSection(x, track, labels, self._curvature[x]))
        return by_x, out

    def wear_per_passage(self, sections: list[SectionState], update_index: int = 0) -> PassageWear:
        """Smoothed wear depth of one train passage on every section (m per passage).

        ``update_index`` numbers the draws of the passages (the wear loop's ``len(history)``, or
        ``2 len(history)`` and ``2 len(history) + 1`` with Heun's scheme, or the draw's number, repeated
        by its sub-steps, with ``run.update_control = "substep"``); the passage model derives the seeds
        of its irregularity realisations from it, so a run is reproducible and a resumed run repeats an
        uninterrupted one.
        """

        timings = {"dynamics": 0.0, "contact": 0.0, "wear": 0.0, "smoothing": 0.0}
        t0 = time.perf_counter()
        by_x, psecs = self.passage_sections(sections)
        if self.workers > 1:
            # the worn profiles and their spline derivatives (cached on the profiles) once, here: forked
            # workers inherit them, where each would otherwise compute and lose its own copy
            for sec in sections:
                for c in sec.components:
                    c.current().slope_angle()
        records = self.passage.passes(self.inputs, psecs, update_index=update_index, map_fn=self.map)
        self.last_records = records
        timings["dynamics"] += time.perf_counter() - t0
        depth = {s.name: [np.zeros(c.base.n_points) for c in s.components] for s in sections}
        info = {"patches": 0, "contacts_missing": 0}

        def wear_at(ix: int):
            """Raw wear of the wheel records at position ``ix`` (its two sections only)."""
            ps = psecs[ix]
            pair = by_x[ps.x_m]
            d = {s.name: [np.zeros(c.base.n_points) for c in s.components] for s in pair.values()}
            t = {"contact": 0.0, "wear": 0.0}
            inf = {"patches": 0, "contacts_missing": 0}
            for wp_pair in records.wheels[ix]:
                wheelset_wear(self.models, self.wheelset, self.inputs.normal_patch, ps.track, pair, wp_pair,
                              d, t, inf)
            return d, t, inf

        t0 = time.perf_counter()
        cpu = {"contact": 0.0, "wear": 0.0}
        for d, t, inf in self.map(wear_at, range(len(psecs)), label="contact and wear, positions"):
            depth.update(d)
            for k, v in t.items():
                cpu[k] += v
            for k, v in inf.items():
                info[k] = info.get(k, 0) + v
        # with several workers the stages overlap: share the wall time in proportion to their CPU time
        wall = time.perf_counter() - t0
        busy = cpu["contact"] + cpu["wear"]
        for k in cpu:
            timings[k] += wall * cpu[k] / busy if busy > 0 else 0.0
        t0 = time.perf_counter()
        for s in sections:
            for j, c in enumerate(s.components):
                d = depth[s.name][j] * (self.mass_factor * self.models.scale)
                if np.any(d > 0):
                    d = self._smooth(d, c)
                depth[s.name][j] = d
        timings["smoothing"] += time.perf_counter() - t0
        return PassageWear(depth, timings, info)

    def _smooth(self, d: np.ndarray, comp: ComponentState) -> np.ndarray:

        ds = float(np.mean(np.diff(comp.s)))
        sm = smooth(d, ds, method=self.models.smoothing, **self.models.smoothing_params)
        # a smoother may undershoot next to a steep flank (negative depth is not wear), and leaves
        # round-off far from the worn zone (below 1e-9 of the peak it is not wear either)
        sm[sm < 1e-9 * float(d.max())] = 0.0
        return sm


# ------------------------------------------------------------------------------------------ setup
def build_run(scenario: Scenario, workers: int = 1) -> RunSetup:
    """Turnout, wheelset, train, models and worn sections of a scenario; the engine shares each call's
    independent pieces among ``workers`` processes (the caller included)."""

    turnout = load_turnout(scenario.si.turnout.name, rail=load_rail(scenario))
    route = scenario.si.turnout.route
    reported = reported_names(scenario, turnout)
    sections, primary, xs = run_sections(scenario, turnout)
    train = load_train(scenario.si.vehicle.parameters)
    if scenario.si.vehicle.traction_scale != 1.0:
        from dataclasses import replace

        train = replace(train, resistance=train.resistance.scaled(scenario.si.vehicle.traction_scale))
    wheel = load_wheel(scenario)
    wheelset = WheelsetGeometry(wheel)
    models = Models.from_scenario(scenario)
    # every rail is placed like the plain rail of the turnout's sections (TrackSection's side offset)
    offset = TrackSection((turnout.stock_profile,), cant=RAIL_CANT_1_40).offset("right")
    inputs = PassageInputs(train, wheelset, passage_config(scenario, turnout, train, offset),
                           partial(normal_patch, models.normal, E=models.E, nu=models.nu),
                           RouteTables(wheelset, turnout, route))
    passage = PASSAGE_MODELS.build(scenario.si.dynamics.model, passage_parameters(scenario), field="dynamics")
    engine = WearEngine(passage, inputs, models, turnout, unit_passes_per_train(scenario, train.mass),
                        workers=workers)
    model_names, notes = run_metadata(scenario, turnout, train, wheel, len(sections), xs.size, engine.mass_factor)
    return RunSetup(engine, sections, primary, reported, model_names, run_references(scenario, models), notes)


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels a run uses, e.g. once per Dask worker."""

    ws = WheelsetGeometry(builtin_profile("LMA"))
    contact_points(ws, TrackSection((builtin_profile("CHN60"),)), 0.001)


__all__ = ["RunSetup", "WearEngine", "build_run", "warm_up"]
