"""Example profiles shipped with turnout-wear (``turnout_wear/data/examples``) for trying the validation.

They are SYNTHETIC: made by a program (``docs/make_example_profile.py`` in the repository), not
measured; each file's header says so and how it was made. On the command line ``example:NAME`` stands
for the file wherever ``validate`` and ``calibrate`` take a measured profile::

    turnout-wear validate RUN/results.nc example:straight_4821 --section straight_4821

From Python: :func:`example_path`.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

#: Example name -> (file in ``turnout_wear/data/examples``, what it is).
EXAMPLES = {
    "straight_4821": (
        "straight_4821_synthetic_30Mt.csv",
        "SYNTHETIC worn straight switch rail of section straight_4821 (0.44 mm Gaussian wear bump, 3 um "
        "noise, misplaced 2 mrad / 0.3 mm): not a measurement",
    ),
}
#: Prefix of an example on the command line.
PREFIX = "example:"


def example_path(name: str = "straight_4821") -> Path:
    """Path of the shipped example profile ``name`` (see :data:`EXAMPLES`).

    Raises
    ------
    ValueError
        If there is no such example (the message lists them).
    """
    if name not in EXAMPLES:
        raise ValueError(f"example: no example profile {name!r}; available: {', '.join(sorted(EXAMPLES))}")
    return Path(str(resources.files("turnout_wear") / "data" / "examples" / EXAMPLES[name][0]))


def resolve_profile_arg(text: str) -> Path:
    """A measured-profile argument: ``example:NAME`` -> :func:`example_path`, anything else a path."""
    if text.startswith(PREFIX):
        return example_path(text[len(PREFIX):])
    return Path(text)
