"""Hydrodynamics: the particles themselves, the density and smoothing-length modes, the
time step (paper eqs. 1-11).

Every run has this package: positions, velocities, specific energies, densities, smoothing
lengths, masses, materials and bodies, their time rates (eqs. 8, 10, 1), the neighbour-list
reference positions, and the derived pressure, sound speed, velocity divergence and curl,
signal speed and neighbour count.  It votes on the time step with the Courant limit
h / v_sig and the acceleration limit sqrt(h / |a|).
"""

from __future__ import annotations

import math

import numpy as np

from sphinxpy.keywords import POSITIVE, Param, Range, Section
from sphinxpy.physics.registry import Control, Field, Package

#: The smoothing kernels and their codes in fortran/kernel/kernels.f90 (kern_*); each keeps
#: its usual h convention (docs/kernels.md).
KERNELS = {
    "cubic": 0,          # W4 cubic B-spline (Monaghan & Lattanzio 1985), support 2h
    "quintic": 1,        # M6 quintic B-spline (Price 2012), support 3h
    "wendland-c2": 2,    # Wendland (1995) C2, normalised as Dehnen & Aly (2012), support 2h
    "wendland-c4": 3,    # Wendland C4, support 2h
    "wendland-c6": 4,    # Wendland C6, support 2h
}
#: The deck's default kernel, and each kernel's default h/dx (resolution h_over_dx), chosen
#: from measured error against cost (docs/accuracy.md): the quintic at h = 1.1 dx converges at
#: first order on every shock tube with the smallest errors per unit of cost; the cubic needs
#: h = 2 dx to converge (at the traditional 1.5 dx its lattice gradient is 1.2% off in 1D and
#: Sod converges at order 0.5); the Wendland kernels need larger h for the same lattice error.
#: Materials whose density and pressure limits the per-step watchdog checks carry (the
#: ``watch`` control; sphinxpy.run.watchdog): beyond them only the check between calls.
WATCH_MATERIALS = 16
#: The ``watch`` control: on, particle checks on, lowest e [cm^2/us^2], energy reference
#: [g cm^2/us^2], energy tolerance [g cm^2/us^2], number of materials carried, then per
#: material the highest density [g/cm^3] and the lowest pressure [Mbar].
WATCH_WIDTH = 6 + 2 * WATCH_MATERIALS
DEFAULT_KERNEL = "quintic"
KERNEL_H_OVER_DX = {"cubic": 2.0, "quintic": 1.1, "wendland-c2": 2.0, "wendland-c4": 1.8,
                    "wendland-c6": 2.2}
#: The most neighbours per particle a deck may ask for through h_over_dx: 20,000 is a reach
#: of 17 dx in 3D, 80 dx in 2D and 10,000 dx in 1D, far beyond any useful smoothing.
MAX_NEIGHBOURS = 20_000

TIME = Section("time", "Time stepping.", required=True, params=(
    Param("stop", "real", "End time of the run.", dimension="time", range=POSITIVE,
          required=True, example="0.2"),
    Param("cfl", "real", "Courant number of the time-step control.", default=0.3,
          range=Range(0.0, 1.0, lo_open=True)),
    Param("dt_initial", "real", "First time step.", dimension="time", range=POSITIVE,
          default_doc="automatic", example="1e-4"),
    Param("dt_min", "real", "Time-step floor; a run whose step falls below it stops as "
          "collapsed.", default=1e-12, dimension="time", range=POSITIVE),
    Param("max_steps", "int", "Maximum number of time steps.", default=100000000,
          range=Range(lo=1)),
))

HYDRO = Section("hydro", "SPH hydrodynamics options.", params=(
    Param("density", "choice", "summation: rho = sum m W (paper eq. 7); continuity: "
          "d rho/dt = -rho div v (eq. 1).", default="summation",
          choices=("summation", "continuity")),
    Param("smoothing", "choice", "density: h = eta (m/rho)^(1/d); rate: dh/dt = (h/d) div v; "
          "fixed: constant h.", default="density", choices=("density", "rate", "fixed")),
    Param("kernel", "choice", "Smoothing kernel of every pair sum: cubic B-spline (support "
          "2h), quintic B-spline (support 3h), Wendland C2, C4, C6 (support 2h). Each keeps "
          "its own h convention, so h_over_dx does not carry over between kernels "
          "(docs/kernels.md); the default h_over_dx is the kernel's (cubic 2.0, quintic 1.1, "
          "Wendland C2 2.0, C4 1.8, C6 2.2; docs/accuracy.md).", default=DEFAULT_KERNEL,
          choices=tuple(KERNELS)),
))


def _domain(deck):
    """Lower and upper corner of the deck's domain box [cm] (unbounded where not given)."""
    dom = deck.section("domain")
    box = [-1e300] * 3 + [1e300] * 3
    if dom["lower"] is not None:
        box[:deck.ndim] = dom["lower"]
    if dom["upper"] is not None:
        box[3:3 + deck.ndim] = dom["upper"]
    return tuple(box)


def _lattice_volume_factor(deck):
    """1 + eps [1]: a particle's volume over m/rho, for h = eta ((1 + eps) m/rho)^(1/d).

    With summation density the masses of a body are rho V / (1 + eps), eps the kernel's lattice
    error at h/dx = eta (sphinxpy.run.setup), so m/rho is V/(1 + eps), not the volume V = dx^d;
    h from m/rho alone would shrink by (1 + eps)^(-1/d) at the first step, and the summation
    density with it.  The factor is the cubic lattice's (sphinxpy.kernels.lattice_errors); with
    the continuity equation the masses are rho V and it is 1."""
    from sphinxpy.kernels import lattice_errors
    if deck.section("hydro")["density"] != "summation":
        return 1.0
    kernel, eta = deck.section("hydro")["kernel"], deck.section("resolution")["h_over_dx"]
    return 1.0 + lattice_errors(kernel, deck.ndim, eta).density


def _check_resolution(deck):
    """Refuse an h_over_dx at which a particle of a lattice has no neighbour (the support
    R h of the deck's kernel within the spacing dx) or more than MAX_NEIGHBOURS (the
    support's volume in units of dx^d); warn below 1, where its sums have few terms."""
    import warnings

    from sphinxpy import kernels
    from sphinxpy.errors import DeckError, SetupWarning
    res = deck.section("resolution")
    eta = res["h_over_dx"]
    support = kernels.constants(deck.section("hydro")["kernel"], deck.ndim).support
    if support * eta <= 1.0:
        raise DeckError(f"resolution: h_over_dx = {eta:g} leaves every particle without a "
                        f"neighbour (the kernel reaches {support:g} h = {support * eta:g} dx, "
                        "not the next particle at dx)", *res.site_of("h_over_dx"), "h_over_dx",
                        f"use h_over_dx = {KERNEL_H_OVER_DX[deck.section('hydro')['kernel']]:g}, the "
                        "kernel's default")
    neighbours = math.pi ** (deck.ndim / 2) / math.gamma(deck.ndim / 2 + 1) * (support * eta) ** deck.ndim
    if neighbours > MAX_NEIGHBOURS:
        raise DeckError(f"resolution: h_over_dx = {eta:g} gives about {neighbours:.3g} neighbours "
                        f"per particle in {deck.ndim}d (the kernel reaches {support * eta:.3g} dx), "
                        f"more than {MAX_NEIGHBOURS} that any SPH sum needs", *res.site_of("h_over_dx"),
                        "h_over_dx", f"use h_over_dx = "
                        f"{KERNEL_H_OVER_DX[deck.section('hydro')['kernel']]:g}, the kernel's "
                        "default (a smoother field wants a smaller dx, not a wider kernel)")
    if eta < 1.0:
        reach = np.arange(-int(support * eta) - 1, int(support * eta) + 2)
        grid = np.meshgrid(*[reach] * deck.ndim, indexing="ij")
        count = int(np.sum(sum(g ** 2 for g in grid) < (support * eta) ** 2)) - 1
        warnings.warn(f"resolution: h_over_dx = {eta:g} gives {count} neighbours per particle "
                      f"on a cubic lattice in {deck.ndim}d, too few for accurate SPH sums; "
                      "1.2 to 1.5 is usual", SetupWarning, stacklevel=2)


_F = Field
PACKAGE = Package(
    "hydro", "Particles, density and smoothing length, the hydrodynamic rates, the time step.",
    sections=(TIME, HYDRO),
    fields=(
        _F("id", 1, "i8", description="persistent particle id (0-based, deck order at set-up)",
           role="constant", output="id"),
        _F("x", 3, dimension="length", description="position", transform="vector",
           check="finite"),
        _F("v", 3, dimension="velocity", description="velocity", output="velocity",
           transform="vector", check="finite"),
        _F("e", dimension="specific_energy", description="specific internal energy",
           output="internal_energy", check="finite"),
        _F("rho", dimension="density", description="density", output="density",
           check="positive"),
        _F("h", dimension="length", description="smoothing length", output="smoothing_length",
           check="positive"),
        _F("m", dimension="mass", description="particle mass", role="constant", output="mass"),
        _F("mat", 1, "i4", description="material index (0-based, deck order)", role="constant",
           output="material"),
        _F("body", 1, "i4", description="body index (0-based, deck order)", role="constant",
           output="body"),
        _F("a", 3, dimension="acceleration", description="acceleration (eq. 8)",
           transform="vector", rate_of="v", check="finite"),
        _F("dedt", dimension="specific_power", description="specific heating rate (eq. 10)",
           rate_of="e", check="finite"),
        _F("drhodt", dimension="density_rate", description="density rate (eq. 1)",
           rate_of="rho", integrated_if="continuity"),
        _F("dhdt", dimension="velocity", description="smoothing-length rate", rate_of="h",
           integrated_if="h_rate"),
        _F("x0", 3, dimension="length", description="positions the neighbour list was built "
           "from", transform="vector"),
        _F("h0", dimension="length", description="smoothing lengths the neighbour list was "
           "built from"),
        _F("p", dimension="pressure", description="pressure", role="derived", output="pressure",
           check="finite"),
        _F("cs", dimension="velocity", description="sound speed", role="derived",
           output="sound_speed"),
        _F("divv", dimension="rate", description="velocity divergence", role="derived",
           output="div_v"),
        _F("curlv", dimension="rate", description="magnitude of the velocity curl",
           role="derived"),
        _F("vsig", dimension="velocity", description="signal speed of the Courant limit",
           role="derived", check="finite"),
        _F("nneigh", 1, "i4", description="neighbour count", role="derived",
           output="neighbours"),
    ),
    controls=(
        Control("ndim", "int", 1, "number of space dimensions", from_deck=lambda d: d.ndim),
        Control("density", "choice", "summation", "density from eq. 7 or eq. 1",
                codes={"summation": 0, "continuity": 1},
                from_deck=lambda d: d.section("hydro")["density"]),
        Control("continuity", "bool", doc="the density follows eq. 1 (integrated)",
                derive=lambda c: c["density"] == "continuity"),
        Control("kernel", "choice", "cubic", "smoothing kernel of the pair sums", codes=KERNELS,
                from_deck=lambda d: d.section("hydro")["kernel"]),
        Control("h_mode", "choice", "density", "how h evolves",
                codes={"fixed": 0, "density": 1, "rate": 2},
                from_deck=lambda d: d.section("hydro")["smoothing"]),
        Control("h_rate", "bool", doc="h follows dh/dt = (h/d) div v (integrated)",
                derive=lambda c: c["h_mode"] == "rate"),
        Control("h_factor", "real", 1.5, "eta in h = eta (m/rho)^(1/d)",
                from_deck=lambda d: d.section("resolution")["h_over_dx"]),
        Control("h_volume", "real", 1.0, "1 + eps in h = eta (V/rho)^(1/d), V = (1 + eps) m",
                from_deck=_lattice_volume_factor),
        Control("cfl", "real", 0.3, "Courant number", from_deck=lambda d: d.section("time")["cfl"]),
        Control("dt_min", "real", 1e-12, "time-step floor [us]",
                from_deck=lambda d: d.section("time")["dt_min"]),
        Control("skin", "real", 0.15, "neighbour-list reach beyond the support, relative to "
                "the support"),
        Control("domain", "real", (-1e300,) * 3 + (1e300,) * 3, "lower and upper corner of "
                "the domain [cm]", width=6, from_deck=_domain),
        Control("watch", "real", (0.0,) * WATCH_WIDTH, "per-step watchdog limits (0: off): on, "
                "particle checks, lowest e [cm^2/us^2], energy reference and tolerance "
                "[g cm^2/us^2], materials carried, their highest densities [g/cm^3], their "
                "lowest pressures [Mbar]; set by sphinxpy.run.watchdog", width=WATCH_WIDTH),
    ),
    votes=("courant", "acceleration"),
    check=_check_resolution,
    scratch_bytes=lambda ndim, controls: 8 * 25,   # packed pair-loop copies and half kicks
)

__all__ = ["PACKAGE", "TIME", "HYDRO", "KERNELS", "DEFAULT_KERNEL", "KERNEL_H_OVER_DX",
           "WATCH_MATERIALS", "WATCH_WIDTH"]
