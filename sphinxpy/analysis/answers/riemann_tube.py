"""The exact solution of a 1D ideal-gas shock tube (Toro 2009), the known answer of Sod's tube,
Toro's tests 1-5 and two colliding streams (planar Noh); :mod:`sphinxpy.analysis.riemann`
solves it.  Errors: L1(rho) over the wave fan (volume-weighted mean of |rho - rho_exact|,
g/cm^3), the relative errors of the star pressure and velocity on the plateaus.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.analysis.answers.base import KnownAnswer, touching_materials
from sphinxpy.analysis.riemann import exact_riemann, star_state
from sphinxpy.errors import SetupError

__all__ = ["RiemannAnswer"]


class RiemannAnswer(KnownAnswer):
    """The exact solution of a 1D ideal-gas shock tube at the deck's stop time.

    Parameters
    ----------
    left, right : tuple of float
        Initial states (rho [g/cm^3], u [cm/us], p [Mbar]).
    gamma : float
        Ratio of specific heats [1].
    x0 : float
        Initial position of the discontinuity [cm].
    t : float
        Time of the comparison [us].
    ends : tuple of float
        The tube's free ends [cm] (their rarefactions must not reach the compared window).
    """

    kind = "exact Riemann solution"
    primary = "L1(rho)"

    def __init__(self, left, right, gamma, x0, t, ends=(-np.inf, np.inf)):
        self.left, self.right, self.gamma, self.x0, self.t = left, right, gamma, x0, t
        self.p_star, self.u_star = star_state(left, right, gamma)
        self.waves = self._wave_positions()
        width = self.waves[-1] - self.waves[0]
        self.window = (self.waves[0] - 0.25 * width, self.waves[-1] + 0.25 * width)
        self._check_ends(ends)

    @classmethod
    def from_deck(cls, deck, materials):
        """The answer of a deck that is a shock tube, or None."""
        found = touching_materials(deck, materials, "ideal-gas")
        if found is None:
            return None
        pair, ids = found
        gammas = {float(g) for g in materials.constant("eos", "gamma")[ids]}
        if any(materials.models("strength")[k] != "none" for k in ids) or len(gammas) != 1:
            return None
        gamma = gammas.pop()
        states = []
        for b in pair:
            rho = b["density"]
            p = b["pressure"] if b["pressure"] is not None else (gamma - 1.0) * rho * b["energy"]
            if b["pressure"] is None and b["energy"] is None:
                return None
            states.append((rho, float(b["velocity"][0]), p))
        x0 = pair[0]["upper"][0]
        return cls(states[0], states[1], gamma, x0, deck.section("time")["stop"],
                   (pair[0]["lower"][0], pair[1]["upper"][0]))

    def describe(self) -> str:
        (rl, ul, pl), (rr, ur, pr) = self.left, self.right
        return (f"shock tube, gamma = {self.gamma:g}: left (rho, u, p) = ({rl:g}, {ul:g}, {pl:g}), "
                f"right ({rr:g}, {ur:g}, {pr:g}) at x = {self.x0:g} cm, t = {self.t:g} us; "
                f"p* = {self.p_star:.6g} Mbar, u* = {self.u_star:.6g} cm/us")

    def _speeds(self, state, sign):
        """Speeds [cm/us] of the outer and inner edge of one side's wave (sign -1 left, +1
        right)."""
        rho, u, p = state
        g = self.gamma
        c = np.sqrt(g * p / rho)
        if self.p_star > p:                       # shock: one speed
            s = u + sign * c * np.sqrt((g + 1) / (2 * g) * self.p_star / p + (g - 1) / (2 * g))
            return s, s
        c_star = c * (self.p_star / p) ** ((g - 1) / (2 * g))
        return u + sign * c, self.u_star + sign * c_star

    def _wave_positions(self):
        """Positions [cm] at t of the left wave's edges, the contact, the right wave's edges."""
        head_l, tail_l = self._speeds(self.left, -1.0)
        head_r, tail_r = self._speeds(self.right, +1.0)
        speeds = np.array([head_l, tail_l, self.u_star, tail_r, head_r])
        return self.x0 + self.t * speeds

    def _check_ends(self, ends):
        """Refuse a tube whose free-end rarefactions reach the compared window by time t."""
        for end, state, sign in ((ends[0], self.left, 1.0), (ends[1], self.right, -1.0)):
            rho, u, p = state
            reach = end + self.t * (u + sign * np.sqrt(self.gamma * p / rho))
            if sign * (reach - self.window[0 if sign > 0 else 1]) > 0:
                raise SetupError(f"the shock tube is too short: the rarefaction from its free "
                                 f"end at x = {end:g} cm reaches x = {reach:.4g} cm by t = "
                                 f"{self.t:g} us, inside the compared window {self.window[0]:.4g}"
                                 f" .. {self.window[1]:.4g} cm; lengthen that body")

    def exact(self, x):
        """The exact (rho, u, p) at positions x [cm] and time t."""
        sol = exact_riemann(x, self.t, self.left, self.right, self.gamma, self.x0)
        return sol["rho"], sol["u"], sol["p"]

    def plateau(self, st, support):
        """Particles of the star region whose kernel support (support h_i) stays clear of the
        waves and the contact by one more support; the one nearest the contact if none."""
        x, h = st.x[:, 0], st.h
        clear = np.ones(st.n, dtype=bool)
        for w in self.waves[1:4]:
            clear &= np.abs(x - w) > 2.0 * support * h
        inside = (x > self.waves[1]) & (x < self.waves[3]) & clear
        if not inside.any():
            inside = np.zeros(st.n, dtype=bool)
            inside[np.argmin(np.abs(x - self.waves[2]))] = True
        return inside

    def errors(self, sim, support=2.0, record=None) -> dict:
        """L1(rho) [g/cm^3] over the window, relative errors of p* and u* on the plateau.

        ``support`` is the kernel's support radius in units of h (the plateau's margins).
        """
        st = sim.state
        x = st.x[:, 0]
        inside = (x > self.window[0]) & (x < self.window[1])
        rho, _, _ = self.exact(x[inside])
        vol = st.m[inside] / st.rho[inside]
        l1 = float(np.sum(vol * np.abs(st.rho[inside] - rho)) / np.sum(vol))
        flat = self.plateau(st, support)
        p_err = float(np.mean(st.p[flat]) / self.p_star - 1.0)
        scale = max(abs(self.u_star), np.sqrt(self.gamma * self.p_star / np.mean(st.rho[flat])))
        u_err = float((np.mean(st.v[flat, 0]) - self.u_star) / scale)
        return {"L1(rho)": l1, "p*": p_err, "u*": u_err}
