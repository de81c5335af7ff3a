"""Track irregularities: spectrum synthesis and their effect on the run."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from turnout_wear.dynamics.analytic_tables import arc_tables
from turnout_wear.dynamics.irregularity import german_psd, read_irregularity, synthesise
from turnout_wear.dynamics.simulate import simulate
from turnout_wear.errors import ScenarioError
from turnout_wear.vehicle.params import load_train


def test_synthesised_variance_matches_the_spectrum():
    """Spectral representation: the variance of u(x) equals the integral of the one-sided PSD over the
    synthesised band (within sampling error of a long record)."""
    x = np.arange(0.0, 20000.0, 0.25)
    _, irr = synthesise(x, "german_low", wavelengths=(2.0, 50.0), n=800, seed=3)
    var = quad(lambda w: float(german_psd(w, "german_low", "vertical")), 2 * np.pi / 50, 2 * np.pi / 2.0)[0]
    assert np.var(irr[:, 0, 1]) == pytest.approx(var, rel=0.1)
    assert np.array_equal(irr[:, 0, :], irr[:, 1, :])


def test_irregularity_excites_the_vehicle_and_bad_files_are_named(tmp_path):
    train = load_train()
    x, irr = synthesise(np.arange(-150.0, 100.0, 0.05), "german_high", seed=1)
    ds0 = simulate(train, arc_tables(), 250.0, n_cars=1, t_end=0.6)
    ds1 = simulate(train, arc_tables(), 250.0, n_cars=1, t_end=0.6, irregularity=(x, irr))
    assert np.abs(ds0["ws_y_rel_mm"].values).max() < 1e-6
    assert np.abs(ds1["ws_y_rel_mm"].values).max() > 0.05
    assert ds1["Q_N"].std("time_s").max() > 10 * ds0["Q_N"].std("time_s").max()
    p = tmp_path / "irr.csv"
    p.write_text("x_m,left_y_mm\n0,1\n")
    with pytest.raises(ScenarioError, match="columns"):
        read_irregularity(p)


def test_synthesis_is_the_spectral_sum_at_every_position():
    """The synthesised alignment is u(x) = sum_k sqrt(2 S(W_k) dW) cos(W_k x + phi_k) with the phases
    the seed draws (the spectral representation), at every position, also across the blocks in
    which it is computed."""
    x = np.linspace(-20.0, 30.0, 517)  # several blocks, the last one partial
    lo, hi, n, seed = 1.0, 120.0, 300, 11
    _, irr = synthesise(x, "german_low", wavelengths=(lo, hi), n=n, seed=seed)
    W = np.linspace(2 * np.pi / hi, 2 * np.pi / lo, n)
    rng = np.random.default_rng(seed)
    for d, direction in enumerate(("lateral", "vertical")):
        amp = np.sqrt(2.0 * german_psd(W, "german_low", direction) * (W[1] - W[0]))
        ph = rng.uniform(0, 2 * np.pi, n)
        expect = np.array([np.sum(amp * np.cos(W * xi + ph)) for xi in x])
        np.testing.assert_allclose(irr[:, 0, d], expect, rtol=0, atol=1e-12 * np.abs(expect).max())
        np.testing.assert_array_equal(irr[:, 0, d], irr[:, 1, d])
