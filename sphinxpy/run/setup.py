"""The initial state of a run: the particles of every body with their mass, smoothing
length, velocity and internal energy, ids in deck order, and the arrays of the packages the
deck needs.  In a curvilinear geometry a particle's mass is that of its ring or shell,
density x cell volume x w(r) (:func:`sphinxpy.physics.geometry.ring_weight`)."""

from __future__ import annotations

import warnings

import numpy as np

from sphinxpy import bodies, probes
from sphinxpy.errors import DeckError, SetupError, SetupWarning
from sphinxpy.materials import MaterialTable
from sphinxpy.physics import active_packages
from sphinxpy.physics.geometry import geometry_kind, ring_weight
from sphinxpy.state import ParticleState

__all__ = ["check_body_states", "density_notes", "energy_for_pressure", "initial_state"]


def energy_for_pressure(mats: MaterialTable, mat, rho, p_target, e_guess=None):
    """Specific energy [cm^2/us^2] at which each material's EOS gives pressure p_target.

    Newton iteration on P(rho, e) with a finite-difference dP/de, vectorised over
    particles; exact in one step for an EOS linear in e (ideal gas).
    """
    e = np.ones_like(rho) if e_guess is None else np.array(e_guess, dtype=float)
    for _ in range(50):
        p0, _ = probes.eos(mats, mat, rho, e)
        de = 1e-6 * np.maximum(np.abs(e), 1e-6)
        p1, _ = probes.eos(mats, mat, rho, e + de)
        slope = (p1 - p0) / de
        step = (p0 - p_target) / np.where(slope != 0, slope, 1.0)
        e = e - step
        if np.all(np.abs(step) <= 1e-13 * np.maximum(np.abs(e), 1e-300)):
            return e
    raise SetupError("could not find the internal energy at which the EOS gives the body's "
                     "pressure; check the body's density and pressure against its material")


def _energy_for_temperature(mats: MaterialTable, body) -> float:
    """e = c_v (T - t_room) [cm^2/us^2] of a body given by its temperature; its material
    must have a thermal strength model."""
    k = mats.index(body["material"])
    cv, t_room = mats.constant("strength", "cv")[k], mats.constant("strength", "t_room")[k]
    if np.isnan(cv):
        raise DeckError(f"body: temperature = {body['temperature']:g} K needs a material with "
                        f"a temperature (johnson-cook or steinberg-guinan strength); material "
                        f"{body['material']} has strength = {mats.models('strength')[k]}",
                        body.file, body.line, "temperature", "give pressure or energy instead")
    return cv * (body["temperature"] - t_room)


def _body_energy(mats: MaterialTable, body, mat, rho) -> np.ndarray:
    """Specific internal energy [cm^2/us^2] of particles of material indices ``mat`` at
    densities ``rho`` [g/cm^3] of a body given by its energy, temperature or pressure."""
    if body["energy"] is not None:
        return np.full(rho.shape, body["energy"])
    if body["temperature"] is not None:
        return np.full(rho.shape, _energy_for_temperature(mats, body))
    return energy_for_pressure(mats, mat, rho, np.full(rho.shape, body["pressure"]))


def check_body_states(deck, mats: MaterialTable, parts) -> None:
    """Refuse a body whose starting state the core cannot step (a one-line DeckError at the
    body's line).

    The state is the body's density [g/cm^3] and the energy from its energy, temperature
    or pressure; refused are a pressure [Mbar], energy or sound speed [cm/us] that is not
    finite, and one whose first time step cfl h / (c + |v|) [us] is below ``dt_min`` (the
    core's time step is no longer, so that run would stop at once): ``density = 1e-300``
    with a pressure of 1 Mbar has c ~ 1e150 cm/us.

    Parameters
    ----------
    parts : list of (Statement, BodyParticles)
        The bodies and their particles (:func:`sphinxpy.bodies.generate`).
    """
    tm, eta = deck.section("time"), deck.section("resolution")["h_over_dx"]
    for body, bp in parts:
        if bp.x.shape[0] == 0:
            continue
        rho = np.array([body["density"]])
        mat = np.array([mats.index(body["material"])], dtype=np.int32)
        with np.errstate(all="ignore"):
            e = _body_energy(mats, body, mat, rho)
            p, c = probes.eos(mats, mat, rho, e)
            h = eta * np.min(bp.volume) ** (1.0 / deck.ndim)
            scale = float(np.max(np.abs(bp.velocity)))      # |v| without overflow
            v = scale * float(np.max(np.linalg.norm(bp.velocity / scale, axis=1))) \
                if 0 < scale < np.inf else scale
            speed = c[0] + v
            dt = tm["cfl"] * h / speed if speed > 0 else np.inf
        state = (f"density {rho[0]:.6g} g/cm^3, specific energy {e[0]:.6g} cm^2/us^2, "
                 f"pressure {p[0]:.6g} Mbar, sound speed {c[0]:.6g} cm/us, speed {v:.6g} cm/us")
        if not np.all(np.isfinite([e[0], p[0], c[0], v])):
            why = f"its starting state is not finite ({state})"
        elif dt < tm["dt_min"]:
            why = (f"its starting state ({state}) allows a time step of at most {dt:.3g} us, "
                   f"below dt_min = {tm['dt_min']:.3g} us")
        else:
            continue
        raise DeckError(f"body {body.label}: {why}", body.file, body.line, body.label,
                        "check its density, pressure, energy and velocity")


def density_notes(deck, mats: MaterialTable) -> list[str]:
    """One note per body whose density differs from its material's reference density rho0,
    with the pressure the EOS gives there at zero internal energy [GPa] (and, for a body
    given by its pressure, the specific energy that pressure then needs)."""
    notes, rho0s = [], mats.constant("eos", "rho0")
    for index, body in enumerate(deck.bodies):
        k = mats.index(body["material"])
        rho, rho0 = body["density"], rho0s[k]
        if body["overlap"] == "cut" or np.isnan(rho0) or rho == rho0:
            continue
        mat = np.array([k], dtype=np.int32)
        cold, _ = probes.eos(mats, mat, np.array([rho]), np.zeros(1))
        text = (f"body {index + 1} ({body.label} at {body.file}:{body.line}): density "
                f"{rho:.6g} g/cm^3 is {100 * (rho / rho0 - 1):+.3g}% off material "
                f"{body['material']}'s rho0 = {rho0:.6g} g/cm^3; at zero internal energy "
                f"that is a pressure of {100 * cold[0]:.4g} GPa")
        if body["pressure"] is not None:
            e = energy_for_pressure(mats, mat, np.array([rho]), np.array([body["pressure"]]))
            text += (f", and the body's pressure = {100 * body['pressure']:.4g} GPa needs a "
                     f"specific energy of {e[0]:.4g} cm^2/us^2")
        notes.append(text + "; omit density to start at rho0")
    return notes


def initial_state(deck, mats: MaterialTable) -> ParticleState:
    """Particles of every body, with id, mass, h, velocity and internal energy set.

    The arrays of an optional package (e.g. the deviatoric stress of strength) are
    allocated only when the deck needs the package.
    """
    ndim, eta = deck.ndim, deck.section("resolution")["h_over_dx"]
    kind = geometry_kind(deck)
    for note in density_notes(deck, mats):
        warnings.warn(note, SetupWarning, stacklevel=2)
    parts = bodies.generate(deck, empty=True)
    check_body_states(deck, mats, parts)
    st = ParticleState(sum(bp.x.shape[0] for _, bp in parts),
                       packages=active_packages(deck, mats))
    st.id[:] = np.arange(st.n)
    start = 0
    for ibody, (body, bp) in enumerate(parts):
        if bp.x.shape[0] == 0:          # a hole (overlap = cut) or a body covered by later ones
            continue
        sl = slice(start, start + bp.x.shape[0])
        start = sl.stop
        st.x[sl] = bp.x
        st.v[sl] = bp.velocity
        st.rho[sl] = body["density"]
        st.m[sl] = body["density"] * bp.volume * ring_weight(kind, ndim, bp.x, bp.volume)
        st.h[sl] = eta * bp.volume ** (1.0 / ndim)
        st.mat[sl] = mats.index(body["material"])
        st.body[sl] = ibody
        st.e[sl] = _body_energy(mats, body, st.mat[sl], st.rho[sl])
    for package in st.layout.packages:      # e.g. flaws from the deck's seed and the ids
        if package.initialise is not None and st.layout.is_active(package):
            package.initialise(st, deck, mats)
    return st
