"""The multibody passage model: the vehicle-turnout dynamics of the unit on contact tables of the current
sections, over track irregularities varied from passage to passage.

Every call (one per profile update) runs the 4-car unit ``realisations`` (``n``) times over the route,
each time on its own realisation of the track irregularity ``irregularity``, and returns the wheel
records of all ``n`` passages, each with weight ``1/n``: the wear of the update is the *mean* over the
passages. Why: without irregularity every passage is one and the same deterministic trajectory, whose
particular lateral history and yaw of the wheelsets puts the contact at the same points every time; on
real track the level and alignment deviate along the line, the wheelsets take a spread of lateral
positions, yaws and dynamic loads, and the wear the profiles accumulate is the mean over many such
passages. The mean of ``n`` passages estimates it with a scatter that falls as ``1/sqrt(n)``, and since
every update draws new realisations, a run averages over (updates x realisations) passages.

Irregularity (``irregularity``, scenario ``dynamics.irregularity``):

* ``"german_low"`` / ``"german_high"``: synthesised from the German high-speed spectrum
  (:func:`turnout_wear.dynamics.irregularity.synthesise`, wavelengths 1 to 120 m, 2000 harmonics with
  random phases) on a grid from ``route_start - 150 m`` to ``route_end + 20 m`` at 0.1 m, which covers
  every wheel of the unit (about 100 m long; its front wheelset starts 10 m before the first table
  section, the last one ends 5 m past the last). Simplification: both rails get the same vertical level
  and lateral alignment (no cross-level or gauge irregularity), as in
  :mod:`turnout_wear.dynamics.irregularity`.
* a CSV file (:func:`~turnout_wear.dynamics.irregularity.read_irregularity`, ``x_m`` in route
  positions, m): the same in every passage (so ``realisations`` must be 1).
* ``"none"``: the deterministic passage on the ideal turnout geometry.

Seeds: realisation ``r`` of update ``k`` synthesises with
``numpy.random.SeedSequence([seed, k, r]).generate_state(1)[0]``, so the same scenario gives
bit-identical wear, successive updates see different track, and a resumed run repeats an uninterrupted
one.

The irregularity displaces the rails only where the wheels touch them (the rail bodies of the dynamics
stay on the design line), so ``WheelPass.y`` is the wheelset displacement minus the mean lateral
irregularity of both rails at the section: relative to the displaced rails, where the simulation stage
searches the contact points on the section.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import ClassVar

import numpy as np

from turnout_wear.dynamics.irregularity import SPECTRA, read_irregularity, synthesise
from turnout_wear.dynamics.passages.base import (
    PASSAGE_MODELS,
    ContactState,
    PassageInputs,
    PassageRecords,
    PassageSection,
    WheelPass,
)
from turnout_wear.dynamics.simulate import section_contact_states, simulate
from turnout_wear.dynamics.time_step import auto_time_step


@PASSAGE_MODELS.register("multibody")
@dataclass(frozen=True)
class MultibodyPassage:
    """The vehicle-turnout dynamics of the unit over varied track (module docstring).

    Parameters
    ----------
    irregularity : str
        ``none``, ``german_low``, ``german_high`` or the path of a CSV file (``dynamics.irregularity``).
    realisations : int
        Passages per call, each on its own realisation (``dynamics.realisations``).
    seed : int
        Base seed of the synthesised realisations (``dynamics.seed``).
    creep_law : str
        Creep law of the dynamics (:data:`~turnout_wear.dynamics.contact_law.DYNAMICS_CREEP_LAWS`,
        ``dynamics.creep_law``).
    time_step_s : float
        Integrator step (s); 0 chooses it from the speed
        (:func:`~turnout_wear.dynamics.time_step.auto_time_step`, ``dynamics.time_step_s``).
    """

    irregularity: str = "german_low"
    realisations: int = 1
    seed: int = 0
    creep_law: str = "shen_hedrick_elkins"
    time_step_s: float = 0.0

    name: ClassVar[str] = "multibody"
    references: ClassVar[tuple[str, ...]] = (
        "The reproduced paper (turnout-wear-paper.txt), section 'The train-turnout dynamic model' (the "
        "vehicle-turnout coupled model of the CRH380A unit with traction and running resistance).",
    )

    #: Irregularity grid: start before ``route_start`` (m), end past ``route_end`` (m), step (m).
    IRR_BEFORE_M: ClassVar[float] = 150.0
    IRR_AFTER_M: ClassVar[float] = 20.0
    IRR_DX_M: ClassVar[float] = 0.1
    #: Synthesised wavelength band (m).
    IRR_WAVELENGTHS_M: ClassVar[tuple[float, float]] = (1.0, 120.0)

    def __post_init__(self):
        if self.realisations < 1:
            raise ValueError(f"realisations must be >= 1, got {self.realisations!r}")
        if self.seed < 0:
            raise ValueError(f"seed must be >= 0, got {self.seed!r}")
        if not self.time_step_s >= 0:
            raise ValueError(f"time_step_s must be >= 0, got {self.time_step_s!r}")

    @staticmethod
    def realisation_seed(seed: int, update_index: int, realisation: int) -> int:
        """Synthesis seed of realisation ``realisation`` of profile update ``update_index`` (an int < 2**32)."""
        return int(np.random.SeedSequence([int(seed), int(update_index), int(realisation)]).generate_state(1)[0])

    def irregularity_grid(self, route_start_m: float, route_end_m: float) -> np.ndarray:
        """Route positions (m) of the synthesised irregularity (see the module docstring)."""
        a, b = route_start_m - self.IRR_BEFORE_M, route_end_m + self.IRR_AFTER_M
        return a + self.IRR_DX_M * np.arange(int(math.floor((b - a) / self.IRR_DX_M + 1e-9)) + 1)

    def track_irregularity(self, route_start_m: float, route_end_m: float, update_index: int, realisation: int):
        """``((x, irr), seed)`` of one passage: ``(x, irr)`` for :func:`simulate` (None for ``"none"``)
        and the synthesis seed (None unless synthesised)."""

        kind = self.irregularity
        if kind == "none":
            return None, None
        if kind in SPECTRA:
            seed = self.realisation_seed(self.seed, update_index, realisation)
            return synthesise(self.irregularity_grid(route_start_m, route_end_m), kind,
                              wavelengths=self.IRR_WAVELENGTHS_M, seed=seed), seed
        return read_irregularity(kind), None

    @staticmethod
    def tables(inputs: PassageInputs, sections: Sequence[PassageSection], map_fn=None):
        """Contact tables along the whole route on the current sections
        (:meth:`~turnout_wear.contact.geometry.route_tables.RouteTables.stacked`)."""
        labelled = None if map_fn is None else partial(map_fn, label="contact tables")
        return inputs.route_tables.stacked([(s.x_m, s.track, s.labels) for s in sections], map_fn=labelled)

    def passes(self, inputs: PassageInputs, sections: Sequence[PassageSection], update_index: int = 0,
               map_fn=None) -> PassageRecords:
        """WheelPass records per section of :attr:`realisations` passages, each weighing ``1/n``.

        Parameters
        ----------
        inputs : PassageInputs
        sections : sequence of PassageSection
            The worn sections, sorted by position.
        update_index : int
            Profile updates before this one: selects the irregularity realisations (seeds).
        map_fn : callable, optional
            ``map_fn(fn, items, label=None) -> list`` for the tables of the sections and the
            realisations (``label``: "contact tables", "passages"; for progress only).

        Returns
        -------
        PassageRecords
            Per section a list of [left, right] WheelPass pairs over all realisations; the seeds; the
            dynamics' record of the last realisation.
        """
        tables = self.tables(inputs, sections, map_fn)
        n = self.realisations

        def one(r: int):
            return self.realisation(inputs, tables, sections, update_index, r, weight=1.0 / n)

        # the realisations are independent passages: one per process (each result is what a serial
        # loop computes, so the records are bit-identical for any number of workers)
        done = list(map_fn(one, range(n), label="passages")) if map_fn is not None else [one(r) for r in range(n)]
        out: list[list] = [[] for _ in sections]
        seeds, result = [], None
        for recs, seed, res in done:
            if seed is not None:
                seeds.append(seed)
            result = res
            for ix, r in enumerate(recs):
                out[ix].extend(r)
        return PassageRecords(out, tuple(seeds), result)

    def realisation(self, inputs: PassageInputs, tables, sections: Sequence[PassageSection], update_index: int,
                    realisation: int, weight: float = 1.0):
        """One simulated passage on irregularity realisation ``realisation`` of update ``update_index``.

        Parameters
        ----------
        inputs : PassageInputs
        tables : ComponentStackedTables
            Contact tables of the route (:meth:`tables`).
        sections : sequence of PassageSection
        update_index, realisation : int
            Select the seed (``SeedSequence([seed, update_index, realisation])``).
        weight : float
            Weight of every WheelPass record (``1/n`` of an ``n``-passage mean).

        Returns
        -------
        (records, seed, result)
            Per section [left, right] WheelPass pairs; the synthesis seed (None unless synthesised); the
            dynamics' record (:func:`~turnout_wear.dynamics.simulate.simulate`).
        """

        cfg = inputs.config
        irr, seed = self.track_irregularity(cfg.route_start_m, cfg.route_end_m, update_index, realisation)
        res = simulate(inputs.train, tables, cfg.speed_kmh, model=cfg.longitudinal, route=cfg.route,
                       kappa=cfg.curvature_knots, dt=self.time_step_s or auto_time_step(cfg.speed_kmh / 3.6),
                       creep_law=self.creep_law, mu=cfg.friction, irregularity=irr)
        xs = np.array([s.x_m for s in sections])
        return self.records(res, xs, weight, irr), seed, res

    @staticmethod
    def records(res, xs, weight: float, irr=None):
        """WheelPass pairs per section of one simulated passage, each with ``weight``.

        The dynamics' wheelset displacement is relative to the rail bodies, which do not carry the
        irregularity (it displaces the rails only where the wheels touch them); the simulation stage
        searches the contacts on the section at ``WheelPass.y``, so ``y`` is taken relative to the
        displaced rails: minus the mean lateral irregularity of both rails at the section (m).
        """

        st = section_contact_states(res, xs)
        # plain arrays once: indexing the Dataset per wheel and contact costs more than the wear itself
        y_m, psi, V = (st[k].values for k in ("y_m", "psi_rad", "V_m_s"))
        if irr is not None:
            ix_, ir_ = irr
            y_m = y_m - np.interp(xs, ix_, 0.5 * (ir_[:, 0, 0] + ir_[:, 1, 0]))[:, None]
        N_N, xi, eta, phi, y_rail, rail, touch = (st[k].values for k in (
            "N_N", "xi", "eta", "phi_per_m", "y_rail_m", "rail_index", "in_contact"))
        labels = [str(w) for w in st["wheel"].values]
        out = []
        for ix in range(xs.size):
            recs = []
            for j in range(0, len(labels), 2):
                pair = []
                for jj in (j, j + 1):
                    side = "left" if labels[jj].endswith("left") else "right"
                    y = float(y_m[ix, jj])
                    if not math.isfinite(y):
                        continue
                    contacts = [ContactState(float(N_N[ix, jj, k]), float(xi[ix, jj, k]), float(eta[ix, jj, k]),
                                             float(phi[ix, jj, k]), float(y_rail[ix, jj, k]), int(rail[ix, jj, k]))
                                for k in range(N_N.shape[2])
                                if math.isfinite(N_N[ix, jj, k]) and N_N[ix, jj, k] > 0 and touch[ix, jj, k] > 0]
                    pair.append(WheelPass(labels[jj], side, y, float(psi[ix, jj]), float(V[ix, jj]),
                                          weight=weight, contacts=contacts))
                if len(pair) == 2 and all(p.contacts for p in pair):
                    recs.append(pair)
            out.append(recs)
        return out
