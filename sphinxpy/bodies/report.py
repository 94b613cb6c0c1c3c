"""The body report of ``sphinxpy check``: one line per body (kind, material, lattice,
particle count, mass and mass / (density x analytic volume)), the particle limit and the
overlap warnings."""

from __future__ import annotations

import warnings

from sphinxpy.bodies.generate import BodyWarning, generate, particle_limit
from sphinxpy.physics.geometry import geometry_kind, ring_weight

__all__ = ["body_report", "checked_bodies"]

_MASS_UNIT = {1: "g/cm^2", 2: "g/cm", 3: "g"}      # mass per unit area, length, or mass


def body_report(deck, parts, notes=()) -> list[str]:
    """Report lines of a deck's generated bodies.

    Parameters
    ----------
    deck : sphinxpy.deck.Deck
    parts : list of (Statement, BodyParticles)
        The output of :func:`sphinxpy.bodies.generate` with ``empty=True``.
    notes : sequence of str
        Warnings met while generating (printed after the bodies).

    Returns
    -------
    list of str
        ``mass`` is density x the particles' volume [g in 3D, g/cm in 2D, g/cm^2 in 1D;
        in a curvilinear geometry that of the rings or shells: g, g/cm in 1D cylindrical];
        the ratio compares it with density x the exact volume of the body's shape (of
        revolution, by quadrature, in a curvilinear geometry; below 1 where overlapping
        bodies took part of it).
    """
    kind = geometry_kind(deck)
    unit = _MASS_UNIT[deck.ndim if kind == "cartesian" else
                      (2 if kind == "cylindrical" and deck.ndim == 1 else 3)]
    lines = []
    for index, (stmt, bp) in enumerate(parts):
        if stmt["overlap"] == "cut":
            lines.append(f"  body {index + 1:<4} {stmt.label} at {stmt.file}:{stmt.line}, a "
                         f"hole (overlap = cut): removed {bp.removed} particles of earlier "
                         "bodies")
            continue
        mass = stmt["density"] * float(bp.volume @ ring_weight(kind, deck.ndim, bp.x, bp.volume))
        ratio = mass / (stmt["density"] * bp.shape_volume)
        line = (f"  body {index + 1:<4} {stmt.label} at {stmt.file}:{stmt.line}, material "
                f"{stmt['material']}, {stmt['lattice']} dx {bp.dx:g} cm: {bp.x.shape[0]} "
                f"particles, "
                f"mass {mass:.6g} {unit}, mass/(density x volume) {ratio:.6f}")
        if bp.region.method != "exact":
            line += f" (volume by quadrature, +-{bp.region.error / bp.shape_volume:.1e})"
        lines.append(line)
    lines.append(f"  limit     {particle_limit()} particles (environment variable "
                 "SPHINXPY_MAX_PARTICLES)")
    return lines + [f"  warning   {note}" for note in notes]


def checked_bodies(deck):
    """The bodies of a deck and their report, overlap warnings gathered into the report.

    Returns
    -------
    parts : list of (Statement, BodyParticles)
        Every body, those without particles (holes, covered bodies) included.
    lines : list of str
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", BodyWarning)
        parts = generate(deck, empty=True)
    notes = [str(w.message) for w in caught if issubclass(w.category, BodyWarning)]
    for other in caught:
        if not issubclass(other.category, BodyWarning):
            warnings.warn_explicit(other.message, other.category, other.filename, other.lineno)
    return parts, body_report(deck, parts, notes)
