"""Plate impact with spall in 1D, solved by a Lagrangian finite-difference code (the reference).

The pull-back formula rho0 c0 Delta u / 2 holds in an acoustic material behind a ramped
release, when the tension that opened the spall plane is the incident release's and reaches the
free surface ahead of the spall signal.  Behind a flyer's step release it does not: the plane
opens where the flyer's release meets the target's reflected release, which both make the
tension (even in an acoustic target); in an elastic-plastic target the elastic front of the
spall signal (longitudinal speed) overtakes the plastic release (bulk speed) within the spall
layer; and in a nonlinear one the compression of the spall signal overtakes the centred release
fan (docs/fracture.md, section 15).  This module solves the same impact independently, so that
the pull-back of a run can be read through the wave dynamics of its own configuration: the
tension at which an instantaneous failure gives the measured pull-back
(:func:`matched_spall_stress`), the way measured free-surface histories are interpreted with a
wave code (Rajendran, Dietenberger & Grove, J. Appl. Phys. 65, 1521, 1989; Kanel, Int. J.
Fract. 163, 173, 2010); :func:`matched_flyer_reading` does it for a deck's flyer set-up
(:func:`flyer_of`).  A ramped pulse in an acoustic material
(:func:`pulse_free_surface_velocity`) is the case in which the formula holds.

The scheme is von Neumann & Richtmyer's (J. Appl. Phys. 21, 232, 1950): node velocities
staggered half a step from cell densities, energies and stresses, a quadratic plus linear
artificial viscosity in compression, free surfaces at both ends; pressure and sound speed from
the material's EOS and the elastic-perfectly plastic deviator in uniaxial strain (|s_xx| <=
2 Y/3) from the material table the runs use (sphinxpy/probes.py).  A cell fails for good when
its longitudinal tension -p + s_xx exceeds the spall stress; it then carries compression only.
The time loop is Python over steps, each step vectorised over the cells.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from sphinxpy import probes
from sphinxpy.analysis.spall import pullback

__all__ = ["free_surface_velocity", "pulse_free_surface_velocity", "evolve",
           "matched_spall_stress", "Flyer", "flyer_of", "matched_flyer_reading"]


def free_surface_velocity(mats, flyer: float, target: float, velocity: float, rho0: float,
                          spall_stress: float, dx: float, times, material: int = 0,
                          cfl: float = 0.3, viscosity=(1.5, 0.3)):
    """Free-surface velocity history [cm/us] of a flyer striking a target of one material.

    Parameters
    ----------
    mats : sphinxpy.materials.MaterialTable
        Material table (EOS and strength of ``material``).
    flyer, target : float
        Thicknesses [cm]; the flyer occupies [-flyer, 0], the target [0, target].
    velocity : float
        Impact velocity of the flyer [cm/us].
    rho0 : float
        Initial density [g/cm^3] (zero energy, zero stress).
    spall_stress : float
        Longitudinal tension -p + s_xx [Mbar] at which a cell fails (np.inf: never).
    dx : float
        Cell size [cm].
    times : array_like
        Sample times [us], increasing, from impact.
    material : int
        Index of the material in ``mats``.
    cfl : float
        Courant number on the longitudinal sound speed.
    viscosity : (float, float)
        Quadratic and linear coefficients of the artificial viscosity [1].

    Returns
    -------
    ndarray
        The target's free-surface velocity [cm/us] at ``times``.
    """
    n = int(round((flyer + target) / dx))
    x = np.linspace(-flyer, target, n + 1)
    u = np.where(x < -0.5 * dx, velocity, 0.0)
    u[np.argmin(np.abs(x))] = 0.5 * velocity            # the contact node
    return evolve(mats, x, u, np.full(n, float(rho0)), spall_stress, times, material, cfl,
                  viscosity)


def pulse_free_surface_velocity(mats, amplitude: float, length: float, plateau: float,
                                ahead: float, rho0: float, c0: float, spall_stress: float,
                                dx: float, times, material: int = 0, cfl: float = 0.3,
                                viscosity=(1.5, 0.3)):
    """Free-surface velocity history [cm/us] of a compression pulse with a ramped tail.

    The pulse, at t = 0, rises linearly from zero at x = 0 to ``amplitude`` at x = length
    (its tail), stays there to its front x = length + plateau and runs to the right, where
    the free surface lies ``ahead`` further; behind it the target is at rest on
    [-length / 2, 0].  Its states are those of a right-going simple wave of the linear
    Hugoniot P = rho0 c0^2 (1 - rho0/rho) (the Grueneisen EOS with s = 0 and Gamma0 = a =
    0: rho c = rho0 c0 in compression, so u = P/(rho0 c0) exactly and the pulse keeps its
    shape); zero energy and deviator.

    Parameters
    ----------
    mats : sphinxpy.materials.MaterialTable
        Material table (EOS and strength of ``material``).
    amplitude : float
        Pressure at the front [Mbar].
    length, plateau, ahead : float
        Lengths of the tail and of the plateau, and distance from the front to the free
        surface [cm] (plateau = 0: a triangular pulse).
    rho0, c0 : float
        Reference density [g/cm^3] and bulk sound speed [cm/us] of the material.
    spall_stress, dx, times, material, cfl, viscosity
        As :func:`free_surface_velocity`.

    Returns
    -------
    ndarray
        The free-surface velocity [cm/us] at ``times``.
    """
    front = length + plateau
    n = int(round((0.5 * length + front + ahead) / dx))
    x = np.linspace(-0.5 * length, front + ahead, n + 1)

    def pressure(y):
        return np.where((y > 0.0) & (y < front), amplitude * np.minimum(y / length, 1.0), 0.0)

    u = pressure(x) / (rho0 * c0)
    centres = 0.5 * (x[:-1] + x[1:])
    rho = rho0 / (1.0 - pressure(centres) / (rho0 * c0 ** 2))
    return evolve(mats, x, u, rho, spall_stress, times, material, cfl, viscosity)


def evolve(mats, x, u, rho, spall_stress: float, times, material: int = 0, cfl: float = 0.3,
           viscosity=(1.5, 0.3)):
    """Velocity [cm/us] of the last node (a free surface) of a 1D Lagrangian grid at ``times``.

    Parameters
    ----------
    mats : sphinxpy.materials.MaterialTable
        Material table (EOS and strength of ``material``).
    x, u : ndarray
        Initial node positions [cm] and velocities [cm/us] (n + 1 nodes; both ends free).
    rho : ndarray
        Initial cell densities [g/cm^3] (n cells; zero energy and deviator).
    spall_stress : float
        Longitudinal tension -p + s_xx [Mbar] at which a cell fails (np.inf: never).
    times : array_like
        Sample times [us], increasing, from t = 0.
    material, cfl, viscosity
        As :func:`free_surface_velocity`.
    """
    times = np.asarray(times, dtype=float)
    x, u = np.array(x, dtype=float), np.array(u, dtype=float)
    n = x.size - 1
    vol = np.diff(x)
    mass = rho * vol
    rho = mass / vol                                    # the density of the cells' masses
    node_mass = np.concatenate(([0.5 * mass[0]], 0.5 * (mass[:-1] + mass[1:]), [0.5 * mass[-1]]))
    mat = np.full(n, material, dtype=np.int32)
    e, s = np.zeros(n), np.zeros(n)
    p, c = probes.eos(mats, mat, rho, e)
    q = np.zeros(n)
    failed = np.zeros(n, dtype=bool)
    t, k = 0.0, 0
    out = np.empty(times.size)
    zero = np.zeros(1)
    while k < times.size:
        mu, y = probes.strength_point(mats, mat, rho, p, e, np.zeros(n), np.zeros(n))
        c_long = np.sqrt(c ** 2 + 4.0 * mu / (3.0 * rho))
        dt = cfl * float(np.min(vol / (c_long + np.abs(np.diff(u)))))
        sigma = np.where(failed, -np.maximum(p, 0.0) - q, -p - q + s)
        force = np.diff(np.concatenate((zero, sigma, zero)))
        u_new = u + dt * force / node_mass
        while k < times.size and times[k] <= t + dt:     # the surface node, linear in time
            out[k] = u[-1] + (times[k] - t) / dt * (u_new[-1] - u[-1])
            k += 1
        u = u_new
        x = x + dt * u
        vol_new = np.diff(x)
        du = np.diff(u)
        rate = du / (0.5 * (vol + vol_new))
        rho = mass / vol_new
        q = np.where(du < 0.0, rho * (viscosity[0] * du ** 2 + viscosity[1] * c * np.abs(du)),
                     0.0)
        s = np.clip(s + dt * (4.0 / 3.0) * mu * rate, -2.0 * y / 3.0, 2.0 * y / 3.0)
        s[failed] = 0.0
        e = e + np.where(failed, -np.maximum(p, 0.0) - q, -p - q + s) * (vol_new - vol) / mass
        vol = vol_new
        p, c = probes.eos(mats, mat, rho, e)
        failed |= (-p + s) > spall_stress
        t += dt
    return out


def drop(times, velocity) -> float:
    """Pull-back u_top - u_min of a free-surface history (its unit; 0 when none registers)."""
    top, low, _ = pullback(times, velocity)
    return float(top - low) if np.isfinite(low) else 0.0


def matched_spall_stress(measured, solve, bracket):
    """The spall stress [Mbar] whose reference pull-back equals a measured one.

    Parameters
    ----------
    measured : float
        Pull-back u_top - u_min of the run [cm/us] (:func:`sphinxpy.analysis.spall.pullback`).
    solve : callable
        ``solve(spall_stress)`` -> (times [us], free-surface velocity [cm/us]) of the reference
        (:func:`free_surface_velocity` with the run's configuration).
    bracket : (float, float)
        Spall stresses [Mbar] whose pull-backs lie on either side of ``measured``.

    Returns
    -------
    float
        The matched spall stress [Mbar] (to 1e-4 of its value).
    """
    def excess(stress):
        return drop(*solve(stress)) - measured

    return float(brentq(excess, *bracket, rtol=1e-4))


@dataclass(frozen=True)
class Flyer:
    """A 1D planar flyer impact the reference solves: one material, zero energy, at rest
    density rho0; lengths [cm], velocity [cm/us], density [g/cm^3]."""

    flyer: float
    target: float
    velocity: float
    rho0: float
    material: int


def flyer_of(deck):
    """The :class:`Flyer` of a deck, or the reason [str] why the reference cannot reproduce it.

    The deck must be 1D planar with two boxes of one material with a Mie-Grueneisen EOS
    (strength none or epp), at zero energy and the material's rho0: the flyer on the left
    moving right, the target at rest touching it, and a first tracer on the target's free
    surface.
    """
    if deck.section("geometry")["dimension"] != "1d":
        return "not a 1D planar deck"
    bodies = deck.bodies
    if len(bodies) != 2 or any(b["kind"] != "box" for b in bodies):
        return "not two boxes (a flyer and a target)"
    flyer, target = sorted(bodies, key=lambda b: float(b["lower"][0]))
    if flyer["material"] != target["material"]:
        return "the flyer and the target are of different materials"
    label = flyer["material"]
    material = deck.materials[label]
    if material["eos"] != "gruneisen" or material["strength"] not in ("none", "epp"):
        return "the reference has the Grueneisen EOS with strength none or epp only"
    rho0 = float(material["rho0"])
    if any(b["density"] not in (None, rho0) or b["energy"] not in (None, 0.0) for b in bodies):
        return "a body starts off rho0 or with energy"
    velocity, rest = float(flyer["velocity"][0]), float(target["velocity"][0])
    if not velocity > 0.0 or rest != 0.0:
        return "the left body must strike the right one at rest"
    if float(flyer["upper"][0]) != float(target["lower"][0]):
        return "the flyer does not touch the target"
    tracers = deck.blocks("tracer")
    if not tracers or float(tracers[0]["position"][0]) != float(target["upper"][0]):
        return "the first tracer is not on the target's free surface"
    thick = [float(b["upper"][0] - b["lower"][0]) for b in (flyer, target)]
    return Flyer(thick[0], thick[1], velocity, rho0, list(deck.materials).index(label))


def matched_flyer_reading(setup: Flyer, mats, times, measured: float, dx: float,
                          sensitivity: float = 0.25):
    """Spall strength [Mbar] of a flyer run read through the reference, or NaN and the reason.

    Parameters
    ----------
    setup : Flyer
        The impact (:func:`flyer_of`).
    mats : sphinxpy.materials.MaterialTable
        The run's material table.
    times : array_like
        The run's sample times [us] of the free surface.
    measured : float
        The run's pull-back u_top - u_min [cm/us].
    dx : float
        Cell size of the reference [cm].
    sensitivity : float
        Least mean slope of the reference's pull-back over spall stresses from half the
        match to the match, in units of the acoustic 2/(rho0 c0), for the pull-back to carry
        the spall stress (an elastic-plastic target's pull-back stays at its elastic release
        over a range of spall stresses: a pull-back a little above it would match far off).

    Returns
    -------
    (float, str)
        :func:`matched_spall_stress` on [0.2, 1] of the impact stress rho0 c0 v/2 and "",
        or NaN and why there is no reading.
    """
    if not np.isfinite(measured):
        return np.nan, "no pull-back"
    c0 = float(mats.constant("eos", "c0")[setup.material])
    impact = 0.5 * setup.rho0 * c0 * setup.velocity

    @functools.lru_cache(maxsize=None)
    def solve(stress):
        return times, free_surface_velocity(mats, setup.flyer, setup.target, setup.velocity,
                                            setup.rho0, stress, dx, times, setup.material)

    def pull(stress):
        return drop(*solve(stress))

    bracket = (0.2 * impact, impact)
    if not (pull(bracket[0]) - measured) * (pull(bracket[1]) - measured) < 0.0:
        return np.nan, "the pull-back lies outside the reference's range"
    stress = matched_spall_stress(measured, solve, bracket)
    slope = (pull(stress) - pull(0.5 * stress)) / (0.5 * stress)
    if slope < sensitivity * 2.0 / (setup.rho0 * c0):
        return np.nan, "the pull-back does not see the spall stress (elastic release)"
    return stress, ""
