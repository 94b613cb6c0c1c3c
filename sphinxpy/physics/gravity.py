"""External gravity: a uniform acceleration g on every particle (the paper lists external
gravitation among SPHINX's physics).

dv_i/dt += g; the potential energy U = -sum_i m_i g . x_i is booked with the particles'
kinetic and internal energy, so their total is conserved.  Off unless the deck gives a
nonzero g: then the core does nothing for it.
"""

import numpy as np

from sphinxpy.keywords import Section, vector_param
from sphinxpy.physics.registry import Control, Package

GRAVITY = Section("gravity", "Uniform external gravitational acceleration.", params=(
    vector_param("g", "Acceleration of gravity (e.g. 0 -9.81 m/s^2 in 2D).", "acceleration",
                 default=0.0, example="-9.81e-10"),
))


def _g(deck):
    """The deck's g as three components [cm/us^2]."""
    g = np.zeros(3)
    g[:deck.ndim] = deck.section("gravity")["g"]
    return tuple(g)


def potential_energy(state, controls) -> float:
    """U = -sum_i m_i g . x_i [g cm^2/us^2] (zero at x = 0)."""
    return -float(state.m @ (state.x @ np.asarray(controls.gravity)))


PACKAGE = Package(
    "gravity", "Uniform external gravity and its potential energy.",
    sections=(GRAVITY,),
    controls=(Control("gravity", "real", (0.0, 0.0, 0.0), "gravitational acceleration g "
                      "[cm/us^2]", width=3, from_deck=_g),),
    extra_energy=potential_energy,
)

__all__ = ["PACKAGE", "GRAVITY", "potential_energy"]
