"""Hostile inputs, property-based: a typed error or a valid result, never a traceback.

Two properties, each over a few hundred generated inputs:

* random profile coordinate arrays (finite, NaN, infinite, duplicated, reversed, traced twice, tiny,
  huge, in the wrong unit, of mismatched length or not numbers at all) through the :class:`Profile`
  constructor and the text, SIMPACK and MiniProf readers;
* random scenario dicts (sections and keys of :data:`SCHEMA`, sometimes misspelt, with values of random
  types and magnitudes, or plausible values near the bounds) through :func:`parse_scenario_dict`.

Either a valid object comes out (and then it is checked to be valid), or one of the project's typed
errors (a subclass of :class:`TurnoutWearError`) is raised; any other exception fails the test.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from turnout_wear.errors import TurnoutWearError
from turnout_wear.profiles import Profile, builtin_profile, parse_miniprof, parse_simpack, parse_text
from turnout_wear.profiles.model import MAX_EXTENT, MIN_EXTENT
from turnout_wear.simulation.scenario import SCHEMA, Scenario, _registry, parse_scenario_dict

PROPERTY = settings(max_examples=200, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

# ------------------------------------------------------------------------------------------ profiles
_BASES = {name: builtin_profile(name) for name in ("LMA", "CHN60")}


@st.composite
def coordinate_arrays(draw):
    """``(y, z, kind)``: points of a real profile (in m) distorted in the ways bad files are."""
    base = _BASES[draw(st.sampled_from(sorted(_BASES)))]
    step = draw(st.integers(1, 60))
    y, z = base.y[::step].copy(), base.z[::step].copy()
    kind = draw(st.sampled_from(["wheel", "rail", base.kind]))
    for op in draw(st.lists(st.sampled_from(
            ["scale", "reverse", "twice", "out_back", "nan", "inf", "dup", "swap", "flip", "noise", "truncate",
             "zero_width", "constant", "random", "rotate"]), max_size=4)):
        if op == "scale":  # wrong units: mm, um, km, or absurd magnitudes
            f = draw(st.sampled_from([1e3, 1e6, 1e-3, 1e-6, 1e-300, 1e300, -1.0]))
            with np.errstate(all="ignore"):
                y, z = y * f, z * f
        elif op == "reverse":
            y, z = y[::-1], z[::-1]
        elif op == "twice":
            y, z = np.concatenate([y, y]), np.concatenate([z, z])
        elif op == "out_back":
            y, z = np.concatenate([y, y[::-1]]), np.concatenate([z, z[::-1]])
        elif op in ("nan", "inf") and y.size:
            i = draw(st.integers(0, y.size - 1))
            y = y.copy()
            y[i] = np.nan if op == "nan" else np.inf
        elif op == "dup" and y.size:
            i = draw(st.integers(0, y.size - 1))
            y, z = np.insert(y, i, y[i]), np.insert(z, i, z[i])
        elif op == "swap":
            y, z = z, y
        elif op == "flip":
            z = -z
        elif op == "rotate":
            a = draw(st.floats(-math.pi, math.pi))
            with np.errstate(all="ignore"):
                y, z = math.cos(a) * y - math.sin(a) * z, math.sin(a) * y + math.cos(a) * z
        elif op == "noise" and y.size:
            amp = draw(st.sampled_from([1e-6, 1e-4, 1e-2]))
            rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
            z = z + amp * rng.standard_normal(z.size)
        elif op == "truncate":
            n = draw(st.integers(0, max(y.size, 0)))
            y, z = y[:n], z[:n]
        elif op == "zero_width":
            y = np.full(y.size, y[0] if y.size else 0.0)
        elif op == "constant":
            y, z = np.zeros(y.size), np.zeros(z.size)
        elif op == "random":
            n = draw(st.integers(0, 30))
            vals = st.floats(allow_nan=True, allow_infinity=True, width=64)
            y = np.array(draw(st.lists(vals, min_size=n, max_size=n)), float)
            z = np.array(draw(st.lists(vals, min_size=n, max_size=n)), float)
    if draw(st.integers(0, 30)) == 0:  # y and z of different lengths
        z = z[:-1]
    return y, z, kind


def _valid_profile(p: Profile) -> None:
    assert p.kind in ("wheel", "rail")
    assert p.n_points >= 4
    assert np.all(np.isfinite(p.y)) and np.all(np.isfinite(p.z))
    assert MIN_EXTENT <= max(np.ptp(p.y), np.ptp(p.z)) <= MAX_EXTENT


def _typed_or_valid(make) -> None:
    try:
        obj = make()
    except TurnoutWearError:
        return
    _valid_profile(obj)


@PROPERTY
@given(arrays=coordinate_arrays(), fmt=st.sampled_from(["array", "text", "simpack", "miniprof"]),
       unit=st.sampled_from([None, "mm", "m", "um", "auto"]))
def test_profile_arrays_give_a_profile_or_a_typed_error(arrays, fmt, unit):
    y, z, kind = arrays
    if fmt == "array":
        _typed_or_valid(lambda: Profile(y, z, kind, name="fuzz"))
        return
    with np.errstate(all="ignore"):
        rows = [f"{a * 1e3:.12g} {b * 1e3:.12g}" for a, b in zip(y, z, strict=False)]
    if fmt == "text":
        text = "\n".join(rows)
        _typed_or_valid(lambda: parse_text(text, kind=kind, path="fuzz.csv", unit=unit))
    elif fmt == "simpack":
        points = "\n".join(rows)
        text = (f"header.begin\n  version = 1\n  type = {0 if kind == 'rail' else 1}\nheader.end\nspline.begin\n"
                f"  units.len.f = 1000.\n  point.begin\n{points}\n  point.end\nspline.end\n")
        _typed_or_valid(lambda: parse_simpack(text, path=f"fuzz.pr{kind[0]}"))
    else:
        text = f"ColumnDef=X,Y\nXYPoints={len(rows)}\n\n" + "\n".join(r.replace(" ", ",") for r in rows)
        _typed_or_valid(lambda: parse_miniprof(text, path="fuzz.ban", kind=kind, unit=unit))


# ------------------------------------------------------------------------------------------ scenarios
_ANY = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=30),
    st.text(alphabet="ab.", min_size=256, max_size=300),  # a file name longer than the system allows
    st.lists(st.text(max_size=12), max_size=4),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=8), st.one_of(st.floats(), st.integers(), st.text(max_size=8), st.booleans()),
                    max_size=3),
)


def _plausible(spec):
    """Values a user might really write for a key: its default scaled, its bounds and just beyond them,
    its choices and registry names, misspellings of them."""
    out = [st.just(spec.default)]
    if spec.kind in (float, int):
        anchors = [v for v in (spec.default, spec.minimum, spec.maximum) if v is not None]
        factors = [0.0, 1e-12, 1e-6, 1e-3, 0.5, 0.999, 1.0, 1.001, 2.0, 1e3, 1e6, 1e12, -1.0]
        vals = sorted({a * f for a in anchors for f in factors})
        if spec.kind is int:
            vals = sorted({int(v) for v in vals if abs(v) < 1e18})
        out.append(st.sampled_from(vals))
    names = list(spec.choices or ())
    if spec.registry is not None:
        names += list(_registry(spec.registry).names())
    if names:
        out.append(st.sampled_from(names))
        out.append(st.sampled_from(names).map(lambda s: s[:-1] or "x"))
    if spec.kind is list:
        out.append(st.lists(st.sampled_from(["straight_4821", "curved_7927", "bogus", ""]), max_size=3))
    if spec.kind is dict:
        out.append(st.dictionaries(st.sampled_from(["sigma", "window", "k_w", "epsilon", "bound", "kA", "nm0", "x"]),
                                   st.one_of(st.floats(-1e12, 1e12), st.integers(-5, 10**12),
                                             st.sampled_from(["elliptic", "x"])), max_size=2))
    return st.one_of(*out)


@st.composite
def scenario_dicts(draw):
    data: dict = {}
    for section in draw(st.lists(st.sampled_from(sorted(SCHEMA)), max_size=6, unique=True)):
        keys = SCHEMA[section]
        table: dict = {}
        for key in draw(st.lists(st.sampled_from(sorted(keys)), max_size=4, unique=True)):
            spec = keys[key]
            table[key] = draw(st.one_of(_plausible(spec), _plausible(spec), _ANY))
        if draw(st.integers(0, 20)) == 0:  # a misspelt key
            table[draw(st.text(max_size=10))] = draw(_ANY)
        data[section] = table
    if draw(st.integers(0, 20)) == 0:  # a misspelt section or one that is not a table
        data[draw(st.one_of(st.text(max_size=10), st.sampled_from(sorted(SCHEMA))))] = draw(_ANY)
    return data


@PROPERTY
@given(data=scenario_dicts())
def test_scenario_dicts_give_a_scenario_or_a_typed_error(data):
    try:
        sc = parse_scenario_dict(data)
    except TurnoutWearError:
        return
    assert isinstance(sc, Scenario)
    for section, keys in SCHEMA.items():
        for key, spec in keys.items():
            v = sc[f"{section}.{key}"]
            if spec.kind is float:
                assert isinstance(v, float) and math.isfinite(v)
                if spec.minimum is not None:
                    assert v >= spec.minimum
                if spec.maximum is not None:
                    assert v <= spec.maximum


def test_a_scenario_that_is_not_a_table_is_a_typed_error():
    for bad in (None, [], "run", 3):
        try:
            parse_scenario_dict(bad)
        except TurnoutWearError:
            continue
        raise AssertionError(f"{bad!r} was accepted")
