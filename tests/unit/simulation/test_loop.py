"""The wear loop's bookkeeping against closed forms (engines with analytic wear laws)."""

import numpy as np
import pytest

from turnout_wear.profiles import Profile
from turnout_wear.simulation.loop import PassageWear, has_checkpoint, run_loop
from turnout_wear.simulation.state import ComponentState, SectionState


def flat_rail():
    y = np.linspace(-0.035, 0.035, 71)
    return Profile(y, np.zeros_like(y), "rail", "flat")


def sections():
    return [SectionState("a", 1.0, "right", [ComponentState.new(flat_rail(), "stock")]),
            SectionState("b", 2.0, "right", [ComponentState.new(flat_rail(), "stock")])]


class SaturatingEngine:
    """Wear per passage r0 * shape / (1 + d/d0): a contact that spreads as the rail wears.

    The depth at the peak then obeys dd/dn = r0 / (1 + d/d0), whose solution is
    d(n) = d0 (sqrt(1 + 2 r0 n / d0) - 1). Section "b" wears half as fast; outside |y| < 10 mm nothing.
    """

    def __init__(self, r0=2e-8, d0=2e-4):
        self.r0, self.d0 = r0, d0
        self.calls = 0

    def wear_per_passage(self, secs, update_index=0):
        self.calls += 1
        out = {}
        for sec in secs:
            c = sec.components[0]
            shape = np.clip(1 - (c.base.y / 0.01) ** 2, 0, None)
            rate = (1.0 if sec.name == "a" else 0.5) * self.r0 / (1 + c.depth.max() / self.d0)
            out[sec.name] = [rate * shape]
        return PassageWear(out, {"wear": 0.0})

    def exact(self, n, factor=1.0):
        r0 = factor * self.r0
        return self.d0 * (np.sqrt(1 + 2 * r0 * n / self.d0) - 1)


class Recorder:
    """Any engine, recording the ``update_index`` of every call in ``indices``."""

    def __init__(self, engine):
        self.engine, self.indices = engine, []

    def wear_per_passage(self, secs, update_index=0):
        self.indices.append(update_index)
        return self.engine.wear_per_passage(secs, update_index)


def run(engine, step, tonnage=30.0, **kw):
    return run_loop(engine, sections(), tonnage_Mt=tonnage, train_mass_t=850.0, update_step=step,
                    snapshot_every_Mt=5.0, max_updates=10_000, **kw)


def test_constant_rate_is_exact_for_any_step():
    class Constant(SaturatingEngine):
        def wear_per_passage(self, secs, update_index=0):
            return PassageWear({s.name: [np.full(s.components[0].depth.shape, 1e-8)] for s in secs})

    res = run(Constant(), 5e-5)
    n = 30e6 / 850
    assert res.tonnage_Mt == pytest.approx(30.0)
    assert res.sections[0].max_depth == pytest.approx(1e-8 * n, rel=1e-9)
    assert res.snapshot_tonnage == pytest.approx([0, 5, 10, 15, 20, 25, 30])


def test_update_step_converges_to_closed_form_first_order():
    n = 30e6 / 850
    errs = []
    for step in (1e-4, 5e-5, 2.5e-5):
        eng = SaturatingEngine()
        res = run(eng, step)
        errs.append(abs(res.sections[0].max_depth - eng.exact(n)))
    # explicit accumulation between updates is a first-order (Euler) scheme in the update step
    assert errs[0] > errs[1] > errs[2]
    assert errs[0] / errs[1] == pytest.approx(2.0, rel=0.25)
    assert errs[2] / eng.exact(n) < 0.03  # 2.2 % at 0.025 mm steps on a 0.37 mm depth


def test_snapshots_are_at_exact_tonnages_and_monotone():
    eng = SaturatingEngine()
    res = run(eng, 5e-5)
    assert res.snapshot_tonnage == pytest.approx([0, 5, 10, 15, 20, 25, 30])
    peaks = [max(d[0].max() for d in [snap]) for snap in res.snapshot_depth["a"]]
    assert np.all(np.diff(peaks) > 0)
    for k, t in enumerate(res.snapshot_tonnage):
        # each snapshot lies on the piecewise-linear path within one update step of the exact law
        assert abs(peaks[k] - eng.exact(t * 1e6 / 850)) < 5e-5
    # no wear where the engine never put any
    far = np.abs(res.sections[0].components[0].base.y) > 0.0101
    assert np.all(res.sections[0].components[0].depth[far] == 0)
    # the slower section: the same law with half the rate
    assert res.sections[1].max_depth == pytest.approx(eng.exact(30e6 / 850, 0.5), rel=0.05)


def test_resume_gives_identical_result(tmp_path):
    full = run(SaturatingEngine(), 5e-5)
    # interrupt: stop after a few updates by limiting tonnage, checkpointing; then resume to the end
    ck = tmp_path / "ck"
    run_loop(SaturatingEngine(), sections(), tonnage_Mt=30.0, train_mass_t=850.0, update_step=5e-5,
             snapshot_every_Mt=5.0, max_updates=3, checkpoint_dir=ck)
    assert has_checkpoint(ck)
    resumed = run(SaturatingEngine(), 5e-5, checkpoint_dir=ck, resume=True)
    assert resumed.n_updates == full.n_updates
    np.testing.assert_array_equal(resumed.sections[0].components[0].depth, full.sections[0].components[0].depth)
    assert resumed.snapshot_tonnage == full.snapshot_tonnage


def test_worn_profile_moves_inward_by_depth():
    c = ComponentState.new(flat_rail())
    c.add(np.full(c.depth.shape, 3e-4))
    np.testing.assert_allclose(c.current().z, -3e-4)
    with pytest.raises(ValueError):
        c.add(-np.ones(c.depth.shape))


def test_wear_at_a_corner_leaves_a_valid_profile():
    """Moving the points of a step's convex corner inward along their normals makes the two faces cross
    (a swallowtail); the worn profile is its outer boundary, and away from the corner every face has
    moved inward by the depth."""
    from turnout_wear.simulation.state import untangle

    # a step down: flat at z = 0 for y < 0, a vertical wall, flat again at z = -10 mm
    y1 = np.linspace(-0.02, 0.0, 201)
    z2 = np.linspace(0.0, -0.01, 101)[1:]
    y3 = np.linspace(0.0, 0.02, 201)[1:]
    y = np.r_[y1, np.zeros(z2.size), y3]
    z = np.r_[np.zeros(y1.size), z2, np.full(y3.size, -0.01)]
    p = Profile(y, z, "rail", "step")
    c = ComponentState.new(p)
    c.add(np.full(c.depth.shape, 5e-4))
    worn = c.current()  # must not raise: loops removed
    assert worn.n_points < c.base.n_points
    # far from the corners the surface moved down by the depth
    assert float(worn.z_at(-0.015)) == pytest.approx(-5e-4, abs=1e-9)
    assert float(worn.z_at(0.015)) == pytest.approx(-0.0105, abs=1e-9)
    yy, zz = untangle(np.array([0.0, 1.0, 2.0, 1.5, 3.0]) * 0.01, np.array([0.0, 0.0, 0.0, 0.0, 0.001]))
    assert yy.size == 4


def test_contact_loss_ends_the_run_with_its_results():
    """Worn rails that no longer guide the wheels end the run with that reason, keeping what was
    computed: the depth up to the last update (a constant rate, so exactly rate x passages) as the
    final snapshot."""
    from turnout_wear.errors import ContactLossError

    rate = 1e-8

    class Derails:
        calls = 0

        def wear_per_passage(self, secs, update_index=0):
            self.calls += 1
            if self.calls == 4:
                raise ContactLossError("wheelset left the contact table", 4.97, 8.1, "car4_ws3_left")
            return PassageWear({s.name: [np.full(s.components[0].depth.shape, rate)] for s in secs})

    res = run(Derails(), 5e-5)
    assert res.n_updates == 3
    assert res.stopped_reason.startswith("stopped at") and "car4_ws3_left" in res.stopped_reason
    n = 3 * 5e-5 / rate
    assert res.tonnage_Mt == pytest.approx(n * 850e-6)
    assert res.snapshot_tonnage[-1] == pytest.approx(res.tonnage_Mt)
    assert res.snapshot_depth["a"][-1][0].max() == pytest.approx(3 * 5e-5, rel=1e-9)


class NoisyEngine(SaturatingEngine):
    """The saturating law times a draw that alternates 1.5, 0.5, 1.5, ... (a passage ensemble sampled
    one draw per call, mean 1)."""

    def wear_per_passage(self, secs, update_index=0):
        pw = super().wear_per_passage(secs, update_index)
        f = 1.5 if update_index % 2 == 0 else 0.5
        return PassageWear({k: [f * a for a in v] for k, v in pw.depth.items()}, pw.timings)


def test_rate_window_one_applies_each_calls_own_wear():
    """Window 1 is the unaveraged loop: every interval applies its own call's depth, exactly the step
    on the deepest section (closed form: passages = step / peak depth per passage of that call)."""
    eng = NoisyEngine()
    res = run(eng, 5e-5, tonnage=3.0, rate_window=1)
    r0 = [rec for rec in res.history if rec.tonnage_end_Mt < 3.0 - 1e-9]
    for rec in r0:
        assert rec.passages * rec.max_depth_per_passage_m == pytest.approx(5e-5, rel=1e-12)


def test_rate_window_averages_the_draws_and_converges_to_the_mean_law():
    """Why the window exists. With draws alternating 1.5 / 0.5 (mean 1) an interval sized by its own
    draw takes exactly one step: a fast draw gets a short interval, a slow draw a long one, so the loop
    runs at the draws' harmonic mean rate 1 / mean(1 / f) = 0.75 whatever the step (closed form: the
    saturating law at 0.75 r0). Sized by the mean rate of a window of 2, 4 or 8 calls, it converges
    to the law at the arithmetic mean rate (closed form at r0): within 3 % at a 0.0125 mm step, and
    closer than at 0.05 mm."""
    n = 30e6 / 850
    eng = SaturatingEngine()
    w1 = run(NoisyEngine(), 1.25e-5, rate_window=1).sections[0].max_depth
    assert w1 == pytest.approx(eng.exact(n, factor=0.75), rel=0.03)
    for m in (2, 4, 8):
        coarse, fine = (abs(run(NoisyEngine(), st, rate_window=m).sections[0].max_depth - eng.exact(n))
                        for st in (5e-5, 1.25e-5))
        assert fine / eng.exact(n) < 0.03 and fine < coarse


def test_no_interval_wears_more_than_the_overshoot_and_the_cap_holds():
    from turnout_wear.simulation.loop import OVERSHOOT

    res = run(NoisyEngine(), 5e-5, rate_window=3, max_interval_Mt=0.5)
    for rec in res.history:
        assert (rec.tonnage_end_Mt - rec.tonnage_start_Mt) <= 0.5 + 1e-9
        assert rec.passages * rec.max_depth_per_passage_m <= OVERSHOOT * 5e-5 * (1 + 1e-9)


class IIDEngine(SaturatingEngine):
    """The saturating law times an independent draw per ``update_index``: ``hi`` with probability
    ``p``, else ``lo`` (seeded by ``(seed, update_index)``, so a repeated index repeats its draw, as the
    multibody passages do)."""

    def __init__(self, seed=0, hi=1.5, lo=0.5, p=0.5):
        super().__init__()
        self.seed, self.hi, self.lo, self.p = seed, hi, lo, p

    def mean_factor(self):
        return self.p * self.hi + (1 - self.p) * self.lo

    def wear_per_passage(self, secs, update_index=0):
        pw = super().wear_per_passage(secs, update_index)
        f = self.hi if np.random.default_rng([self.seed, update_index]).random() < self.p else self.lo
        return PassageWear({k: [f * a for a in v] for k, v in pw.depth.items()}, pw.timings)


@pytest.mark.parametrize("overshoot", [1.0, 2.0, 3.5])
def test_no_interval_wears_more_than_max_overshoot_steps(overshoot):
    """``max_overshoot`` bounds every interval's largest profile change, and the bound is reached:
    draws of 4 times the mean (one in five) against a window of 8 would change a profile by up to
    5.6 steps."""
    res = run(IIDEngine(hi=4.0, lo=0.25, p=0.2), 5e-6, rate_window=8, max_overshoot=overshoot)
    applied = [rec.passages * rec.max_depth_per_passage_m for rec in res.history]
    assert max(applied) <= overshoot * 5e-6 * (1 + 1e-9)
    assert max(applied) == pytest.approx(overshoot * 5e-6, rel=1e-9)


class SwitchingContactEngine(SaturatingEngine):
    """A contact that moves to whichever section stands higher: constant wear ``r0 * shape`` on the
    section with the smaller peak depth ("a" on a tie), none on the other. Exactly (the continuous limit,
    Filippov's sliding solution) both sections then wear at ``r0 / 2`` each once level, so from new
    rails the depth after ``n`` passages is ``r0 n / 2`` on both."""

    def wear_per_passage(self, secs, update_index=0):
        d = {s.name: s.components[0].depth.max() for s in secs}
        hit = min(d, key=lambda k: (d[k], k))
        out = {}
        for sec in secs:
            c = sec.components[0]
            shape = np.clip(1 - (c.base.y / 0.01) ** 2, 0, None)
            out[sec.name] = [(self.r0 if sec.name == hit else 0.0) * shape]
        return PassageWear(out, {"wear": 0.0})


def test_a_switching_contact_is_followed_to_within_max_overshoot_steps():
    """The diverging route's difficulty in closed form: the wear jumps from section to section as the
    contact moves. The interval starts with the contact on the lower section and changes it by at
    most ``max_overshoot`` steps, and the two depths always sum to the exact ``r0 n``, so the largest
    depth stays within half that many steps above the exact ``r0 n / 2`` (sampled along the whole run by
    snapshots every 0.05 Mt). Sized by a window's mean rate (half the rate of the section in contact),
    the default lets an interval wear it by more than one step; the strict criterion (1) follows the
    contact more closely, and halving the step halves the error."""
    err = {}
    for step in (5e-5, 2.5e-5):
        for overshoot in (1.0, 2.0):
            eng = SwitchingContactEngine()
            res = run_loop(eng, sections(), tonnage_Mt=30.0, train_mass_t=850.0, update_step=step,
                           snapshot_every_Mt=0.05, max_updates=10_000, rate_window=4, max_overshoot=overshoot)
            assert res.tonnage_Mt == pytest.approx(30.0)
            excess = []
            for k, t in enumerate(res.snapshot_tonnage):
                depths = [res.snapshot_depth[name][k][0].max() for name in ("a", "b")]
                exact = eng.r0 * (t / 850e-6) / 2
                assert sum(depths) == pytest.approx(2 * exact, rel=1e-9, abs=1e-15)
                excess.append(max(depths) - exact)
            err[step, overshoot] = max(excess)
            assert err[step, overshoot] <= overshoot * step / 2 * (1 + 1e-9)
    assert err[5e-5, 2.0] > 0.6 * 5e-5 and err[5e-5, 1.0] < 0.75 * err[5e-5, 2.0]
    assert err[2.5e-5, 1.0] == pytest.approx(err[5e-5, 1.0] / 2, rel=0.05)


def test_max_overshoot_below_one_step_is_refused():
    for bad in (0.5, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="max_overshoot"):
            run(SaturatingEngine(), 5e-5, max_overshoot=bad)


# ------------------------------------------------------------------ sub-steps with the same draw
@pytest.mark.parametrize("window", [3, 4])
def test_substeps_are_unbiased_where_cutting_is_not(window):
    """Independent draws of 1.5 or 0.5 times the saturating law (mean 1), one step of 0.001 mm at most
    per update, eight seeds (their mean's standard error is 0.3-0.6 %). Cutting the interval of a draw
    above the window's mean makes the interval depend on the draw: the loop wears about 10 % slower than
    the closed form at the mean rate (the default ``max_overshoot = 2`` about 5 %, measured the same way).
    Running the interval in sub-steps with the same draw, sized by the draws before it, is within 2 % of
    it, and no update changes a section by more than one step."""
    n = 30e6 / 850
    exact = SaturatingEngine().exact(n)
    err = {}
    for control in ("cut", "substep"):
        e = []
        for seed in range(8):
            res = run(IIDEngine(seed), 1e-6, rate_window=window, max_overshoot=1.0, update_control=control)
            for rec in res.history:
                assert rec.passages * rec.max_depth_per_passage_m <= 1e-6 * (1 + 1e-9)
            e.append((res.sections[0].max_depth - exact) / exact)
        err[control] = float(np.mean(e))
    assert abs(err["substep"]) < 0.02
    assert err["cut"] < -0.05


def test_substeps_simulate_the_same_draw_again_and_number_the_draws():
    eng = Recorder(IIDEngine())
    res = run(eng, 5e-6, tonnage=10.0, rate_window=4, max_overshoot=1.0, update_control="substep")
    assert eng.indices == [rec.draw for rec in res.history]
    distinct = list(dict.fromkeys(eng.indices))
    assert distinct == list(range(len(distinct))) and len(eng.indices) > len(distinct)
    # a draw is continued exactly while its interval is unfinished, and the last interval is finished
    for a, b in zip(res.history, res.history[1:]):
        assert (b.draw == a.draw) == (a.plan_left > 0.0)
    assert res.history[-1].plan_left == 0.0 and res.tonnage_Mt == pytest.approx(10.0)


def test_substeps_keep_the_cap_on_a_draws_interval_and_the_floor_on_each_substep():
    eng = IIDEngine(hi=4.0, lo=0.25, p=0.2)
    res = run(eng, 5e-6, rate_window=4, max_overshoot=1.0, update_control="substep",
              min_interval_Mt=0.3, max_interval_Mt=2.0)
    per_draw: dict[int, float] = {}
    for rec in res.history:
        width = rec.tonnage_end_Mt - rec.tonnage_start_Mt
        per_draw[rec.draw] = per_draw.get(rec.draw, 0.0) + width
        # shorter than the floor only where the draw's interval (or the run) ends
        assert width >= 0.3 - 1e-9 or rec.plan_left == 0.0
    assert max(per_draw.values()) <= 2.0 + 1e-9
    assert any(rec.plan_left > 0.0 for rec in res.history)


def test_a_continued_draw_that_no_longer_wears_runs_the_rest_of_its_interval_without_wear():
    """The contact can leave a section within a draw's interval: the continued draw then wears nothing,
    the rest of its interval passes without wear, and the next update draws new passages (the run does
    not stop as when a new draw wears nothing)."""
    class LosesContactOnce(IIDEngine):
        def __init__(self):
            super().__init__(hi=4.0, lo=0.25, p=0.2)
            self.seen, self.zeroed = set(), None

        def wear_per_passage(self, secs, update_index=0):
            pw = super().wear_per_passage(secs, update_index)
            if update_index in self.seen and self.zeroed is None:
                self.zeroed = update_index
                return PassageWear({k: [0.0 * a for a in v] for k, v in pw.depth.items()}, pw.timings)
            self.seen.add(update_index)
            return pw

    eng = LosesContactOnce()
    res = run(eng, 5e-6, tonnage=10.0, rate_window=4, max_overshoot=1.0, update_control="substep")
    k = next(i for i, rec in enumerate(res.history) if rec.max_depth_per_passage_m == 0.0)
    before, zero, after = res.history[k - 1], res.history[k], res.history[k + 1]
    assert zero.draw == before.draw == eng.zeroed and before.plan_left > 0.0
    assert zero.passages == pytest.approx(before.plan_left, rel=1e-12) and zero.plan_left == 0.0
    assert after.draw == zero.draw + 1 and after.max_depth_per_passage_m > 0.0
    assert res.tonnage_Mt == pytest.approx(10.0) and res.stopped_reason == "tonnage reached"


def test_substep_follows_a_switching_contact_as_strictly_as_cutting():
    eng = SwitchingContactEngine()
    res = run_loop(eng, sections(), tonnage_Mt=30.0, train_mass_t=850.0, update_step=5e-5,
                   snapshot_every_Mt=0.05, max_updates=10_000, rate_window=4, max_overshoot=1.0,
                   update_control="substep")
    for k, t in enumerate(res.snapshot_tonnage):
        depths = [res.snapshot_depth[name][k][0].max() for name in ("a", "b")]
        assert max(depths) - eng.r0 * (t / 850e-6) / 2 <= 5e-5 / 2 * (1 + 1e-9)


def test_resume_in_the_middle_of_a_draw_repeats_the_uninterrupted_run(tmp_path):
    kw = dict(rate_window=4, max_overshoot=1.0, update_control="substep")
    full = run(IIDEngine(), 2.5e-6, tonnage=5.0, **kw)
    mid = [i for i, rec in enumerate(full.history) if rec.plan_left > 0.0]
    assert len(mid) >= 3 and mid[2] >= 4  # past the first draws: the window is full
    for stop in (mid[0] + 1, mid[2] + 1):
        d = tmp_path / f"ck{stop}"
        first = run_loop(IIDEngine(), sections(), tonnage_Mt=5.0, train_mass_t=850.0, update_step=2.5e-6,
                         snapshot_every_Mt=5.0, max_updates=stop, checkpoint_dir=d, **kw)
        assert first.history[-1].plan_left > 0.0
        res = run_loop(IIDEngine(), sections(), tonnage_Mt=5.0, train_mass_t=850.0, update_step=2.5e-6,
                       snapshot_every_Mt=5.0, max_updates=10_000, checkpoint_dir=d, resume=True, **kw)
        assert np.array_equal(res.sections[0].components[0].depth, full.sections[0].components[0].depth)
        assert [r.draw for r in res.history] == [r.draw for r in full.history]


def test_unknown_update_control_and_substeps_with_heun_are_refused():
    with pytest.raises(ValueError, match="update_control"):
        run(SaturatingEngine(), 5e-5, update_control="split")
    with pytest.raises(ValueError, match="Euler"):
        run(SaturatingEngine(), 5e-5, update_control="substep", scheme="heun")


def test_resume_with_a_rate_window_repeats_the_uninterrupted_run(tmp_path):
    full = run(NoisyEngine(), 5e-5, tonnage=5.0, rate_window=3)
    d = tmp_path / "ck"
    first = run_loop(NoisyEngine(), sections(), tonnage_Mt=5.0, train_mass_t=850.0, update_step=5e-5,
                     snapshot_every_Mt=5.0, max_updates=1, checkpoint_dir=d, rate_window=3)
    assert "max_updates" in first.stopped_reason and full.n_updates > 2
    res = run_loop(NoisyEngine(), sections(), tonnage_Mt=5.0, train_mass_t=850.0, update_step=5e-5,
                   snapshot_every_Mt=5.0, max_updates=10_000, checkpoint_dir=d, resume=True, rate_window=3)
    assert np.array_equal(res.sections[0].components[0].depth, full.sections[0].components[0].depth)
    assert res.n_updates == full.n_updates


# ------------------------------------------------------------------------------ Heun's update scheme
def test_heun_scheme_converges_to_the_closed_form_second_order():
    """The trapezoidal predictor-corrector on the saturating law: halving the step divides the error
    by about 4 (second order), against 2 for Euler, and its error at the coarsest step is below
    Euler's at the finest."""
    n = 30e6 / 850
    errs, euler_fine = [], None
    for step in (2e-4, 1e-4, 5e-5):
        eng = SaturatingEngine()
        errs.append(abs(run(eng, step, scheme="heun").sections[0].max_depth - eng.exact(n)))
    eng = SaturatingEngine()
    euler_fine = abs(run(eng, 5e-5).sections[0].max_depth - eng.exact(n))
    assert errs[0] > errs[1] > errs[2]
    assert errs[0] / errs[1] > 3.0 and errs[1] / errs[2] > 3.0
    assert errs[0] < euler_fine


def test_heun_scheme_makes_two_calls_per_update_and_numbers_them():
    eng = Recorder(SaturatingEngine())
    res = run(eng, 5e-5, tonnage=5.0, scheme="heun")
    assert eng.indices == list(range(2 * res.n_updates))


class CorrectorBurstEngine(SaturatingEngine):
    """The saturating law times 0.25 on Heun's predictor calls (even indices) and 4 on its correctors
    (odd): the mean of an update's two calls is far above its predictor's draw."""

    def wear_per_passage(self, secs, update_index=0):
        pw = super().wear_per_passage(secs, update_index)
        f = 0.25 if update_index % 2 == 0 else 4.0
        return PassageWear({k: [f * a for a in v] for k, v in pw.depth.items()}, pw.timings)


def test_heun_scheme_holds_the_overshoot_and_the_cap():
    """No interval changes a profile by more than OVERSHOOT steps, also where the corrector's draw is
    16 times the predictor's (the interval sized by the predictor is shortened again), and no interval
    exceeds the cap; the history records the applied mean's peak and the passages applied."""
    from turnout_wear.simulation.loop import OVERSHOOT

    for engine, cap, window in ((NoisyEngine(), 0.5, 3), (CorrectorBurstEngine(), 0.5, 3),
                                (CorrectorBurstEngine(), 1e9, 1)):
        res = run(engine, 5e-5, rate_window=window, max_interval_Mt=cap, scheme="heun")
        applied = [rec.passages * rec.max_depth_per_passage_m for rec in res.history]
        for rec, a in zip(res.history, applied, strict=True):
            assert (rec.tonnage_end_Mt - rec.tonnage_start_Mt) <= cap + 1e-9
            assert a <= OVERSHOOT * 5e-5 * (1 + 1e-9)
    # sized by the predictor alone (window 1) and without the cap, the bursting corrector's re-cap is
    # what binds: intervals of exactly OVERSHOOT steps
    assert sum(abs(a - OVERSHOOT * 5e-5) < 1e-12 * OVERSHOOT * 5e-5 for a in applied[:-1]) >= len(applied) // 2


def test_heun_scheme_keeps_the_floor_and_ends_its_last_interval_at_the_target():
    """The floor on the interval wins over the re-cap, as for Euler: no interval but the last is
    shorter than 6 Mt, although the bursting corrector then changes the profiles by more than
    OVERSHOOT steps; and the last interval's corrector is evaluated at the target: an engine that
    records the depth of the profiles it sees never sees more than the final depth."""
    from turnout_wear.simulation.loop import OVERSHOOT

    res = run(CorrectorBurstEngine(), 5e-5, min_interval_Mt=6.0, scheme="heun")
    widths = [rec.tonnage_end_Mt - rec.tonnage_start_Mt for rec in res.history]
    assert min(widths[:-1]) >= 6.0 - 1e-9 and res.tonnage_Mt == pytest.approx(30.0)
    assert any(rec.passages * rec.max_depth_per_passage_m > 1.5 * OVERSHOOT * 5e-5 for rec in res.history)

    class Seeing(SaturatingEngine):
        def __init__(self):
            super().__init__()
            self.peaks = []

        def wear_per_passage(self, secs, update_index=0):
            self.peaks.append(secs[0].components[0].depth.max())
            return super().wear_per_passage(secs, update_index)

    eng = Seeing()
    res = run(eng, 1e-4, tonnage=29.0, scheme="heun")
    assert res.tonnage_Mt == pytest.approx(29.0)
    # the last corrector saw the Euler prediction over exactly the traffic left to the target
    last = res.history[-1]
    d0 = eng.peaks[-2]
    expected = d0 + eng.r0 / (1 + d0 / eng.d0) * (29.0 - last.tonnage_start_Mt) / 850e-6
    assert eng.peaks[-1] == pytest.approx(expected, rel=1e-9)


def test_heun_corrector_failure_stops_before_the_interval_with_the_sections_untouched():
    """A contact loss on the profiles an interval predicts ends the run at the interval's start: the
    depths are the previous updates' (a constant rate: exactly 2 steps) and the corrector's trial
    profiles are not kept."""
    from turnout_wear.errors import ContactLossError

    rate = 1e-8

    class DerailsOnPrediction:
        def wear_per_passage(self, secs, update_index=0):
            for sec in secs:
                sec.current_profiles()  # the worn profiles are cached, as the real engine does
            if update_index == 5:
                raise ContactLossError("wheelset left the contact table", 4.97, 8.1, "car1_ws1_left")
            return PassageWear({s.name: [np.full(s.components[0].depth.shape, rate)] for s in secs})

    res = run(DerailsOnPrediction(), 5e-5, scheme="heun")
    assert res.n_updates == 2 and "predicted" in res.stopped_reason
    assert res.sections[0].max_depth == pytest.approx(2 * 5e-5, rel=1e-9)
    assert np.abs(res.sections[0].components[0].current().z).max() == pytest.approx(2 * 5e-5, rel=1e-6)
    assert res.tonnage_Mt == pytest.approx(2 * 5e-5 / rate * 850e-6)


def test_resume_with_heun_repeats_the_uninterrupted_run(tmp_path):
    full = run(NoisyEngine(), 5e-5, tonnage=5.0, rate_window=3, scheme="heun")
    d = tmp_path / "ck"
    kw = dict(tonnage_Mt=5.0, train_mass_t=850.0, update_step=5e-5, snapshot_every_Mt=5.0,
              checkpoint_dir=d, rate_window=3, scheme="heun")
    first = run_loop(NoisyEngine(), sections(), max_updates=1, **kw)
    assert "max_updates" in first.stopped_reason and full.n_updates > 2
    res = run_loop(NoisyEngine(), sections(), max_updates=10_000, resume=True, **kw)
    assert np.array_equal(res.sections[0].components[0].depth, full.sections[0].components[0].depth)
    assert res.n_updates == full.n_updates


def test_unknown_scheme_is_refused():
    with pytest.raises(ValueError, match="scheme"):
        run(SaturatingEngine(), 5e-5, scheme="rk4")


def test_history_names_the_section_that_sets_each_interval():
    """Section "a" wears twice as fast as "b" in the saturating law: it sets every interval; with the
    rates swapped, "b" does."""
    res = run(SaturatingEngine(), 5e-5, tonnage=5.0)
    assert res.history and all(rec.max_section == "a" for rec in res.history)

    class Swapped(SaturatingEngine):
        def wear_per_passage(self, secs, update_index=0):
            pw = super().wear_per_passage(secs, update_index)
            return PassageWear({"a": pw.depth["b"], "b": pw.depth["a"]}, pw.timings)

    res = run(Swapped(), 5e-5, tonnage=5.0, scheme="heun")
    assert res.history and all(rec.max_section == "b" for rec in res.history)
