"""Cases with a known answer, recognised from a deck, and the errors of a run against it.

Each answer measures a run (a :class:`sphinxpy.run.Simulation` advanced to the deck's stop
time) and returns named relative or absolute errors, the first of which is the primary one
(what ``sphinxpy converge`` fits orders to):

* :class:`RiemannAnswer`: a 1D shock tube, two ideal-gas boxes of one gamma that touch, each
  uniform (density, velocity, pressure); the exact solution is Toro's
  (:mod:`sphinxpy.analysis.riemann`).  This covers Sod's tube, Toro's tests 1-5 and the
  planar Noh problem (two colliding streams).  Errors: L1(rho) over the wave fan
  (volume-weighted mean of |rho - rho_exact|, g/cm^3), and the relative errors of the star
  pressure and velocity on the plateaus;
* :class:`HugoniotAnswer`: a 1D plate impact of two Mie-Grueneisen bodies, without strength
  or with elastic-perfectly-plastic strength (equal materials); the shocked state follows from
  the Us = c0 + s up Hugoniots (impedance matching; with strength the elastic precursor and
  the plastic shock).  Errors: the axial stress sigma_xx and the particle velocity behind the
  shocks, relative.

:func:`known_answer` picks the answer a deck has, or raises :class:`SetupError` saying which
cases are known.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.analysis.riemann import exact_riemann, star_state
from sphinxpy.errors import SetupError

__all__ = ["KNOWN", "HugoniotAnswer", "RiemannAnswer", "known_answer"]


def _touching_boxes(deck):
    """The deck's two bodies as (left, right) boxes that touch in 1D, or None."""
    bodies = deck.bodies
    if deck.ndim != 1 or len(bodies) != 2 or any(b.label != "box" for b in bodies):
        return None
    left, right = sorted(bodies, key=lambda b: b["lower"][0])
    if not np.isclose(left["upper"][0], right["lower"][0], rtol=0, atol=1e-12):
        return None
    return left, right


class RiemannAnswer:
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
        pair = _touching_boxes(deck)
        if pair is None:
            return None
        ids = [materials.index(b["material"]) for b in pair]
        gammas = {float(g) for g in materials.constant("eos", "gamma")[ids]}
        if any(materials.models("eos")[k] != "ideal-gas"
               or materials.models("strength")[k] != "none"
               for k in ids) or len(gammas) != 1:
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

    def errors(self, sim, support=2.0) -> dict:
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


class HugoniotAnswer:
    """The shocked state of a 1D plate impact of two Mie-Grueneisen bodies at the deck's stop
    time, from the Us = c0 + s up Hugoniots.

    Without strength the impact state (up, P) matches the two Hugoniots' pressures at one
    interface velocity (impedance matching).  With elastic-perfectly-plastic strength (equal
    materials only) the interface velocity is half the impact speed by symmetry, and each side
    carries a two-wave structure: an elastic precursor to the Hugoniot elastic limit
    (uniaxial strain eps_HEL = Y/(2 mu), sigma_HEL = (rho0 c0^2 + 4 mu/3) eps_HEL, u_HEL =
    c_L eps_HEL, c_L = sqrt((rho0 c0^2 + 4 mu/3)/rho0)), then the plastic shock to the state
    sigma_xx = P_H(eps) + 2Y/3 on the hydrodynamic Hugoniot P_H(eps) = rho0 c0^2 eps/(1 - s
    eps)^2 (eps = 1 - rho0/rho), with the jump conditions across it (Lagrangian speed D):
    sigma - sigma_HEL = rho0 D (u - u_HEL), eps - eps_HEL = (u - u_HEL)/D (e.g. Meyers 1994,
    Dynamic Behavior of Materials, chapter 7).  Errors: the axial stress sigma_xx = P - S_xx
    (compression positive) and the particle velocity behind the shocks, relative, averaged
    over the middle half of the shocked material on each side of the contact.

    Parameters
    ----------
    flyer, target : dict
        rho0 [g/cm^3], c0 [cm/us], s [1], and (with strength) mu, Y [Mbar] of each body.
    v : float
        Impact speed [cm/us], the flyer's velocity minus the target's.
    v_target : float
        The target's velocity [cm/us].
    x0, t : float
        The initial contact [cm], the time of the comparison [us].
    flyer_left : bool
        Whether the flyer is the left body.
    """

    kind = "flyer-plate Hugoniot state"
    primary = "sigma_xx"

    def __init__(self, flyer, target, v, v_target, x0, t, flyer_left=True):
        from scipy.optimize import brentq
        self.flyer, self.target, self.v, self.x0, self.t = flyer, target, v, x0, t
        self.v_target, self.sign = v_target, (1.0 if flyer_left else -1.0)
        strength = "Y" in flyer
        if strength:
            up = 0.5 * v
            self.sigma, self.shock_speed = self._two_wave(flyer, up)
            self.up = up
        else:
            def mismatch(u):
                return self._p_hydro(target, u) - self._p_hydro(flyer, v - u)
            self.up = brentq(mismatch, 0.0, v)
            self.sigma = self._p_hydro(target, self.up)
            self.shock_speed = target["c0"] + target["s"] * self.up
        flyer_speed = flyer["c0"] + flyer["s"] * (v - self.up) if not strength else self.shock_speed
        # Lagrangian wave speeds on each side, relative to the material ahead of the wave
        self.reach = (flyer_speed * t, self.shock_speed * t)

    @staticmethod
    def _p_hydro(m, u):
        """Hugoniot pressure [Mbar] at particle velocity jump u [cm/us]."""
        return m["rho0"] * (m["c0"] + m["s"] * u) * u

    @staticmethod
    def _two_wave(m, up):
        """sigma_xx [Mbar] and plastic-shock Lagrangian speed [cm/us] behind the two waves."""
        from scipy.optimize import brentq
        rho0, c0, s, mu, y = m["rho0"], m["c0"], m["s"], m["mu"], m["Y"]
        modulus = rho0 * c0 ** 2 + 4.0 * mu / 3.0
        eps_hel = y / (2.0 * mu)
        sigma_hel = modulus * eps_hel
        u_hel = np.sqrt(modulus / rho0) * eps_hel
        if up <= u_hel:
            raise SetupError("the impact stays elastic (below the Hugoniot elastic limit): "
                             "no plastic Hugoniot state to compare with")

        def gap(eps):
            d = (up - u_hel) / (eps - eps_hel)
            return sigma_hel + rho0 * d * (up - u_hel) - (
                rho0 * c0 ** 2 * eps / (1.0 - s * eps) ** 2 + 2.0 * y / 3.0)
        eps = brentq(gap, eps_hel * (1 + 1e-9), min(0.99 / s, 0.99))
        return (rho0 * c0 ** 2 * eps / (1.0 - s * eps) ** 2 + 2.0 * y / 3.0,
                (up - u_hel) / (eps - eps_hel))

    @classmethod
    def from_deck(cls, deck, materials):
        """The answer of a deck that is a 1D plate impact of Mie-Grueneisen bodies, or None."""
        pair = _touching_boxes(deck)
        if pair is None:
            return None
        ids = [materials.index(b["material"]) for b in pair]
        if any(materials.models("eos")[k] != "gruneisen" for k in ids):
            return None
        strengths = {materials.models("strength")[k] for k in ids}
        if not strengths <= {"none", "epp"} or len(strengths) != 1:
            return None
        props = []
        for k in ids:
            m = {key: float(materials.constant("eos", key)[k]) for key in ("rho0", "c0", "s")}
            if strengths == {"epp"}:
                m["mu"] = float(materials.constant("strength", "shear")[k])
                m["Y"] = float(materials.constant("strength", "yield")[k])
            props.append(m)
        if strengths == {"epp"} and ids[0] != ids[1]:
            return None
        velocities = [float(b["velocity"][0]) for b in pair]
        v = velocities[0] - velocities[1]
        if v <= 0:
            return None
        left_is_flyer = abs(velocities[0]) >= abs(velocities[1])
        flyer, target = (props[0], props[1]) if left_is_flyer else (props[1], props[0])
        return cls(flyer, target, v, velocities[1] if left_is_flyer else velocities[0],
                   pair[0]["upper"][0], deck.section("time")["stop"], left_is_flyer)

    def describe(self) -> str:
        return (f"plate impact at {self.v * 1e4:g} m/s: interface velocity jump "
                f"{self.up * 1e4:.6g} m/s, sigma_xx = {self.sigma * 100:.6g} GPa at t = "
                f"{self.t:g} us")

    def errors(self, sim, support=2.0) -> dict:
        """Relative errors of the particle velocity jump and sigma_xx behind the shocks.

        ``support`` (the kernel's support in units of h) is not used: the window, the middle
        half of the shocked material on each side of the contact, is far from every front.
        """
        st = sim.state
        x = st.x[:, 0]
        # the contact moves with the target's velocity plus the jump on the target's side
        contact = self.x0 + (self.v_target + self.sign * self.up) * self.t
        left, right = (self.reach if self.sign > 0 else self.reach[::-1])
        window = (x > contact - 0.5 * left) & (x < contact + 0.5 * right)
        window &= np.abs(x - contact) > 0.125 * min(left, right)
        if not window.any():
            raise SetupError("no particle in the shocked region: refine the resolution")
        u_jump = np.abs(st.v[window, 0] - self.v_target).mean()
        stress = st.p[window].copy()
        deviator = getattr(st, "s", None)
        if deviator is not None and deviator.shape[0] == st.n:
            stress -= deviator[window, 0]
        return {"sigma_xx": float(stress.mean() / self.sigma - 1.0),
                "u_p": float(u_jump / self.up - 1.0)}


#: The known answers, tried in this order.
KNOWN = (RiemannAnswer, HugoniotAnswer)


def known_answer(deck, materials):
    """The known answer of a deck (the first of :data:`KNOWN` that recognises it).

    Raises
    ------
    SetupError
        When no known answer fits the deck, listing the cases that have one.
    """
    for answer in KNOWN:
        found = answer.from_deck(deck, materials)
        if found is not None:
            return found
    kinds = "; ".join(a.kind for a in KNOWN)
    raise SetupError(f"deck {deck.path} has no known answer to converge to (known: {kinds})")
