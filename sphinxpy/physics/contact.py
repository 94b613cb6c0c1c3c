"""Contact between bodies (fortran/contact/contact.f90): bodies that touch or collide neither
weld nor carry tension, and do not interpenetrate.

Without a ``contact`` section the particles of different bodies meet in the ordinary SPH sums,
as if the bodies were one (they weld).  With ``model = penalty`` for a pair of bodies (a
statement with ``bodies = i j``, or without ``bodies`` the default of every pair), the pairs of
particles of those two bodies leave every SPH sum (density, velocity gradient, forces,
smoothing), so the bodies carry no stress across the interface, and a Hertz-like penalty
force between particles closer than their contact distance pushes them apart (the
particle-particle contact of LAMMPS SMD, Ganzenmueller 2015):

    F_ij = k K_ij s_ij^(d-1) (delta_ij / s_ij)^(3/2) n_ij,   delta_ij = s_ij - r_ij > 0,

with n_ij the unit vector from j to i, s_ij = (s_i + s_j)/2 the contact distance, K_ij =
(K_i + K_j)/2 the bulk moduli rho c^2 of the two particles at set-up and k the deck's
``stiffness``.  s_i is the particle's size (m/rho)^(1/d) at set-up, reduced to its distance
from the nearest particle of a body it has contact with, so touching bodies start force-free.
The force is the gradient of a pair potential, booked as the package's energy in history.csv;
it votes on the time step with its contact frequency.  With ``friction = mu`` a tangential
force opposes the pair's sliding, at most mu |F_ij| (Coulomb), its work heating the two
particles.  In a curvilinear geometry the sizes come from the mass in the plane m / w and the
forces act per unit ring weight w (the pair's mean), so the true momentum is conserved.
Per-pair rules reach the core through contact groups (:func:`groups`), so any number of
bodies may have contact.  docs/contact.md gives the formulation.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from sphinxpy.errors import DeckError
from sphinxpy.keywords import NON_NEGATIVE, Param, Range, Section
from sphinxpy.physics.registry import Control, Field, Package

#: Contact groups of the core's tables of body pairs (fortran/contact/contact.f90
#: max_groups): every body a per-pair statement names has its own group, every other body
#: shares group 0 (they all take the default statement), so any number of bodies may have
#: contact and up to MAX_GROUPS - 1 of them per-pair rules.
MAX_GROUPS = 32
MODELS = ("none", "penalty")

CONTACT = Section(
    "contact", "Contact between bodies: a statement without bodies sets the default of every "
    "pair of bodies, one with bodies = i j that pair's (later statements win).  none: the "
    "ordinary SPH sums join the bodies (they weld); penalty: the bodies leave each other's SPH "
    "sums (no tension across the interface) and a Hertz-like penalty force stops them "
    "interpenetrating, with Coulomb friction of coefficient friction.", repeatable=True,
    frozen=True, params=(
        Param("bodies", "vector", "The two bodies of the pair (deck order, from 1); omitted: "
              "every pair.", length=2, range=Range(lo=1), example="1 2"),
        Param("model", "choice", "Contact model of the pair: none or penalty.",
              default="penalty", choices=MODELS),
        Param("stiffness", "real", "Penalty stiffness k over the pair's bulk modulus rho c^2 "
              "(1: the materials' own stiffness).", default=1.0, range=NON_NEGATIVE,
              applies={"model": ("penalty",)}),
        Param("friction", "real", "Coulomb friction coefficient mu of the pair: the "
              "tangential force opposing sliding is at most mu times the penalty force (0: "
              "frictionless); the work it takes heats the two particles.", default=0.0,
              range=NON_NEGATIVE, applies={"model": ("penalty",)}),
    ))


def _pair(stmt, nbody):
    """The 0-based body pair a statement names (None: the default), checked against the deck."""
    if stmt["bodies"] is None:
        return None
    file, line = stmt.site_of("bodies")
    b = stmt["bodies"]
    if not all(float(v).is_integer() for v in b):
        raise DeckError(f"contact: bodies = {b[0]:g} {b[1]:g} must be two body numbers", file,
                        line, "bodies", "bodies are numbered 1, 2, ... in deck order")
    i, j = int(b[0]), int(b[1])
    for k in (i, j):
        if k > nbody:
            raise DeckError(f"contact: body {k} does not exist (the deck has {nbody} "
                            f"bod{'y' if nbody == 1 else 'ies'})", file, line, "bodies",
                            f"bodies are numbered 1 .. {nbody} in deck order")
    if i == j:
        raise DeckError(f"contact: bodies = {i} {j} is one body; contact is between two",
                        file, line, "bodies", "name two different bodies")
    return i - 1, j - 1


def groups(deck) -> np.ndarray:
    """The contact group of every body (nbody,): 1, 2, ... for the bodies the per-pair
    statements name, in body order, 0 for the others (DeckError beyond MAX_GROUPS - 1)."""
    nbody = len(deck.bodies)
    named = np.zeros(nbody, dtype=bool)
    for stmt in deck.blocks("contact"):
        pair = _pair(stmt, nbody)
        if pair is not None:
            named[list(pair)] = True
            if named.sum() >= MAX_GROUPS:
                file, line = stmt.site_of("bodies")
                raise DeckError(f"contact: per-pair statements name more than "
                                f"{MAX_GROUPS - 1} bodies", file, line, "bodies",
                                "give the most common rule as the default statement "
                                "(without bodies)")
    group = np.zeros(nbody, dtype=np.int32)
    group[named] = np.arange(1, named.sum() + 1)
    return group


def pair_table(deck, what: str = "stiffness") -> np.ndarray:
    """The ``stiffness`` factor (0 for ordinary sums) or the ``friction`` coefficient of every
    pair of contact groups (MAX_GROUPS, MAX_GROUPS); a body with itself never has contact."""
    table = np.zeros((MAX_GROUPS, MAX_GROUPS))
    group = groups(deck)
    for stmt in deck.blocks("contact"):
        value = stmt[what] if stmt["model"] == "penalty" else 0.0
        pair = _pair(stmt, len(group))
        if pair is None:
            table[:, :] = value
        else:
            gi, gj = group[list(pair)]
            table[gi, gj] = table[gj, gi] = value
    return table


def body_table(deck, what: str = "stiffness") -> np.ndarray:
    """:func:`pair_table` of every pair of bodies (nbody, nbody), 0 on the diagonal."""
    group = groups(deck)
    table = pair_table(deck, what)[group[:, None], group[None, :]]
    np.fill_diagonal(table, 0.0)
    return table


def has_contact(deck) -> bool:
    """Whether some pair of the deck's bodies has a contact model."""
    return bool(deck.blocks("contact")) and bool(np.any(body_table(deck) > 0.0))


def _table_control(what):
    return lambda deck: tuple(pair_table(deck, what).ravel())


def _initialise(state, deck, materials):
    """Contact group of every particle's body, contact size s_i [cm] and bulk modulus K_i =
    rho c^2 [Mbar] of every particle at set-up.

    s_i = (m'_i/rho_i)^(1/d) with m' = m / w the mass in the plane of the coordinates (w the
    ring weight of a curvilinear geometry, 1 otherwise), but no more than the distance to the
    nearest particle of a body the particle has contact with, so no initial pair is closer
    than its contact distance.
    """
    from sphinxpy import probes
    from sphinxpy.physics.geometry import geometry_kind, ring_weight
    ndim = deck.ndim
    state.contact_group[:] = groups(deck)[state.body]
    _, cs = probes.eos(materials, state.mat, state.rho, state.e)
    state.contact_modulus[:] = state.rho * cs ** 2
    kind = geometry_kind(deck)
    if kind == "cartesian":
        size = (state.m / state.rho) ** (1.0 / ndim)
    else:
        dr = state.h / deck.section("resolution")["h_over_dx"]
        w = ring_weight(kind, ndim, state.x, dr)
        size = (state.m / (w * state.rho)) ** (1.0 / ndim)
    x = state.x[:, :ndim]
    pairs = cKDTree(x).query_pairs(float(size.max()), output_type="ndarray")
    if len(pairs):
        i, j = pairs[:, 0], pairs[:, 1]
        f = body_table(deck)[state.body[i], state.body[j]]
        i, j = i[f > 0], j[f > 0]
        r = np.linalg.norm(x[i] - x[j], axis=1)
        np.minimum.at(size, i, r)
        np.minimum.at(size, j, r)
    state.contact_size[:] = size


def contact_energy(state, controls) -> float:
    """Potential energy of the penalty forces [g cm^2/us^2 in 3d; per unit depth or area in
    2d, 1d] at the last derivative evaluation."""
    return float(state.contact_energy.sum())


def _check(deck):
    """Every per-pair statement names two existing bodies."""
    nbody = len(deck.bodies)
    for stmt in deck.blocks("contact"):
        _pair(stmt, nbody)


PACKAGE = Package(
    "contact", "Contact between bodies: no tension across an interface, a Hertz-like penalty "
    "force against interpenetration.",
    sections=(CONTACT,),
    fields=(
        Field("contact_group", 1, "i4", description="contact group of the particle's body "
              "(0: bodies no per-pair statement names)", role="constant",
              from_deck=True),
        Field("contact_size", dimension="length", description="contact size s_i: (m/rho)^(1/d) "
              "at set-up, at most the distance to the nearest particle of a body in contact",
              role="constant"),
        Field("contact_modulus", dimension="pressure", description="bulk modulus rho c^2 at "
              "set-up, the scale of the penalty stiffness", role="constant"),
        Field("contact_energy", dimension="energy", description="half the penalty potential "
              "energy of the particle's contact pairs", role="derived"),
        Field("contact_rate", dimension="rate", description="contact frequency sqrt(sum_j "
              "dF_ij/d delta / m_i) of the time-step vote", role="derived"),
    ),
    controls=(Control("contact_table", "real", (0.0,) * MAX_GROUPS ** 2, "penalty stiffness "
                      "factor of every pair of contact groups (0: ordinary sums), 32 x 32",
                      width=MAX_GROUPS ** 2, from_deck=_table_control("stiffness")),
              Control("contact_friction", "real", (0.0,) * MAX_GROUPS ** 2, "Coulomb "
                      "friction coefficient of every pair of contact groups, 32 x 32",
                      width=MAX_GROUPS ** 2, from_deck=_table_control("friction"))),
    votes=("contact",),
    optional=True,
    active=lambda deck, materials: has_contact(deck),
    extra_energy=contact_energy,
    check=_check,
    initialise=_initialise,
    # the pair rule's body, group, size, modulus and mass of particles and ghosts
    scratch_bytes=lambda ndim, controls: 4 * 2 + 8 * 3,
)

__all__ = ["PACKAGE", "CONTACT", "MODELS", "MAX_GROUPS", "groups", "pair_table", "body_table",
           "has_contact", "contact_energy"]
