"""Boundaries made of ghost particles (fortran/boundary/bnd_ghosts.f90): the particles near a
plane are seen through it as transformed copies, which the pair sums include as neighbours.

A reflecting (symmetry) plane mirrors positions, reverses the normal component of vectors and
transforms tensors as R S R: a run of half a symmetric problem with the plane gives the state
of the whole one.  Each field's transformation is the one it declares (Field.transform).
"""

from sphinxpy.errors import DeckError
from sphinxpy.keywords import Param, Section, length_param
from sphinxpy.physics.registry import Control, Package

MAX_PLANES = 6          # fortran/boundary/bnd_ghosts.f90 max_planes
KINDS = {"reflect": 1}
AXES = ("x", "y", "z")

BOUNDARY = Section(
    "boundary", "A boundary plane made of ghost particles: reflect is a symmetry plane (the "
    "particles beyond it are the mirror images of those before it).",
    repeatable=True, block=True,
    positional=Param("kind", "choice", "Kind of boundary: reflect (a symmetry plane).",
                     choices=tuple(KINDS), required=True, example="reflect"),
    params=(
        Param("axis", "choice", "Normal of the plane: x, y or z.", choices=AXES,
              required=True, example="x"),
        length_param("position", "Position of the plane along its axis.", required=True,
                     example="0.0"),
    ))


def _planes(deck):
    """The boundary planes of a deck as the core reads them: (kind, axis, position) x 6."""
    planes = [0.0] * (3 * MAX_PLANES)
    for k, stmt in enumerate(deck.blocks("boundary")):
        if k >= MAX_PLANES:
            raise DeckError(f"boundary: at most {MAX_PLANES} boundary planes", stmt.file,
                            stmt.line, "boundary", "a box has six faces; drop the extra planes")
        if AXES.index(stmt["axis"]) >= deck.ndim:
            raise DeckError(f"boundary: axis = {stmt['axis']} in a {deck.ndim}d deck",
                            stmt.file, stmt.line, "axis",
                            f"use one of {', '.join(AXES[:deck.ndim])}")
        planes[3 * k:3 * k + 3] = [KINDS[stmt.label], AXES.index(stmt["axis"]) + 1,
                                   stmt["position"]]
    return tuple(planes)


PACKAGE = Package(
    "boundary", "Boundary planes made of ghost particles (reflecting symmetry planes).",
    sections=(BOUNDARY,),
    controls=(Control("planes", "real", (0.0,) * (3 * MAX_PLANES), "boundary planes: kind "
                      "(0 none, 1 reflect), axis (1-3), position [cm], six of them",
                      width=3 * MAX_PLANES, from_deck=_planes),),
)

__all__ = ["PACKAGE", "BOUNDARY", "MAX_PLANES"]
