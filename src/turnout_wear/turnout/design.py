"""The turnout design file (TOML): layout and key machined sections, read into frozen dataclasses.

An engineer fills it from the turnout drawing. Lengths are in millimetres in the file (``_mm`` keys),
radii in metres (``radius_m``); everything is converted to metres on reading. Format::

    [turnout]
    name = "CN18"                 # short name
    description = "..."
    hand = "right"                # diverging route to the right (or "left")
    illustrative = true           # true when values are not from the real drawing
    references = ["...", "..."]   # optional list of sources

    [layout]
    gauge_mm = 1435.0
    rail_cant = 40                # rail inclination 1:N (N = 40); 0 for vertical rails
    route_start_mm = 0.0          # routes run from here ...
    route_end_mm = 66400.0        # ... to here; x = 0 is the actual tip of the switch rails
    switch_heel_mm = 21000.0      # end of the switch rails (heel), from the actual tip
    frog_number = 18              # crossing angle atan(1/N)
    frog_point_tip_mm = 59000.0   # actual tip of the movable point rail
    frog_wing_end_mm = 64500.0    # end of the wing rails (point rail alone after it)

    [layout.lead_curve]           # diverging route, no cant
    radius_m = 1100.72
    start_mm = 0.0
    transition_mm = 5950.0
    length_mm = 54440.0

    [rails]                       # built-in profile names or profile files (mm, CSV y,z)
    stock = "CHN60"               # stock rails, closure rails, wing rails
    switch_head = "CHN60"         # unmachined head of the switch rail (60D40: CHN60 head)
    point_head = "CHN60"          # unmachined head of the movable point rail

    [undercut]                    # stock-rail (and wing-rail) undercut where the blade nests
    width_mm = 3.0                # blade and stock are planed along the back-face plane, which lies
                                  # this far field-side of the stock gauge point at the measuring depth
    back_slope = 3.0              # slope of that plane, vertical:horizontal (default: vertical)
    edge_radius_mm = 2.0          # rounding of the blade's top/back-face edge (default: sharp)

    [switch_rail.straight]        # straight switch rail (straight route)
    sections = [                  # distance from its actual tip, top width, lowering
      { x_mm = 0.0, top_width_mm = 0.0, lowering_mm = 16.0 },
      { x_mm = 4821.0, profile = "sections/straight_4821.csv" },   # or a drawn/measured section
      { x_mm = 11000.0, top_width_mm = "full", lowering_mm = 0.0 }, # unmachined head
    ]
    [switch_rail.curved]          # curved switch rail (diverging route), same keys
    [point_rail]                  # movable point rail, distances from its actual tip
    sections = [ ... ]

    [named_sections]              # sections referred to by name elsewhere (validation, plots)
    straight_4821 = { rail = "switch_rail.straight", x_mm = 4821.0 }

A profile file holds the machined rail's cross-section in the stock rail's profile frame (stock crown
centre at y = 0, stock top at z = 0), in mm, two columns y, z separated by commas or blanks, lines
starting with ``#`` ignored, an optional header line.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from turnout_wear.errors import ProfileFormatError, ScenarioError
from turnout_wear.profiles import Profile
from turnout_wear.turnout.route import LeadCurve

MM = 1e-3

_TOP_KEYS = {"turnout", "layout", "rails", "undercut", "switch_rail", "point_rail", "named_sections"}
_RAIL_KEYS = {"switch_rail.straight", "switch_rail.curved", "point_rail"}


@dataclass(frozen=True)
class KeySection:
    """One design section of a machined rail.

    ``x`` is the distance from the rail's actual tip (m). Either ``top_width`` and ``lowering`` (m) are
    given, or ``profile``: the machined rail's section in the stock rail's profile frame. ``full`` marks
    the unmachined full head (``top_width_mm = "full"`` in the file; its top width is the head width of
    the rail at the measuring depth, known only once the head profile is chosen).
    """

    x: float
    top_width: float | None = None
    lowering: float | None = None
    profile: Profile | None = None
    full: bool = False


@dataclass(frozen=True)
class MachinedRailDesign:
    """Key sections of a switch rail or movable point rail, ordered by distance from its tip."""

    name: str
    sections: tuple[KeySection, ...]


@dataclass(frozen=True)
class NamedSection:
    """A section referred to by name: which machined rail, and the distance from its tip (m)."""

    rail: str
    x: float


@dataclass(frozen=True)
class Layout:
    """Plan layout of the turnout (lengths in m, x measured from the actual tip of the switch rails)."""

    gauge: float
    cant: float
    hand: str
    route_start: float
    route_end: float
    switch_heel: float
    frog_number: float
    frog_point_tip: float
    frog_wing_end: float
    lead_curve: LeadCurve

    @property
    def frog_angle(self) -> float:
        """Crossing angle ``atan(1/N)`` (rad)."""
        return math.atan(1.0 / self.frog_number)


@dataclass(frozen=True)
class TurnoutDesign:
    """Everything a design file says."""

    name: str
    description: str
    illustrative: bool
    references: tuple[str, ...]
    layout: Layout
    rails: dict[str, str]
    undercut_width: float
    switch_straight: MachinedRailDesign
    switch_curved: MachinedRailDesign
    point_rail: MachinedRailDesign
    named_sections: dict[str, NamedSection] = field(default_factory=dict)
    path: str | None = None
    #: slope of the blade's planed back face, vertical over horizontal (inf: vertical cut)
    back_slope: float = math.inf
    #: radius of the rounded top/back-face edge of the blade (m)
    edge_radius: float = 0.0


# ----------------------------------------------------------------------------------------- helpers
class _Reader:
    """Typed access to a TOML table with errors naming the dotted field."""

    def __init__(self, path: str | None):
        self.path = path

    def err(self, fieldname: str, msg: str) -> ScenarioError:
        return ScenarioError(fieldname, msg, self.path)

    def table(self, data: dict, key: str, prefix: str, required: bool = True) -> dict:
        name = f"{prefix}{key}"
        if key not in data:
            if required:
                raise self.err(name, "missing table")
            return {}
        val = data[key]
        if not isinstance(val, dict):
            raise self.err(name, f"must be a table, got {type(val).__name__}")
        return val

    def number(
        self,
        data: dict,
        key: str,
        prefix: str,
        default: float | None = None,
        minimum: float | None = None,
        positive: bool = False,
    ) -> float:
        name = f"{prefix}{key}"
        if key not in data:
            if default is None:
                raise self.err(name, "missing value")
            return default
        val = data[key]
        if isinstance(val, bool) or not isinstance(val, int | float):
            raise self.err(name, f"must be a number, got {val!r}")
        val = float(val)
        if not math.isfinite(val):
            raise self.err(name, f"must be finite, got {val!r}")
        if positive and not val > 0:
            raise self.err(name, f"must be > 0, got {val!r}")
        if minimum is not None and val < minimum:
            raise self.err(name, f"must be >= {minimum}, got {val!r}")
        return val

    def string(self, data: dict, key: str, prefix: str, default: str | None = None, choices=None) -> str:
        name = f"{prefix}{key}"
        if key not in data:
            if default is None:
                raise self.err(name, "missing value")
            return default
        val = data[key]
        if not isinstance(val, str):
            raise self.err(name, f"must be a string, got {val!r}")
        if choices is not None and val not in choices:
            raise self.err(name, f"must be one of {', '.join(choices)}, got {val!r}")
        return val

    def no_unknown(self, data: dict, allowed: set[str], prefix: str) -> None:
        for key in data:
            if key not in allowed:
                raise self.err(f"{prefix}{key}", f"unknown key (valid: {', '.join(sorted(allowed))})")


def read_section_file(path: Path, name: str = "") -> Profile:
    """Read a machined-rail section file (mm, two columns y, z) into a rail :class:`Profile` (m)."""
    rows: list[tuple[float, float]] = []
    with open(path, encoding="utf-8") as fh:
        for lineno, line in enumerate(fh, start=1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            parts = text.replace(",", " ").replace(";", " ").split()
            try:
                vals = [float(p) for p in parts]
            except ValueError:
                if not rows:  # a header line
                    continue
                raise ProfileFormatError(f"not a number pair: {text!r}", str(path), lineno) from None
            if len(vals) != 2:
                raise ProfileFormatError(
                    f"expected 2 columns (y, z in mm), got {len(vals)}", str(path), lineno
                )
            rows.append((vals[0], vals[1]))
    if len(rows) < 4:
        raise ProfileFormatError("fewer than 4 points", str(path))
    arr = np.array(rows) * MM
    return Profile(arr[:, 0], arr[:, 1], kind="rail", name=name or path.stem, source=str(path))


def _sections(r: _Reader, table: dict, prefix: str, base: Path | None) -> tuple[KeySection, ...]:
    r.no_unknown(table, {"sections"}, prefix)
    if "sections" not in table:
        raise r.err(f"{prefix}sections", "missing list of key sections")
    raw = table["sections"]
    if not isinstance(raw, list) or len(raw) < 2:
        raise r.err(f"{prefix}sections", "must be a list of at least two key sections")
    out: list[KeySection] = []
    for i, item in enumerate(raw):
        p = f"{prefix}sections[{i}]."
        if not isinstance(item, dict):
            raise r.err(f"{prefix}sections[{i}]", "must be a table {x_mm = ..., ...}")
        r.no_unknown(item, {"x_mm", "top_width_mm", "lowering_mm", "profile"}, p)
        x = r.number(item, "x_mm", p, minimum=0.0) * MM
        if "profile" in item:
            if "top_width_mm" in item or "lowering_mm" in item:
                raise r.err(f"{p}profile", "give either a profile file or top_width_mm/lowering_mm, not both")
            fname = r.string(item, "profile", p)
            fpath = Path(fname) if base is None or Path(fname).is_absolute() else base / fname
            if not fpath.is_file():
                raise r.err(f"{p}profile", f"file not found: {fpath}")
            try:
                prof = read_section_file(fpath, name=f"{prefix}{x / MM:.0f}")
            except ValueError as exc:
                raise r.err(f"{p}profile", str(exc)) from None
            out.append(KeySection(x=x, profile=prof))
        else:
            h = r.number(item, "lowering_mm", p, minimum=0.0) * MM
            if item.get("top_width_mm") == "full":
                out.append(KeySection(x=x, top_width=None, lowering=h, full=True))
            else:
                w = r.number(item, "top_width_mm", p, minimum=0.0) * MM
                if out and out[-1].full:
                    raise r.err(f"{p}top_width_mm", "a section after the full head must also be full")
                out.append(KeySection(x=x, top_width=w, lowering=h))
        if i > 0 and not out[-1].x > out[-2].x:
            raise r.err(
                f"{p}x_mm", f"sections must be in increasing x_mm ({out[-2].x / MM:g} then {x / MM:g})"
            )
        if i > 0 and out[-1].top_width is not None and out[-2].top_width is not None:
            if out[-1].top_width < out[-2].top_width:
                raise r.err(f"{p}top_width_mm", "top width must not decrease away from the tip")
    return tuple(out)


def parse_design(text: str, path: str | Path | None = None) -> TurnoutDesign:
    """Parse the text of a turnout design file; ``path`` (if any) is used for messages and relative files.

    Raises
    ------
    ScenarioError
        On any malformed, missing, unknown or inconsistent field; ``field`` is the dotted key.
    """
    spath = None if path is None else str(path)
    r = _Reader(spath)
    base = None if path is None else Path(path).resolve().parent
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("<file>", f"not valid TOML: {exc}", spath) from None
    r.no_unknown(data, _TOP_KEYS, "")

    t = r.table(data, "turnout", "")
    r.no_unknown(t, {"name", "description", "hand", "illustrative", "references"}, "turnout.")
    name = r.string(t, "name", "turnout.")
    description = r.string(t, "description", "turnout.", default="")
    hand = r.string(t, "hand", "turnout.", default="right", choices=("right", "left"))
    illustrative = t.get("illustrative", False)
    if not isinstance(illustrative, bool):
        raise r.err("turnout.illustrative", f"must be true or false, got {illustrative!r}")
    refs = t.get("references", [])
    if not isinstance(refs, list) or not all(isinstance(s, str) for s in refs):
        raise r.err("turnout.references", "must be a list of strings")

    lay = r.table(data, "layout", "")
    lp = "layout."
    r.no_unknown(
        lay,
        {
            "gauge_mm",
            "rail_cant",
            "route_start_mm",
            "route_end_mm",
            "switch_heel_mm",
            "frog_number",
            "frog_point_tip_mm",
            "frog_wing_end_mm",
            "lead_curve",
        },
        lp,
    )
    gauge = r.number(lay, "gauge_mm", lp, positive=True) * MM
    if not 0.5 < gauge < 2.0:
        raise r.err("layout.gauge_mm", f"implausible gauge {gauge / MM:g} mm (give it in mm)")
    cant_n = r.number(lay, "rail_cant", lp, default=40.0, minimum=0.0)
    cant = 0.0 if cant_n == 0 else math.atan(1.0 / cant_n)
    route_start = r.number(lay, "route_start_mm", lp, default=0.0) * MM
    route_end = r.number(lay, "route_end_mm", lp) * MM
    if not route_end > route_start:
        raise r.err("layout.route_end_mm", "must be greater than route_start_mm")
    heel = r.number(lay, "switch_heel_mm", lp, positive=True) * MM
    frog_n = r.number(lay, "frog_number", lp, positive=True)
    point_tip = r.number(lay, "frog_point_tip_mm", lp, positive=True) * MM
    wing_end = r.number(lay, "frog_wing_end_mm", lp, positive=True) * MM
    if not heel < point_tip:
        raise r.err("layout.frog_point_tip_mm", "the frog must lie beyond the switch heel")
    if not point_tip < wing_end <= route_end:
        raise r.err("layout.frog_wing_end_mm", "must lie between frog_point_tip_mm and route_end_mm")
    lc = r.table(lay, "lead_curve", lp)
    cp = "layout.lead_curve."
    r.no_unknown(lc, {"radius_m", "start_mm", "transition_mm", "length_mm"}, cp)
    lead = LeadCurve(
        radius=r.number(lc, "radius_m", cp, positive=True),
        start=r.number(lc, "start_mm", cp, default=0.0) * MM,
        transition=r.number(lc, "transition_mm", cp, default=0.0, minimum=0.0) * MM,
        length=r.number(lc, "length_mm", cp, positive=True) * MM,
        sign=-1 if hand == "right" else 1,
    )
    if lead.radius < 50:
        raise r.err("layout.lead_curve.radius_m", f"implausible radius {lead.radius} m (give it in m)")
    layout = Layout(gauge, cant, hand, route_start, route_end, heel, frog_n, point_tip, wing_end, lead)

    rails_t = r.table(data, "rails", "", required=False)
    r.no_unknown(rails_t, {"stock", "switch_head", "point_head"}, "rails.")
    rails = {
        k: r.string(rails_t, k, "rails.", default="CHN60") for k in ("stock", "switch_head", "point_head")
    }

    uc = r.table(data, "undercut", "", required=False)
    r.no_unknown(uc, {"width_mm", "back_slope", "edge_radius_mm"}, "undercut.")
    uw = r.number(uc, "width_mm", "undercut.", default=0.0, minimum=0.0) * MM
    back_slope = r.number(uc, "back_slope", "undercut.", default=math.inf, minimum=0.5)
    edge_radius = r.number(uc, "edge_radius_mm", "undercut.", default=0.0, minimum=0.0) * MM
    if edge_radius > 10 * MM:
        raise r.err("undercut.edge_radius_mm", f"{edge_radius / MM:g} mm rounds more than a rail edge (<= 10 mm)")

    sw = r.table(data, "switch_rail", "")
    r.no_unknown(sw, {"straight", "curved"}, "switch_rail.")
    straight = MachinedRailDesign(
        "straight switch rail",
        _sections(r, r.table(sw, "straight", "switch_rail."), "switch_rail.straight.", base),
    )
    curved = MachinedRailDesign(
        "curved switch rail", _sections(r, r.table(sw, "curved", "switch_rail."), "switch_rail.curved.", base)
    )
    point = MachinedRailDesign(
        "point rail", _sections(r, r.table(data, "point_rail", ""), "point_rail.", base)
    )
    for rail, field_name in ((straight, "switch_rail.straight"), (curved, "switch_rail.curved")):
        if rail.sections[-1].x > heel:
            raise r.err(f"{field_name}.sections", "key sections extend beyond layout.switch_heel_mm")
    if point_tip + point.sections[-1].x > wing_end:
        raise r.err("point_rail.sections", "key sections extend beyond layout.frog_wing_end_mm")

    named: dict[str, NamedSection] = {}
    ns = r.table(data, "named_sections", "", required=False)
    for key, val in ns.items():
        p = f"named_sections.{key}."
        if not isinstance(val, dict):
            raise r.err(f"named_sections.{key}", "must be a table {rail = ..., x_mm = ...}")
        r.no_unknown(val, {"rail", "x_mm"}, p)
        rail = r.string(val, "rail", p, choices=sorted(_RAIL_KEYS))
        named[key] = NamedSection(rail, r.number(val, "x_mm", p, minimum=0.0) * MM)

    return TurnoutDesign(
        name=name,
        description=description,
        illustrative=illustrative,
        references=tuple(refs),
        layout=layout,
        rails=rails,
        undercut_width=uw,
        switch_straight=straight,
        switch_curved=curved,
        point_rail=point,
        named_sections=named,
        path=spath,
        back_slope=back_slope,
        edge_radius=edge_radius,
    )


def read_design(path: str | Path) -> TurnoutDesign:
    """Read a turnout design file (see the module docstring for the format)."""
    p = Path(path)
    if not p.is_file():
        raise ScenarioError("<file>", f"turnout design file not found: {p}", str(p))
    return parse_design(p.read_text(encoding="utf-8"), p)
