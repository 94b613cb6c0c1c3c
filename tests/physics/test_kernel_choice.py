"""The kernel choice in the pair loops: every pass sums with the chosen kernel over its whole
support, the neighbour list and its skin reach as far as the kernel does, the pair forces stay
conservative, the MLS time-step factor uses the kernel's gradient norm, and the deck selects it."""

import numpy as np
import pytest

from sphinxpy import core, kernels, probes
from sphinxpy.deck import DeckError, parse_deck_text
from sphinxpy.materials import MaterialTable
from sphinxpy.state import ParticleState

from helpers import assert_thread_count_independent, net_force_and_power
from test_core import random_state

GAS = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])
SIDE = {1: 40, 2: 20, 3: 12}
H_OVER_DX = 1.2


def lattice(ndim, side=None, dx=1.0, rho=1.0, e=1.0):
    """A cubic lattice of side^ndim particles at rest, spacing dx [cm], density rho [g/cm^3]."""
    side = side or SIDE[ndim]
    axes = np.meshgrid(*([np.arange(side) * dx] * ndim), indexing="ij")
    pts = np.stack([a.ravel() for a in axes], axis=1)
    st = ParticleState(pts.shape[0])
    st.x[:, :ndim] = pts
    st.rho[:] = rho
    st.m[:] = rho * dx ** ndim
    st.h[:] = H_OVER_DX * dx
    st.e[:] = e
    centre = int(np.argmin(np.sum((pts - (side - 1) * dx / 2) ** 2, axis=1)))
    return st, centre


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("kernel", list(kernels.KERNELS))
def test_pass_one_sums_with_the_chosen_kernel(kernel, ndim):
    """Summation density (eq. 7) and the SPH gradient of v = x at a lattice's centre are the
    kernel's lattice sums (sphinxpy.kernels.lattice_errors) to round-off: every pair inside the
    support R h_ij is found and weighted by the chosen kernel."""
    expected = kernels.lattice_errors(kernel, ndim, H_OVER_DX)
    st, i = lattice(ndim)
    core.derivatives(st, core.Controls(ndim=ndim, kernel=kernel, h_factor=H_OVER_DX), GAS)
    density = st.rho[i] - 1.0
    st, i = lattice(ndim)
    grad, _ = probes.velocity_gradient(ndim, st.x, st.x, st.h, st.m, st.rho, False, kernel)
    gradient = grad[i, 0, 0] - 1.0
    for what, got, want in (("density", density, expected.density),
                            ("gradient", gradient, expected.gradient)):
        assert abs(got - want) < 1e-12, \
            f"{kernel} {ndim}D: {what} error {got:.15e}, lattice sum {want:.15e} (tolerance 1e-12)"
    st, i = lattice(ndim)
    core.derivatives(st, core.Controls(ndim=ndim, kernel=kernel, h_factor=H_OVER_DX), GAS)
    assert st.nneigh[i] == expected.neighbours, \
        f"{kernel} {ndim}D: {st.nneigh[i]} neighbours inside the support, expected {expected.neighbours}"


@pytest.mark.parametrize("method,order", [("sph", 1), ("stress-difference", 1), ("mls", 1),
                                          ("mls", 2)])
@pytest.mark.parametrize("kernel", ["quintic", "wendland-c4"])
def test_force_passes_conserve_with_every_kernel(kernel, method, order):
    """sum m a = 0 and sum m (v.a + de/dt) = 0 to round-off with the quintic and a Wendland
    kernel (the stress-difference method is not conservative: only its viscosity is, so it
    is checked to give finite, kernel-dependent forces)."""
    st = random_state(2, with_stress=True)
    ctl = core.Controls(ndim=2, kernel=kernel, method=method, mls_order=order, h_factor=1.3)
    mats = MaterialTable(["m"], [{"gamma": 1.4, "shear": 0.3, "yield": 0.01}],
                         eos=["ideal-gas"], strength=["epp"])
    core.derivatives(st, ctl, mats)
    force, power = net_force_and_power(st)
    if method == "stress-difference":
        cubic = random_state(2, with_stress=True)
        core.derivatives(cubic, ctl.replace(kernel="cubic"), mats)
        assert np.all(np.isfinite(st.a)) and not np.allclose(st.a, cubic.a), \
            f"{kernel}: stress-difference forces equal the cubic's"
        return
    assert force < 1e-13 and power < 1e-13, \
        f"{kernel} {method} {order}: net force {force:.2e}, net power {power:.2e} (tolerance 1e-13)"


@pytest.mark.parametrize("kernel", ["cubic", "quintic"])
def test_reused_neighbour_list_reaches_the_kernels_support(kernel):
    """Steps with a reused list (skin 0.15 of the support) equal steps with a list rebuilt at
    every step (skin 0) to 1e-12: the reference positions and the skin test follow the kernel's
    reach R/2 (a list built for the cubic's 2 h_ij would miss the quintic's outer pairs)."""
    def run(skin):
        st = random_state(2, n=900, seed=5)
        st.v *= 0.3
        ctl = core.Controls(ndim=2, kernel=kernel, density="continuity", h_factor=1.3, skin=skin)
        core.derivatives(st, ctl, GAS)
        res = core.advance(st, ctl, GAS, 1e9, 30)
        return st, res.builds
    reused, builds = run(0.15)
    rebuilt, every = run(0.0)
    assert builds < every == 30, f"{kernel}: {builds} builds with the skin, {every} without"
    for name in ("x", "v", "e", "rho"):
        a, b = getattr(reused, name), getattr(rebuilt, name)
        err = np.abs(a - b).max() / np.abs(b).max()
        assert err < 1e-12, f"{kernel}: {name} differs by {err:.2e} (tolerance 1e-12)"


@pytest.mark.parametrize("kernel", list(kernels.KERNELS))
def test_mls_time_step_factor_uses_the_kernels_gradient_norm(kernel):
    """Inside a lattice (h = 2.5 dx) the linear MLS gradient operator's row sum is 94-98% of
    the kernel's gradient norm, so the MLS Courant step equals SPH's there exactly; measured
    against another kernel's norm (the cubic's 4/3 for Wendland C6's 55/32 in 1D) it would be
    cut by 17%."""
    dts = {}
    for method in ("sph", "mls"):
        st, _ = lattice(1, side=60)
        st.h[:] = 2.5
        st.v[:, 0] = 1e-3 * np.sin(2 * np.pi * st.x[:, 0] / 60.0)
        core.derivatives(st, core.Controls(ndim=1, kernel=kernel, method=method, h_factor=2.5),
                         GAS)
        interior = slice(15, 45)
        dts[method] = float(np.min(st.h[interior] / st.vsig[interior]))
    ratio = dts["mls"] / dts["sph"]
    assert abs(ratio - 1.0) < 1e-12, f"{kernel}: MLS/SPH Courant step {ratio:.6f} (expected 1)"


@pytest.mark.parametrize("method", ["sph", "mls"])
def test_quintic_steps_identical_with_one_and_two_threads(method):
    """The quintic's runs (summation density, conservative smoothing) are bitwise the same
    with 1 and 2 threads."""
    ctl = core.Controls(ndim=2, kernel="quintic", method=method, h_factor=1.1,
                        smoothing_alpha=0.1)
    def make():
        st = random_state(2, n=1600, seed=3)
        st.v *= 0.1
        return st
    assert_thread_count_independent(make, ctl, GAS)


DECK = """
geometry 1d
time     stop = 0.1
hydro    kernel = {kernel}
resolution dx = 0.01
material gas  eos = ideal-gas  gamma = 1.4
body box  material = gas  lower = 0  upper = 1  density = 1  pressure = 1
"""


def test_deck_selects_the_kernel():
    """`hydro kernel = ...` reaches the core's controls; the default is the quintic (docs/accuracy.md)."""
    assert core.Controls.from_deck(parse_deck_text(DECK.format(kernel="wendland-c2"))).kernel \
        == "wendland-c2"
    default = parse_deck_text(DECK.replace("hydro    kernel = {kernel}\n", ""))
    assert core.Controls.from_deck(default).kernel == "quintic"


def test_unknown_kernel_is_a_one_line_deck_error():
    with pytest.raises(DeckError) as info:
        parse_deck_text(DECK.format(kernel="gaussian"), filename="k.deck")
    text = str(info.value)
    assert "kernel" in text and "quintic" in text and "\n" not in text, text
