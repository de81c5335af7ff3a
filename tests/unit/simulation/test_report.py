"""The run report (``report.html`` from the jinja2 template) and its wear maps, on synthetic results:
content, escaping, relative figure links, the paper comparison, warnings, and runs that stopped early,
ran quasi-statically or have sections with a single rail component. The browser test of a real run is
``tests/integration/test_report_browser.py``."""

import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from turnout_wear.plotting.report_maps import column_edges, depth_on_grid, plot_wear_maps
from turnout_wear.simulation.report import write_report
from turnout_wear.simulation.results import write_summary
from turnout_wear.simulation.scenario import default_scenario, scenario_to_toml

ROOT = Path(__file__).resolve().parents[3]
DERIVED = "DERIVED DEFAULT: k_w from another law's slope, not a published coefficient."


def make_ds(entries, tonnage=(0.0, 0.5, 1.0), scenario=None, stopped="tonnage reached", n_updates=2):
    """Synthetic results: ``entries`` = (label, x_m, side, component, reported, y0, y1, peak depth mm)."""
    npt = 200
    ne, nt = len(entries), len(tonnage)
    y = np.full((ne, npt), np.nan)
    z = np.full((ne, npt), np.nan)
    depth = np.full((ne, nt, npt), np.nan)
    t = np.asarray(tonnage, float)
    for i, (_, _, _, _, _, y0, y1, peak) in enumerate(entries):
        n = npt - 10 * i  # profiles of different lengths (NaN-padded)
        yy = np.linspace(y0, y1, n)
        y[i, :n] = yy
        z[i, :n] = -((yy - 0.5 * (y0 + y1)) / 40.0) ** 2 * 5.0
        shape = peak * np.exp(-0.5 * ((yy - (0.6 * y0 + 0.4 * y1)) / 2.0) ** 2)
        for k in range(nt):
            depth[i, k, :n] = shape * (t[k] / t[-1] if t[-1] > 0 else 0.0)
    sc = scenario if scenario is not None else default_scenario().with_overrides(
        {"dynamics.model": "quasi_static", "run.tonnage_Mt": 1.0, "run.snapshot_every_Mt": 0.5})
    ds = xr.Dataset(
        {
            "y_mm": (("section", "point"), y),
            "z_new_mm": (("section", "point"), z),
            "depth_mm": (("section", "tonnage_Mt", "point"), depth),
            "y_worn_mm": (("section", "tonnage_Mt", "point"), np.broadcast_to(y[:, None], depth.shape).copy()),
            "z_worn_mm": (("section", "tonnage_Mt", "point"), z[:, None, :] - depth),
            "max_depth_mm": (("section", "tonnage_Mt"), np.nanmax(np.where(np.isnan(depth), -np.inf, depth), axis=2)),
            "x_m": (("section",), np.array([e[1] for e in entries], float)),
            "side": (("section",), np.array([e[2] for e in entries])),
            "component": (("section",), np.array([e[3] for e in entries])),
            "reported": (("section",), np.array([e[4] for e in entries])),
            "update_tonnage_start_Mt": (("update",), np.linspace(0, t[-1], n_updates + 1)[:-1]),
            "update_tonnage_end_Mt": (("update",), np.linspace(0, t[-1], n_updates + 1)[1:]),
            "update_passages": (("update",), np.full(n_updates, 100.0)),
            "update_max_depth_per_passage_mm": (("update",), np.full(n_updates, 1e-6)),
        },
        coords={"section": [e[0] for e in entries], "tonnage_Mt": t, "update": np.arange(n_updates)},
        attrs={"route": sc["turnout.route"], "model": sc["vehicle.model"], "tonnage_target_Mt": sc["run.tonnage_Mt"],
               "scenario_toml": scenario_to_toml(sc), "turnout_wear_version": "0.test", "stopped_reason": stopped},
    )
    return ds, sc


def extra(sc, tonnage, stopped="tonnage reached", references=None, notes=()):
    return {
        "tonnage_Mt": tonnage, "route": sc["turnout.route"], "model": sc["vehicle.model"], "speed_kmh": sc.speed_kmh,
        "run_time_s": 754.0, "n_updates": 2,
        "models": {"passage": sc["dynamics.model"], "vehicle": sc["vehicle.model"], "wear": "wear_work"},
        "references": references if references is not None else {"wear": ["Krause H., Poll G. (1986) Wear 113.", DERIVED],
                                                                  "normal": ["Piotrowski J., Kik W. (2008)."]},
        "stage_time_s": {"dynamics": 700.0, "wear": 54.0}, "stopped_reason": stopped, "notes": list(notes),
    }


STRAIGHT = [
    ("x000000_right", 0.0, "right", "switch rail", False, -36.0, -20.0, 0.0),
    ("x000000_right/stock rail", 0.0, "right", "stock rail", False, -36.5, 36.5, 0.01),
    ("straight_4821", 4.821, "right", "switch rail", True, -36.5, 5.7, 0.3958),
    ("straight_4821/stock rail", 4.821, "right", "stock rail", True, -5.0, 68.0, 0.02),
    ("x006000_right", 6.0, "right", "switch rail", False, -36.5, 13.8, 0.2),
    ("x006000_right/stock rail", 6.0, "right", "stock rail", False, 3.3, 76.0, 0.0),
    ("x059155_left", 59.155, "left", "rail", False, -36.5, 36.5, 0.003),
]


class Page(HTMLParser):
    """Images (src, alt), links (href) and ids of an HTML page."""

    def __init__(self):
        super().__init__()
        self.imgs, self.links, self.ids, self.text = [], [], set(), []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append((a.get("src"), a.get("alt")))
        if tag == "a" and "href" in a:
            self.links.append(a["href"])
        if "id" in a:
            self.ids.add(a["id"])

    def handle_data(self, data):
        self.text.append(data)


def report(tmp_path, entries=STRAIGHT, tonnage=(0.0, 0.5, 1.0), scenario=None, stopped="tonnage reached",
           references=None, notes=()):
    ds, sc = make_ds(entries, tonnage, scenario, stopped)
    run = tmp_path / "run"
    run.mkdir(parents=True)
    (run / "scenario.toml").write_text(ds.attrs["scenario_toml"])
    summary = write_summary(ds, run / "summary.json", extra(sc, tonnage[-1], stopped, references, notes))
    out = write_report(run, ds, summary)
    text = out.read_text(encoding="utf-8")
    page = Page()
    page.feed(text)
    return run, text, page, summary


def check_links(run: Path, page: Page):
    assert page.imgs
    for src, alt in page.imgs:
        assert not src.startswith("data:") and (run / src).is_file(), src
        assert alt and alt.strip()
    for href in page.links:
        if href.startswith("#"):
            assert href[1:] in page.ids, href
        else:
            assert not re.match(r"^[a-z]+:", href) and (run / href).is_file(), href


def test_report_content_links_and_paper_comparison(tmp_path):
    run, text, page, summary = report(tmp_path)
    check_links(run, page)
    body = " ".join(page.text)
    # headline: depth to 3 decimals with its unit, the rail, tonnage, updates, run time in minutes
    sec = summary["sections"]["straight_4821"]
    assert sec["max_depth_rail"] == "straight_4821/switch rail"
    assert f"{sec['max_depth_mm']:.3f} mm" in body and "straight_4821/switch rail" in body
    assert "12.6 min" in body and "1 Mt" in body
    # the paper's values (straight route): both models and the field measurement; the run is quasi-static
    assert {"0.396", "0.329", "0.440"} <= set(re.findall(r"\d\.\d{3}", body))
    assert "dynamics.model = quasi_static (paper: multibody)" in body
    # every data file of the run directory is linked
    for f in ("scenario.toml", "summary.json"):
        assert f in page.links
    # one wear map per side and component, each shown
    maps = sorted(p.name for p in (run / "figures").glob("wear_map_*.png"))
    assert maps == ["wear_map_left_rail.png", "wear_map_right_stock_rail.png", "wear_map_right_switch_rail.png"]
    assert {f"figures/{m}" for m in maps} <= {s for s, _ in page.imgs}
    # the scenario as a table, the models with their references, warnings about derived coefficients
    assert "quasi_static" in body and "multibody" in body and "Piotrowski J., Kik W. (2008)." in body
    assert "DERIVED DEFAULT" in text and 'id="warnings"' in text
    assert re.search(r"exaggerated \d+ times", body) and "Wear rate per snapshot interval (0.5 Mt)" in body
    assert '"max_depth_mm"' not in text  # no raw JSON dump


def test_diverging_route_compares_with_the_curved_switch_rail_values(tmp_path):
    sc = default_scenario().with_overrides({"turnout.route": "diverging", "run.tonnage_Mt": 30.0})
    entries = [("curved_7927", 7.927, "left", "switch rail", True, -36.5, 30.0, 0.9),
               ("x007927_right", 7.927, "right", "stock rail", False, -36.5, 36.5, 0.1)]
    run, text, page, _ = report(tmp_path, entries, tonnage=(0.0, 15.0, 30.0), scenario=sc, references={})
    body = " ".join(page.text)
    assert {"0.862", "0.657", "0.976"} <= set(re.findall(r"\d\.\d{3}", body))
    assert "The run's conditions are the paper's." in body
    assert 'id="warnings"' not in text
    check_links(run, page)


def test_no_paper_comparison_on_another_turnout_or_section(tmp_path):
    entries = [("x004000_right", 4.0, "right", "switch rail", True, -36.5, 5.0, 0.1)]
    run, text, page, _ = report(tmp_path, entries)
    assert 'id="paper"' not in text and "0.440" not in text
    check_links(run, page)


def test_early_stop_single_component_and_single_snapshot(tmp_path):
    """A run stopped after its first interval, with a single-component section, still gives a complete
    report that says why it stopped; so does one with a single snapshot."""
    entries = [("straight_4821", 4.821, "right", "switch rail", True, -36.5, 5.7, 0.05)]
    run, text, page, _ = report(tmp_path, entries, tonnage=(0.0, 0.3), stopped="stopped at max_updates = 3",
                                references={"wear": ["provisional coefficient, to be calibrated"]})
    body = " ".join(page.text)
    assert "stopped early (stopped at max_updates = 3) at 0.3 Mt of the 1 Mt asked" in body
    assert "provisional coefficient" in body
    check_links(run, page)
    run2, text2, page2, _ = report(tmp_path / "b", entries, tonnage=(0.0,), stopped="stopped at 0.000 Mt: failed")
    assert "single snapshot" in " ".join(page2.text)
    check_links(run2, page2)


def test_text_is_escaped(tmp_path):
    run, text, page, _ = report(tmp_path, notes=["<script>alert(1)</script> & more"])
    assert "<script>" not in text and "&lt;script&gt;" in text


def test_depth_on_grid_bins_interpolates_and_leaves_no_rail_nan():
    grid = np.arange(-10.0, 10.01, 1.0)
    y = np.array([-3.0, -2.0, 0.0, 2.0, 2.1, 3.0])  # a gap at -1 and 1, two points in the bin at 2
    d = np.array([0.0, 1.0, 2.0, 1.0, 5.0, 0.0])
    out = depth_on_grid(y, d, grid)
    assert np.all(np.isnan(out[grid < -3.5])) and np.all(np.isnan(out[grid > 3.5]))
    assert out[grid == -1.0][0] == pytest.approx(1.5)  # between the bins at -2 and 0
    assert out[grid == 2.0][0] == 5.0  # the largest depth of the bin
    assert np.all(np.isnan(depth_on_grid(np.full(4, np.nan), np.zeros(4), grid)))


def test_column_edges_meet_half_way_and_leave_wide_gaps_empty():
    edges = column_edges(np.array([0.0, 3.0, 4.8, 6.0, 9.0, 59.0, 62.0]))
    assert edges[1] == pytest.approx((1.5, 3.9)) and edges[2][0] == pytest.approx(3.9)
    assert edges[4][1] == pytest.approx(10.5) and edges[5][0] == pytest.approx(57.5)  # 9-59 m stays empty
    assert column_edges(np.array([5.0])) == [(4.75, 5.25)]


def test_wear_map_marks_nothing_where_no_rail(tmp_path):
    ds, _ = make_ds(STRAIGHT)
    maps = plot_wear_maps(ds, tmp_path, {"straight_4821": 4.821})
    by = {(m.side, m.component): m for m in maps}
    assert by[("right", "switch rail")].max_depth_mm == pytest.approx(0.3958, rel=1e-2)
    assert by[("right", "switch rail")].n_sections == 3 and by[("left", "rail")].n_sections == 1
    assert all(m.path.stat().st_size > 5000 for m in maps)


def test_packaging_ships_the_template_and_the_browser_test_has_its_dependencies():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert any(d.startswith("jinja2") for d in meta["project"]["dependencies"])
    assert any(d.startswith("selenium") for d in meta["project"]["optional-dependencies"]["test"])
    assert any("templates" in p for p in meta["tool"]["setuptools"]["package-data"]["turnout_wear"])
    assert (ROOT / "src/turnout_wear/simulation/templates/report.html.j2").is_file()
    ci = (ROOT / ".ci" / "run").read_text()
    assert ci.index("chromium-driver") < ci.index("-m venv")
