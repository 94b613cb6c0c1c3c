"""Spall strength from a free-surface velocity history (the pull-back method).

When a tensile pulse reflected at a free surface opens a spall plane, the free-surface
velocity falls from its plateau u_top to a minimum u_min and rises again (the spall signal).
In the acoustic approximation the tension the material carried when it opened is

    sigma_sp = rho0 c0 (u_top - u_min) / 2

(Novikov, Divnov & Ivanov 1966; Kanel, Razorenov & Fortov, "Shock-wave phenomena and the
properties of condensed matter", Springer 2004, ch. 4), rho0 [g/cm^3] and c0 [cm/us] the
density and bulk sound speed of the material.  It assumes a pulse long enough to reach the
free surface undistorted; a short pulse erodes on the way and gives less
(tests/validation/test_spall.py measures both).
"""

from __future__ import annotations

import numpy as np

__all__ = ["pullback", "spall_strength"]


def pullback(times, velocity, drop: float = 0.03):
    """Plateau and first minimum of a free-surface velocity history.

    Parameters
    ----------
    times : array_like
        Sample times [us], increasing.
    velocity : array_like
        Free-surface velocity at those times (any unit; the results are in it).
    drop : float
        The pull-back starts where the velocity falls below its running maximum by this
        fraction of its largest value.

    Returns
    -------
    top, low : float
        The plateau and the first minimum after it (NaN, NaN when the velocity never rises
        to half its largest value or never falls back).
    t_low : float
        Time of the minimum [us] (NaN likewise).
    """
    t, u = np.asarray(times, dtype=float), np.asarray(velocity, dtype=float)
    if u.size < 3 or not np.any(u > 0):
        return np.nan, np.nan, np.nan
    top = np.maximum.accumulate(u)
    arrived = int(np.flatnonzero(u > 0.5 * u.max())[0])
    falling = np.flatnonzero(u[arrived:] < top[arrived:] - drop * u.max())
    if falling.size == 0:
        return np.nan, np.nan, np.nan
    k = arrived + int(falling[0])
    start = k
    while k + 1 < u.size and u[k + 1] <= u[k]:
        k += 1
    return float(top[start]), float(u[k]), float(t[k])


def spall_strength(times, velocity, rho0: float, c0: float) -> float:
    """rho0 c0 (u_top - u_min)/2 [Mbar] of a free-surface velocity history [cm/us].

    Parameters
    ----------
    times : array_like
        Sample times [us].
    velocity : array_like
        Free-surface velocity [cm/us].
    rho0 : float
        Density of the material [g/cm^3].
    c0 : float
        Its bulk sound speed [cm/us].
    """
    top, low, _ = pullback(times, velocity)
    return 0.5 * rho0 * c0 * (top - low)
