"""Kalker's exact three-dimensional half-space theory of rolling contact, as CONTACT (Vollebregt) solves it.

* :mod:`.influence`: Boussinesq-Cerruti influence coefficients of uniform traction on rectangular
  elements (Love 1929), applied by zero-padded FFT;
* :mod:`.solver`: the normal problem (NORM, Polonsky-Keer conjugate gradients) and the steady-rolling
  tangential problem (TANG, Coulomb friction, Anderson-accelerated marching) on a grid;
* :mod:`.normal`: the ``kalker_exact`` normal model (a grid patch from the contact point's gap;
  registered in ``NORMAL_MODELS``);
* :mod:`.tangential`: the ``kalker_exact`` tangential model (registered in ``TANGENTIAL_MODELS``).

The models are reached through the registries
(``NORMAL_MODELS.build("kalker_exact")``, ``TANGENTIAL_MODELS.build("kalker_exact")``), which list the
two modules in their ``sources``; this package's ``__init__`` imports nothing, so that the registries
can import the models without a cycle.
"""
