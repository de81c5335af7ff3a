"""Gap functions from the profiles' smooth representation, not from the chords between their points.

A profile file samples a curve; between two points the polyline is the chord, which sags
``kappa L^2 / 8`` below the curve (2.3 um for the S1002 file's 0.6 mm spacing at its 50 1/m flange
root). The geometry search samples wheel and rail on the splines the curvatures come from
(:meth:`~turnout_wear.profiles.model.Profile.smooth_point_at`), so a circle sampled every 0.6 mm must
give the exact circle's gap function, to a small fraction of that sag. Closed form: a wheel of tread
radius ``R`` on a flat rail (and a cylindrical wheel on a crown of radius ``R``) has the gap
``R - sqrt(R^2 - t^2)`` across the contact point (``t`` along the tangent).
"""

from __future__ import annotations

import numpy as np
import pytest

from turnout_wear.contact.geometry import TrackSection, WheelsetGeometry, contact_points
from turnout_wear.profiles import builtin_profile
from turnout_wear.profiles.model import Profile

FB, R0 = 1.360, 0.46
D = FB / 2 + 0.070
R = 0.020  # 50 1/m, the S1002 flange root
SPACING = 0.6e-3
SAG = SPACING**2 / (8 * R)  # 2.25 um


def _circle(kind: str, half: float) -> Profile:
    """A circle of radius R sampled every 0.6 mm of arc, concave up (wheel) or a crown (rail)."""
    n = int(round(2 * R * np.arcsin(half / R) / SPACING))
    phi = np.linspace(-np.arcsin(half / R), np.arcsin(half / R), n + 1)
    u = R * np.sin(phi)
    z = R - R * np.cos(phi)
    return Profile(u, z if kind == "wheel" else -z, kind, name=f"circle-{kind}", meta={"spline_sigma": 0.0})


def _flat(kind: str, half: float = 0.035) -> Profile:
    u = np.linspace(-half, half, 141)
    return Profile(u, np.zeros_like(u), kind, name=f"flat-{kind}")


@pytest.mark.parametrize("case", ["wheel on flat rail", "flat wheel on crown"])
def test_coarse_circle_gives_the_exact_gap_function(case):
    """Gap function within 4 % of the file's chord sag (0.09 um) of the exact circle over +-6 mm, where
    the chords of the polyline deviate by up to the sag itself (2.25 um). What remains is the chord sag
    of the search's own 0.1 mm resampling of the wheel (``WHEEL_STEP``: 0.06 um at 50 1/m; the rail's
    0.05 mm grid: 0.016 um)."""
    if case == "wheel on flat rail":
        wheel, rail = _circle("wheel", 0.012), _flat("rail")
    else:
        wheel, rail = _flat("wheel", 0.040), _circle("rail", 0.012)
    ws = WheelsetGeometry(wheel, flange_back=FB, r0=R0)
    sec = TrackSection((rail,), cant=None, offset_right=D, offset_left=D)
    c = contact_points(ws, sec, 0.0)
    for side in ("left", "right"):
        (p,) = c.side(side)
        t, h = np.asarray(p.gap_y), np.asarray(p.gap_h)
        near = np.abs(t) <= 6e-3
        assert near.sum() > 100
        exact = R - np.sqrt(R * R - t[near] ** 2)
        assert np.max(np.abs(h[near] - exact)) < 0.04 * SAG
        # the polyline itself (what the search used before): its chords sag by up to SAG
        prof = wheel if case == "wheel on flat rail" else rail
        s_mid = 0.5 * (prof.s[1:] + prof.s[:-1])
        y_lin, z_lin = prof.point_at(s_mid)
        y_sm, z_sm = prof.smooth_point_at(s_mid)
        assert np.max(np.hypot(y_lin - y_sm, z_lin - z_sm)) == pytest.approx(SAG, rel=0.02)


def test_s1002_flange_gap_function_is_its_parabola():
    """S1002 on UIC60 at a flange contact (shift 9 mm, 50 deg): over the Hertz half-width the gap
    function deviates from its least-squares parabola by less than 0.05 um rms (before: 0.5 um rms from
    the chords of the files' 0.54-0.64 mm spacing, against a virtual penetration of about 17 um)."""
    ws = WheelsetGeometry(builtin_profile("S1002"))
    ts = TrackSection(right=(builtin_profile("UIC60"),))
    p = contact_points(ws, ts, -9e-3).side("right")[-1]
    assert np.degrees(p.angle) > 45
    t, h = np.asarray(p.gap_y), np.asarray(p.gap_h)
    near = np.abs(t) <= 1.2e-3
    c = np.polyfit(t[near], h[near], 2)
    resid = h[near] - np.polyval(c, t[near])
    assert np.sqrt(np.mean(resid**2)) < 0.05e-6
