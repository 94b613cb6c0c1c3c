"""Point evaluators of the compiled core, for tests and post-processing: the EOS, the
strength models, the velocity-gradient operators, the artificial stress and conservative
smoothing applied to given particle data, exactly as the stepping routines form them."""

from __future__ import annotations

import numpy as np

from sphinxpy import _core
from sphinxpy.kernels import kernel_code
from sphinxpy.materials import MaterialTable
from sphinxpy.state import ParticleState

__all__ = ["eos", "strength_point", "viscoplastic_point", "velocity_gradient", "summation_density",
           "mls_gradient", "artificial_stress", "conservative_smoothing"]


def eos(mats: MaterialTable, mat: np.ndarray, rho: np.ndarray, e: np.ndarray):
    """Pressure [Mbar] and sound speed [cm/us] of material indices ``mat``."""
    return _core.eos_evaluate(np.asarray(mat, dtype=np.int32), mats.id("eos"),
                              mats.par("eos").T,
                              np.asarray(rho, dtype=np.float64), np.asarray(e, dtype=np.float64))


def _column(a, n: int, dtype=np.float64) -> np.ndarray:
    """A scalar or array as a contiguous array of n values of the given dtype."""
    return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=dtype), (n,)))


def strength_point(mats: MaterialTable, mat, rho, p, e, eps_p, rate):
    """Shear modulus and yield stress of given particle states, as the core's kicks see them.

    Parameters
    ----------
    mats : MaterialTable
        The material table (strength codes and constants).
    mat : array_like of int
        Material index of each state.
    rho, p, e : array_like
        Density [g/cm^3], pressure [Mbar], specific internal energy [cm^2/us^2].
    eps_p, rate : array_like
        Equivalent plastic strain [1] and its rate [1/us].

    Returns
    -------
    mu, y : ndarray
        Shear modulus and yield stress [Mbar].
    """
    n = max(np.size(a) for a in (mat, rho, p, e, eps_p, rate))
    return _core.strength_point(_column(mat, n, np.int32), mats.id("strength"),
                                mats.par("strength").T,
                                *(_column(a, n) for a in (rho, p, e, eps_p, rate)))


def viscoplastic_point(mats: MaterialTable, mat, s, w_p):
    """Bodner-Partom hardness and plastic-rate invariant of given deviators, as the kicks see them.

    Parameters
    ----------
    mats : MaterialTable
        The material table (strength codes and constants).
    mat : array_like of int
        Material index of each state.
    s : array_like, shape (n, 6)
        Deviatoric stress [Mbar], Voigt order xx, yy, zz, xy, yz, xz.
    w_p : array_like
        Plastic work per unit volume [Mbar].

    Returns
    -------
    z, d2p : ndarray
        Hardness Z [Mbar] and D_2^p = 1/2 D^p:D^p [1/us^2]; both 0 for a
        rate-independent model.
    """
    s = np.atleast_2d(np.asarray(s, dtype=np.float64))
    n = s.shape[0]
    return _core.viscoplastic_point(_column(mat, n, np.int32), mats.id("strength"),
                                    mats.par("strength").T,
                                    np.ascontiguousarray(s).T, _column(w_p, n))


def _vectors(a) -> np.ndarray:
    """(n, 3) vectors as the core's (3, n) view, without a copy when already contiguous."""
    return np.ascontiguousarray(a, dtype=np.float64).T


def _scalars(a) -> np.ndarray:
    """(n,) values as the core's contiguous float64 array."""
    return np.ascontiguousarray(a, dtype=np.float64)


def velocity_gradient(ndim: int, x, v, h, m, rho, renormalise: bool, kernel: str = "cubic"):
    """Velocity gradient of pass 1 on given particles, standard or renormalised.

    Parameters
    ----------
    ndim : int
        Number of dimensions (1, 2 or 3).
    x, v : ndarray, shape (n, 3)
        Positions [cm] and any vector field standing for the velocity [cm/us].
    h, m, rho : ndarray, shape (n,)
        Smoothing lengths [cm], masses [g], densities [g/cm^3] (volumes m/rho).
    renormalise : bool
        Apply the Randles-Libersky correction matrices B_i.
    kernel : str
        The smoothing kernel (a key of :data:`sphinxpy.kernels.KERNELS`).

    Returns
    -------
    gradv : ndarray, shape (n, 3, 3)
        ``gradv[i, a, b]`` = dv^a/dx^b at particle i [1/us].
    bmat : ndarray, shape (n, 3, 3)
        The correction matrices (the identity without ``renormalise``).
    """
    g, b = _core.velocity_gradient(ndim, int(renormalise), _vectors(x), _vectors(v), _scalars(h),
                                   _scalars(m), _scalars(rho), kern=kernel_code(kernel))
    return np.transpose(g, (2, 0, 1)), np.transpose(b, (2, 0, 1))


def summation_density(ndim: int, x, h, m, kernel: str = "cubic") -> np.ndarray:
    """Summation density rho_i = sum_j m_j W_ij (paper eq. 7) of given particles, as pass 1 forms it.

    Parameters
    ----------
    ndim : int
        Number of dimensions (1, 2 or 3).
    x : ndarray, shape (n, 3)
        Positions [cm].
    h, m : ndarray, shape (n,)
        Smoothing lengths [cm] and masses [g].
    kernel : str
        The smoothing kernel (a key of :data:`sphinxpy.kernels.KERNELS`).

    Returns
    -------
    rho : ndarray, shape (n,)
        Density [g/cm^ndim] (the units of m over those of x^ndim).
    """
    return _core.summation_density(ndim, kernel_code(kernel), _vectors(x), _scalars(h),
                                   _scalars(m))


def mls_gradient(ndim: int, x, v, h, order: int = 1, kernel: str = "cubic"):
    """MLS velocity gradient of pass 1 (eqs. 24-29) on given particles, and checks of its shape functions.

    Parameters
    ----------
    ndim : int
        Number of dimensions (1, 2 or 3).
    x, v : ndarray, shape (n, 3)
        Positions [cm] and any vector field standing for the velocity [cm/us].
    h : ndarray, shape (n,)
        Smoothing lengths [cm].
    order : int
        Requested basis order (1 linear, 2 quadratic).
    kernel : str
        The smoothing kernel (a key of :data:`sphinxpy.kernels.KERNELS`).

    Returns
    -------
    gradv : ndarray, shape (n, 3, 3)
        ``gradv[i, a, b]`` = dv^a/dx^b at particle i [1/us].
    phisum : ndarray, shape (n,)
        sum_j phi_j(x_i), self included (1 for a partition of unity).
    gphisum : ndarray, shape (n, 3)
        sum_j grad phi_j(x_i) [1/cm] (0 for a partition of unity).
    used : ndarray of int, shape (n,)
        Basis order each particle got after the fallback (order, ..., 0).
    """
    g, phisum, gphisum, used = _core.mls_gradient(ndim, int(order), _vectors(x), _vectors(v),
                                                  _scalars(h), kern=kernel_code(kernel))
    return np.transpose(g, (2, 0, 1)), phisum, gphisum.T, used


def artificial_stress(ndim: int, rho, p, s, epsilon: float):
    """Monaghan's artificial stress R_i of given states, as the core forms it before the pair pass.

    Parameters
    ----------
    ndim : int
        Number of dimensions (only the ndim x ndim block of sigma is used).
    rho, p : array_like, shape (n,)
        Density [g/cm^3] and pressure [Mbar].
    s : array_like, shape (n, 6)
        Deviatoric stress [Mbar], Voigt order xx, yy, zz, xy, yz, xz.
    epsilon : float
        Strength of the artificial stress.

    Returns
    -------
    r : ndarray, shape (n, 6)
        R_i [cm^5/(g us^2)] in Voigt order: -epsilon times the tensile
        principal part of sigma_i/rho_i^2.
    """
    rho = np.ascontiguousarray(rho, dtype=np.float64)
    s = np.ascontiguousarray(np.broadcast_to(np.asarray(s, dtype=np.float64), (rho.size, 6)))
    return _core.artificial_stress_point(int(ndim), rho, np.ascontiguousarray(p, dtype=np.float64),
                                         s.T, float(epsilon)).T


def conservative_smoothing(st: ParticleState, ndim: int, alpha: float,
                           kernel: str = "cubic") -> None:
    """Apply one conservative-smoothing pass to ``st.v``, ``st.e`` and ``st.s``, in place.

    The pass the core makes after each step's second kick
    (``fortran/sph_smoothing.f90``), here with an exact neighbour list of the
    given positions (the kernel's support).

    Parameters
    ----------
    st : ParticleState
        Positions [cm], masses [g], densities [g/cm^3], smoothing lengths [cm]
        and materials are read; velocity [cm/us], specific internal energy
        [cm^2/us^2] and (with strength) deviatoric stress [Mbar]
        are smoothed.
    ndim : int
        Number of dimensions (kernel normalisation).
    alpha : float
        Smoothing coefficient, 0 < alpha <= 1.
    kernel : str
        The smoothing kernel (a key of :data:`sphinxpy.kernels.KERNELS`).
    """
    _core.conservative_smoothing_point(int(ndim), float(alpha), st.x.T, st.m, st.rho, st.h,
                                       st.mat, st.v.T, st.e, st.s.T, kern=kernel_code(kernel))
