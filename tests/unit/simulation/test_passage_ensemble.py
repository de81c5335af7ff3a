"""Varied passages of the multibody passage model: track irregularity realisations, seeded and reproducible.

The slow tests share one reduced run (straight route, worn sections every 3 m) made by ``build_run``:
its turnout and its new-profile contact tables (about 10 s each) do not depend on the irregularity or
the seed, so the engines made here for other ``dynamics`` keys reuse them; every passage is then one
4-car simulation (1.5 to 3 s on the shared machine).
"""

from __future__ import annotations

import copy
import dataclasses
import json

import numpy as np
import pytest
from scipy.stats import f as f_dist

from turnout_wear.dynamics.passages import PASSAGE_MODELS
from turnout_wear.dynamics.passages.multibody import MultibodyPassage
from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.engine import build_run
from turnout_wear.simulation.models import passage_parameters
from turnout_wear.simulation.scenario import default_scenario

BASE = {"turnout.route": "straight", "turnout.section_spacing_mm": 3000.0}
#: Single-realisation passages of the convergence test, and the group sizes compared.
M_PASSAGES = 16
GROUPS = (1, 2, 4)
#: Two-sided probability outside the accepted band of the convergence test.
ALPHA = 0.002


def _scenario(**over):
    return default_scenario().with_overrides({**BASE, **{f"dynamics.{k}": v for k, v in over.items()}})


@pytest.fixture(scope="module")
def base():
    """The default-irregularity run (german_low, seed 0) with its route tables built."""
    setup = build_run(_scenario())
    eng = setup.engine
    eng.passage.tables(eng.inputs, eng.passage_sections(setup.sections)[1])
    return setup


def _setup(base, **over):
    """The run of the reduced scenario with ``dynamics`` overrides: ``base``'s engine with the passage
    model of the overridden scenario (what ``build_run`` builds, without loading the turnout again),
    sharing the route's new-profile tables."""
    sc = _scenario(**over)
    eng = copy.copy(base.engine)
    eng.passage = PASSAGE_MODELS.build(sc["dynamics.model"], passage_parameters(sc))
    return dataclasses.replace(base, engine=eng)


def _depths(pw):
    return [d for name in sorted(pw.depth) for d in pw.depth[name]]


def _same(a, b) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(_depths(a), _depths(b), strict=True))


@pytest.mark.slow
def test_same_seed_is_bit_identical_and_seed_or_update_change_it(base):
    eng, secs = base.engine, base.sections
    w0 = eng.wear_per_passage(secs, update_index=0)
    seeds0 = list(eng.last_records.seeds)
    w0_again = eng.wear_per_passage(secs, update_index=0)
    assert _same(w0, w0_again)
    assert max(float(d.max()) for d in _depths(w0)) > 0
    # a fresh engine of the same scenario draws the same track
    fresh = _setup(base)
    assert _same(w0, fresh.engine.wear_per_passage(fresh.sections, update_index=0))
    assert list(fresh.engine.last_records.seeds) == seeds0 == [MultibodyPassage.realisation_seed(0, 0, 0)]
    # the next update and another base seed draw other track, so other wear
    w1 = eng.wear_per_passage(secs, update_index=1)
    assert list(eng.last_records.seeds) == [MultibodyPassage.realisation_seed(0, 1, 0)] != seeds0
    assert not _same(w0, w1)
    other = _setup(base, seed=1)
    assert not _same(w0, other.engine.wear_per_passage(other.sections, update_index=0))
    # the run metadata (summary.json "models") name the irregularity, the count and the seed rule
    m = base.models
    assert (m["irregularity"], m["realisations"], m["seed"]) == ("german_low", 1, 0)
    assert "SeedSequence([seed, k, r])" in m["seed_rule"]
    json.dumps(m)
    assert any("german_low" in n and "SeedSequence([0, update, realisation])" in n for n in base.notes)


@pytest.mark.slow
def test_irregularity_reaches_the_dynamics_and_y_is_relative_to_the_displaced_rails(base):
    from turnout_wear.contact.geometry import contact_points

    results = {}
    for kind in ("none", "german_low"):
        setup = base if kind == "german_low" else _setup(base, irregularity="none")
        eng = setup.engine
        recs = eng.passage.passes(eng.inputs, eng.passage_sections(setup.sections)[1], update_index=0)
        results[kind] = (recs.result, recs.wheels, list(recs.seeds))
    (ds0, p0, s0), (ds1, p1, s1) = results["none"], results["german_low"]
    assert s0 == [] and len(s1) == 1
    y0, y1 = ds0["ws_y_rel_mm"].values, ds1["ws_y_rel_mm"].values
    dy = np.nanmax(np.abs(y1 - y0))
    q0, q1 = float(ds0["Q_N"].std("time_s").mean()), float(ds1["Q_N"].std("time_s").mean())
    print(f"\nmax |y(german_low) - y(none)| = {dy:.2f} mm; mean std of wheel load Q: none {q0 / 1e3:.2f} kN, "
          f"german_low {q1 / 1e3:.2f} kN")
    assert dy > 1.0
    assert q1 > 1.5 * q0
    wy0 = np.array([wp.y for recs in p0 for pair in recs for wp in pair])
    wy1 = np.array([wp.y for recs in p1 for pair in recs for wp in pair])
    assert wy0.size and wy1.size and not np.array_equal(wy0, wy1)
    # WheelPass.y is relative to the displaced rails: the engine's contact search at y finds the points
    # the dynamics touched (y_rail); measured median mismatch 0.02 mm, 1.4 mm without the correction
    eng = base.engine
    err = []
    for ix, ps in enumerate(eng.passage_sections(base.sections)[1]):
        sec = ps.track
        for pair in p1[ix]:
            wc = contact_points(eng.wheelset, sec, float(np.clip(pair[0].y, -0.03, 0.03)), float(pair[0].psi))
            err += [min(abs(p.y_rail - c.y_rail) for p in wc.side(wp.side)) for wp in pair
                    for c in wp.contacts if wc.side(wp.side)]
    print(f"contact search at WheelPass.y vs the dynamics' contacts: median {np.median(err) * 1e3:.3f} mm")
    assert np.median(err) < 2e-4


@pytest.mark.slow
def test_mean_of_n_realisations_spreads_as_one_over_sqrt_n(base, monkeypatch):
    """The scalar of a passage: the mean lateral displacement (relative to the track) of the wheelsets
    at the worn sections. ``M_PASSAGES`` single realisations ``r = 0..M-1`` of update 0 (independent
    seeds) are grouped into disjoint groups of ``N`` consecutive ones; the standard deviation of the
    group means is compared with ``sigma_1 / sqrt(N)``.

    Statistical tolerance: with groups of ``N``, ``N s_N^2`` (between groups, ``M/N - 1`` degrees of
    freedom) over the pooled within-group variance (``M - M/N`` degrees of freedom) is F-distributed if
    the realisations are independent; the ratio ``s_N sqrt(N) / sigma_within`` must lie in the two-sided
    ``1 - ALPHA`` band of that distribution (with ``M = 16``: [0.26, 3.52] for N = 2, [0.09, 3.29]
    for N = 4); so must ``s_N / (sigma_1 / sqrt(N))``. Identical or strongly correlated realisations give a zero within-group spread and fail.
    The passages are seeded, so the test is deterministic.
    """
    # realisations 0 and 1 come from a passage with realisations = 2, the others one by one
    two = _setup(base, realisations=2)
    m2, eng = two.engine.passage, two.engine
    singles, seeds_all = [], []
    real = MultibodyPassage.realisation

    def spy(self, *args, **kw):
        recs, seed, res = real(self, *args, **kw)
        singles.append(recs)
        seeds_all.append(seed)
        return recs, seed, res

    monkeypatch.setattr(MultibodyPassage, "realisation", spy)
    psecs = eng.passage_sections(two.sections)[1]
    recs2 = m2.passes(eng.inputs, psecs, update_index=0).wheels
    assert seeds_all == [MultibodyPassage.realisation_seed(0, 0, r) for r in (0, 1)]
    # the passage of an update is exactly its realisations, each weighing 1/2
    for ix in range(len(psecs)):
        assert [wp.y for pair in recs2[ix] for wp in pair] == [
            wp.y for recs in singles for pair in recs[ix] for wp in pair]
        assert all(wp.weight == 0.5 for pair in recs2[ix] for wp in pair)
    tables = m2.tables(eng.inputs, psecs)
    for r in range(2, M_PASSAGES):
        m2.realisation(eng.inputs, tables, psecs, 0, r)
    assert len(set(seeds_all)) == M_PASSAGES
    s = np.array([np.mean([pair[0].y for sec in recs for pair in sec]) * 1e3 for recs in singles])
    sigma1 = float(np.std(s, ddof=1))
    print(f"\nmean lateral displacement of {M_PASSAGES} passages (mm): {np.round(s, 3)}; sigma_1 = {sigma1:.3f} mm")
    for n in GROUPS:
        g = s.reshape(-1, n)
        sd = float(np.std(g.mean(axis=1), ddof=1))
        if n == 1:
            assert sd == pytest.approx(sigma1)
            print(f"N = 1: sd of means {sd:.3f} mm")
            continue
        within = float(np.sqrt(np.sum((g - g.mean(axis=1, keepdims=True)) ** 2) / (s.size - g.shape[0])))
        d1, d2 = g.shape[0] - 1, s.size - g.shape[0]
        lo, hi = np.sqrt(f_dist.ppf([ALPHA / 2, 1 - ALPHA / 2], d1, d2))
        ratio = sd * np.sqrt(n) / within
        print(f"N = {n}: sd of means {sd:.3f} mm, sigma_1/sqrt(N) {sigma1 / np.sqrt(n):.3f} mm, "
              f"sd*sqrt(N)/sigma_within = {ratio:.2f} (accepted {lo:.2f} .. {hi:.2f})")
        assert lo < ratio < hi
        assert lo < sd / (sigma1 / np.sqrt(n)) < hi


def test_irregularity_and_realisations_are_validated_when_read(tmp_path):
    with pytest.raises(ScenarioError, match="german_low") as exc:
        _scenario(irregularity="german_lo")
    assert exc.value.field == "dynamics.irregularity"
    with pytest.raises(ScenarioError) as exc:
        _scenario(irregularity=str(tmp_path / "missing.csv"))
    assert exc.value.field == "dynamics.irregularity"
    csv = tmp_path / "irr.csv"
    csv.write_text("x_m,left_y_mm,left_z_mm,right_y_mm,right_z_mm\n-200,0.5,0,0.5,0\n200,-0.5,1,-0.5,1\n")
    sc = _scenario(irregularity=str(csv))
    irr, seed = PASSAGE_MODELS.build("multibody", passage_parameters(sc)).track_irregularity(0.0, 100.0, 3, 0)
    assert seed is None and irr[1].shape == (2, 2, 2) and irr[1][0, 0, 0] == pytest.approx(5e-4)
    for over in ({"irregularity": str(csv), "realisations": 2}, {"irregularity": "none", "realisations": 2},
                 {"model": "quasi_static", "realisations": 2}, {"realisations": 0}, {"realisations": 65}):
        with pytest.raises(ScenarioError) as exc:
            _scenario(**over)
        assert exc.value.field == "dynamics.realisations", over
    with pytest.raises(ScenarioError) as exc:
        _scenario(seed=-1)
    assert exc.value.field == "dynamics.seed"
    sc = _scenario(irregularity="german_high", realisations=64, seed=7)
    assert (sc["dynamics.irregularity"], sc["dynamics.realisations"], sc["dynamics.seed"]) == ("german_high", 64, 7)
    assert default_scenario()["dynamics.irregularity"] == "german_low"
