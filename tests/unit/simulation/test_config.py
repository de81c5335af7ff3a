"""``Scenario.si``: the scenario parsed once into frozen, typed configurations in SI units."""

from __future__ import annotations

import dataclasses
import pickle

import pytest

from turnout_wear.dynamics.time_step import auto_time_step
from turnout_wear.simulation.config import ScenarioSI
from turnout_wear.simulation.scenario import SCHEMA, default_scenario


def test_every_scenario_key_has_one_field_in_its_section():
    si = default_scenario().si
    for section, keys in SCHEMA.items():
        fields = dataclasses.fields(getattr(si, section))
        assert len(fields) == len(keys), section
    assert {f.name for f in dataclasses.fields(ScenarioSI)} == set(SCHEMA)


def test_units_are_converted_to_si():
    sc = default_scenario().with_overrides({
        "run.train_mass_t": 850.0, "run.update_step_mm": 0.05, "turnout.section_spacing_mm": 500.0,
        "vehicle.speed_kmh": 0.0, "vehicle.axle_load_t": 17.0, "dynamics.lateral_spread_mm": 2.0,
        "contact.E_GPa": 206.0, "wear.rail_hardness_HB": 300.0,
    })
    si = sc.si
    assert si.run.train_mass_kg == pytest.approx(850e3, rel=1e-15)
    assert si.run.update_step_m == pytest.approx(5e-5, rel=1e-15)
    assert si.turnout.section_spacing_m == pytest.approx(0.5, rel=1e-15)
    assert si.vehicle.speed_m_s == pytest.approx(350.0 / 3.6, rel=1e-15)  # the straight route's design speed
    assert si.vehicle.axle_load_kg == pytest.approx(17e3, rel=1e-15)
    assert si.dynamics.lateral_spread_m == pytest.approx(2e-3, rel=1e-15)
    assert si.contact.E_Pa == pytest.approx(206e9, rel=1e-15)
    # Brinell hardness is a pressure in kgf/mm^2: 300 HB = 300 * 9.80665 N / 1e-6 m^2
    assert si.wear.rail_hardness_Pa == pytest.approx(300 * 9.80665e6, rel=1e-12)
    # 30 Mt of 850 t trains: 35,294.1 passages (the paper's 35,295)
    assert si.run.n_passages == pytest.approx(30e6 / 850.0, rel=1e-15)


def test_automatic_values_are_resolved():
    div = default_scenario().with_overrides({"turnout.route": "diverging"}).si
    assert div.vehicle.speed_m_s == pytest.approx(80.0 / 3.6, rel=1e-15)
    assert div.dynamics.time_step_s == auto_time_step(80.0 / 3.6)
    given = default_scenario().with_overrides({"dynamics.time_step_s": 1e-4}).si
    assert given.dynamics.time_step_s == 1e-4
    assert default_scenario().si.vehicle.axle_load_kg is None  # 0 keeps the parameter set's


def test_configs_are_frozen_read_only_and_picklable():
    sc = default_scenario().with_overrides({"contact.normal_params": {"extent": "virtual"}})
    si = sc.si
    assert sc.si is si  # parsed once
    with pytest.raises(dataclasses.FrozenInstanceError):
        si.run.tonnage_Mt = 1.0
    with pytest.raises(TypeError):
        si.contact.normal_params["extent"] = "elastic"
    assert dict(si.contact.normal_params) == {"extent": "virtual"}
    assert pickle.loads(pickle.dumps(si)) == si
    # the scenario's own table is a copy: changing it later does not reach the configuration
    sc.values["contact"]["normal_params"]["extent"] = "elastic"
    assert si.contact.normal_params["extent"] == "virtual"
