"""OpenMP wait policy on a shared machine: PySPH's rings (bench/problems.py) on 1 thread and
on 2 threads with libgomp's spinning wait and with the passive one.

libgomp lets a thread that waits at a barrier or for the next parallel region spin for about
3 ms (GOMP_SPINCOUNT = 300,000) before it sleeps, unless OMP_WAIT_POLICY says otherwise.  On a
machine whose cores other processes share, the spinning thread takes the core its partner
needs.  sphinxpy.core sets OMP_WAIT_POLICY = passive when the user set neither variable; this
script measures the three settings in alternating rounds (subprocesses, so that each loads
libgomp with its own environment) and prints the medians of the wall-clock and CPU time per
step, with the machine's load before and after.

Usage: python bench/bench_wait_policy.py [--rounds 3] [--steps 30] [--dx 0.05]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: setting -> (threads, the OpenMP variables of the run)
SETTINGS = {
    "1 thread": ("1", {}),
    "2 threads, libgomp's spin (GOMP_SPINCOUNT = 300000)": ("2", {"GOMP_SPINCOUNT": "300000"}),
    "2 threads, OMP_WAIT_POLICY = passive (the default)": ("2", {"OMP_WAIT_POLICY": "passive"}),
}

#: One measurement: the rings after 3 warm-up steps, `steps` steps timed; prints JSON
#: (wall and CPU milliseconds per step, particles).
SNIPPET = """
import json, sys, time
sys.path.insert(0, {here!r})
import problems as P
from sphinxpy import core
sim = P.start(P.rings({dx!r}), "rings.deck")
core.set_threads({threads})
core.advance(sim.state, sim.controls, sim.materials, 1e30, 3)
r = P.time_steps(sim, {steps}, {threads})
print(json.dumps([1e3 * r["wall"] / r["steps"], 1e3 * r["cpu"] / r["steps"], r["n"]]))
"""


def measure(threads: str, omp: dict, steps: int, dx: float) -> tuple[float, float, int]:
    """Wall and CPU milliseconds per step of the rings in a subprocess with these settings."""
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env.update(omp, OMP_NUM_THREADS=threads, OPENBLAS_NUM_THREADS="1")
    code = SNIPPET.format(here=str(HERE), dx=dx, threads=threads, steps=steps)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"bench_wait_policy: the run failed:\n{out.stderr[-2000:]}")
    wall, cpu, n = json.loads(out.stdout.strip().splitlines()[-1])
    return wall, cpu, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--dx", type=float, default=0.05, help="particle spacing [cm]")
    args = ap.parse_args()
    load0 = os.getloadavg()[0]
    times = {name: [] for name in SETTINGS}
    n = 0
    for _ in range(args.rounds):
        for name, (threads, omp) in SETTINGS.items():
            wall, cpu, n = measure(threads, omp, args.steps, args.dx)
            times[name].append((wall, cpu))
    print(f"PySPH's rings, {n} particles, {args.steps} steps, {args.rounds} alternating rounds, "
          f"medians; {os.cpu_count()} cores, load {load0:.1f} before, "
          f"{os.getloadavg()[0]:.1f} after")
    print("| setting | wall ms per step | CPU ms per step |\n| --- | --- | --- |")
    for name, rows in times.items():
        print(f"| {name} | {statistics.median(r[0] for r in rows):.1f} "
              f"| {statistics.median(r[1] for r in rows):.1f} |")


if __name__ == "__main__":
    main()
