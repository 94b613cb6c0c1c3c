"""Physics packages.  Each declares, in its own module, its deck keywords, per-particle
fields, per-material models with their constant slots, run controls and time-step votes
(:mod:`sphinxpy.physics.registry`); the deck schema, the particle state, restarts, output
and the generated Fortran binding (:mod:`sphinxpy.physics.codegen`) follow from them.

:data:`PACKAGES` is the one list of packages, in canonical order (deck sections, fields,
arguments of the generated binding).  A new package adds one line here.
"""

from sphinxpy.physics import (artificial_stress, boundary, damage, eos, geometry, gravity,
                              hydro, method, smoothing, strength, viscosity)
from sphinxpy.physics.registry import Layout

PACKAGES = (
    method.PACKAGE,
    hydro.PACKAGE,
    geometry.PACKAGE,
    boundary.PACKAGE,
    viscosity.PACKAGE,
    artificial_stress.PACKAGE,
    smoothing.PACKAGE,
    eos.PACKAGE,
    strength.PACKAGE,
    damage.PACKAGE,
    method.MLS,
    gravity.PACKAGE,
)


def layout(active=None) -> Layout:
    """The layout of the registered packages with the given optional ones active (None: all)."""
    return Layout(PACKAGES, active)


def active_packages(deck, materials=None) -> frozenset:
    """Names of the optional packages a deck needs."""
    return frozenset(p.name for p in PACKAGES
                     if p.optional and p.active(deck, materials))


__all__ = ["PACKAGES", "layout", "active_packages"]
