"""sphinxpy against PySPH on PySPH's own benchmark problem, one thread each.

PySPH's ``cube`` example (a 3D cube of weakly compressible water, 110,592
particles for --np 1.1e5, h = 1.5 dx, 5 steps of its predictor-corrector
WCSPH scheme) is timed in a subprocess with the PySPH interpreter given on
the command line; then the same cube is timed in sphinxpy, in this process,
right after: 48^3 particles at rest, h = 1.5 dx, continuity density, a stiff
weakly compressible EOS that is zero at the rest density (Mie-Grueneisen with
s = Gamma0 = 0, i.e. P = rho0 c0^2 (rho/rho0 - 1), as PySPH's Tait EOS is
zero at rho0), the same artificial viscosity, 5 steps.  Gravity, which PySPH
adds, moves the cube rigidly and changes no pair term, so it is left out.
PySPH's "Run took" figure excludes its code generation and compilation; ours
excludes set-up too.  Both are printed as particle-steps/s, and their ratio.

Usage: python bench/bench_pysph.py /path/to/pysph-venv/bin/pysph [--np 1.1e5]
(PySPH is not a dependency of sphinxpy: install it in its own environment.)
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from bench_hydro import box_state  # noqa: E402  (bench/ is the script's folder)
from sphinxpy import core  # noqa: E402
from sphinxpy.materials import MaterialTable  # noqa: E402

WATER = MaterialTable(["water"], [{"rho0": 1.0, "c0": 10.0, "s": 0.0, "gamma0": 0.0,
                                   "gamma_a": 0.0}], eos=["gruneisen"])


def time_pysph(pysph: str, n: float) -> tuple[int, float, int]:
    """(particles, run seconds, steps) of PySPH's cube example on one thread."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([pysph, "run", "cube", "--np", str(n), "--disable-output"],
                             cwd=tmp, env=env, capture_output=True, text=True, check=True).stdout
    particles = int(re.search(r"Number of particles: (\d+)", out).group(1))
    seconds = float(re.search(r"Run took: ([0-9.]+) secs", out).group(1))
    return particles, seconds, 5      # tf = 5e-4 with dt = 1e-4


def time_sphinxpy(side: int, steps: int) -> tuple[int, float, float, int]:
    """(particles, seconds, mean neighbours, list builds) of the cube in sphinxpy, one thread."""
    st = box_state(side, h_over_dx=1.5, energy=0.0)
    ctl = core.Controls(ndim=3, density="continuity", h_mode="fixed", h_factor=1.5,
                        alpha=0.5, beta=0.0)
    core.set_threads(1)
    core.derivatives(st, ctl, WATER)
    t0 = time.perf_counter()
    res = core.advance(st, ctl, WATER, 1e30, steps)
    wall = time.perf_counter() - t0
    return st.n, wall, float(st.nneigh.mean()), res.builds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pysph", help="the pysph command of an environment with PySPH installed")
    ap.add_argument("--np", type=float, default=1.1e5, help="particles (default 1.1e5)")
    args = ap.parse_args()
    n_p, t_p, steps = time_pysph(args.pysph, args.np)
    side = round(n_p ** (1 / 3))
    n_s, t_s, nn, builds = time_sphinxpy(side, steps)
    rate_p, rate_s = n_p * steps / t_p, n_s * steps / t_s
    print(f"PySPH cube     n={n_p:>7}  steps={steps}  {t_p:7.3f} s  {rate_p:10.3e} particle-steps/s")
    print(f"sphinxpy cube  n={n_s:>7}  steps={steps}  {t_s:7.3f} s  {rate_s:10.3e} particle-steps/s"
          f"  ({n_s * nn * steps / t_s:.3e} pairs/s, neighbours {nn:.1f}, list builds {builds})")
    print(f"sphinxpy / PySPH per particle-step: {rate_s / rate_p:.2f}")


if __name__ == "__main__":
    main()
