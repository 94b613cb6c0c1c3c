"""The end-of-run summary: steps, wall time, energy error, what limited the time step,
and where the files are (printed by the command line and kept as ``summary.txt``)."""

from __future__ import annotations

import time as wallclock
from collections import Counter

__all__ = ["RunStats"]


class RunStats:
    """Counts of one run segment (a run, or one restart of it).

    Parameters
    ----------
    state : sphinxpy.state.ParticleState or None
        The state the segment starts from (its step and time are the segment's start).
    """

    def __init__(self, state=None):
        self.wall0 = wallclock.perf_counter()
        self.step0 = state.step if state is not None else 0
        self.t0 = state.t if state is not None else 0.0
        self.limiters = Counter()        # vote name -> steps
        self.calls = self.builds = 0
        self.core_wall = 0.0

    def add(self, result, wall: float) -> None:
        """Book one core call: its steps under the limiter it ended with, its rebuilds."""
        self.limiters[result.limiter] += result.nsteps
        self.calls += 1
        self.builds += result.builds
        self.core_wall += wall

    def summary(self, sim, folder, outcome: str, outputs: int) -> str:
        """The summary lines of the segment (no trailing newline)."""
        from sphinxpy.io.history import diagnostics
        from sphinxpy.io.restart import latest_restart
        st, wall = sim.state, wallclock.perf_counter() - self.wall0
        steps = st.step - self.step0
        lines = [f"run         {outcome} at t = {st.t:.6g} us (from t = {self.t0:.6g} us)",
                 f"steps       {steps} this run, {st.step} in all; {self.calls} core calls, "
                 f"{self.builds} neighbour-list builds",
                 f"wall time   {wall:.2f} s ({self.core_wall:.2f} s in the core, "
                 f"{steps * st.n / max(self.core_wall, 1e-9):.3g} particle-steps/s)"]
        if sim.reference is not None:
            ref = sim.reference["total"]
            total = diagnostics(st, sim.controls)["total"]
            error = (total - ref) / abs(ref) if ref else total
            lines.append(f"energy      total {total:.10g} g cm^2/us^2, relative change since "
                         f"t = 0: {error:.3e}")
        booked = sum(self.limiters.values())
        if booked:
            shares = ", ".join(f"{name} {100 * n / booked:.1f}%"
                               for name, n in self.limiters.most_common())
            lines.append(f"time step   limited by {shares} of the steps (the limiter at the "
                         "end of each core call)")
        last = latest_restart(folder.path)
        lines += [f"files       {folder.path}: particles.pvd ({outputs} VTK files), "
                  f"history.csv" + (", tracers.csv" if sim.tracers else "")
                  + " (cm-g-us; every column's unit in units.csv)",
                  f"checkpoint  {last if last is not None else 'none'}"]
        return "\n".join(lines)
