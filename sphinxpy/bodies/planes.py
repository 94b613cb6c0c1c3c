"""Bodies against the deck's boundary planes: every body lies on one side of each reflecting
plane or wall (the other side is its mirror image, made of ghost particles), and inside the
faces of each periodic pair.

A body that straddles a symmetry plane would meet its own ghosts: its particles there would
count twice.  The fix is to cut the body at the plane (a box with ``overlap = cut`` on the
other side), which the message says.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.bodies.deck_body import body_error

__all__ = ["check_planes"]

_AXES = ("x", "y", "z")


def check_planes(deck, parts) -> None:
    """Raise a DeckError for a body on both sides of a reflecting plane or wall, or outside
    a periodic pair of faces.

    Parameters
    ----------
    deck : sphinxpy.deck.Deck
    parts : list of (Statement, BodyParticles)
        The bodies as :func:`sphinxpy.bodies.generate` makes them.
    """
    for plane in deck.blocks("boundary"):
        a = _AXES.index(plane["axis"])
        if a >= deck.ndim:
            continue                       # refused with the deck's controls
        for stmt, bp in parts:
            xa = bp.x[:, a]
            if xa.size == 0:
                continue
            if plane.label == "periodic":
                out = np.count_nonzero((xa < plane["lower"]) | (xa >= plane["upper"]))
                if out:
                    raise body_error(stmt, "lower", f"{out} of its particles lie outside the "
                                     f"periodic faces {plane['axis']} = {plane['lower']:g} .. "
                                     f"{plane['upper']:g} ({plane.file}:{plane.line})")
                continue
            c = plane["position"]
            below, above = np.count_nonzero(xa < c), np.count_nonzero(xa > c)
            if below and above:
                side = "lower" if below < above else "upper"
                raise body_error(stmt, "overlap", f"lies on both sides of the {plane.label} "
                                 f"{plane['axis']} = {c:g} ({plane.file}:{plane.line}), whose "
                                 f"other side is its mirror image; cut it there (a body box "
                                 f"with overlap = cut over its {side} side)")
