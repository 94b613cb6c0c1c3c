"""Run control: stop requests (signals, a STOP file) and the progress display."""

from __future__ import annotations

import signal
import sys
import threading
import time as wallclock
from pathlib import Path

__all__ = ["StopWatcher", "ProgressReporter"]


class StopWatcher:
    """Turns SIGINT/SIGTERM and a STOP file into a stop request checked between chunks."""

    def __init__(self, stop_file: Path):
        self.stop_file = stop_file
        self.signal_name = None
        self._saved = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._saved[sig] = signal.signal(sig, self._on_signal)
        return self

    def __exit__(self, *exc):
        for sig, handler in self._saved.items():
            signal.signal(sig, handler)
        return False

    def _on_signal(self, signum, frame):
        self.signal_name = signal.Signals(signum).name

    def reason(self):
        """Why the run should stop now, or None."""
        if self.signal_name:
            return f"received {self.signal_name}"
        if self.stop_file.exists():
            return f"found {self.stop_file}"
        return None


class ProgressReporter:
    """A one-line progress display on a terminal; a plain log line every 10 s otherwise.

    Parameters
    ----------
    t_stop : float
        The run's stop time [us].
    enabled : bool
        Whether to show anything.
    t_start : float
        Time [us] this run (or this restart of it) starts from: the rate and the ETA count
        from there, so a restarted run does not credit itself with the steps before it.
    step_start : int
        Step count at ``t_start``.
    """

    def __init__(self, t_stop: float, enabled: bool = True, t_start: float = 0.0,
                 step_start: int = 0):
        self.t_stop, self.enabled = t_stop, enabled
        self.t_start, self.step0 = t_start, step_start
        self.tty = sys.stderr.isatty()
        self.t0 = self.last = wallclock.perf_counter()

    def __call__(self, sim) -> None:
        if not self.enabled:
            return
        now, st = wallclock.perf_counter(), sim.state
        if not self.tty and now - self.last < 10.0:
            return
        self.last = now
        rate = (st.step - self.step0) / max(now - self.t0, 1e-9)
        span = self.t_stop - self.t_start
        done = (st.t - self.t_start) / span if span > 0 else 1.0
        eta = (now - self.t0) * (1 - done) / done if done > 0 else float("inf")
        frac = st.t / self.t_stop if self.t_stop > 0 else 1.0
        line = (f"t = {st.t:.4e} us ({100 * frac:5.1f}%)  step {st.step}  dt = {st.dt:.3e} "
                f"({sim.limiter})  {rate:.0f} steps/s  ETA {eta:.0f} s")
        sys.stderr.write(("\r" + line) if self.tty else (line + "\n"))
        sys.stderr.flush()

    def finish(self) -> None:
        if self.enabled and self.tty:
            sys.stderr.write("\n")
