"""Every speed figure of issue 13 in one run: PySPH ratios, ns per pair, MLS cost, threads,
scaling, memory, and the paper's 3D oblique impact.

Printed, with the machine, the build and the thread count first:

1. sphinxpy / PySPH per particle-step on PySPH's `cube` and on its `solid_mech.rings`,
   `solid_mech.impact` and `solid_mech.impact3d` examples (same particle counts, spacing
   and h/dx; bench/problems.py), one thread each, both timed in this run in CPU time
   (PySPH in a subprocess of the environment given with --pysph: 1 + N steps less 1 step,
   so that its set-up and code generation cancel).  PySPH's integrator evaluates the
   derivatives twice per step, sphinxpy's leapfrog once: the ratio is per step, as the
   issue asks.
2. Pair cost on one core [ns per neighbour pair and step]: CPU time / (n x mean neighbours
   inside the support x steps), for hydrodynamics (the WCSPH cube; a 3D ideal-gas box whose
   free surfaces expand) and a solid (6061-T6 block: Grueneisen + EPP + artificial stress).
3. Linear MLS / SPH cost per step (the solid block without artificial stress).
4. 2 threads / 1 thread on every benchmark: wall-clock rates, rounds of 1 and 2 threads
   alternated, the best of each (the machine is shared; CPU time cannot show a speed-up).
5. Cost per particle-step at ~1M particles against ~100k (the WCSPH cube at rest, and the
   3D gas box, which rebuilds its list most steps; one thread).
6. Memory per particle of a 3D solid with its neighbour list: the peak resident memory of a
   subprocess while it steps the solid block (its peak reset after the set-up), less its
   resident memory before the set-up, per particle: state, neighbour list and all the
   core's scratch; and the state arrays, the neighbour list and the rest (scratch) apart,
   stepping on the kept list and in a step that rebuilds it.
7. The paper's oblique impact (~113,000 particles; bench/problems.py): steps timed on all
   threads and the time to 20 us projected from the mean step, or (--full) run to 20 us.

Usage: python bench/bench_performance.py [--pysph /path/to/venv/bin/pysph] [--quick]
       [--full] [--only SECTION ...]
(PySPH is not a dependency of sphinxpy: install it in its own environment.)
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # as the command line does

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import problems as P  # noqa: E402
from bench_hydro import GAS, box_state  # noqa: E402
from bench_pysph import WATER  # noqa: E402
from sphinxpy import core  # noqa: E402

SECTIONS = ("pysph", "pairs", "mls", "threads", "scaling", "memory", "oblique")


def machine() -> str:
    """CPU model, cores, load and the core's build."""
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    rev = subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip() or "?"
    flags = core.build_info()
    opt = " ".join(f for f in flags.split() if f.startswith(("-O", "-m", "-f", "-g")))
    return (f"machine: {model}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; "
            f"{platform.python_implementation()} {platform.python_version()}\n"
            f"sphinxpy {rev}; core: {flags.split('|')[0].strip()} {opt}\n"
            f"OpenMP threads available: {core.threads()}")


# ------------------------------------------------------------------ the problems, by name
def cube_sim(side: int):
    """PySPH's cube in sphinxpy (bench_pysph.py): WCSPH water at rest, h = 1.5 dx."""
    st = box_state(side, h_over_dx=1.5, energy=0.0)
    ctl = core.Controls(ndim=3, density="continuity", h_mode="fixed", h_factor=1.5,
                        alpha=0.5, beta=0.0)
    core.derivatives(st, ctl, WATER)
    return _Bare(st, ctl, WATER)


def gas_box_sim(side: int):
    """bench_hydro.py's 3D ideal-gas box (summation density, h = 1.2 dx)."""
    st = box_state(side)
    ctl = core.Controls(ndim=3, h_factor=1.2)
    core.derivatives(st, ctl, GAS)
    return _Bare(st, ctl, GAS)


class _Bare:
    """A state with its controls and materials, stepped like a Simulation's."""

    def __init__(self, state, controls, materials):
        self.state, self.controls, self.materials = state, controls, materials


def make(name: str, quick: bool):
    """A started problem by name."""
    if name == "cube":
        return cube_sim(32 if quick else 48)
    if name == "gas box":
        return gas_box_sim(32 if quick else 48)
    if name == "rings":
        return P.start(P.rings(), "rings.deck")
    if name == "impact":
        return P.start(P.impact_2d(), "impact.deck")
    if name == "impact3d":
        return P.start(P.impact_3d(), "impact3d.deck")
    if name == "solid block":
        return P.start(P.solid_block(30 if quick else 40), "block.deck")
    if name == "oblique impact":
        return P.start(P.oblique_impact(), "oblique.deck")
    raise KeyError(name)


# ------------------------------------------------------------------ 1. PySPH
PYSPH_RUNS = {   # name -> (pysph arguments, steps it makes)
    "cube": (["cube", "--np", "1.1e5"], 5),
    "rings": (["solid_mech.rings"], 100),
    "impact": (["solid_mech.impact"], 100),
    "impact3d": (["solid_mech.impact3d"], 20),
}


def pysph_cpu(pysph: str, args: list, steps: int) -> tuple[int, float]:
    """(particles, CPU seconds) of a PySPH example run for `steps` steps on one thread."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([pysph, "run", *args, "--max-steps", str(steps),
                              "--disable-output"], cwd=tmp, env=env,
                             capture_output=True, text=True, check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    particles = sum(int(k) for k in re.findall(r"(\d+) (?:Projectile|Target) particles", out))
    m = re.search(r"Number of particles: (\d+)", out) or re.search(r"(\d+) particles", out)
    if not particles and m:
        particles = int(m.group(1))
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return particles, cpu


def time_pysph(pysph: str, args: list, steps: int) -> tuple[int, float, int]:
    """(particles, CPU seconds of `steps` steps, steps) of a PySPH example on one thread.

    The CPU time of a run of 1 + steps steps less that of a run of 1 step: PySPH's set-up
    and its code generation (compiled and cached by the first run) cancel, and, unlike its
    "Run took" wall-clock figure, the other processes of a shared machine do not count.
    """
    pysph_cpu(pysph, args, 1)                      # compiles and caches the example
    n, one = pysph_cpu(pysph, args, 1)
    _, more = pysph_cpu(pysph, args, 1 + steps)
    return n, more - one, steps


def section_pysph(pysph: str, quick: bool):
    print("\n## 1. sphinxpy / PySPH per particle-step, one thread each")
    print("| problem | PySPH n | PySPH particle-steps/s | sphinxpy n | sphinxpy particle-steps/s "
          "| ns per pair | ratio |\n| --- | --- | --- | --- | --- | --- | --- |")
    for name, (args, steps) in PYSPH_RUNS.items():
        n_p, t_p, steps_p = time_pysph(pysph, args, steps)
        sim = make(name, quick=False)
        r = P.time_steps(sim, 5 if name == "cube" else 20, 1)
        rate_p, rate_s = n_p * steps_p / t_p, r["n"] * r["steps"] / r["cpu"]
        print(f"| {name} | {n_p} | {rate_p:.3g} | {r['n']} | {rate_s:.3g} "
              f"| {1e9 * r['cpu'] / r['pairs']:.1f} | {rate_s / rate_p:.2f} |")
        sys.stdout.flush()


# ------------------------------------------------------------------ 2. pair cost
def section_pairs(quick: bool):
    print("\n## 2. Pair cost, one core (CPU time per neighbour pair inside the support, per step)")
    print("| problem | n | neighbours | steps | list builds | us per particle-step | ns per pair |"
          "\n| --- | --- | --- | --- | --- | --- | --- |")
    for name, steps in (("cube", 10), ("gas box", 10), ("solid block", 10)):
        sim = make(name, quick)
        r = P.time_steps(sim, steps, 1)
        nn = r["pairs"] / (r["n"] * r["steps"])
        print(f"| {name} | {r['n']} | {nn:.1f} | {r['steps']} | {r['builds']} "
              f"| {1e6 * r['cpu'] / (r['n'] * r['steps']):.2f} | {1e9 * r['cpu'] / r['pairs']:.1f} |")
        sys.stdout.flush()


# ------------------------------------------------------------------ 3. MLS
def section_mls(quick: bool):
    print("\n## 3. Linear MLS / SPH per step (solid block without artificial stress, one core)")
    side, steps = (24, 10) if quick else (30, 10)
    cost = {}
    for rnd in range(3):                   # alternate: the machine is shared
        for method in ("sph", "mls"):
            sim = P.start(P.solid_block(side, method=method, art=False), "block.deck")
            r = P.time_steps(sim, steps, 1)
            cost.setdefault(method, []).append(r["cpu"] / r["steps"])
    sph, mls = min(cost["sph"]), min(cost["mls"])
    print(f"SPH {1e3 * sph:.1f} ms per step, MLS (linear) {1e3 * mls:.1f} ms per step "
          f"({side}^3 particles): MLS / SPH = {mls / sph:.2f}")


# ------------------------------------------------------------------ 4. threads
def section_threads(quick: bool, names=("cube", "gas box", "rings", "impact", "impact3d",
                                        "solid block", "oblique impact")):
    top = core.threads()
    print(f"\n## 4. {top} threads / 1 thread (wall-clock rates, best of 3 alternating rounds; "
          f"the load average of the machine, which is shared, after each problem)")
    if top < 2:
        print("one thread only: nothing to compare")
        return
    print(f"| problem | n | 1 thread particle-steps/s | {top} threads | speed-up | load |"
          "\n| --- | --- | --- | --- | --- | --- |")
    for name in names:
        sim = make(name, quick)
        steps = 3 if name in ("oblique impact", "cube", "solid block") else 10
        best = {1: np.inf, top: np.inf}
        for _ in range(3):
            for t in (1, top):
                r = P.time_steps(sim, steps, t)
                best[t] = min(best[t], r["wall"] / r["steps"])
        n = sim.state.n
        print(f"| {name} | {n} | {n / best[1]:.3g} | {n / best[top]:.3g} "
              f"| {best[1] / best[top]:.2f} | {os.getloadavg()[0]:.1f} |")
        sys.stdout.flush()
    core.set_threads(top)


# ------------------------------------------------------------------ 5. scaling
def section_scaling(quick: bool):
    print("\n## 5. Cost per particle-step against n (one core, CPU time): the WCSPH cube at rest "
          "(no list rebuild) and the 3D gas box (a rebuild most steps)")
    sides = (22, 46) if quick else (46, 100)
    for name, make_sim in (("cube", cube_sim), ("gas box", gas_box_sim)):
        rows = []
        for side in sides:
            sim = make_sim(side)
            r = P.time_steps(sim, 5, 1)
            us = 1e6 * r["cpu"] / (r["n"] * r["steps"])
            rows.append(us)
            print(f"{name}, n = {r['n']:>8}: {us:.3f} us per particle-step "
                  f"({1e9 * r['cpu'] / r['pairs']:.1f} ns per pair, {r['steps']} steps, "
                  f"builds {r['builds']}; load {os.getloadavg()[0]:.1f})")
            sys.stdout.flush()
            del sim
        print(f"{name}: cost at {sides[1]}^3 / cost at {sides[0]}^3: {rows[1] / rows[0]:.2f}")


# ------------------------------------------------------------------ 6. memory
def list_bytes(sim) -> float:
    """Bytes of the neighbour list of a state of uniform h [B]: 4 per entry (every j closer
    than (R/2)(1 + skin)(h_i + h_j) to i, neigh_cells.f90, counted by a k-d tree over the
    reference positions x0) plus 12 of offsets and counts per particle."""
    from scipy.spatial import cKDTree
    from sphinxpy.kernels import constants
    st, ctl = sim.state, sim.controls
    if np.ptp(st.h0) > 0:
        raise ValueError("list_bytes counts the list of a uniform h only")
    reach = constants(ctl.kernel, 3).support / 2 * (1.0 + ctl.skin) * 2.0 * st.h0[0]
    tree = cKDTree(st.x0)
    entries = tree.count_neighbors(tree, np.nextafter(reach, 0.0)) - st.n
    return 4.0 * entries + 12.0 * st.n


def section_memory(quick: bool):
    print("\n## 6. Memory per particle, 3D solid (Grueneisen + EPP + artificial stress)")
    side = 30 if quick else 50
    block = f'sim = P.start(P.solid_block({side}), "block.deck")'
    sim = P.start(P.solid_block(side), "block.deck")
    lst = list_bytes(sim) / sim.state.n
    del sim
    print("| two steps | n | neighbours | peak B per particle | state | list | scratch (the rest) |"
          "\n| --- | --- | --- | --- | --- | --- | --- |")
    for what, setup in (("on the kept list", block),
                        ("with a list rebuild", block + "\nsim.state.h0[0] = -1.0")):
        n, peak, state, nn, _ = P.peak_memory(setup)
        print(f"| {what} | {n} | {nn:.1f} | {peak / n:.0f} | {state / n:.0f} | {lst:.0f} "
              f"| {(peak - state) / n - lst:.0f} |")


# ------------------------------------------------------------------ 7. oblique impact
def section_oblique(quick: bool, full: bool):
    top = core.threads()
    print(f"\n## 7. The paper's oblique impact, {top} threads (wall clock and CPU time)")
    t0 = time.perf_counter()
    sim = P.start(P.oblique_impact(stop_us=20.0), "oblique.deck")
    setup = time.perf_counter() - t0
    st = sim.state
    core.set_threads(top)
    if full:
        w0 = time.perf_counter()
        sim.advance_to(20.0)
        wall = time.perf_counter() - w0
        print(f"n = {st.n}: set-up {setup:.0f} s, {st.step} steps to 20 us in {wall:.0f} s "
              f"= {wall / 60:.1f} min ({1e6 * wall / (st.n * st.step):.2f} us per particle-step)")
        return
    steps = 10 if quick else 40
    r = P.time_steps(sim, steps, top)
    per_step, cpu_step = r["wall"] / r["steps"], r["cpu"] / r["steps"]
    dt_mean = st.t / st.step
    nsteps = 20.0 / dt_mean
    two_cores = (f", {cpu_step * nsteps / 60 / 1.85:.0f} min on 2 cores at a 2-thread speed-up "
                 f"of 1.85" if top == 1 else "")
    print(f"n = {st.n}: set-up {setup:.0f} s; {r['steps']} steps in {r['wall']:.1f} s wall, "
          f"{r['cpu']:.1f} s CPU ({1e6 * cpu_step / st.n:.2f} us CPU per particle-step, "
          f"{r['builds']} list builds), mean dt {dt_mean:.2e} us: to 20 us ({nsteps:.0f} steps) "
          f"at that rate {per_step * nsteps / 60:.0f} min wall, {cpu_step * nsteps / 60:.0f} "
          f"min CPU{two_cores} (a projection; --full runs it)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pysph", help="the pysph command of an environment with PySPH installed")
    ap.add_argument("--quick", action="store_true", help="smaller problems (a check of the script)")
    ap.add_argument("--full", action="store_true", help="run the oblique impact to 20 us")
    ap.add_argument("--only", nargs="+", choices=SECTIONS, default=SECTIONS)
    args = ap.parse_args()
    print(machine())
    top = core.threads()
    if "pysph" in args.only and args.pysph:
        section_pysph(args.pysph, args.quick)
    if "pairs" in args.only:
        section_pairs(args.quick)
    if "mls" in args.only:
        section_mls(args.quick)
    if "threads" in args.only:
        section_threads(args.quick)
    if "scaling" in args.only:
        section_scaling(args.quick)
    if "memory" in args.only:
        section_memory(args.quick)
    if "oblique" in args.only:
        section_oblique(args.quick, args.full)
    core.set_threads(top)


if __name__ == "__main__":
    main()
