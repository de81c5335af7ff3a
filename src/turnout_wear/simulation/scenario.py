"""Scenario files: TOML -> a validated, frozen :class:`Scenario`.

A scenario names everything a wear prediction needs: the turnout and route, the train, the dynamics,
the contact, wear and smoothing models and the run control (update step, tonnage). Every key has a
default (the built-in default scenario is the paper's: CN18 turnout, straight route at 350 km/h, traction
model, 30 Mt), and keys carry their unit in the name where they have one. Units at this boundary are the
engineer's (mm, km/h, t, Mt); :meth:`Scenario.si` gives the SI values the program uses inside.

Unknown keys, wrong types, impossible values and misspelt model names raise
:class:`~turnout_wear.errors.ScenarioError` naming the dotted key (and the nearest valid name).
"""

from __future__ import annotations

import copy
import difflib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w

from turnout_wear.contact.normal import NORMAL_MODELS
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.dynamics.passages import PASSAGE_MODELS
from turnout_wear.dynamics.time_step import auto_time_step
from turnout_wear.errors import ScenarioError
from turnout_wear.profiles import builtin_profile, read_profile
from turnout_wear.profiles.builtin import BUILTIN_NAMES
from turnout_wear.simulation.config import ScenarioSI, scenario_si
from turnout_wear.smoothing import SMOOTHERS
from turnout_wear.turnout.builtin import BUILTIN_TURNOUTS, builtin_design_path
from turnout_wear.turnout.design import read_design
from turnout_wear.vehicle.params import builtin_vehicle_path
from turnout_wear.wear import WEAR_MODELS


@dataclass(frozen=True)
class Key:
    """Schema of one scenario key."""

    default: Any
    help: str
    kind: type | tuple = float
    minimum: float | None = None
    maximum: float | None = None
    exclusive_min: bool = False
    choices: tuple | None = None
    registry: str | None = None  # name of a model registry the value must be in
    model_of: str | None = None  # for parameter tables: the dotted key naming the model they belong to


#: The scenario schema: section -> key -> Key. Order is the order of ``scenario init``.
SCHEMA: dict[str, dict[str, Key]] = {
    "run": {
        "tonnage_Mt": Key(30.0, "traffic to simulate, million tonnes (grinding interval of the paper; at most "
                          "1000 Mt, beyond any rail's life)", minimum=0.0, exclusive_min=True, maximum=1000.0),
        "train_mass_t": Key(850.0, "mass of one passage (a 16-car CRH380A set), t; 30 Mt / 850 t = 35,295 passages",
                            minimum=0.0, exclusive_min=True),
        "unit_passes_per_train": Key(
            4.0, "passes of the simulated 4-car unit that make one train passage. The paper counts 4 "
            "(30 Mt = 35,295 passages of the 16-car set = 141,180 unit passes: the 16-car set has four "
            "times the unit's wheelsets, and wear comes from wheelsets, not from mass); 0 scales by mass "
            "instead (train_mass_t / unit mass, 3.54 for 850 t / 240 t)", minimum=0.0, maximum=100.0),
        "update_step_mm": Key(0.05, "profiles are updated when the largest accumulated depth on any section reaches this, mm "
                              "(1 um to 1 mm; with run.max_updates and the dynamics keys it sets the run's work, "
                              "which is estimated and bounded when the scenario is read)", minimum=0.001, maximum=1.0),
        "rate_window": Key(4, "update control: the traffic between two profile updates is the update step over "
                           "the largest per-passage wear averaged over this many recent engine calls (one per "
                           "update, two with run.update_scheme = 'heun'); 1 sizes it by the current passages alone, which with varied passages "
                           "runs at their harmonic-mean rate (biased low)", kind=int, minimum=1, maximum=50),
        "update_scheme": Key("euler", "how an interval's wear is integrated: 'euler' applies the wear of the "
                             "passages on the profiles at its start (one engine call per update, first order in "
                             "the step); 'heun' also simulates passages on the profiles the interval predicts and "
                             "applies the mean of both (two engine calls, second order, and two draws of the "
                             "passage ensemble per interval)", kind=str, choices=("euler", "heun")),
        "max_overshoot": Key(2.0, "update control: the most one interval may change any section's profile, in "
                             "update steps (1 to 10). 1 is strict: no section changes by more than the step "
                             "in one interval, also where the contact moves onto it and its wear jumps; larger "
                             "values let a draw above the rate window's mean wear on (less bias with varied "
                             "passages, larger changes where the wear bursts)", minimum=1.0, maximum=10.0),
        "update_control": Key("cut", "what a draw of passages that would change a section by more than "
                              "run.max_overshoot steps does: 'cut' ends its interval there (the next update "
                              "draws new passages; with varied passages this biases the wear rate low); "
                              "'substep' keeps the interval the rate window sized and runs it in sub-steps "
                              "of at most run.max_overshoot steps, each simulating the same passages again "
                              "on the updated profiles (unbiased and strict; an engine call per extra "
                              "sub-step; Euler only; one extreme draw may then wear for many sub-steps)",
                              kind=str, choices=("cut", "substep")),
        "min_interval_Mt": Key(0.0, "floor on the traffic between two profile updates, Mt (0: none)", minimum=0.0),
        "max_interval_Mt": Key(5.0, "cap on the traffic between two profile updates, Mt", minimum=0.0,
                               exclusive_min=True),
        "snapshot_every_Mt": Key(5.0, "record profiles and wear rates every this many Mt",
                                 minimum=0.0, exclusive_min=True),
        "max_updates": Key(400, "safety limit on the number of profile updates (1 to 10000; must allow "
                           "run.tonnage_Mt / run.max_interval_Mt updates)", kind=int, minimum=1, maximum=10000),
    },
    "turnout": {
        "name": Key("CN18", "built-in turnout name or path to a turnout design TOML", kind=str),
        "route": Key("straight", "route through the turnout", kind=str, choices=("straight", "diverging")),
        "report_sections": Key(
            [],
            "sections to report (named in the turnout design); empty: the route's measured section "
            "(straight_4821: straight switch rail 4821 mm from its tip; curved_7927: curved switch rail 7927 mm)",
            kind=list,
        ),
        "section_spacing_mm": Key(500.0, "spacing of the wear sections along the switch panel, mm",
                                  minimum=10.0),
        "rail": Key("", "rail profile the turnout is built from (its stock and closure rails and the unmachined "
                    "heads of the switch and point rails): empty for the design's own (its [rails]; CN18: CHN60), "
                    "a built-in name (CHN60, UIC60) or a file (SIMPACK .prr, MiniProf .ban, CSV in mm; relative "
                    "to the scenario file), in the rail's own frame (not inclined)", kind=str),
    },
    "vehicle": {
        "parameters": Key("crh380a", "built-in vehicle parameter set or path to a vehicle TOML", kind=str),
        "wheel": Key("LMA", "wheel profile of every wheel: a built-in name (LMA, S1002) or a file (MiniProf .whl, "
                     "SIMPACK .prw, CSV in mm; relative to the scenario file)", kind=str),
        "speed_kmh": Key(0.0, "running speed, km/h; 0 means the route's design speed (350 straight, 80 diverging); "
                         "at most 500 (above any service speed); a very low speed makes a multibody passage long, "
                         "bounded by the run's work estimate", minimum=0.0, maximum=500.0),
        "model": Key("traction", "longitudinal model: traction (traction balances running resistance) or traditional (coasting)",
                     kind=str, choices=("traction", "traditional")),
        "traction_scale": Key(1.0, "traction model only: factor on the running resistance w0 and so on the traction "
                              "force that balances it (0: no traction, as coasting; 4: four times the paper's); a "
                              "study of the wear's response to the traction force", minimum=0.0, maximum=20.0),
        "axle_load_t": Key(0.0, "axle load, t; 0 keeps the parameter set's value (at most 40 t, the heaviest "
                           "heavy-haul axles; more is not a railway vehicle)", minimum=0.0, maximum=40.0),
    },
    "dynamics": {
        "model": Key("multibody", "passage model: multibody (the 4-car vehicle-turnout dynamics after every "
                     "profile update) or quasi_static (screening: centred wheelsets at a spread of lateral "
                     "positions, static loads)", kind=str, registry="passage"),
        "creep_law": Key("shen_hedrick_elkins", "fast creep law inside the dynamics", kind=str,
                         choices=("shen_hedrick_elkins", "polach", "kalker_linear")),
        "time_step_s": Key(0.0, "integrator step, s; 0 chooses it from the speed (2e-4 s at 350 km/h, 3.3e-4 s at 80 km/h: "
                           "stable with a factor 2 margin, at most 20 mm of wheel travel per step); else 1e-6 to 1e-3 s (RK4's "
                           "stability limit for the stiffest contact mode lies near 8e-4 s); with the speed, the "
                           "realisations and the updates it sets the run's dynamics work, at most 2e9 integration "
                           "steps (estimated when the scenario is read)", minimum=0.0, maximum=1e-3),
        "lateral_spread_mm": Key(2.0, "quasi_static only: standard deviation of the wheelset lateral position, mm "
                                 "(at most 10: the flangeway)", minimum=0.0, maximum=10.0),
        "irregularity": Key(
            "german_low", "multibody only: track irregularity under the passages, so that the wear of an update "
            "is a mean over varied passages instead of one deterministic trajectory: none, german_low or "
            "german_high (the German high-speed spectra of vertical level and lateral alignment, wavelengths "
            "1-120 m, both rails the same; a new random realisation per passage), or the path of a CSV file "
            "(relative to the working directory; columns x_m, left_y_mm, left_z_mm, right_y_mm, right_z_mm; x_m "
            "along the route, m)", kind=str),
        "realisations": Key(
            1, "multibody only: independent irregularity realisations simulated per profile update; the wear of "
            "the update is their mean (each passage weighs 1/realisations), so its scatter falls as "
            "1/sqrt(realisations). More than 1 needs a synthesised spectrum (a file or none is one trajectory)",
            kind=int, minimum=1, maximum=64),
        "seed": Key(0, "base seed of the synthesised irregularity: realisation r of profile update k uses the seed "
                    "drawn from numpy SeedSequence([seed, k, r]), so a run (and a resumed run) is reproducible",
                    kind=int, minimum=0),
    },
    "contact": {
        "normal": Key("kik_piotrowski", "normal contact model", kind=str, registry="normal"),
        "normal_params": Key({}, "parameters of the normal model, SI units as in its docstring "
                             "(e.g. kik_piotrowski: epsilon = 0.55)", kind=dict, model_of="contact.normal"),
        "tangential": Key("fastsim", "tangential contact model", kind=str, registry="tangential"),
        "tangential_params": Key({}, "parameters of the tangential model (e.g. fastsim: bound = \"elliptic\"; "
                                 "polach: kA, kS)", kind=dict, model_of="contact.tangential"),
        "friction": Key(0.35, "coefficient of friction (the paper's allowable adhesion 0.35)",
                        minimum=0.0, exclusive_min=True, maximum=1.0),
        "E_GPa": Key(206.0, "Young's modulus of wheel and rail steel, GPa (steel: 100 to 300; a value outside is "
                     "not a steel-like solid)", minimum=100.0, maximum=300.0),
        "nu": Key(0.3, "Poisson's ratio (steel: 0.2 to 0.35; 0.5 would be an incompressible solid, beyond the "
                  "physical range)", minimum=0.2, maximum=0.35),
    },
    "wear": {
        "model": Key("wear_work", "wear model", kind=str, registry="wear"),
        "coefficients": Key({}, "coefficients of the wear model replacing its cited defaults, SI units as in "
                            "its docstring (e.g. wear_work: k_w = 6.752e-13 m^3/J)", kind=dict, model_of="wear.model"),
        "coefficient_scale": Key(1.0, "factor on the wear model's coefficient (set by calibration; at most 1000)",
                                 minimum=0.0, exclusive_min=True, maximum=1000.0),
        "rail_hardness_HB": Key(300.0, "rail hardness (U71Mn), HB (100 to 700)", minimum=100.0, maximum=700.0),
        "density_kg_m3": Key(7850.0, "steel density, kg/m^3 (7000 to 8500)", minimum=7000.0, maximum=8500.0),
    },
    "smoothing": {
        "method": Key("adaptive_turnout", "smoothing of the wear distribution before accumulation", kind=str,
                      registry="smoothing"),
        "params": Key({}, "parameters of the smoothing method (e.g. gaussian: sigma = 5 samples)", kind=dict,
                      model_of="smoothing.method"),
    },
}

#: Design speeds of the routes (km/h), used when ``vehicle.speed_kmh`` is 0.
DESIGN_SPEED_KMH = {"straight": 350.0, "diverging": 80.0}


#: The model registries a scenario key may name (``Key.registry``), in the stages upstream of simulation.
_REGISTRIES = {"normal": NORMAL_MODELS, "tangential": TANGENTIAL_MODELS, "wear": WEAR_MODELS,
               "smoothing": SMOOTHERS, "passage": PASSAGE_MODELS}


def _registry(name: str):
    return _REGISTRIES[name]


def _short(value: Any) -> str:
    """``repr(value)``, shortened for a message (a 10^6-digit integer is not echoed)."""
    try:
        text = repr(value)
    except ValueError:  # an integer beyond Python's digit limit for str()
        return f"an integer of {value.bit_length()} bits"
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


def _is_file(spec: str) -> bool:
    """``Path(spec).is_file()`` that answers False for names the system cannot hold (too long, NUL)."""
    try:
        return Path(spec).is_file()
    except (OSError, ValueError):
        return False


def _check_value(section: str, key: str, spec: Key, value: Any, path: str | None) -> Any:
    field = f"{section}.{key}"
    if spec.kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ScenarioError(field, f"must be a number, got {_short(value)}", path)
        try:
            value = float(value)
        except OverflowError:
            raise ScenarioError(field, f"must be finite, got {_short(value)}", path) from None
        if not math.isfinite(value):
            raise ScenarioError(field, f"must be finite, got {_short(value)}", path)
    elif spec.kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(field, f"must be a whole number, got {_short(value)}", path)
    elif spec.kind is str:
        if not isinstance(value, str):
            raise ScenarioError(field, f"must be a string, got {_short(value)}", path)
    elif spec.kind is dict:
        if not isinstance(value, dict):
            raise ScenarioError(field, f"must be a table of parameters, got {_short(value)}", path)
        for k, v in value.items():
            if isinstance(v, dict | list) or not isinstance(v, bool | int | float | str):
                raise ScenarioError(f"{field}.{k}", f"must be a number, string or boolean, got {_short(v)}", path)
            if isinstance(v, float) and not math.isfinite(v):
                raise ScenarioError(f"{field}.{k}", f"must be finite, got {_short(v)}", path)
        return dict(value)
    elif spec.kind is list:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise ScenarioError(field, f"must be a list of strings, got {_short(value)}", path)
    if spec.minimum is not None:
        if value < spec.minimum or (spec.exclusive_min and value == spec.minimum):
            op = ">" if spec.exclusive_min else ">="
            raise ScenarioError(field, f"must be {op} {spec.minimum}, got {_short(value)} ({spec.help})", path)
    if spec.maximum is not None and value > spec.maximum:
        raise ScenarioError(field, f"must be <= {spec.maximum}, got {_short(value)} ({spec.help})", path)
    if spec.choices is not None and value not in spec.choices:
        close = difflib.get_close_matches(str(value), [str(c) for c in spec.choices], n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ScenarioError(field, f"{_short(value)} is not one of {', '.join(spec.choices)}{hint}", path)
    if spec.registry is not None:
        reg = _registry(spec.registry)
        if value not in reg:
            try:
                reg.get(value)
            except ScenarioError as exc:
                raise ScenarioError(field, exc.message, path) from None
    return value


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: ``values[section][key]`` in the units of the key names.

    Use :func:`load_scenario`, :func:`parse_scenario` or :func:`default_scenario` to make one.
    """

    values: dict
    path: str | None = None

    def __getitem__(self, dotted: str) -> Any:
        section, _, key = dotted.partition(".")
        return self.values[section][key]

    def to_dict(self) -> dict:
        """A deep copy of the values, as they would be written to TOML."""
        return copy.deepcopy(self.values)

    def with_overrides(self, overrides: dict[str, Any]) -> Scenario:
        """A new scenario with dotted keys replaced (``{"vehicle.speed_kmh": 300}``), validated."""
        data = self.to_dict()
        for dotted, value in overrides.items():
            section, _, key = dotted.partition(".")
            if not key:
                raise ScenarioError(dotted, "override keys are 'section.key'")
            data.setdefault(section, {})[key] = value
        return parse_scenario_dict(data, self.path)

    @property
    def speed_kmh(self) -> float:
        """Running speed (km/h): the given one, or the route's design speed."""
        v = self["vehicle.speed_kmh"]
        return v if v > 0 else DESIGN_SPEED_KMH[self["turnout.route"]]

    @property
    def n_passages(self) -> float:
        """Number of train passages to reach the tonnage: ``tonnage / train mass``."""
        return self["run.tonnage_Mt"] * 1e6 / self["run.train_mass_t"]

    @property
    def si(self) -> ScenarioSI:
        """Every section typed and in SI units, parsed once (:mod:`turnout_wear.simulation.config`)."""
        cached = self.__dict__.get("_si")
        if cached is None:
            cached = scenario_si(self.values, DESIGN_SPEED_KMH)
            object.__setattr__(self, "_si", cached)
        return cached


def parse_scenario_dict(data: dict, path: str | None = None) -> Scenario:
    """Validate a scenario given as nested dicts; missing keys take their defaults."""
    if not isinstance(data, dict):
        raise ScenarioError("<root>", "a scenario is a table of sections", path)
    values: dict[str, dict[str, Any]] = {}
    for section, table in data.items():
        if section not in SCHEMA:
            close = difflib.get_close_matches(str(section), list(SCHEMA), n=1)
            hint = f"; did you mean [{close[0]}]?" if close else ""
            raise ScenarioError(section, f"unknown section{hint} (valid: {', '.join(SCHEMA)})", path)
        if not isinstance(table, dict):
            raise ScenarioError(section, "must be a table ([section])", path)
        for key in table:
            if key not in SCHEMA[section]:
                close = difflib.get_close_matches(str(key), list(SCHEMA[section]), n=1)
                hint = f"; did you mean {section}.{close[0]}?" if close else ""
                raise ScenarioError(f"{section}.{key}", f"unknown key{hint}", path)
    for section, keys in SCHEMA.items():
        table = data.get(section, {})
        values[section] = {}
        for key, spec in keys.items():
            value = table.get(key, copy.deepcopy(spec.default))
            values[section][key] = _check_value(section, key, spec, value, path)
    for field, model_key, registry in model_parameter_keys():
        _check_model_params(field, values, model_key, registry, path)
    _check_model_combination(values, path)
    _check_work_bounds(values, path)
    _check_wheel(values, path)
    _check_named_files(values, path)
    _check_report_sections(values, path)
    return Scenario(values, path)


def _check_named_files(values: dict, path: str | None) -> None:
    """The turnout and the vehicle parameter set exist (a built-in name or a file), before any work."""
    t = values["turnout"]["name"]
    if t not in BUILTIN_TURNOUTS and not _is_file(t):
        hint = difflib.get_close_matches(t, list(BUILTIN_TURNOUTS), n=1)
        raise ScenarioError("turnout.name", f"{_short(t)} is neither a built-in turnout ({', '.join(BUILTIN_TURNOUTS)})"
                            f" nor a design file{'; did you mean ' + repr(hint[0]) + '?' if hint else ''}", path)
    v = values["vehicle"]["parameters"]
    if Path(v).suffix:
        ok = _is_file(v)
    else:
        try:
            ok = Path(builtin_vehicle_path(v)).is_file()
        except (ScenarioError, ValueError, KeyError, OSError):
            ok = False
    if not ok:
        raise ScenarioError("vehicle.parameters", f"{_short(v)} is neither a built-in parameter set (crh380a) nor a "
                            "vehicle TOML file", path)


def wheel_profile_path(spec: str, scenario_path: str | None) -> Path | None:
    """The file a ``vehicle.wheel`` or ``turnout.rail`` value names (None for a built-in profile name)."""
    if spec in BUILTIN_NAMES:
        return None
    p = Path(spec)
    if not p.is_absolute() and scenario_path is not None:
        p = Path(scenario_path).resolve().parent / p
    return p


def _check_profile_key(values: dict, field: str, kind: str, path: str | None) -> None:
    """The profile a key names (``vehicle.wheel``, ``turnout.rail``) exists and reads as a ``kind``
    profile (a bad file is a ProfileFormatError naming it and its line), before any work starts."""
    section, _, key = field.partition(".")
    spec = values[section][key]
    if kind == "rail" and spec == "":
        return  # the turnout design's own rails
    p = wheel_profile_path(spec, path)
    if p is None:
        if builtin_profile(spec).kind != kind:
            raise ScenarioError(field, f"the built-in {spec!r} is a {builtin_profile(spec).kind} profile, not a "
                                f"{kind}", path)
        return
    if not _is_file(str(p)):
        raise ScenarioError(field, f"{_short(spec)} is neither a built-in {kind} profile nor a file", path)
    prof = read_profile(p, kind=kind)
    if prof.kind != kind:
        raise ScenarioError(field, f"{p} is a {prof.kind} profile, not a {kind}", path)


def _check_wheel(values: dict, path: str | None) -> None:
    """``vehicle.wheel`` and ``turnout.rail`` name readable profiles of their kind."""
    _check_profile_key(values, "vehicle.wheel", "wheel", path)
    _check_profile_key(values, "turnout.rail", "rail", path)


def load_wheel(scenario) -> object:
    """The scenario's wheel :class:`~turnout_wear.profiles.Profile` (``vehicle.wheel``)."""
    p = wheel_profile_path(scenario["vehicle.wheel"], scenario.path)
    return builtin_profile(scenario["vehicle.wheel"]) if p is None else read_profile(p, kind="wheel")


def load_rail(scenario) -> object | None:
    """The scenario's rail :class:`~turnout_wear.profiles.Profile` (``turnout.rail``), None for the
    turnout design's own rails."""
    spec = scenario["turnout.rail"]
    if spec == "":
        return None
    p = wheel_profile_path(spec, scenario.path)
    return builtin_profile(spec) if p is None else read_profile(p, kind="rail")


#: Most snapshots a run records (each holds every section's profiles: about 0.3 MB for the default).
MAX_SNAPSHOTS = 1000

#: Work bounds checked when a scenario is read (before any run starts), from an estimate of the work:
#: the dynamics integration steps of the whole run (profile updates x realisations x steps per passage).
#: The 4-car unit integrates at about real time at the default step (5000 steps/s on one core,
#: ``docs/decisions/dynamics-integrator.md``), so 2e9 steps are about 5 days of dynamics alone.
MAX_RUN_STEPS = 2e9
#: Results held in memory and written to ``results.nc`` (bytes): snapshots x sections x points.
MAX_RESULTS_BYTES = 4e9
#: Results of one snapshot at the default section spacing (500 mm): the depths and worn-profile coordinates
#: of every section (bytes), scaled by 500 mm / ``turnout.section_spacing_mm`` for other spacings.
SNAPSHOT_BYTES = 1e6
#: Lower bound of the distance one multibody passage covers (m): a turnout route (CN18: 66.4 m) plus the
#: 15 m run-in and run-out plus the 4-car unit's wheelset span (CRH380A: 95 m); 100 m keeps the estimate
#: below the true work for any turnout, so only a scenario whose work is surely absurd is refused.
MIN_PASSAGE_M = 100.0
#: Conservative upper wear rate for the update estimate: the largest per-passage depth grows at most this
#: fast at ``wear.coefficient_scale = 1`` (mm/Mt; the default run's peak grows ~0.15 mm/Mt on average,
#: 85-95 updates of 0.05 mm to 30 Mt).
UPPER_WEAR_RATE_MM_PER_MT = 1.0


@dataclass(frozen=True)
class WorkEstimate:
    """What a scenario will cost, estimated before the run (see :func:`estimate_work`).

    Attributes
    ----------
    updates : int
        Profile updates: ``min(run.max_updates, max(tonnage / max_interval,
        tonnage x upper wear rate x coefficient_scale / update_step))``, an upper estimate.
    min_updates : int
        Updates the run certainly needs to reach its tonnage (``tonnage / max_interval``).
    passages : int
        Simulated passages: engine calls (``updates``, twice that with ``run.update_scheme = "heun"``) x
        ``dynamics.realisations`` (multibody), or the engine calls.
    steps_per_passage : float
        Integration steps of one multibody passage, at least ``MIN_PASSAGE_M / speed / time_step``
        (0 for the quasi-static model, which does not integrate).
    steps : float
        ``passages x steps_per_passage``.
    results_bytes : float
        Memory of the recorded snapshots (and of ``results.nc`` before compression).
    """

    updates: int
    min_updates: int
    passages: int
    steps_per_passage: float
    steps: float
    results_bytes: float


def _speed_kmh(values: dict) -> float:
    v = values["vehicle"]["speed_kmh"]
    return v if v > 0 else DESIGN_SPEED_KMH[values["turnout"]["route"]]


def estimate_work(values: dict) -> WorkEstimate:
    """Estimate the work of a scenario (``values`` as in :attr:`Scenario.values`) before running it."""
    run = values["run"]
    tonnage = run["tonnage_Mt"]
    min_updates = math.ceil(tonnage / run["max_interval_Mt"] - 1e-9)
    by_rate = tonnage * UPPER_WEAR_RATE_MM_PER_MT * values["wear"]["coefficient_scale"] / run["update_step_mm"]
    if run["min_interval_Mt"] > 0:
        by_rate = min(by_rate, tonnage / run["min_interval_Mt"])
    updates = int(min(run["max_updates"], max(min_updates, math.ceil(by_rate))))
    dyn = values["dynamics"]
    calls = updates * (2 if run["update_scheme"] == "heun" else 1)
    if dyn["model"] == "multibody":
        passages = calls * dyn["realisations"]
        dt = dyn["time_step_s"] or auto_time_step(_speed_kmh(values) / 3.6)
        steps_per_passage = MIN_PASSAGE_M / (_speed_kmh(values) / 3.6) / dt
    else:
        passages, steps_per_passage = calls, 0.0
    n_snap = math.floor(tonnage / run["snapshot_every_Mt"] + 1e-9) + 2  # 0, every step, and the end
    results = n_snap * SNAPSHOT_BYTES * 500.0 / values["turnout"]["section_spacing_mm"]
    return WorkEstimate(updates, min_updates, passages, steps_per_passage, passages * steps_per_passage, results)


def _check_work_bounds(values: dict, path: str | None) -> None:
    """Bounds that involve several keys, from an estimate of the work (:func:`estimate_work`), checked
    before any run starts: the snapshot count (memory), the interval limits, the updates the tonnage needs,
    the integrator step, the dynamics work of the whole run and the size of the results."""
    run = values["run"]
    n = run["tonnage_Mt"] / run["snapshot_every_Mt"]
    if n > MAX_SNAPSHOTS:
        raise ScenarioError("run.snapshot_every_Mt", f"{run['tonnage_Mt']:g} Mt every {run['snapshot_every_Mt']:g} Mt "
                            f"makes {n:,.0f} snapshots; at most {MAX_SNAPSHOTS} (each holds all sections' profiles)",
                            path)
    if run["min_interval_Mt"] > run["max_interval_Mt"]:
        raise ScenarioError("run.min_interval_Mt", f"{run['min_interval_Mt']:g} Mt is above run.max_interval_Mt = "
                            f"{run['max_interval_Mt']:g} Mt: the floor on the interval between updates must not "
                            "exceed its cap", path)
    dt = values["dynamics"]["time_step_s"]
    if 0.0 < dt < 1e-6:
        raise ScenarioError("dynamics.time_step_s", f"{dt:g} s would take over 200 times the default's work; use "
                            "1e-6 to 1e-3 s, or 0 for the default", path)
    w = estimate_work(values)
    if w.min_updates > run["max_updates"]:
        raise ScenarioError(
            "run.max_updates",
            f"{run['max_updates']} updates cannot reach run.tonnage_Mt = {run['tonnage_Mt']:g} Mt: with at most "
            f"run.max_interval_Mt = {run['max_interval_Mt']:g} Mt between updates the run needs at least "
            f"{w.min_updates} (it would stop early); raise run.max_updates or run.max_interval_Mt", path)
    if w.steps > MAX_RUN_STEPS:
        dyn = values["dynamics"]
        speed = _speed_kmh(values)
        step = dyn["time_step_s"] or auto_time_step(speed / 3.6)
        design = DESIGN_SPEED_KMH[values["turnout"]["route"]]
        # the key that most multiplies the work over the default scenario's is the one to change
        factors = {
            "dynamics.time_step_s": auto_time_step(speed / 3.6) / step,
            "vehicle.speed_kmh": design / speed,
            "dynamics.realisations": float(dyn["realisations"]),
            ("run.max_updates" if w.updates == run["max_updates"] else "run.update_step_mm"):
                w.updates / SCHEMA["run"]["max_updates"].default,
        }
        key = max(factors, key=factors.get)
        section, _, name = key.partition(".")
        raise ScenarioError(
            key,
            f"the run would integrate about {w.steps:.2g} dynamics steps (up to {w.updates} profile updates x "
            f"{dyn['realisations']} realisation(s) x at least {w.steps_per_passage:.3g} steps per passage: "
            f"{MIN_PASSAGE_M:g} m at {speed:g} km/h in steps of {step:g} s); at most {MAX_RUN_STEPS:.0e} steps "
            f"(about 5 days on one core) are accepted. {key}: {SCHEMA[section][name].help}", path)
    if w.results_bytes > MAX_RESULTS_BYTES:
        spacing = values["turnout"]["section_spacing_mm"]
        key = ("turnout.section_spacing_mm" if spacing < SCHEMA["turnout"]["section_spacing_mm"].default
               else "run.snapshot_every_Mt")
        raise ScenarioError(
            key,
            f"the results would take about {w.results_bytes / 1e9:.1f} GB (snapshots every "
            f"{run['snapshot_every_Mt']:g} Mt of wear sections every {spacing:g} mm); at most "
            f"{MAX_RESULTS_BYTES / 1e9:g} GB; raise turnout.section_spacing_mm or run.snapshot_every_Mt", path)


def _check_report_sections(values: dict, path: str | None) -> None:
    """Every ``turnout.report_sections`` entry names a section of the turnout design and some lie on the
    route (the check :func:`turnout_wear.simulation.sections.reported_names` repeats at build time), so that
    ``scenario check`` finds a misspelt name. Reads the design file only when the list is not empty."""
    names = values["turnout"]["report_sections"]
    if not names:
        return
    t = values["turnout"]["name"]
    try:
        design = read_design(builtin_design_path(t) if t in BUILTIN_TURNOUTS else t)
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError("turnout.name", f"cannot read the turnout design {_short(t)}: {exc}", path) from None
    valid = design.named_sections
    route = values["turnout"]["route"]
    for n in names:
        if n not in valid:
            close = difflib.get_close_matches(n, list(valid), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ScenarioError("turnout.report_sections", f"no section {n!r} in the turnout {t!r}{hint} (valid: "
                                f"{', '.join(valid) or 'none'})", path)
    on_route = [n for n in names if valid[n].rail == "point_rail"
                or ("diverging" if valid[n].rail == "switch_rail.curved" else "straight") == route]
    if not on_route:
        ok = [n for n in valid if valid[n].rail == "point_rail"
              or ("diverging" if valid[n].rail == "switch_rail.curved" else "straight") == route]
        raise ScenarioError("turnout.report_sections", f"none of {names} lies on the {route} route (sections "
                            f"on it: {', '.join(ok) or 'none'})", path)


def _check_model_combination(values: dict, path: str | None) -> None:
    """Model choices that cannot work together, named by both keys.

    A frictionless contact (``contact.tangential = "none"``) has no creep force and no frictional work,
    so a wear model would report zero wear as if it were a prediction.
    """
    _check_irregularity(values, path)
    if values["run"]["update_control"] == "substep" and values["run"]["update_scheme"] != "euler":
        raise ScenarioError("run.update_control", "'substep' works with run.update_scheme = 'euler' only "
                            f"(got {values['run']['update_scheme']!r})", path)
    if values["contact"]["tangential"] == "none" and values["wear"]["model"] != "none":
        raise ScenarioError(
            "contact.tangential",
            f"'none' (frictionless contact) does no frictional work, so wear.model = "
            f"{values['wear']['model']!r} would predict no wear; choose a creep law or wear.model = 'none'",
            path,
        )


#: Named irregularity choices of ``dynamics.irregularity`` (anything else must be an existing CSV file).
IRREGULARITY_NAMES = ("none", "german_low", "german_high")


def _check_irregularity(values: dict, path: str | None) -> None:
    """``dynamics.irregularity`` is a known spectrum or an existing file, and ``dynamics.realisations > 1``
    has something to vary: only a synthesised spectrum gives different passages (a file or ``none`` repeats
    the same trajectory, and the quasi-static model has no irregularity)."""
    dyn = values["dynamics"]
    irr = dyn["irregularity"]
    if irr not in IRREGULARITY_NAMES and not _is_file(irr):
        close = difflib.get_close_matches(irr, IRREGULARITY_NAMES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ScenarioError("dynamics.irregularity",
                            f"{_short(irr)} is neither one of {', '.join(IRREGULARITY_NAMES)} nor an existing CSV file"
                            f"{hint}", path)
    n = dyn["realisations"]
    if n > 1:
        if dyn["model"] != "multibody":
            why = f"dynamics.model = {dyn['model']!r} has no track irregularity"
        elif irr not in ("german_low", "german_high"):
            why = "no irregularity" if irr == "none" else f"the irregularity file {irr!r}"
            why = f"{why} gives the same passage every time"
        else:
            return
        raise ScenarioError("dynamics.realisations",
                            f"{n} realisations would all be the same passage: {why}; use 1, or a synthesised "
                            "dynamics.irregularity (german_low, german_high)", path)


def model_parameter_keys():
    """``(parameter table key, model key, registry name)`` of every model parameter table in the schema,
    e.g. ``("wear.coefficients", "wear.model", "wear")``."""
    for section, keys in SCHEMA.items():
        for key, spec in keys.items():
            if spec.model_of is not None:
                msec, _, mkey = spec.model_of.partition(".")
                yield f"{section}.{key}", spec.model_of, SCHEMA[msec][mkey].registry


def _check_model_params(field: str, values: dict, model_key: str, registry: str, path: str | None) -> None:
    """Build the model named by ``model_key`` with the table at ``field``: unknown or bad parameters are
    reported now, naming the parameter, not hours into a run."""
    section, _, key = field.partition(".")
    params = values[section][key]
    if not params:
        return
    msec, _, mkey = model_key.partition(".")
    name = values[msec][mkey]
    try:
        _registry(registry).build(name, params, field=field)
    except ScenarioError as exc:  # unknown parameter, wrong type, or a value the model rejects
        raise ScenarioError(exc.field, exc.message, path) from None
    except Exception as exc:  # noqa: BLE001 - a model that cannot be built with these values rejects them
        raise ScenarioError(field, f"{name!r}: {exc}", path) from None


def build_model(scenario: Scenario, model_key: str, params_key: str):
    """The model named by ``scenario[model_key]`` built with the parameter table ``scenario[params_key]``."""
    section, _, key = model_key.partition(".")
    return _registry(SCHEMA[section][key].registry).build(scenario[model_key], scenario[params_key], field=params_key)


def parse_scenario(text: str, path: str | None = None) -> Scenario:
    """Parse scenario TOML text."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("<toml>", f"not valid TOML: {exc}", path) from None
    return parse_scenario_dict(data, path)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ScenarioError("<file>", f"cannot read scenario: {exc.strerror}", str(p)) from None
    try:
        if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):
            text = raw.decode("utf-16")
        else:
            text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ScenarioError("<file>", f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); "
                            "save the scenario as UTF-8", str(p)) from None
    return parse_scenario(text, str(p))


def default_scenario() -> Scenario:
    """The built-in default: CN18 turnout, straight route at 350 km/h, traction model, 30 Mt."""
    return parse_scenario_dict({})


def _toml_value(value: Any) -> str:
    if isinstance(value, dict):  # an inline table keeps the key inside its section
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"

    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


def scenario_to_toml(scenario: Scenario, comments: bool = True) -> str:
    """TOML text of a scenario, each key preceded by its help text when ``comments``."""
    lines = [
        "# turnout-wear scenario. Every key has a default; units are in the key names.",
        "# Run it with: turnout-wear run THIS_FILE --out DIR",
        "",
    ]
    for section, keys in SCHEMA.items():
        lines.append(f"[{section}]")
        for key, spec in keys.items():
            if comments:
                extra = ""
                if spec.choices:
                    extra = f" ({' | '.join(spec.choices)})"
                elif spec.registry:
                    extra = f" ({' | '.join(_registry(spec.registry).names())})"
                lines.append(f"# {spec.help}{extra}")
            lines.append(f"{key} = {_toml_value(scenario.values[section][key])}")
        lines.append("")
    return "\n".join(lines)


def write_scenario(scenario: Scenario, path: str | Path) -> None:
    """Write a scenario as commented TOML."""
    Path(path).write_text(scenario_to_toml(scenario), encoding="utf-8")
