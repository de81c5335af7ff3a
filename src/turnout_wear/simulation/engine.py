"""The physics of one passage: passage model -> contact -> wear -> smoothing, on every worn section.

:func:`build_run` turns a :class:`~turnout_wear.simulation.scenario.Scenario` into a
:class:`RunSetup`: the worn sections of the turnout (new profiles), the reported ones, and a
:class:`WearEngine` whose :meth:`~WearEngine.wear_per_passage` the wear loop calls after every profile
update.

Per worn section ``x`` and per wheel crossing it, the engine

1. searches the contact points of the wheelset (at the lateral position and yaw the passage model
   gives) on the *current* profiles of both sides of the section (multi-point contact on combined
   switch/stock and point/wing sections);
2. gives each point its normal load (from the passage model's contacts, or by splitting the static
   wheel load over the points by their gaps) and its creepages, builds the patch with the chosen
   normal model (default Kik-Piotrowski) and solves it with the chosen tangential model (default
   FASTSIM: together FSH, the paper's choice);
3. computes the rail wear of each patch with the chosen wear model (only in the sliding cells) and maps
   it onto the arc-length grid of the rail component that carries the patch.

The wear of all wheels of the simulated unit is summed, scaled from the unit's mass to the passage mass,
smoothed (default: the adaptive turnout filter) and returned per section and component.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from turnout_wear.conventions import G_ACC, RAIL_CANT_1_40, brinell_to_pa
from turnout_wear.dynamics.time_step import auto_time_step
from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.loop import PassageWear
from turnout_wear.simulation.passage import (
    ContactState,
    WheelPass,
    gauss_hermite_positions,
    kinematic_creepages,
)
from turnout_wear.simulation.scenario import (
    Scenario,
    build_model,
    load_rail,
    load_wheel,
    model_parameter_keys,
)
from turnout_wear.simulation.state import ComponentState, SectionState
from turnout_wear.simulation.workers import fork_map

#: Default reported section of each route (the sections the paper measured).
DEFAULT_REPORTED = {"straight": "straight_4821", "diverging": "curved_7927"}
#: Gauss-Hermite points of the quasi-static lateral-position distribution.
N_LATERAL_POINTS = 5
#: Contact tables for the dynamics: section spacing away from the worn sections (m), lateral shifts (m),
#: largest gap of a near point (m).
TABLE_DX = 0.5
TABLE_Y = np.arange(-0.015, 0.015001, 0.0005)
TABLE_MAX_GAP = 5e-3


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


# ------------------------------------------------------------------------------------------ sections
def reported_names(scenario: Scenario, turnout) -> list[str]:
    """Reported section names: the scenario's list, or the default of the route."""
    route = scenario["turnout.route"]
    names = list(scenario["turnout.report_sections"]) or [DEFAULT_REPORTED[route]]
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
    from turnout_wear.turnout import load_turnout

    t = load_turnout(scenario["turnout.name"], rail=load_rail(scenario))
    sec = t.named_section(name)
    if component is not None:
        if component not in sec.labels:
            raise ScenarioError("--component", f"section {name!r} has {', '.join(sec.labels)}, not {component!r}")
        return sec.components[sec.labels.index(component)]
    idx = [i for i, lab in enumerate(sec.labels) if lab in ("switch rail", "point rail")]
    return sec.components[idx[0] if idx else 0]


# ------------------------------------------------------------------------------------------ engine
@dataclass
class Models:
    """The contact, wear and smoothing models of a run, built from their names."""

    normal: object
    tangential: object
    wear: object
    smoothing: str
    smoothing_params: dict
    mu: float
    E: float
    nu: float
    material: object
    scale: float

    @classmethod
    def from_scenario(cls, sc: Scenario) -> Models:
        from turnout_wear.wear import Material

        return cls(
            normal=build_model(sc, "contact.normal", "contact.normal_params"),
            tangential=build_model(sc, "contact.tangential", "contact.tangential_params"),
            wear=build_model(sc, "wear.model", "wear.coefficients"),
            smoothing=sc["smoothing.method"],
            smoothing_params=dict(sc["smoothing.params"]),
            mu=sc["contact.friction"],
            E=sc["contact.E_GPa"] * 1e9,
            nu=sc["contact.nu"],
            material=Material(hardness=brinell_to_pa(sc["wear.rail_hardness_HB"]), density=sc["wear.density_kg_m3"]),
            scale=sc["wear.coefficient_scale"],
        )

    def references(self) -> dict:
        """Literature references of the contact, wear and smoothing models, by family (``summary.json``);
        every registered model has at least one (:mod:`turnout_wear.registry`)."""
        from turnout_wear.smoothing import SMOOTHERS

        out = {key: list(getattr(self, key).references) for key in ("normal", "tangential", "wear")}
        out["smoothing"] = SMOOTHERS.references(self.smoothing)
        return out


def unit_passes_per_train(scenario: Scenario, unit_mass: float) -> float:
    """Passes of the simulated unit that make one train passage (factor on the unit's wear).

    The paper's count (default ``run.unit_passes_per_train = 4``): 30 Mt is 35,295 passages of the
    16-car set and 141,180 simulation iterations, four per passage, because the 16-car set runs four
    times the 4-car unit's wheelsets over the rails, and each wheelset wears the rails by its own
    contacts. With the key 0, the factor is the mass ratio ``train_mass_t / unit mass`` (3.54 for
    850 t over the 240 t unit); the paper's count is 12.9 % more. Counting wheelset passes is the
    physical measure: the wear per wheel pass is computed with the unit's own wheel loads.
    """
    k = float(scenario["run.unit_passes_per_train"])
    return k if k > 0 else scenario["run.train_mass_t"] * 1e3 / unit_mass


class WearEngine:
    """Wear of one passage on all worn sections (see the module docstring)."""

    def __init__(self, scenario: Scenario, turnout, wheelset, train, models: Models, passage, workers: int = 1):
        self.scenario = scenario
        self.turnout = turnout
        self.route = scenario["turnout.route"]
        self.wheelset = wheelset
        self.train = train
        self.models = models
        self.passage = passage
        self.V = scenario.speed_kmh / 3.6
        # every component of a turnout section is placed like a plain rail on the running line
        # (the turnout's "route" frame), so the placement does not jump along the switch
        from turnout_wear.contact.geometry import TrackSection

        plain = TrackSection((turnout.stock_profile,), cant=RAIL_CANT_1_40)
        self.offset = plain.offset("right")
        self.unit_mass = train.mass
        self.mass_factor = unit_passes_per_train(scenario, train.mass)
        # normal patches of the current passage, keyed by contact point and load: the quasi-static
        # model gives powered and trailer wheelsets the same points and loads
        self._patch_cache: dict = {}
        #: Processes sharing the independent pieces of one engine call (sections, tables), the caller
        #: included; results are bit-identical for any number (:mod:`turnout_wear.simulation.workers`).
        self.workers = int(workers)

    def track_section(self, left: SectionState, right: SectionState):
        from turnout_wear.contact.geometry import TrackSection

        return TrackSection(right.current_profiles(), left.current_profiles(), cant=RAIL_CANT_1_40,
                            offset_right=self.offset, offset_left=self.offset)

    def wear_per_passage(self, sections: list[SectionState], update_index: int = 0) -> PassageWear:
        """Smoothed wear depth of one train passage on every section (m per passage).

        ``update_index`` is the number of profile updates before this call (the wear loop's
        ``len(history)``); the passage model derives the seeds of its irregularity realisations from it,
        so a run is reproducible and a resumed run repeats an uninterrupted one.
        """
        timings = {"dynamics": 0.0, "contact": 0.0, "wear": 0.0, "smoothing": 0.0}
        by_x: dict[float, dict[str, SectionState]] = {}
        for s in sections:
            by_x.setdefault(s.x, {})[s.side] = s
        one_sided = [x for x, pair in by_x.items() if set(pair) != {"left", "right"}]
        if one_sided:
            # the track section of a position is built from both rails (the wheelset touches both)
            raise ValueError(f"the wear of a passage needs the sections of both sides at every position; "
                             f"x = {', '.join(f'{x:.3f}' for x in sorted(one_sided))} m has only "
                             f"{', '.join(sorted(by_x[one_sided[0]]))}")
        xs = np.array(sorted(by_x))
        self._patch_cache = {}
        t0 = time.perf_counter()
        if self.workers > 1:
            # the worn profiles and their spline derivatives (cached on the profiles) once, here: forked
            # workers inherit them, where each would otherwise compute and lose its own copy
            for sec in sections:
                for c in sec.components:
                    c.current().slope_angle()
        passes = self.passage.passes(self, by_x, xs, update_index=update_index)
        timings["dynamics"] += time.perf_counter() - t0
        depth = {s.name: [np.zeros(c.base.n_points) for c in s.components] for s in sections}
        info = {"patches": 0, "contacts_missing": 0}

        def wear_at(ix: int):
            """Raw wear of the wheel passes at position ``xs[ix]`` (its two sections only)."""
            pair = by_x[xs[ix]]
            d = {s.name: [np.zeros(c.base.n_points) for c in s.components] for s in pair.values()}
            t = {"contact": 0.0, "wear": 0.0}
            inf = {"patches": 0, "contacts_missing": 0}
            section = self.track_section(pair["left"], pair["right"])
            for wp_pair in passes[ix]:
                self._wear_of_wheelset(section, pair, wp_pair, d, t, inf)
            return d, t, inf

        t0 = time.perf_counter()
        cpu = {"contact": 0.0, "wear": 0.0}
        for d, t, inf in fork_map(wear_at, range(xs.size), self.workers):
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

    def normal_patch(self, cp, N: float, info: dict):
        """The normal patch of a contact point under load ``N`` (cached within one passage)."""
        key = (id(cp), N)
        hit = self._patch_cache.get(key)
        if hit is not None and hit[0] is cp:
            return hit[1]
        patch = self._normal_patch(cp, N, info)
        self._patch_cache[key] = (cp, patch)
        return patch

    def _normal_patch(self, cp, N: float, info: dict):
        """The patch of the run's normal model, through the contact stage's one pipeline
        (:func:`turnout_wear.contact.mechanics.normal_patch`: Hertz where it cannot be built, counted in
        ``info["normal_fallback"]``)."""
        from turnout_wear.contact.mechanics import normal_patch

        m = self.models
        patch, fell_back = normal_patch(m.normal, cp, N, m.E, m.nu)
        if fell_back:
            info["normal_fallback"] = info.get("normal_fallback", 0) + 1
        return patch

    def _smooth(self, d: np.ndarray, comp: ComponentState) -> np.ndarray:
        from turnout_wear.smoothing import smooth

        ds = float(np.mean(np.diff(comp.s)))
        sm = smooth(d, ds, method=self.models.smoothing, **self.models.smoothing_params)
        # a smoother may undershoot next to a steep flank (negative depth is not wear), and leaves
        # round-off far from the worn zone (below 1e-9 of the peak it is not wear either)
        sm[sm < 1e-9 * float(d.max())] = 0.0
        return sm

    def _wear_of_wheelset(self, section, pair, wp_pair, depth, timings, info) -> None:
        from turnout_wear.contact.geometry import contact_points
        from turnout_wear.contact.mechanics import solve_point
        from turnout_wear.wear import patch_wear, wear_depth_on_profile

        m = self.models
        wl = wp_pair[0]
        t0 = time.perf_counter()
        wc = wl.wheelset_contact
        if wc is None:
            wc = contact_points(self.wheelset, section, float(np.clip(wl.y, -0.03, 0.03)), float(wl.psi))
        timings["contact"] += time.perf_counter() - t0
        for wp in wp_pair:
            pts = wc.side(wp.side)
            if not pts:
                info["contacts_missing"] += 1
                continue
            t0 = time.perf_counter()
            loads, creep = self._loads_and_creepages(pts, wp, wc)
            patches = []
            for cp, N, (xi, eta, phi) in zip(pts, loads, creep, strict=True):
                if N <= 0:
                    continue
                sol = solve_point(cp, float(N), xi, eta, phi, m.mu, m.normal, m.tangential, m.E, m.nu, wp.V,
                                  patch=self.normal_patch(cp, float(N), info))
                patches.append((cp, sol.patch, sol.forces))
            timings["contact"] += time.perf_counter() - t0
            t0 = time.perf_counter()
            sec = pair[wp.side]
            for cp, patch, tr in patches:
                pw = patch_wear(m.wear, patch, tr, wp.V, m.material)
                comp = sec.components[cp.rail_index]
                d = wear_depth_on_profile([pw], comp.s, points=[cp]).depth
                depth[sec.name][cp.rail_index] += wp.weight * d
                info["patches"] += 1
            timings["wear"] += time.perf_counter() - t0

    def _loads_and_creepages(self, pts, wp: WheelPass, wc):
        """Normal load and creepages of each contact point of one wheel."""
        from turnout_wear.contact.normal import split_load

        if wp.contacts:
            # the passage model resolved the contacts: match each point to its nearest contact
            loads = np.zeros(len(pts))
            creep = [(0.0, 0.0, 0.0)] * len(pts)
            for c in wp.contacts:
                if not c.N > 0:
                    continue
                cand = [i for i, p in enumerate(pts) if c.rail_index < 0 or p.rail_index == c.rail_index] or list(
                    range(len(pts)))
                i = min(cand, key=lambda k: abs(pts[k].y_rail - c.y_rail) if math.isfinite(c.y_rail) else pts[k].gap)
                loads[i] += c.N
                creep[i] = (c.xi, c.eta, c.phi)
            return loads, creep
        loads = split_load(pts, wp.Q, self.models.E, self.models.nu, vertical=True)
        creep = [kinematic_creepages(p.angle, p.rolling_radius, self.offset + p.y_rail, wp.side, r0=self.wheelset.r0,
                                     omega=wp.omega, psi=wp.psi, curvature=wp.curvature) for p in pts]
        return loads, creep


# ------------------------------------------------------------------------------------------ passage models
class QuasiStaticPassage:
    """Screening passage model (see :mod:`turnout_wear.simulation.passage`)."""

    name: ClassVar[str] = "quasi_static"
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'Train dynamic model' (traction force "
        "balancing the running resistance of eq. (1)).",
        "Kalker J.J. (1990) Three-Dimensional Elastic Bodies in Rolling Contact. Kluwer, Sec. 2.2 (the linear "
        "creep coefficient C11 of the traction balance).",
        "Abramowitz M., Stegun I.A. (1964) Handbook of Mathematical Functions. NBS, eq. 25.4.46 (Gauss-Hermite "
        "quadrature, here in the probabilists' form, over the normal distribution of lateral positions).",
    )

    def __init__(self, scenario: Scenario, train):
        self.sd = scenario["dynamics.lateral_spread_mm"] * 1e-3
        self.model = scenario["vehicle.model"]
        self.train = train
        veh = train.vehicle
        axle_load = scenario["vehicle.axle_load_t"] * 1e3 if scenario["vehicle.axle_load_t"] > 0 else veh.axle_load
        self.Q = axle_load * G_ACC / 2.0
        self.n_ws = 4 * train.n_cars
        self.n_powered_ws = 4 * sum(train.powered)
        self.speed_kmh = scenario.speed_kmh

    def traction_per_powered_wheelset(self) -> float:
        """Traction force (N) of each powered wheelset balancing the unit's running resistance."""
        if self.model != "traction" or self.n_powered_ws == 0:
            return 0.0
        R = self.train.resistance.force(self.speed_kmh / 3.6, self.train.mass * G_ACC)
        return R / self.n_powered_ws

    def _mean_offset(self, engine: WearEngine, section, kappa: float) -> float:
        """Lateral position of pure rolling on a curve, ``delta_r(y) = -2 b0 r0 kappa`` (0 on straight)."""
        if abs(kappa) < 1e-9:
            return 0.0
        from turnout_wear.contact.geometry import contact_points

        ys = np.linspace(-0.012, 0.012, 49)
        dr = np.array([contact_points(engine.wheelset, section, float(y), gap_function=False).delta_r for y in ys])
        target = -2.0 * engine.offset * engine.wheelset.r0 * kappa
        ok = np.isfinite(dr)
        ys, dr = ys[ok], dr[ok]
        order = np.argsort(dr)
        return float(np.clip(np.interp(target, dr[order], ys[order]), ys.min(), ys.max()))

    def _linear_stiffness(self, engine: WearEngine, wc) -> tuple[float, float]:
        """Sums ``S1 = sum k_i (r0 - r_i) / r0`` and ``S2 = sum k_i r_i / r0`` of a wheelset's contacts.

        ``k_i = G a_i b_i C11_i`` is the longitudinal creep stiffness of contact ``i`` (Kalker's linear
        theory, on the patch of the run's normal model), so the relative spin that makes the creep
        forces balance a traction ``F`` is ``omega = (F + S1) / S2``.
        """
        from turnout_wear.contact.normal import split_load
        from turnout_wear.contact.tangential.kalker_coefficients import kalker_coefficients

        m = engine.models
        G = m.E / (2 * (1 + m.nu))
        r0 = engine.wheelset.r0
        S1 = S2 = 0.0
        for side in ("left", "right"):
            pts = wc.side(side)
            if not pts:
                continue
            loads = split_load(pts, self.Q, m.E, m.nu, vertical=True)
            for p, N in zip(pts, loads, strict=True):
                if N <= 0:
                    continue
                patch = engine.normal_patch(p, float(N), {})
                k = G * patch.a * patch.b * kalker_coefficients(patch.a, patch.b, m.nu).C11
                S1 += k * (r0 - p.rolling_radius) / r0
                S2 += k * p.rolling_radius / r0
        return S1, S2

    def passes(self, engine: WearEngine, by_x, xs, update_index: int = 0):
        """WheelPass records per section; ``update_index`` is accepted and ignored (nothing is random)."""
        from turnout_wear.contact.geometry import contact_points

        F = self.traction_per_powered_wheelset()
        out = []
        for x in xs:
            pair = by_x[x]
            section = engine.track_section(pair["left"], pair["right"])
            kappa = float(engine.turnout.curvature(float(x), engine.route))
            ys, ws = gauss_hermite_positions(self._mean_offset(engine, section, kappa), self.sd, N_LATERAL_POINTS)
            recs = []
            for y, w in zip(ys, ws, strict=True):
                wc = contact_points(engine.wheelset, section, float(y))
                S1, S2 = self._linear_stiffness(engine, wc)
                for powered, count in ((True, self.n_powered_ws), (False, self.n_ws - self.n_powered_ws)):
                    if count == 0:
                        continue
                    omega = ((F if powered else 0.0) + S1) / S2 if S2 > 0 else 0.0
                    recs.append([WheelPass("unit", side, float(y), 0.0, engine.V, weight=w * count, Q=self.Q,
                                           omega=omega, curvature=kappa, wheelset_contact=wc)
                                 for side in ("left", "right")])
            out.append(recs)
        return out


class MultibodyPassage:
    """The vehicle-turnout dynamics of the unit on contact tables of the current sections, over track
    irregularities varied from passage to passage.

    Every call (one per profile update) runs the 4-car unit ``dynamics.realisations`` (``n``) times over
    the route, each time on its own realisation of the track irregularity ``dynamics.irregularity``, and
    returns the wheel records of all ``n`` passages, each with weight ``1/n``: the wear of the update is
    the *mean* over the passages. Why: without irregularity every passage is one and the same
    deterministic trajectory, whose particular lateral history and yaw of the wheelsets puts the contact
    at the same points every time; on real track the level and alignment deviate along the line, the
    wheelsets take a spread of lateral positions, yaws and dynamic loads, and the wear the profiles
    accumulate is the mean over many such passages. The mean of ``n`` passages estimates it with a
    scatter that falls as ``1/sqrt(n)``, and since every update draws new realisations, a run averages
    over (updates x realisations) passages.

    Irregularity (``dynamics.irregularity``):

    * ``"german_low"`` / ``"german_high"``: synthesised from the German high-speed spectrum
      (:func:`turnout_wear.dynamics.irregularity.synthesise`, wavelengths 1 to 120 m, 2000 harmonics with
      random phases) on a grid from ``layout.route_start - 150 m`` to ``layout.route_end + 20 m`` at
      0.1 m, which covers every wheel of the unit (about 100 m long; its front wheelset starts 10 m
      before the first table section, the last one ends 5 m past the last). Simplification: both rails
      get the same vertical level and lateral alignment (no cross-level or gauge irregularity), as
      in :mod:`turnout_wear.dynamics.irregularity`.
    * a CSV file (:func:`~turnout_wear.dynamics.irregularity.read_irregularity`, ``x_m`` in route
      positions, m): read once and the same in every passage (so ``realisations`` must be 1).
    * ``"none"``: the deterministic passage on the ideal turnout geometry.

    Seeds: realisation ``r`` of update ``k`` synthesises with
    ``numpy.random.SeedSequence([seed, k, r]).generate_state(1)[0]`` (``seed`` = ``dynamics.seed``), so the
    same scenario gives bit-identical wear, successive updates see different track, and a resumed run
    repeats an uninterrupted one.

    The irregularity displaces the rails only where the wheels touch them (the rail bodies of the
    dynamics stay on the design line), so ``WheelPass.y`` is the wheelset displacement minus the mean
    lateral irregularity of both rails at the section: relative to the displaced rails, where the wear
    engine searches the contact points on the section.

    Attributes
    ----------
    last_result : xarray.Dataset or None
        Output of :func:`~turnout_wear.dynamics.simulate.simulate` of the last realisation of the last
        call (one is kept: a 4-car passage records some 30 MB).
    last_seeds : list of int
        Synthesis seeds of the realisations of the last call (empty without a synthesised spectrum).
    """

    name: ClassVar[str] = "multibody"
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'The train-turnout dynamic model' (the "
        "vehicle-turnout coupled model of the CRH380A unit with traction and running resistance).",
    )

    #: Irregularity grid: start before ``route_start`` (m), end past ``route_end`` (m), step (m).
    IRR_BEFORE_M = 150.0
    IRR_AFTER_M = 20.0
    IRR_DX_M = 0.1
    #: Synthesised wavelength band (m).
    IRR_WAVELENGTHS_M = (1.0, 120.0)

    def __init__(self, scenario: Scenario, train):
        self.scenario = scenario
        self.train = train
        self.last_result = None
        self.last_seeds: list[int] = []
        self._plain = None
        #: Whether the new-profile route tables of this engine came from the on-disk cache.
        self.tables_cached = False
        self.irregularity = scenario["dynamics.irregularity"]
        self.realisations = int(scenario["dynamics.realisations"])
        self.seed = int(scenario["dynamics.seed"])
        self._file_irr = None

    @staticmethod
    def realisation_seed(seed: int, update_index: int, realisation: int) -> int:
        """Synthesis seed of realisation ``realisation`` of profile update ``update_index`` (an int < 2**32)."""
        return int(np.random.SeedSequence([int(seed), int(update_index), int(realisation)]).generate_state(1)[0])

    def irregularity_grid(self, engine: WearEngine) -> np.ndarray:
        """Route positions (m) of the synthesised irregularity (see the class docstring)."""
        lay = engine.turnout.layout
        a, b = lay.route_start - self.IRR_BEFORE_M, lay.route_end + self.IRR_AFTER_M
        return a + self.IRR_DX_M * np.arange(int(math.floor((b - a) / self.IRR_DX_M + 1e-9)) + 1)

    def track_irregularity(self, engine: WearEngine, update_index: int, realisation: int):
        """``((x, irr), seed)`` of one passage: ``(x, irr)`` for :func:`simulate` (None for ``"none"``)
        and the synthesis seed (None unless synthesised)."""
        from turnout_wear.dynamics.irregularity import SPECTRA, read_irregularity, synthesise

        kind = self.irregularity
        if kind == "none":
            return None, None
        if kind in SPECTRA:
            seed = self.realisation_seed(self.seed, update_index, realisation)
            return synthesise(self.irregularity_grid(engine), kind, wavelengths=self.IRR_WAVELENGTHS_M,
                              seed=seed), seed
        if self._file_irr is None:
            self._file_irr = read_irregularity(kind)
        return self._file_irr, None

    def passes(self, engine: WearEngine, by_x, xs, update_index: int = 0):
        """WheelPass records per section of ``dynamics.realisations`` passages, each weighing ``1/n``.

        Parameters
        ----------
        engine : WearEngine
        by_x : dict
            Section position (m) -> {"left": SectionState, "right": SectionState}.
        xs : ndarray
            Sorted section positions (m).
        update_index : int
            Profile updates before this one: selects the irregularity realisations (seeds).

        Returns
        -------
        list (per section) of lists of [left, right] WheelPass pairs, over all realisations.
        """
        tables = self._tables(engine, by_x, xs)
        n = self.realisations

        def one(r: int):
            """Records of realisation ``r`` with its seed and simulation (a forked worker's own
            attributes do not come back)."""
            self.last_seeds = []
            recs = self.realisation(engine, tables, xs, update_index, r, weight=1.0 / n)
            return recs, list(self.last_seeds), self.last_result

        # the realisations are independent passages: one per process (each result is what a serial
        # loop computes, so the records are bit-identical for any number of workers)
        done = fork_map(one, range(n), engine.workers)
        out: list[list] = [[] for _ in range(xs.size)]
        self.last_seeds = []
        for recs, seeds, res in done:
            self.last_seeds.extend(seeds)
            self.last_result = res
            for ix, r in enumerate(recs):
                out[ix].extend(r)
        return out

    def realisation(self, engine: WearEngine, tables, xs, update_index: int, realisation: int,
                    weight: float = 1.0):
        """One simulated passage on irregularity realisation ``realisation`` of update ``update_index``.

        Parameters
        ----------
        engine : WearEngine
        tables : ComponentStackedTables
            Contact tables of the route (:meth:`_tables`).
        xs : ndarray
            Section positions (m).
        update_index, realisation : int
            Select the seed (``SeedSequence([seed, update_index, realisation])``).
        weight : float
            Weight of every WheelPass record (``1/n`` of an ``n``-passage mean).

        Returns
        -------
        list (per section) of [left, right] WheelPass pairs; sets :attr:`last_result` and appends the seed
        to :attr:`last_seeds`.
        """
        from turnout_wear.dynamics.simulate import simulate

        sc = self.scenario
        irr, seed = self.track_irregularity(engine, update_index, realisation)
        if seed is not None:
            self.last_seeds.append(seed)
        res = simulate(self.train, tables, sc.speed_kmh, model=sc["vehicle.model"], route=engine.route,
                       kappa=self._kappa(engine),
                       dt=sc["dynamics.time_step_s"] or auto_time_step(sc.speed_kmh / 3.6),
                       creep_law=sc["dynamics.creep_law"], mu=sc["contact.friction"], irregularity=irr)
        self.last_result = res
        return self._records(res, xs, weight, irr)

    @staticmethod
    def _records(res, xs, weight: float, irr=None):
        """WheelPass pairs per section of one simulated passage, each with ``weight``.

        The dynamics' wheelset displacement is relative to the rail bodies, which do not carry the
        irregularity (it displaces the rails only where the wheels touch them); the wear engine searches
        the contacts on the section at ``WheelPass.y``, so ``y`` is taken relative to the displaced
        rails: minus the mean lateral irregularity of both rails at the section (m).
        """
        from turnout_wear.dynamics.simulate import section_contact_states

        st = section_contact_states(res, xs)
        # plain arrays once: indexing the Dataset per wheel and contact costs more than the wear itself
        y_m, psi, V = (st[k].values for k in ("y_m", "psi_rad", "V_m_s"))
        if irr is not None:
            ix_, ir_ = irr
            y_m = y_m - np.interp(xs, ix_, 0.5 * (ir_[:, 0, 0] + ir_[:, 1, 0]))[:, None]
        N_N, xi, eta, phi, y_rail, rail, touch = (st[k].values for k in (
            "N_N", "xi", "eta", "phi_per_m", "y_rail_m", "rail_index", "in_contact"))
        labels = [str(w) for w in st["wheel"].values]
        out = []
        for ix in range(xs.size):
            recs = []
            for j in range(0, len(labels), 2):
                pair = []
                for jj in (j, j + 1):
                    side = "left" if labels[jj].endswith("left") else "right"
                    y = float(y_m[ix, jj])
                    if not math.isfinite(y):
                        continue
                    contacts = [ContactState(float(N_N[ix, jj, k]), float(xi[ix, jj, k]), float(eta[ix, jj, k]),
                                             float(phi[ix, jj, k]), float(y_rail[ix, jj, k]), int(rail[ix, jj, k]))
                                for k in range(N_N.shape[2])
                                if math.isfinite(N_N[ix, jj, k]) and N_N[ix, jj, k] > 0 and touch[ix, jj, k] > 0]
                    pair.append(WheelPass(labels[jj], side, y, float(psi[ix, jj]), float(V[ix, jj]),
                                          weight=weight, contacts=contacts))
                if len(pair) == 2 and all(p.contacts for p in pair):
                    recs.append(pair)
            out.append(recs)
        return out

    def _kappa(self, engine: WearEngine):
        """Route curvature knots (x, kappa) sampled from the turnout every 0.25 m."""
        lay = engine.turnout.layout
        s = np.arange(lay.route_start, lay.route_end + 0.25, 0.25)
        return s, np.asarray(engine.turnout.curvature(s, engine.route), float)

    def _tables(self, engine: WearEngine, by_x, xs):
        """Contact tables along the whole route for the dynamics, one slot per rail component and wheel
        zone (:mod:`turnout_wear.contact.geometry.component_tables`): the turnout's new sections every
        ``TABLE_DX``, refined to 0.025 m where the geometry changes fast (switch and frog transfer zones),
        computed once; the current (worn) profiles at the worn sections; sections between worn ones
        get the wear of their neighbours interpolated at table level (gaps and rigid position).
        """
        from turnout_wear.contact.geometry import component_tables as ct
        from turnout_wear.contact.geometry.tables import turnout_section

        def new_table(x):
            return ct.component_table(engine.wheelset, turnout_section(engine.turnout, x, engine.route), TABLE_Y)

        def pmap(fn, items):
            return fork_map(fn, items, engine.workers)

        if self._plain is None:
            from turnout_wear.contact.geometry import table_cache as tc

            length = float(engine.turnout.route_length(engine.route))
            grid = [float(x) for x in np.arange(0.0, length + 1e-9, TABLE_DX)]
            keys = sorted(set(grid) | {float(x) for x in xs})

            def build():
                base = dict(zip(keys, pmap(new_table, keys), strict=True))
                return ct.refined_positions(base, new_table, map_fn=pmap)

            # the same for every run of this wheel, turnout and route: computed once, then read from disk
            key = tc.content_key("route tables", tc.wheelset_parts(engine.wheelset), tc.turnout_parts(engine.turnout),
                                 engine.route, TABLE_Y, np.array(keys))
            self._plain, self.tables_cached = tc.cached_tables(key, build)

        def worn_table(x):
            sec = engine.track_section(by_x[x]["left"], by_x[x]["right"])
            labels = tuple(tuple(c.label for c in by_x[x][s].components) for s in ("left", "right"))
            return ct.component_table(engine.wheelset, sec, TABLE_Y, labels=labels)

        worn = dict(zip((float(x) for x in xs), pmap(worn_table, list(xs)), strict=True))
        for x in worn:
            if x not in self._plain:  # worn sections the cache has not seen: their new-profile table
                self._plain[x] = new_table(x)
        wx = np.array(sorted(worn))
        tabs = dict(worn)
        for x, tab in self._plain.items():
            if x in worn:
                continue
            if wx[0] < x < wx[-1]:
                i = int(np.searchsorted(wx, x))
                xa, xb = float(wx[i - 1]), float(wx[i])
                w = (x - xa) / (xb - xa)
                tabs[x] = ct.wear_corrected(tab, [(1.0 - w, worn[xa], self._plain[xa]),
                                                  (w, worn[xb], self._plain[xb])])
            else:
                tabs[x] = tab
        order = sorted(tabs)
        return ct.stack_components(np.asarray(order, float), [tabs[x] for x in order])


#: The passage models by name (``dynamics.model``). Not a :class:`~turnout_wear.registry.Registry`: they
#: are built from the whole scenario and the train, not from a parameter table; they carry ``name`` and
#: ``references`` as the registered models do.
PASSAGE_MODELS = {cls.name: cls for cls in (QuasiStaticPassage, MultibodyPassage)}


# ------------------------------------------------------------------------------------------ setup
def build_run(scenario: Scenario, workers: int = 1) -> RunSetup:
    """Turnout, wheelset, train, models and worn sections of a scenario; the engine shares each call's
    independent pieces among ``workers`` processes (the caller included)."""
    from turnout_wear.contact.geometry import WheelsetGeometry
    from turnout_wear.turnout import load_turnout
    from turnout_wear.vehicle.params import load_train

    turnout = load_turnout(scenario["turnout.name"], rail=load_rail(scenario))
    route = scenario["turnout.route"]
    reported = reported_names(scenario, turnout)
    named = {}
    for n in turnout.design.named_sections:
        x, side = named_position(turnout, n)
        on = "diverging" if turnout.design.named_sections[n].rail == "switch_rail.curved" else "straight"
        if on == route:
            named[(round(x, 6), side)] = n
    xs = wear_positions(turnout, route, scenario["turnout.section_spacing_mm"] * 1e-3, [k[0] for k in named])
    sections, primary = build_sections(turnout, route, xs, named)
    train = load_train(scenario["vehicle.parameters"])
    if scenario["vehicle.traction_scale"] != 1.0:
        from dataclasses import replace

        train = replace(train, resistance=train.resistance.scaled(scenario["vehicle.traction_scale"]))
    wheel = load_wheel(scenario)
    wheelset = WheelsetGeometry(wheel)
    models = Models.from_scenario(scenario)
    passage = PASSAGE_MODELS[scenario["dynamics.model"]](scenario, train)
    engine = WearEngine(scenario, turnout, wheelset, train, models, passage, workers=workers)
    model_names = {
        "passage": scenario["dynamics.model"],
        "vehicle": scenario["vehicle.model"],
        "traction_scale": scenario["vehicle.traction_scale"],
        "creep_law_in_dynamics": scenario["dynamics.creep_law"],
        "normal": scenario["contact.normal"],
        "tangential": scenario["contact.tangential"],
        "wear": scenario["wear.model"],
        "smoothing": scenario["smoothing.method"],
    }
    if scenario["dynamics.model"] == "multibody":
        # what varies between the passages, and how to draw the same track again
        model_names.update({
            "irregularity": scenario["dynamics.irregularity"],
            "realisations": int(scenario["dynamics.realisations"]),
            "seed": int(scenario["dynamics.seed"]),
            "seed_rule": "realisation r of profile update k: numpy.random.SeedSequence([seed, k, r])"
                         ".generate_state(1)[0]",
        })
    for params, _, registry in model_parameter_keys():
        if scenario[params]:
            model_names[f"{registry}_params"] = dict(scenario[params])
    notes = [
        f"{len(sections)} worn sections ({xs.size} positions x 2 sides) at {scenario['turnout.section_spacing_mm']:g} mm"
        " in the switch panel and the frog",
        f"wear of the simulated {train.n_cars}-car unit ({train.mass / 1e3:.1f} t) counted "
        f"{engine.mass_factor:.3f} times per passage of the {scenario['run.train_mass_t']:g} t train "
        f"({scenario.n_passages:,.0f} passages, {scenario.n_passages * engine.mass_factor:,.0f} unit passes)",
        f"wheel profiles stay new ({wheel.name or scenario['vehicle.wheel']}); only the rails wear",
        f"rails made of {turnout.stock_profile.name or scenario['turnout.rail']}"
        + (f" ({scenario['turnout.rail']})" if scenario["turnout.rail"] else " (the turnout design's rails)"),
    ]
    if scenario["dynamics.model"] == "multibody":
        irr = scenario["dynamics.irregularity"]
        n = scenario["dynamics.realisations"]
        if irr in ("german_low", "german_high"):
            notes.append(f"track irregularity {irr} (wavelengths 1-120 m, both rails alike): the wear of each "
                         f"update is the mean of {n} passage(s) on independent realisations, seeds from "
                         f"SeedSequence([{scenario['dynamics.seed']}, update, realisation])")
        elif irr == "none":
            notes.append("no track irregularity: every passage is the same deterministic trajectory")
        else:
            notes.append(f"track irregularity read from {irr} (the same in every passage)")
    return RunSetup(engine, sections, primary, reported, model_names, run_references(scenario, models), notes)


def run_references(scenario: Scenario, models: Models) -> dict:
    """Literature of every model of the run, by family: contact, wear and smoothing models, the passage
    model, and for multibody passages the creep law of the dynamics and the irregularity spectrum (a
    quasi-static passage runs no dynamics)."""
    from turnout_wear.dynamics.contact_law import DYNAMICS_CREEP_LAWS
    from turnout_wear.dynamics.irregularity import REFERENCES as IRREGULARITY_REFERENCES
    from turnout_wear.dynamics.irregularity import SPECTRA

    refs = models.references()
    refs["passage"] = list(PASSAGE_MODELS[scenario["dynamics.model"]].references)
    if scenario["dynamics.model"] == "multibody":
        refs["dynamics_creep_law"] = DYNAMICS_CREEP_LAWS.references(scenario["dynamics.creep_law"])
        if scenario["dynamics.irregularity"] in SPECTRA:
            refs["irregularity"] = list(IRREGULARITY_REFERENCES)
    return refs


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels a run uses, e.g. once per Dask worker."""
    from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
    from turnout_wear.profiles import builtin_profile

    ws = WheelsetGeometry(builtin_profile("LMA"))
    contact_points(ws, TrackSection((builtin_profile("CHN60"),)), 0.001)


__all__ = ["RunSetup", "WearEngine", "build_run", "warm_up", "new_section_profile", "Path"]
