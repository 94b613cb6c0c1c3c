"""One deck ``body`` statement read into a placed shape, its spacing and its motion.

Keyword combinations the schema cannot express (keywords of the wrong dimension, speed
with velocity, a tube whose bore is wider than it) become :class:`DeckError` s naming
the statement's file and line.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.bodies import rotations
from sphinxpy.bodies.shapes import Ball, Box, Cone, Cylinder, Frame, Primitive, Rod, Shell

__all__ = ["body_error", "check_statement", "radial_velocity", "shape_of", "spin_vector",
           "translation"]

#: Keywords that need at least this deck dimension.
_MIN_NDIM = {"rotation": 2, "spin": 2, "spin_center": 2, "rotation_axis": 3, "euler": 3,
             "spin_axis": 3, "elevation": 3}


def body_error(stmt, keyword: str, message: str):
    """A one-line DeckError at a body statement's file and line."""
    from sphinxpy.deck.syntax import DeckError   # the deck imports this package's keywords
    return DeckError(f"body {stmt.label}: {message}", stmt.file, stmt.line, keyword)


def _given(stmt, name: str) -> bool:
    return stmt[name] is not None


def check_statement(stmt, ndim: int) -> None:
    """Raise a DeckError for keyword combinations that do not fit together or the deck's
    dimension (the schema checked each keyword alone)."""
    for name, least in _MIN_NDIM.items():
        if _given(stmt, name) and ndim < least:
            raise body_error(stmt, name, f"'{name}' needs geometry {least}d or 3d"
                             if least == 2 else f"'{name}' is for geometry 3d only")
    if _given(stmt, "rotation") and _given(stmt, "euler"):
        raise body_error(stmt, "euler", "give 'rotation' or 'euler', not both")
    for name, needs in (("rotation_axis", "rotation"), ("spin_axis", "spin"),
                        ("spin_center", "spin"), ("angle", "speed"), ("elevation", "speed"),
                        ("radial_center", "radial_velocity")):
        if _given(stmt, name) and not _given(stmt, needs):
            raise body_error(stmt, name, f"'{name}' without '{needs}'")
    if _given(stmt, "seed") and stmt["lattice"] != "packed":
        raise body_error(stmt, "seed", "'seed' is for lattice = packed")
    if _given(stmt, "speed") and np.any(stmt["velocity"] != 0.0):
        raise body_error(stmt, "speed", "give 'velocity' or 'speed' (with angle), not both")
    if ndim == 1 and _given(stmt, "angle") and stmt["angle"] % 180.0 != 0.0:
        raise body_error(stmt, "angle", f"in 1d 'angle' is 0 or 180, got {stmt['angle']:g}")
    for name in ("axis", "rotation_axis", "spin_axis"):
        if _given(stmt, name) and not np.any(stmt[name] != 0.0):
            raise body_error(stmt, name, f"'{name}' must not be the zero vector")
    kind = stmt.label
    if kind == "cylinder" and stmt["inner_radius"] >= stmt["radius"]:
        raise body_error(stmt, "inner_radius", f"'inner_radius' ({stmt['inner_radius']:g}) "
                         f"must be less than 'radius' ({stmt['radius']:g})")
    if kind == "cylinder" and ndim == 1 and stmt["inner_radius"] > 0:
        raise body_error(stmt, "inner_radius", "a tube has no particles on its axis, so "
                         "none in 1d")
    if kind == "rod" and stmt["length"] < stmt["radius"]:
        raise body_error(stmt, "length", f"a rod's 'length' ({stmt['length']:g}, tail to "
                         f"tip) must be at least its 'radius' ({stmt['radius']:g})")


def _body_rotation(stmt, ndim: int):
    """Rotation matrix (3, 3) of the ``rotation``/``euler`` keywords, or None."""
    if _given(stmt, "euler"):
        return rotations.euler_zxz(*stmt["euler"])
    if not _given(stmt, "rotation"):
        return None
    if ndim == 2 or not _given(stmt, "rotation_axis"):
        return rotations.about_z(stmt["rotation"])
    return rotations.about_axis(stmt["rotation_axis"], stmt["rotation"])


def shape_of(stmt, ndim: int) -> Primitive:
    """The placed shape of a body statement (checked by :func:`check_statement`)."""
    kind, turn = stmt.label, _body_rotation(stmt, ndim)
    if kind == "box":
        size = stmt["upper"] - stmt["lower"]
        return Box(size, Frame(stmt["lower"], turn, pivot=0.5 * size))
    if kind in ("sphere", "ring"):
        frame = Frame(stmt["center"], turn)
        if kind == "sphere":
            return Ball(stmt["radius"], frame)
        return Shell(stmt["inner_radius"], stmt["outer_radius"], frame)
    if _given(stmt, "axis"):
        align = rotations.x_onto(stmt["axis"])
        turn = align if turn is None else turn @ align
    frame = Frame(stmt["center"], turn)
    if kind == "cylinder":
        return Cylinder(stmt["radius"], stmt["length"], frame, stmt["inner_radius"])
    if kind == "rod":
        return Rod(stmt["radius"], stmt["length"], frame)
    return Cone(stmt["radius"], stmt["tip_radius"], stmt["length"], frame)


def translation(stmt, ndim: int) -> np.ndarray:
    """Translational velocity (3,) [cm/us]: ``velocity``, or ``speed`` along ``angle``
    (from +x towards +y) and ``elevation`` (above the x-y plane, towards +z), in degrees."""
    out = np.zeros(3)
    if not _given(stmt, "speed"):
        out[:ndim] = stmt["velocity"]
        return out
    azimuth = np.radians(stmt["angle"] or 0.0)
    elevation = np.radians(stmt["elevation"] or 0.0)
    direction = np.array([np.cos(elevation) * np.cos(azimuth),
                          np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
    if ndim == 1:
        direction = np.array([np.sign(direction[0]), 0.0, 0.0])
    out[:ndim] = stmt["speed"] * direction[:ndim]
    return out


def spin_vector(stmt, ndim: int):
    """Angular velocity vector (3,) [rad/us] of ``spin`` (about z in 2D, about
    ``spin_axis`` (default +z) in 3D), or None without spin."""
    if not _given(stmt, "spin"):
        return None
    axis = np.array([0.0, 0.0, 1.0])
    if ndim == 3 and _given(stmt, "spin_axis"):
        axis = stmt["spin_axis"] / np.linalg.norm(stmt["spin_axis"])
    return stmt["spin"] * axis


def radial_velocity(stmt, ndim: int, x: np.ndarray):
    """Velocity (n, 3) [cm/us] of ``radial_velocity`` at positions x (n, 3) [cm]: that speed
    along (x - c)/|x - c| from ``radial_center`` (default the body's ``center``, a box's lower
    corner), zero at c; None without it."""
    if not _given(stmt, "radial_velocity"):
        return None
    centre = np.zeros(3)
    if _given(stmt, "radial_center"):
        centre[:ndim] = stmt["radial_center"]
    else:
        centre[:ndim] = stmt["lower"] if stmt.label == "box" else stmt["center"]
    offset = x - centre
    distance = np.linalg.norm(offset, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = np.where(distance > 0.0, offset / distance, 0.0)
    return stmt["radial_velocity"] * direction
