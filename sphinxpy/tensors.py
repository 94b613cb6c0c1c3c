"""Symmetric tensors in Voigt order (xx, yy, zz, xy, yz, xz), as the particle arrays hold them."""

import numpy as np

__all__ = ["von_mises", "total_stress", "principal_values", "matrices"]


def von_mises(voigt: np.ndarray) -> np.ndarray:
    """Von Mises equivalent sqrt(3 J2) of symmetric tensors (n, 6), J2 of their deviator.

    For a deviatoric stress S this is sqrt(3 J) with J = S:S/2 (paper eq. 16); the
    principal-difference form used here holds for any symmetric tensor (a full stress too).
    """
    xx, yy, zz, xy, yz, xz = np.asarray(voigt).T
    return np.sqrt(0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
                   + 3.0 * (xy ** 2 + yz ** 2 + xz ** 2))


def total_stress(p: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Total stress sigma = -p I + S (n, 6) [Mbar] (paper eq. 9's sigma, tension positive)
    of pressures p (n,) and deviatoric stresses S (n, 6) [Mbar]."""
    sigma = np.array(s, dtype=float, copy=True)
    sigma[:, :3] -= np.asarray(p)[:, None]
    return sigma


def matrices(voigt: np.ndarray) -> np.ndarray:
    """The (n, 3, 3) symmetric matrices of Voigt tensors (n, 6)."""
    v = np.asarray(voigt, dtype=float)
    xx, yy, zz, xy, yz, xz = v.T
    return np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1),
                     np.stack([xz, yz, zz], -1)], -2)


def principal_values(voigt: np.ndarray) -> np.ndarray:
    """Principal values (eigenvalues) of symmetric tensors (n, 6), largest first (n, 3)."""
    return np.linalg.eigvalsh(matrices(voigt))[:, ::-1]
