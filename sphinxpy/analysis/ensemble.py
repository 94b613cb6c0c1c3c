"""An ensemble of flaw realisations: one deck run over several damage seeds, with statistics.

Statistical fracture gives a different outcome for every flaw realisation; one run is a
sample.  :func:`run_ensemble` runs a deck once per seed (``damage.seed`` overridden), in
parallel processes where cores allow (each with its share of the OpenMP threads), keeps no
output files, and measures on the final state of each run (:class:`Realisation`):

* fragments (friends of friends, :func:`sphinxpy.analysis.fragments.find_fragments`, broken
  bonds cut): their number, the masses, the largest one's mass fraction, the dust;
* the damage extent: the mass fractions with D > 0 and with D = 1;
* the spall strength from the pull-back Delta u of the deck's first tracer (a free-surface
  tracer), when the deck has one and its material a Mie-Grueneisen EOS (rho0, c0), read two
  ways: the acoustic estimate rho0 c0 Delta u / 2 (:mod:`sphinxpy.analysis.spall`), and, for
  a 1D flyer set-up, the spall stress whose instantaneous failure gives the same pull-back in
  the exact solution of the impact (:func:`sphinxpy.analysis.spall_reference.
  matched_flyer_reading`, cells of half the deck's dx).  Behind a flyer's step release the
  acoustic estimate reads low (docs/fracture.md, section 15); the exact-solution reading is
  the spall strength of a flyer run, and "n/a" with its reason where it has none.

:func:`summary` gives mean and sample standard deviation of each, :func:`format_table` the
report, :func:`write_csv` and :func:`plot_ensemble` the files.  Units: g, cm, us, Mbar.
"""

from __future__ import annotations

import multiprocessing
import os
import time as wallclock
from dataclasses import dataclass

import numpy as np

__all__ = ["Realisation", "run_realisation", "run_ensemble", "summary", "format_table",
           "write_csv", "plot_ensemble", "MEASURES"]

#: The ensemble's statistics: name -> (description, unit, scale to the unit).
MEASURES = {
    "fragments": ("fragments", "", 1.0),
    "largest": ("largest fragment, mass fraction", "", 1.0),
    "dust": ("dust (D = 1), mass fraction", "", 1.0),
    "damaged": ("damaged (D > 0), mass fraction", "", 1.0),
    "spall_strength": ("spall strength, acoustic rho0 c0 du/2", "GPa", 100.0),
    "spall_matched": ("spall strength through the exact 1D solution", "GPa", 100.0),
}


@dataclass
class Realisation:
    """What one seed's run gave (final state).

    Attributes
    ----------
    seed : int
        The damage seed.
    time : float
        Time of the final state [us].
    particles : int
        Number of particles.
    masses : ndarray
        Fragment masses, decreasing [g].
    total_mass, dust_mass : float
        Mass of all particles and of the dust [g].
    damaged, failed : float
        Mass fractions with D > 0 and with D >= 1.
    spall_strength : float
        rho0 c0 Delta u / 2 of the first tracer [Mbar] (NaN without a usable tracer).
    spall_matched : float
        The pull-back read through the exact 1D solution of the flyer impact [Mbar] (NaN
        without a reading).
    spall_note : str
        Why there is no exact-solution reading ("" when there is one).
    wall : float
        Wall time of the run [s].
    """

    seed: int
    time: float
    particles: int
    masses: np.ndarray
    total_mass: float
    dust_mass: float
    damaged: float
    failed: float
    spall_strength: float
    spall_matched: float
    spall_note: str
    wall: float

    def measure(self, name: str) -> float:
        """The value of statistic ``name`` of :data:`MEASURES`."""
        return {"fragments": float(self.masses.size),
                "largest": float(self.masses[0] / self.total_mass) if self.masses.size else 0.0,
                "dust": self.dust_mass / self.total_mass, "damaged": self.damaged,
                "spall_strength": self.spall_strength,
                "spall_matched": self.spall_matched}[name]


def _tracer_material(sim):
    """(particle index, rho0, c0) of the deck's first tracer, or None."""
    if not sim.tracers:
        return None
    index = int(np.flatnonzero(sim.state.id == sim.tracers[0][1])[0])
    k = sim.state.mat[index]
    rho0 = sim.materials.constant("eos", "rho0")[k]
    c0 = sim.materials.constant("eos", "c0")[k]
    return (index, rho0, c0) if np.isfinite(rho0) and np.isfinite(c0) else None


def run_realisation(text: str, filename: str, seed: int, link: float = 1.0,
                    damage_threshold: float = 1.0, threads: int | None = None,
                    overrides=()) -> Realisation:
    """Run the deck ``text`` with ``damage.seed = seed`` to its stop time and measure it.

    Parameters
    ----------
    text, filename : str
        The deck and its name (for messages and includes).
    seed : int
        The damage seed.
    link, damage_threshold : float
        Friends-of-friends link length [units of (h_i + h_j)/2] and the damage of dust.
    threads : int, optional
        OpenMP threads of the run (the core's default when None).
    overrides : sequence of str
        Further ``section.key=value`` settings.
    """
    from sphinxpy import core
    from sphinxpy.analysis.fragments import Particles, find_fragments
    from sphinxpy.analysis.spall import pullback
    from sphinxpy.analysis.spall_reference import flyer_of, matched_flyer_reading
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.physics.damage import broken_pairs
    from sphinxpy.run import Simulation

    if threads is not None:
        core.set_threads(threads)
    wall = wallclock.perf_counter()
    deck = parse_deck_text(text, filename=filename, base_dir=os.path.dirname(filename) or ".",
                           overrides=list(overrides) + [f"damage.seed={int(seed)}"])
    sim = Simulation(deck)
    sim.start()
    st, stop = sim.state, deck.section("time")["stop"]
    tracer = _tracer_material(sim)
    strength, matched, note = np.nan, np.nan, "no free-surface tracer"
    if tracer is None:
        sim.advance_to(stop)
    else:
        every = deck.section("output")["tracer_every"] or stop / 1000.0
        times = np.append(np.arange(every, stop, every), stop)
        velocity = np.empty(times.size)
        for k, t in enumerate(times):
            sim.advance_to(t)
            velocity[k] = st.v[tracer[0], 0]
        top, low, _ = pullback(times, velocity)
        strength = 0.5 * tracer[1] * tracer[2] * (top - low)
        setup = flyer_of(deck)
        if isinstance(setup, str):
            note = setup
        else:
            dx = 0.5 * deck.section("resolution")["dx"]
            matched, note = matched_flyer_reading(setup, sim.materials, times, top - low, dx)
    damage = st.dcbrt ** 3 if st.has("damage") else np.zeros(st.n)
    broken = broken_pairs(st.id, st.bonds_start, st.bonds) if st.has("damage") else None
    names = list(sim.materials.names)
    frags = find_fragments(Particles(st.x, st.v, st.m, st.h, st.mat, damage, st.id, st.t,
                                     deck.ndim, names), link, damage_threshold, broken)
    total = float(st.m.sum())
    return Realisation(int(seed), float(st.t), st.n, frags.fragments.mass.copy(), total,
                       float(frags.dust.mass[0]), float(st.m[damage > 0].sum() / total),
                       float(st.m[damage >= 1].sum() / total), float(strength),
                       float(matched), note, wallclock.perf_counter() - wall)


def _run_one(args):
    return run_realisation(*args)


def run_ensemble(text: str, filename: str, seeds, processes: int | None = None,
                 link: float = 1.0, damage_threshold: float = 1.0, overrides=()):
    """The deck over every seed; list of :class:`Realisation` in the order of ``seeds``.

    Parameters
    ----------
    text, filename : str
        The deck and its name.
    seeds : sequence of int
        The damage seeds.
    processes : int, optional
        Parallel runs (default: as many as cores, at most one per seed); the cores are
        shared out as OpenMP threads.
    link, damage_threshold, overrides
        As :func:`run_realisation`.
    """
    seeds = [int(s) for s in seeds]
    cores = os.cpu_count() or 1
    processes = max(1, min(processes or cores, len(seeds)))
    threads = max(1, cores // processes)
    jobs = [(text, filename, s, link, damage_threshold, threads, tuple(overrides))
            for s in seeds]
    if processes == 1:
        return [_run_one(job) for job in jobs]
    # spawn: a forked child would inherit the parent's OpenMP runtime in an unusable state
    with multiprocessing.get_context("spawn").Pool(processes) as pool:
        return pool.map(_run_one, jobs)


def summary(realisations) -> dict:
    """name -> (mean, sample standard deviation, runs) of every :data:`MEASURES` statistic
    (NaN-valued runs left out; std 0 for one run)."""
    out = {}
    for name in MEASURES:
        values = np.array([r.measure(name) for r in realisations])
        values = values[np.isfinite(values)]
        if values.size == 0:
            out[name] = (np.nan, np.nan, 0)
        else:
            std = float(values.std(ddof=1)) if values.size > 1 else 0.0
            out[name] = (float(values.mean()), std, int(values.size))
    return out


def format_table(realisations, source: str = "") -> str:
    """The report of ``sphinxpy ensemble``: one line per seed, then mean and scatter; the
    exact-solution spall strength is shown beside the acoustic one, as "n/a" with the
    reason where there is none."""
    names = [n for n in MEASURES if np.isfinite([r.measure(n) for r in realisations]).any()]
    if "spall_strength" in names and "spall_matched" not in names:
        names.append("spall_matched")

    def unit(n):
        return f" [{MEASURES[n][1]}]" if MEASURES[n][1] else ""

    def cell(value, n):
        return f"{value * MEASURES[n][2]:>18.5g}" if np.isfinite(value) else f"{'n/a':>18}"

    head = f"{'seed':>6} " + " ".join(f"{n + unit(n):>18}" for n in names) + f" {'wall [s]':>9}"
    lines = [f"ensemble of {len(realisations)} flaw realisations of {source}, final state at "
             f"t = {realisations[0].time:.6g} us, {realisations[0].particles} particles", "",
             head]
    for r in realisations:
        lines.append(f"{r.seed:>6} " + " ".join(cell(r.measure(n), n) for n in names)
                     + f" {r.wall:>9.1f}")
    stats = summary(realisations)
    for k, label in ((0, "mean"), (1, "std")):
        lines.append(f"{label:>6} " + " ".join(cell(stats[n][k], n) for n in names))
    lines += ["", "std: sample standard deviation over the seeds; fragments are counted with "
              "links of 1 (h_i + h_j)/2 between particles of D < 1 (sphinxpy fragments)"]
    if "spall_strength" in names:
        lines += ["spall_strength: the acoustic estimate rho0 c0 du/2 of the first tracer's "
                  "pull-back du (reads low behind a flyer's step release: docs/fracture.md, "
                  "section 15)",
                  "spall_matched: the spall stress whose instantaneous failure gives the same "
                  "pull-back in the exact 1D solution of the flyer impact (the spall strength of "
                  "a flyer run)"]
        notes = sorted({r.spall_note for r in realisations if not np.isfinite(r.spall_matched)})
        lines += [f"spall_matched n/a: {note}" for note in notes]
    return "\n".join(lines)


def write_csv(path, realisations) -> None:
    """One row per seed (and mean, std) of every statistic, units in the column names."""
    import csv
    stats = summary(realisations)
    cols = [n + (f"_{MEASURES[n][1]}" if MEASURES[n][1] else "") for n in MEASURES]
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["seed"] + cols + ["wall_s"])
        for r in realisations:
            writer.writerow([r.seed] + [repr(r.measure(n) * MEASURES[n][2]) for n in MEASURES]
                            + [f"{r.wall:.3f}"])
        for k, label in ((0, "mean"), (1, "std")):
            writer.writerow([label] + [repr(stats[n][k] * MEASURES[n][2]) for n in MEASURES]
                            + [""])


def plot_ensemble(png, realisations, source: str = "") -> None:
    """PNG: the cumulative fragment-mass distribution of every seed, and the fragment count
    and largest fragment per seed with their mean +- std."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from sphinxpy.analysis.fragments import cumulative_mass_distribution
    fig = Figure(figsize=(11.0, 4.5), dpi=110)
    FigureCanvasAgg(fig)
    left, right = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for r in realisations:
        if r.masses.size:
            m, count = cumulative_mass_distribution(r.masses / r.total_mass)
            left.step(m[::-1], count[::-1], where="pre", alpha=0.6, label=f"seed {r.seed}")
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("fragment mass / total mass")
    left.set_ylabel("fragments of at least that mass")
    left.grid(True, which="both", alpha=0.3)
    if len(realisations) <= 12:
        left.legend(fontsize=7)
    stats = summary(realisations)
    seeds = [r.seed for r in realisations]
    x = np.arange(len(seeds))
    right.bar(x, [r.measure("fragments") for r in realisations], color="tab:blue", alpha=0.7,
              label="fragments")
    mean, std, _ = stats["fragments"]
    right.axhline(mean, color="tab:blue")
    right.axhspan(mean - std, mean + std, color="tab:blue", alpha=0.15)
    right.set_xticks(x, [str(s) for s in seeds], fontsize=7)
    right.set_xlabel("seed")
    right.set_ylabel("fragments (mean +- std shaded)")
    twin = right.twinx()
    twin.plot(x, [r.measure("largest") for r in realisations], "o", color="tab:red")
    twin.set_ylabel("largest fragment, mass fraction", color="tab:red")
    fig.suptitle(f"{source}: {len(realisations)} flaw realisations, fragments "
                 f"{mean:.3g} +- {std:.2g}", fontsize=10)
    fig.savefig(png)
