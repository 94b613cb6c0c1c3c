"""Boundaries made of ghost particles (fortran/boundary/bnd_ghosts.f90): the particles near a
plane are seen through it as transformed copies, which the pair sums include as neighbours.

* ``reflect``: a symmetry plane.  Positions are mirrored, the normal component of vectors is
  reversed and tensors transform as R S R: a run of half a symmetric problem with the plane
  gives the state of the whole one.
* ``wall``: a rigid wall, fixed or moving along its normal at a constant ``velocity``.  With
  ``slip = free`` the ghosts are mirror images whose normal velocity is mirrored about the
  wall's (a frictionless wall: a fixed one is a symmetry plane); with ``slip = no`` their
  velocity relative to the wall is reversed and tensors are copied (the shear traction of the
  wall carries across).  A moving wall makes its ghosts anew at every step.
* ``periodic``: a pair of faces ``lower`` and ``upper``; the particles near one face are seen
  beyond the other, and a particle that leaves through one face enters through the other.

A particle found behind a reflecting plane or wall at the end of a step is put back as its
mirror image.  In a curvilinear geometry (:mod:`sphinxpy.physics.geometry`) the axis or
centre r = 0 is a reflecting plane that the deck does not give.  Each field's transformation
is the one it declares (Field.transform).
"""

from sphinxpy.errors import DeckError
from sphinxpy.keywords import Param, Section, length_param
from sphinxpy.physics.geometry import curvilinear
from sphinxpy.physics.registry import Control, Package

MAX_PLANES = 6          # fortran/boundary/bnd_ghosts.f90 max_planes
PER_PLANE = 4           # kind, axis, two numbers
#: Plane codes of the core (bnd_ghosts plane_*): reflect; wall free slip; wall no slip; periodic.
CODES = {"reflect": 1, "wall": 2, "wall-no-slip": 3, "periodic": 4}
AXES = ("x", "y", "z")
_PLANE = {"kind": ("reflect", "wall")}

BOUNDARY = Section(
    "boundary", "A boundary made of ghost particles: a reflecting (symmetry) plane, a rigid "
    "wall (fixed or moving, free slip or no slip) or a periodic pair of faces.",
    repeatable=True, block=True,
    positional=Param("kind", "choice", "Kind of boundary: reflect (a symmetry plane), wall (a "
                     "rigid wall) or periodic (the particles leaving through one face enter "
                     "through the other).", choices=("reflect", "wall", "periodic"),
                     required=True, example="reflect"),
    increasing=(("lower", "upper"),),
    params=(
        Param("axis", "choice", "Normal of the plane or faces: x, y or z.", choices=AXES,
              required=True, example="x"),
        length_param("position", "Position of the plane along its axis (of a moving wall: at "
                     "t = 0).", required=True, applies=_PLANE, example="0.0"),
        Param("slip", "choice", "free: a frictionless wall; no: the material at the wall "
              "moves with it.", default="free", choices=("free", "no"),
              applies={"kind": ("wall",)}),
        Param("velocity", "real", "Velocity of the wall along its axis (positive towards "
              "+axis).", dimension="velocity", default=0.0, applies={"kind": ("wall",)}),
        length_param("lower", "Position of the lower face along the axis.", required=True,
                     applies={"kind": ("periodic",)}, example="0.0"),
        length_param("upper", "Position of the upper face along the axis (> lower).",
                     required=True, applies={"kind": ("periodic",)}, example="1.0"),
    ))


def _plane_error(stmt, keyword, message, hint=None):
    return DeckError(f"boundary {stmt.label}: {message}", stmt.file, stmt.line, keyword, hint)


def _row(deck, stmt) -> list:
    """The core's (kind, axis, a, b) of one boundary statement (checked against the deck)."""
    axis = AXES.index(stmt["axis"])
    if axis >= deck.ndim:
        raise _plane_error(stmt, "axis", f"axis = {stmt['axis']} in a {deck.ndim}d deck",
                           f"use one of {', '.join(AXES[:deck.ndim])}")
    radial = curvilinear(deck) and axis == deck.ndim - 1
    if stmt.label == "periodic":
        if radial:
            raise _plane_error(stmt, "axis", f"the radius ({stmt['axis']}) of geometry "
                               f"{deck.section('geometry')['dimension']} cannot be periodic")
        return [CODES["periodic"], axis + 1, stmt["lower"], stmt["upper"]]
    if radial and stmt["position"] <= 0.0:
        raise _plane_error(stmt, "position", f"position = {stmt['position']:g}: the axis "
                           "r = 0 is a reflecting plane already, and nothing lies at r < 0",
                           "give a plane at a radius > 0, or none")
    code = CODES["reflect"]
    speed = 0.0
    if stmt.label == "wall":
        code = CODES["wall" if stmt["slip"] == "free" else "wall-no-slip"]
        speed = stmt["velocity"]
    return [code, axis + 1, stmt["position"], speed]


def planes(deck) -> tuple:
    """The boundary planes of a deck as the core reads them: (kind, axis, a, b) x 6; the axis
    of a curvilinear geometry first."""
    rows = []
    if curvilinear(deck):
        rows.append([CODES["reflect"], deck.ndim, 0.0, 0.0])
    stmts = deck.blocks("boundary")
    for stmt in stmts:
        if len(rows) == MAX_PLANES:
            extra = " besides the axis" if curvilinear(deck) else ""
            raise DeckError(f"boundary: at most {MAX_PLANES} boundary planes{extra}", stmt.file,
                            stmt.line, "boundary", "a box has six faces; drop the extra planes")
        rows.append(_row(deck, stmt))
    out = [0.0] * (PER_PLANE * MAX_PLANES)
    for k, row in enumerate(rows):
        out[PER_PLANE * k:PER_PLANE * (k + 1)] = [float(v) for v in row]
    return tuple(out)


PACKAGE = Package(
    "boundary", "Boundary planes made of ghost particles (symmetry planes, rigid walls, "
    "periodic faces; the axis of a curvilinear geometry).",
    sections=(BOUNDARY,),
    controls=(Control("planes", "real", (0.0,) * (PER_PLANE * MAX_PLANES), "boundary planes: "
                      "kind (0 none, 1 reflect, 2 wall, 3 wall without slip, 4 periodic), axis "
                      "(1-3), position [cm] and velocity [cm/us] (periodic: lower and upper "
                      "[cm]), six of them", width=PER_PLANE * MAX_PLANES, from_deck=planes),),
)

__all__ = ["PACKAGE", "BOUNDARY", "MAX_PLANES", "PER_PLANE", "CODES", "planes"]
