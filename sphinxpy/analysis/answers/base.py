"""What every known answer offers (:class:`KnownAnswer`) and the deck shapes they share.

An answer is built from a deck (``from_deck``: the answer, or None when the deck is not its
case), runs the simulation to the stop time (``run``: the default only advances it; answers
that sample a history or perturb the initial state override it) and measures the run
(``errors``: named errors, the first of which, ``primary``, is what ``sphinxpy converge``
fits orders to).
"""

from __future__ import annotations

import numpy as np

__all__ = ["KnownAnswer", "touching_boxes", "touching_materials"]


class KnownAnswer:
    """The interface of a known answer (``kind``, ``primary``, ``describe``, ``run``,
    ``errors``)."""

    kind = ""
    primary = ""

    @classmethod
    def from_deck(cls, deck, materials):
        """The answer of a deck that is this case, or None."""
        raise NotImplementedError

    def describe(self) -> str:
        """One line: the case and its exact values."""
        raise NotImplementedError

    def run(self, sim, t_end):
        """Start ``sim`` and advance it to ``t_end`` [us]; return what ``errors`` needs besides
        the final state (None here)."""
        sim.start()
        sim.advance_to(t_end)
        return None

    def errors(self, sim, support=2.0, record=None) -> dict:
        """Named errors of the run ``sim`` (``support``: the kernel's support radius in units
        of h; ``record``: what ``run`` returned)."""
        raise NotImplementedError


def touching_boxes(deck, planar_2d=False):
    """The deck's two bodies as (left, right) boxes that touch on a plane x = x0, or None: in
    1D, or (``planar_2d``) also in 2D Cartesian with the same extent in y, a strip whose y faces
    are both reflecting or a periodic pair (uniaxial strain along x)."""
    bodies = deck.bodies
    if deck.ndim not in ((1, 2) if planar_2d else (1,)) or len(bodies) != 2 \
            or any(b.label != "box" for b in bodies):
        return None
    left, right = sorted(bodies, key=lambda b: b["lower"][0])
    if not np.isclose(left["upper"][0], right["lower"][0], rtol=0, atol=1e-12):
        return None
    if deck.ndim == 2:
        y = (left["lower"][1], left["upper"][1])
        faces = {b.label: b for b in deck.blocks("boundary") if b["axis"] == "y"}
        walls = {b["position"] for b in deck.blocks("boundary")
                 if b["axis"] == "y" and b.label == "reflect"}
        periodic = faces.get("periodic")
        if (deck.section("geometry").label != "2d" or (right["lower"][1], right["upper"][1]) != y
                or not (walls >= set(y) or (periodic is not None
                                            and (periodic["lower"], periodic["upper"]) == y))):
            return None
    return left, right


def touching_materials(deck, materials, eos: str):
    """The deck's two touching 1D boxes (:func:`touching_boxes`) and their material indices,
    ((left, right), [k_left, k_right]), when both materials have the equation of state
    ``eos``; else None."""
    pair = touching_boxes(deck)
    if pair is None:
        return None
    ids = [materials.index(b["material"]) for b in pair]
    if any(materials.models("eos")[k] != eos for k in ids):
        return None
    return pair, ids
