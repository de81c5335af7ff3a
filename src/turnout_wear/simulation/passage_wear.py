"""The wear of one passage's wheel records on the current sections.

Per record of the passage model (:class:`~turnout_wear.dynamics.passages.WheelPass`) crossing a worn
section, :func:`wheelset_wear`

1. takes the contact points of the wheelset on the *current* profiles of both sides of the section (the
   passage model's own search, or a search at the lateral position and yaw it gives: multi-point contact
   on combined switch/stock and point/wing sections);
2. gives each point its normal load and creepages (the passage model's contacts, each matched to the
   nearest point of the search unless the model gives the point itself), builds the patch with the run's
   normal model (default Kik-Piotrowski) unless the model built it, and solves it with the tangential
   model (default FASTSIM: together FSH, the paper's choice), through the contact stage's one pipeline
   (:func:`turnout_wear.contact.mechanics.solve_point`);
3. computes the rail wear of each patch with the run's wear model (only in the sliding cells) and maps it
   onto the arc-length grid of the rail component that carries the patch, times the record's weight.
"""

from __future__ import annotations

import math
import time

import numpy as np

from turnout_wear.contact import mechanics
from turnout_wear.contact.geometry import contact_points
from turnout_wear.wear import patch_wear, wear_depth_on_profile


def loads_and_creepages(pts, wp) -> list[tuple]:
    """``(point, N, (xi, eta, phi), patch, fell_back)`` of each contact point ``pts`` of one wheel.

    Contacts that carry their point are taken as they are; otherwise each contact of the passage model
    is matched to its nearest point (by lateral position on the rail, within its rail component), and
    the loads of contacts matched to one point add up.
    """
    if all(c.point is not None for c in wp.contacts):
        return [(c.point, c.N, (c.xi, c.eta, c.phi), c.patch, c.patch_fallback) for c in wp.contacts]
    loads = np.zeros(len(pts))
    creep = [(0.0, 0.0, 0.0)] * len(pts)
    for c in wp.contacts:
        if not c.N > 0:
            continue
        cand = [i for i, p in enumerate(pts) if c.rail_index < 0 or p.rail_index == c.rail_index] or list(
            range(len(pts)))
        i = min(cand, key=lambda k: abs(pts[k].y_rail - c.y_rail) if math.isfinite(c.y_rail) else pts[k].gap)
        loads[i] += c.N
        creep[i] = (c.xi, c.eta, c.phi)
    return [(p, float(N), cr, None, False) for p, N, cr in zip(pts, loads, creep, strict=True)]


def wheelset_wear(models, wheelset, normal_patch, track, pair, wp_pair, depth, timings, info) -> None:
    """Add the wear of one wheelset record ``wp_pair`` (its [left, right] WheelPass) to ``depth``.

    Parameters
    ----------
    models : Models
        The run's contact and wear models (:class:`turnout_wear.simulation.models.Models`).
    wheelset : WheelsetGeometry
    normal_patch : callable
        ``normal_patch(cp, N) -> (ContactPatch, fell_back)`` of the run's normal model.
    track : TrackSection
        The section on the current profiles.
    pair : dict
        Side -> SectionState of the position.
    wp_pair : list of WheelPass
    depth : dict
        Section name -> per-component depth arrays (m), added to.
    timings, info : dict
        CPU time of "contact" and "wear" (s); counts "patches", "contacts_missing", "normal_fallback".
    """

    m = models
    wl = wp_pair[0]
    t0 = time.perf_counter()
    wc = wl.wheelset_contact
    if wc is None:
        wc = contact_points(wheelset, track, float(np.clip(wl.y, -0.03, 0.03)), float(wl.psi))
    timings["contact"] += time.perf_counter() - t0
    for wp in wp_pair:
        pts = wc.side(wp.side)
        if not pts:
            info["contacts_missing"] += 1
            continue
        t0 = time.perf_counter()
        patches = []
        for cp, N, (xi, eta, phi), patch, fell_back in loads_and_creepages(pts, wp):
            if N <= 0:
                continue
            if patch is None:
                patch, fell_back = normal_patch(cp, N)
            if fell_back:  # Hertz where the run's model cannot build the patch
                info["normal_fallback"] = info.get("normal_fallback", 0) + 1
            sol = mechanics.solve_point(cp, N, xi, eta, phi, m.mu, m.normal, m.tangential, m.E, m.nu, wp.V, patch=patch)
            patches.append((cp, sol.patch, sol.forces))
        timings["contact"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        sec = pair[wp.side]
        for cp, patch, tr in patches:
            pw = patch_wear(m.wear, patch, tr, wp.V, m.material)
            comp = sec.components[cp.rail_index]
            d = wear_depth_on_profile([pw], comp.s, points=[cp]).depth
            depth[sec.name][cp.rail_index] += wp.weight * d
            info["patches"] += 1
        timings["wear"] += time.perf_counter() - t0
