"""Set-up of the damage package: every particle's flaws and the bonds of bond breaking.

Called once by :func:`sphinxpy.run.setup.initial_state` (the package's ``initialise`` hook).
The flaws of each material are seeded from the deck's seed and the particle ids
(:mod:`sphinxpy.physics.flaws`), with the particle's flaw volume: m/rho in 3d, its area times
the damage section's ``thickness`` in 2d, its length times ``cross_section`` in 1d.  They are
stored in the units of the load (the damage section's ``activation``): stress thresholds
[Mbar] are divided by the particle's Young's modulus E at set-up for strain activation, strain
thresholds (Benz-Asphaug) multiplied by it for stress activation.  The bonds are the pairs
within the reach of the kernel support at set-up (ghost partners through the boundary planes
included) of which one particle has ``damage = bonds``.  All of it is vectorised numpy.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from sphinxpy import probes
from sphinxpy.physics.damage import FLAW_MODELS, STRAIN_FLAWS, resolved
from sphinxpy.physics.flaws import (FlawSet, benz_asphaug_flaws, combine, sphsf_flaws)
from sphinxpy.physics.random import uniform

__all__ = ["initialise", "flaw_measure", "youngs_modulus", "initial_bonds", "bond_key",
           "PURPOSE_CAGNOUX_GLENN", "BOND_REACH"]

#: Random-number purpose of the Cagnoux-Glenn thresholds (flaws.py has 1-3).
PURPOSE_CAGNOUX_GLENN = 4
#: Pairs closer than BOND_REACH (h_i + h_j) at set-up are bonded (the support is 1.0).
BOND_REACH = 1.1


def flaw_measure(st, deck) -> np.ndarray:
    """Flaw volume of each particle at set-up [cm^3]: m/rho, times thickness (2d) or
    cross-section (1d)."""
    section = deck.section("damage")
    depth = {1: section["cross_section"], 2: section["thickness"], 3: 1.0}[deck.ndim]
    return st.m / st.rho * depth


def youngs_modulus(st, mats, index) -> np.ndarray:
    """Young's modulus E = 9 K mu/(3 K + mu) [Mbar] of particles ``index`` at set-up, with the
    bulk modulus K = rho c^2 of their EOS and the shear modulus of their strength model."""
    mat, rho, e = st.mat[index], st.rho[index], st.e[index]
    p, cs = probes.eos(mats, mat, rho, e)
    mu, _ = probes.strength_point(mats, mat, rho, p, e, np.zeros_like(rho), np.zeros_like(rho))
    bulk = rho * cs ** 2
    return 9.0 * bulk * mu / (3.0 * bulk + mu)


def _scaled(flaws: FlawSet, factor: np.ndarray, units: str) -> FlawSet:
    """The flaws with every threshold of particle j multiplied by factor[j]."""
    owner = np.repeat(np.arange(flaws.kept.size), flaws.kept)
    return FlawSet(flaws.start, flaws.values * factor[owner], flaws.count, units)


def _material_flaws(model, st, deck, mats, k, index, volume) -> FlawSet:
    """The flaws of the particles ``index`` of material k, as its model seeds them."""
    section = deck.section("damage")
    seed, keep, ids = section["seed"], section["keep"], st.id[index]
    par = {key: mats.constant("damage", key)[k] for key in
           ("weibull_m", "sigma_u", "sigma_0", "flaw_volume", "weibull_k", "spall_stress",
            "spall_scatter")}
    if model == "sphsf":
        return sphsf_flaws(seed, ids, volume, par["weibull_m"], par["sigma_u"], par["sigma_0"],
                           par["flaw_volume"], keep)
    if model in STRAIN_FLAWS:
        return benz_asphaug_flaws(seed, ids, volume, par["weibull_k"], par["weibull_m"],
                                  keep=keep)
    # cagnoux-glenn: one threshold per particle, uniform in +-scatter of the spall stress
    u = uniform(seed, ids, 0, PURPOSE_CAGNOUX_GLENN)
    ones = np.ones(ids.size, dtype=np.int64)
    return FlawSet(np.arange(ids.size + 1, dtype=np.int64),
                   par["spall_stress"] * (1.0 + par["spall_scatter"] * (2.0 * u - 1.0)),
                   ones, "Mbar")


def _flaws(st, deck, mats) -> FlawSet:
    """Every particle's flaws in the units of the load (state order)."""
    strain = resolved(deck, "activation") == "strain"
    units = "1" if strain else "Mbar"
    volume = flaw_measure(st, deck)
    parts = []
    for k, model in enumerate(mats.models("damage")):
        index = np.flatnonzero(st.mat == k)
        if model not in FLAW_MODELS or index.size == 0:
            continue
        flaws = _material_flaws(model, st, deck, mats, k, index, volume[index])
        if flaws.units != units:
            e = youngs_modulus(st, mats, index)
            flaws = _scaled(flaws, 1.0 / e if strain else e, units)
        parts.append((index, flaws))
    if not parts:
        empty = np.zeros(st.n + 1, dtype=np.int64)
        return FlawSet(empty, np.zeros(0), np.zeros(st.n, dtype=np.int64), units)
    return combine(parts, st.n)


def bond_key(ids, image=0):
    """The bond key of partner ``ids`` seen through ``image`` (bit a - 1 set: reflected along
    axis a), 8 id + image; a bond entry is 2 key + broken."""
    return np.asarray(ids, dtype=np.int64) * 8 + np.asarray(image, dtype=np.int64)


def _images(x, h, planes, reach):
    """Ghost images of the particles through the reflecting planes, as bnd_ghosts makes them:
    (source index, image bits, position) of every image within ``reach`` of its plane."""
    src = np.arange(x.shape[0])
    bits = np.zeros(x.shape[0], dtype=np.int64)
    pos = x.copy()
    for kind, axis, at, _ in np.asarray(planes, dtype=float).reshape(-1, 4):
        if int(kind) != 1:
            continue
        a = int(axis) - 1
        near = np.abs(pos[:, a] - at) < reach + h[src]
        mirrored = pos[near].copy()
        mirrored[:, a] = 2.0 * at - mirrored[:, a]
        src = np.concatenate((src, src[near]))
        bits = np.concatenate((bits, bits[near] ^ (1 << a)))
        pos = np.concatenate((pos, mirrored))
    n = x.shape[0]
    return src[n:], bits[n:], pos[n:]


def initial_bonds(x, h, ids, bonded, planes=()) -> tuple[np.ndarray, np.ndarray]:
    """Bonds at set-up: every pair closer than BOND_REACH (h_i + h_j) of which one particle is
    ``bonded``, ghost partners through reflecting ``planes`` included (controls' ``planes``).

    Parameters
    ----------
    x : ndarray (n, 3)
        Positions [cm].
    h : ndarray (n,)
        Smoothing lengths [cm].
    ids : ndarray (n,) of int64
        Particle ids.
    bonded : ndarray (n,) of bool
        Particles of a bond-breaking material.
    planes : sequence of float
        (kind, axis, position, b) of each boundary plane (kind 1: reflecting; the controls'
        ``planes``).

    Returns
    -------
    start, values : ndarray of int64
        Ragged bond entries 2 key (intact), ascending per particle.
    """
    n = x.shape[0]
    hmax = float(h.max()) if n else 0.0
    tree = cKDTree(x)
    pairs = tree.query_pairs(2.0 * BOND_REACH * hmax, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    keep = (np.linalg.norm(x[i] - x[j], axis=1) < BOND_REACH * (h[i] + h[j])) \
        & (bonded[i] | bonded[j])
    owner = np.concatenate((i[keep], j[keep]))
    keys = np.concatenate((bond_key(ids[j[keep]]), bond_key(ids[i[keep]])))
    src, bits, pos = _images(x, h, planes, 2.0 * BOND_REACH * hmax)
    if src.size:
        near = tree.sparse_distance_matrix(cKDTree(pos), 2.0 * BOND_REACH * hmax,
                                           output_type="ndarray")
        real, gi = near["i"].astype(np.int64), near["j"].astype(np.int64)
        ok = (near["v"] < BOND_REACH * (h[real] + h[src[gi]])) & (bonded[real] | bonded[src[gi]])
        owner = np.concatenate((owner, real[ok]))
        keys = np.concatenate((keys, bond_key(ids[src[gi[ok]]], bits[gi[ok]])))
    order = np.lexsort((keys, owner))
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(owner, minlength=n), out=start[1:])
    return start, 2 * keys[order]


def initialise(st, deck, mats) -> None:
    """Fill the damage package's fields of a new state: flaws, their counts, bonds."""
    flaws = _flaws(st, deck, mats)
    st.flaws_start, st.flaws = flaws.start, flaws.values
    st.n_flaws[:] = flaws.count
    models = mats.models("damage")
    if "bonds" in models:
        from sphinxpy.physics.boundary import planes
        bonded = np.array([m == "bonds" for m in models])[st.mat]
        st.bonds_start, st.bonds = initial_bonds(st.x, st.h, st.id, bonded, planes(deck))
