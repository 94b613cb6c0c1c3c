"""The Sedov-Taylor point blast: the self-similar solution behind the shock, the reference of
the Sedov tests.

An energy E released at t = 0 at a point (line, plane) of a cold ideal gas of density rho0
drives a strong shock to the radius R(t) = xi0 (E t^2 / rho0)^(1/(j+2)), j = 1, 2, 3 for
planar, cylindrical and spherical symmetry (E per unit area, per unit length, total).  With
lam = r / R, D = dR/dt = delta R / t (delta = 2 / (j + 2)), the flow is u = D f(lam),
rho = rho0 g(lam), p = rho0 D^2 h(lam), where f, g, h solve

  (f - lam) g' + g (f' + (j - 1) f / lam) = 0                         (mass)
  (delta - 1) / delta  f + (f - lam) f' + h' / g = 0                   (momentum)
  (f - lam) (h'/h - gamma g'/g) + 2 (delta - 1) / delta = 0            (entropy)

from the strong-shock state f = 2/(gamma+1), g = (gamma+1)/(gamma-1), h = 2/(gamma+1) at
lam = 1 inward; the energy integral E = sigma_j rho0 D^2 R^j int_0^1 (g f^2/2 + h/(gamma-1))
lam^(j-1) dlam (sigma = 2, 2 pi, 4 pi) fixes xi0 = (sigma_j delta^2 I)^(-1/(j+2)).

References: L. I. Sedov (1959), Similarity and Dimensional Methods in Mechanics, chapter IV;
J. R. Kamm & F. X. Timmes (2007), "On efficient generation of numerically robust Sedov
solutions", LA-UR-07-2849 (xi0 = 1.0328 for gamma = 1.4, spherical; 1.0040 cylindrical).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp

__all__ = ["sedov", "shock_radius", "xi0"]

_SYMMETRY = {"planar": 1, "cylindrical": 2, "spherical": 3}
_SIGMA = {1: 2.0, 2: 2.0 * np.pi, 3: 4.0 * np.pi}
#: Inner end of the integration (the profiles are regular towards lam = 0).
_LAM_MIN = 1e-6


def _dimension(symmetry: str) -> int:
    try:
        return _SYMMETRY[symmetry]
    except KeyError:
        raise ValueError(f"symmetry {symmetry!r}; choices: {', '.join(_SYMMETRY)}") from None


def _rates(lam, y, j, gamma):
    """(f', g', h') of the similarity equations at lam (module docstring)."""
    f, g, h = y
    delta = 2.0 / (j + 2.0)
    c = (delta - 1.0) / delta
    w = f - lam
    # g f' + w g' = -(j-1) f g / lam;  w f' + h'/g = -c f;  -gamma w g'/g + w h'/h = -2 c
    a = np.array([[g, w, 0.0], [w, 0.0, 1.0 / g], [0.0, -gamma * w / g, w / h]])
    b = np.array([-(j - 1.0) * f * g / lam, -c * f, -2.0 * c])
    return np.linalg.solve(a, b)


@lru_cache(maxsize=32)
def _profiles(j: int, gamma: float):
    """The dense solution (f, g, h)(lam) on [_LAM_MIN, 1]."""
    y0 = [2.0 / (gamma + 1.0), (gamma + 1.0) / (gamma - 1.0), 2.0 / (gamma + 1.0)]
    sol = solve_ivp(_rates, (1.0, _LAM_MIN), y0, args=(j, gamma), method="LSODA",
                    rtol=1e-10, atol=1e-13, dense_output=True)
    if not sol.success:
        raise RuntimeError(f"Sedov profiles did not integrate: {sol.message}")
    return sol


@lru_cache(maxsize=32)
def _xi0(j: int, gamma: float) -> float:
    sol = _profiles(j, gamma)
    lam = np.linspace(_LAM_MIN, 1.0, 20001)
    f, g, h = sol.sol(lam)
    integrand = (0.5 * g * f * f + h / (gamma - 1.0)) * lam ** (j - 1)
    energy = np.trapezoid(integrand, lam)
    delta = 2.0 / (j + 2.0)
    return float((_SIGMA[j] * delta * delta * energy) ** (-1.0 / (j + 2.0)))


def xi0(symmetry: str, gamma: float = 1.4) -> float:
    """The constant of R = xi0 (E t^2 / rho0)^(1/(j+2)) [1]."""
    return _xi0(_dimension(symmetry), float(gamma))


def shock_radius(t, energy, symmetry: str, gamma: float = 1.4, rho0: float = 1.0):
    """Shock radius [cm] at time t [us] of a blast of energy E [g cm^2/us^2, per unit length
    (cylindrical) or area (planar)] in gas of density rho0 [g/cm^3]."""
    j = _dimension(symmetry)
    return xi0(symmetry, gamma) * (energy * np.asarray(t, float) ** 2 / rho0) ** (1.0 / (j + 2))


def sedov(r, t, energy, symmetry: str, gamma: float = 1.4, rho0: float = 1.0):
    """The exact state at distances r [cm] from the centre at time t > 0 [us].

    Returns
    -------
    dict
        ``rho`` [g/cm^3], ``u`` radial velocity [cm/us], ``p`` [Mbar] (zero ahead of the shock:
        the cold gas) and the shock radius ``R`` [cm].
    """
    j = _dimension(symmetry)
    radius = float(shock_radius(t, energy, symmetry, gamma, rho0))
    speed = 2.0 / (j + 2.0) * radius / t
    r = np.asarray(r, dtype=float)
    lam = np.clip(r / radius, _LAM_MIN, 1.0)
    f, g, h = _profiles(j, float(gamma)).sol(lam)
    inside = r <= radius
    return {"rho": np.where(inside, rho0 * g, rho0), "u": np.where(inside, speed * f, 0.0),
            "p": np.where(inside, rho0 * speed * speed * h, 0.0), "R": radius}
