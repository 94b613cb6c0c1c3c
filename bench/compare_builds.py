"""Speed of two checkouts of sphinxpy side by side, in one run: the cost of the problems of
bench_hydro.py (Sod, the 3D gas box) and bench_methods.py (the 3D block with strength, per
method), measured alternately in the two builds so that both see the same machine load.

Each measurement is one subprocess of a checkout's own virtual environment that imports that
checkout's bench scripts and reports the CPU time (time.process_time, one OpenMP thread) of a
fixed workload; rounds alternate old, new, old, new, ... and the median of each is compared.

Usage: python bench/compare_builds.py OLD_CHECKOUT [NEW_CHECKOUT] [--rounds 5] [--only sod]
(each checkout with its .venv set up by `make setup`).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

#: name -> Python snippet run in a checkout; it prints one JSON number (CPU seconds per unit).
WORKLOADS = {
    "sod (1D, s per step)": """
import time
from sphinxpy import core
core.set_threads(1)
import bench_hydro as b
sim = b.Simulation(b.read_deck(b.SOD)); sim.start()
t0 = time.process_time(); sim.advance_to(0.1)
print((time.process_time() - t0) / sim.state.step)
""",
    "3D gas box 32^3 (us per particle-step)": """
import time
from sphinxpy import core
core.set_threads(1)
import bench_hydro as b
st = b.box_state(32)
ctl = core.Controls(ndim=3, h_factor=1.2)
core.derivatives(st, ctl, b.GAS)
t0 = time.process_time(); core.advance(st, ctl, b.GAS, 1e30, 10)
print((time.process_time() - t0) / (10 * st.n) * 1e6)
""",
}
for _method, _extra in (("sph", ""), ("sph", "artificial_stress"), ("stress-difference", ""),
                        ("sph", "conservative_smoothing"), ("mls", ""), ("mls  order = 2", "")):
    WORKLOADS[f"3D block, {_method.split()[0]}{' order 2' if 'order' in _method else ''}"
              f"{' + ' + _extra if _extra else ''} (s per step)"] = f"""
from sphinxpy import core
core.set_threads(1)
import bench_methods as b
print(b.cost_3d({_method!r}, {_extra!r}, steps=10))
"""


def measure(checkout: Path, snippet: str) -> float:
    """CPU seconds of a snippet run by a checkout's own interpreter, with its bench/ and tests/."""
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    paths = [checkout / "bench", checkout / "tests", checkout / "tests" / "physics",
             checkout / "tests" / "validation"]
    code = f"import sys; sys.path[:0] = {[str(p) for p in paths]!r}\n" + snippet
    out = subprocess.run([str(checkout / ".venv" / "bin" / "python"), "-c", code], env=env,
                         cwd=checkout, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"compare_builds: the workload failed in {checkout}:\n{out.stderr[-2000:]}")
    return float(json.loads(out.stdout.strip().splitlines()[-1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--only", default="", help="measure only the workloads whose name holds this")
    args = ap.parse_args()
    print(f"old: {args.old}\nnew: {args.new}\none OpenMP thread, CPU time, {args.rounds} "
          f"alternating rounds, medians")
    print("| workload | old | new | new / old |\n| --- | --- | --- | --- |")
    for name, snippet in WORKLOADS.items():
        if args.only not in name:
            continue
        times = {"old": [], "new": []}
        for _ in range(args.rounds):
            for which in ("old", "new"):
                times[which].append(measure(getattr(args, which), snippet))
        old, new = (statistics.median(times[k]) for k in ("old", "new"))
        print(f"| {name} | {old:.4g} | {new:.4g} | {new / old:.3f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
