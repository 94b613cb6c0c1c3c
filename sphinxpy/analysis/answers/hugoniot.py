"""The shocked state of a 1D plate impact of Mie-Grueneisen bodies, from the Us = c0 + s up
Hugoniots (impedance matching; with elastic-perfectly-plastic strength the elastic precursor
and the plastic shock).  Errors: sigma_xx and the particle velocity behind the shocks.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.analysis.answers.base import KnownAnswer, touching_materials
from sphinxpy.errors import SetupError

__all__ = ["HugoniotAnswer"]


class HugoniotAnswer(KnownAnswer):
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
        found = touching_materials(deck, materials, "gruneisen")
        if found is None:
            return None
        pair, ids = found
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

    def errors(self, sim, support=2.0, record=None) -> dict:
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
