"""Built-in wheel and rail profiles: ``builtin_profile("LMA" | "CHN60" | "S1002" | "UIC60")``.

``LMA`` and ``CHN60`` are **constructed** from their arc geometry (tangent circular arcs and straight
lines, tangencies solved numerically), not copied from coordinate tables. ``S1002`` and ``UIC60`` are
read from the Manchester contact benchmark files shipped in ``turnout_wear/data/profiles`` (Apache-2.0,
see the ``SOURCE.md`` there).

All profiles are returned in the frame of :mod:`turnout_wear.conventions` (metres, right-side
component, ``y`` toward the field side, ``z`` up; wheel taping line at the origin with the flange at
``y < 0`` and its tip near ``z = -28 mm``; rail crown at ``z = 0``).
"""

from __future__ import annotations

import math
from functools import lru_cache
from importlib import resources

import numpy as np
from scipy.optimize import least_squares

from turnout_wear.conventions import MM
from turnout_wear.profiles._arcs import (
    internal_tangent_point,
    join,
    sample_arc,
    sample_line,
    unit,
    upper_point,
)
from turnout_wear.profiles.model import Profile
from turnout_wear.profiles.readers import read_profile

#: Names accepted by :func:`builtin_profile`.
BUILTIN_NAMES = ("LMA", "CHN60", "S1002", "UIC60")

#: Sampling step of the constructed profiles along the arc length (mm).
STEP_MM = 0.1

# ---------------------------------------------------------------------------------------- LMA
#: LMA drawing geometry (mm, conventions frame, taping line at the origin).
LMA_FLANGE_BACK = -70.0  #: flange back face, 70 mm from the taping line
LMA_R_BACK = 25.0  #: arc joining the flange back face to the flange tip
LMA_R_TIP = 12.0  #: flange tip arc
LMA_TIP_CENTRE = (-54.0, -16.0)  #: its centre: tip 16 mm from the back, flange height 28 mm
LMA_R_FLANK_TOP = 15.0  #: arc between the tip arc and the straight flank
LMA_FLANK_ANGLE = math.radians(70.0)  #: flank inclination
LMA_R_ROOT = 14.0  #: flange root arc
LMA_R_THROAT = 90.0
LMA_R_TREAD = 450.0  #: tread arc through the taping line
LMA_SLOPE_1 = 1.0 / 40.0  #: tread cone, up to LMA_Y_BREAK
LMA_Y_BREAK = 30.0
LMA_SLOPE_2 = 1.0 / 15.0  #: outer tread cone, up to LMA_Y_CHAMFER
LMA_Y_CHAMFER = 60.0
LMA_Y_END = 65.0  #: end of the 45 degree outer chamfer
#: Tangent abscissae listed for the arc sequence (R12/R15, R15/flank, flank/R14, R14/R90, R90/R450,
#: R450/1:40), mm. With the radii, the flank angle, the tip centre and the taping line fixed, the
#: tangent chain has three degrees of freedom; they are solved in the least-squares sense on these.
LMA_TANGENT_Y = (-52.56, -40.27, -38.05, -28.47, -10.75, 4.25)


def _lma_chain(params):
    """Tangent points and centres of the LMA flange/tread chain for the free parameters.

    ``params = (y1, y2, y3)``: abscissae of the R450/1:40, R90/R450 and R14/R90 tangent points (mm).
    The concave arcs (R450, R90, R14; centres below the surface, on the rail side) are internally
    tangent to each other; the convex R15 and R12 (centres inside the flange) likewise.
    """
    y1, y2, y3 = params
    a = math.atan(LMA_SLOPE_1)
    n_down = np.array([math.sin(a), -math.cos(a)])  # normal of the 1:40 cone toward the R450 centre
    # R450 through the taping line (0, 0) and tangent to the 1:40 cone at abscissa y1
    cy = y1 + LMA_R_TREAD * n_down[0]
    z1 = LMA_R_TREAD * math.cos(a) - math.sqrt(LMA_R_TREAD**2 - cy**2)
    p1 = np.array([y1, z1])
    c450 = p1 + LMA_R_TREAD * n_down
    p2 = upper_point(c450, LMA_R_TREAD, y2)
    c90 = p2 + LMA_R_THROAT * unit(c450 - p2)
    p3 = upper_point(c90, LMA_R_THROAT, y3)
    c14 = p3 + LMA_R_ROOT * unit(c90 - p3)
    s, c = math.sin(LMA_FLANK_ANGLE), math.cos(LMA_FLANK_ANGLE)
    p4 = c14 + LMA_R_ROOT * np.array([-s, c])  # where the root arc reaches the flank slope
    # R15: centre 15 mm inside the flank line, 3 mm (= 15 - 12) from the tip-arc centre
    c12 = np.asarray(LMA_TIP_CENTRE, float)
    n_in = np.array([-s, c])  # flank normal pointing into the flange
    d = np.array([-c, -s])  # flank direction toward the tip
    q0 = p4 + LMA_R_FLANK_TOP * n_in - c12  # c15(t) = c12 + q0 + t d, |c15 - c12| = R15 - R12
    b = float(q0 @ d)
    disc = b * b - (float(q0 @ q0) - (LMA_R_FLANK_TOP - LMA_R_TIP) ** 2)
    t = -b - math.sqrt(max(disc, 0.0)) if disc >= 0 else -b
    t = t if t >= 0 else -b + math.sqrt(max(disc, 0.0))
    p5 = p4 + t * d
    c15 = p5 + LMA_R_FLANK_TOP * n_in
    p6 = internal_tangent_point(c15, LMA_R_FLANK_TOP, c12, LMA_R_TIP)
    return {
        "p1": p1, "c450": c450, "p2": p2, "c90": c90, "p3": p3, "c14": c14, "p4": p4, "p5": p5,
        "c15": c15, "p6": p6, "c12": c12, "disc": disc,
    }  # fmt: skip


def _lma_solve():
    """Solve the three free tangent abscissae of the LMA chain (least squares on the listed ones)."""
    target = np.asarray(LMA_TANGENT_Y)

    def resid(p):
        g = _lma_chain(p)
        got = np.array([g["p6"][0], g["p5"][0], g["p4"][0], g["p3"][0], g["p2"][0], g["p1"][0]])
        return got - target

    sol = least_squares(resid, x0=[target[5], target[4], target[3]], xtol=1e-12, ftol=1e-12)
    return sol.x, resid(sol.x)


@lru_cache(maxsize=1)
def _lma_points_mm() -> tuple[np.ndarray, dict]:
    params, residual = _lma_solve()
    g = _lma_chain(params)
    c12 = g["c12"]
    # flange back: R25 tangent to the back face y = -70 and internally tangent to the R12 tip arc
    dy = LMA_FLANGE_BACK + LMA_R_BACK - c12[0]
    dz = math.sqrt((LMA_R_BACK - LMA_R_TIP) ** 2 - dy * dy)
    c25 = np.array([LMA_FLANGE_BACK + LMA_R_BACK, c12[1] + dz])
    p_back = np.array([LMA_FLANGE_BACK, c25[1]])
    p_t25 = internal_tangent_point(c25, LMA_R_BACK, c12, LMA_R_TIP)
    p_brk = g["p1"] + (LMA_Y_BREAK - g["p1"][0]) * np.array([1.0, LMA_SLOPE_1])
    p_ch = p_brk + (LMA_Y_CHAMFER - LMA_Y_BREAK) * np.array([1.0, LMA_SLOPE_2])
    p_end = p_ch + (LMA_Y_END - LMA_Y_CHAMFER) * np.array([1.0, 1.0])
    h = STEP_MM
    pts = join([
        sample_arc(c25, LMA_R_BACK, p_back, p_t25, h),
        sample_arc(c12, LMA_R_TIP, p_t25, g["p6"], h),
        sample_arc(g["c15"], LMA_R_FLANK_TOP, g["p6"], g["p5"], h),
        sample_line(g["p5"], g["p4"], h),
        sample_arc(g["c14"], LMA_R_ROOT, g["p4"], g["p3"], h),
        sample_arc(g["c90"], LMA_R_THROAT, g["p3"], g["p2"], h),
        sample_arc(g["c450"], LMA_R_TREAD, g["p2"], g["p1"], h),
        sample_line(g["p1"], p_brk, h),
        sample_line(p_brk, p_ch, h),
        sample_line(p_ch, p_end, h),
    ])  # fmt: skip
    info = {
        "tangent_y_mm": [float(g[k][0]) for k in ("p6", "p5", "p4", "p3", "p2", "p1")],
        "tangent_residual_mm": [float(r) for r in residual],
        "r25_centre_mm": [float(v) for v in c25],
    }
    return pts, info


def lma() -> Profile:
    """The LMA wheel tread (CRH2 / CRH380A / CR400AF), constructed from its arc geometry.

    Elements from the flange back (y = -70 mm) to the outer face: R25 (tangent to the back face),
    R12 flange tip centred 16 mm from the back and 16 mm above the tip (flange height 28 mm), R15,
    a straight flank at 70 degrees, R14, R90, R450 through the taping line, a 1:40 cone to
    y = 30 mm, a 1:15 cone to y = 60 mm and a 45 degree chamfer to y = 65 mm. The arcs are tangent
    to their neighbours; the cone breaks at 30 and 60 mm and the chamfer are kinks.

    Source of the element list: the published LMA drawing could not be consulted here; the radii,
    flank angle and tangent abscissae are those identified for the LMA arc sequence in the notes
    accompanying the Wheel-Rail-Interaction-Dataset coordinates (github.com/Legend19960404,
    ``standard_profiles/LMA.txt``, readme "CRH2/CRH380A/CR400AF--LMA"). Fixed exactly: every radius,
    the 70 degree flank, the tip centre (-54, -16) mm, the back face at -70 mm, the R450 passing
    through the taping line and the cone slopes and break abscissae. With those, the tangent chain
    flange tip -> R450 has three degrees of freedom, solved by least squares on the six listed
    tangent abscissae (residuals in ``meta["construction"]``, all below 0.01 mm). Because the
    tangent abscissae were identified from the same coordinate set that the tests compare against,
    that comparison checks the element model (tangency, radii, anchors) rather than being a fully
    independent check of the drawing.

    Sources disagree on the flange face: the VTCM_simulation ``wheel_fade.txt`` "LMA" equals this
    tread within 0.01 mm but its flange face (-52 to -38 mm) differs by up to 2 mm and its outer end
    is not a 45 degree chamfer; the profile here follows the R15 / 70 degree / R14 sequence.

    Metadata (names as in ``contact.geometry.WheelsetGeometry``): ``flange_back`` = ``back_to_back``
    = 1.353 m (distance between the flange backs of the wheelset), ``flange_back_to_taping`` =
    0.070 m, ``r0`` = 0.430 m nominal rolling radius (860 mm diameter, CRH380A).
    """
    pts, info = _lma_points_mm()
    return Profile(
        pts[:, 0] * MM,
        pts[:, 1] * MM,
        "wheel",
        name="LMA",
        source="constructed from the LMA arc geometry (turnout_wear.profiles.builtin.lma)",
        meta={
            "flange_back": 1.353,
            "back_to_back": 1.353,
            "flange_back_to_taping": -LMA_FLANGE_BACK * MM,
            "r0": 0.430,
            "construction": info,
            "spline_sigma": 0.0,
            # the 1:40 / 1:15 junction at 30 mm turns 2.4 deg: a true corner of the drawing
            "kink_angle_deg": 1.0,
        },
    )


# ---------------------------------------------------------------------------------------- CHN60
CHN60_R_CROWN = 300.0
CHN60_R_SHOULDER = 80.0
CHN60_R_CORNER = 13.0
CHN60_SIDE_SLOPE = 1.0 / 20.0  #: head side: outward 1 mm per 20 mm down
CHN60_HEAD_WIDTH = 73.0
#: Tangent abscissae of the R300/R80 and R80/R13 joints (mm). Not read from the GB/T 2585 drawing
#: (not available here) but taken from the circle fit of the VTCM_simulation CHN60 head
#: (centres R80 (+-7.363, -80.13), R13 (+-22.409, -14.838)); see :func:`chn60`.
CHN60_TANGENT_Y = (10.04, 25.33)


@lru_cache(maxsize=1)
def _chn60_points_mm() -> np.ndarray:
    y12, y23 = CHN60_TANGENT_Y
    c300 = np.array([0.0, -CHN60_R_CROWN])
    p12 = upper_point(c300, CHN60_R_CROWN, y12)
    c80 = p12 + CHN60_R_SHOULDER * unit(c300 - p12)
    p23 = upper_point(c80, CHN60_R_SHOULDER, y23)
    c13 = p23 + CHN60_R_CORNER * unit(c80 - p23)
    # side line of slope 1:20 tangent to R13: outward normal (1, slope) normalised
    n_out = unit([1.0, CHN60_SIDE_SLOPE])
    p34 = c13 + CHN60_R_CORNER * n_out
    z_w = p34[1] - (CHN60_HEAD_WIDTH / 2 - p34[0]) / CHN60_SIDE_SLOPE
    p_end = np.array([CHN60_HEAD_WIDTH / 2, z_w])
    h = STEP_MM
    right = join([
        sample_arc(c300, CHN60_R_CROWN, np.array([0.0, 0.0]), p12, h),
        sample_arc(c80, CHN60_R_SHOULDER, p12, p23, h),
        sample_arc(c13, CHN60_R_CORNER, p23, p34, h),
        sample_line(p34, p_end, h),
    ])  # fmt: skip
    left = right[::-1] * np.array([-1.0, 1.0])
    return np.concatenate([left[:-1], right])


def chn60() -> Profile:
    """The Chinese 60 kg/m rail head (GB/T 2585 "60"), constructed from its arc geometry.

    Crown R300 (centre on the rail axis), R80 shoulders and R13 gauge/field corners, each arc
    tangent to the next, then straight head sides inclined 1:20 (widening downward) down to the
    full head width of 73 mm, about 36 mm below the crown. Symmetric; the web and foot are not
    included. Not inclined: the 1:40 cant is applied by the track (``meta["inclined"] = False``).

    Simplification / source note: the two tangent abscissae (R300/R80 at |y| = 10.04 mm, R80/R13 at
    |y| = 25.33 mm) could not be read from the GB/T 2585 drawing here; they are those of a circle fit
    to the VTCM_simulation CHN60 coordinate set, which is also the test reference over the crown, so
    the agreement test there checks the arc/tangency model and the side geometry rather than being
    fully independent.
    """
    pts = _chn60_points_mm()
    return Profile(
        pts[:, 0] * MM,
        pts[:, 1] * MM,
        "rail",
        name="CHN60",
        source="constructed from the CHN60 head arc geometry (turnout_wear.profiles.builtin.chn60)",
        meta={"inclined": False, "head_width": CHN60_HEAD_WIDTH * MM, "spline_sigma": 0.0,
              "kink_angle_deg": 1.0},
    )


# ---------------------------------------------------------------------------------------- files
def _data_file(name: str):
    return resources.files("turnout_wear") / "data" / "profiles" / name


#: The benchmark files are exact samples of analytic profiles written with 8 significant digits
#: (about 1e-9 m): an interpolating spline (no smoothing) keeps their curvature; the default 1 um
#: smoothing of Profile would blur the radius jumps (UIC60 crown R300 came out 14 % off).
_EXACT_FILE_SIGMA = 0.0


def s1002() -> Profile:
    """S1002 wheel of the Manchester contact benchmark (``MBench_S1002_v3.prw``, Apache-2.0).

    Metadata: ``flange_back`` = ``back_to_back`` = 1.360 m (between the flange backs),
    ``flange_back_to_taping`` = 0.070 m, ``r0`` = 0.460 m;
    ``spline_sigma`` = 0 (exact file, curvature from an interpolating spline).
    """
    with resources.as_file(_data_file("MBench_S1002_v3.prw")) as path:
        p = read_profile(path)
    meta = dict(
        p.meta,
        flange_back=1.360,
        back_to_back=1.360,
        flange_back_to_taping=0.070,
        r0=0.460,
        spline_sigma=_EXACT_FILE_SIGMA,
    )
    return p.with_points(p.y, p.z, name="S1002", meta=meta)


def uic60() -> Profile:
    """UIC60 rail of the Manchester contact benchmark (``MBench_UIC60_v3.prr``, Apache-2.0).

    The file is already inclined 1:40 toward the track centre (``meta["inclined"] = True``); its
    origin is its highest point, not the crown centre of the un-canted rail.
    """
    with resources.as_file(_data_file("MBench_UIC60_v3.prr")) as path:
        p = read_profile(path)
    meta = dict(p.meta, inclined=True, cant=math.atan(1.0 / 40.0), spline_sigma=_EXACT_FILE_SIGMA)
    return p.with_points(p.y, p.z, name="UIC60", meta=meta)


_BUILDERS = {"LMA": lma, "CHN60": chn60, "S1002": s1002, "UIC60": uic60}


def builtin_profile(name: str) -> Profile:
    """A built-in profile by name (case-insensitive): ``"LMA"``, ``"CHN60"``, ``"S1002"``, ``"UIC60"``.

    Raises
    ------
    ValueError
        Unknown name (the message lists the known ones).
    """
    key = str(name).upper()
    if key not in _BUILDERS:
        raise ValueError(f"unknown built-in profile {name!r}; known: {', '.join(BUILTIN_NAMES)}")
    return _BUILDERS[key]()
