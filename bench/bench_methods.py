"""Cost and error of the anti-tensile-instability methods, side by side with standard SPH.

For each method (standard SPH; SPH with Monaghan's artificial stress, epsilon 0.3, n 4;
the stress-difference method with renormalised gradients; SPH and the stress-difference
method with conservative smoothing, alpha 0.1; MLS with the linear and the quadratic
basis) this prints one row of a markdown table:

* cost per step relative to standard SPH, on the 1D Al-Al flyer plate at 390 m/s
  (decks/flyer_plate.deck, 550 particles, h = 1.5 dx) -- one thread, CPU time;
* the same on a 3D block with strength (20^3 = 8000 jittered particles, h = 1.3 dx,
  continuity density, 20 steps), where the pair loops dominate -- one thread, CPU time;
* the error of that run's shock state: particle velocity against 195 m/s and axial
  stress against P_H(rho) + 2/3 Y0 on the Us = c0 + s Up Hugoniot;
* the Swegle growth (decks/swegle.deck): largest displacement of the middle 1 cm over
  40 oscillation periods, in units of its largest value in the first 5 periods (A0);
* the tension flyer plate at h = dx (decks/flyer_plate_tension.deck): largest and
  smallest spacing of neighbouring target particles at 2.5 us, in dx.

Usage: python bench/bench_methods.py > docs/methods.md.tail  (see docs/methods.md)
       python bench/bench_methods.py --speed   (MLS cost, memory and threads; docs/benchmarks.md)

--speed prints, on bench/problems.py's 6061-T6 solid block without artificial stress (one
thread, CPU time, rounds of the methods alternated and the best of each kept):
* linear and quadratic MLS / SPH per step, with the cubic at h = 1.5 dx and with the quintic
  at its default h = 1.1 dx;
* the same on bench/problems.py's 2D rings (PySPH's solid_mech.rings at dx = 0.5 mm, h = 1.5
  dx, ~17,600 particles, artificial stress in every method);
* MLS's cost per particle-step at two sizes (linear growth);
* 2 threads / 1 thread in wall-clock time (the machine's load printed with it);
* peak resident memory per particle while stepping the block with artificial stress (a
  subprocess, its peak reset after the set-up), with the state arrays and the neighbour list's
  entries per particle (sphinxpy.cli.commands.list_candidates).
"""

from __future__ import annotations

import os
import sys
import time
import warnings
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE)] + [str(HERE.parent / "tests" / d) for d in ("", "physics", "validation")]  # the validation helpers measure the same

import numpy as np  # noqa: E402

import problems as P  # noqa: E402

from sphinxpy import core  # noqa: E402
from sphinxpy.deck import parse_deck_text  # noqa: E402
from sphinxpy.run import Simulation  # noqa: E402
from test_flyer_plate import C0, RHO0, S, UP, Y0  # noqa: E402
from test_flyer_tension import target_spacing  # noqa: E402
from test_swegle import run_swegle_text  # noqa: E402

DECKS = HERE.parent / "decks"
METHODS = {
    "standard SPH": ("sph", ""),
    "SPH + artificial stress (0.3, 4)": ("sph", "artificial_stress epsilon = 0.3 n = 4\n"),
    "stress difference (renormalised)": ("stress-difference", ""),
    "SPH + conservative smoothing (0.1)": ("sph", "conservative_smoothing alpha = 0.1\n"),
    "stress difference + conservative smoothing (0.1)": ("stress-difference",
                                                         "conservative_smoothing alpha = 0.1\n"),
    "MLS, linear basis": ("mls", ""),
    "MLS, quadratic basis": ("mls  order = 2", ""),
}


def variant(deck: str, method: str, extra: str) -> str:
    return (DECKS / deck).read_text().replace("method   sph\n", "") + f"\nmethod {method}\n" + extra


def flyer(method: str, extra: str):
    """CPU seconds per step, up error and axial-stress error of the flyer plate."""
    text = variant("flyer_plate.deck", method, extra)
    sim = Simulation(parse_deck_text(text, filename="flyer_plate.deck"))
    sim.start()
    t0 = time.process_time()
    sim.advance_to(0.4)
    cost = (time.process_time() - t0) / sim.state.step
    x = sim.state.x[:, 0]
    sel = (x > -0.06) & (x < 0.12)
    up = sim.state.v[sel, 0].mean()
    rho = sim.state.rho[sel].mean()
    sigma = (sim.state.p[sel] - sim.state.s[sel, 0]).mean()
    eta = 1 - RHO0 / rho
    expect = RHO0 * C0 ** 2 * eta / (1 - S * eta) ** 2 + 2 * Y0 / 3
    return cost, abs(up / UP - 1), abs(sigma / expect - 1)


def cost_3d(method: str, extra: str, steps: int = 20) -> float:
    """CPU seconds per step of a 3D jittered block with EPP strength (8000 particles)."""
    from test_core import random_state
    from sphinxpy.materials import MaterialTable
    name, *rest = method.split()
    order = int(rest[-1]) if rest else 1
    mats = MaterialTable(["m"], [{"gamma": 1.4, "shear": 0.3, "yield": 0.01}],
                         eos=["ideal-gas"], strength=["epp"])
    st = random_state(3, n=8000, with_stress=True, seed=4)
    st.v *= 0.01
    eps = 0.3 if "artificial_stress" in extra else 0.0
    alpha = 0.1 if "conservative_smoothing" in extra else 0.0
    ctl = core.Controls(ndim=3, method=name, mls_order=order, density="continuity",
                        art_epsilon=eps, smoothing_alpha=alpha)
    core.derivatives(st, ctl, mats)
    t0 = time.process_time()
    core.advance(st, ctl, mats, 1e30, steps)
    return (time.process_time() - t0) / steps


def block(side: int, method: str, kernel: str, h_over_dx: float, art: bool = False):
    """bench/problems.py's solid block with the given kernel and h/dx (and artificial stress)."""
    deck = P.solid_block(side, method=method, art=art)
    deck = deck.replace("kernel = cubic", f"kernel = {kernel}")
    return P, P.start(deck.replace("h_over_dx = 1.5", f"h_over_dx = {h_over_dx}"), "block.deck")


def step_cost(side, method, kernel, h_over_dx, steps=10, threads=1):
    """(CPU, wall) seconds per step of the block after one warm-up step; mean neighbours."""
    P, sim = block(side, method, kernel, h_over_dx)
    P.time_steps(sim, 1, threads)
    r = P.time_steps(sim, steps, threads)
    return r["cpu"] / r["steps"], r["wall"] / r["steps"], float(sim.state.nneigh.mean())


def rings_step_cost(method, steps=10):
    """CPU seconds per step of bench/problems.py's 2D rings after one warm-up step; neighbours."""
    with warnings.catch_warnings():       # the rubber's yield above its shear modulus (PySPH's)
        warnings.simplefilter("ignore")
        sim = P.start(P.rings(0.05) + f"method {method}\n", "rings.deck")
    P.time_steps(sim, 1, 1)
    r = P.time_steps(sim, steps, 1)
    return r["cpu"] / r["steps"], float(sim.state.nneigh.mean())


def ratio_row(label: str, cost, rounds: int) -> None:
    """One row of the --speed table: the best of `rounds` alternating rounds of cost(method)."""
    best = {}
    for _ in range(rounds):
        for method in ("sph", "mls", "mls  order = 2"):
            cpu, nn = cost(method)
            best[method] = min(best.get(method, np.inf), cpu)
    sph, lin, quad = (1e3 * best[k] for k in ("sph", "mls", "mls  order = 2"))
    print(f"| {label} | {nn:.1f} | {sph:.1f} | {lin:.1f} | {lin / sph:.2f} | {quad:.1f} | "
          f"{quad / sph:.2f} |")
    sys.stdout.flush()


def speed(rounds: int = 3):
    """MLS cost against SPH, its growth with n, 2 threads, and memory per particle."""
    print(f"load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; one thread, CPU time, "
          f"best of {rounds} alternating rounds")
    print("| problem, kernel, h/dx | neighbours (mean) | SPH ms/step | linear MLS | / SPH "
          "| quadratic MLS | / SPH |"
          "\n| --- | --- | --- | --- | --- | --- | --- |")
    for kernel, hx in (("cubic", 1.5), ("quintic", 1.1)):
        ratio_row(f"3D block 30^3, {kernel}, {hx}",
                  lambda method, k=kernel, x=hx: step_cost(30, method, k, x)[::2], rounds)
    ratio_row("2D rings, cubic, 1.5", rings_step_cost, rounds)
    small, large = (min(step_cost(side, "mls", "cubic", 1.5, steps=5)[0] for _ in range(2))
                    / side**3 for side in (20, 40))
    print(f"linear MLS, cubic: {1e6 * small:.2f} us per particle-step at 20^3, "
          f"{1e6 * large:.2f} at 40^3 (ratio {large / small:.2f})")
    if core.threads() >= 2 or os.cpu_count() >= 2:
        wall = {1: np.inf, 2: np.inf}
        for _ in range(rounds):
            for t in (1, 2):
                wall[t] = min(wall[t], step_cost(30, "mls", "cubic", 1.5, steps=5, threads=t)[1])
        print(f"linear MLS, cubic, 30^3: 2 threads / 1 thread {wall[1] / wall[2]:.2f} in wall "
              f"time (load {os.getloadavg()[0]:.1f})")
        core.set_threads(1)
    for method in ("sph", "mls"):
        for kernel, hx in (("cubic", 1.5), ("quintic", 1.1)):
            setup = (f"from bench_methods import block\n"
                     f"_, sim = block(50, {method!r}, {kernel!r}, {hx}, art=True)")
            n, peak, state, _, entries = P.peak_memory(
                setup, env=dict(os.environ, OMP_NUM_THREADS="1"))
            print(f"memory, {method}, {kernel} at {hx} dx, artificial stress, n = {n}: peak "
                  f"{peak / n:.0f} B per particle while stepping; state {state / n:.0f} B; "
                  f"list ~{entries:.0f} entries ({4 * entries:.0f} B)")
            sys.stdout.flush()


def main():
    core.set_threads(1)
    if "--speed" in sys.argv[1:]:
        speed()
        return
    rows = []
    for name, (method, extra) in METHODS.items():
        cost, e_up, e_sig = flyer(method, extra)
        cost3 = cost_3d(method, extra)
        periods, amp, _ = run_swegle_text(variant("swegle.deck", method, extra))
        growth = amp.max() / amp[periods <= 5].max()          # in units of A0, as the test
        big, small = target_spacing(1.0, method=method, extra=extra)
        rows.append((name, cost, cost3, e_up, e_sig, growth, big, small))
    base, base3 = rows[0][1], rows[0][2]
    print("| method | cost per step / SPH, 1D flyer | same, 3D block | flyer up error "
          "| flyer sigma_xx error | Swegle max amplitude / A0 (40 periods) "
          "| tension flyer spacing, h = dx |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, cost, cost3, e_up, e_sig, growth, big, small in rows:
        print(f"| {name} | {cost / base:.2f} | {cost3 / base3:.2f} | {100 * e_up:.2f}% "
              f"| {100 * e_sig:.2f}% | {growth:.3g} | {small:.2f} .. {big:.2f} dx |")


if __name__ == "__main__":
    main()
