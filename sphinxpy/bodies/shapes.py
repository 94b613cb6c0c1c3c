"""Shapes of bodies: box, ball, shell, cylinder (or tube), rod with a hemispherical nose,
cone (or frustum), each placed by a frame (translation and rotation).

Every shape is a 3D region given in its own local frame; a 2D body is the slice z = 0 of
it (a ball gives a disc, a cylinder with its axis in the plane a rectangle, a cone a
triangle or trapezoid, a rod a rectangle with a half-disc), a 1D body the slice along x.
``volume(ndim)`` is the exact measure of that slice: length in 1D [cm], area in 2D
[cm^2], volume in 3D [cm^3].  Points are always ``(k, 3)`` arrays [cm], zero in the
coordinates beyond the deck's dimension.  All work is vectorised numpy.

Local frames: a box spans [0, size] (its lattice starts at the lower corner); every other
shape is centred on the local origin, with its axis (cylinder, rod, cone) along local +x
from x = -length/2 (base, tail) to x = +length/2 (tip, nose).
"""

from __future__ import annotations

from math import gamma, pi

import numpy as np

__all__ = ["Frame", "Shape", "Primitive", "Box", "Ball", "Shell", "Cylinder", "Rod", "Cone",
           "ball_measure"]


def ball_measure(ndim: int, radius: float) -> float:
    """Exact measure [cm^ndim] of the ball of a radius [cm] in ndim dimensions (inf when it
    exceeds the floating-point range: the particle-count guard then refuses the body)."""
    with np.errstate(over="ignore"):
        return float(pi ** (ndim / 2) / gamma(ndim / 2 + 1) * np.float64(radius) ** ndim)


def _pad(vector) -> np.ndarray:
    """A vector of up to 3 components [any unit] as a 3-vector padded with zeros."""
    out = np.zeros(3)
    out[:np.size(vector)] = vector
    return out


class Frame:
    """Placement of a local frame: x_world = origin + pivot + R (x_local - pivot).

    Parameters
    ----------
    origin : array_like, shape (<= 3,)
        World position of the local origin [cm].
    rotation : ndarray, shape (3, 3), or None
        Rotation matrix acting on column vectors; None: no rotation (x_world = origin +
        x_local, exactly in floating point).
    pivot : array_like, shape (<= 3,)
        Local point the rotation turns about [cm] (a box turns about its centre).
    """

    def __init__(self, origin, rotation=None, pivot=(0.0,)):
        self.origin, self.pivot = _pad(origin), _pad(pivot)
        self.rotation = None if rotation is None else np.asarray(rotation, dtype=float)

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """World coordinates [cm] of local points (k, 3) [cm]."""
        if self.rotation is None:
            return points + self.origin
        return self.origin + self.pivot + (points - self.pivot) @ self.rotation.T

    def to_local(self, points: np.ndarray) -> np.ndarray:
        """Local coordinates [cm] of world points (k, 3) [cm]."""
        if self.rotation is None:
            return points - self.origin
        return (points - self.origin - self.pivot) @ self.rotation + self.pivot


class Shape:
    """A region of space: ``contains(points)``, ``bounds(ndim)``, ``corners(ndim)`` and
    ``volume(ndim)`` (the measure of the ndim slice [cm^ndim]); see also
    :mod:`sphinxpy.bodies.csg` for unions, intersections and differences."""

    #: Whether the region is convex (a ball, box, cylinder, rod, cone; not a shell or tube).
    convex = False

    def bounds(self, ndim: int = 3):
        """World axis-aligned box (lower (3,), upper (3,)) [cm] holding the ndim slice."""
        corners = self.corners(ndim)
        return corners.min(axis=0), corners.max(axis=0)


class Primitive(Shape):
    """A shape given in its own local frame and placed by a :class:`Frame`.

    Subclasses define ``local_contains``, ``local_bounds``, ``volume`` and ``thickness``
    in the local frame, and which local axes a lattice fits exactly (``fitted``: the
    box faces, the flat ends of a cylinder).
    """

    convex = True

    def fitted(self, ndim: int) -> tuple:
        """Per local axis: whether a lattice is fitted to [lower, upper] of the local
        bounds (spacing adjusted so flat faces are filled exactly) rather than centred
        on the local origin."""
        return (False,) * ndim

    def __init__(self, frame: Frame):
        self.frame = frame

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Whether each world point (k, 3) [cm] lies in the closed region: bool (k,)."""
        return self.local_contains(self.frame.to_local(np.asarray(points, dtype=float)))

    def corners(self, ndim: int) -> np.ndarray:
        """World positions (2^ndim, 3) [cm] of the corners of the local bounding box of
        the ndim-dimensional slice (a region that holds the shape)."""
        lo, hi = self.local_bounds()
        grids = np.meshgrid(*[(lo[i], hi[i]) for i in range(ndim)], indexing="ij")
        local = np.zeros((2 ** ndim, 3))
        local[:, :ndim] = np.stack([g.ravel() for g in grids], axis=1)
        return self.frame.to_world(local)


class Box(Primitive):
    """Rectangular box spanning [0, size] locally (a rectangle in 2D, a segment in 1D).

    Parameters
    ----------
    size : array_like, shape (ndim,)
        Edge lengths [cm], > 0.
    frame : Frame
        Placement; a deck box has origin = lower corner and pivot = size / 2.
    """

    def fitted(self, ndim):
        return (True,) * ndim

    def __init__(self, size, frame: Frame):
        super().__init__(frame)
        self.size = _pad(size)

    def local_contains(self, p):
        return np.all((p >= 0.0) & (p <= self.size), axis=1)

    def local_bounds(self):
        return np.zeros(3), self.size.copy()

    def volume(self, ndim):
        """Exact measure: product of the first ndim edge lengths [cm^ndim]."""
        return float(np.prod(self.size[:ndim]))

    def thickness(self, ndim):
        """Smallest edge [cm]."""
        return float(self.size[:ndim].min())


class Ball(Primitive):
    """Ball |x| <= radius (a disc in 2D, a segment in 1D), centred on the local origin."""

    def __init__(self, radius: float, frame: Frame):
        super().__init__(frame)
        self.radius = float(radius)

    def local_contains(self, p):
        return np.einsum("ij,ij->i", p, p) <= self.radius * self.radius

    def local_bounds(self):
        return np.full(3, -self.radius), np.full(3, self.radius)

    def volume(self, ndim):
        """Exact measure of the ball [cm^ndim]: 2R, pi R^2, 4/3 pi R^3."""
        return ball_measure(ndim, self.radius)

    def thickness(self, ndim):
        """Diameter [cm]."""
        return 2.0 * self.radius


class Shell(Primitive):
    """Shell inner <= |x| <= outer: an annulus (ring) in 2D, two segments in 1D."""

    convex = False

    def __init__(self, inner: float, outer: float, frame: Frame):
        super().__init__(frame)
        self.inner, self.outer = float(inner), float(outer)

    def local_contains(self, p):
        r2 = np.einsum("ij,ij->i", p, p)
        return (r2 <= self.outer * self.outer) & (r2 >= self.inner * self.inner)

    def local_bounds(self):
        return np.full(3, -self.outer), np.full(3, self.outer)

    def volume(self, ndim):
        """Exact measure of the shell [cm^ndim]: ball(outer) - ball(inner)."""
        return ball_measure(ndim, self.outer) - ball_measure(ndim, self.inner)

    def thickness(self, ndim):
        """Wall thickness outer - inner [cm]."""
        return self.outer - self.inner


class _Axial(Primitive):
    """A solid of revolution about local x, from x = -length/2 to +length/2."""

    def fitted(self, ndim):
        """The length, and in 2D the diameter too (flat ends; flat sides in 2D)."""
        return (True, True) if ndim == 2 else (True,) + (False,) * (ndim - 1)

    def __init__(self, length: float, frame: Frame):
        super().__init__(frame)
        self.length = float(length)

    @staticmethod
    def _radial2(p):
        return p[:, 1] * p[:, 1] + p[:, 2] * p[:, 2]

    def _along(self, p):
        half = 0.5 * self.length
        return (p[:, 0] >= -half) & (p[:, 0] <= half)

    def local_bounds(self):
        r, half = self.outer_radius(), 0.5 * self.length
        return np.array([-half, -r, -r]), np.array([half, r, r])


class Cylinder(_Axial):
    """Cylinder of a radius and length about local x; a tube if inner_radius > 0.

    In 2D it is the rectangle length x 2 radius (two strips for a tube), in 1D the
    segment of the length (empty for a tube).
    """

    def __init__(self, radius: float, length: float, frame: Frame, inner_radius: float = 0.0):
        super().__init__(length, frame)
        self.radius, self.inner_radius = float(radius), float(inner_radius)
        self.convex = self.inner_radius == 0.0

    def outer_radius(self):
        return self.radius

    def local_contains(self, p):
        rho2 = self._radial2(p)
        return (self._along(p) & (rho2 <= self.radius * self.radius)
                & (rho2 >= self.inner_radius * self.inner_radius))

    def volume(self, ndim):
        """Exact measure [cm^ndim]: L, 2 (R - Ri) L, pi (R^2 - Ri^2) L."""
        if ndim == 1:
            return self.length if self.inner_radius == 0.0 else 0.0
        return self.length * (ball_measure(ndim - 1, self.radius)
                              - ball_measure(ndim - 1, self.inner_radius))

    def thickness(self, ndim):
        """Smallest of the length and the (wall) diameter [cm]."""
        wall = (self.radius - self.inner_radius if self.inner_radius > 0
                else 2.0 * self.radius)
        return min(self.length, wall) if ndim > 1 else self.length


class Rod(_Axial):
    """Rod of a radius with a hemispherical nose: total length tail to tip, nose at +x.

    The cylindrical part runs from x = -length/2 to length/2 - radius, the nose is the
    half ball of the radius centred at x = length/2 - radius (length >= radius).
    """

    def __init__(self, radius: float, length: float, frame: Frame):
        super().__init__(length, frame)
        self.radius = float(radius)

    def outer_radius(self):
        return self.radius

    def local_contains(self, p):
        joint = 0.5 * self.length - self.radius
        r2 = self.radius * self.radius
        rho2 = self._radial2(p)
        body = (p[:, 0] <= joint) & (rho2 <= r2)
        nose = (p[:, 0] > joint) & ((p[:, 0] - joint) ** 2 + rho2 <= r2)
        return self._along(p) & (body | nose)

    def volume(self, ndim):
        """Exact measure [cm^ndim]: L; 2R (L - R) + pi R^2 / 2; pi R^2 (L - R) + 2/3 pi R^3."""
        if ndim == 1:
            return self.length
        return ((self.length - self.radius) * ball_measure(ndim - 1, self.radius)
                + 0.5 * ball_measure(ndim, self.radius))

    def thickness(self, ndim):
        """Smallest of the length and the diameter [cm]."""
        return min(self.length, 2.0 * self.radius) if ndim > 1 else self.length


class Cone(_Axial):
    """Cone or frustum: radius at the base (x = -length/2), tip_radius at x = +length/2.

    In 2D a triangle (tip_radius = 0) or trapezoid, in 1D the segment of the length.
    """

    def __init__(self, radius: float, tip_radius: float, length: float, frame: Frame):
        super().__init__(length, frame)
        self.radius, self.tip_radius = float(radius), float(tip_radius)

    def outer_radius(self):
        return max(self.radius, self.tip_radius)

    def local_contains(self, p):
        fraction = p[:, 0] / self.length + 0.5
        r = self.radius + (self.tip_radius - self.radius) * fraction
        return self._along(p) & (self._radial2(p) <= r * r)

    def volume(self, ndim):
        """Exact measure [cm^ndim]: L; L (R + r); pi L (R^2 + R r + r^2) / 3."""
        big, small = self.radius, self.tip_radius
        if ndim == 1:
            return self.length
        if ndim == 2:
            return self.length * (big + small)
        return pi * self.length * (big * big + big * small + small * small) / 3.0

    def thickness(self, ndim):
        """Smallest of the length and the base (or larger end) diameter [cm]."""
        return min(self.length, 2.0 * self.outer_radius()) if ndim > 1 else self.length
