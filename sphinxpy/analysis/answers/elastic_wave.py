"""The longitudinal elastic wave of a planar impact (uniaxial strain): its front runs at
c_L = sqrt((K + 4 G/3)/rho) into the target at rest (e.g. Meyers 1994, Dynamic Behavior of
Materials, chapter 2).  The known answer of decks/elastic_wave.deck (1D) and
decks/elastic_wave_2d.deck (a 2D plane-strain strip whose y faces are periodic or reflecting,
so that the strain stays uniaxial).

The stations are the deck's tracers in the target.  The arrival at a station is the first time
its particle velocity (relative to the target) reaches half the particle velocity behind the
wave, v/2 for equal materials (v the impact speed): a quarter of the impact speed, linearly
interpolated between samples a quarter of a spacing's travel time apart.  The measured speed is
the least-squares slope of the stations' initial positions against their arrival times.  Error: the
speed's relative error.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.analysis.answers.base import KnownAnswer, touching_boxes
from sphinxpy.errors import SetupError

__all__ = ["ElasticWaveAnswer"]

#: Strength models elastic below yield whose shear modulus is the ``shear`` constant.
_ELASTIC = ("epp", "johnson-cook", "bodner-partom")


def bulk_modulus(materials, k, body):
    """K [Mbar] of material k in a body's initial state, or None: gamma P of an ideal gas, rho0
    c0^2 of a Mie-Grueneisen solid at its reference density and zero energy."""
    eos = materials.models("eos")[k]
    if eos == "ideal-gas":
        gamma = float(materials.constant("eos", "gamma")[k])
        p = body["pressure"] if body["pressure"] is not None else (
            (gamma - 1.0) * body["density"] * (body["energy"] or 0.0))
        return gamma * p
    if eos == "gruneisen":
        rho0 = float(materials.constant("eos", "rho0")[k])
        if (body["density"] in (None, rho0) and not body["energy"]
                and not body["pressure"]):
            return rho0 * float(materials.constant("eos", "c0")[k]) ** 2
    return None


class ElasticWaveAnswer(KnownAnswer):
    """The elastic wave speed of a planar impact of two bodies of one elastic material.

    Parameters
    ----------
    c_l : float
        Longitudinal wave speed sqrt((K + 4 G/3)/rho) [cm/us].
    v : float
        Impact speed [cm/us], the flyer's velocity minus the target's.
    v_target : float
        The target's velocity [cm/us].
    stations : list of (str, float)
        Tracer names and positions [cm] in the target.
    t : float
        Stop time [us].
    dx : float
        The target's particle spacing [cm] (sets the sampling interval).
    """

    kind = "elastic wave speed"
    primary = "c_L"

    def __init__(self, c_l, v, v_target, stations, t, dx):
        self.c_l, self.v, self.v_target, self.t, self.dx = c_l, v, v_target, t, dx
        self.stations = stations

    @classmethod
    def from_deck(cls, deck, materials):
        """The answer of a planar impact (1D, or a 2D strip: :func:`touching_boxes`) of two
        boxes of one material with elastic strength, with two or more tracers in the target,
        or None."""
        pair = touching_boxes(deck, planar_2d=True)
        if pair is None or pair[0]["material"] != pair[1]["material"]:
            return None
        k = materials.index(pair[0]["material"])
        if materials.models("strength")[k] not in _ELASTIC:
            return None
        velocities = [float(b["velocity"][0]) for b in pair]
        flyer_left = abs(velocities[0]) >= abs(velocities[1])
        target = pair[1] if flyer_left else pair[0]
        v = abs(velocities[0] - velocities[1])
        moduli = [bulk_modulus(materials, k, b) for b in pair]
        if v <= 0 or velocities[0] <= velocities[1] or None in moduli:
            return None
        lo, hi = target["lower"][0], target["upper"][0]
        stations = [(tr.label, float(tr["position"][0])) for tr in deck.blocks("tracer")
                    if lo < tr["position"][0] < hi]
        if len(stations) < 2:
            return None
        shear = float(materials.constant("strength", "shear")[k])
        rho = target["density"] or float(materials.constant("eos", "rho0")[k])
        c_l = float(np.sqrt((moduli[1 if flyer_left else 0] + 4.0 * shear / 3.0) / rho))
        dx = target["dx"] or deck.section("resolution")["dx"]
        return cls(c_l, v, float(target["velocity"][0]), stations,
                   deck.section("time")["stop"], dx)

    def describe(self) -> str:
        names = ", ".join(f"{n} at {x:g} cm" for n, x in self.stations)
        return (f"elastic wave of a {self.v * 1e4:g} m/s impact: c_L = {self.c_l:.6g} cm/us, "
                f"stations {names}")

    def run(self, sim, t_end):
        """Advance to ``t_end`` [us] sampling the stations' velocities every quarter of a
        spacing's travel time; return (the stations' initial positions [cm], times [us],
        velocities [cm/us] (samples, stations))."""
        sim.start()
        ids = dict(sim.tracers)
        index = np.array([int(np.flatnonzero(sim.state.id == ids[name])[0])
                          for name, _ in self.stations])
        start = sim.state.x[index, 0].copy()
        times = np.arange(0.0, t_end, 0.25 * self.dx / self.c_l)[1:]
        times = np.append(times, t_end)
        series = np.empty((times.size, index.size))
        for k, t in enumerate(times):
            sim.advance_to(t)
            series[k] = sim.state.v[index, 0]
        return start, times, series

    def errors(self, sim, support=2.0, record=None) -> dict:
        """Relative error of the wave speed measured from the stations' arrival times."""
        positions, times, series = record
        level = 0.25 * self.v
        jump = np.abs(series - self.v_target)
        arrivals = []
        for (name, _), u in zip(self.stations, jump.T):
            k = int(np.argmax(u >= level))
            if u[k] < level or k == 0:
                raise SetupError(f"the elastic wave does not reach station {name} by t = "
                                 f"{self.t:g} us: lengthen the run or move the tracer")
            arrivals.append(times[k - 1] + (level - u[k - 1]) / (u[k] - u[k - 1])
                            * (times[k] - times[k - 1]))
        speed = np.polyfit(arrivals, positions, 1)[0]
        return {"c_L": float(speed / self.c_l - 1.0)}
