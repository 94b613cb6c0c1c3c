"""Cases with a known answer, recognised from a deck, and the errors of a run against it.

Each answer (a module of :mod:`sphinxpy.analysis.answers`, the interface in
:class:`~sphinxpy.analysis.answers.base.KnownAnswer`) runs a :class:`sphinxpy.run.Simulation`
to the deck's stop time and returns named relative or absolute errors, the first of which is
the primary one (what ``sphinxpy converge`` fits orders to):

* :class:`RiemannAnswer`: a 1D shock tube of two ideal-gas boxes (Sod, Toro's tests 1-5, two
  colliding streams), the exact Riemann solution: L1(rho), the star pressure and velocity;
* :class:`HugoniotAnswer`: a 1D plate impact of Mie-Grueneisen bodies, with or without
  elastic-perfectly-plastic strength, the Hugoniot state: sigma_xx, the particle velocity;
* :class:`NohAnswer`: Noh's implosion, planar (1D, RZ), cylindrical (1D, a 2D quarter, RZ)
  or spherical (1D, RZ, a 3D octant), the exact solution: L1(rho), the plateau density, the
  shock radius;
* :class:`ElasticWaveAnswer`: a planar impact of one elastic material (1D, or a 2D strip in
  uniaxial strain), the longitudinal wave speed c_L = sqrt((K + 4G/3)/rho) at the deck's
  tracers: its relative error;
* :class:`SwegleAnswer`: a 1D bar in uniform tension, the growth rate of the tensile
  instability from SPH's linear dispersion relation (none for the cures): the rate's error.

:func:`known_answer` picks the answer a deck has, or raises :class:`SetupError` saying which
cases are known.
"""

from __future__ import annotations

from sphinxpy.analysis.answers.elastic_wave import ElasticWaveAnswer
from sphinxpy.analysis.answers.hugoniot import HugoniotAnswer
from sphinxpy.analysis.answers.noh import NohAnswer
from sphinxpy.analysis.answers.riemann_tube import RiemannAnswer
from sphinxpy.analysis.answers.swegle import SwegleAnswer
from sphinxpy.errors import SetupError

__all__ = ["KNOWN", "ElasticWaveAnswer", "HugoniotAnswer", "NohAnswer", "RiemannAnswer",
           "SwegleAnswer", "known_answer"]

#: The known answers, tried in this order.
KNOWN = (RiemannAnswer, HugoniotAnswer, NohAnswer, ElasticWaveAnswer, SwegleAnswer)


def known_answer(deck, materials):
    """The known answer of a deck (the first of :data:`KNOWN` that recognises it).

    Raises
    ------
    SetupError
        When no known answer fits the deck, listing the cases that have one.
    """
    for answer in KNOWN:
        found = answer.from_deck(deck, materials)
        if found is not None:
            return found
    kinds = "; ".join(a.kind for a in KNOWN)
    raise SetupError(f"deck {deck.path} has no known answer to converge to (known: {kinds})")
