"""Bodies of a curvilinear geometry (1D cylindrical, 1D spherical, RZ): the part of each body
at radius r >= 0, revolved about the axis (or centre).

A deck shape is filled as in the Cartesian geometry of the same dimension; then only its
particles at r > 0 are kept (r is x in 1D, y in RZ), each the ring or shell swept by its cell:
its mass is density x cell volume x w(r) (:func:`sphinxpy.physics.geometry.ring_weight`).  The
axis is a reflecting plane of ghost particles, which continues the lattice across it only when
the lattice rows nearest to the axis lie at half a spacing from it: a body that straddles the
axis must have a cubic lattice with no row on the axis (an even number of cells across a
fitted diameter; a box from r = 0).  The volume of a body is that of its solid of revolution
(2 pi or 4 pi times the moment of its r >= 0 part, by quadrature).
"""

from __future__ import annotations

import numpy as np

from sphinxpy.bodies.deck_body import body_error, shape_of
from sphinxpy.physics.geometry import geometry_kind, ring_weight

__all__ = ["fold", "revolved_volume"]

#: Quadrature points per axis of :func:`revolved_volume`.
_QUADRATURE = {1: 200_000, 2: 1000}


def fold(deck, parts):
    """The bodies' particles at r > 0, checked against the axis (module docstring).

    Parameters
    ----------
    deck : sphinxpy.deck.Deck
        A deck of a curvilinear geometry.
    parts : list of (Statement, BodyParticles)
        The bodies as :func:`sphinxpy.bodies.generate` makes them in the plane.

    Returns
    -------
    list of (Statement, BodyParticles)
        The same bodies with the particles at r > 0 only; ``shape_volume`` is the volume
        of the shape's solid of revolution.
    """
    axis = deck.ndim - 1
    out = []
    for stmt, bp in parts:
        r = bp.x[:, axis]
        if r.size and r.min() < 0.0 < r.max():
            _check_straddling(stmt, bp, r)
        keep = r > 0.0
        bp.x, bp.volume, bp.velocity = bp.x[keep], bp.volume[keep], bp.velocity[keep]
        if r.size and not keep.any():
            raise body_error(stmt, "center" if "center" in stmt.values else "lower",
                             f"lies entirely at r < 0 in geometry "
                             f"{deck.section('geometry')['dimension']}; the radius is >= 0")
        if np.any(bp.velocity[:, deck.ndim:] != 0.0):
            raise body_error(stmt, "spin", "a body of a curvilinear geometry cannot spin")
        bp.shape_volume = revolved_volume(shape_of(stmt, deck.ndim), deck)
        out.append((stmt, bp))
    return out


def _check_straddling(stmt, bp, r):
    """Refuse a body across the axis whose lattice does not continue through the mirror."""
    if stmt["lattice"] != "cubic":
        raise body_error(stmt, "lattice", f"lattice = {stmt['lattice']} across the axis: the "
                         "mirror images of the particles near it would not continue the "
                         "lattice; use lattice = cubic")
    nearest = np.abs(r).min()
    rows = np.abs(r) / (2.0 * nearest) - 0.5 if nearest > 0.0 else np.zeros(1)
    if nearest < 0.25 * bp.dx or np.abs(rows - np.round(rows)).max() > 1e-6:
        raise body_error(stmt, "dx", f"its lattice has a row {nearest:g} cm from the axis "
                         f"(dx = {bp.dx:g} cm); across the axis the rows must lie at (k + 1/2) "
                         "spacings from it: give the body an even number of cells across its "
                         "diameter, or make it a box starting at r = 0")


def revolved_volume(shape, deck) -> float:
    """Volume [cm^3, or cm^2 per unit length in 1D cylindrical] of the solid swept by the
    r >= 0 part of a shape's slice: the integral of w(r) over it, by the midpoint rule."""
    ndim, kind = deck.ndim, geometry_kind(deck)
    lo, hi = shape.bounds(ndim)
    lo, hi = lo[:ndim].copy(), hi[:ndim].copy()
    lo[-1] = max(lo[-1], 0.0)
    if hi[-1] <= lo[-1]:
        return 0.0
    count = _QUADRATURE[ndim]
    axes = [lo[d] + (np.arange(count) + 0.5) * (hi[d] - lo[d]) / count for d in range(ndim)]
    cell = float(np.prod((hi - lo) / count))
    total = 0.0
    for first in np.array_split(axes[0], max(count // 100, 1)):    # a slab at a time
        grid = np.meshgrid(first, *axes[1:], indexing="ij")
        points = np.zeros((grid[0].size, 3))
        points[:, :ndim] = np.stack([g.ravel() for g in grid], axis=1)
        inside = shape.contains(points)
        total += float(ring_weight(kind, ndim, points[inside], 0.0).sum()) * cell
    return total
