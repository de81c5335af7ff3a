"""The one contract of the registered models (:mod:`turnout_wear.registry`), for every family.

Three parts:

* every member of every registry keeps the contract: its ``name`` is the registered one and a class
  constant, it cites literature, its parameters are typed fields with defaults, it builds with them and
  has the family's interface;
* the contract is enforced: a test-local registry refuses toy classes that break it, naming the class
  and what is missing, and :meth:`Registry.build` rejects unknown or ill-typed parameters;
* discovery: every model class defined in a family's source modules is registered, and registration
  does not depend on what else was imported (a fresh interpreter, and a new model package written to a
  temporary directory: one file is one model).
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from typing import ClassVar

import pytest

from turnout_wear.contact.normal import NORMAL_MODELS
from turnout_wear.contact.tangential import TANGENTIAL_MODELS
from turnout_wear.dynamics.contact_law import DYNAMICS_CREEP_LAWS
from turnout_wear.dynamics.passages import PASSAGE_MODELS
from turnout_wear.errors import ScenarioError
from turnout_wear.registry import Registry
from turnout_wear.simulation.scenario import SCHEMA, model_parameter_keys
from turnout_wear.smoothing import SMOOTHERS
from turnout_wear.wear import WEAR_MODELS

REGISTRIES = {
    "normal": NORMAL_MODELS,
    "tangential": TANGENTIAL_MODELS,
    "wear": WEAR_MODELS,
    "smoothing": SMOOTHERS,
    "dynamics_creep_law": DYNAMICS_CREEP_LAWS,
    "passage": PASSAGE_MODELS,
}
MEMBERS = [(family, name) for family, reg in REGISTRIES.items() for name in reg.names()]


# ------------------------------------------------------------------------------ every registered model
@pytest.mark.parametrize("family, name", MEMBERS)
def test_every_model_keeps_the_contract(family, name):
    reg = REGISTRIES[family]
    cls = reg.get(name)
    assert cls.name == name
    fields = {f.name for f in dataclasses.fields(cls)}
    assert "name" not in fields and "references" not in fields  # class constants, not parameters
    assert cls.references and all(isinstance(r, str) and len(r) > 20 for r in cls.references)
    assert all(hasattr(cls, attr) for attr in reg.requires)
    model = reg.build(name)  # the published defaults
    assert model == cls() and model.name == name


@pytest.mark.parametrize("family, name", MEMBERS)
def test_every_parameter_is_typed_and_echoed_by_build(family, name):
    """Each parameter can be given its own default back through build (the scenario's route)."""
    reg = REGISTRIES[family]
    params = {p: f.default for p, f in reg.parameters(name).items() if f.default is not None}
    assert reg.build(name, params) == reg.get(name)()


def test_the_registries_know_their_scenario_keys():
    """Each model key of the schema names its registry's field, each parameter table its params_field."""
    from turnout_wear.simulation.scenario import _registry

    for params_key, model_key, registry in model_parameter_keys():
        reg = _registry(registry)
        assert (reg.field, reg.params_field) == (model_key, params_key)
        section, _, key = model_key.partition(".")
        assert SCHEMA[section][key].default in reg
    assert DYNAMICS_CREEP_LAWS.field == "dynamics.creep_law"
    # the passage models' parameters come from several dynamics keys (simulation.models.PASSAGE_KEYS)
    assert PASSAGE_MODELS.field == "dynamics.model" and SCHEMA["dynamics"]["model"].registry == "passage"
    assert SCHEMA["dynamics"]["model"].default in PASSAGE_MODELS
    from turnout_wear.simulation.models import PASSAGE_KEYS

    for name in PASSAGE_MODELS:
        for p in PASSAGE_MODELS.parameters(name):
            key = PASSAGE_KEYS[p]
            assert key.partition(".")[2] in SCHEMA[key.partition(".")[0]], (name, p)


def test_creep_law_codes_are_distinct_class_constants():
    codes = {name: DYNAMICS_CREEP_LAWS.get(name).code for name in DYNAMICS_CREEP_LAWS}
    assert sorted(codes.values()) == list(range(len(codes)))
    assert codes == {"kalker_linear": 0, "shen_hedrick_elkins": 1, "polach": 2}  # the kernel's branches


# ------------------------------------------------------------------------------ the contract, enforced
def _toy_registry() -> Registry:
    return Registry(
        "toy model", field="toy.model", params_field="toy.params", requires=("apply",), unique=("code",)
    )


#: An override of :func:`_toy` that removes the attribute.
DROP = object()


def _toy(**overrides):
    """A toy model class that keeps the contract, with ``overrides`` of its class namespace."""
    ns = {
        "__annotations__": {"gain": "float", "window": "int", "mode": "str", "name": "ClassVar[str]"},
        "gain": 1.0,
        "window": 3,
        "mode": "a",
        "name": "toy",
        "references": ("Someone A. (2000) A toy model of something. J. Toys 1, 1-2.",),
        "code": 0,
        "apply": lambda self, v: v,
        "ClassVar": ClassVar,
    }
    ns.update(overrides)
    ns = {k: v for k, v in ns.items() if v is not DROP}
    return dataclass(frozen=True)(type("Toy", (), ns))


def test_a_model_keeping_the_contract_registers_and_builds():
    reg = _toy_registry()
    cls = reg.register("toy")(_toy())
    assert reg.names() == ["toy"] and reg.build("toy", {"gain": 2, "window": 5.0}).gain == 2
    assert reg.references("toy") == list(cls.references)
    assert list(reg.parameters("toy")) == ["gain", "window", "mode"]


@pytest.mark.parametrize(
    "overrides, error, fragment",
    [
        ({"name": "other"}, ValueError, "registered as 'toy' but its name is 'other'"),
        ({"name": None}, TypeError, "no class-level name"),
        ({"references": ()}, ValueError, "cites no literature"),
        ({"references": ("",)}, ValueError, "cites no literature"),
        ({"references": "Archard 1953"}, TypeError, "has no references"),
        ({"references": None}, TypeError, "has no references"),
    ],
)
def test_contract_violations_are_named(overrides, error, fragment):
    reg = _toy_registry()
    with pytest.raises(error) as exc:
        reg.register("toy")(_toy(**overrides))
    assert fragment in str(exc.value) and "Toy" in str(exc.value)


def test_structural_violations_are_type_errors_naming_the_class():
    reg = _toy_registry()

    @dataclass  # not frozen
    class Mutable:
        name: ClassVar[str] = "toy"
        references: ClassVar[tuple[str, ...]] = ("Someone A. (2000) A toy model. J. Toys 1, 1-2.",)
        code: ClassVar[int] = 0

        def apply(self, v):
            return v

    class Plain:  # not a dataclass
        name = "toy"

    @dataclass(frozen=True)
    class NameIsAParameter:
        name: str = "toy"
        references: ClassVar[tuple[str, ...]] = ("Someone A. (2000) A toy model. J. Toys 1, 1-2.",)
        code: ClassVar[int] = 0

        def apply(self, v):
            return v

    @dataclass(frozen=True)
    class NoDefault:
        gain: float
        name: ClassVar[str] = "toy"
        references: ClassVar[tuple[str, ...]] = ("Someone A. (2000) A toy model. J. Toys 1, 1-2.",)
        code: ClassVar[int] = 0

        def apply(self, v):
            return v

    cases = [
        (Mutable, "must be a frozen dataclass"),
        (Plain, "must be a frozen dataclass"),
        (NameIsAParameter, "'name' must be a class-level ClassVar, not a parameter"),
        (NoDefault, "parameter 'gain' has no default"),
        (_toy(apply=DROP), "lacks apply (the interface of a toy model)"),
        (
            _toy(__annotations__={"gain": "NoSuchType", "name": "ClassVar[str]"}),
            "annotations do not evaluate",
        ),
    ]
    for cls, fragment in cases:
        with pytest.raises(TypeError) as exc:
            reg.register("toy")(cls)
        assert fragment in str(exc.value) and cls.__qualname__ in str(exc.value), str(exc.value)
    with pytest.raises(TypeError, match="not a class"):
        reg.register("toy")(lambda: None)
    assert len(reg) == 0


def test_twice_and_a_repeated_unique_attribute_are_refused():
    reg = _toy_registry()
    reg.register("toy")(_toy())
    with pytest.raises(ValueError, match="registered twice"):
        reg.register("toy")(_toy())
    with pytest.raises(ValueError, match="code = 0 is already 'toy'"):
        reg.register("toy2")(_toy(name="toy2"))
    reg.register("toy3")(_toy(name="toy3", code=1))
    assert reg.names() == ["toy", "toy3"]


@pytest.mark.parametrize(
    "params, field, fragment",
    [
        (
            {"gian": 2.0},
            "toy.params.gian",
            "'toy' has no parameter 'gian'; did you mean 'gain'? (valid: gain, window, mode)",
        ),
        ({"gain": "big"}, "toy.params", "'toy': gain must be a finite number, got 'big'"),
        ({"gain": float("nan")}, "toy.params", "gain must be a finite number"),
        ({"gain": 10**400}, "toy.params", "gain must be a finite number"),
        ({"gain": True}, "toy.params", "gain must be a finite number"),
        ({"window": 2.5}, "toy.params", "window must be a whole number"),
        ({"mode": 1}, "toy.params", "mode must be a string"),
    ],
)
def test_build_names_the_scenario_key_of_a_bad_parameter(params, field, fragment):
    reg = _toy_registry()
    reg.register("toy")(_toy())
    with pytest.raises(ScenarioError) as exc:
        reg.build("toy", params)
    assert exc.value.field == field and fragment in exc.value.message
    with pytest.raises(ScenarioError) as exc:
        reg.build("toy", params, field="x.y")
    assert exc.value.field.startswith("x.y")
    with pytest.raises(ScenarioError, match=r"toy\.model: unknown toy model 'tyo'; did you mean 'toy'"):
        reg.build("tyo")


def test_build_turns_a_value_the_model_rejects_into_a_scenario_error():
    def check(self):
        if self.gain < 0:
            raise ValueError(f"gain must be >= 0, got {self.gain!r}")

    reg = _toy_registry()
    reg.register("toy")(_toy(__post_init__=check))
    with pytest.raises(ScenarioError) as exc:
        reg.build("toy", {"gain": -1.0})
    assert exc.value.field == "toy.params" and exc.value.message == "'toy': gain must be >= 0, got -1.0"


# ------------------------------------------------------------------------------ discovery
def _defined_models(reg: Registry) -> dict[str, type]:
    """Classes defined in the modules ``reg`` discovers that look like models of the family."""
    import importlib

    found = {}
    for modname in reg.discover():
        mod = importlib.import_module(modname)
        for obj in vars(mod).values():
            if (
                isinstance(obj, type)
                and obj.__module__ == modname
                and isinstance(getattr(obj, "name", None), str)
                and obj.name
                and hasattr(obj, "references")
                and all(hasattr(obj, a) for a in reg.requires)
            ):
                found[obj.name] = obj
    return found


@pytest.mark.parametrize("family", REGISTRIES)
def test_discovery_registers_every_model_class_of_the_family(family):
    """The registry holds exactly the model classes its source modules define."""
    reg = REGISTRIES[family]
    assert {n: reg.get(n) for n in reg} == _defined_models(reg)


def test_a_fresh_interpreter_registers_every_model_by_importing_the_stage_packages():
    """Registration does not depend on what the tests imported before: each stage package alone."""
    code = textwrap.dedent("""
        import json
        from turnout_wear.contact.normal import NORMAL_MODELS
        from turnout_wear.contact.tangential import TANGENTIAL_MODELS
        from turnout_wear.wear import WEAR_MODELS
        from turnout_wear.smoothing import SMOOTHERS
        print(json.dumps([r.names() for r in (NORMAL_MODELS, TANGENTIAL_MODELS, WEAR_MODELS, SMOOTHERS)]))
    """)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    expected = [REGISTRIES[f].names() for f in ("normal", "tangential", "wear", "smoothing")]
    assert json.loads(out.stdout) == expected


def test_one_new_module_is_one_new_model(tmp_path, monkeypatch):
    """A family package whose __init__ discovers: dropping a module into it registers its model."""
    pkg = tmp_path / "toyfamily"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(
        textwrap.dedent("""
        from turnout_wear.registry import Registry

        TOYS = Registry("toy model", requires=("apply",), sources=(__name__,))
        TOYS.discover()
    """)
    )
    (pkg / "_private.py").write_text("raise ImportError('private modules are not imported')\n")
    (pkg / "doubling.py").write_text(
        textwrap.dedent("""
        from dataclasses import dataclass
        from typing import ClassVar

        from toyfamily import TOYS


        @TOYS.register("doubling")
        @dataclass(frozen=True)
        class Doubling:
            factor: float = 2.0

            name: ClassVar[str] = "doubling"
            references: ClassVar[tuple[str, ...]] = ("Someone A. (2000) On doubling. J. Toys 1, 1-2.",)

            def apply(self, v):
                return self.factor * v
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import toyfamily

    try:
        assert toyfamily.TOYS.names() == ["doubling"]
        assert toyfamily.TOYS.build("doubling", {"factor": 3}).apply(2.0) == 6.0
    finally:
        for mod in [m for m in sys.modules if m == "toyfamily" or m.startswith("toyfamily.")]:
            del sys.modules[mod]
