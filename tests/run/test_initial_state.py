"""Consistent initial states (issue 12, point 1): a body at rest starts with exactly its deck
density and pressure in either density mode, with every kernel, in 1D, 2D and 3D, and a
uniform lattice stays at rest."""

import numpy as np
import pytest

from sphinxpy import kernels
from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation

SIDE = {1: 24, 2: 14, 3: 10}
AXES = "xyz"
H_OVER_DX = {"cubic": 1.5, "quintic": 1.1, "wendland-c2": 1.6, "wendland-c4": 1.7,
             "wendland-c6": 1.8}


def box_deck(ndim, kernel, density, walls, material="gas"):
    """A box of gas (P = 1 Mbar, rho = 1.3) or of a solid at zero pressure, at rest; with walls
    every face is a reflecting plane."""
    side = SIDE[ndim]
    lines = [f"geometry {ndim}d", "time stop = 1", f"hydro density = {density} kernel = {kernel}",
             f"resolution dx = {1.0 / side}  h_over_dx = {H_OVER_DX[kernel]}"]
    if material == "gas":
        lines.append("material m  eos = ideal-gas  gamma = 1.4")
        state = "density = 1.3  pressure = 1.0"
    else:
        lines.append("material m  preset = al6061t6  eos = gruneisen  strength = epp")
        state = "density = 2.703  pressure = 0.0"
    lines.append(f"body box  material = m  lower = {' '.join(['0'] * ndim)}  "
                 f"upper = {' '.join(['1'] * ndim)}  {state}")
    if walls:
        for a in AXES[:ndim]:
            lines += [f"boundary reflect  axis = {a}  position = {p}" for p in (0, 1)]
    return parse_deck_text("\n".join(lines) + "\n", filename="box.deck")


def interior(sim, ndim, kernel):
    """Particles whose kernel support lies inside the box."""
    reach = kernels.constants(kernel, ndim).support * sim.state.h.max()
    x = sim.state.x[:, :ndim]
    return np.all((x > reach) & (x < 1.0 - reach), axis=1)


@pytest.mark.parametrize("density", ["summation", "continuity"])
@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("kernel", list(kernels.KERNELS))
def test_box_at_rest_starts_with_the_decks_state_and_stays_at_rest(kernel, ndim, density):
    """A gas box inside reflecting walls: after the first derivatives every particle has the
    deck's density and pressure to 1e-12, and after 20 steps no particle moves faster than
    1e-12 of the sound speed."""
    sim = Simulation(box_deck(ndim, kernel, density, walls=True))
    sim.start()
    st = sim.state
    drho = np.abs(st.rho / 1.3 - 1.0).max()
    dp = np.abs(st.p - 1.0).max()
    assert drho < 1e-12 and dp < 1e-12, \
        f"{kernel} {ndim}D {density}: density off by {drho:.2e}, pressure by {dp:.2e} (tol 1e-12)"
    sim.advance_to(20 * st.dt)
    speed = np.abs(st.v).max() / st.cs.max()
    assert speed < 1e-12, f"{kernel} {ndim}D {density}: |v|/c = {speed:.2e} after 20 steps"


@pytest.mark.parametrize("density", ["summation", "continuity"])
@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_free_body_starts_with_the_decks_state_inside(ndim, density):
    """With free surfaces (no walls), the particles whose kernel lies inside the body start with
    the deck's density and pressure (1e-12); in the continuity mode every particle does."""
    for kernel in ("cubic", "quintic"):
        sim = Simulation(box_deck(ndim, kernel, density, walls=False))
        sim.start()
        st = sim.state
        sel = interior(sim, ndim, kernel) if density == "summation" else slice(None)
        assert np.count_nonzero(np.ones(st.n)[sel]) > 0
        drho = np.abs(st.rho[sel] / 1.3 - 1.0).max()
        dp = np.abs(st.p[sel] - 1.0).max()
        assert drho < 1e-12 and dp < 1e-12, \
            f"{kernel} {ndim}D {density}: density off by {drho:.2e}, pressure by {dp:.2e}"


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_solid_at_zero_pressure_with_free_surfaces_stays_at_rest(ndim):
    """A strong solid at rest and zero pressure (continuity density) exerts no force on itself:
    after 20 steps it is exactly at rest, free surfaces included."""
    sim = Simulation(box_deck(ndim, "cubic", "continuity", walls=False, material="solid"))
    sim.start()
    sim.advance_to(20 * sim.state.dt)
    st = sim.state
    assert np.abs(st.v).max() == 0.0 and np.abs(st.p).max() == 0.0, \
        f"{ndim}D: |v| {np.abs(st.v).max():.2e}, |P| {np.abs(st.p).max():.2e}"


def test_summation_masses_carry_the_lattice_error():
    """With summation density each body's masses are rho V / (1 + eps): the cubic at h = 1.5 dx
    in 1D sums 244/243 of rho V/dx (docs/kernels.md), so the masses are 243/244 of rho V."""
    sim = Simulation(box_deck(1, "cubic", "summation", walls=False))
    st = sim.state
    expected = 1.3 / SIDE[1] * 243.0 / 244.0
    assert np.allclose(st.m, expected, rtol=1e-13, atol=0), f"masses {st.m[:3]}, expected {expected}"


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("kernel", ["cubic", "quintic"])
def test_lattice_at_rest_keeps_its_smoothing_length(kernel, ndim):
    """With summation density and smoothing = density (h = eta (V/rho)^(1/d)), a gas box at
    rest inside walls keeps h = h_over_dx dx and the deck's density to 1e-13 over 50 steps
    (the masses rho V / (1 + eps) once made h drift by (1 + eps)^(-1/d): -4.2e-3 for the cubic
    at 1.5 dx in 1D)."""
    sim = Simulation(box_deck(ndim, kernel, "summation", walls=True))
    sim.start()
    st = sim.state
    sim.advance_to(50 * st.dt)
    dh = np.abs(st.h / (H_OVER_DX[kernel] / SIDE[ndim]) - 1.0).max()
    drho = np.abs(st.rho / 1.3 - 1.0).max()
    assert dh < 1e-13 and drho < 1e-13, \
        f"{kernel} {ndim}D: h off h_over_dx dx by {dh:.2e}, density by {drho:.2e} " \
        "(tol 1e-13)"


@pytest.mark.parametrize("density", ["summation", "continuity"])
@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_compressed_state_has_the_smoothing_length_of_its_density(ndim, density):
    """A gas box driven at 0.3 cm/us into the wall at x = 1: after 30 steps it is compressed
    (density up more than 1%), and every particle has h = eta (rho_0 dx^d / rho)^(1/d), the
    lattice volume at the deck's density rho_0 scaled by the compression, to 1e-13."""
    side, eta = SIDE[ndim], H_OVER_DX["cubic"]
    lines = [f"geometry {ndim}d", "time stop = 1",
             f"hydro density = {density} kernel = cubic",
             f"resolution dx = {1.0 / side}  h_over_dx = {eta}",
             "material m  eos = ideal-gas  gamma = 1.4",
             f"body box  material = m  lower = {' '.join(['0'] * ndim)}  "
             f"upper = {' '.join(['1'] * ndim)}  density = 1.3  pressure = 1.0  "
             f"velocity = {' '.join(['0.3'] + ['0'] * (ndim - 1))}"]
    lines += [f"boundary reflect  axis = {a}  position = {p}" for a in AXES[:ndim] for p in (0, 1)]
    sim = Simulation(parse_deck_text("\n".join(lines) + "\n", filename="piston.deck"))
    sim.start()
    sim.advance_to(30 * sim.state.dt)
    st = sim.state
    squeeze = st.rho.max() / 1.3 - 1.0
    assert squeeze > 0.01, f"{ndim}D {density}: density up by only {squeeze:.2e}"
    expected = eta * (1.3 / side ** ndim / st.rho) ** (1.0 / ndim)
    dh = np.abs(st.h / expected - 1.0).max()
    assert dh < 1e-13, \
        f"{ndim}D {density}: h off eta (rho_0 dx^d/rho)^(1/d) by {dh:.2e} (tol 1e-13)"
