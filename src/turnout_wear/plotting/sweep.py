"""Figures of a sweep: each output against each varied scenario key.

Reads the combined Dataset of :func:`turnout_wear.simulation.sweep.combine`. For every output (maximum
depth, wear range, wear rate per snapshot interval) and every varied key one PNG is written, with one
panel per reported section. The varied key is on the horizontal axis (categorical for text values such
as model names); cases that share the values of the other keys are joined by a line, labelled by those
values. Failed cases (NaN) leave gaps.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from turnout_wear.plotting import subplots

#: Outputs drawn, with their axis label.
OUTPUTS = {
    "max_depth_mm": "maximum wear depth (mm)",
    "wear_range_mm": "wear range: first / last worn y (mm)",
    "wear_rate_mm_per_Mt": "wear rate per interval (µm/Mt)",
}


_STYLES = ("-", "--", ":", "-.")


def _by_case(ds, keys: list[str]):
    return ds if "case" in ds.dims else ds.stack(case=keys)


def _xpos(values: np.ndarray) -> tuple[np.ndarray, list[str] | None]:
    """Numeric values as they are; anything else as categories 0..n-1 in order of first appearance."""
    if values.dtype.kind in "fiu":
        return values.astype(float), None
    cats: list[str] = []
    for v in values:
        if str(v) not in cats:
            cats.append(str(v))
    return np.array([cats.index(str(v)) for v in values], float), cats


def _groups(st, key: str, keys: list[str]) -> dict[str, list[int]]:
    others = [k for k in keys if k != key]
    groups: dict[str, list[int]] = {}
    for i in range(st.sizes["case"]):
        label = ", ".join(f"{k.rpartition('.')[2]}={st[k].values[i]}" for k in others)
        groups.setdefault(label, []).append(i)
    return groups


def _series(st, output: str, sec_index: int, cases: list[int]):
    """(label suffix, values over ``cases``, line style) of one output for one section."""
    if output == "max_depth_mm":
        return [("", st["max_depth_mm"].values[sec_index, cases], "-")]
    if output == "wear_range_mm":
        return [("first", st["wear_range_first_mm"].values[sec_index, cases], "-"),
                ("last", st["wear_range_last_mm"].values[sec_index, cases], "--")]
    out = []
    rate = st["wear_rate_mm_per_Mt"].values  # (section, interval, case) after the transpose below
    a, b = st["interval_start_Mt"].values, st["interval_end_Mt"].values  # (interval, case)
    for k in range(rate.shape[1]):
        ok = np.isfinite(a[k, cases])
        if not ok.any():
            continue
        i0 = cases[int(np.argmax(ok))]
        out.append((f"{a[k, i0]:g}-{b[k, i0]:g} Mt", rate[sec_index, k, cases] * 1e3, _STYLES[k % len(_STYLES)]))
    return out


def plot_output_vs_key(ds, keys: list[str], output: str, key: str, path: Path) -> Path:
    """One figure: ``output`` against ``key``, one panel per section; returns ``path``."""
    st = _by_case(ds, keys).transpose("section", "interval", "case")
    x, cats = _xpos(np.asarray(st[key].values))
    sections = [str(s) for s in ds["section"].values]
    fig, axes = subplots(1, len(sections), figsize=(5.2 * len(sections), 4), squeeze=False)
    groups = _groups(st, key, keys)
    for j, (ax, sec) in enumerate(zip(axes[0], sections)):
        n_lines = 0
        for g, (glabel, cases) in enumerate(groups.items()):
            order = sorted(cases, key=lambda i: x[i])
            for suffix, y, style in _series(st, output, j, order):
                label = ", ".join(p for p in (glabel, suffix) if p) or None
                ax.plot(x[order], y, style, marker="o", color=f"C{g % 10}", label=label)
                n_lines += 1
        if cats is not None:
            ax.set_xticks(range(len(cats)), cats, rotation=20)
        ax.set_xlabel(key)
        ax.set_ylabel(OUTPUTS[output])
        ax.set_title(sec, fontsize=10)
        ax.grid(alpha=0.3)
        if 0 < n_lines <= 16 and any(h.get_label() and not h.get_label().startswith("_")
                                     for h in ax.get_lines()):
            ax.legend(fontsize=7)
    fig.suptitle(f"{ds.attrs.get('sweep_name', 'sweep')}: {output} against {key}", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return path


def plot_sweep(ds, keys: list[str] | None, directory: str | Path) -> list[Path]:
    """Write ``<output>_vs_<key>.png`` for every output of :data:`OUTPUTS` and every varied key."""
    keys = json.loads(ds.attrs["keys"]) if keys is None else keys
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    if ds.sizes.get("section", 0) == 0:
        return paths
    for output in OUTPUTS:
        for key in keys:
            name = f"{output}_vs_{key.replace('.', '-')}.png"
            paths.append(plot_output_vs_key(ds, keys, output, key, d / name))
    return paths
