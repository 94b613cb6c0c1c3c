"""Restart (checkpoint) files: the complete state of a run in one HDF5 file; the one entry
point of the restart modules.

A restart file carries every array the active packages declare as kept (evolved or
constant, :mod:`sphinxpy.physics`) bit for bit, the names of those packages, the time,
step and next time step, the fully resolved deck, every family of the material table
(model codes and constants), the initial diagnostics (so energy drift is measured from
t = 0 across restarts) and a slot for the random-generator state.  Derived arrays
(pressure, sound speed, ...) are not stored; the restored state carries the time
derivatives, so a restored run continues without recomputing them (do not call
:meth:`Simulation.start` on it).  The layout is documented in ``docs/restart-format.md``.

* :func:`write_restart` writes a file atomically (:mod:`sphinxpy.io.restart_write`);
* :func:`read_restart`, :func:`latest_restart` and :func:`read_restart_or_earlier` read one
  (:mod:`sphinxpy.io.restart_read`), checked as it is read (:mod:`sphinxpy.io.restart_check`,
  :mod:`sphinxpy.io.integrity`);
* :func:`restore` puts what was read into a fresh simulation of the deck, once
  :func:`check_compatible` has found that the deck makes the same particle set (here).

The vocabulary they share (format name and version, :class:`RestartData`,
:class:`RestartDamaged`, :func:`restart_name`) is :mod:`sphinxpy.io.restart_format`.  Every
problem with a restart file raises :class:`RestartError`, whose message is one line naming
the file, what is wrong and what to do.
"""

from __future__ import annotations

import numpy as np

from sphinxpy import __version__
from sphinxpy.deck.schema import SECTIONS
from sphinxpy.errors import RestartError
from sphinxpy.io.restart_format import (FORMAT_NAME, FORMAT_VERSION, RestartDamaged,
                                        RestartData, restart_name)
from sphinxpy.io.restart_read import latest_restart, read_restart, read_restart_or_earlier
from sphinxpy.io.restart_write import write_restart
from sphinxpy.physics import layout
from sphinxpy.physics.registry import Ragged
from sphinxpy.state import ParticleState

__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "RestartError", "RestartDamaged", "RestartData",
           "write_restart", "read_restart", "read_restart_or_earlier", "restore",
           "check_compatible", "restart_name", "latest_restart", "FROZEN_SECTIONS"]

#: Deck sections that define the particle set; they may not change on restart.
FROZEN_SECTIONS = tuple(name for name, s in SECTIONS.items() if s.frozen)
#: The settings a restart may change (named in the messages).
CHANGEABLE = ", ".join(name for name, s in SECTIONS.items() if not s.frozen)
_ONLY_CHANGEABLE = f"; only the {CHANGEABLE} sections may change on restart"


def _frozen_statements(deck) -> dict[str, list[str]]:
    """Canonical lines of the sections that define the particle set."""
    out = {}
    for sec in FROZEN_SECTIONS:
        try:
            stmts = [deck.section(sec)]
        except KeyError:
            stmts = deck.blocks(sec)
        out[sec] = [s.canonical() for s in stmts]
    return out


def _word_diff(old: str, new: str) -> str:
    """The keywords that differ between two canonical statements, as 'key: a -> b'."""
    def words(line):
        out = {}
        for i, w in enumerate(line.split("  ")):
            key, eq, value = w.partition(" = ")
            out[key if eq else f"#{i}"] = value if eq else w
        return out
    a, b = words(old), words(new)
    diffs = [f"{k}: {a.get(k, '-')} -> {b.get(k, '-')}" for k in dict.fromkeys([*a, *b])
             if a.get(k) != b.get(k)]
    return ", ".join(diffs) or "statement"


def _compare_decks(sim, data: RestartData, name: str) -> None:
    """Raise :class:`RestartError` unless the stored deck and the deck of ``sim`` agree in
    the sections that define the particle set, naming the first keyword that differs."""
    from sphinxpy.deck import DeckError, parse_deck_text
    try:
        old = parse_deck_text(data.deck_text, filename=f"<deck of {data.path.name}>")
    except DeckError as exc:
        raise RestartError(f"{name}: its stored deck no longer parses ({exc}); "
                           f"restart with the sphinxpy version that wrote it "
                           f"({data.code_version})") from None
    before, now = _frozen_statements(old), _frozen_statements(sim.deck)
    tail = _ONLY_CHANGEABLE
    for sec in FROZEN_SECTIONS:
        a, b = before[sec], now[sec]
        if a == b:
            continue
        if len(a) != len(b):
            raise RestartError(f"{name}: the deck has {len(b)} '{sec}' statement(s), the "
                               f"restart {len(a)}{tail}")
        k = next(i for i in range(len(a)) if a[i] != b[i])
        which = f"'{sec}'" + (f" #{k + 1}" if len(a) > 1 else "")
        raise RestartError(f"{name}: section {which} differs ({_word_diff(a[k], b[k])}): "
                           f"restart has '{a[k]}', deck has '{b[k]}'{tail}")


def check_compatible(sim, data: RestartData) -> None:
    """Raise :class:`RestartError` unless ``data`` may be restored into ``sim``."""
    name = f"restart file '{data.path}'"
    tail = _ONLY_CHANGEABLE
    if data.ndim != sim.deck.ndim:
        raise RestartError(f"{name} is {data.ndim}d, the deck is {sim.deck.ndim}d{tail}")
    removed = data.n_particles < sim.state.n and data.reference.get("removed_mass", 0.0) > 0.0
    if removed:      # particles that left the domain (domain leave = remove): a subset of ids
        removed = bool(np.all(np.isin(data.arrays["id"], sim.state.id)))
    if data.n_particles != sim.state.n and not removed:
        raise RestartError(f"{name} holds {data.n_particles} particles, the deck makes "
                           f"{sim.state.n}{tail}")
    mats = sim.materials
    if list(data.materials["names"]) != list(mats.names):
        raise RestartError(f"{name} has materials {data.materials['names']}, the deck "
                           f"{list(mats.names)}{tail}")
    for fam in (k for k in data.materials if k != "names"):
        stored = data.materials[fam]
        if fam not in {f.name for f in mats.families}:
            raise RestartError(f"{name} has a '{fam}' material table that this sphinxpy "
                               f"{__version__} does not know; restart with sphinxpy "
                               f"{data.code_version}")
        if list(stored["models"]) != mats.models(fam):
            raise RestartError(f"{name} has {fam} models {list(stored['models'])}, the deck "
                               f"{mats.models(fam)}{tail}")
    missing = _kept_packages(data.packages) ^ _kept_packages(sim.state.packages)
    if missing:
        which = ", ".join(sorted(missing))
        raise RestartError(f"{name} and the deck differ in the packages whose arrays they "
                           f"carry ({which}){tail}")
    _compare_decks(sim, data, name)
    for fam in (k for k in data.materials if k != "names"):
        stored, now = data.materials[fam], mats.par(fam)
        par = stored["par"]
        same_par = (par.shape[0] == now.shape[0]
                    and np.array_equal(par[:, :now.shape[1]], now)
                    and not np.any(par[:, now.shape[1]:]))
        if not (np.array_equal(stored["id"], mats.id(fam)) and same_par):
            raise RestartError(f"{name}: the {fam} table (codes or constants) differs from "
                               f"the one this sphinxpy {__version__} builds from the same "
                               f"deck; restart with sphinxpy {data.code_version}")


def _kept_packages(packages) -> frozenset:
    """The optional packages among ``packages`` whose fields restarts keep."""
    lay = layout(packages)
    return frozenset(p.name for p in lay.optional_packages() if lay.is_active(p)
                     and any(isinstance(f, Ragged) or f.kept for f in p.fields))


def restore(sim, data: RestartData) -> None:
    """Put the state of ``data`` into ``sim`` (a fresh ``Simulation`` of the deck).

    The deck of ``sim`` may differ from the stored one only outside the
    sections that define the particle set (:data:`FROZEN_SECTIONS`); otherwise
    :class:`RestartError`.  Afterwards ``sim`` continues with
    :meth:`~sphinxpy.run.Simulation.advance_to`; do not call ``start()``.
    """
    check_compatible(sim, data)
    st = ParticleState(data.n_particles, packages=sim.state.packages)
    ragged = {f.name for _, f in st.layout.fields() if isinstance(f, Ragged)}
    for key, a in data.arrays.items():
        target = getattr(st, key)
        if key in ragged and target.dtype == a.dtype:     # values of a ragged field
            setattr(st, key, a.copy())
            continue
        if target.shape != a.shape or target.dtype != a.dtype:
            raise RestartError(f"restart file '{data.path}': array '{key}' has shape "
                               f"{a.shape} {a.dtype}, expected {target.shape} {target.dtype}")
        target[...] = a
    if data.recomputed:         # fields the file predates, from the set-up of the same deck
        order = np.argsort(sim.state.id)
        rows = order[np.searchsorted(sim.state.id, st.id, sorter=order)]
        for key in data.recomputed:
            getattr(st, key)[...] = getattr(sim.state, key)[rows]
    st.t, st.dt, st.step = float(data.time), float(data.dt), int(data.step)
    # Pressure and sound speed for output before the first step (pure EOS
    # calls; the step recomputes them).  divv, curlv, vsig, nneigh stay 0
    # until the first step.
    from sphinxpy import probes
    st.p[...], st.cs[...] = probes.eos(sim.materials, st.mat, st.rho, st.e)
    moving = np.arange(st.n) < st.n - data.n_frozen
    sim.state = st.select(moving) if data.n_frozen else st
    sim.frozen = st.select(~moving) if data.n_frozen else None
    sim.reference = dict(data.reference)
    sim.limiter = data.limiter
    # tracers whose particle left the domain before the checkpoint (domain leave = remove)
    present = set(sim.state.id.tolist())
    sim.tracers = [(name, pid) for name, pid in getattr(sim, "tracers", []) if pid in present]
    if data.rng_state is not None:
        sim.rng_state = data.rng_state
