"""Curvilinear geometries (RZ, 1D cylindrical and spherical): ring and shell masses from the
generator, exact energy conservation of the pair pass with its hoop heat, the axis as a
reflecting ghost plane (a uniformly compressed cylinder stays uniform next to it), and bitwise
independence of the thread count."""

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation

from helpers import assert_thread_count_independent, net_force_and_power

DECK = """
title geometry test
geometry {geometry}
time stop = 1.0 cfl = 0.3
hydro density = {density} smoothing = density
viscosity alpha = {alpha} beta = {beta}
resolution dx = {dx} h_over_dx = 1.5
material gas eos = ideal-gas gamma = 1.6666666666666667
{extra}
body box material = gas lower = {lower} upper = {upper} density = 2.0 pressure = {pressure}
"""

RZ = dict(geometry="rz", extra="boundary periodic axis = x lower = 0.0 upper = 0.3",
          lower="0.0 0.0", upper="0.3 1.0")


def simulation(density="summation", alpha=1.0, beta=2.0, dx=0.05, pressure=1e-3, **geometry):
    sim = Simulation(parse_deck_text(DECK.format(density=density, alpha=alpha, beta=beta,
                                                 dx=dx, pressure=pressure, **geometry),
                                     filename="geometry-test.deck"))
    sim.start()
    return sim


@pytest.mark.parametrize("geometry, exact", [
    (RZ, 2.0 * np.pi * 0.3),                                                 # rho pi R^2 L
    (dict(geometry="1d-cylindrical", extra="", lower="0.0", upper="1.0"), 2.0 * np.pi),
    (dict(geometry="1d-spherical", extra="", lower="0.0", upper="1.0"), 2.0 * 4.0 * np.pi / 3.0),
])
def test_ring_and_shell_masses_are_density_times_volume(geometry, exact):
    """The particles' masses add up to density x the volume of the solid of revolution."""
    total = float(simulation(**geometry).state.m.sum())
    assert abs(total / exact - 1.0) < 1e-3, f"mass {total:.6g}, exact {exact:.6g} (tolerance 0.1%)"


@pytest.mark.parametrize("density", ["summation", "continuity"])
def test_energy_is_conserved_by_the_pair_pass_and_hoop_terms(density):
    """sum m (v.a + de/dt) = 0 to round-off for a disordered RZ state (viscosity active)."""
    sim = simulation(density, **RZ)
    st = sim.state
    rng = np.random.default_rng(11)
    st.v[:, :2] = rng.normal(0.0, 0.05, (st.n, 2))
    st.e *= rng.uniform(0.5, 2.0, st.n)
    core.derivatives(st, sim.controls, sim.materials)
    _, power = net_force_and_power(st)
    assert power < 1e-12, f"net power {power:.2e} of sum m |de/dt| (tolerance 1e-12)"


def test_uniformly_compressed_cylinder_stays_uniform_at_the_axis():
    """v_r = -a r keeps the density uniform, rho0 / (1 - a t)^2: the rows next to the axis
    within 2% of the exact density, as the rows further out (no viscosity: it would act on the
    smooth compression)."""
    sim = simulation(alpha=0.0, beta=0.0, **RZ)
    st, rate, t = sim.state, 0.1, 2.0
    st.v[:, 1] = -rate * st.x[:, 1]
    sim.advance_to(t)
    st = sim.state
    exact = 2.0 / (1.0 - rate * t) ** 2
    r = st.x[:, 1]
    for lo, hi in ((0.0, 0.05), (0.05, 0.1), (0.1, 0.4)):
        rows = (r >= lo) & (r < hi)
        error = st.rho[rows].mean() / exact - 1.0
        speed = np.mean(st.v[rows, 1] / (-rate * r[rows] / (1.0 - rate * t))) - 1.0
        print(f"r {lo}-{hi} cm: density error {error:+.2%}, radial velocity error {speed:+.2%}")
        assert abs(error) < 0.02, (f"r {lo}-{hi} cm: density {st.rho[rows].mean():.4f}, exact "
                                   f"{exact:.4f}: error {error:+.2%} (tolerance 2%)")


def test_rz_bitwise_independent_of_threads():
    sim = simulation(**RZ)

    def make():
        st = simulation(**RZ).state
        st.v[:, 1] = -0.5 * st.x[:, 1]
        return st

    assert_thread_count_independent(make, sim.controls, sim.materials)
