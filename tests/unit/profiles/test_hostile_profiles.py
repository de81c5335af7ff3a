"""Profiles that are geometrically wrong: each is a ProfileFormatError naming the file and, where one
point is at fault, its line (issue: reliability, item 5).

The bad files are generated from the built-in profiles: traced twice (out and back, or twice over), a
figure-eight crossing at a vertex, 0 mm wide, a ``.prr`` rotated by pi (running surface facing down), a
wheel file given where a rail is expected and the reverse. Every real profile in ``../shared/profiles``
must still read with its own kind.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from turnout_wear.errors import ProfileFormatError
from turnout_wear.profiles import Profile, builtin_profile, read_profile, read_slices
from turnout_wear.profiles.writers import format_csv, format_simpack
from turnout_wear.simulation.scenario import parse_scenario_dict


def _csv(path, y_mm, z_mm, kind="rail"):
    rows = "\n".join(f"{a:.6f},{b:.6f}" for a, b in zip(y_mm, z_mm, strict=True))
    path.write_text(f"# kind: {kind}\n# frame: turnout-wear\ny_mm,z_mm\n{rows}\n")
    return path


def _line_of(path, y_mm: float) -> int:
    """1-based line of the data row whose y is ``y_mm``."""
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        if line and line[0] not in "#y" and math.isclose(float(line.split(",")[0]), y_mm, abs_tol=1e-6):
            return i
    raise AssertionError(y_mm)


@pytest.fixture
def rail_mm():
    r = builtin_profile("CHN60")
    return r.y[::10] * 1e3, r.z[::10] * 1e3


# ------------------------------------------------------------------------------------------ shape
def test_profile_traced_out_and_back_names_file_and_line(tmp_path, rail_mm):
    y, z = rail_mm
    f = _csv(tmp_path / "twice.csv", np.concatenate([y, y[-2::-1]]), np.concatenate([z, z[-2::-1]]))
    with pytest.raises(ProfileFormatError, match=r"back-tracks at point \d+.*traced twice") as ei:
        read_profile(f)
    err = ei.value
    assert err.path == str(f)
    # the turn is at the last point of the first pass (the field-side end)
    assert err.line == _line_of(f, y[-1])
    assert str(err).startswith(f"{f}:{err.line}: ")


def test_profile_traced_twice_in_the_same_direction_is_refused(tmp_path, rail_mm):
    y, z = rail_mm
    f = _csv(tmp_path / "twice_same.csv", np.concatenate([y, y]), np.concatenate([z, z]))
    with pytest.raises(ProfileFormatError, match=r"intersects itself.*traced twice") as ei:
        read_profile(f)
    assert ei.value.path == str(f) and ei.value.line is not None


def test_figure_eight_crossing_at_a_vertex_is_refused(tmp_path):
    """The path passes through a vertex of its own (10, 0): the strict crossing test missed it, the
    touch test does not."""
    y = np.array([0.0, 20.0, 20.0, 10.0, 10.0, 10.0, 30.0, 40.0])
    z = np.array([0.0, 0.0, 10.0, 10.0, 0.0, -10.0, -10.0, -10.0])
    with pytest.raises(ProfileFormatError, match="intersects itself.*figure-eight"):
        Profile(y * 1e-3, z * 1e-3, "rail", name="eight")
    f = _csv(tmp_path / "eight.csv", y, z)
    with pytest.raises(ProfileFormatError, match="intersects itself") as ei:
        read_profile(f)
    assert ei.value.path == str(f)
    assert ei.value.line is not None


def test_two_non_adjacent_vertices_at_one_place_are_refused():
    y = np.array([0.0, 10.0, 20.0, 20.0, 10.0, 10.0, 30.0]) * 1e-3
    z = np.array([0.0, 0.0, 0.0, 10.0, 10.0, 0.0, -5.0]) * 1e-3  # point 5 == point 1
    with pytest.raises(ProfileFormatError, match="intersects itself"):
        Profile(y, z, "rail")


def test_a_rail_0_mm_wide_is_refused(tmp_path):
    z = np.linspace(0.0, -30.0, 20)
    with pytest.raises(ProfileFormatError, match="0 mm wide"):
        Profile(np.zeros(20), z * 1e-3, "rail")
    f = _csv(tmp_path / "thin.csv", np.zeros(20), z)
    with pytest.raises(ProfileFormatError, match=r"0 mm wide.*at least 2 mm wide") as ei:
        read_profile(f)
    assert ei.value.path == str(f)


def test_a_rail_narrower_than_2_mm_is_refused(tmp_path):
    z = np.linspace(0.0, -30.0, 20)
    f = _csv(tmp_path / "sliver.csv", np.linspace(0.0, 1.0, 20), z)
    with pytest.raises(ProfileFormatError, match="1 mm wide"):
        read_profile(f)


# ------------------------------------------------------------------------------------------ kind
def test_prr_rotated_by_pi_faces_down_and_is_refused(tmp_path):
    text = format_simpack(builtin_profile("CHN60"))
    text = re.sub(r"rotate\s*=\s*\S+", "rotate = 3.141592653589793", text)
    f = tmp_path / "upside_down.prr"
    f.write_text(text)
    with pytest.raises(ProfileFormatError, match="running surface faces down.*upside down") as ei:
        read_profile(f)
    assert ei.value.path == str(f)
    assert ei.value.line is not None and "point.begin" not in f.read_text().splitlines()[ei.value.line - 1]


def test_prr_with_its_points_negated_is_refused(tmp_path):
    r = builtin_profile("UIC60")
    f = tmp_path / "negated.prr"
    f.write_text(format_simpack(r.with_points(-r.y[::-1], -r.z[::-1])))
    with pytest.raises(ProfileFormatError, match="faces down"):
        read_profile(f)


@pytest.mark.parametrize("wheel", ["LMA", "S1002"])
def test_wheel_file_given_where_a_rail_is_expected(tmp_path, wheel):
    w = builtin_profile(wheel)
    prw = tmp_path / f"{wheel}.prw"
    prw.write_text(format_simpack(w))
    with pytest.raises(ProfileFormatError, match="faces down.*or a wheel profile") as ei:
        read_profile(prw, kind="rail")
    assert ei.value.path == str(prw)
    # a text file, whose vertical direction is detected: LMA comes out flange up (refused as a flange),
    # S1002 flange down (refused as facing down)
    txt = tmp_path / f"{wheel}.txt"
    txt.write_text("\n".join(f"{a * 1e3:.5f} {b * 1e3:.5f}" for a, b in zip(w.y, w.z, strict=True)))
    expected = "a wheel profile, not a rail.*flange" if wheel == "LMA" else "faces down.*or a wheel profile"
    with pytest.raises(ProfileFormatError, match=expected) as ei:
        read_profile(txt, kind="rail")
    assert ei.value.path == str(txt) and ei.value.line is not None
    # read as what it is, it is fine
    assert read_profile(prw).kind == "wheel"
    assert read_profile(txt, kind="wheel").kind == "wheel"


@pytest.mark.parametrize("rail", ["CHN60", "UIC60"])
def test_rail_file_given_where_a_wheel_is_expected(tmp_path, rail):
    r = builtin_profile(rail)
    prr = tmp_path / f"{rail}.prr"
    prr.write_text(format_simpack(r))
    with pytest.raises(ProfileFormatError, match="a rail crown, not a wheel") as ei:
        read_profile(prr, kind="wheel")
    assert ei.value.path == str(prr)
    txt = tmp_path / f"{rail}.txt"
    txt.write_text("\n".join(f"{a * 1e3:.5f} {b * 1e3:.5f}" for a, b in zip(r.y, r.z, strict=True)))
    with pytest.raises(ProfileFormatError, match="a rail head, not a wheel"):
        read_profile(txt, kind="wheel")
    assert read_profile(prr).kind == "rail"


def test_wheel_turned_upside_down_is_refused(tmp_path):
    w = builtin_profile("LMA")
    f = tmp_path / "lma_up.prw"
    f.write_text(format_simpack(w.with_points(-w.y[::-1], -w.z[::-1])))
    with pytest.raises(ProfileFormatError, match="a rail crown, not a wheel.*upside down"):
        read_profile(f)


def test_scenario_wheel_that_is_a_rail_file_fails_when_read(tmp_path):
    prr = tmp_path / "rail.prr"
    prr.write_text(format_simpack(builtin_profile("CHN60")))
    with pytest.raises(ProfileFormatError, match="a rail crown, not a wheel") as ei:
        parse_scenario_dict({"vehicle": {"wheel": str(prr)}})
    assert ei.value.path == str(prr)


def test_builtin_profiles_written_and_read_back_keep_their_kind(tmp_path):
    for name in ("LMA", "S1002", "CHN60", "UIC60"):
        p = builtin_profile(name)
        for fmt, text in (("csv", format_csv(p)), ("prr" if p.kind == "rail" else "prw", format_simpack(p))):
            f = tmp_path / f"{name}.{fmt}"
            f.write_text(text)
            assert read_profile(f).kind == p.kind


# ------------------------------------------------------------------------------------------ real data
KNOWN_UNREADABLE = {"testbank/profiles/avg_low2.ban"}  # declares XYPoints=525 and holds 526 points


def test_every_real_profile_still_reads_with_its_own_kind(shared_dir):
    """The shape checks must not reject real data: every CONTACT profile (including the flat, circular,
    grooved, roller, guard-rail, crossing-nose and wing-rail sections and the slices files) and the
    gathered wheel and rail profiles read with the kind their extension (or name) gives."""
    root = shared_dir / "profiles"
    contact = root / "contact"
    failed = []
    for f in sorted(contact.rglob("*")):
        suf = f.suffix.lower()
        if suf not in (".prr", ".prw", ".ban", ".whl", ".slcs", ".slcw"):
            continue
        rel = str(f.relative_to(contact))
        try:
            read_slices(f) if suf in (".slcs", ".slcw") else read_profile(f)
        except ProfileFormatError as exc:
            if rel not in KNOWN_UNREADABLE:
                failed.append(f"{rel}: {exc}")
    found = root / "found"
    for rel, kind in (("Wheel-Rail-Interaction-Dataset/LMA.txt", "wheel"), ("Wheel-Rail-Interaction-Dataset/60D.txt", "rail"),
                      ("VTCM_simulation/rail_fade.txt", "rail"), ("VTCM_simulation/wheel_fade.txt", "wheel"),
                      ("EN15302/RailA_sampled.txt", "rail"), ("EN15302/WheelA_sampled.txt", "wheel"),
                      ("criogenox-UIC519/profiles/RUIC519A.dat", "wheel"),
                      ("criogenox-UIC519/profiles/SUIC519A.dat", "rail")):
        if (found / rel).exists():
            try:
                read_profile(found / rel, kind=kind)
            except ProfileFormatError as exc:
                failed.append(f"{rel}: {exc}")
    assert not failed, "\n".join(failed)
