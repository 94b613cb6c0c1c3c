"""Convergence studies: a deck with a known answer run at several resolutions, methods and
kernels, its errors against wall time, and the observed orders of convergence.

A resolution is a number of particles per centimetre, 1/dx: the deck's ``resolution dx`` and
every body's own ``dx`` are scaled by the same factor, so that a deck's bodies keep their
spacing ratios (equal-mass shock tubes stay equal-mass).  A variant may also change the
method (``method <name>``), the kernel (``hydro kernel``) and h/dx.  Each run is the deck's
own run to its stop time (as the known answer runs it: some sample a history or kick a
particle), without output files; its wall time and its CPU time (the process's, which a shared
machine's load does not inflate) are measured from the first derivatives to the stop time.
The observed order between two resolutions r1 < r2 is log(e1/e2) / log(r2/r1) of the primary
error (the first of the known answer's errors).
"""

from __future__ import annotations

import csv
import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphinxpy.analysis.known_answers import known_answer
from sphinxpy.deck import parse_deck_text
from sphinxpy.deck.validated import Deck, Statement
from sphinxpy.errors import SetupError
from sphinxpy.kernels import constants

__all__ = ["Measurement", "TORO", "toro_deck", "variant_deck", "measure", "study",
           "observed_orders", "table", "write_csv", "plot"]

#: Toro's shock tubes 1-5 (Toro 2009, Riemann Solvers and Numerical Methods for Fluid
#: Dynamics, 3rd ed., table 4.1; gamma = 1.4, contact at x = 0): left and right (rho [g/cm^3],
#: u [cm/us], p [Mbar]), stop time [us], and the tube's ends [cm], far enough that their
#: rarefactions stay out of the compared window (RiemannAnswer checks it).
TORO = {
    1: ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 0.25, (-1.0, 1.0)),
    2: ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.15, (-1.0, 1.0)),
    3: ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 0.012, (-2.0, 1.0)),
    4: ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 0.035, (-1.0, 2.0)),
    5: ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 0.035, (-2.0, 1.0)),
}


def toro_deck(test: int, resolution: float) -> Deck:
    """Toro's test (1-5) at ``resolution`` particles per cm of the left state, equal-mass
    particles (the right body's spacing scaled by the density ratio), the default settings."""
    (rl, ul, pl), (rr, ur, pr), stop, (a, b) = TORO[test]
    dx = 1.0 / resolution
    return parse_deck_text(f"""title Toro test {test}
geometry 1d
time stop = {stop}
resolution dx = {dx!r}
material gas  eos = ideal-gas  gamma = 1.4
body box  material = gas  lower = {a}  upper = 0  density = {rl}  pressure = {pl}  &
    velocity = {ul}
body box  material = gas  lower = 0  upper = {b}  density = {rr}  pressure = {pr}  &
    velocity = {ur}  dx = {dx * rl / rr!r}
""", filename=f"toro{test}.deck")


@dataclass(frozen=True)
class Measurement:
    """One run of a study: its settings, size, cost and errors."""

    resolution: float          # particles per cm of the deck's resolution dx [1/cm]
    method: str
    kernel: str
    h_over_dx: float
    particles: int
    steps: int
    wall: float                # wall time of the run [s]
    cpu: float                 # CPU time of the process during the run [s]
    errors: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        return f"{self.method}, {self.kernel}, h/dx {self.h_over_dx:g}"


def variant_deck(deck, resolution=None, method=None, kernel=None, h_over_dx=None,
                 density=None) -> Deck:
    """The deck with its spacings scaled to ``resolution`` [1/cm] and (given) another method,
    kernel, h/dx or density mode; validated as any deck."""
    dx = deck.section("resolution")["dx"]
    factor = 1.0 if resolution is None else 1.0 / (resolution * dx)
    statements = []
    for s in deck.statements:
        values = dict(s.values)
        if s.section == "resolution":
            values["dx"] = dx * factor
            if h_over_dx is not None:
                values["h_over_dx"] = float(h_over_dx)
        elif s.section == "body" and values.get("dx") is not None:
            values["dx"] = values["dx"] * factor
        elif s.section == "hydro":
            values["kernel"] = kernel or values["kernel"]
            values["density"] = density or values["density"]
        elif s.section == "method" and method is not None:
            values["name"] = method
            values["order"] = values["order"] if method == "mls" else None
            statements.append(Statement(s.section, method, values, s.file, s.line, s.sites))
            continue
        statements.append(Statement(s.section, s.label, values, s.file, s.line, s.sites))
    return parse_deck_text(Deck(deck.path, deck.ndim, statements).text, filename=deck.path)


def measure(deck, answer=None) -> Measurement:
    """Run a deck to its stop time and measure it against its known answer."""
    from sphinxpy.run import Simulation
    sim = Simulation(deck)
    answer = answer or known_answer(deck, sim.materials)
    wall, cpu = wallclock.perf_counter(), wallclock.process_time()
    record = answer.run(sim, deck.section("time")["stop"])
    wall, cpu = wallclock.perf_counter() - wall, wallclock.process_time() - cpu
    hydro, res = deck.section("hydro"), deck.section("resolution")
    support = constants(hydro["kernel"], deck.ndim).support
    return Measurement(1.0 / res["dx"], deck.section("method").label, hydro["kernel"],
                       res["h_over_dx"], sim.state.n, sim.state.step, wall, cpu,
                       answer.errors(sim, support, record))


def study(deck, resolutions, methods=(None,), kernels=(None,), h_over_dx=None, report=None):
    """Measurements of every (method, kernel) at every resolution [1/cm], coarsest first.

    ``report(measurement)`` is called after each run (progress).
    """
    if len(resolutions) < 1 or min(resolutions) <= 0:
        raise SetupError(f"resolutions must be positive particles per cm, got {resolutions}")
    out = []
    for method in methods:
        for kernel in kernels:
            for r in sorted(resolutions):
                m = measure(variant_deck(deck, r, method, kernel, h_over_dx))
                out.append(m)
                if report is not None:
                    report(m)
    return out


def observed_orders(measurements, error=None) -> list:
    """(label, r1, r2, order) of the primary (or named) error between successive resolutions
    of each variant; None where an error is zero."""
    rows = []
    by_label = {}
    for m in measurements:
        by_label.setdefault(m.label, []).append(m)
    for label, ms in by_label.items():
        ms = sorted(ms, key=lambda m: m.resolution)
        key = error or next(iter(ms[0].errors))
        for a, b in zip(ms, ms[1:]):
            ea, eb = abs(a.errors[key]), abs(b.errors[key])
            order = (np.log(ea / eb) / np.log(b.resolution / a.resolution)
                     if ea > 0 and eb > 0 else None)
            rows.append((label, a.resolution, b.resolution, order))
    return rows


def table(measurements) -> str:
    """A Markdown table of the measurements with the observed order of the primary error."""
    keys = list(measurements[0].errors)
    head = ("| method | kernel | h/dx | 1/dx [1/cm] | particles | steps | wall [s] | cpu [s] | "
            + " | ".join(keys) + " | order |")
    lines = [head, "|" + " --- |" * (head.count("|") - 1)]
    orders = {(lab, r2): o for lab, _, r2, o in observed_orders(measurements)}
    for m in measurements:
        o = orders.get((m.label, m.resolution))
        lines.append(f"| {m.method} | {m.kernel} | {m.h_over_dx:g} | {m.resolution:g} | "
                     f"{m.particles} | {m.steps} | {m.wall:.3g} | {m.cpu:.3g} | "
                     + " | ".join(f"{m.errors[k]:.3e}" for k in keys)
                     + f" | {'' if o is None else f'{o:.2f}'} |")
    return "\n".join(lines)


def write_csv(measurements, path) -> Path:
    """The measurements as a CSV file (one row per run, one column per error)."""
    path = Path(path)
    keys = list(measurements[0].errors)
    with path.open("w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["method", "kernel", "h_over_dx", "resolution", "particles", "steps",
                      "wall", "cpu"] + keys)
        for m in measurements:
            out.writerow([m.method, m.kernel, m.h_over_dx, m.resolution, m.particles, m.steps,
                          f"{m.wall:.6g}", f"{m.cpu:.6g}"] + [f"{m.errors[k]:.6e}" for k in keys])
    return path


def plot(measurements, path, title="", time="wall") -> Path:
    """Error against time (``wall`` or ``cpu``), one line per variant, each segment labelled
    with its observed order; log-log."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    key = next(iter(measurements[0].errors))
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    orders = {(lab, r2): o for lab, _, r2, o in observed_orders(measurements)}
    by_label = {}
    for m in measurements:
        by_label.setdefault(m.label, []).append(m)
    for label, ms in by_label.items():
        ms = sorted(ms, key=lambda m: m.resolution)
        t = np.array([getattr(m, time) for m in ms])
        e = np.array([abs(m.errors[key]) for m in ms])
        line, = ax.loglog(t, e, "o-", label=label)
        for a, b in zip(ms, ms[1:]):
            o = orders.get((label, b.resolution))
            if o is not None:
                ax.annotate(f"{o:.2f}", (np.sqrt(getattr(a, time) * getattr(b, time)),
                                         np.sqrt(abs(a.errors[key] * b.errors[key]))),
                            color=line.get_color(), fontsize=8, textcoords="offset points",
                            xytext=(4, 4))
    ax.set_xlabel(f"{time} time [s]")
    ax.set_ylabel(key)
    ax.set_title(title or f"{key} against {time} time (labels: observed orders)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
