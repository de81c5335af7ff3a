"""The models of a run, parsed from the scenario once, and what the run directory records of them.

* :class:`Models`: the contact, wear and smoothing models and the material constants;
* :func:`passage_parameters`, :func:`passage_config`: the passage model's parameters and what its
  passages share (:class:`~turnout_wear.dynamics.passages.PassageConfig`), in SI units;
* :func:`unit_passes_per_train`: the factor from the simulated unit's wear to a train passage;
* :func:`run_metadata` and :func:`run_references`: the model names, notes and literature of
  ``summary.json``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from turnout_wear.conventions import G_ACC
from turnout_wear.dynamics.contact_law import DYNAMICS_CREEP_LAWS
from turnout_wear.dynamics.irregularity import REFERENCES as IRREGULARITY_REFERENCES
from turnout_wear.dynamics.irregularity import SPECTRA
from turnout_wear.dynamics.passages import PASSAGE_MODELS, PassageConfig
from turnout_wear.simulation.scenario import Scenario, build_model, model_parameter_keys
from turnout_wear.smoothing import SMOOTHERS
from turnout_wear.wear import Material

#: Parameter of a passage model -> the scenario key it is read from (its value in SI units is the
#: field of the same name of ``Scenario.si.dynamics``, :mod:`turnout_wear.simulation.config`).
PASSAGE_KEYS = {
    "lateral_spread_m": "dynamics.lateral_spread_mm",
    "irregularity": "dynamics.irregularity",
    "realisations": "dynamics.realisations",
    "seed": "dynamics.seed",
    "creep_law": "dynamics.creep_law",
    "time_step_s": "dynamics.time_step_s",
}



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

        return cls(
            normal=build_model(sc, "contact.normal", "contact.normal_params"),
            tangential=build_model(sc, "contact.tangential", "contact.tangential_params"),
            wear=build_model(sc, "wear.model", "wear.coefficients"),
            smoothing=sc.si.smoothing.method,
            smoothing_params=dict(sc.si.smoothing.params),
            mu=sc.si.contact.mu,
            E=sc.si.contact.E_Pa,
            nu=sc.si.contact.nu,
            material=Material(hardness=sc.si.wear.rail_hardness_Pa, density=sc.si.wear.density_kg_m3),
            scale=sc.si.wear.coefficient_scale,
        )

    def references(self) -> dict:
        """Literature references of the contact, wear and smoothing models, by family (``summary.json``);
        every registered model has at least one (:mod:`turnout_wear.registry`)."""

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
    k = scenario.si.run.unit_passes_per_train
    return k if k > 0 else scenario.si.run.train_mass_kg / unit_mass


def passage_parameters(scenario: Scenario) -> dict:
    """The parameters of the scenario's passage model (``dynamics.model``), in its SI units, from the
    scenario keys of :data:`PASSAGE_KEYS`."""
    dyn = scenario.si.dynamics
    fields = PASSAGE_MODELS.parameters(dyn.model)
    return {p: getattr(dyn, p) for p in PASSAGE_KEYS if p in fields}


def passage_config(scenario: Scenario, turnout, train, rail_offset_m: float) -> PassageConfig:
    """What every passage of the run shares (SI units), from the scenario, the turnout and the train."""
    si = scenario.si
    axle_load = si.vehicle.axle_load_kg if si.vehicle.axle_load_kg is not None else train.vehicle.axle_load
    route, lay = si.turnout.route, turnout.layout
    s = np.arange(lay.route_start, lay.route_end + 0.25, 0.25)  # curvature knots every 0.25 m
    return PassageConfig(
        route=route, speed_kmh=scenario.speed_kmh, longitudinal=si.vehicle.model,
        wheel_load_N=axle_load * G_ACC / 2.0, friction=si.contact.mu,
        E_Pa=si.contact.E_Pa, nu=si.contact.nu, rail_offset_m=rail_offset_m,
        route_start_m=lay.route_start, route_end_m=lay.route_end,
        curvature_knots=(s, np.asarray(turnout.curvature(s, route), float)))


def run_metadata(scenario: Scenario, turnout, train, wheel, n_sections: int, n_positions: int,
                 mass_factor: float) -> tuple[dict, list[str]]:
    """``(model names, notes)`` of a run, for ``summary.json`` and the report."""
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
        f"{n_sections} worn sections ({n_positions} positions x 2 sides) at {scenario['turnout.section_spacing_mm']:g} mm"
        " in the switch panel and the frog",
        f"wear of the simulated {train.n_cars}-car unit ({train.mass / 1e3:.1f} t) counted "
        f"{mass_factor:.3f} times per passage of the {scenario['run.train_mass_t']:g} t train "
        f"({scenario.n_passages:,.0f} passages, {scenario.n_passages * mass_factor:,.0f} unit passes)",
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
    return model_names, notes


def run_references(scenario: Scenario, models: Models) -> dict:
    """Literature of every model of the run, by family: contact, wear and smoothing models, the passage
    model, and for multibody passages the creep law of the dynamics and the irregularity spectrum (a
    quasi-static passage runs no dynamics)."""

    refs = models.references()
    refs["passage"] = PASSAGE_MODELS.references(scenario["dynamics.model"])
    if scenario["dynamics.model"] == "multibody":
        refs["dynamics_creep_law"] = DYNAMICS_CREEP_LAWS.references(scenario["dynamics.creep_law"])
        if scenario["dynamics.irregularity"] in SPECTRA:
            refs["irregularity"] = list(IRREGULARITY_REFERENCES)
    return refs
