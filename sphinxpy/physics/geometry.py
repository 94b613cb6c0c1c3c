"""Geometries: Cartesian 1D, 2D and 3D, and the curvilinear ones of a symmetric problem,
1D cylindrical, 1D spherical and 2D axisymmetric (RZ), after the area-weighted SPH of
Spheral's RZ hydrodynamics (Owen et al., LLNL Spheral; docs/geometry.md).

In a curvilinear geometry a particle stands for a ring (RZ, 1D cylindrical: per unit length)
or a spherical shell (1D spherical) of mass m about the axis or centre r = 0, whose radius is
the last coordinate (x in 1D, y in RZ, where x is the axial coordinate z).  The pair sums run
in the plane of the coordinates with the weighted masses m' = m / w(r), w = 2 pi r or 4 pi r^2,
so that sum_j m'_j W_ij is the density; the hoop terms (v_r / r in the strain rate, the
density and energy rates, the hoop stresses in the momentum equation) are per-particle sources
after the pair pass (fortran/geometry/geom_hoop.f90).  The axis (or centre) is a reflecting
plane of ghost particles, made by the boundary package.  The time step keeps the weight of every
ring or shell from changing by more than cfl of itself in a step (vote ``hoop``).
"""

from __future__ import annotations

import numpy as np

from sphinxpy.physics.registry import Control, Package

#: Deck geometry -> (space dimensions, kind).  The radius of a curvilinear geometry is the
#: last coordinate (x in 1D, y in RZ); kind ``cylindrical`` has w(r) = 2 pi r, ``spherical``
#: w(r) = 4 pi r^2.
GEOMETRIES = {"1d": (1, "cartesian"), "2d": (2, "cartesian"), "3d": (3, "cartesian"),
              "1d-cylindrical": (1, "cylindrical"), "1d-spherical": (1, "spherical"),
              "rz": (2, "cylindrical")}
KINDS = {"cartesian": 0, "cylindrical": 1, "spherical": 2}


def geometry_kind(deck) -> str:
    """``cartesian``, ``cylindrical`` (1D cylindrical, RZ) or ``spherical`` of a deck."""
    return GEOMETRIES[deck.section("geometry")["dimension"]][1]


def curvilinear(deck) -> bool:
    """Whether the deck's particles are rings or shells about an axis or centre."""
    return geometry_kind(deck) != "cartesian"


def ring_weight(kind: str, ndim: int, x: np.ndarray, dr=None) -> np.ndarray:
    """w of particles at positions x (n, 3) [cm]: 2 pi r [cm] (cylindrical), 4 pi (r^2 +
    dr^2/12) [cm^2] (spherical: the volume of a shell of thickness dr [cm] over dr, exactly)
    or 1 (Cartesian), r the last coordinate; a particle's mass is its density times its
    volume (length in 1D, area in 2D) times w.  The core's w (geom_hoop ring_weight) takes
    dr = h / h_over_dx."""
    if kind == "cartesian":
        return np.ones(x.shape[0])
    r = np.abs(x[:, ndim - 1])
    if kind == "cylindrical":
        return 2.0 * np.pi * r
    return 4.0 * np.pi * (r * r + np.asarray(dr) ** 2 / 12.0)


PACKAGE = Package(
    "geometry", "Cartesian or curvilinear (1D cylindrical, 1D spherical, RZ) geometry.",
    controls=(Control("geometry", "choice", "cartesian", "kind of geometry: cartesian, "
                      "cylindrical (1D cylindrical, RZ: rings about the axis) or spherical "
                      "(1D: shells)", codes=KINDS, from_deck=geometry_kind),),
    votes=("hoop",),
    scratch_bytes=lambda ndim, controls: 8,     # the weighted masses
)

__all__ = ["PACKAGE", "GEOMETRIES", "KINDS", "geometry_kind", "curvilinear", "ring_weight"]
