"""History output: time series of the global diagnostics and of tracer particles.

``history.csv`` holds one line every ``output history_every``: time [us], step, time step
[us] and what limited it, the particle count, the wall-clock time since the run (or this
restart of it) began [s], mass [g], momentum [g cm/us], kinetic, internal, package (e.g.
the gravitational potential energy that a package declares as ``extra_energy``) and total
energy [g cm^2/us^2], the relative drift of the total energy since t = 0 (the energy of
removed and frozen particles counted in), the watchdog's latest warning (empty while the run
is well; sphinxpy/run/watchdog.py; a failed run's last row: ``stopped:`` and its diagnostic), the mass [g] and energy [g cm^2/us^2] removed so far with
particles that left the domain (deck ``domain leave = remove``) and the same of the particles
frozen where they left it (``leave = freeze``), then the kinetic
and internal energy of each material [g cm^2/us^2] (``kinetic_<label>``,
``internal_<label>``).

``tracers.csv`` holds, every ``output tracer_every``, the position [cm], velocity [cm/us],
density [g/cm^3], pressure [Mbar] and specific energy [cm^2/us^2] of each deck ``tracer``:
the particle nearest to the tracer's position at t = 0, followed by its id (so a tracer
stays with its particle whatever the order of the arrays), as an experiment's gauge or
free-surface velocimeter would.  With strength it adds the total stress
sigma = -p I + S [Mbar] (Voigt order, tension positive) and the equivalent plastic strain,
and the temperature [K] when a material has a thermal strength model.

Both are in the internal cm-g-us units whatever the deck's ``units``, and labelled: the
run folder's ``units.csv`` (:func:`write_units`) gives the unit of every column of both.

Rows at times between two steps are interpolated linearly in time between the states
before and after the step (:mod:`sphinxpy.run.records`), so fine records do not shorten
the time step.
"""

from __future__ import annotations

import contextlib
import csv
import io
from pathlib import Path

import numpy as np

__all__ = ["diagnostics", "find_tracers", "CsvSeries", "HISTORY_COLUMNS", "history_columns",
           "history_values", "history_row", "tracer_columns", "tracer_values", "tracer_rows",
           "column_unit", "write_units", "UNITS_FILE"]

HISTORY_COLUMNS = ("t", "step", "dt", "limiter", "particles", "wall", "mass", "px", "py", "pz",
                   "kinetic", "internal", "package", "total", "energy_drift", "watchdog",
                   "removed_mass", "removed_energy", "frozen_mass", "frozen_energy")
_SUMS = ("mass", "px", "py", "pz", "kinetic", "internal", "package", "total")
_REMOVED = ("removed_mass", "removed_energy", "frozen_mass", "frozen_energy")
_TRACER_BASE = ("t", "tracer", "id", "x", "y", "z", "vx", "vy", "vz", "rho", "p", "e")
_STRESS = tuple(f"sigma_{c}" for c in ("xx", "yy", "zz", "xy", "yz", "xz"))
UNITS_FILE = "units.csv"
_ENERGY = "g cm^2/us^2"
#: Unit of each column of history.csv and tracers.csv ("1": a pure number, "": text).
_UNITS = {"t": "us", "step": "1", "dt": "us", "limiter": "", "particles": "1", "wall": "s",
          "mass": "g", "px": "g cm/us", "py": "g cm/us", "pz": "g cm/us", "kinetic": _ENERGY,
          "internal": _ENERGY, "package": _ENERGY, "total": _ENERGY, "energy_drift": "1",
          "watchdog": "",
          "tracer": "", "id": "1", "x": "cm", "y": "cm", "z": "cm", "vx": "cm/us",
          "vy": "cm/us", "vz": "cm/us", "rho": "g/cm^3", "p": "Mbar", "e": "cm^2/us^2",
          "eps_p": "1", "temperature": "K", "removed_mass": "g", "removed_energy": _ENERGY,
          "frozen_mass": "g", "frozen_energy": _ENERGY,
          } | {name: "Mbar" for name in _STRESS}


def diagnostics(st, controls=None) -> dict[str, float]:
    """Global conserved quantities: mass [g], momentum [g cm/us], energies [g cm^2/us^2].

    ``package`` is the sum of the active packages' ``extra_energy`` (given the run's
    controls; 0 without controls), part of the total.
    """
    mom = st.m @ st.v
    kinetic = 0.5 * float(st.m @ np.einsum("ij,ij->i", st.v, st.v))
    internal = float(st.m @ st.e)
    package = 0.0
    if controls is not None:
        package = sum(p.extra_energy(st, controls) for p in st.layout.packages
                      if p.extra_energy is not None and st.layout.is_active(p))
    return {"mass": float(st.m.sum()), "px": float(mom[0]), "py": float(mom[1]),
            "pz": float(mom[2]), "kinetic": kinetic, "internal": internal,
            "package": float(package), "total": kinetic + internal + package}


def history_columns(materials) -> tuple[str, ...]:
    """The columns of history.csv for a run's materials."""
    return HISTORY_COLUMNS + tuple(f"{kind}_{name}" for name in materials.names
                                   for kind in ("kinetic", "internal"))


def history_values(sim) -> dict[str, np.ndarray]:
    """The numbers of a history row at the simulation's current state (interpolable)."""
    st, nmat = sim.state, len(sim.materials)
    d = diagnostics(st, sim.controls)
    speed2 = np.einsum("ij,ij->i", st.v, st.v)
    return {"sums": np.array([d[k] for k in _SUMS]
                             + [sim.left(booked, what) for booked in ("removed", "frozen")
                                for what in ("mass", "energy")]),
            "kinetic": np.bincount(st.mat, 0.5 * st.m * speed2, minlength=nmat),
            "internal": np.bincount(st.mat, st.m * st.e, minlength=nmat)}


def history_row(sim, t: float, values: dict, step: int, wall: float,
                note: str | None = None) -> list:
    """One history.csv line: time t [us], the interpolated ``values`` of
    :func:`history_values`, the step count, the wall-clock time [s] and ``note`` in the
    watchdog column (default: the watchdog's latest warning)."""
    st = sim.state
    sums = dict(zip(_SUMS + _REMOVED, values["sums"]))
    ref = sim.reference["total"]
    kept = sums["total"] + sums["removed_energy"] + sums["frozen_energy"]
    drift = (kept - ref) / abs(ref) if ref else kept
    if note is None:
        note = sim.watchdog.note if getattr(sim, "watchdog", None) is not None else ""
    per_material = [f"{v:.15g}" for pair in zip(values["kinetic"], values["internal"])
                    for v in pair]
    return ([f"{t:.15g}", step, f"{st.dt:.6g}", sim.limiter, st.n, f"{wall:.3f}"]
            + [f"{sums[k]:.15g}" for k in _SUMS] + [f"{drift:.6g}", note]
            + [f"{sums[k]:.15g}" for k in _REMOVED] + per_material)


def find_tracers(deck, st) -> list[tuple[str, int]]:
    """(name, particle id) of each deck tracer: the particle nearest to its position."""
    found = []
    for tracer in deck.blocks("tracer"):
        where = np.zeros(3)
        where[:deck.ndim] = tracer["position"]
        nearest = int(np.argmin(np.sum((st.x - where) ** 2, axis=1)))
        found.append((tracer.label, int(st.id[nearest])))
    return found


def _thermal(materials) -> bool:
    from sphinxpy.physics.strength import FAMILY
    return any(FAMILY.by_name[m].thermal for m in materials.models("strength"))


def tracer_columns(st, materials) -> tuple[str, ...]:
    """The columns of tracers.csv for a run (stress and plastic strain with strength,
    temperature with a thermal strength model)."""
    if not st.has("strength"):
        return _TRACER_BASE
    return _TRACER_BASE + _STRESS + ("eps_p",) + (("temperature",) if _thermal(materials)
                                                  else ())


def tracer_values(sim, index: np.ndarray) -> dict[str, np.ndarray]:
    """The values of the tracer particles ``index`` at the current state (interpolable)."""
    st = sim.state
    out = {"x": st.x[index], "v": st.v[index], "rho": st.rho[index], "p": st.p[index],
           "e": st.e[index]}
    if st.has("strength"):
        sigma = st.s[index].copy()
        sigma[:, :3] -= st.p[index, None]
        out["sigma"], out["eps_p"] = sigma, st.eps_p[index]
        if _thermal(sim.materials):
            from sphinxpy.physics.strength import temperature
            out["temperature"] = temperature(sim.materials, st.mat[index], st.e[index])
    return out


def tracer_rows(tracers, t: float, values: dict) -> list[list]:
    """tracers.csv lines of every tracer at time t [us] from :func:`tracer_values`."""
    rows = []
    for k, (name, pid) in enumerate(tracers):
        row = [f"{t:.15g}", name, pid] + [f"{v:.12g}" for v in values["x"][k]]
        row += [f"{v:.12g}" for v in values["v"][k]]
        row += [f"{values[key][k]:.12g}" for key in ("rho", "p", "e")]
        if "sigma" in values:
            row += [f"{v:.12g}" for v in values["sigma"][k]] + [f"{values['eps_p'][k]:.12g}"]
        if "temperature" in values:
            row.append(f"{values['temperature'][k]:.12g}")
        rows.append(row)
    return rows


def column_unit(name: str) -> str:
    """The unit of a history.csv or tracers.csv column (``kinetic_<material>``: energy)."""
    kind = name.split("_", 1)[0]
    return _UNITS[name] if name in _UNITS else _UNITS[kind]


def write_units(path: Path, tables: dict) -> None:
    """Write ``units.csv``: ``file,column,unit`` for every column of ``tables``
    (file name -> its columns)."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(("file", "column", "unit"))
        out.writerows((file, name, column_unit(name)) for file, columns in tables.items()
                      for name in columns)


class CsvSeries:
    """A CSV time series (first column t), flushed after every write.

    With ``after`` (a restart time) the complete lines of an existing file up to that
    time are kept and the series continues (a last line cut short by a write that failed,
    e.g. on a full disk, is dropped); otherwise it starts anew.
    """

    def __init__(self, path: Path, columns, after: float | None = None):
        kept = []
        if after is not None and path.exists():
            text = path.read_text(encoding="utf-8", errors="replace")
            rows = list(csv.reader(io.StringIO(text[:text.rfind("\n") + 1])))[1:]
            kept = [r for r in rows if len(r) == len(columns) and float(r[0]) <= after]
        self.path = path
        self._file = open(path, "w", newline="")
        self._csv = csv.writer(self._file)
        self._csv.writerow(columns)
        self._csv.writerows(kept)

    def write(self, rows) -> None:
        self._csv.writerows(rows)
        self._file.flush()

    def close(self) -> None:
        """Close the file; every row was flushed when written, so a close that fails
        (its buffer holding only the rows whose write already failed) is not reported
        again."""
        with contextlib.suppress(OSError):
            self._file.close()
