"""Exact solution of Noh's implosion problem, the reference of the geometry tests.

A cold ideal gas (pressure 0) of density rho0 flows at speed u0 towards the centre (planar:
a plane, cylindrical: an axis, spherical: a point) from t = 0.  An infinitely strong shock
leaves the centre at speed D = (gamma - 1) u0 / 2; behind it the gas is at rest at density
rho0 ((gamma + 1)/(gamma - 1))^j and specific energy u0^2 / 2; ahead of it the gas keeps
converging, at density rho0 (1 + u0 t / r)^(j - 1), with j = 1, 2, 3 for planar, cylindrical
and spherical symmetry.  For gamma = 5/3 the shocked densities are 4, 16 and 64 rho0.

Reference: W. F. Noh (1987), "Errors for calculations of strong shocks using an artificial
viscosity and an artificial heat flux", J. Comput. Phys. 72, 78-120, section 5.
"""

from __future__ import annotations

import numpy as np

__all__ = ["measured_state", "noh", "shock_radius", "shocked_density"]

_SYMMETRY = {"planar": 1, "cylindrical": 2, "spherical": 3}


def _dimension(symmetry: str) -> int:
    try:
        return _SYMMETRY[symmetry]
    except KeyError:
        raise ValueError(f"symmetry {symmetry!r}; choices: {', '.join(_SYMMETRY)}") from None


def shock_radius(t, gamma=5.0 / 3.0, u0=1.0):
    """Distance of the shock from the centre [cm] at time t [us] (u0 [cm/us])."""
    return 0.5 * (gamma - 1.0) * u0 * np.asarray(t, dtype=float)


def shocked_density(symmetry: str, gamma=5.0 / 3.0, rho0=1.0) -> float:
    """Density behind the shock [g/cm^3]: rho0 ((gamma + 1)/(gamma - 1))^j."""
    return rho0 * ((gamma + 1.0) / (gamma - 1.0)) ** _dimension(symmetry)


def noh(r, t, symmetry: str, gamma=5.0 / 3.0, rho0=1.0, u0=1.0):
    """The exact state at distances r [cm] from the centre and time t > 0 [us].

    Parameters
    ----------
    r : array_like
        Distances from the centre (plane, axis or point) [cm], >= 0.
    t : float
        Time [us].
    symmetry : str
        ``planar``, ``cylindrical`` or ``spherical``.
    gamma : float
        Ratio of specific heats.
    rho0 : float
        Initial density [g/cm^3].
    u0 : float
        Initial inflow speed [cm/us] (> 0, towards the centre).

    Returns
    -------
    dict
        ``rho`` [g/cm^3], ``u`` (radial velocity, negative inward) [cm/us], ``e`` [cm^2/us^2]
        and ``p`` [Mbar], arrays shaped like r.
    """
    j = _dimension(symmetry)
    r = np.asarray(r, dtype=float)
    inside = r < shock_radius(t, gamma, u0)
    with np.errstate(divide="ignore"):
        ahead = rho0 * (1.0 + u0 * t / np.where(r > 0, r, np.inf)) ** (j - 1)
    rho = np.where(inside, shocked_density(symmetry, gamma, rho0), ahead)
    u = np.where(inside, 0.0, -u0)
    e = np.where(inside, 0.5 * u0 * u0, 0.0)
    return {"rho": rho, "u": u, "e": e, "p": (gamma - 1.0) * rho * e}


def measured_state(r, rho, t, symmetry: str, width, gamma=5.0 / 3.0, rho0=1.0, u0=1.0):
    """Plateau density and shock radius of a computed Noh implosion.

    Parameters
    ----------
    r : array_like
        Distances of the particles from the centre [cm].
    rho : array_like
        Their densities [g/cm^3].
    t : float
        Time [us].
    symmetry : str
        ``planar``, ``cylindrical`` or ``spherical``.
    width : float
        Bin width of the radial profile [cm] (about a particle spacing).
    gamma, rho0, u0 : float
        As in :func:`noh`.

    Returns
    -------
    dict
        ``plateau``: mean density [g/cm^3] of the particles at 0.25 R < r < 0.85 R (R the
        exact shock radius: away from the centre's wall heating and the shock's width);
        ``shock``: the radius [cm] at which the binned mean density profile first falls below
        half-way between the exact shocked and pre-shock densities, beyond R / 2.
    """
    r, rho = np.asarray(r, dtype=float), np.asarray(rho, dtype=float)
    radius = float(shock_radius(t, gamma, u0))
    inside = (r > 0.25 * radius) & (r < 0.85 * radius)
    edges = np.arange(0.5 * radius, 1.5 * radius + width, width)
    count, _ = np.histogram(r, edges)
    total, _ = np.histogram(r, edges, weights=rho)
    profile = total / np.maximum(count, 1)
    middle = 0.5 * (edges[1:] + edges[:-1])
    half = 0.5 * (shocked_density(symmetry, gamma, rho0)
                  + float(noh(1.001 * radius, t, symmetry, gamma, rho0, u0)["rho"]))
    k = int(np.flatnonzero((profile < half) & (count > 0))[0])
    shock = middle[k - 1] + (profile[k - 1] - half) / (profile[k - 1] - profile[k]) * width
    return {"plateau": float(rho[inside].mean()), "shock": float(shock)}
