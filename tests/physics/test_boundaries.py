"""Periodic faces and rigid walls made of ghost particles (fortran/boundary/bnd_ghosts.f90).

* A periodic box keeps a uniform, uniformly moving state to round-off while its particles
  leave through the faces and come back through the opposite ones.
* A free-slip wall moving at u is the symmetry plane of the problem seen from the wall (every
  velocity less u): the two runs agree to round-off (Galilean invariance).
* A no-slip wall sees ghosts whose velocity relative to the wall is reversed and whose tensors
  are copied: its derivatives equal those of the doubled problem built that way.
* A pressurised body at rest between walls stays at rest (free slip and no slip).
"""

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import DeckError, parse_deck_text
from sphinxpy.materials import MaterialTable
from sphinxpy.state import ParticleState
from test_ghosts import MATS, half_state, planes

REFLECT, WALL, NO_SLIP, PERIODIC = 1, 2, 3, 4
GAS = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])


def lattice(ndim, side, lower=0.0, upper=1.0, packages=()):
    """A cubic lattice (k + 1/2) dx filling [lower, upper]^ndim, density 1."""
    dx = (upper - lower) / side
    axes = np.meshgrid(*([lower + (np.arange(side) + 0.5) * dx] * ndim), indexing="ij")
    st = ParticleState(side ** ndim, packages=packages)
    st.x[:, :ndim] = np.stack([a.ravel() for a in axes], axis=1)
    st.rho[:] = 1.0
    st.m[:] = dx ** ndim
    st.h[:] = 1.5 * dx
    st.e[:] = 2.5
    st.id[:] = np.arange(st.n)
    return st


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_periodic_box_keeps_a_uniform_state(ndim):
    """Uniform gas moving at a slant through a box periodic in every axis: after 40 steps
    (each particle crosses a face) density, energy and velocity are uniform to round-off."""
    side = {1: 40, 2: 16, 3: 8}[ndim]
    st = lattice(ndim, side)
    u = np.array([0.7, -0.45, 0.3])[:ndim]
    st.v[:, :ndim] = u
    ctl = core.Controls(ndim=ndim, planes=planes(*[(PERIODIC, a + 1, 0.0, 1.0)
                                                  for a in range(ndim)]))
    core.derivatives(st, ctl, GAS)
    core.advance(st, ctl, GAS, 1e30, 40)
    travelled = float(np.abs(u).max() * st.t)
    assert travelled > 1.0 / side, f"the particles moved {travelled:g} cm < dx: no crossing"
    assert np.all((st.x[:, :ndim] >= 0.0) & (st.x[:, :ndim] < 1.0)), "a particle is outside"
    err = {"rho": np.ptp(st.rho) / st.rho.mean(), "e": np.ptp(st.e) / st.e.mean(),
           "v": np.abs(st.v[:, :ndim] - u).max() / np.abs(u).max(),
           "a": np.abs(st.a).max() * st.t / np.abs(u).max()}
    print(f"\n{ndim}D periodic box after {st.step} steps: {err}")
    assert max(err.values()) < 1e-12, f"periodic box not uniform to round-off: {err} (tol 1e-12)"


def test_periodic_box_bitwise_independent_of_threads():
    """Periodic faces in 3D: 1 and 2 threads give bitwise the same state."""
    from helpers import assert_thread_count_independent

    def make():
        st = lattice(3, 14)
        st.v[:, 0] = 0.3 + 0.01 * np.sin(2 * np.pi * st.x[:, 1])
        return st
    assert_thread_count_independent(make, core.Controls(
        ndim=3, planes=planes((PERIODIC, 1, 0.0, 1.0), (PERIODIC, 2, 0.0, 1.0))), GAS, steps=5)


@pytest.mark.parametrize("ndim", [1, 2])
def test_moving_free_slip_wall_is_the_symmetry_plane_of_the_wall_frame(ndim):
    """A wall at x = 0 moving at u = 0.05 under a jittered body with random v, e and S equals,
    shifted by u t, the run of the same body at v - u on a fixed symmetry plane."""
    u = 0.05
    ctl = dict(ndim=ndim, art_epsilon=0.3)
    moving = half_state(ndim)
    moving.v[:, 0] += u
    core.derivatives(moving, core.Controls(planes=planes((WALL, 1, 0.0, u)), **ctl), MATS)
    core.advance(moving, core.Controls(planes=planes((WALL, 1, 0.0, u)), **ctl), MATS, 1e30, 15)
    still = half_state(ndim)
    core.derivatives(still, core.Controls(planes=planes((REFLECT, 1, 0.0)), **ctl), MATS)
    core.advance(still, core.Controls(planes=planes((REFLECT, 1, 0.0)), **ctl), MATS, 1e30, 15)
    assert moving.step == still.step
    shift = np.zeros(3)
    shift[0] = u * moving.t
    err = {"x": np.abs(moving.x - shift - still.x).max(),
           "v": np.abs(moving.v - [u, 0, 0] - still.v).max() / np.abs(still.v).max(),
           "rho": np.abs(moving.rho - still.rho).max(), "s": np.abs(moving.s - still.s).max()
           / np.abs(still.s).max(), "e": np.abs(moving.e - still.e).max()}
    print(f"\n{ndim}D moving wall against the wall frame: {err}")
    assert max(err.values()) < 1e-9, f"moving wall differs from the wall frame: {err} (tol 1e-9)"


def test_no_slip_wall_equals_its_doubled_configuration():
    """The derivatives of a 2D half body on a no-slip wall at x = 0 moving at u equal those of
    the doubled configuration whose images have mirrored positions, velocities 2u e_x - v and
    copied tensors."""
    u = 0.02
    half = half_state(2, seed=7)
    n = half.n
    full = ParticleState(2 * n, packages=("strength",))
    for name in ("x", "v", "e", "rho", "h", "m", "mat", "s"):
        a, b = getattr(half, name), getattr(full, name)
        b[:n] = a
        b[n:] = a
    full.x[n:, 0] *= -1
    full.v[n:] = -full.v[n:]
    full.v[n:, 0] += 2 * u
    full.id[:] = np.arange(2 * n)
    ctl = dict(ndim=2, method="sph", art_epsilon=0.3)
    core.derivatives(half, core.Controls(planes=planes((NO_SLIP, 1, 0.0, u)), **ctl), MATS)
    core.derivatives(full, core.Controls(**ctl), MATS)
    err = {k: np.abs(getattr(half, k) - getattr(full, k)[:n]).max()
           / np.abs(getattr(full, k)[:n]).max() for k in ("a", "dedt", "dsdt", "rho", "divv")}
    print(f"\nno-slip wall against its doubled configuration: {err}")
    assert max(err.values()) < 1e-12, f"no-slip ghosts differ from the doubled problem: {err}"


@pytest.mark.parametrize("density", ["summation", "continuity"])
@pytest.mark.parametrize("slip", ["free", "no"])
def test_pressurised_body_between_walls_stays_at_rest(slip, density):
    """Aluminium (Mie-Grueneisen, elastic-plastic) at 1 GPa and 1 mm/us between four walls:
    after 200 steps its particles have not moved (to round-off), though without the walls the
    block would expand at once."""
    deck = parse_deck_text(f"""geometry 2d
time stop = 1.0
hydro density = {density}  smoothing = rate
resolution dx = 0.05
material al  preset = al6061t6  eos = gruneisen  strength = epp
body box  material = al  lower = 0 0  upper = 1 0.5  density = 2.703  pressure = 1 GPa
boundary wall  axis = y  position = 0  slip = {slip}
boundary wall  axis = y  position = 0.5  slip = {slip}
boundary wall  axis = x  position = 0  slip = {slip}
boundary wall  axis = x  position = 1  slip = {slip}
""", filename="rest.deck")
    from sphinxpy.run import Simulation
    sim = Simulation(deck)
    sim.start()
    x0 = sim.state.x.copy()
    core.advance(sim.state, sim.controls, sim.materials, 1e30, 200)
    moved = np.abs(sim.state.x - x0).max()
    speed = np.abs(sim.state.v).max()
    print(f"\nblock between {slip}-slip walls, {density}, {sim.state.t:.3g} us: moved "
          f"{moved:.2e} cm, |v| {speed:.2e} cm/us, p {sim.state.p.min():.4g} .. "
          f"{sim.state.p.max():.4g} Mbar")
    assert moved < 1e-12 and speed < 1e-12, \
        f"block at rest between walls moved {moved:.2e} cm, |v| = {speed:.2e} (tol 1e-12)"
    assert np.ptp(sim.state.p) < 1e-12, f"pressure not uniform: {np.ptp(sim.state.p):.2e}"


def test_particle_behind_a_wall_is_put_back():
    """A gas column thrown at 1 cm/us against a wall at x = 0 for long enough to cross it
    several times over without the wall: no particle is ever behind the wall."""
    st = lattice(1, 50, 0.0, 0.5)
    st.v[:, 0] = -1.0
    st.e[:] = 1e-6
    ctl = core.Controls(ndim=1, planes=planes((WALL, 1, 0.0)))
    core.derivatives(st, ctl, GAS)
    for _ in range(20):
        core.advance(st, ctl, GAS, 1e30, 10)
        assert st.x[:, 0].min() > 0.0, f"a particle is behind the wall at t = {st.t:g}"
    assert st.t > 0.02, f"too short a run ({st.t:g} us) to mean anything"


DECK = """geometry {geometry}
time stop = 0.1
resolution dx = 0.1
material gas  eos = ideal-gas
body box  material = gas  lower = {lower}  upper = {upper}  density = 1  pressure = 1
{boundary}
"""


def _controls(boundary, geometry="2d", lower="0 0", upper="1 1"):
    return core.Controls.from_deck(parse_deck_text(DECK.format(
        geometry=geometry, lower=lower, upper=upper, boundary=boundary), filename="b.deck"))


def test_deck_boundaries_reach_the_controls():
    assert _controls("boundary wall  axis = x  position = 0.5  velocity = 2 m/s").planes[:4] \
        == pytest.approx((WALL, 1, 0.5, 2e-4), rel=1e-15)
    assert _controls("boundary wall  axis = y  position = 0  slip = no").planes[:4] \
        == (NO_SLIP, 2, 0.0, 0.0)
    assert _controls("boundary periodic  axis = x  lower = 0  upper = 1").planes[:4] \
        == (PERIODIC, 1, 0.0, 1.0)
    # the axis of a curvilinear geometry comes first
    rz = _controls("boundary wall  axis = x  position = 0", "rz", "0 0", "1 1")
    assert rz.planes[:8] == (REFLECT, 2, 0.0, 0.0, WALL, 1, 0.0, 0.0)


@pytest.mark.parametrize("boundary, geometry, message", [
    ("boundary periodic  axis = x  lower = 1  upper = 0", "2d", "'upper' must exceed 'lower'"),
    ("boundary periodic  axis = y  lower = 0  upper = 1", "rz", "cannot be periodic"),
    ("boundary wall  axis = y  position = 0", "rz", "is a reflecting plane already"),
    ("boundary reflect  axis = x  position = 0  slip = no", "2d", "'slip' does not apply"),
    ("boundary periodic  axis = x  lower = 0  upper = 1  position = 0", "2d",
     "'position' does not apply"),
    ("\n".join(["boundary reflect  axis = x  position = 0"] * 6), "rz", "besides the axis"),
])
def test_deck_boundary_mistakes_are_one_line_errors(boundary, geometry, message):
    with pytest.raises(DeckError, match=message):
        _controls(boundary, geometry)
