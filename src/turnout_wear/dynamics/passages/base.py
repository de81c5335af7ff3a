"""What a passage model takes and gives: the registry, the run's inputs, the per-wheel records.

A passage model gives, for every worn section and every wheel of one passage, where the wheelset runs
(lateral position, yaw) and, per contact, the normal load and the creepages: :class:`WheelPass` records
with :class:`ContactState` contacts, collected in :class:`PassageRecords`. It takes plain data only:

* its own parameters (the fields of the registered frozen dataclass, SI units);
* :class:`PassageInputs`: the train, the wheelset geometry, the :class:`PassageConfig` of the run (speed,
  longitudinal model, wheel load, friction, elastic constants, rail placement, route extent and
  curvature: parsed from the scenario once by the simulation stage), the contact stage's normal patch
  of the run's normal model, and the route's contact tables (:class:`~turnout_wear.contact.geometry.
  route_tables.RouteTables`);
* the worn sections of this call as :class:`PassageSection` (position, the
  :class:`~turnout_wear.contact.geometry.TrackSection` of the current profiles, component labels,
  route curvature).

The simulation stage turns the records into contact patches and wear; no passage model calls back
into it.

The interface of a passage model (the registry's ``requires``)::

    passes(inputs: PassageInputs, sections: Sequence[PassageSection], update_index: int = 0,
           map_fn=None) -> PassageRecords

``update_index`` numbers the draws of the passages (the wear loop's profile updates before this call,
or its draw with sub-steps, which repeat it to simulate the same passages again; a model that varies
its passages derives its seeds from it); ``map_fn(fn, items, label=None) -> list`` computes independent pieces
(sections, realisations), e.g. in parallel processes, with results bit-identical to the serial map;
``label`` names the items for progress ("passages", "contact tables") and changes nothing else.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from turnout_wear.registry import Registry

#: The passage models by name (``dynamics.model``); their parameters are built from several scenario keys
#: (:func:`turnout_wear.simulation.models.passage_parameters`).
PASSAGE_MODELS = Registry("passage model", field="dynamics.model", params_field="dynamics",
                          requires=("passes",), sources=("turnout_wear.dynamics.passages",))


@dataclass(frozen=True)
class ContactState:
    """One contact of a wheel: load and creepages from the passage model (conventions' frame).

    Attributes
    ----------
    N : float
        Normal load (N).
    xi, eta, phi : float
        Longitudinal and lateral creepage, spin (1/m).
    y_rail : float
        Lateral contact position on the rail (m, conventions' frame); NaN if unknown.
    rail_index : int
        Rail component carrying the contact; -1 if unknown.
    point : ContactPoint or None
        The contact point on the current section when the passage model searched it (quasi-static);
        None: the simulation stage matches the contact to the nearest point of its own search.
    patch : ContactPatch or None
        The normal patch of ``point`` under ``N`` when the passage model built it.
    patch_fallback : bool
        Whether ``patch`` is the Hertz fallback of the run's normal model.
    """

    N: float
    xi: float
    eta: float
    phi: float
    y_rail: float = math.nan
    rail_index: int = -1
    point: object = None
    patch: object = None
    patch_fallback: bool = False


@dataclass
class WheelPass:
    """The state of one wheel crossing one section.

    Attributes
    ----------
    wheel : str
        Label (``car1_ws1_left``).
    side : str
        ``left`` or ``right``.
    y, psi : float
        Wheelset lateral displacement (m, positive left) and yaw (rad), relative to the rails of the
        section: the simulation stage searches the contact points there.
    V : float
        Rolling speed (m/s).
    weight : float
        How many wheel passages of the simulated unit this record stands for (quadrature weight).
    contacts : list of ContactState
        The contacts of the wheel.
    wheelset_contact : WheelsetContact or None
        The rigid contact search at ``(y, psi)`` on the current section, when the passage model made it.
    """

    wheel: str
    side: str
    y: float
    psi: float
    V: float
    weight: float = 1.0
    contacts: list[ContactState] = field(default_factory=list)
    wheelset_contact: object = None


@dataclass(frozen=True)
class PassageRecords:
    """What one call of a passage model gives.

    Attributes
    ----------
    wheels : list
        Per section (in the order given), a list of ``[left, right]`` :class:`WheelPass` pairs.
    seeds : tuple of int
        Synthesis seeds of the track irregularity realisations of the call (empty if none).
    result : xarray.Dataset or None
        The dynamics' record of the last simulated passage (multibody; about 30 MB for 4 cars).
    """

    wheels: list
    seeds: tuple[int, ...] = ()
    result: object = None


@dataclass(frozen=True, eq=False)
class PassageConfig:
    """The conditions every passage of a run shares; parsed from the scenario once (simulation stage).

    Attributes
    ----------
    route : str
        ``straight`` or ``diverging``.
    speed_kmh : float
        Running speed (km/h, the dynamics' input unit); :attr:`speed_m_s` in SI.
    longitudinal : str
        ``traction`` (traction balances the running resistance) or ``traditional`` (coasting).
    wheel_load_N : float
        Static vertical wheel load (N): half the axle load times g.
    friction : float
        Coefficient of friction.
    E_Pa, nu : float
        Young's modulus (Pa) and Poisson's ratio of wheel and rail.
    rail_offset_m : float
        Lateral distance of every rail's placement from the track centre line (m; the plain rail's,
        :meth:`~turnout_wear.contact.geometry.TrackSection.offset`).
    route_start_m, route_end_m : float
        Extent of the route's layout (m).
    curvature_knots : (ndarray, ndarray)
        Route positions (m) and curvature (1/m) of the route, for the dynamics.
    """

    route: str
    speed_kmh: float
    longitudinal: str
    wheel_load_N: float
    friction: float
    E_Pa: float
    nu: float
    rail_offset_m: float
    route_start_m: float
    route_end_m: float
    curvature_knots: tuple

    @property
    def speed_m_s(self) -> float:
        """Running speed (m/s)."""
        return self.speed_kmh / 3.6


@dataclass(frozen=True, eq=False)
class PassageInputs:
    """The plain data every call of a run's passage model takes.

    Attributes
    ----------
    train : Train
    wheelset : WheelsetGeometry
    config : PassageConfig
    normal_patch : callable
        ``normal_patch(cp, N) -> (ContactPatch, fell_back)``: the contact stage's patch of the run's
        normal model (:func:`turnout_wear.contact.mechanics.normal_patch` with its model and constants).
    route_tables : RouteTables or None
        The route's contact tables (multibody).
    """

    train: object
    wheelset: object
    config: PassageConfig
    normal_patch: Callable
    route_tables: object = None


@dataclass(frozen=True, eq=False)
class PassageSection:
    """One worn position of a passage: both rails on their current profiles.

    Attributes
    ----------
    x_m : float
        Route position (m).
    track : TrackSection
        The section of both sides' current profiles.
    labels : tuple
        Component labels per side, ``(left labels, right labels)``.
    curvature_per_m : float
        Route curvature at ``x_m`` (1/m, positive left).
    """

    x_m: float
    track: object
    labels: tuple
    curvature_per_m: float


def kinematic_creepages(angle: float, rolling_radius: float, b: float, side: str, *, r0: float,
                        omega: float, psi: float = 0.0, ydot_V: float = 0.0, psidot_V: float = 0.0,
                        curvature: float = 0.0) -> tuple[float, float, float]:
    """Creepages of one contact of a rigid wheelset from its kinematics (conventions' contact frame).

    With ``sigma = +1`` for the left wheel and ``-1`` for the right, the rigid slip of the wheel
    material point against the rail, divided by ``V``, is (small angles, no roll rate; e.g. Kalker 1967,
    Wickens 2003, ch. 2)::

        xi  = 1 - (1 + omega) r / r0 - sigma b (kappa + psidot / V)
        eta = (ydot / V - psi) / cos(delta)          (projected on the field-side tangent)
        phi = -(1 + omega) sin(delta) / r0 + sigma (kappa + psidot / V) cos(delta)

    where ``b`` is the lateral distance of the contact from the track centre line, ``delta`` the
    contact angle and ``omega = Omega r0 / V - 1`` the relative spin of the wheelset. ``eta`` and
    ``phi`` take the sign of the mirrored frame on the left rail (``sigma``), so a symmetric wheelset
    gives mirror-image creepages on its two wheels.

    Parameters
    ----------
    angle, rolling_radius, b : float
        Contact angle (rad), wheel rolling radius at the contact (m), lateral lever (m).
    side : {"left", "right"}
    r0, omega, psi, ydot_V, psidot_V, curvature : float
        Nominal radius (m), relative spin, yaw (rad), lateral velocity / V, yaw rate / V (1/m),
        route curvature (1/m, positive left).
    """
    sigma = 1.0 if side == "left" else -1.0
    turn = curvature + psidot_V
    xi = 1.0 - (1.0 + omega) * rolling_radius / r0 - sigma * b * turn
    eta = sigma * (ydot_V - psi) / math.cos(angle)
    phi = -(1.0 + omega) * math.sin(angle) / r0 + sigma * turn * math.cos(angle)
    return xi, eta, phi


def gauss_hermite_positions(mean: float, sd: float, n: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """Points and weights (summing to 1) of an ``n``-point Gauss-Hermite rule for ``N(mean, sd^2)``."""
    if sd <= 0:
        return np.array([mean]), np.array([1.0])
    x, w = np.polynomial.hermite_e.hermegauss(n)
    return mean + sd * x, w / w.sum()
