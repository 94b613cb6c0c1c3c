"""Moving least squares (paper eqs. 24-31; fortran/hydro/mls.f90 and pass2_mls.f90).

Shape functions: on randomly perturbed particle sets in 1, 2 and 3 dimensions the
linear basis reproduces the gradient of a linear field, and the quadratic basis that
of a quadratic field, to 1e-10 at every particle, free-surface particles included
(standard SPH's boundary error is printed beside it); they form a partition of unity;
too few or too flat a neighbourhood falls back to a lower order as stated.
Equations of motion (the conservative, Galerkin form of Dilts 1999): linear momentum
and total energy to round-off on rough random states; the divergence of a linear
stress exact inside a regular lattice; a uniform stress pulls on free surfaces only.
"""

import numpy as np
import pytest

from sphinxpy import core, probes
from sphinxpy.deck import DeckError, parse_deck_text, read_deck
from sphinxpy.physics.method import PACKAGE as METHOD_PACKAGE
from sphinxpy.state import ParticleState

METHOD = METHOD_PACKAGE.families[0]

from helpers import assert_states_equal, assert_thread_count_independent, DECKS, net_force_and_power
from test_core import random_state
from test_stress_difference import GAS, pressure_field

SIDE = {1: 40, 2: 14, 3: 8}


def perturbed_set(ndim, side=None, jitter=0.2, seed=1):
    """A lattice of unit spacing, each point moved by up to `jitter` per axis; h = 1.3."""
    side = side or SIDE[ndim]
    rng = np.random.default_rng(seed)
    axes = np.meshgrid(*([np.arange(side)] * ndim), indexing="ij")
    x = np.zeros((side ** ndim, 3))
    x[:, :ndim] = np.stack([a.ravel() for a in axes], axis=1)
    x[:, :ndim] += rng.uniform(-jitter, jitter, (len(x), ndim))
    return x, np.full(len(x), 1.3)


def boundary(x, ndim, side):
    """Particles within one support (2h) of a free surface."""
    return np.any((x[:, :ndim] < 2.6) | (x[:, :ndim] > side - 1 - 2.6), axis=1)


LINEAR = np.array([[0.3, -1.2, 2.0], [1.1, 0.4, -0.7], [0.2, 0.9, 1.5]])


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_linear_basis_reproduces_linear_gradients_everywhere(ndim):
    """v = c + A x: the MLS gradient is A to 1e-10 at interior and boundary particles."""
    x, h = perturbed_set(ndim)
    grad = LINEAR.copy()
    grad[:, ndim:] = 0.0
    v = x @ grad.T + 0.5
    g, _, _, used = probes.mls_gradient(ndim, x, v, h, order=1)
    err = np.abs(g[:, :, :ndim] - grad[None, :, :ndim]) / np.abs(grad).max()
    edge = boundary(x, ndim, SIDE[ndim])
    sph, _ = probes.velocity_gradient(ndim, x, v, h, np.ones(len(h)), np.ones(len(h)), False)
    sph_err = (np.abs(sph[:, :, :ndim] - grad[None, :, :ndim]) / np.abs(grad).max())[edge].max()
    print(f"\n{ndim}D linear field: MLS worst relative error interior {err[~edge].max():.1e}, "
          f"boundary {err[edge].max():.1e}; standard SPH at the boundary {sph_err:.2f}")
    assert np.all(used == 1)
    assert err.max() < 1e-10, f"MLS gradient error {err.max():.3e} (tol 1e-10)"
    assert sph_err > 0.1     # the SPH boundary defect the paper describes


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_quadratic_basis_reproduces_quadratic_gradients(ndim):
    """v^1 = x_1^2 + x_1 x_2 + linear: the order-2 gradient is exact to 1e-10; order 1 is not."""
    x, h = perturbed_set(ndim)
    grad = np.zeros((len(x), 3, 3))
    grad[:, :, :ndim] = LINEAR[:, :ndim]
    v = x[:, :ndim] @ LINEAR[:, :ndim].T
    v[:, 0] += x[:, 0] ** 2
    grad[:, 0, 0] += 2 * x[:, 0]
    if ndim > 1:
        v[:, 0] += x[:, 0] * x[:, 1]
        grad[:, 0, 0] += x[:, 1]
        grad[:, 0, 1] += x[:, 0]
    scale = np.abs(grad).max()
    g2, _, _, used = probes.mls_gradient(ndim, x, v, h, order=2)
    g1, _, _, _ = probes.mls_gradient(ndim, x, v, h, order=1)
    err2 = np.abs(g2 - grad)[:, :, :ndim].max() / scale
    err1 = np.abs(g1 - grad)[:, :, :ndim].max() / scale
    print(f"\n{ndim}D quadratic field: order 2 error {err2:.1e}, order 1 error {err1:.1e}")
    assert np.all(used == 2)
    assert err2 < 1e-10, f"order-2 gradient error {err2:.3e} (tol 1e-10)"
    assert err1 > 1e-3


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("order", [1, 2])
def test_shape_functions_are_a_partition_of_unity(ndim, order):
    """sum_j phi_j(x_i) = 1 and sum_j grad phi_j(x_i) = 0 (eq. 24 for f = 1), to 1e-12."""
    x, h = perturbed_set(ndim)
    _, phisum, gphisum, _ = probes.mls_gradient(ndim, x, np.zeros_like(x), h, order=order)
    assert np.abs(phisum - 1).max() < 1e-12
    assert np.abs(gphisum).max() < 1e-12


def test_fallback_to_lower_orders():
    """Too few points for the basis, or a flat neighbourhood, lowers the order as documented."""
    # 1D, h = spacing: an end particle has itself and one neighbour, too few for quadratics.
    x = np.zeros((10, 3))
    x[:, 0] = np.arange(10.0)
    v = np.zeros_like(x)
    v[:, 0] = 2.0 * x[:, 0]
    g, _, _, used = probes.mls_gradient(1, x, v, np.ones(10), order=2)
    assert used[0] == used[-1] == 1 and np.all(used[1:-1] == 2)
    assert np.abs(g[:, 0, 0] - 2.0).max() < 1e-12          # still exact for the linear field
    # 2D particles on one line: the y moments vanish, so linear and quadratic fall to Shepard.
    x2 = np.zeros((10, 3))
    x2[:, 0] = np.arange(10.0)
    g, phisum, gphisum, used = probes.mls_gradient(2, x2, v, np.full(10, 1.3), order=2)
    assert np.all(used == 0)
    assert np.all(np.isfinite(g)) and np.abs(phisum - 1).max() < 1e-14
    # An isolated particle: phi = 1 from itself alone.
    g, phisum, _, used = probes.mls_gradient(3, np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1))
    assert used[0] == 0 and phisum[0] == pytest.approx(1.0, abs=1e-15)


def mls(ndim, order=1, **kw):
    return core.Controls(ndim=ndim, method="mls", mls_order=order, density="continuity", **kw)


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("with_stress", [False, True])
@pytest.mark.parametrize("order, balsara", [(1, False), (1, True), (2, False)])
def test_mls_conserves_momentum_and_energy_to_round_off(ndim, with_stress, order, balsara):
    """Rough random state (velocities, densities, h, stress): sum m a and sum m (v.a + de/dt)
    vanish to 1e-13 of their scales (the pair terms are antisymmetric; the heating is
    exactly the work of the stress), with L_i formed in the force pass (no Balsara switch)
    or in the first pass (with it)."""
    st = random_state(ndim, with_stress=with_stress)
    core.derivatives(st, mls(ndim, order, balsara=balsara), GAS)
    force, power = net_force_and_power(st)
    print(f"\n{ndim}D order {order} stress={with_stress}: net force {force:.1e}, net power {power:.1e}")
    assert force < 1e-13 and power < 1e-13


def lattice_block(ndim, side, jitter=0.0, seed=3):
    """A unit cube of side^ndim particles at unit density, h = 1.3 dx, with stress arrays."""
    axes = np.meshgrid(*([np.arange(side) / side] * ndim), indexing="ij")
    pts = np.stack([a.ravel() for a in axes], axis=1)
    st = ParticleState(len(pts), packages=("strength",))
    st.x[:, :ndim] = pts + jitter / side * np.random.default_rng(seed).uniform(-1, 1, pts.shape)
    st.rho[:] = 1.0
    st.m[:] = 1.0 / side ** ndim
    st.h[:] = 1.3 / side
    deep = np.all((pts > 5.3 / side - 1e-9) & (pts < 1 - 6.3 / side + 1e-9), axis=1)
    return st, deep           # deep: farther than 2 supports (4h) from every surface


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_linear_stress_divergence_inside_a_lattice(ndim):
    """P = P0 + g.x: a = -g/rho to 1e-10 deeper than 4h inside a regular lattice (standard SPH
    is off by ~1e-2 there); on a jittered lattice both err, MLS less."""
    side = {1: 60, 2: 24, 3: 14}[ndim]
    g = np.array([0.3, -0.2, 0.1])[:ndim]
    err = {}
    for jitter in (0.0, 0.1):
        for method in ("mls", "sph"):
            st, deep = lattice_block(ndim, side, jitter)
            pressure_field(st, 1.0 + st.x[:, :ndim] @ g)
            core.derivatives(st, core.Controls(ndim=ndim, method=method, density="continuity"), GAS)
            err[method, jitter] = np.abs(st.a[deep, :ndim] + g).max() / np.abs(g).max()
    print(f"\n{ndim}D linear pressure, relative error of a deep inside: regular lattice MLS "
          f"{err['mls', 0.0]:.1e}, SPH {err['sph', 0.0]:.1e}; jittered 0.1 dx MLS "
          f"{err['mls', 0.1]:.2f}, SPH {err['sph', 0.1]:.2f}")
    assert err["mls", 0.0] < 1e-10
    assert err["sph", 0.0] > 1e-3
    assert err["mls", 0.1] < err["sph", 0.1]


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_uniform_stress_pulls_on_free_surfaces_only(ndim):
    """sigma uniform on a regular block: a = 0 deep inside (1e-12), and the surface particles are
    pulled (traction-free boundary, the natural condition of the weak form)."""
    side = {1: 40, 2: 16, 3: 14}[ndim]
    st, deep = lattice_block(ndim, side)
    pressure_field(st, np.full(st.n, 0.4))
    st.s[:] = [0.3, -0.1, -0.2, 0.05, 0.02, -0.04]
    core.derivatives(st, mls(ndim), GAS)
    scale = 0.7 / (1.3 / side)                    # sigma / (rho h)
    inside, surface = np.abs(st.a[deep]).max() / scale, np.abs(st.a[~deep]).max() / scale
    print(f"\n{ndim}D uniform stress: |a| / (sigma/(rho h)) inside {inside:.1e}, surface {surface:.2f}")
    assert inside < 1e-12 and surface > 0.1


def test_mls_identical_with_one_and_two_threads():
    """A 3D jittered box with stress advanced 20 steps with quadratic MLS: bitwise equal, 1 and 2 threads."""
    def make():
        st = random_state(3, n=3000, with_stress=True, seed=4)
        st.v *= 0.01
        return st
    assert_thread_count_independent(make, mls(3, order=2, balsara=True), GAS)


def test_deck_selects_mls_and_its_order():
    """`method mls order = 2` reaches the controls; `order` with another method is refused."""
    text = (DECKS / "rings.deck").read_text()
    ctl = core.Controls.from_deck(parse_deck_text(text + "\nmethod mls order = 2\n"))
    assert (ctl.method, ctl.mls_order) == ("mls", 2)
    assert core.Controls.from_deck(parse_deck_text(text + "\nmethod mls\n")).mls_order == 1
    with pytest.raises(DeckError, match="order"):
        parse_deck_text(text + "\nmethod sph order = 2\n", filename="x.deck")
    with pytest.raises(DeckError, match="order"):
        parse_deck_text(text + "\nmethod mls order = 3\n", filename="x.deck")


@pytest.mark.parametrize("name, method", [
    ("swegle.deck", "sph"), ("swegle_stress_difference.deck", "stress-difference"),
    ("swegle_mls.deck", "mls"), ("flyer_plate_tension.deck", "sph"),
    ("flyer_plate_tension_mls.deck", "mls")])
def test_shipped_comparison_decks_select_their_method(name, method):
    """The comparison decks (base deck included, method added) reach the controls."""
    assert core.Controls.from_deck(read_deck(DECKS / name)).method == method


SPH, MLS = (METHOD.by_name[name].code for name in ("sph", "mls"))


def two_materials(ndim, with_stress, seed=11):
    """test_core's random state split into two materials (alternate particles), gas table."""
    from sphinxpy.materials import MaterialTable
    st = random_state(ndim, with_stress=with_stress, seed=seed)
    st.mat[:] = np.arange(st.n) % 2
    mats = MaterialTable(["a", "b"], [{"gamma": 1.4}, {"gamma": 1.6}], eos=["ideal-gas", "ideal-gas"])
    return st, mats


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("with_stress", [False, True])
@pytest.mark.parametrize("density, balsara", [("continuity", False), ("continuity", True),
                                              ("summation", False)])
def test_mixed_methods_conserve_momentum_and_energy(ndim, with_stress, density, balsara):
    """Material a in MLS, material b in SPH, interleaved: each particle's stress acts through
    its own method, so sum m a and sum m (v.a + de/dt) vanish to 1e-13 of their scales,
    and the result differs from both pure methods."""
    out = {}
    for flags in ([1, 0], [0, 0], [1, 1]):
        st, mats = two_materials(ndim, with_stress)
        mats.id("method")[:] = np.where(flags, MLS, SPH)
        core.derivatives(st, core.Controls(ndim=ndim, density=density, balsara=balsara), mats)
        out[tuple(flags)] = st
    st = out[1, 0]
    force, power = net_force_and_power(st)
    print(f"\n{ndim}D mixed MLS/SPH, stress={with_stress}, {density}, balsara={balsara}: "
          f"net force {force:.1e}, net power {power:.1e}")
    assert force < 1e-13 and power < 1e-13
    for pure in ((0, 0), (1, 1)):
        assert np.abs(st.a - out[pure].a).max() > 1e-3 * np.abs(st.a).max()


def test_every_material_mls_is_method_mls():
    """`method sph` with every material `method = mls` gives bitwise the derivatives of `method mls`."""
    a, mats = two_materials(2, True)
    mats.id("method")[:] = MLS
    core.derivatives(a, core.Controls(ndim=2, density="continuity"), mats)
    b, mats = two_materials(2, True)
    core.derivatives(b, core.Controls(ndim=2, method="mls", density="continuity"), mats)
    assert_states_equal(a, b)


def test_material_method_in_the_deck():
    """A material's `method = mls` reaches the table; with stress-difference it is refused."""
    from sphinxpy.materials import MaterialTable
    text = (DECKS / "flyer_plate_tension.deck").read_text()
    mixed = text.replace("material al  preset = al6061t6", "material al  preset = al6061t6  method = mls")
    deck = parse_deck_text(mixed, filename="x.deck")
    assert MaterialTable.from_deck(deck).models("method") == ["mls"]
    assert MaterialTable.from_deck(parse_deck_text(text + "\nmethod mls\n")).models("method") == ["mls"]
    with pytest.raises(DeckError, match="method"):
        MaterialTable.from_deck(parse_deck_text(mixed + "\nmethod stress-difference\n",
                                                filename="x.deck"))


def test_mls_restart_continues_bitwise(tmp_path):
    """The MLS coefficients are recomputed every step, not stored: a mixed SPH/MLS tension flyer
    run to 0.5 us and one restarted from its checkpoint at 0.25 us end bitwise equal."""
    from sphinxpy.io import restart
    from sphinxpy.run import Simulation
    text = (DECKS / "flyer_plate_tension.deck").read_text()
    text = text.replace("stop = 2.5 us", "stop = 0.5 us").replace(
        "output   every = 0.25 us", "output   every = 0.25 us  restart_every = 0.25 us")
    old = "material al  preset = al6061t6  eos = gruneisen  strength = epp"
    text = text.replace(old, old + "\n" + old.replace("material al ", "material target ")
                        + "  method = mls")
    text = text.replace("body box  material = al  lower =  0.0", "body box  material = target  lower =  0.0")
    full = Simulation(parse_deck_text(text, filename="mls-restart.deck"))
    full.run(tmp_path / "full", progress=False)
    checkpoint = sorted((tmp_path / "full").glob("restart_*.h5"))[0]
    resumed = Simulation(parse_deck_text(text, filename="mls-restart.deck"))
    restart.restore(resumed, restart.read_restart(checkpoint))
    resumed.run(tmp_path / "resumed", progress=False, resume=True)
    assert resumed.state.t == full.state.t and resumed.state.step == full.state.step
    assert_states_equal(full.state, resumed.state)


def test_mls_order_per_particle_is_an_output_field():
    """A deck using MLS keeps the order each particle got (output `mls_order`: 1 for the linear
    basis, -1 for SPH materials); a deck without MLS allocates a (1,) placeholder only."""
    from sphinxpy.run import Simulation, output_fields
    text = (DECKS / "flyer_plate_tension.deck").read_text()
    plain = Simulation(parse_deck_text(text, filename="x.deck"))
    assert not plain.state.has("mls") and plain.state.mls_order.shape == (1,)
    assert "mls_order" not in output_fields(plain.state, plain.materials)
    old = "material al  preset = al6061t6  eos = gruneisen  strength = epp"
    text = text.replace(old, old + "\n" + old.replace("material al ", "material target ")
                        + "  method = mls")
    text = text.replace("body box  material = al  lower =  0.0", "body box  material = target  lower =  0.0")
    sim = Simulation(parse_deck_text(text, filename="x.deck"))
    sim.start()
    sim.advance_to(0.05)
    st = sim.state
    fields = output_fields(st, sim.materials)
    assert fields["mls_order"].shape == (st.n,)
    assert np.all(st.mls_order[st.body == 0] == -1) and np.all(st.mls_order[st.body == 1] == 1)
