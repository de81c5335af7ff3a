"""Bias of the wear loop's update control under independent draws, against a closed form.

    python docs/update_control_bias.py

The saturating law of ``tests/unit/simulation/test_loop.py`` (one passage removes
``r0 shape / (1 + d / d0)``, so the peak depth after ``n`` passages is ``d0 (sqrt(1 + 2 r0 n / d0) - 1)``)
times an independent draw of 1.5 or 0.5 per engine call (mean 1, seeded by the call's
``update_index``), 30 Mt, a 0.001 mm step; per control, the relative error of the 30 Mt depth against
the law at the mean rate, mean and standard error over eight seeds. Prints the figures of
``docs/decisions/wear-loop.md`` ("Following the contact"), so they are not typed.
"""

from __future__ import annotations

import statistics

import numpy as np

from turnout_wear.profiles import Profile
from turnout_wear.simulation.loop import PassageWear, run_loop
from turnout_wear.simulation.state import ComponentState, SectionState

R0, D0 = 2e-8, 2e-4
N = 30e6 / 850


class Draws:
    """The saturating law on a flat rail times an independent 1.5 / 0.5 draw per ``update_index``."""

    def __init__(self, seed: int):
        self.seed = seed

    def wear_per_passage(self, secs, update_index=0):
        f = 1.5 if np.random.default_rng([self.seed, update_index]).random() < 0.5 else 0.5
        out = {}
        for sec in secs:
            c = sec.components[0]
            shape = np.clip(1 - (c.base.y / 0.01) ** 2, 0, None)
            out[sec.name] = [f * R0 / (1 + c.depth.max() / D0) * shape]
        return PassageWear(out, {"wear": 0.0})


def _rail() -> list[SectionState]:
    y = np.linspace(-0.035, 0.035, 71)
    return [SectionState("a", 1.0, "right", [ComponentState.new(Profile(y, np.zeros_like(y), "rail", "flat"))])]


def error(seed: int, **kw) -> float:
    res = run_loop(Draws(seed), _rail(), tonnage_Mt=30.0, train_mass_t=850.0, update_step=1e-6,
                   snapshot_every_Mt=5.0, max_updates=100_000, **kw)
    exact = D0 * (np.sqrt(1 + 2 * R0 * N / D0) - 1)
    return (res.sections[0].max_depth - exact) / exact


def main() -> None:
    cases = [
        ("no window (rate_window 1)", dict(rate_window=1)),
        ("cut, bound 2 steps (the default), window 4", dict(rate_window=4, max_overshoot=2.0)),
        ("cut, bound 1 step, window 3", dict(rate_window=3, max_overshoot=1.0)),
        ("cut, bound 1 step, window 4", dict(rate_window=4, max_overshoot=1.0)),
        ("substep, bound 2 steps, window 4", dict(rate_window=4, max_overshoot=2.0, update_control="substep")),
        ("substep, bound 1 step, window 3", dict(rate_window=3, max_overshoot=1.0, update_control="substep")),
        ("substep, bound 1 step, window 4", dict(rate_window=4, max_overshoot=1.0, update_control="substep")),
    ]
    print("| update control | error of the 30 Mt depth (mean ± se over 8 seeds) |")
    print("|---|---:|")
    for name, kw in cases:
        e = [error(seed, **kw) for seed in range(8)]
        print(f"| {name} | {100 * statistics.fmean(e):+.1f} ± {100 * statistics.stdev(e) / np.sqrt(len(e)):.1f} % |")


if __name__ == "__main__":
    main()
