"""Registries of named models, and the one contract every model implements.

Models of one family (normal contact, tangential contact, wear, smoothing, the creep law of the
dynamics) share one interface and are chosen by name in the scenario file. Each family has one
:class:`Registry`; a model registers itself with a decorator and is built from its name and a table of
parameters::

    WEAR_MODELS = Registry("wear model", field="wear.model", params_field="wear.coefficients",
                           requires=("depth_increment",), sources=("turnout_wear.wear",))

    @WEAR_MODELS.register("archard")
    @dataclass(frozen=True)
    class Archard:
        k1: float = 3.5e-2

        name: ClassVar[str] = "archard"
        references: ClassVar[tuple[str, ...]] = ("Archard J.F. (1953) Contact and rubbing of flat surfaces. ...",)

        def depth_increment(self, cells, material): ...

    model = WEAR_MODELS.build("archard", {"k1": 2e-2})

The contract of a model (:class:`Model`), checked by :meth:`Registry.register` when its module is
imported, so that a model that breaks it fails at once, naming the class and what it lacks:

1. **A frozen dataclass** (``@dataclass(frozen=True)``): one instance is built per run and shared by the
   passages and the forked workers, so it must not change.
2. **``name``**: a class-level string (``ClassVar[str]``, not a parameter) equal to the name it is
   registered under; results record it.
3. **``references``**: a class-level, non-empty tuple of non-empty strings citing the literature of what
   the model implements (``summary.json`` lists them for every run). A model that switches a stage off
   cites what it stands in for.
4. **Parameters are the dataclass fields**, each annotated with its type (``float``, ``int``, ``str``,
   ``bool``, or a union of them) and with a default (the published value: ``build(name)`` runs with no
   parameters). Constants of the class are ``ClassVar``, not fields. ``__post_init__`` checks the
   values and raises ``ValueError`` naming the parameter; :meth:`Registry.build` has already rejected
   unknown names, values of the wrong type and non-finite numbers.
5. **The family's interface**: the attributes named in the registry's ``requires`` (normal contact:
   ``solve``; tangential contact: ``solve``, ``saturates``, ``linear_limit``; wear:
   ``depth_increment``; smoothing: ``apply``; creep law of the dynamics: ``code``, the kernel's branch),
   with the signatures the family's base module documents. Attributes named in ``unique`` (the creep
   laws' ``code``) differ between the members.
6. **One file**: a model is one module in a package of the registry's ``sources``. The package's
   ``__init__`` calls :meth:`Registry.discover`, which imports every public module of it, and the
   decorator registers the model; nothing else is edited. The family's contract tests
   (``tests/unit/test_model_contract.py``) then run on it.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import importlib
import math
import numbers
import pkgutil
import types
import typing
from collections.abc import Callable, Iterator, Mapping
from typing import Any, ClassVar, Protocol, TypeVar

from turnout_wear.errors import ScenarioError

T = TypeVar("T")


class Model(Protocol):
    """What every registered model has (see the module docstring for the whole contract)."""

    #: The name it is registered and chosen under.
    name: ClassVar[str]
    #: Its literature, one citation per entry.
    references: ClassVar[tuple[str, ...]]


class Registry:
    """Name -> model class of one family, with the contract checked at registration.

    Parameters
    ----------
    kind : str
        Human name of the family, used in error messages ("wear model").
    field : str, optional
        Scenario key the names are given in (``"wear.model"``): the :class:`ScenarioError` field of an
        unknown name. Default ``kind`` with underscores.
    params_field : str, optional
        Scenario key of the model's parameter table (``"wear.coefficients"``): the field of a bad
        parameter in :meth:`build`. Default ``field + "_params"``.
    requires : tuple of str
        Attributes every member must have (its interface: methods and class-level flags).
    unique : tuple of str
        Class attributes whose values must differ between the members.
    sources : tuple of str
        Dotted names of the packages (every public module of them) and modules the members live in;
        :meth:`discover` imports them.
    """

    def __init__(
        self,
        kind: str,
        field: str | None = None,
        *,
        params_field: str | None = None,
        requires: tuple[str, ...] = (),
        unique: tuple[str, ...] = (),
        sources: tuple[str, ...] = (),
    ):
        self.kind = kind
        self.field = field or kind.replace(" ", "_")
        self.params_field = params_field or f"{self.field}_params"
        self.requires = tuple(requires)
        self.unique = tuple(unique)
        self.sources = tuple(sources)
        self._items: dict[str, Any] = {}

    # ---------------------------------------------------------------------------------- registration
    def register(self, name: str) -> Callable[[T], T]:
        """Decorator registering a model class under ``name``, after checking the contract.

        Raises
        ------
        TypeError
            The class is not a frozen dataclass, lacks ``name``, ``references`` or an attribute of
            ``requires``, or has a parameter without a type annotation or a default.
        ValueError
            ``name`` differs from the registered name, ``references`` is empty, the name is registered
            twice, or a ``unique`` attribute repeats another member's.
        """

        def deco(obj: T) -> T:
            if name in self._items:
                raise ValueError(f"{self.kind} {name!r} registered twice")
            check_contract(obj, name, self.kind, self.requires)
            for attr in self.unique:
                clash = [n for n, c in self._items.items() if getattr(c, attr) == getattr(obj, attr)]
                if clash:
                    raise ValueError(
                        f"{self.kind} {name!r} ({_qualname(obj)}): {attr} = {getattr(obj, attr)!r} is "
                        f"already {clash[0]!r}'s"
                    )
            self._items[name] = obj
            return obj

        return deco

    def discover(self) -> list[str]:
        """Import every module of :attr:`sources` (the public modules of a package), registering the
        models they define; returns the names of the modules imported.

        Called by the ``__init__`` of a family's package, so that adding a model is adding one module.
        A module already being imported (the caller itself, or a module whose import led here) is taken
        as it is: it registers its models when it finishes.
        """
        names = []
        for source in self.sources:
            mod = importlib.import_module(source)
            names.append(source)
            for info in pkgutil.iter_modules(getattr(mod, "__path__", [])):
                if not info.name.startswith("_"):
                    names.append(f"{source}.{info.name}")
                    importlib.import_module(names[-1])
        return names

    # ---------------------------------------------------------------------------------- lookup
    def get(self, name: str) -> Any:
        """Return the class registered under ``name``.

        Raises
        ------
        ScenarioError
            If the name is unknown (field :attr:`field`); the message lists the nearest valid name.
        """
        try:
            return self._items[name]
        except (KeyError, TypeError):
            valid = list(self._items)
            raise ScenarioError(
                self.field,
                f"unknown {self.kind} {name!r}{_hint(name, valid)} (valid: {', '.join(sorted(valid))})",
            ) from None

    def references(self, name: str) -> list[str]:
        """The literature of the model ``name``."""
        return list(self.get(name).references)

    def parameters(self, name: str) -> dict[str, dataclasses.Field]:
        """The parameters (dataclass fields) of the model ``name``, in declaration order."""
        return {f.name: f for f in dataclasses.fields(self.get(name)) if f.init}

    def build(self, name: str, params: Mapping[str, Any] | None = None, *, field: str | None = None) -> Any:
        """The model ``name`` built with ``params`` (the others keep their defaults).

        Parameters
        ----------
        name : str
            A registered name.
        params : mapping, optional
            Parameter name -> value, e.g. a scenario's parameter table.
        field : str, optional
            Scenario key of the table, naming it in errors; default :attr:`params_field`.

        Raises
        ------
        ScenarioError
            Unknown model (field :attr:`field`); unknown parameter (field ``<field>.<parameter>``,
            listing the valid ones with the nearest); a value of the wrong type, a non-finite number, or
            one the model rejects (field ``field``, the message naming the model and the parameter).
        """
        cls = self.get(name)
        params = dict(params or {})
        field = field or self.params_field
        valid = self.parameters(name) if params else {}  # nothing to check without parameters (hot path)
        for key in params:
            if key not in valid:
                raise ScenarioError(
                    f"{field}.{key}",
                    f"{name!r} has no parameter {key!r}{_hint(key, list(valid))} (valid: {', '.join(valid) or 'none'})",
                )
        hints = _type_hints(cls) if params else {}
        for key, value in params.items():
            problem = _type_problem(value, hints.get(key))
            if problem:
                raise ScenarioError(field, f"{name!r}: {key} must be {problem}, got {_short(value)}")
        try:
            return cls(**params)
        except ScenarioError as exc:  # a model that names its parameter
            key = f"{field}.{exc.field}" if exc.field in params else field
            raise ScenarioError(key, f"{name!r}: {exc.message}") from None
        except (ValueError, TypeError) as exc:  # a value the model rejects: its message names it
            raise ScenarioError(field, f"{name!r}: {exc}") from None

    # ---------------------------------------------------------------------------------- container
    def names(self) -> list[str]:
        """Registered names, sorted."""
        return sorted(self._items)

    def __contains__(self, name: object) -> bool:
        try:
            return name in self._items
        except TypeError:  # an unhashable value is no name
            return False

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {self.names()})"


# -------------------------------------------------------------------------------------- the contract
def check_contract(cls: Any, name: str, kind: str = "model", requires: tuple[str, ...] = ()) -> None:
    """Raise if ``cls`` breaks the model contract (module docstring) for the registered ``name``.

    Raises
    ------
    TypeError, ValueError
        As :meth:`Registry.register`; the message names the class and what is missing.
    """
    what = f"{kind} {name!r} ({_qualname(cls)})"
    if not isinstance(cls, type):
        raise TypeError(f"{kind} {name!r}: {cls!r} is not a class")
    if not (dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen):
        raise TypeError(f"{what} must be a frozen dataclass (@dataclass(frozen=True))")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for attr in ("name", "references"):
        if attr in fields:
            raise TypeError(
                f"{what}: {attr!r} must be a class-level ClassVar, not a parameter (dataclass field)"
            )
    cname = getattr(cls, "name", None)
    if not isinstance(cname, str):
        raise TypeError(f"{what} has no class-level name (name: ClassVar[str] = {name!r})")
    if cname != name:
        raise ValueError(f"{what} is registered as {name!r} but its name is {cname!r}")
    refs = getattr(cls, "references", None)
    if not isinstance(refs, tuple) or not all(isinstance(r, str) for r in refs):
        raise TypeError(f"{what} has no references (references: ClassVar[tuple[str, ...]], its literature)")
    if not refs or not all(r.strip() for r in refs):
        raise ValueError(f"{what} cites no literature: references must hold at least one non-empty citation")
    missing = [a for a in requires if not hasattr(cls, a)]
    if missing:
        raise TypeError(f"{what} lacks {', '.join(missing)} (the interface of a {kind})")
    hints = _type_hints(cls)
    for f in fields.values():
        if f.name not in hints or hints[f.name] is Any:
            raise TypeError(f"{what}: parameter {f.name!r} has no type annotation")
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise TypeError(f"{what}: parameter {f.name!r} has no default (its published value)")


def _qualname(obj: Any) -> str:
    return f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', repr(obj))}"


def _hint(word: Any, valid: list[str]) -> str:
    close = difflib.get_close_matches(str(word), valid, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


@functools.cache
def _type_hints(cls: type) -> dict[str, Any]:
    """Evaluated annotations of ``cls`` (the modules use ``from __future__ import annotations``); cached,
    as :meth:`Registry.build` runs per smoothing call. Do not modify the returned dict."""
    try:
        return typing.get_type_hints(cls)
    except Exception as exc:  # noqa: BLE001 - an annotation that does not evaluate is not a type
        raise TypeError(f"{_qualname(cls)}: its annotations do not evaluate ({exc})") from None


def _type_problem(value: Any, hint: Any) -> str:
    """What ``value`` should be for a parameter annotated ``hint``, or "" if it fits (or the annotation
    is not one of the simple types checked here)."""
    members = (
        typing.get_args(hint)
        if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union
        else (hint,)
    )
    checks = [_SIMPLE.get(m) for m in members]
    if not all(checks):
        return ""  # a type this cheap check does not know: the model validates it
    if any(ok(value) for ok, _ in checks):
        return ""
    return " or ".join(desc for _, desc in checks)


def _is_number(v: Any) -> bool:
    # a number, not a bool (True is an int to Python, not a value a float parameter means)
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _is_finite(v: Any) -> bool:
    try:
        return _is_number(v) and math.isfinite(v)
    except OverflowError:  # an integer beyond the float range
        return False


def _is_whole(v: Any) -> bool:
    if isinstance(v, numbers.Integral):
        return not isinstance(v, bool)
    return _is_finite(v) and float(v).is_integer()


def _short(value: Any) -> str:
    """``repr(value)`` shortened for a message (a 10^6-digit integer is not echoed)."""
    try:
        text = repr(value)
    except ValueError:  # an integer beyond Python's digit limit for str()
        return f"an integer of {value.bit_length()} bits"
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


#: Annotation -> (test, description) of the cheap type check of :meth:`Registry.build`. An ``int``
#: parameter takes a whole float too (``9.0``), as the models' own checks always have.
_SIMPLE: dict[Any, tuple[Callable[[Any], bool], str]] = {
    float: (_is_finite, "a finite number"),
    int: (_is_whole, "a whole number"),
    str: (lambda v: isinstance(v, str), "a string"),
    bool: (lambda v: isinstance(v, bool), "true or false"),
    type(None): (lambda v: v is None, "None"),
}
