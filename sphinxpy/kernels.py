"""The smoothing kernels of the Fortran core (``fortran/kernel/kernels.f90``): their names
and codes, their constants, their values, and their sums on a particle lattice.

Every kernel is ``W(r, h) = sigma_d h^-d f(r/h)`` with support ``r < R h``; each keeps the
h of its usual convention (R = 2 for the cubic and the Wendlands, 3 for the quintic), so the
same h/dx is not the same resolution for two kernels.  Dehnen & Aly (2012, MNRAS 425, 1068)
compare kernels at equal standard deviation, :func:`standard_deviation`; docs/kernels.md
tabulates it with the lattice errors of :func:`lattice_errors`.

These wrappers call the core's test probes (``fortran/api/api_kernels.f90``); the pair loops
call the Fortran module directly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import integrate

from . import _core
from .errors import CoreError
from .physics.hydro import KERNELS

__all__ = ["KERNELS", "KernelConstants", "LatticeErrors", "kernel_code", "constants", "shape",
           "values", "standard_deviation", "lattice_errors"]

_SHELL = {1: lambda r: 2.0, 2: lambda r: 2.0 * np.pi * r, 3: lambda r: 4.0 * np.pi * r * r}


@dataclass(frozen=True)
class KernelConstants:
    """Constants of one kernel in one dimension."""

    normalisation: float   # sigma_d of W = sigma_d h^-d f(q) [1]
    support: float         # support radius R in units of h [1]
    gradient_norm: float   # h int |grad W| dV [1]


@dataclass(frozen=True)
class LatticeErrors:
    """Sums of a kernel about an interior particle of a cubic lattice."""

    density: float         # dx^d sum_j W_ij / 1 - 1: relative error of the summation density [1]
    gradient: float        # SPH gradient of a linear field over its exact value, minus 1 [1]
    neighbours: int        # particles j != i inside the support


def kernel_code(kernel: str) -> int:
    """The core's integer code of a kernel name (a key of :data:`KERNELS`).

    Raises
    ------
    CoreError
        For a name that is not a kernel, with the valid names.
    """
    try:
        return KERNELS[kernel]
    except KeyError:
        raise CoreError(f"unknown kernel {kernel!r}; choose one of {', '.join(KERNELS)}") from None


def _checked_ndim(ndim: int) -> int:
    """ndim itself if it is 1, 2 or 3; else a CoreError."""
    if ndim not in (1, 2, 3):
        raise CoreError(f"kernels are defined in 1, 2 or 3 dimensions, not {ndim!r}")
    return ndim


def constants(kernel: str, ndim: int) -> KernelConstants:
    """Normalisation sigma_d, support radius R [h] and h int |grad W| dV of a kernel in ndim dimensions."""
    _, norm, support, grad_norm = _core.kernels_constants(kernel_code(kernel), _checked_ndim(ndim))
    return KernelConstants(norm, support, grad_norm)


def shape(kernel: str, q, ndim: int) -> tuple[np.ndarray, np.ndarray]:
    """Dimensionless shape f(q) and its derivative df/dq at q = r/h [1] (W = sigma_d h^-d f).

    Parameters
    ----------
    kernel : str
        A key of :data:`KERNELS`.
    q : array_like
        Distances in units of the smoothing length [1].
    ndim : int
        Number of dimensions (the Wendland functions differ in 1D).
    """
    q = np.ascontiguousarray(q, dtype=np.float64).ravel()
    return _core.kernels_shape(kernel_code(kernel), _checked_ndim(ndim), q)


def values(kernel: str, r, h, ndim: int) -> tuple[np.ndarray, np.ndarray]:
    """Kernel W(r, h) [1/cm^ndim] and its radial derivative dW/dr [1/cm^(ndim+1)].

    Parameters
    ----------
    kernel : str
        A key of :data:`KERNELS`.
    r : array_like
        Distances [cm].
    h : array_like or float
        Smoothing lengths [cm], broadcast against r.
    ndim : int
        Number of dimensions.
    """
    r, h = np.broadcast_arrays(np.asarray(r, dtype=np.float64), np.asarray(h, dtype=np.float64))
    return _core.kernels_values(kernel_code(kernel), _checked_ndim(ndim),
                                np.ascontiguousarray(r).ravel(), np.ascontiguousarray(h).ravel())


def standard_deviation(kernel: str, ndim: int) -> float:
    """The kernel's standard deviation sigma in units of h, sigma^2 = (1/d) int r^2 W dV.

    Two kernels resolve alike at equal sigma (Dehnen & Aly 2012): kernel B matches kernel A at
    h_B = h_A standard_deviation(A) / standard_deviation(B).  By quadrature of the core's kernel
    (relative accuracy about 1e-12).
    """
    support = constants(kernel, ndim).support
    moment = integrate.quad(lambda q: _SHELL[ndim](q) * q * q * values(kernel, [q], 1.0, ndim)[0][0],
                            0.0, support, points=np.arange(1.0, support), epsabs=0.0, epsrel=1e-13,
                            limit=200)[0]
    return float(np.sqrt(moment / ndim))


def lattice_errors(kernel: str, ndim: int, h_over_dx: float) -> LatticeErrors:
    """Summation-density and linear-gradient errors of a kernel at an interior lattice particle.

    On a cubic lattice of spacing dx and density rho_0 (masses m = rho_0 dx^d, volumes
    V = dx^d), the particle at the origin sees every lattice point inside its support with the
    same h.  Its summation density sum_j m_j W_ij (self term included, paper eq. 7) is compared
    with rho_0, and its SPH gradient sum_j V_j f_j grad_i W_ij of the field f = x with the exact
    gradient 1.  The kernel values come from the core.

    Parameters
    ----------
    kernel : str
        A key of :data:`KERNELS`.
    ndim : int
        Number of dimensions.
    h_over_dx : float
        Smoothing length over lattice spacing [1] (the deck's h_factor on a lattice).
    """
    reach = constants(kernel, ndim).support * h_over_dx
    span = np.arange(-int(np.ceil(reach)), int(np.ceil(reach)) + 1, dtype=np.float64)
    offsets = np.stack(np.meshgrid(*[span] * ndim, indexing="ij"), axis=-1).reshape(-1, ndim)
    r = np.sqrt(np.sum(offsets**2, axis=1))
    inside = r < reach
    offsets, r = offsets[inside], r[inside]
    w, dwdr = values(kernel, r, h_over_dx, ndim)
    away = r > 0.0
    # grad_i W_ij = (x_i - x_j)/r dW/dr with x_i = 0, and f_j = x_j: the x-component
    gradient = -np.sum(offsets[away, 0] ** 2 / r[away] * dwdr[away])
    return LatticeErrors(float(np.sum(w) - 1.0), float(gradient - 1.0), int(np.count_nonzero(away)))
