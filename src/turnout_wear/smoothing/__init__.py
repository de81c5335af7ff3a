"""Smoothing stage: remove the jagged noise of simulated wear distributions.

``smooth(values, dx, method=NAME, **params)`` with ``NAME`` one of :data:`SMOOTHERS` (``none``,
``moving_average``, ``median``, ``gaussian``, ``vondrak``, ``adaptive_turnout``, ``adaptive_turnout_paper``); Vondrak's measures of
fit and smoothness with :func:`vondrak_measures`. :class:`WearCurve` is the raw wear distribution that
the smoothing comparison (:mod:`turnout_wear.studies.smoothing_methods`) takes.

Every public module of this package is imported here (:meth:`~turnout_wear.registry.Registry.discover`):
a new method is one new module whose class registers itself.
"""

from turnout_wear.smoothing.adaptive import AdaptiveTurnoutPaper
from turnout_wear.smoothing.adaptive_ici import AdaptiveTurnout
from turnout_wear.smoothing.base import SMOOTHERS, make_smoother, smooth
from turnout_wear.smoothing.curves import WearCurve
from turnout_wear.smoothing.fixed import Gaussian, Median, MovingAverage, NoSmoothing
from turnout_wear.smoothing.vondrak import Vondrak, third_differences, vondrak_measures

SMOOTHERS.discover()

__all__ = [
    "SMOOTHERS",
    "AdaptiveTurnout",
    "AdaptiveTurnoutPaper",
    "Gaussian",
    "Median",
    "MovingAverage",
    "NoSmoothing",
    "Vondrak",
    "WearCurve",
    "make_smoother",
    "smooth",
    "third_differences",
    "vondrak_measures",
]
