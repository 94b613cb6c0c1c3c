"""Records at their own times (history.csv, tracers.csv) that do not shorten the time step.

The run's steps land exactly on the output and checkpoint times only.  A record time that
falls inside a step is written from the states before and after that step, interpolated
linearly in time (first-order accurate, like the step itself); a record time the run
lands on is written from that state exactly.  To keep the two states one step apart, the
driver takes the step that crosses a record time as a core call of its own and approaches
it in calls of at most half the remaining interval (:meth:`Records.budget`); only a step
more than doubling in the meantime makes the interpolation span several steps.

Because a record time is reached by the same steps however the run was cut into calls,
an interrupted and restarted run writes the same rows as an uninterrupted one.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass

import numpy as np

from sphinxpy.io.history import (CsvSeries, history_columns, history_row, history_values,
                                 tracer_columns, tracer_rows, tracer_values, UNITS_FILE,
                                 write_units)

__all__ = ["Records", "SampledSeries", "Snapshot"]


@dataclass
class Snapshot:
    """The values a series records, at one state."""

    t: float          # [us]
    step: int
    values: dict      # name -> float or ndarray (interpolable)


def _blend(a: Snapshot, b: Snapshot, t: float) -> dict:
    """Values at time t between snapshots a and b (exactly a's or b's at their times)."""
    if t == b.t:
        return b.values
    if t == a.t:
        return a.values
    w = (t - a.t) / (b.t - a.t)
    return {k: (1.0 - w) * a.values[k] + w * b.values[k] for k in a.values}


class SampledSeries:
    """One CSV series written at the times of an ``output`` interval.

    Parameters
    ----------
    series : CsvSeries
        The file.
    times : ndarray
        Record times [us], increasing.
    capture : callable
        ``(sim) -> dict`` of the interpolable values at the current state.
    rows : callable
        ``(sim, t, values, step) -> list of rows``.
    after : float or None
        Restart time [us]: the times up to it were recorded before.
    """

    def __init__(self, series: CsvSeries, times, capture, rows, after=None):
        self.series, self.times = series, np.asarray(times, dtype=float)
        self.capture_values, self.rows = capture, rows
        self.next = 0 if after is None else int(np.searchsorted(self.times, after, "right"))

    def next_time(self) -> float:
        """The next time to record [us] (inf when done)."""
        return float(self.times[self.next]) if self.next < self.times.size else np.inf

    def capture(self, sim) -> Snapshot:
        return Snapshot(sim.state.t, sim.state.step, self.capture_values(sim))

    def record(self, before: Snapshot | None, sim) -> None:
        """Write the rows of the record times up to the current state, from the snapshot
        ``before`` the last call and the current state (None: the record times due are
        the current time itself)."""
        if self.next_time() > sim.state.t:
            return
        after = self.capture(sim)
        before = after if before is None else before
        rows = []
        while self.next_time() <= after.t:
            t = self.next_time()
            step = after.step if t == after.t else before.step
            rows += self.rows(sim, t, _blend(before, after, t), step)
            self.next += 1
        self.series.write(rows)


class Records:
    """The record series of a run: history (always) and tracers (when the deck has some).

    Parameters
    ----------
    sim : sphinxpy.run.Simulation
        The run (its state started or restored).
    folder : sphinxpy.io.runfolder.RunFolder
        Where the files go (names are recorded in its manifest).
    resume : bool
        Continue the files of a restart (rows after its time are dropped).
    """

    def __init__(self, sim, folder, resume: bool):
        self.wall0, self.folder = wallclock.perf_counter(), folder
        after = sim.state.t if resume else None
        tables = {"history.csv": history_columns(sim.materials)}
        if sim.tracers:
            tables["tracers.csv"] = tracer_columns(sim.state, sim.materials)
        folder.record(UNITS_FILE)
        with folder.writing(folder.path / UNITS_FILE):
            write_units(folder.path / UNITS_FILE, tables)
        folder.record("history.csv")
        with folder.writing(folder.path / "history.csv"):
            history = CsvSeries(folder.path / "history.csv", tables["history.csv"], after)
        self.series = [SampledSeries(history, sim.event_times("history_every"),
                                     history_values, self._history_rows, after)]
        if sim.tracers:
            self._index = None
            folder.record("tracers.csv")
            with folder.writing(folder.path / "tracers.csv"):
                log = CsvSeries(folder.path / "tracers.csv", tables["tracers.csv"], after)
            self.series.append(SampledSeries(log, sim.event_times("tracer_every"),
                                             self._tracer_values, self._tracer_rows, after))

    def _history_rows(self, sim, t, values, step):
        return [history_row(sim, t, values, step, wallclock.perf_counter() - self.wall0)]

    def _tracer_values(self, sim):
        st = sim.state
        ids = np.array([pid for _, pid in sim.tracers], dtype=st.id.dtype)
        if (self._index is None or self._index.size != ids.size
                or (ids.size and self._index.max() >= st.n)
                or not np.array_equal(st.id[self._index], ids)):
            self._index = np.array([int(np.flatnonzero(st.id == pid)[0]) for pid in ids],
                                   dtype=int)
        return tracer_values(sim, self._index)

    @staticmethod
    def _tracer_rows(sim, t, values, step):
        return tracer_rows(sim.tracers, t, values)

    def next_time(self) -> float:
        """The earliest pending record time [us] (inf when none)."""
        return min(s.next_time() for s in self.series)

    def budget(self, st, t_end: float) -> int | None:
        """Most steps the next core call may take, or None (no record before ``t_end``).

        One step when the next step crosses a record time; else about half of the steps
        to it at the current time step.
        """
        t_rec = self.next_time()
        if t_rec >= t_end:
            return None
        if st.dt <= 0 or st.t + st.dt >= t_rec:
            return 1
        return max(1, int(min(0.5 * (t_rec - st.t) / st.dt, 2 ** 31 - 1)))

    def capture(self, sim, t_end: float = np.inf) -> list:
        """Snapshots, before a core call towards ``t_end``, of the series with a record
        time inside the call (None for the others: a record at ``t_end`` itself is taken
        from the state the call lands on)."""
        return [s.capture(sim) if s.next_time() < t_end else None for s in self.series]

    def record(self, before: list, sim) -> None:
        """Write every row due up to the current state (after a core call); a file that
        cannot be written raises :class:`~sphinxpy.errors.OutputError`."""
        for s, snap in zip(self.series, before):
            with self.folder.writing(s.series.path):
                s.record(snap, sim)

    def record_now(self, sim) -> None:
        """Write the rows due at the current state (the start of a run)."""
        self.record([None] * len(self.series), sim)

    def record_failure(self, sim, diagnostic: str) -> None:
        """A last history row of the state a failed run stopped at, its watchdog column
        ``stopped: <the diagnostic's first line>``."""
        history = self.series[0]
        row = history_row(sim, sim.state.t, history_values(sim), sim.state.step,
                          wallclock.perf_counter() - self.wall0,
                          note="stopped: " + diagnostic.splitlines()[0])
        with self.folder.writing(history.series.path):
            history.series.write([row])

    def close(self) -> None:
        for s in self.series:
            s.series.close()
