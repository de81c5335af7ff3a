"""A synthetic analytic wear engine for testing and benchmarking the run and sweep machinery.

**This is not a physics model of a turnout.** It stands in for
:func:`turnout_wear.simulation.engine.build_run` wherever the machinery around the wear loop (run
directories, resume, Dask sweeps, forecasts, benchmarks) must be exercised quickly and with a known
answer. Its numbers say nothing about real rails.

The engine wears every reported section with a closed-form saturating law: at the current maximum
depth ``d`` of the section, one passage removes

.. math::

    \\Delta d(y) = \\frac{r_0 f_i}{1 + d / d_0}\\, \\max\\!\\left(0, 1 - (y / w)^2\\right),

so the peak depth follows :math:`\\mathrm{d}d/\\mathrm{d}n = r_0 f_i / (1 + d/d_0)`, whose solution is
:math:`d(n) = d_0\\left(\\sqrt{1 + 2 r_0 f_i n / d_0} - 1\\right)` (``n`` passages). Section ``i`` (in the
order of ``turnout.report_sections``) wears with ``f_i = 1 / (1 + i)``. The scenario keys a sweep
typically varies enter as simple, documented factors so that every axis changes the result:

* ``r0 = R0 * (Q / 14 t) * (mu / 0.35) * coefficient_scale * (1.2 if traction else 1.0)
  * (1.1 if wear.model == "archard" else 1.0)``, ``Q`` = ``vehicle.axle_load_t`` (14 t when 0),
  ``mu`` = ``contact.friction``;
* the contact half-width ``w = 10 mm * (1 + speed / 1000 km/h)``.

Sections are flat 70 mm wide rails (``|y| <= 35 mm``); the geometry of the turnout is not modelled. The
only scenario check beyond the schema is that ``turnout.name`` is ``"CN18"`` or an existing file, as
the real engine needs a turnout it can load, and that a design file parses (a broken design file is how
a sweep test makes a case fail at run time).

``delay_s`` makes every passage computation burn that much CPU time, so a benchmark of the sweep
machinery has work of a realistic shape (CPU-bound, one core per case).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from turnout_wear.errors import ScenarioError
from turnout_wear.profiles import Profile
from turnout_wear.simulation.loop import PassageWear
from turnout_wear.simulation.state import ComponentState, SectionState
from turnout_wear.turnout.design import read_design

#: Reference wear per passage at the peak of a new rail (m).
R0 = 2e-8
#: Depth scale of the saturation (m).
D0 = 2e-4
#: Reference contact half-width (m).
W0 = 0.010
#: Section names used when ``turnout.report_sections`` is empty.
DEFAULT_SECTIONS = ("straight_switch_4821", "curved_switch_7927")


@dataclass
class RunSetup:
    """What an engine factory returns to :func:`turnout_wear.simulation.api.run_scenario`.

    Mirrors the fields the real ``engine.build_run`` provides.
    """

    engine: object
    sections: list[SectionState]
    primary: dict[str, int]
    reported: list[str]
    models: dict
    references: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def burn_cpu(seconds: float) -> float:
    """Spin the CPU for ``seconds`` of process time; returns a checksum so the work is not elided."""
    t_end = time.process_time() + seconds
    acc = 0.0
    x = np.linspace(0.0, 1.0, 2000)
    while time.process_time() < t_end:
        acc += float(np.sum(np.sin(x) * np.cos(x)))
    return acc


class AnalyticEngine:
    """Passage wear by the saturating closed form of the module docstring."""

    def __init__(self, r0: float, d0: float, width: float, factors: dict[str, float], delay_s: float = 0.0):
        self.r0, self.d0, self.width = r0, d0, width
        self.factors = factors
        self.delay_s = delay_s

    def wear_per_passage(self, sections: list[SectionState], update_index: int = 0) -> PassageWear:
        """Closed-form wear of one passage; ``update_index`` is accepted and ignored (deterministic)."""
        t0 = time.perf_counter()
        if self.delay_s > 0:
            burn_cpu(self.delay_s)
        out = {}
        for sec in sections:
            comp = sec.components[0]
            shape = np.clip(1.0 - (comp.base.y / self.width) ** 2, 0.0, None)
            rate = self.factors[sec.name] * self.r0 / (1.0 + float(comp.depth.max()) / self.d0)
            out[sec.name] = [rate * shape]
        return PassageWear(out, {"wear": time.perf_counter() - t0})

    def exact_depth(self, section: str, n_passages: float) -> float:
        """Closed-form peak depth (m) after ``n_passages`` (continuous limit of the update loop)."""
        r0 = self.factors[section] * self.r0
        return self.d0 * (np.sqrt(1.0 + 2.0 * r0 * n_passages / self.d0) - 1.0)


def _flat_rail():
    y = np.linspace(-0.035, 0.035, 71)
    return Profile(y, np.zeros_like(y), "rail", "flat 70 mm", "analytic test engine")


def _check_turnout(scenario) -> None:
    name = scenario["turnout.name"]
    if name == "CN18":
        return
    p = Path(name)
    if not p.is_absolute() and scenario.path:
        p = Path(scenario.path).parent / p
    if not p.is_file():
        raise ScenarioError("turnout.name", f"no built-in turnout {name!r} and no such file {p}")
    read_design(p)  # a design file the real engine could not read fails here too


def engine_parameters(scenario) -> tuple[float, float, list[str], dict[str, float]]:
    """``(r0, width, sections, factors)`` of the analytic law for ``scenario`` (SI units)."""
    axle = scenario["vehicle.axle_load_t"] or 14.0
    r0 = (R0 * (axle / 14.0) * (scenario["contact.friction"] / 0.35) * scenario["wear.coefficient_scale"]
          * (1.2 if scenario["vehicle.model"] == "traction" else 1.0)
          * (1.1 if scenario["wear.model"] == "archard" else 1.0))
    width = W0 * (1.0 + scenario.speed_kmh / 1000.0)
    names = list(scenario["turnout.report_sections"]) or list(DEFAULT_SECTIONS)
    factors = {n: 1.0 / (1.0 + i) for i, n in enumerate(names)}
    return r0, width, names, factors


@dataclass(frozen=True)
class AnalyticFactory:
    """Engine factory (picklable, so Dask workers can use it) with an optional CPU-time delay per passage."""

    delay_s: float = 0.0

    def __call__(self, scenario, workers: int = 1) -> RunSetup:
        _check_turnout(scenario)
        r0, width, names, factors = engine_parameters(scenario)
        rail = _flat_rail()
        sections = [SectionState(n, float(i), "right", [ComponentState.new(rail, "switch")])
                    for i, n in enumerate(names)]
        engine = AnalyticEngine(r0, D0, width, factors, self.delay_s)
        return RunSetup(
            engine=engine,
            sections=sections,
            primary={n: 0 for n in names},
            reported=names,
            models={"engine": "analytic_saturating (synthetic test engine, not physics)"},
            references=[],
            notes=["synthetic analytic engine: results do not describe real rails"],
        )


#: The default analytic factory, as a ``module:attribute`` target for ``--engine``.
build_run = AnalyticFactory()


_WARM_UPS = [0]


def warm_up() -> None:
    """Nothing to compile for the analytic engine; counts its calls so tests can check the warm-up
    hook runs once per worker process, not once per case."""
    _WARM_UPS[0] += 1


def warm_up_calls() -> int:
    """How often :func:`warm_up` ran in this process."""
    return _WARM_UPS[0]
