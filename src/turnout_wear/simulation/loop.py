"""The wear loop (the paper's Fig. 4): passage wear -> accumulate -> update all profiles -> repeat.

One *engine* call computes the smoothed wear depth that **one train passage** removes from every
section with the current profiles (dynamics, contact, wear, smoothing). The loop scales it by the
number of passages until the largest accumulated depth on any section reaches the update step, then
updates **all** sections at once (the paper: "when any cross section reaches the wear update
criterion, all cross sections are updated") and calls the engine again on the new profiles. Profiles
are recorded at every snapshot tonnage (5 Mt by default); an interval is split at a snapshot so the
recorded profiles are those at exactly that tonnage.

If the engine raises :class:`~turnout_wear.errors.ContactLossError` or
:class:`~turnout_wear.errors.ConvergenceError` (the worn rails no longer guide the wheels, or the
contact cannot be solved), the run stops there with that reason and keeps its results; a run that
stops early records its final state as a last snapshot.

The loop checkpoints after every update; :func:`run_loop` with ``resume=True`` continues from the last
checkpoint and, since the engine is deterministic given the update index (its random passages are seeded
by it), ends with the same result as an uninterrupted run.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from turnout_wear.errors import CheckpointError, ContactLossError, ConvergenceError
from turnout_wear.simulation.state import SectionState, deepest_section, max_increment

#: Tolerance on tonnage comparisons (Mt).
_EPS_MT = 1e-9
#: With a rate window, the most one interval may change a profile, in update steps (the default of
#: ``run_loop(max_overshoot=)`` and of the scenario key ``run.max_overshoot``).
OVERSHOOT = 2.0


@dataclass
class PassageWear:
    """What one engine call returns.

    Attributes
    ----------
    depth : dict
        Section name -> list (one per component) of depth per passage at the base points (m).
    timings : dict
        Wall time per stage (s): "dynamics", "contact", "wear", "smoothing".
    info : dict
        Free diagnostics (number of contacts, flags).
    """

    depth: dict[str, list[np.ndarray]]
    timings: dict[str, float] = field(default_factory=dict)
    info: dict = field(default_factory=dict)


class PassageEngine(Protocol):
    """Computes the wear of one passage on the current profiles of all sections.

    ``update_index`` numbers the draws of the passages: the number of profile updates before the call
    (``len(history)``, also after a resume) with the Euler scheme, ``2 len(history)`` for Heun's
    predictor and ``2 len(history) + 1`` for its corrector; with ``update_control = "substep"`` the
    draw's number, repeated by its sub-steps (the same passages on the updated profiles). An engine that varies its passages (track
    irregularity realisations) derives its seeds from it, so that a resumed run repeats an
    uninterrupted one.
    """

    def wear_per_passage(self, sections: list[SectionState], update_index: int = 0) -> PassageWear: ...


@dataclass
class UpdateRecord:
    """One pass of the loop between two engine calls."""

    index: int
    tonnage_start_Mt: float
    tonnage_end_Mt: float
    passages: float
    max_depth_per_passage_m: float
    timings: dict
    #: The section whose depth per passage is the largest (it sets the interval); "" if none wears
    #: (and in checkpoints written before it was recorded).
    max_section: str = ""
    #: The engine call's ``update_index`` (the draw of the passage ensemble; Heun's predictor's, the
    #: corrector's is one more; -1 in checkpoints written before it was recorded).
    draw: int = -1
    #: Passages of the draw's interval still to run after this update (``update_control = "substep"``;
    #: 0 otherwise): the next update simulates the same draw again on the updated profiles.
    plan_left: float = 0.0


@dataclass
class LoopResult:
    """Everything the loop produced.

    ``snapshot_depth[name][k]`` is the list of component depth arrays (m) at ``snapshot_tonnage[k]``.
    """

    sections: list[SectionState]
    tonnage_Mt: float
    n_updates: int
    history: list[UpdateRecord]
    snapshot_tonnage: list[float]
    snapshot_depth: dict[str, list[list[np.ndarray]]]
    stage_time_s: dict[str, float]
    stopped_reason: str = ""


def _snapshot(sections: list[SectionState]) -> dict[str, list[np.ndarray]]:
    return {s.name: [c.depth.copy() for c in s.components] for s in sections}


def _apply(sections: list[SectionState], depth: dict[str, list[np.ndarray]], n_passages: float) -> None:
    for s in sections:
        for comp, d in zip(s.components, depth.get(s.name, []), strict=False):
            comp.add(d * n_passages)


def _next_snapshot(tonnage: float, every: float) -> float:
    k = np.floor((tonnage + _EPS_MT) / every) + 1.0
    return float(k * every)


def mean_rate(recent: list[dict[str, list[np.ndarray]]]) -> dict[str, list[np.ndarray]]:
    """Per-passage depth averaged over the engine calls in ``recent`` (same keys and shapes), m.

    With one call this is that call's depth itself (the same arrays, so a window of 1 reproduces the
    unaveraged loop bit for bit).
    """
    if len(recent) == 1:
        return recent[0]
    k = 1.0 / len(recent)
    return {name: [k * sum(r[name][j] for r in recent) for j in range(len(comps))]
            for name, comps in recent[-1].items()}


def run_loop(
    engine: PassageEngine,
    sections: list[SectionState],
    *,
    tonnage_Mt: float,
    train_mass_t: float,
    update_step: float,
    snapshot_every_Mt: float,
    max_updates: int,
    checkpoint_dir: Path | None = None,
    resume: bool = False,
    on_update: Callable[[float, int], None] | None = None,
    rate_window: int = 1,
    min_interval_Mt: float = 0.0,
    max_interval_Mt: float = float("inf"),
    fingerprint: dict | None = None,
    scheme: str = "euler",
    max_overshoot: float = OVERSHOOT,
    update_control: str = "cut",
) -> LoopResult:
    """Run the wear loop to ``tonnage_Mt``.

    Parameters
    ----------
    engine : PassageEngine
        Wear of one passage on the current profiles.
    sections : list of SectionState
        The worn sections, new profiles (or as restored from a checkpoint when ``resume``).
    tonnage_Mt, train_mass_t : float
        Target traffic (Mt) and mass of one passage (t).
    update_step : float
        Update criterion on the largest accumulated depth (m), the paper's 0.05 mm.
    snapshot_every_Mt : float
        Record the profiles every this many Mt.
    max_updates : int
        Safety limit on profile updates (the engine calls are as many, twice as many with Heun).
    checkpoint_dir : Path, optional
        Where to write a checkpoint after every update.
    resume : bool
        Continue from the checkpoint in ``checkpoint_dir``.
    on_update : callable, optional
        ``on_update(tonnage_Mt, n_updates)`` after every update (progress bars).
    fingerprint : dict, optional
        What the run is (e.g. the scenario's values): stored in every checkpoint, and a resume from a
        checkpoint written for anything else is refused (:class:`~turnout_wear.errors.CheckpointError`).
    rate_window : int
        Update control: the interval is ``update_step`` divided by the largest per-passage depth
        *averaged over the last* ``rate_window`` *engine calls* (:func:`mean_rate`; with Heun both
        calls of an update count, so the default 4 spans two updates), while the depth
        applied is the current call's. With varied passages (irregularity realisations) one call is
        one draw from the passage ensemble; sized by its own peak (``rate_window = 1``), every
        interval takes exactly one step whatever the draw, so fast draws get short intervals and slow
        draws long ones, and the loop runs at the draws' *harmonic* mean rate, biased low however
        small the step (closed-form test in ``tests/unit/simulation/test_loop.py``). Sized by the
        window's mean rate, the interval no longer depends on the current draw (only through its
        1/``rate_window`` share of the mean), so the applied wear is unbiased, and it is the current
        profiles' wear (no lag). A draw above the mean changes the profiles by more than the step; it
        is held to ``max_overshoot`` steps. 1 reproduces the unaveraged loop exactly.
    scheme : {"euler", "heun"}
        How the wear of an interval is integrated. ``"euler"``: the current call's per-passage depth
        over the whole interval (first order in the step). ``"heun"`` (explicit trapezoidal rule, a
        predictor-corrector): the interval is sized as for Euler, the profiles it predicts are formed,
        a second call gives the wear on them, and the mean of both calls' depths is applied (held again
        to ``max_overshoot`` steps): second order in the step for a smooth wear law, and two draws of a
        varied passage ensemble per interval instead of one. Its calls are numbered ``2 k`` (predictor)
        and ``2 k + 1`` (corrector) for update ``k``, so a resumed run repeats an uninterrupted one.
    min_interval_Mt, max_interval_Mt : float
        Floor and cap on the traffic of one interval (Mt): the floor bounds the number of updates
        when one draw wears fast, the cap keeps the wear rate sampled on slowly wearing profiles. With
        the floor, the step may be exceeded in that interval (recorded in the history).
    max_overshoot : float
        The most one interval may change any section's profile, in update steps (>= 1; default
        :data:`OVERSHOOT`). 1 is the strict criterion: no section changes by more than the step in one
        interval, also when its wear rate jumps because the contact has moved onto it (the diverging
        route's curved switch rail, ``docs/decisions/wear-loop.md``); the interval of a draw above the
        window's mean is then cut to the step, which with varied passages biases the rate low by the
        share of such draws. Larger values trade that bias for profile changes of up to this many steps.
    update_control : {"cut", "substep"}
        What happens to a draw whose interval would change a section by more than ``max_overshoot``
        steps. ``"cut"``: the interval ends there and the next update draws new passages (the interval
        then depends on the draw: the bias above). ``"substep"`` (Euler only): the interval stays as the
        window's mean rate sized it (the floor and cap apply to it), and is run in sub-steps of at most
        ``max_overshoot`` steps, each an update whose engine call simulates **the same draw** (same
        ``update_index``, so the same passages) on the updated profiles. The interval is sized by the
        mean rate of the ``rate_window`` draws *before* it (the first draw by its own), so no interval
        depends on its own draw (unbiased), and no update changes a section by more than the bound (a
        contact that moves within the interval is followed); the floor applies to the interval and to
        each sub-step, the cap to the interval. Costs an engine call per extra sub-step, only for draws
        above the mean; ``max_updates`` counts the sub-steps. Its draws are numbered 0, 1, 2, ... (the
        history's ``draw``). Limitation: with heavy-tailed draws one extreme draw wears for its whole
        interval, in as many sub-steps as it takes (40 on the straight route: a single irregularity
        realisation standing for hundreds of passages; ``docs/decisions/wear-loop.md``), which the wear's
        nonlinear response to the profile does not average out.
    """
    if scheme not in ("euler", "heun"):
        raise ValueError(f"scheme must be 'euler' or 'heun', got {scheme!r}")
    calls_per_update = 2 if scheme == "heun" else 1
    if update_control not in ("cut", "substep"):
        raise ValueError(f"update_control must be 'cut' or 'substep', got {update_control!r}")
    substep = update_control == "substep"
    if substep and scheme != "euler":
        raise ValueError("update_control = 'substep' works with the Euler scheme only")
    if rate_window < 1:
        raise ValueError(f"rate_window must be >= 1, got {rate_window}")
    if not max_overshoot >= 1.0 or not np.isfinite(max_overshoot):
        raise ValueError(f"max_overshoot must be a finite number >= 1, got {max_overshoot!r}")
    if not (0.0 <= min_interval_Mt <= max_interval_Mt):
        raise ValueError(f"need 0 <= min_interval_Mt <= max_interval_Mt, got {min_interval_Mt}, {max_interval_Mt}")
    mt_per_passage = train_mass_t * 1e-6
    tonnage = 0.0
    history: list[UpdateRecord] = []
    snap_t: list[float] = [0.0]
    snap_d: dict[str, list[list[np.ndarray]]] = {k: [v] for k, v in _snapshot(sections).items()}
    stage_time: dict[str, float] = {}
    recent: list[dict[str, list[np.ndarray]]] = []
    if resume:
        if checkpoint_dir is None:
            raise ValueError("resume needs a checkpoint_dir")
        tonnage, history, snap_t, snap_d, stage_time, recent = load_checkpoint(checkpoint_dir, sections,
                                                                               fingerprint)
    reason = "tonnage reached"
    while tonnage < tonnage_Mt - _EPS_MT:
        if len(history) >= max_updates:
            reason = f"stopped at max_updates = {max_updates}"
            break
        t0 = time.perf_counter()
        # with sub-steps, an interval left unfinished by the last update is run on with the same draw
        continuing = substep and bool(history) and history[-1].plan_left > 0.0
        if continuing:
            draw = history[-1].draw
        elif substep:
            # (a history written before draws were recorded numbers them by its updates)
            draw = (history[-1].draw + 1 if history[-1].draw >= 0 else len(history)) if history else 0
        else:
            draw = calls_per_update * len(history)
        try:
            pw = engine.wear_per_passage(sections, update_index=draw)
        except (ContactLossError, ConvergenceError) as exc:
            # the worn geometry no longer carries the train (flange climb, contact lost) or cannot be
            # solved: that is a result (grind before this tonnage), so the run ends with what it has
            reason = f"stopped at {tonnage:.3f} Mt: {exc}"
            break
        for k, v in pw.timings.items():
            stage_time[k] = stage_time.get(k, 0.0) + v
        # with sub-steps the draws before this one size its interval (the interval must not depend on
        # its own draw); a continued draw replaces its own entry, so the window holds each draw once,
        # on the latest profiles
        prior = (recent[:-1] if continuing else recent) if substep else recent
        recent = (prior + [pw.depth])[-rate_window:]
        dmax = max_increment(pw.depth)
        dmax_rate = max_increment(mean_rate(recent))
        start = tonnage
        plan_left = 0.0
        if continuing and dmax <= 0.0:
            # this draw no longer wears the updated profiles: the rest of its interval wears nothing
            n_total = history[-1].plan_left
        elif dmax <= 0.0:
            # nothing wears with these profiles, so nothing ever will: jump to the end
            n_total = (tonnage_Mt - tonnage) / mt_per_passage
        elif substep:
            # the draw's interval is sized once, by the mean rate of the rate_window draws before it
            # (the first draw, or one after draws that wore nothing, by its own); each sub-step changes
            # no section by more than max_overshoot steps unless the floor says otherwise
            if continuing:
                plan = history[-1].plan_left
            else:
                rate = max_increment(mean_rate(prior)) if prior else 0.0
                plan = min(max(update_step / (rate if rate > 0.0 else dmax), min_interval_Mt / mt_per_passage),
                           max_interval_Mt / mt_per_passage)
            n_total = min(plan, max(max_overshoot * update_step / dmax, min_interval_Mt / mt_per_passage))
            plan_left = plan - n_total if plan - n_total > 1e-9 * plan else 0.0
        else:
            # the interval follows the mean rate of the window; a draw far above it is held to
            # max_overshoot steps (the interval is then shorter, as without a window)
            n_total = min(update_step / dmax_rate, max_overshoot * update_step / dmax)
            n_total = min(max(n_total, min_interval_Mt / mt_per_passage), max_interval_Mt / mt_per_passage)
        applied = pw.depth
        if scheme == "heun" and dmax > 0.0:
            # the corrector is evaluated where the applied interval ends: at the target if it comes first
            n_total = min(n_total, (tonnage_Mt - tonnage) / mt_per_passage)
            try:
                pw2 = _corrector_call(engine, sections, pw.depth, n_total, 2 * len(history) + 1)
            except (ContactLossError, ConvergenceError) as exc:
                # the profiles this interval predicts no longer carry the train: stop before it
                reason = f"stopped at {tonnage:.3f} Mt (on the profiles predicted for the next interval): {exc}"
                break
            for k, v in pw2.timings.items():
                stage_time[k] = stage_time.get(k, 0.0) + v
            pw.timings = {k: pw.timings.get(k, 0.0) + pw2.timings.get(k, 0.0)
                          for k in dict.fromkeys([*pw.timings, *pw2.timings])}
            recent = (recent + [pw2.depth])[-rate_window:]
            applied = mean_rate([pw.depth, pw2.depth])
            dmax = max_increment(applied)  # > 0: at least half the predictor's
            # the mean may exceed the predictor's draw: the interval is held to max_overshoot steps again
            # (the floor still wins, as for Euler); the corrector then lies beyond the shortened
            # interval's end, a local error of order step x shortening, rare (a corrector draw far
            # above the predictor's)
            n_total = min(n_total, max(max_overshoot * update_step / dmax, min_interval_Mt / mt_per_passage))
        remaining = n_total
        while remaining > 1e-12 * n_total and tonnage < tonnage_Mt - _EPS_MT:
            nxt = _next_snapshot(tonnage, snapshot_every_Mt)
            n = min(remaining, (nxt - tonnage) / mt_per_passage, (tonnage_Mt - tonnage) / mt_per_passage)
            _apply(sections, applied, n)
            remaining -= n
            tonnage += n * mt_per_passage
            if abs(tonnage - nxt) < 1e-6 or abs(tonnage - tonnage_Mt) < 1e-6:
                tonnage = nxt if abs(tonnage - nxt) < 1e-6 else tonnage_Mt
                snap_t.append(tonnage)
                for k, v in _snapshot(sections).items():
                    snap_d[k].append(v)
        stage_time["update"] = stage_time.get("update", 0.0) + (time.perf_counter() - t0) - sum(pw.timings.values())
        if tonnage >= tonnage_Mt - _EPS_MT:
            plan_left = 0.0
        history.append(
            UpdateRecord(len(history), start, tonnage, n_total - max(remaining, 0.0), dmax, dict(pw.timings),
                         deepest_section(applied), draw, plan_left)
        )
        if checkpoint_dir is not None:
            # the next call needs the window's last rate_window - 1 draws, with sub-steps all of them
            # (the next draw's interval is sized by the draws before it; a running one replaces its own)
            keep = rate_window if substep else rate_window - 1
            save_checkpoint(checkpoint_dir, sections, tonnage, history, snap_t, snap_d, stage_time,
                            recent[-keep:] if keep > 0 else [], fingerprint)
        if on_update is not None:
            on_update(tonnage, len(history))
        if dmax <= 0.0 and not continuing:
            reason = "no wear: no wheel slipped on any section"
            break
    if tonnage > snap_t[-1] + _EPS_MT:
        # a run that ended early keeps its final state as the last snapshot
        snap_t.append(tonnage)
        for k, v in _snapshot(sections).items():
            snap_d[k].append(v)
    return LoopResult(sections, tonnage, len(history), history, snap_t, snap_d, stage_time, reason)


def _corrector_call(engine: PassageEngine, sections: list[SectionState], depth: dict[str, list[np.ndarray]],
                    n_passages: float, call_index: int) -> PassageWear:
    """Heun's corrector: the engine's wear on the profiles after ``n_passages`` of ``depth``; the
    sections are left as they were (their depths and cached profiles restored), also on an error."""
    saved = [[(c.depth.copy(), c._current) for c in s.components] for s in sections]
    try:
        _apply(sections, depth, n_passages)
        return engine.wear_per_passage(sections, update_index=call_index)
    finally:
        for s, comps in zip(sections, saved, strict=True):
            for c, (d, cur) in zip(s.components, comps, strict=True):
                c.depth, c._current = d, cur


# ---------------------------------------------------------------------------------------- checkpoints
#: Version of the checkpoint layout: a content-addressed ``state-<n>.npz`` and the manifest
#: ``state.json`` naming it with its SHA-256, written last (the commit point).
CHECKPOINT_FORMAT = 2


def _fsync_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through ``path.tmp``, fsync'ed, renamed atomically, directory fsync'ed."""
    import os

    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    tmp.replace(path)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def save_checkpoint(directory, sections, tonnage, history, snap_t, snap_d, stage_time, recent=(),
                    fingerprint: dict | None = None) -> None:
    """Write the loop state into ``directory`` as one atomic unit.

    The arrays go to ``state-<n>.npz`` (``n`` = updates done), then the manifest ``state.json`` (tonnage,
    history, the arrays' file name and SHA-256, and ``fingerprint``, e.g. the scenario) replaces the
    previous manifest atomically: a crash at any point leaves either the previous complete state or
    the new one, never a mix. Older array files are removed after the commit.

    ``recent`` holds the per-passage depths of the engine calls the next interval's rate window still
    needs (``rate_window - 1`` of them; ``rate_window`` with sub-steps, whose intervals are sized by the
    draws before them), so a resumed run averages the same calls.
    """
    import hashlib
    import io

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    arrays = {}
    for s in sections:
        for j, c in enumerate(s.components):
            arrays[f"depth/{s.name}/{j}"] = c.depth
            for k, comps in enumerate(snap_d[s.name]):
                arrays[f"snap/{s.name}/{k}/{j}"] = comps[j]
    for k, rec in enumerate(recent):
        for name, comps in rec.items():
            for j, a in enumerate(comps):
                arrays[f"recent/{k}/{name}/{j}"] = a
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    data = buf.getvalue()
    npz_name = f"state-{len(history)}.npz"
    _fsync_write(d / npz_name, data)
    meta = {
        "format": CHECKPOINT_FORMAT,
        "npz": npz_name,
        "npz_sha256": hashlib.sha256(data).hexdigest(),
        "fingerprint": fingerprint,
        "n_recent": len(recent),
        "tonnage_Mt": tonnage,
        "snapshot_tonnage": snap_t,
        "history": [r.__dict__ for r in history],
        "stage_time_s": stage_time,
        "sections": [[s.name, len(s.components)] for s in sections],
    }
    _fsync_write(d / "state.json", json.dumps(meta, indent=1, allow_nan=False).encode())
    for old in d.glob("state-*.npz"):
        if old.name != npz_name:
            old.unlink(missing_ok=True)
    (d / "state.npz").unlink(missing_ok=True)  # the format-1 arrays file, if any


def has_checkpoint(directory) -> bool:
    """True if ``directory`` holds a loop checkpoint (a manifest; whether it can be trusted is
    checked by :func:`load_checkpoint`)."""
    return (Path(directory) / "state.json").exists()


def _diff_keys(a: dict, b: dict, prefix: str = "") -> list[str]:
    keys = []
    for k in sorted(set(a) | set(b)):
        va, vb = a.get(k), b.get(k)
        if isinstance(va, dict) and isinstance(vb, dict):
            keys += _diff_keys(va, vb, f"{prefix}{k}.")
        elif va != vb:
            keys.append(f"{prefix}{k}")
    return keys


def load_checkpoint(directory, sections: list[SectionState], fingerprint: dict | None = None):
    """Restore the depths of ``sections`` in place; return the loop's bookkeeping.

    Everything is verified before anything is used: the manifest parses and has every field, it was
    written for ``fingerprint`` (when given; the differing keys are named), the tonnages are finite and
    ordered, the array file exists and matches its SHA-256, and the sections are the same.

    Raises
    ------
    CheckpointError
        Naming the file and what is wrong.
    """
    import hashlib
    import math


    d = Path(directory)
    mpath = d / "state.json"
    try:
        meta = json.loads(mpath.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CheckpointError(mpath, f"the manifest cannot be read ({exc.__class__.__name__}: {exc})") from None
    if not isinstance(meta, dict):
        raise CheckpointError(mpath, "the manifest is not a JSON object")
    if meta.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(mpath, f"checkpoint format {meta.get('format', 1)!r} has no checksum to verify "
                                     f"(this version writes format {CHECKPOINT_FORMAT}); start the run again")
    need = ("npz", "npz_sha256", "tonnage_Mt", "snapshot_tonnage", "history", "stage_time_s", "sections")
    missing = [k for k in need if k not in meta]
    if missing:
        raise CheckpointError(mpath, f"the manifest lacks {', '.join(missing)}")
    if fingerprint is not None and meta.get("fingerprint") != fingerprint:
        diff = _diff_keys(meta.get("fingerprint") or {}, fingerprint)
        raise CheckpointError(mpath, "it was written for another scenario; differing keys: "
                                     + (", ".join(diff[:12]) or "(all)"))
    t = meta["tonnage_Mt"]
    snaps = meta["snapshot_tonnage"]
    ok = isinstance(t, (int, float)) and math.isfinite(t) and t >= 0.0
    ok = ok and all(isinstance(v, (int, float)) and math.isfinite(v) for v in snaps)
    ok = ok and all(b >= a for a, b in zip(snaps, snaps[1:])) and (not snaps or snaps[-1] <= t + 1e-6)
    if not ok:
        raise CheckpointError(mpath, f"tonnages are not finite, non-negative and ordered (tonnage {t!r})")
    expected = [[s.name, len(s.components)] for s in sections]
    if meta["sections"] != expected:
        raise CheckpointError(mpath, "it was written for other sections")
    npz = d / str(meta["npz"])
    if npz.parent != d or not npz.is_file():
        raise CheckpointError(npz, "the array file the manifest names is missing")
    data = npz.read_bytes()
    if hashlib.sha256(data).hexdigest() != meta["npz_sha256"]:
        raise CheckpointError(npz, "the array file does not match its checksum (damaged or from another update)")
    import io
    import zipfile

    try:
        with np.load(io.BytesIO(data)) as z:
            for s in sections:
                for j, c in enumerate(s.components):
                    c.depth = z[f"depth/{s.name}/{j}"].copy()
                    c._current = None
            snap_t = list(snaps)
            snap_d = {
                s.name: [[z[f"snap/{s.name}/{k}/{j}"].copy() for j in range(len(s.components))]
                         for k in range(len(snap_t))]
                for s in sections
            }
            recent = [{s.name: [z[f"recent/{k}/{s.name}/{j}"].copy() for j in range(len(s.components))]
                       for s in sections} for k in range(int(meta.get("n_recent", 0)))]
        history = [UpdateRecord(**r) for r in meta["history"]]
    except (KeyError, ValueError, TypeError, OSError, zipfile.BadZipFile) as exc:
        raise CheckpointError(npz, f"the state cannot be restored ({exc.__class__.__name__}: {exc})") from None
    for s in sections:
        for c in s.components:
            if not np.all(np.isfinite(c.depth)) or np.any(c.depth < 0):
                raise CheckpointError(npz, f"depths of {s.name} are not finite and non-negative")
    return float(t), history, snap_t, snap_d, dict(meta["stage_time_s"]), recent
