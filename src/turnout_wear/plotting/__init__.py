"""Plotting of turnout-wear: figures of profiles, sections, contact, runs, sweeps and validation.

Figures are made with :func:`subplots` (a :class:`matplotlib.figure.Figure` without pyplot): no global
backend is set and no pyplot state is kept, so figures are safe in worker processes and threads, and
saving needs no display.
"""

from __future__ import annotations

from matplotlib.figure import Figure


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, constrained_layout: bool = False, **kw):
    """A new figure and its axes, like ``matplotlib.pyplot.subplots`` but without pyplot.

    ``kw`` goes to :meth:`matplotlib.figure.Figure.subplots` (``sharex``, ``squeeze``, ``gridspec_kw``,
    ``height_ratios``, ...). The figure is released when it is no longer referenced (no ``close``).
    """
    fig = Figure(figsize=figsize, constrained_layout=constrained_layout)
    return fig, fig.subplots(nrows, ncols, **kw)


def figure(**kw):
    """A new empty :class:`matplotlib.figure.Figure` (no pyplot)."""
    return Figure(**kw)
