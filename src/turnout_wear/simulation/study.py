"""``study paper``: both routes with the traction and the traditional model, tabulated as in the paper.

For each route the run reports the section the paper measured on it (straight route: the straight switch
rail 4821 mm from its tip; diverging route: the curved switch rail 7927 mm from its tip), and the table
gives maximum depth at the final tonnage, wear range, wear rate per snapshot interval and the ratio
traction / traditional, next to the paper's field measurement and model values.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy import stats

from turnout_wear.simulation.api import run_scenario
from turnout_wear.simulation.loop import has_checkpoint
from turnout_wear.simulation.scenario import Scenario, default_scenario, load_scenario
from turnout_wear.tables import write_csv

#: The paper's figures at 30 Mt (maximum wear depth, mm): field measurement and its two models.
#: Source: the paper's "Validation ... based on field measurements" section and Tables 4-5.
PAPER_VALUES = {
    "straight": {"section": "straight_4821", "measured_mm": 0.4404, "traction_mm": 0.3960,
                 "traditional_mm": 0.3291, "range_measured_mm": [6.48, 35.96],
                 "range_traction_mm": [7.22, 33.75], "range_traditional_mm": [7.42, 33.50]},
    "diverging": {"section": "curved_7927", "measured_mm": 0.9762, "traction_mm": 0.8616,
                  "traditional_mm": 0.6566},
}

FIELDS = ["route", "model", "traction_scale", "section", "rail", "tonnage_Mt", "n_seeds", "max_depth_mm",
          "max_depth_sd_mm", "max_depth_by_seed_mm", "wear_range_first_mm", "wear_range_last_mm",
          "wear_rates_mm_per_Mt", "ratio_traction_to_traditional", "ratio_se", "welch_p",
          "difference_significant", "paper_model_max_depth_mm", "paper_measured_max_depth_mm", "n_updates",
          "run_time_s", "stopped_early"]


def study_cases(base: Scenario | None = None, routes=("straight", "diverging"), seeds=(0,),
                traction_scales=()) -> list[tuple[str, str, float, int, Scenario]]:
    """The runs of the study: ``(route, model, traction_scale, seed, scenario)``.

    Every route with the traction and the traditional model, each with every irregularity seed
    (``dynamics.seed``); and, on each route, the traction model at every factor of
    ``traction_scales`` (``vehicle.traction_scale``) other than 1.
    """
    base = base or default_scenario()
    cases = []
    for route in routes:
        variants = [("traction", 1.0), ("traditional", 1.0)]
        variants += [("traction", float(k)) for k in traction_scales if float(k) != 1.0]
        for model, scale in variants:
            for seed in seeds:
                sc = base.with_overrides({
                    "turnout.route": route, "vehicle.model": model, "vehicle.speed_kmh": 0.0,
                    "vehicle.traction_scale": scale, "dynamics.seed": int(seed),
                    "turnout.report_sections": [PAPER_VALUES[route]["section"]],
                })
                cases.append((route, model, scale, int(seed), sc))
    return cases


def case_dir(route: str, model: str, scale: float, seed: int) -> str:
    """Run directory name of one case, e.g. ``straight_traction_s0`` or ``straight_traction_x4_s1``."""
    tag = "" if scale == 1.0 else f"_x{scale:g}"
    return f"{route}_{model}{tag}_s{seed}"


def ensemble_stats(values) -> tuple[float, float]:
    """Mean and sample standard deviation (0 for one value) of the seeds' results."""
    v = np.asarray(values, float)
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0


def ratio_with_uncertainty(a, b) -> tuple[float, float, float]:
    """Ratio of the means of two seed ensembles, its standard error and Welch's two-sided p-value.

    The standard error propagates the standard errors of the two means,
    ``se = r sqrt(s_a^2 / (n_a m_a^2) + s_b^2 / (n_b m_b^2))`` (first order); Welch's t-test
    (:func:`scipy.stats.ttest_ind` with ``equal_var=False``) asks whether the two means differ
    (``nan`` with fewer than two seeds on either side, or no spread at all).
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    ma, mb = a.mean(), b.mean()
    r = ma / mb if mb > 0 else math.nan
    if a.size < 2 or b.size < 2:
        return float(r), math.nan, math.nan
    sa, sb = a.std(ddof=1), b.std(ddof=1)
    se = r * math.sqrt(sa**2 / (a.size * ma**2) + sb**2 / (b.size * mb**2))
    p = stats.ttest_ind(a, b, equal_var=False).pvalue if (sa > 0 or sb > 0) else math.nan
    return float(r), float(se), float(p)


def run_study(out_dir: str | Path, base: Scenario | None = None, force: bool = False,
              runner: Callable | None = None, progress=None, routes=("straight", "diverging"), seeds=(0,),
              traction_scales=()) -> list[dict]:
    """Run the study into ``out_dir/<case>/`` and write ``study.csv`` and ``study.md``.

    Each (route, model, traction factor) is run once per seed; its row gives the mean maximum depth
    with the standard deviation over the seeds, and the traction model's row the ratio traction /
    traditional with its standard error and whether the difference is significant (Welch, p < 0.05).
    """
    runner = runner or run_scenario
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple, list[dict]] = {}
    targets: dict[tuple, float] = {}
    for route, model, scale, seed, sc in study_cases(base, routes, seeds, traction_scales):
        summ = _run_or_reuse(runner, sc, out / case_dir(route, model, scale, seed), force, progress)
        groups.setdefault((route, model, scale), []).append(summ)
        targets[(route, model, scale)] = float(sc["run.tonnage_Mt"])
    rows = []
    for (route, model, scale), summs in groups.items():
        sec = PAPER_VALUES[route]["section"]
        ss = [sm["sections"][sec] for sm in summs]
        # the paper measured and modelled the rail the section is named after (its switch rail): the
        # study compares that rail, not the section's maximum over its rails
        depths = [_named(s, "max_depth_named_rail_mm", "max_depth_mm") for s in ss]
        mean, sd = ensemble_stats(depths)
        # the band of the rail component that holds the maximum (a combined section's overall band
        # would join the switch rail's and the stock rail's)
        ranges = [_band_of_named(s) for s in ss]
        ranges = [r for r in ranges if r]
        rates = [_named(s, "wear_rate_named_rail_mm_per_Mt", "wear_rate_mm_per_Mt") for s in ss]
        nrate = min(len(r) for r in rates)
        row = {
            "route": route, "model": model, "traction_scale": scale, "section": sec,
            "rail": f"{sec}/{ss[0]['named_rail']}" if "named_rail" in ss[0] else ss[0].get("max_depth_rail", sec),
            "tonnage_Mt": summs[0]["tonnage_Mt"],
            "n_seeds": len(ss), "max_depth_mm": mean, "max_depth_sd_mm": sd,
            "max_depth_by_seed_mm": " ".join(f"{d:.4f}" for d in depths),
            "wear_range_first_mm": ensemble_stats([r[0] for r in ranges])[0] if ranges else "",
            "wear_range_last_mm": ensemble_stats([r[1] for r in ranges])[0] if ranges else "",
            "wear_rates_mm_per_Mt": " ".join(f"{ensemble_stats([r[k] for r in rates])[0]:.5f}" for k in range(nrate)),
            "ratio_traction_to_traditional": "", "ratio_se": "", "welch_p": "", "difference_significant": "",
            "paper_model_max_depth_mm": PAPER_VALUES[route][f"{model}_mm"] if scale == 1.0 else "",
            "paper_measured_max_depth_mm": PAPER_VALUES[route]["measured_mm"],
            "n_updates": " ".join(str(s["n_updates"]) for s in ss),
            "run_time_s": sum(sm["run_time_s"] for sm in summs),
            # a seed whose run ended before the tonnage (its depth then belongs to a lower tonnage)
            "stopped_early": "; ".join(
                f"seed {i}: {sm['tonnage_Mt']:.2f} Mt ({sm.get('stopped_reason', '')})"
                for i, sm in enumerate(summs) if sm["tonnage_Mt"] < targets[(route, model, scale)] - 1e-6),
        }
        coast = groups.get((route, "traditional", 1.0))
        if model == "traction" and coast:
            other = [sm["sections"][sec]["max_depth_mm"] for sm in coast]
            r, se, p = ratio_with_uncertainty(depths, other)
            row.update({"ratio_traction_to_traditional": r, "ratio_se": se, "welch_p": p,
                        "difference_significant": ("" if p != p else ("yes" if p < 0.05 else "no"))})
        rows.append(row)
    write_csv(out / "study.csv", rows, FIELDS)
    (out / "study.md").write_text(study_markdown(rows))
    return rows


def _named(section_summary: dict, key: str, fallback: str):
    """The named rail's value ``key`` of a section summary, or ``fallback`` (summaries written before
    the named rail was recorded)."""
    return section_summary[key] if key in section_summary else section_summary[fallback]


def _band_of_named(section_summary: dict):
    """Wear band (mm) of the rail the section is named after (else of the component holding the
    maximum, else the section's band)."""
    comp = section_summary.get("named_rail") or section_summary.get("max_depth_rail", "").partition("/")[2]
    by = section_summary.get("wear_range_by_component_mm") or {}
    return by.get(comp) if comp in by else section_summary.get("wear_range_mm")


def _run_or_reuse(runner, sc: Scenario, run_dir: Path, force: bool, progress):
    """Run one case, or reuse a finished run of the same scenario, or resume an interrupted one."""
    if not force and (run_dir / "scenario.toml").exists():
        same = load_scenario(run_dir / "scenario.toml").values == sc.values
        if same and (run_dir / "summary.json").exists():
            return json.loads((run_dir / "summary.json").read_text())
        if same and has_checkpoint(run_dir / "checkpoint"):
            return runner(None, run_dir, resume=True, progress=progress)
    return runner(sc, run_dir, force=force, progress=progress)


def study_markdown(rows: list[dict]) -> str:
    """The study table as Markdown, ours (mean +- standard deviation over the seeds) beside the paper's;
    seeds whose run stopped before the tonnage are listed under it (their depth is of a lower tonnage)."""

    def num(v, fmt):
        return format(v, fmt) if isinstance(v, float) and v == v else ""

    lines = [
        "| route | model | section, rail | max depth (mm), mean ± sd (seeds) | paper model (mm) | "
        "paper measured (mm) | wear range (mm) | rates per 5 Mt (mm/Mt) | traction/traditional ± se (Welch p) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        model = r["model"] + ("" if r["traction_scale"] == 1.0 else f" x{r['traction_scale']:g}")
        ratio = ""
        if isinstance(r["ratio_traction_to_traditional"], float):
            ratio = f"{r['ratio_traction_to_traditional']:.3f}"
            if isinstance(r["ratio_se"], float) and r["ratio_se"] == r["ratio_se"]:
                ratio += f" ± {r['ratio_se']:.3f} (p = {r['welch_p']:.3g}, significant: {r['difference_significant']})"
        band = (f"{r['wear_range_first_mm']:.2f} .. {r['wear_range_last_mm']:.2f}"
                if isinstance(r["wear_range_first_mm"], float) else "none")
        lines.append(
            f"| {r['route']} | {model} | {r['rail']} | {r['max_depth_mm']:.4f} ± {r['max_depth_sd_mm']:.4f} "
            f"({r['n_seeds']}) | {num(r['paper_model_max_depth_mm'], '.4f')} | {r['paper_measured_max_depth_mm']:.4f} | "
            f"{band} | {r['wear_rates_mm_per_Mt']} | {ratio} |"
        )
    early = [f"- {r['route']} {r['model']}" + ("" if r["traction_scale"] == 1.0 else f" x{r['traction_scale']:g}")
             + f": stopped early, {r['stopped_early']}" for r in rows if r.get("stopped_early")]
    if early:
        lines += ["", "Runs that stopped before the tonnage (included in the mean with their last depth):", *early]
    return "\n".join(lines) + "\n"
