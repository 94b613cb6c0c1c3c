"""Spall strength from a free-surface velocity history (the pull-back method).

When a tensile pulse reflected at a free surface opens a spall plane, the free-surface
velocity falls from its plateau u_top to a minimum u_min and rises again (the spall signal).
In the acoustic approximation the tension the material carried when it opened is

    sigma_sp = rho0 c0 (u_top - u_min) / 2

(Novikov, Divnov & Ivanov 1966; Kanel, Razorenov & Fortov, "Shock-wave phenomena and the
properties of condensed matter", Springer 2004, ch. 4), rho0 [g/cm^3] and c0 [cm/us] the
density and bulk sound speed of the material.  It assumes an acoustic material and a
ramped release: the tension at the spall plane made by the incident release alone, and
reaching the free surface ahead of the spall signal.  Behind a flyer's step release it does
not: the plane opens where the two releases meet, and in a nonlinear or elastic-plastic
target the spall signal overtakes the release within the spall layer; the formula reads low
(docs/fracture.md, section 15).  :mod:`sphinxpy.analysis.spall_reference` then reads the
pull-back through an exact solution of the impact.
"""

from __future__ import annotations

import numpy as np

__all__ = ["pullback"]


def pullback(times, velocity, drop: float = 0.03):
    """Plateau and minimum of a free-surface velocity history before the spall signal.

    Parameters
    ----------
    times : array_like
        Sample times [us], increasing.
    velocity : array_like
        Free-surface velocity at those times (any unit; the results are in it).
    drop : float
        The pull-back starts where the velocity falls below its running maximum by this
        fraction of its largest value, and ends (the spall signal) where it rises above its
        running minimum since then by the same amount; a pause of the fall, such as the
        plateau between the elastic and the plastic release of an elastic-plastic target,
        does not end it.

    Returns
    -------
    top, low : float
        The plateau and the lowest velocity before the spall signal (NaN, NaN when the
        velocity never rises to half its largest value or never falls back).
    t_low : float
        Time of the minimum [us] (NaN likewise).
    """
    t, u = np.asarray(times, dtype=float), np.asarray(velocity, dtype=float)
    if u.size < 3 or not np.any(u > 0):
        return np.nan, np.nan, np.nan
    top = np.maximum.accumulate(u)
    step = drop * u.max()
    arrived = int(np.flatnonzero(u > 0.5 * u.max())[0])
    falling = np.flatnonzero(u[arrived:] < top[arrived:] - step)
    if falling.size == 0:
        return np.nan, np.nan, np.nan
    start = arrived + int(falling[0])
    after = u[start:]
    rising = np.flatnonzero(after > np.minimum.accumulate(after) + step)
    end = rising[0] if rising.size else after.size
    k = start + int(np.argmin(after[:end]))
    return float(top[start]), float(u[k]), float(t[k])

