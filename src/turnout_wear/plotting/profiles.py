"""Figures of wheel and rail profiles (millimetre axes, equal aspect)."""

from __future__ import annotations

from pathlib import Path

from turnout_wear.plotting import subplots


def plot_profiles(profiles, out=None, *, title: str | None = None, show_kinks: bool = True):
    """Draw one or more profiles in the profile frame, in mm, with equal axis scales.

    Parameters
    ----------
    profiles : Profile or sequence of Profile
        Drawn as given (conventions frame: ``y`` toward the field side, ``z`` up, so a wheel's flange
        points down toward the rail).
    out : path-like, optional
        Save the figure there (format from the suffix, e.g. ``.png``, ``.pdf``).
    title : str, optional
        Figure title (default: the profile names).
    show_kinks : bool
        Mark the kink vertices (true corners) with dots.

    Returns
    -------
    matplotlib.figure.Figure
    """
    items = [profiles] if hasattr(profiles, "kind") else list(profiles)
    fig, ax = subplots(figsize=(8, 4.5), constrained_layout=True)
    for p in items:
        label = f"{p.name or 'profile'} ({p.kind})"
        (line,) = ax.plot(p.y * 1e3, p.z * 1e3, lw=1.4, label=label)
        if show_kinks and p.kinks.size:
            ax.plot(p.y[p.kinks] * 1e3, p.z[p.kinks] * 1e3, "o", ms=3, color=line.get_color())
    ax.axhline(0.0, color="0.7", lw=0.6, zorder=0)
    ax.axvline(0.0, color="0.7", lw=0.6, zorder=0)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("y (mm), toward the field side")
    ax.set_ylabel("z (mm), up")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title if title is not None else ", ".join(p.name or p.kind for p in items))
    if out is not None:
        fig.savefig(Path(out), dpi=150)
    return fig
