"""The run driver: a deck becomes particles, the core advances them, and the
state is written at the output times.

Hook order of :meth:`Simulation.run` (each step of which is one Fortran call
or one file write; Python never loops over particles):

1. ``Simulation(deck)``: materials, controls, particles of every body;
   internal energy from the body's pressure by inverting the EOS.
2. ``start()``: derivatives at t = 0 (neighbours, density, EOS, forces) and
   the first time step.
3. the run folder is made and checked (:class:`~sphinxpy.io.runfolder.RunFolder`);
   the rows due at the start are recorded.
4. for each output and checkpoint time: ``advance_to(t)`` in calls of the core
   (progress line and stop requests between calls; the history and tracer rows whose
   times the steps pass are written after each call, :mod:`sphinxpy.run.records`; the
   live picture every ``picture_every`` steps), then ``write_output()`` (VTK) and/or a
   restart checkpoint.  A stop request is honoured after the files of the time the run
   has reached are written, so a restart continues with nothing missing.
5. a bad state (NaN/Inf, rho <= 0) or a collapsed time step stops the run
   with :class:`RunFailure`, after writing the last state, a checkpoint and a
   diagnostic; so does the watchdog (:mod:`sphinxpy.run.watchdog`, checked in the core
   every step and in Python after every call of the core), which also warns; after a bad
   state or a watchdog stop the state written is that of the step before, the last good
   one (the copy taken before the call, stepped again); SIGINT/SIGTERM or a STOP file stop
   it with a checkpoint (:class:`RunInterrupted`); a file that cannot be written stops it with
   :class:`OutputError`, keeping the last good checkpoint.
6. ``summary.txt``: steps, wall time, energy error, time-step limiters, files.
"""

from __future__ import annotations

import sys
import time as wallclock
from pathlib import Path

import numpy as np

from sphinxpy import core
from sphinxpy.errors import OutputError, RestartError, RunFailure, RunInterrupted
from sphinxpy.io.history import diagnostics, find_tracers
from sphinxpy.io.runfolder import RunFolder
from sphinxpy.materials import MaterialTable
from sphinxpy.run.control import ProgressReporter, StopWatcher
from sphinxpy.run.outputs import output_fields, output_units
from sphinxpy.run.records import Records
from sphinxpy.run.setup import initial_state
from sphinxpy.run.summary import RunStats
from sphinxpy.run.watchdog import Watchdog, WatchdogStop

__all__ = ["Simulation", "event_times"]


def event_times(deck, name: str) -> np.ndarray:
    """Times [us] from 0 to the deck's stop time at the interval of ``output`` keyword ``name``.

    The k-th time is k x interval rounded to 12 significant digits of the stop time, so
    that 0.1 x 3 is 0.3 (in the files too), and the last is the stop time.
    """
    stop = deck.section("time")["stop"]
    every = deck.section("output")[name]
    decimals = 12 - int(np.ceil(np.log10(stop)))
    times = np.arange(int(np.ceil(stop / every)) + 1) * every
    if decimals <= 300:                  # 10^decimals a float
        times = np.round(times, decimals)
    return np.append(times[times < stop * (1 - 1e-12)], stop)


class Simulation:
    """One run of a deck: the state, its materials and controls, and its outputs.

    Parameters
    ----------
    deck : sphinxpy.deck.Deck
        The parsed, validated deck.
    """

    def __init__(self, deck):
        self.deck = deck
        self.materials = MaterialTable.from_deck(deck)
        self.controls = core.Controls.from_deck(deck)
        self.state = initial_state(deck, self.materials)
        self.tracers = find_tracers(deck, self.state)
        self.limiter = "none"
        self.reference = None
        self.stats = RunStats()
        self.watchdog = None
        self._checkpointed = None       # the restart file of the last checkpoint
        #: The particles frozen where they left the domain (deck ``domain leave = freeze``):
        #: a ParticleState, or None.
        self.frozen = None
        self._chunk = 10          # steps per core call; adapted to ~0.5 s of wall time
        #: Shows a note to the user (a STOP file removed, an earlier checkpoint used, a
        #: watchdog warning).
        self.notify = lambda text: print(f"sphinxpy: {text}", file=sys.stderr)

    def start(self) -> None:
        """Derivatives and first time step of the initial state."""
        self.limiter = core.derivatives(self.state, self.controls, self.materials)
        dt0 = self.deck.section("time")["dt_initial"]
        if dt0 is not None:
            self.state.dt = min(self.state.dt, dt0)
        self.reference = diagnostics(self.state, self.controls)
        self.watchdog = Watchdog(self)

    def advance_to(self, t_end: float, report=None, should_stop=None, records=None,
                   live=None) -> None:
        """Advance to ``t_end`` [us] in calls of the core of about half a second each.

        After each call ``records`` (:class:`~sphinxpy.run.records.Records`) writes the rows
        whose times the steps passed, ``live`` refreshes the run-time picture when its step
        has come and ``report(self)`` shows progress; then, unless ``t_end`` is reached,
        ``should_stop()`` may return a reason to stop early (:class:`RunInterrupted`).
        Raises :class:`RunFailure` on a bad state or a collapsed time step, and
        :class:`~sphinxpy.run.watchdog.WatchdogStop` (a RunFailure) when the watchdog stops it.
        """
        max_steps = self.deck.section("time")["max_steps"]
        st = self.state
        if self.watchdog is None:          # a restored run: references of its t = 0
            self.watchdog = Watchdog(self)
        while st.t < t_end:
            budget = min(self._chunk, max_steps - st.step)
            if budget <= 0:
                raise RunFailure(f"stopped at the step limit max_steps = {max_steps} "
                                 f"(t = {st.t:.6g} us); raise it in the deck's time section")
            if records is not None:
                budget = min(budget, records.budget(st, t_end) or budget)
            if live is not None:
                budget = min(budget, live.steps_to_next(st.step))
            before = records.capture(self, t_end) if records is not None else None
            self.controls = self.controls.replace(watch=self.watchdog.limits(self))
            good = {name: a.copy() for name, a in st.arrays().items()}, st.t, st.dt, st.step
            wall = wallclock.perf_counter()
            res = core.advance(st, self.controls, self.materials, t_end, budget)
            wall = wallclock.perf_counter() - wall
            if res.nsteps == budget == self._chunk:    # aim at ~0.5 s between returns
                self._chunk = int(min(max(budget * 0.5 / max(wall, 1e-6), 1), 10000))
            self.limiter = res.limiter
            self.stats.add(res, wall)
            leaving = (res.status == "bad state" and res.check[1:] == ("domain",)
                       and self.deck.section("domain")["leave"] != "stop")
            if res.status == "watchdog":
                raise WatchdogStop(self._back_to_last_good(self._watchdog_report(res), good,
                                                           res.nsteps - 1, t_end))
            if res.status == "bad state" and not leaving:
                raise RunFailure(self._back_to_last_good(self.failure_report(res), good,
                                                         res.nsteps - 1, t_end))
            if res.status == "time step collapse":
                raise RunFailure(self.failure_report(res))
            self.watchdog.check(self, self.notify)
            if records is not None:
                records.record(before, self)
            if live is not None and live.due(st.step):
                live.update(self)
            if report is not None:
                report(self)
            if leaving:
                st = self.take_leavers()
            reason = should_stop() if should_stop is not None and st.t < t_end else None
            if reason:
                raise RunInterrupted(reason)

    def _watchdog_report(self, res: core.StepResult) -> str:
        """The diagnostic of a step that failed the core's per-step watchdog checks: the
        watchdog's own (the particle, or where the energy grew), else the check that failed."""
        try:
            self.watchdog.check(self)
        except WatchdogStop as stop:
            return str(stop)
        st = self.state
        what = (f"{self.watchdog.describe_particle(self, res.bad)} is beyond its material's "
                f"{res.check[0]} limit" if res.bad >= 0 else
                "the total energy changed beyond energy_stop")
        return f"watchdog stopped the run at t = {st.t:.6g} us, step {st.step}: {what}"

    def _back_to_last_good(self, report: str, good: tuple, steps: int, t_end: float) -> str:
        """Return the state to the last good step: the copy ``good`` (arrays, t, dt, step)
        taken before the core call, advanced again by the ``steps`` that passed (the core is
        deterministic: the same steps, bit for bit).  Returns ``report`` with where the run
        now stands."""
        arrays, t, dt, step = good
        st = self.state
        for name, a in arrays.items():
            setattr(st, name, a)
        st.t, st.dt, st.step = t, dt, step
        if steps > 0:
            core.advance(st, self.controls, self.materials, t_end, steps)
        return (f"{report}\n  the run went back to step {st.step} (t = {st.t:.6g} us), the "
                "last good one: the checkpoint and particles_failed.vtp are of that state")

    def take_leavers(self):
        """Take the particles outside the domain out of the run (deck ``domain leave =
        remove`` or ``freeze``), add their mass [g] and energy m (e + v^2/2) [g cm^2/us^2] to
        ``reference["removed_mass"]`` and ``reference["removed_energy"]`` (``frozen_...``
        when frozen; kept by restarts, booked in history.csv), keep frozen ones as they left
        in :attr:`frozen` (written with the run's outputs and checkpoints, never moved
        again), and evaluate the derivatives of the particles left.  Returns the new state."""
        st, ctl = self.state, self.controls
        mode = self.deck.section("domain")["leave"]
        booked = "frozen" if mode == "freeze" else "removed"
        lo, hi = np.array(ctl.domain[:3]), np.array(ctl.domain[3:])
        outside = np.any((st.x < lo) | (st.x > hi), axis=1)
        gone = st.m[outside]
        energy = gone @ (st.e[outside] + 0.5 * np.einsum("ij,ij->i", st.v[outside],
                                                          st.v[outside]))
        self.reference[f"{booked}_mass"] = self.left(booked, "mass") + float(gone.sum())
        self.reference[f"{booked}_energy"] = self.left(booked, "energy") + float(energy)
        self.notify(f"t = {st.t:.6g} us: {int(outside.sum())} particle(s) left the domain "
                    f"and were {booked} ({float(gone.sum()):.6g} g)")
        if mode == "freeze":
            leavers = st.select(outside)
            self.frozen = leavers if self.frozen is None else self.frozen.join(leavers)
        gone_ids = set(st.id[outside].tolist())
        lost = [name for name, pid in self.tracers if pid in gone_ids]
        if lost:
            self.tracers = [(name, pid) for name, pid in self.tracers if pid not in gone_ids]
            self.notify(f"t = {st.t:.6g} us: tracer(s) {', '.join(lost)} left with their "
                        "particle; tracers.csv has no more rows of them")
        self.state = st.select(~outside)
        self.limiter = core.derivatives(self.state, ctl, self.materials)
        return self.state

    def left(self, booked: str, what: str) -> float:
        """The ``mass`` [g] or ``energy`` [g cm^2/us^2] of the particles that left the domain
        so far and were ``removed`` or ``frozen`` (booked: their energy no longer changes)."""
        return float(self.reference.get(f"{booked}_{what}", 0.0)) if self.reference else 0.0

    def removed(self, what: str) -> float:
        """The ``mass`` [g] or ``energy`` [g cm^2/us^2] removed with leaving particles so far."""
        return self.left("removed", what)

    def whole_state(self):
        """The moving particles followed by the frozen ones (:attr:`frozen`), as outputs and
        checkpoints hold them."""
        return self.state if self.frozen is None else self.state.join(self.frozen)

    def failure_report(self, res: core.StepResult) -> str:
        """A diagnostic naming the first bad particle, what is wrong with it and its state."""
        st = self.state
        i = res.bad if res.bad >= 0 else int(np.argmin(st.h / np.maximum(st.vsig, 1e-300)))
        what = (self.offence(i, res.check) if res.status == "bad state"
                else f"time step {st.dt:.3e} us below dt_min = {self.controls.dt_min:.3e} us")
        return (f"run stopped at t = {st.t:.6g} us, step {st.step}: {what}\n"
                f"  first bad particle {i} (id {st.id[i]}): x = {st.x[i].tolist()}, "
                f"v = {st.v[i].tolist()},\n"
                f"  material {self.materials.names[st.mat[i]]!r}, rho = {st.rho[i]:.6g}, "
                f"e = {st.e[i]:.6g}, p = {st.p[i]:.6g}, h = {st.h[i]:.6g}, "
                f"neighbours = {st.nneigh[i]}")

    def offence(self, i: int, check: tuple) -> str:
        """What is wrong with particle i: the check of the core it failed."""
        name, kind = check
        if kind == "domain":
            ctl = self.controls
            lo, hi = np.array(ctl.domain[:3]), np.array(ctl.domain[3:])
            return f"particle left the domain {lo[:self.deck.ndim]} .. {hi[:self.deck.ndim]}"
        f = self.state.field(name)
        return f"{f.description} ({name}) is not {kind}: {getattr(self.state, name)[i]}"

    def event_times(self, name: str) -> np.ndarray:
        """Times [us] up to the stop time of an ``output`` interval keyword (every, restart_every...)."""
        return event_times(self.deck, name)

    def output_times(self) -> np.ndarray:
        """Output times [us] from 0 to the stop time."""
        return self.event_times("every")

    def run(self, directory, progress: bool = True, resume: bool = False) -> Path:
        """Run to the stop time, writing VTK files, history and checkpoints in ``directory``.

        With ``resume`` the state is a restored checkpoint: outputs continue the
        existing series (a STOP file left by the earlier stop is removed, with a note)
        and derivatives are not recomputed.  SIGINT, SIGTERM or a file named ``STOP`` in
        ``directory`` end the run with a checkpoint (:class:`RunInterrupted`) once the
        files of the time reached are written; a failure writes the bad state, a
        checkpoint and ``failure.txt`` (:class:`RunFailure`); a file that cannot be
        written ends it with :class:`OutputError`, naming the last good checkpoint.

        Parameters
        ----------
        directory : str, os.PathLike or RunFolder
            The run folder (made if missing).
        """
        from sphinxpy.io import vtkout
        folder = directory if isinstance(directory, RunFolder) else RunFolder(directory)
        for note in folder.make(resume=resume):
            self.notify(note)
        folder.record("particles.pvd")
        with folder.writing(folder.path / "particles.pvd"):
            series = vtkout.PvdSeries(folder.path, "particles")
            if resume:
                series.truncate_after(self.state.t)
        self.stats = RunStats(self.state)
        records = Records(self, folder, resume)
        live = self._live_picture(folder)
        reporter = ProgressReporter(self.output_times()[-1], enabled=progress,
                                    t_start=self.state.t, step_start=self.state.step)
        stopper = StopWatcher(folder.path / "STOP")
        outputs, checkpoints = self.output_times(), self.event_times("restart_every")
        events = np.union1d(outputs, checkpoints)
        events = events[events > self.state.t] if resume else events
        outcome = "completed"
        try:
            with stopper:
                if not resume:
                    self.start()        # inside: a failure of the first derivatives is reported
                records.record_now(self)
                for t_event in events:
                    self.advance_to(t_event, reporter, stopper.reason, records, live)
                    if np.any(outputs == t_event):
                        self.write_output(series, folder, len(series))
                    if np.any(checkpoints == t_event) and self.state.t > 0:
                        self.checkpoint(folder)
                    reason = stopper.reason()
                    if reason and t_event < events[-1]:
                        raise RunInterrupted(reason)
        except RunInterrupted:
            outcome = "interrupted"
            self.checkpoint(folder)
            raise
        except RunFailure as failure:
            outcome = "failed"
            self._write_failure(folder, failure, records)
            raise
        except OutputError as exc:
            outcome = "stopped: a file could not be written"
            from sphinxpy.io.restart import latest_restart
            last = latest_restart(folder.path)
            keep = (f"the last good checkpoint is '{last}'; free space (or fix the folder) "
                    f"and continue with: sphinxpy restart {last}" if last is not None
                    else "no checkpoint was written yet")
            raise OutputError(f"{exc}; the run stopped at t = {self.state.t:.6g} us, step "
                              f"{self.state.step}; {keep}") from None
        finally:
            records.close()
            reporter.finish()
            self.summary = self.stats.summary(self, folder, outcome, len(series))
            try:
                folder.record("summary.txt")
                (folder.path / "summary.txt").write_text(self.summary + "\n")
            except (OSError, OutputError):
                pass                        # the summary is also returned and printed
        return series.path

    def _live_picture(self, folder):
        """The run-time picture of the deck's ``picture_every``, or None."""
        out = self.deck.section("output")
        if out["picture_every"] is None:
            return None
        from sphinxpy.run.live import LivePicture
        return LivePicture(folder, out["picture_every"], out["picture_field"],
                           window=out["picture_window"])

    def _write_failure(self, folder, failure, records) -> None:
        """The diagnostic (failure.txt and a last history row) and the bad state (VTK, and a
        checkpoint unless the first derivatives failed) of a failed run."""
        from sphinxpy.io import restart
        try:
            if self.reference is not None:
                records.record_failure(self, str(failure))
            folder.record("failure.txt")
            with folder.writing(folder.path / "failure.txt"):
                (folder.path / "failure.txt").write_text(str(failure) + "\n")
            self._write_vtp(folder, "particles_failed.vtp")
            if self.reference is not None:
                self.checkpoint(folder, folder.path / "restart_failed.h5")
        except (OutputError, restart.RestartError) as exc:
            self.notify(f"could not write the failed state: {exc}")

    def checkpoint(self, folder, path=None) -> Path:
        """Write a restart file of the current state (``restart_<step>.h5``) into the
        run folder, unless the last one written is of this step; return it."""
        from sphinxpy.io import restart
        if path is None:
            path = restart.restart_name(folder.path, self.state.step)
            if self._checkpointed == path:
                return path
        folder.record(path.name, path.name + ".prev")
        kept = self.whole_state().arrays(True).values()
        folder.ensure_space(path.name, sum(a.nbytes for a in kept) + len(self.deck.text)
                            + (1 << 16))
        try:
            restart.write_restart(path, self)
        except RestartError as exc:
            raise OutputError(str(exc)) from None
        self._checkpointed = path
        return path

    def _write_vtp(self, folder, name: str) -> Path:
        """One VTK file of the current state in the run folder (with ``domain leave =
        freeze`` the frozen particles too, and the field ``frozen``: 1 for them, else 0)."""
        from sphinxpy.io import vtkout
        path = folder.path / name
        folder.record(name)
        st = self.whole_state()
        fields, units = output_fields(st, self.materials), output_units(st, self.materials)
        if self.deck.section("domain")["leave"] == "freeze":
            fields["frozen"] = (np.arange(st.n) >= self.state.n).astype(np.float64)
            units["frozen"] = "1"
        data = vtkout.vtp_bytes(st.x, fields, st.t, self.deck.ndim, units)
        folder.ensure_space(name, len(data))
        with folder.writing(path):
            vtkout.write_atomic(path, data)
        return path

    def write_output(self, series, folder, index: int) -> None:
        """One VTK file of the current state, added to the .pvd series."""
        folder = folder if isinstance(folder, RunFolder) else RunFolder(folder)
        path = self._write_vtp(folder, f"particles_{index:05d}.vtp")
        with folder.writing(series.path):
            series.add(self.state.t, path)
