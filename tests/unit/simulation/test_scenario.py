"""Scenario files: defaults, validation errors naming the key, round trip through TOML."""

import numpy as np
import pytest

from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.scenario import (
    default_scenario,
    parse_scenario,
    parse_scenario_dict,
    scenario_to_toml,
)


def test_default_is_the_papers_study():
    s = default_scenario()
    assert s["turnout.name"] == "CN18"
    assert s["turnout.route"] == "straight"
    assert s.speed_kmh == 350.0
    assert s["vehicle.model"] == "traction"
    assert s["run.tonnage_Mt"] == 30.0
    assert s["run.update_step_mm"] == 0.05
    # 30 Mt of 850 t passages: the paper's 35,295 passages of a 16-car set
    assert round(s.n_passages) == 35294


def test_diverging_route_takes_its_design_speed():
    assert parse_scenario('[turnout]\nroute = "diverging"\n').speed_kmh == 80.0


@pytest.mark.parametrize(
    "text, field, fragment",
    [
        ("[run]\ntonage_Mt = 3\n", "run.tonage_Mt", "did you mean run.tonnage_Mt"),
        ("[runn]\n", "runn", "did you mean [run]"),
        ("[run]\nupdate_step_mm = -1\n", "run.update_step_mm", ">= 0.001"),
        ("[run]\ntonnage_Mt = 'a lot'\n", "run.tonnage_Mt", "number"),
        ("[turnout]\nroute = 'diverge'\n", "turnout.route", "did you mean 'diverging'"),
        ("[contact]\nfriction = 1.5\n", "contact.friction", "<= 1"),
        ("[dynamics]\nmodel = 'multibdy'\n", "dynamics.model", "unknown passage model 'multibdy'; did you mean 'multibody'"),
        ("[run]\nmax_updates = 2.5\n", "run.max_updates", "whole number"),
        ("not toml [", "<toml>", "TOML"),
    ],
)
def test_bad_fields_name_themselves(text, field, fragment):
    with pytest.raises(ScenarioError) as exc:
        parse_scenario(text, "case.toml")
    assert exc.value.field == field
    assert fragment in str(exc.value)
    assert "case.toml" in str(exc.value)


def test_toml_round_trip_and_overrides():
    s = default_scenario().with_overrides({"vehicle.speed_kmh": 300.0, "run.tonnage_Mt": 5.0})
    again = parse_scenario(scenario_to_toml(s))
    assert again.values == s.values
    with pytest.raises(ScenarioError):
        s.with_overrides({"vehicle.speed": 1.0})


def test_nan_rejected():
    with pytest.raises(ScenarioError, match="finite"):
        parse_scenario_dict({"run": {"tonnage_Mt": float("nan")}})


@pytest.mark.parametrize(
    "text, field, fragment",
    [
        ("[wear]\ncoefficients = {k_ww = 1e-12}\n", "wear.coefficients.k_ww", "did you mean 'k_w'"),
        ("[wear]\ncoefficients = {k_w = -1.0}\n", "wear.coefficients", "k_w"),
        ("[wear]\ncoefficients = 3\n", "wear.coefficients", "table"),
        ("[wear]\nmodel = 'archard'\ncoefficients = {k_w = 1e-12}\n", "wear.coefficients.k_w", "'archard'"),
        ("[smoothing]\nmethod = 'gaussian'\nparams = {sigma = 'wide'}\n", "smoothing.params", "gaussian"),
        ("[contact]\ntangential_params = {bound = {a = 1}}\n", "contact.tangential_params.bound", "number"),
    ],
)
def test_bad_model_parameters_name_themselves(text, field, fragment):
    """A misspelt or invalid model parameter is reported when the scenario is read, naming the key."""
    with pytest.raises(ScenarioError) as exc:
        parse_scenario(text)
    assert exc.value.field == field
    assert fragment in str(exc.value)


def test_model_parameters_reach_the_models_and_round_trip():
    """The parameter tables build the models of a run and survive a TOML round trip."""
    from turnout_wear.simulation.models import Models

    text = ("[wear]\nmodel = 'archard'\ncoefficients = {k3 = 0.002, v_high = 0.9}\n"
            "[smoothing]\nmethod = 'gaussian'\nparams = {sigma = 3.0}\n"
            "[contact]\ntangential_params = {bound = 'elliptic'}\n")
    s = parse_scenario(text)
    m = Models.from_scenario(s)
    assert (m.wear.k3, m.wear.v_high, m.wear.k1) == (0.002, 0.9, 350e-4)  # k1 keeps its cited default
    assert m.smoothing_params == {"sigma": 3.0}
    assert m.tangential.bound == "elliptic"
    again = parse_scenario(scenario_to_toml(s))
    assert again.values == s.values


def test_wear_coefficient_from_the_scenario_scales_the_wear_work_depth():
    """Wear work: depth = k_w |tau . s| dx per cell, so a scenario's k_w scales the depth exactly."""
    import numpy as np

    from turnout_wear.simulation.models import Models
    from turnout_wear.wear.base import CellState

    # one sliding cell: traction 2e8 Pa along a slip of 0.01, so |tau . s| = 2e6 J/m^3, over 0.1 mm
    cells = CellState(p=np.array([1e9]), tau=np.array([2e8]), slip=np.array([0.01]),
                      friction_per_length=np.array([2e8 * 0.01]), dx=np.array([1e-4]), V=50.0)
    base = Models.from_scenario(default_scenario())
    mine = Models.from_scenario(parse_scenario("[wear]\ncoefficients = {k_w = 2e-12}\n"))
    d0 = base.wear.depth_increment(cells, base.material)
    d1 = mine.wear.depth_increment(cells, mine.material)
    assert d1[0] == pytest.approx(2e-12 * 2e8 * 0.01 * 1e-4, rel=1e-12)
    assert d1[0] / d0[0] == pytest.approx(2e-12 / base.wear.k_w, rel=1e-12)


def test_frictionless_contact_with_a_wear_model_names_both_keys():
    """A frictionless contact does no frictional work: the combination is refused when read."""
    with pytest.raises(ScenarioError) as exc:
        parse_scenario('[contact]\ntangential = "none"\n[wear]\nmodel = "archard"\n')
    assert exc.value.field == "contact.tangential" and "wear.model" in str(exc.value)
    sc = parse_scenario('[contact]\ntangential = "none"\n[wear]\nmodel = "none"\n')
    assert sc["contact.tangential"] == "none"


def test_passage_count_is_the_papers():
    """Paper ('Validation'): 30 Mt = 35,295 passages of the 16-car set, simulated as 141,180
    iterations ('Simulation program'), i.e. four unit passes per passage. Mass scaling instead
    (key 0) is the ratio of the train mass to the unit's; the paper's count is 12.9 % more."""
    from turnout_wear.simulation.models import unit_passes_per_train
    from turnout_wear.vehicle.params import load_train

    sc = default_scenario()
    unit = load_train(sc["vehicle.parameters"]).mass
    assert abs(sc.n_passages - 35295) < 1.0
    k = unit_passes_per_train(sc, unit)
    assert k == 4.0
    assert sc.n_passages * k == pytest.approx(141180, rel=1e-4)
    by_mass = unit_passes_per_train(sc.with_overrides({"run.unit_passes_per_train": 0.0}), unit)
    assert by_mass == pytest.approx(850e3 / unit)
    assert k / by_mass - 1 == pytest.approx(0.129, abs=0.005)


@pytest.mark.parametrize("text, field, fragment", [
    ("[run]\nsnapshot_every_Mt = 1e-4\ntonnage_Mt = 0.2\n", "run.snapshot_every_Mt", "at most 1000"),
    ("[run]\nupdate_step_mm = 1e-9\n", "run.update_step_mm", ">= 0.001"),
    ("[run]\ntonnage_Mt = 1e6\n", "run.tonnage_Mt", "<= 1000"),
    ("[vehicle]\nspeed_kmh = 1e6\n", "vehicle.speed_kmh", "<= 500"),
    ("[vehicle]\naxle_load_t = 1e6\n", "vehicle.axle_load_t", "<= 40"),
    ("[dynamics]\ntime_step_s = 1e-12\n", "dynamics.time_step_s", "use 1e-6 to 1e-3 s"),
    ("[dynamics]\ntime_step_s = 1\n", "dynamics.time_step_s", "<= 0.001"),
    ("[dynamics]\nlateral_spread_mm = 1e6\n", "dynamics.lateral_spread_mm", "<= 10"),
    ("[contact]\nE_GPa = 1e-9\n", "contact.E_GPa", ">= 100"),
    ("[contact]\nnu = 0.5\n", "contact.nu", "<= 0.35"),
    ("[wear]\ncoefficient_scale = 1e6\n", "wear.coefficient_scale", "<= 1000"),
])
def test_unbounded_or_impossible_values_are_refused_with_the_bound(text, field, fragment):
    with pytest.raises(ScenarioError) as exc:
        parse_scenario(text, "case.toml")
    assert exc.value.field == field and fragment in str(exc.value)


def test_a_measured_wheel_file_is_read_and_a_bad_one_names_file_and_line(tmp_path):
    """``[vehicle] wheel`` takes a profile file (relative to the scenario); the run's wheelset uses it.
    A malformed file is a ProfileFormatError naming the file and the line, when the scenario is read."""
    from turnout_wear.errors import ProfileFormatError
    from turnout_wear.profiles import builtin_profile, write_profile
    from turnout_wear.simulation.scenario import load_wheel

    lma = builtin_profile("S1002")
    write_profile(lma, tmp_path / "measured.whl")
    sc_path = tmp_path / "s.toml"
    sc_path.write_text('[vehicle]\nwheel = "measured.whl"\n')
    from turnout_wear.simulation.scenario import load_scenario

    sc = load_scenario(sc_path)
    w = load_wheel(sc)
    assert w.kind == "wheel" and np.allclose(w.z, lma.z, atol=1e-9)
    bad = tmp_path / "bad.whl"
    bad.write_text("XYPoints=3\nColumnDef=X,Y\n\n1.0, 2.0\n1.5, oops\n")
    sc_path.write_text('[vehicle]\nwheel = "bad.whl"\n')
    with pytest.raises(ProfileFormatError) as exc:
        load_scenario(sc_path)
    assert "bad.whl" in str(exc.value) and "5" in str(exc.value)
    with pytest.raises(ScenarioError, match="rail profile, not a wheel"):
        parse_scenario('[vehicle]\nwheel = "CHN60"\n')
    with pytest.raises(ScenarioError, match="neither a built-in"):
        parse_scenario('[vehicle]\nwheel = "no/such.whl"\n')


def test_scenario_encodings_and_unknown_turnout_or_vehicle(tmp_path):
    """UTF-8 with or without a byte-order mark and UTF-16 with one are read; other bytes are a typed
    error naming the file; an unknown turnout or vehicle set is refused when the scenario is read."""
    from turnout_wear.simulation.scenario import load_scenario

    text = '[contact]\nfriction = 0.3\n'
    for name, data in (("u8.toml", text.encode()), ("bom.toml", b"\xef\xbb\xbf" + text.encode()),
                       ("u16.toml", text.encode("utf-16"))):
        (tmp_path / name).write_bytes(data)
        assert load_scenario(tmp_path / name)["contact.friction"] == 0.3
    (tmp_path / "latin.toml").write_bytes('[turnout]\nname = "Weiche-\xe4"\n'.encode("latin-1"))
    with pytest.raises(ScenarioError, match="not UTF-8") as exc:
        load_scenario(tmp_path / "latin.toml")
    assert "latin.toml" in str(exc.value)
    with pytest.raises(ScenarioError, match="turnout.name.*did you mean 'CN18'"):
        parse_scenario('[turnout]\nname = "CN-18"\n')
    with pytest.raises(ScenarioError, match="vehicle.parameters"):
        parse_scenario('[vehicle]\nparameters = "crh999"\n')


def test_heun_update_scheme_doubles_the_estimated_passages_and_unknown_schemes_are_refused():
    from turnout_wear.simulation.scenario import estimate_work

    euler = default_scenario()
    heun = euler.with_overrides({"run.update_scheme": "heun"})
    e, h = estimate_work(euler.values), estimate_work(heun.values)
    assert h.updates == e.updates and h.passages == 2 * e.passages and h.steps == pytest.approx(2 * e.steps)
    with pytest.raises(ScenarioError, match="update_scheme"):
        euler.with_overrides({"run.update_scheme": "rk4"})


def test_max_overshoot_reaches_the_loop_settings_and_is_bounded():
    sc = default_scenario().with_overrides({"run.max_overshoot": 1.0})
    assert sc.si.run.max_overshoot == 1.0
    assert default_scenario().si.run.max_overshoot == 2.0
    for bad in (0.5, 11.0):
        with pytest.raises(ScenarioError, match="run.max_overshoot"):
            default_scenario().with_overrides({"run.max_overshoot": bad})


def test_update_control_substep_reaches_the_loop_and_needs_euler():
    sc = default_scenario().with_overrides({"run.update_control": "substep"})
    assert sc.si.run.update_control == "substep" and default_scenario().si.run.update_control == "cut"
    with pytest.raises(ScenarioError, match="run.update_control"):
        default_scenario().with_overrides({"run.update_control": "substep", "run.update_scheme": "heun"})
    with pytest.raises(ScenarioError, match="run.update_control"):
        default_scenario().with_overrides({"run.update_control": "split"})


def test_run_scenario_hands_the_update_control_keys_to_the_loop(tmp_path, monkeypatch):
    from turnout_wear.simulation import _analytic, api

    seen = {}
    real = api.run_loop

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(api, "run_loop", spy)
    sc = default_scenario().with_overrides({"run.tonnage_Mt": 1.0, "run.max_overshoot": 1.5,
                                            "run.update_control": "substep"})
    api.run_scenario(sc, tmp_path / "run", engine_factory=_analytic.build_run)
    assert seen["max_overshoot"] == 1.5 and seen["update_control"] == "substep"
