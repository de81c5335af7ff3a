"""The worn sections of a run: where they lie, their names, and the reported ones.

Both sides of the track at every position of the switch panel and the frog (every
``turnout.section_spacing_mm``), plus the turnout's named sections on the route; each a
:class:`~turnout_wear.simulation.state.SectionState` of the turnout's rail components there.
"""

from __future__ import annotations

import math

import numpy as np

from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.scenario import Scenario, load_rail
from turnout_wear.simulation.state import ComponentState, SectionState
from turnout_wear.turnout import load_turnout

#: Default reported section of each route (the sections the paper measured).
DEFAULT_REPORTED = {"straight": "straight_4821", "diverging": "curved_7927"}


def reported_names(scenario: Scenario, turnout) -> list[str]:
    """Reported section names: the scenario's list, or the default of the route."""
    route = scenario.si.turnout.route
    names = list(scenario.si.turnout.report_sections) or [DEFAULT_REPORTED[route]]
    valid = turnout.design.named_sections
    keep = []
    for n in names:
        if n not in valid:
            raise ScenarioError("turnout.report_sections", f"no section {n!r} in the turnout (valid: {', '.join(valid)})")
        on_route = "diverging" if valid[n].rail == "switch_rail.curved" else "straight"
        if valid[n].rail == "point_rail" or on_route == route:
            keep.append(n)
    if not keep:
        raise ScenarioError("turnout.report_sections",
                            f"none of {names} lies on the {route} route (e.g. {DEFAULT_REPORTED[route]!r})")
    return keep


def named_position(turnout, name: str) -> tuple[float, str]:
    """Route position (m) and side of a named section."""
    sec = turnout.named_section(name)
    return float(sec.x), sec.side


def wear_positions(turnout, route: str, spacing: float, extra: list[float]) -> np.ndarray:
    """Worn section positions: the switch panel and the frog at ``spacing``, plus ``extra`` positions."""
    lay = turnout.layout
    zones = [(0.0, lay.switch_heel), (lay.frog_point_tip, lay.frog_wing_end)]
    xs = list(extra)
    for a, b in zones:
        n = max(int(math.ceil((b - a) / spacing)), 1)
        xs.extend(np.linspace(a, b, n + 1))
    return np.unique(np.round(np.asarray(xs, float), 6))


def _section_name(x: float, side: str) -> str:
    return f"x{x * 1e3:06.0f}_{side}"


def build_sections(turnout, route: str, xs: np.ndarray, named: dict[tuple[float, str], str]):
    """SectionStates for both sides at every position; returns (sections, primary component index)."""
    sections, primary = [], {}
    for x in xs:
        for side in ("left", "right"):
            rs = turnout.section(float(x), route, side)
            name = named.get((round(float(x), 6), side), _section_name(float(x), side))
            comps = [ComponentState.new(p, lab) for p, lab in zip(rs.components, rs.labels, strict=True)]
            sections.append(SectionState(name, float(x), side, comps))
            machined = [i for i, lab in enumerate(rs.labels) if lab in ("switch rail", "point rail")]
            primary[name] = machined[0] if machined else 0
    return sections, primary


def new_section_profile(scenario: Scenario, name: str, component: str | None = None):
    """New profile of one component of a named section: the baseline a measurement is compared with.

    ``component`` is a label ("switch rail", "stock rail", "point rail", "wing rail"); default the
    machined rail of the section.
    """

    t = load_turnout(scenario.si.turnout.name, rail=load_rail(scenario))
    sec = t.named_section(name)
    if component is not None:
        if component not in sec.labels:
            raise ScenarioError("--component", f"section {name!r} has {', '.join(sec.labels)}, not {component!r}")
        return sec.components[sec.labels.index(component)]
    idx = [i for i, lab in enumerate(sec.labels) if lab in ("switch rail", "point rail")]
    return sec.components[idx[0] if idx else 0]


def run_sections(scenario: Scenario, turnout) -> tuple[list[SectionState], dict[str, int], np.ndarray]:
    """The worn sections of a run: ``(sections, primary component index, positions)``; the turnout's
    named sections on the route keep their names."""
    route = scenario.si.turnout.route
    named = {}
    for n in turnout.design.named_sections:
        x, side = named_position(turnout, n)
        on = "diverging" if turnout.design.named_sections[n].rail == "switch_rail.curved" else "straight"
        if on == route:
            named[(round(x, 6), side)] = n
    xs = wear_positions(turnout, route, scenario.si.turnout.section_spacing_m, [k[0] for k in named])
    sections, primary = build_sections(turnout, route, xs, named)
    return sections, primary, xs
