"""The scenario parsed once into frozen, typed configurations in SI units (:meth:`Scenario.si`).

A :class:`~turnout_wear.simulation.scenario.Scenario` keeps the values as the engineer wrote them (mm,
km/h, t, GPa, HB; the unit in each key's name). The program inside works in SI: :func:`scenario_si`
converts every key once, resolves the "0 means automatic" keys (speed, time step, axle load), and
returns one frozen dataclass per section. Field names carry their unit where it is not SI base
(``tonnage_Mt``: traffic in million tonnes, the field's unit). Model parameter tables are read-only
mappings.

Conversions (key -> field):

================================  ==================================  ===========================
scenario key                      field                               conversion
================================  ==================================  ===========================
``run.train_mass_t``              ``run.train_mass_kg``               x 1000
``run.update_step_mm``            ``run.update_step_m``               x 1e-3
``turnout.section_spacing_mm``    ``turnout.section_spacing_m``       x 1e-3
``vehicle.speed_kmh``             ``vehicle.speed_m_s``               / 3.6, 0 -> design speed
``vehicle.axle_load_t``           ``vehicle.axle_load_kg``            x 1000, 0 -> ``None``
``dynamics.time_step_s``          ``dynamics.time_step_s``            0 -> :func:`auto_time_step`
``dynamics.lateral_spread_mm``    ``dynamics.lateral_spread_m``       x 1e-3
``contact.E_GPa``                 ``contact.E_Pa``                    x 1e9
``contact.friction``              ``contact.mu``                      -
``wear.rail_hardness_HB``         ``wear.rail_hardness_Pa``           :func:`brinell_to_pa`
================================  ==================================  ===========================
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from turnout_wear.conventions import brinell_to_pa
from turnout_wear.dynamics.time_step import auto_time_step


class FrozenParams(Mapping):
    """A read-only, picklable copy of a model's parameter table (name -> value)."""

    __slots__ = ("_items",)

    def __init__(self, table: Mapping[str, Any]):
        object.__setattr__(self, "_items", dict(table))

    def __getitem__(self, key: str) -> Any:
        return self._items[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __setattr__(self, name, value):
        raise AttributeError("model parameters of a scenario are read-only")

    def __reduce__(self):
        return (FrozenParams, (self._items,))

    def __repr__(self) -> str:
        return f"FrozenParams({self._items!r})"


def _frozen(table: Mapping[str, Any]) -> FrozenParams:
    return FrozenParams(table)


@dataclass(frozen=True)
class RunConfig:
    """Run control.

    Attributes
    ----------
    tonnage_Mt : float
        Traffic to simulate (million tonnes).
    train_mass_kg : float
        Mass of one train passage (kg).
    unit_passes_per_train : float
        Passes of the simulated unit per train passage (0: by mass).
    update_step_m : float
        Largest accumulated depth on any section that triggers a profile update (m).
    rate_window : int
        Engine calls over which the wear rate that sizes the next interval is averaged (one per
        update, two with Heun).
    update_scheme : str
        "euler" (the wear on the interval's starting profiles) or "heun" (mean with the wear on the
        predicted profiles).
    max_overshoot : float
        The most one interval may change any section's profile, in update steps.
    update_control : str
        "cut" (a draw above the bound ends its interval) or "substep" (it runs its interval in
        sub-steps with the same passages).
    min_interval_Mt, max_interval_Mt : float
        Floor and cap on the traffic between two updates (Mt).
    snapshot_every_Mt : float
        Traffic between two recorded snapshots (Mt).
    max_updates : int
        Safety limit on the number of updates.
    """

    tonnage_Mt: float
    train_mass_kg: float
    unit_passes_per_train: float
    update_step_m: float
    rate_window: int
    update_scheme: str
    max_overshoot: float
    update_control: str
    min_interval_Mt: float
    max_interval_Mt: float
    snapshot_every_Mt: float
    max_updates: int

    @property
    def n_passages(self) -> float:
        """Train passages that make the tonnage (-)."""
        return self.tonnage_Mt * 1e9 / self.train_mass_kg


@dataclass(frozen=True)
class TurnoutConfig:
    """The turnout and the route through it.

    Attributes
    ----------
    name : str
        Built-in turnout name or design file.
    route : {"straight", "diverging"}
    report_sections : tuple of str
        Named sections to report (empty: the route's measured one).
    section_spacing_m : float
        Spacing of the wear sections along the switch panel (m).
    rail : str
        Rail profile the turnout is built from ("" for the design's own).
    """

    name: str
    route: str
    report_sections: tuple[str, ...]
    section_spacing_m: float
    rail: str


@dataclass(frozen=True)
class VehicleConfig:
    """The train.

    Attributes
    ----------
    parameters : str
        Built-in parameter set or vehicle file.
    wheel : str
        Wheel profile (built-in name or file).
    speed_m_s : float
        Running speed (m/s); the route's design speed where the scenario gives 0.
    model : {"traction", "traditional"}
        Longitudinal model.
    traction_scale : float
        Factor on the running resistance balanced by traction (-).
    axle_load_kg : float or None
        Axle load as a mass (kg); ``None`` keeps the parameter set's.
    """

    parameters: str
    wheel: str
    speed_m_s: float
    model: str
    traction_scale: float
    axle_load_kg: float | None


@dataclass(frozen=True)
class DynamicsConfig:
    """The passage model.

    Attributes
    ----------
    model : {"multibody", "quasi_static"}
    creep_law : str
        Creep law inside the dynamics (a :data:`~turnout_wear.dynamics.contact_law.DYNAMICS_CREEP_LAWS`
        name).
    time_step_s : float
        Integrator step (s); chosen from the speed where the scenario gives 0.
    lateral_spread_m : float
        Standard deviation of the wheelset lateral position of the quasi-static model (m).
    irregularity : str
        Track irregularity spectrum name or file.
    realisations : int
        Irregularity realisations per profile update.
    seed : int
        Seed of the realisations.
    """

    model: str
    creep_law: str
    time_step_s: float
    lateral_spread_m: float
    irregularity: str
    realisations: int
    seed: int


@dataclass(frozen=True)
class ContactConfig:
    """The wheel-rail contact models and materials.

    Attributes
    ----------
    normal, tangential : str
        Model names (registries :data:`~turnout_wear.contact.normal.NORMAL_MODELS`,
        :data:`~turnout_wear.contact.tangential.TANGENTIAL_MODELS`).
    normal_params, tangential_params : mapping
        Their parameters (read-only).
    mu : float
        Friction coefficient (-).
    E_Pa : float
        Young's modulus of wheel and rail (Pa).
    nu : float
        Poisson's ratio (-).
    """

    normal: str
    normal_params: FrozenParams
    tangential: str
    tangential_params: FrozenParams
    mu: float
    E_Pa: float
    nu: float


@dataclass(frozen=True)
class WearConfig:
    """The wear model.

    Attributes
    ----------
    model : str
        A :data:`~turnout_wear.wear.WEAR_MODELS` name.
    coefficients : mapping
        Its parameters (read-only).
    coefficient_scale : float
        Factor on the wear depth (-).
    rail_hardness_Pa : float
        Rail hardness as a pressure (Pa), from the Brinell number.
    density_kg_m3 : float
        Rail steel density (kg/m^3).
    """

    model: str
    coefficients: FrozenParams
    coefficient_scale: float
    rail_hardness_Pa: float
    density_kg_m3: float


@dataclass(frozen=True)
class SmoothingConfig:
    """The smoothing of the wear depth before a profile update.

    Attributes
    ----------
    method : str
        A :data:`~turnout_wear.smoothing.SMOOTHERS` name.
    params : mapping
        Its parameters (read-only).
    """

    method: str
    params: FrozenParams


@dataclass(frozen=True)
class ScenarioSI:
    """Every section of a scenario, typed and in SI units (:func:`scenario_si`)."""

    run: RunConfig
    turnout: TurnoutConfig
    vehicle: VehicleConfig
    dynamics: DynamicsConfig
    contact: ContactConfig
    wear: WearConfig
    smoothing: SmoothingConfig


def scenario_si(values: Mapping[str, Mapping[str, Any]], design_speed_kmh: Mapping[str, float]) -> ScenarioSI:
    """Convert a validated scenario's ``values[section][key]`` to :class:`ScenarioSI`.

    Parameters
    ----------
    values : mapping
        The scenario's values, already validated (:class:`~turnout_wear.simulation.scenario.Scenario`).
    design_speed_kmh : mapping
        Design speed per route (km/h), for ``vehicle.speed_kmh = 0``.
    """
    r, t, v, d, c, w, s = (values[k] for k in ("run", "turnout", "vehicle", "dynamics", "contact", "wear",
                                                "smoothing"))
    speed_kmh = v["speed_kmh"] if v["speed_kmh"] > 0 else design_speed_kmh[t["route"]]
    speed = speed_kmh / 3.6
    return ScenarioSI(
        run=RunConfig(
            tonnage_Mt=float(r["tonnage_Mt"]), train_mass_kg=float(r["train_mass_t"]) * 1e3,
            unit_passes_per_train=float(r["unit_passes_per_train"]), update_step_m=float(r["update_step_mm"]) * 1e-3,
            rate_window=int(r["rate_window"]), update_scheme=str(r["update_scheme"]),
            max_overshoot=float(r["max_overshoot"]), update_control=str(r["update_control"]),
            min_interval_Mt=float(r["min_interval_Mt"]),
            max_interval_Mt=float(r["max_interval_Mt"]), snapshot_every_Mt=float(r["snapshot_every_Mt"]),
            max_updates=int(r["max_updates"]),
        ),
        turnout=TurnoutConfig(
            name=str(t["name"]), route=str(t["route"]), report_sections=tuple(str(x) for x in t["report_sections"]),
            section_spacing_m=float(t["section_spacing_mm"]) * 1e-3, rail=str(t["rail"]),
        ),
        vehicle=VehicleConfig(
            parameters=str(v["parameters"]), wheel=str(v["wheel"]), speed_m_s=speed, model=str(v["model"]),
            traction_scale=float(v["traction_scale"]),
            axle_load_kg=float(v["axle_load_t"]) * 1e3 if v["axle_load_t"] > 0 else None,
        ),
        dynamics=DynamicsConfig(
            model=str(d["model"]), creep_law=str(d["creep_law"]),
            time_step_s=float(d["time_step_s"] or auto_time_step(speed)),
            lateral_spread_m=float(d["lateral_spread_mm"]) * 1e-3, irregularity=str(d["irregularity"]),
            realisations=int(d["realisations"]), seed=int(d["seed"]),
        ),
        contact=ContactConfig(
            normal=str(c["normal"]), normal_params=_frozen(c["normal_params"]), tangential=str(c["tangential"]),
            tangential_params=_frozen(c["tangential_params"]), mu=float(c["friction"]),
            E_Pa=float(c["E_GPa"]) * 1e9, nu=float(c["nu"]),
        ),
        wear=WearConfig(
            model=str(w["model"]), coefficients=_frozen(w["coefficients"]),
            coefficient_scale=float(w["coefficient_scale"]),
            rail_hardness_Pa=brinell_to_pa(float(w["rail_hardness_HB"])), density_kg_m3=float(w["density_kg_m3"]),
        ),
        smoothing=SmoothingConfig(method=str(s["method"]), params=_frozen(s["params"])),
    )
