"""Make the SYNTHETIC example "measured" profile shipped with turnout-wear (it is not a measurement).

    python docs/make_example_profile.py [--out PATH]

Writes ``src/turnout_wear/data/examples/straight_4821_synthetic_30Mt.csv`` (default): the new straight
switch-rail profile of section ``straight_4821`` of the built-in CN18 turnout (4821 mm from the switch
rail tip, the component ``turnout-wear validate --section straight_4821`` compares with), sampled every
0.1 mm along its arc, worn by a smooth Gaussian bump 0.44 mm deep (the paper's field depth at this
section) across the running surface, with seeded measurement noise and a small rigid misplacement of
the "instrument", as a MiniProf-type CSV (``y_mm,z_mm``, mm, points from the gauge side to the field
side). The lower part of the head (deeper than 8 mm below the top) is left unworn: the validation
aligns the profile on it (the automatic reference regions lie 20 mm and more below the top).

It lets a user try ``turnout-wear validate`` and ``turnout-wear calibrate`` end to end
(``example:straight_4821`` names it on the command line). Agreement with it says nothing about the
model: the wear shape and depth were chosen, not measured.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "src" / "turnout_wear" / "data" / "examples" / "straight_4821_synthetic_30Mt.csv"

#: The construction (mm, mrad, um): every number the file's header states.
SECTION = "straight_4821"
DEPTH_MM = 0.44  # the paper's field measurement at this section (README: 0.440 mm)
CENTRE_Y_MM = -18.0  # route-frame y of the deepest point (17.5 mm from the switch rail's gauge point)
SIGMA_MM = 4.0  # Gaussian width: +-2.5 sigma = 20 mm of the running surface; > 0.01 mm over about 22 mm
TAPER_Z_MM = (-4.0, -8.0)  # wear fades out between these heights (full above the first, none below the second)
STEP_MM = 0.1  # sampling along the arc
NOISE_UM = 3.0  # standard deviation of the measurement noise, along the normal
SEED = 4821
TILT_MRAD = 2.0  # rigid misplacement of the "instrument": rotation about the crown origin ...
SHIFT_MM = (0.30, -0.20)  # ... then this shift (dy, dz)


def synthetic_profile():
    """The synthetic worn switch-rail profile (a :class:`turnout_wear.profiles.Profile`, m) and its meta."""
    from turnout_wear.simulation.scenario import default_scenario
    from turnout_wear.simulation.sections import new_section_profile

    # the new profile validate/calibrate compare with (default scenario: the built-in CN18, straight
    # route; the component is the section's machined rail, the straight switch rail)
    new = new_section_profile(default_scenario(), SECTION)
    fine = new.resample(STEP_MM * 1e-3)
    y, z = np.asarray(fine.y), np.asarray(fine.z)
    z_top = float(z.max())
    bump = DEPTH_MM * 1e-3 * np.exp(-0.5 * ((y - CENTRE_Y_MM * 1e-3) / (SIGMA_MM * 1e-3)) ** 2)
    z_full, z_none = (z_top + v * 1e-3 for v in TAPER_Z_MM)
    t = np.clip((z - z_none) / (z_full - z_none), 0.0, 1.0)
    depth = bump * 0.5 * (1.0 - np.cos(math.pi * t))  # smooth 0 -> 1 from z_none up to z_full
    rng = np.random.default_rng(SEED)
    depth = depth + rng.normal(0.0, NOISE_UM * 1e-6, y.size)
    n = fine.normals()
    wy, wz = y - depth * n[:, 0], z - depth * n[:, 1]
    a = TILT_MRAD * 1e-3
    c, s = math.cos(a), math.sin(a)
    my = c * wy - s * wz + SHIFT_MM[0] * 1e-3
    mz = s * wy + c * wz + SHIFT_MM[1] * 1e-3
    meta = {
        "synthetic": True,
        "not_a_measurement": True,
        "generator": "docs/make_example_profile.py",
        "section": SECTION,
        "component": new.name,
        "tonnage_Mt": 30.0,
        "bump": {"depth_mm": DEPTH_MM, "centre_y_mm": CENTRE_Y_MM, "sigma_mm": SIGMA_MM,
                 "taper_below_top_mm": [-v for v in TAPER_Z_MM]},
        "noise_um": NOISE_UM,
        "seed": SEED,
        "misplacement": {"tilt_mrad": TILT_MRAD, "shift_mm": list(SHIFT_MM)},
    }
    worn = fine.with_points(my, mz, name=f"{SECTION} SYNTHETIC worn switch rail (not measured)",
                            source="synthetic: docs/make_example_profile.py", meta=meta)
    return worn, meta


def example_text() -> str:
    """The file's text: the loud SYNTHETIC header, then ``y_mm,z_mm`` rows (mm, 4 decimals)."""
    prof, meta = synthetic_profile()
    head = [
        "# SYNTHETIC EXAMPLE PROFILE - NOT A MEASUREMENT. Made by a program, never measured on a rail.",
        "# synthetic: true",
        "# It stands in for a rail-profilometer measurement of the straight switch rail of section straight_4821",
        "# (built-in CN18 turnout, 4821 mm from the switch rail tip, right rail of the straight route) after 30 Mt.",
        "# How it was made: the new switch-rail profile of that section (turnout-wear's own model), sampled every",
        f"# {STEP_MM:g} mm along its arc; minus a Gaussian wear bump along the inward normal, {DEPTH_MM:g} mm deep",
        f"# (the paper's field depth), centred at y = {CENTRE_Y_MM:g} mm (route frame), sigma {SIGMA_MM:g} mm "
        "(+-2.5 sigma = 20 mm of the head),",
        f"# fading out between {-TAPER_Z_MM[0]:g} and {-TAPER_Z_MM[1]:g} mm below the top (the head deeper down is "
        "unworn: alignment reference);",
        f"# plus Gaussian noise {NOISE_UM:g} um along the normal (seed {SEED}); then tilted {TILT_MRAD:g} mrad and "
        f"shifted by ({SHIFT_MM[0]:g}, {SHIFT_MM[1]:g}) mm",
        "# like a misplaced instrument (validate finds and removes that alignment).",
        "# Agreement with this file says nothing about the model: the wear shape and depth were chosen.",
        "# Regenerate: python docs/make_example_profile.py",
        "# Use: turnout-wear validate RUN/results.nc example:straight_4821 --section straight_4821",
        "# kind: rail",
        "# unit: mm",
        "# name: straight_4821 SYNTHETIC worn switch rail (not measured)",
        "# source: synthetic (docs/make_example_profile.py), not a measurement",
        f"# meta: {json.dumps(meta, sort_keys=True)}",
        "y_mm,z_mm",
    ]
    rows = [f"{y * 1e3:.4f},{z * 1e3:.4f}" for y, z in zip(prof.y, prof.z, strict=True)]
    return "\n".join(head + rows) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output file (default {DEFAULT_OUT})")
    args = ap.parse_args(argv)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(example_text())
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
