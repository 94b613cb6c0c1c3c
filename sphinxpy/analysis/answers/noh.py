"""Noh's implosion against its exact solution (Noh 1987, J. Comput. Phys. 72, 78;
:mod:`sphinxpy.analysis.noh`), in every geometry that holds one of its symmetries: planar (1D
against a reflecting wall, RZ along the axis), cylindrical (1D cylindrical, a 2D Cartesian
quarter, RZ towards the axis) and spherical (1D spherical, RZ, a 3D Cartesian octant).

Errors: L1(rho) against the exact profile over 0 < r < 1.5 R (R the exact shock radius): the
mean of |rho - rho_exact| [g/cm^3] along the radius, each particle weighted by its volume m/rho
over r^(j - 1) (j = 1, 2, 3 for the three symmetries), which is its extent along r, the relative
error of the plateau density behind the shock, and the relative error of the shock radius (both
as :func:`sphinxpy.analysis.noh.measured_state` measures them).
"""

from __future__ import annotations

import numpy as np

from sphinxpy.analysis.answers.base import KnownAnswer
from sphinxpy.analysis.noh import measured_state, noh, shock_radius, shocked_density
from sphinxpy.errors import SetupError

__all__ = ["NohAnswer"]

#: The 1D geometries and the symmetry of Noh's problem in each.
_SYMMETRY = {"1d": "planar", "1d-cylindrical": "cylindrical", "1d-spherical": "spherical"}

#: The powers j - 1 of r in a particle's volume, per symmetry.
_POWER = {"planar": 0, "cylindrical": 1, "spherical": 2}

#: A body is cold when its pressure is below this fraction of rho0 u0^2 [1].
_COLD = 1e-3


def _walls(deck) -> set:
    """The axes ('x', 'y', 'z') on which the deck reflects on the plane through the origin."""
    return {b["axis"] for b in deck.blocks("boundary")
            if b.label == "reflect" and b["position"] == 0.0}


def _flow(deck, body):
    """How a box body's flow converges: (symmetry, the coordinates of r, the inflow speed
    u0 [cm/us], the box's nearest outer face from the centre [cm]), or None.

    The centre is the origin, the box's lower corner: a uniform inflow along x against a
    reflecting wall (planar: 1D, RZ), along the radius y of RZ (cylindrical), a radial inflow
    (``radial_velocity``) in a quarter (2D, reflecting x = 0 and y = 0), an RZ half-plane
    (reflecting x = 0) or an octant (3D), or the 1D curvilinear inflow."""
    geometry, ndim = deck.section("geometry").label, deck.ndim
    if body.label != "box" or any(c != 0.0 for c in body["lower"]):
        return None
    walls, upper = _walls(deck), np.asarray(body["upper"], dtype=float)
    velocity = np.zeros(3) if body["velocity"] is None else np.asarray(body["velocity"], float)
    radial = body["radial_velocity"]
    if radial is not None:
        if radial >= 0 or body["radial_center"] is not None or ndim == 1:
            return None
        symmetry = {"2d": "cylindrical", "3d": "spherical", "rz": "spherical"}.get(geometry)
        needed = {"2d": {"x", "y"}, "3d": {"x", "y", "z"}, "rz": {"x"}}.get(geometry)
        if symmetry is None or not needed <= walls:
            return None
        return symmetry, tuple(range(ndim)), -float(radial), float(upper.min())
    if geometry in _SYMMETRY or geometry == "rz":
        axis = 1 if geometry == "rz" and velocity[0] == 0.0 else 0
        if np.any(np.delete(velocity[:ndim], axis) != 0.0):
            return None
        symmetry = _SYMMETRY.get(geometry, "cylindrical" if axis == 1 else "planar")
        if symmetry == "planar" and "x" not in walls:
            return None
        return symmetry, (axis,), -float(velocity[axis]), float(upper[axis])
    return None


class NohAnswer(KnownAnswer):
    """The exact Noh implosion of a cold ideal gas at the deck's stop time.

    Parameters
    ----------
    symmetry : str
        ``planar``, ``cylindrical`` or ``spherical``.
    gamma : float
        Ratio of specific heats [1].
    rho0 : float
        Initial density [g/cm^3].
    u0 : float
        Inflow speed [cm/us] (> 0, towards the centre).
    t : float
        Time of the comparison [us].
    outer : float
        The body's nearest outer face from the centre at t = 0 [cm]; by time t it has moved in
        to outer - u0 t, which must stay beyond the compared window 0 .. 1.5 R.
    dx : float
        The deck's particle spacing [cm] (the bin width of the measured profile).
    axes : tuple of int
        The coordinates whose distance from the origin is r: (0,) in 1D, (0, 1) for a 2D
        quarter or the spherical RZ case, (1,) for the cylindrical RZ case, (0, 1, 2) in 3D.
    """

    kind = "Noh implosion"
    primary = "L1(rho)"

    def __init__(self, symmetry, gamma, rho0, u0, t, outer, dx, axes=(0,)):
        self.symmetry, self.gamma, self.rho0, self.u0, self.t = symmetry, gamma, rho0, u0, t
        self.dx, self.axes = dx, tuple(axes)
        self.radius = float(shock_radius(t, gamma, u0))
        self.window = 1.5 * self.radius
        if outer - u0 * t < self.window + 0.5 * self.radius - 1e-12 * outer:
            raise SetupError(f"the Noh body is too short: its outer end reaches r = "
                             f"{outer - u0 * t:.4g} cm by t = {t:g} us, within half a shock "
                             f"radius of the compared window 0 .. {self.window:.4g} cm; "
                             f"lengthen the body")

    @classmethod
    def from_deck(cls, deck, materials):
        """The answer of a deck with one cold ideal-gas box that flows uniformly towards its
        lower corner in one of Noh's symmetries (:func:`_flow`), or None."""
        if len(deck.bodies) != 1:
            return None
        body = deck.bodies[0]
        k = materials.index(body["material"])
        if (materials.models("eos")[k] != "ideal-gas"
                or materials.models("strength")[k] != "none"):
            return None
        flow = _flow(deck, body)
        if flow is None:
            return None
        symmetry, axes, u0, outer = flow
        gamma, rho0 = float(materials.constant("eos", "gamma")[k]), body["density"]
        p = body["pressure"] if body["pressure"] is not None else (
            (gamma - 1.0) * rho0 * (body["energy"] or 0.0))
        if not u0 > 0 or p > _COLD * rho0 * u0 * u0:
            return None
        dx = body["dx"] or deck.section("resolution")["dx"]
        return cls(symmetry, gamma, rho0, u0, deck.section("time")["stop"], outer, dx, axes)

    def describe(self) -> str:
        return (f"Noh implosion, {self.symmetry}, gamma = {self.gamma:g}, rho0 = {self.rho0:g}, "
                f"u0 = {self.u0:g} cm/us: at t = {self.t:g} us the shock is at r = "
                f"{self.radius:.6g} cm, the density behind it {self.shocked:.6g} g/cm^3")

    @property
    def shocked(self) -> float:
        """The exact density behind the shock [g/cm^3]."""
        return shocked_density(self.symmetry, self.gamma, self.rho0)

    def errors(self, sim, support=2.0, record=None) -> dict:
        """L1(rho) [g/cm^3] over 0 < r < 1.5 R, relative errors of the plateau density and of
        the shock radius.  ``support`` and ``record`` are not used."""
        st = sim.state
        r = np.sqrt(np.sum(st.x[:, list(self.axes)] ** 2, axis=1))
        extent = st.m / st.rho / np.maximum(r, 1e-300) ** _POWER[self.symmetry]
        inside = r < self.window
        exact = noh(r[inside], self.t, self.symmetry, self.gamma, self.rho0, self.u0)["rho"]
        l1 = float(np.sum(extent[inside] * np.abs(st.rho[inside] - exact))
                   / np.sum(extent[inside]))
        got = measured_state(r, st.rho, self.t, self.symmetry, self.dx, self.gamma, self.rho0,
                             self.u0)
        return {"L1(rho)": l1, "plateau": got["plateau"] / self.shocked - 1.0,
                "shock": got["shock"] / self.radius - 1.0}
