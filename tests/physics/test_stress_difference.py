"""The stress-difference method (paper eq. 32, Randles & Libersky 1996).

dv_i/dt = (1/rho_i) [sum_j V_j (sigma_j - sigma_i) . B_i grad_i W_ij + w_i sigma_i . B_i D_i]
and de_i/dt = sigma_i : L_i / rho_i (fortran/hydro/pass2_stress_difference.f90) with the renormalised
gradients of pass 1.  D_i = sum_j V_j grad_i W_ij is the kernel deficit; the last
term (zero-stress ghosts in the missing part of the kernel) makes free surfaces
traction-free, and the weight w_i = w(h_i |B_i D_i|) is exactly 0 in the interior
(fortran/sph_renormalise.f90, surface_weight).  So, in the interior, a uniform
stress exerts no force and a linear stress field gives (1/rho) div sigma exactly;
at the surface the ghost term is added, and is checked here against its formula
evaluated in numpy.  A linear velocity field gives de/dt = -P div v / rho exactly
everywhere.  The stress part is not
antisymmetric in i and j: momentum and energy are conserved only to the
accuracy of the gradients, measured here on rough random states (the
viscosity alone still conserves momentum to round-off).
"""

import numpy as np
import pytest

from sphinxpy import core, probes
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.materials import MaterialTable
from sphinxpy.state import ParticleState

from helpers import assert_thread_count_independent, DECKS, net_force_and_power

GAS = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])
SD = "stress-difference"


def block(ndim, seed=5, with_stress=False):
    """A free block of randomly perturbed particles at rest, unit density, e = 1."""
    rng = np.random.default_rng(seed)
    side = {1: 40, 2: 16, 3: 9}[ndim]
    axes = np.meshgrid(*([np.arange(side) / side] * ndim), indexing="ij")
    pts = np.stack([a.ravel() for a in axes], axis=1)
    st = ParticleState(pts.shape[0], packages=("strength",) if with_stress else ())
    st.x[:, :ndim] = pts + 0.2 / side * rng.uniform(-1, 1, pts.shape)
    st.rho[:] = rng.uniform(0.9, 1.1, st.n)
    st.m[:] = st.rho / side ** ndim
    st.h[:] = 1.3 / side
    st.e[:] = 1.0
    return st


SURFACE_LO, SURFACE_HI = 0.4, 0.6     # fortran/sph_renormalise.f90


def kernel_deficit(st, ndim):
    """D_i = sum_j V_j grad_i W_ij (V_j = m_j/rho_j, h_ij = (h_i + h_j)/2) of the cubic spline."""
    from scipy.spatial import cKDTree
    norm = {1: 2 / 3, 2: 10 / (7 * np.pi), 3: 1 / np.pi}[ndim]
    x = st.x[:, :ndim]
    pairs = cKDTree(x).query_pairs(2 * st.h.max(), output_type="ndarray")
    i, j = np.concatenate([pairs[:, 0], pairs[:, 1]]), np.concatenate([pairs[:, 1], pairs[:, 0]])
    dx = st.x[i] - st.x[j]
    r = np.linalg.norm(dx, axis=1)
    hij = 0.5 * (st.h[i] + st.h[j])
    q = r / hij
    df = np.where(q < 1, -3 * q + 2.25 * q * q, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    gw = dx * (norm / hij ** (ndim + 1) * df / r)[:, None]
    d = np.zeros((st.n, 3))
    np.add.at(d, i, (st.m[j] / st.rho[j])[:, None] * gw)
    return d


def ghost_term(st, ndim):
    """(w_i, w_i sigma_i . B_i D_i / rho_i): the free-surface weight and acceleration [cm/us^2]."""
    _, bmat = probes.velocity_gradient(ndim, st.x, st.v, st.h, st.m, st.rho, renormalise=True)
    g = np.einsum("iab,ib->ia", bmat, kernel_deficit(st, ndim))
    t = np.clip((st.h * np.linalg.norm(g, axis=1) - SURFACE_LO) / (SURFACE_HI - SURFACE_LO), 0, 1)
    w = t * t * (3 - 2 * t)
    sig = np.zeros((st.n, 3, 3))
    if st.has("strength"):
        sig[:] = st.s[:, [[0, 3, 5], [3, 1, 4], [5, 4, 2]]]
    sig -= st.p[:, None, None] * np.eye(3)
    return w, w[:, None] * np.einsum("iab,ib->ia", sig, g) / st.rho[:, None]


def pressure_field(st, p):
    """Energies that give the pressure p [Mbar] with the ideal gas (gamma 1.4)."""
    st.e[:] = p / (0.4 * st.rho)


def ctl(ndim, method, **kw):
    return core.Controls(ndim=ndim, method=method, density="continuity", **kw)


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_uniform_stress_exerts_no_force_in_the_interior(ndim):
    """sigma = -P I + S uniform: a = 0 at every interior particle (w = 0) with stress difference,
    a = w sigma . B D / rho (the zero-stress ghosts) at the surface; SPH has interior forces."""
    out = {}
    for method in ("sph", SD):
        st = block(ndim, with_stress=True)
        pressure_field(st, np.full(st.n, 0.4))
        st.s[:] = [0.3, -0.1, -0.2, 0.05, 0.02, -0.04]
        core.derivatives(st, ctl(ndim, method), GAS)
        out[method] = st.a.copy()
    w, ghost = ghost_term(st, ndim)
    inner = w == 0
    scale = (0.4 + 0.3) / (1.0 * 1.3 / {1: 40, 2: 16, 3: 9}[ndim])   # sigma / (rho h)
    a_in = np.abs(out[SD][inner]).max()
    a_sph = np.abs(out["sph"][inner]).max()
    err_surf = np.abs(out[SD] - ghost).max() / np.abs(ghost).max()
    print(f"\n{ndim}D uniform stress, {inner.sum()} interior / {(w > 0).sum()} surface particles: "
          f"interior max |a| / (sigma/(rho h)) stress difference {a_in / scale:.2e}, SPH "
          f"{a_sph / scale:.2e}; surface |a - ghost term| / |ghost| {err_surf:.2e}")
    assert inner.sum() > 0.3 * st.n and (w == 1).sum() > 0
    assert a_in < 1e-12 * scale, f"interior |a| {a_in:.3e} (tol {1e-12 * scale:.3e})"
    assert err_surf < 1e-10, f"surface term relative error {err_surf:.3e} (tol 1e-10)"
    assert a_sph > 1e-2 * scale


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_pressure_pushes_a_free_surface_outward(ndim):
    """Uniform pressure P > 0 in a free block: every fully surface particle (w = 1) is accelerated
    outward, a . (x - centre) > 0, by |a| ~ P / (rho h) (the release of the compression)."""
    st = block(ndim)
    pressure_field(st, np.full(st.n, 0.4))
    core.derivatives(st, ctl(ndim, SD, alpha=0.0, beta=0.0), GAS)
    w, _ = ghost_term(st, ndim)
    surf = w == 1
    outward = np.einsum("ij,ij->i", st.a, st.x - st.x.mean(axis=0))
    mag = np.linalg.norm(st.a[surf], axis=1) * st.rho[surf] * st.h[surf] / 0.4
    print(f"\n{ndim}D: {surf.sum()} surface particles, |a| rho h / P in [{mag.min():.2f}, {mag.max():.2f}]")
    assert surf.sum() > 0 and np.all(outward[surf] > 0), "a surface particle is not pushed outward"
    assert 0.3 < mag.min() and mag.max() < 3.0, f"|a| rho h / P in [{mag.min():.3f}, {mag.max():.3f}]"


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_linear_stress_gives_exact_divergence(ndim):
    """P = P0 + g.x and S linear: a = (div S - grad P)/rho exactly at interior particles (w = 0),
    and exactly that plus the ghost term w sigma . B D / rho at the free surface."""
    st = block(ndim, with_stress=True)
    g = np.array([0.3, -0.2, 0.1])[:ndim]
    pressure_field(st, 1.0 + st.x[:, :ndim] @ g)
    ks = np.array([[0.2, -0.1, 0.3], [0.1, 0.4, -0.2], [0.0, 0.1, 0.2],
                   [0.3, 0.2, -0.1], [0.1, -0.3, 0.2], [-0.2, 0.1, 0.1]])[:, :ndim]
    st.s[:] = 0.1 + st.x[:, :ndim] @ ks.T
    core.derivatives(st, ctl(ndim, SD), GAS)
    tensor = np.array([[0, 3, 5], [3, 1, 4], [5, 4, 2]])        # Voigt index of (a, b)
    divs = np.array([sum(ks[tensor[a, b], b] for b in range(ndim)) for a in range(3)])
    gp = np.zeros(3)
    gp[:ndim] = g
    expect = (divs - gp)[None, :] / st.rho[:, None]
    w, ghost = ghost_term(st, ndim)
    inner = w == 0
    err = np.abs(st.a - expect)[inner].max() / np.abs(expect).max()
    err_all = np.abs(st.a - expect - ghost).max() / np.abs(expect).max()
    print(f"\n{ndim}D linear stress: relative error of a, interior {err:.2e}, "
          f"all particles (with the ghost term) {err_all:.2e}")
    assert inner.sum() > 0.3 * st.n
    assert err < 1e-10, f"interior relative error {err:.3e} (tol 1e-10)"
    assert err_all < 1e-10, f"relative error with the ghost term {err_all:.3e} (tol 1e-10)"


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_energy_rate_of_linear_velocity_is_exact(ndim):
    """Uniform P, v = A x, no viscosity: de/dt = -P tr(A)/rho exactly everywhere; a = 0 in the
    interior and the ghost term at the surface."""
    st = block(ndim)
    pressure_field(st, np.full(st.n, 0.5))
    rng = np.random.default_rng(2)
    grad = rng.standard_normal((ndim, ndim))
    st.v[:, :ndim] = st.x[:, :ndim] @ grad.T
    core.derivatives(st, ctl(ndim, SD, alpha=0.0, beta=0.0), GAS)
    expect = -0.5 * np.trace(grad) / st.rho
    err = np.abs(st.dedt - expect).max() / np.abs(expect).max()
    assert err < 1e-10, f"relative error of de/dt {err:.3e} (tol 1e-10)"
    _, ghost = ghost_term(st, ndim)
    assert np.abs(st.a - ghost).max() < 1e-10, f"|a - ghost term| {np.abs(st.a - ghost).max():.3e}"


def random_state(ndim, with_stress, seed=11):
    """Jittered lattice with random velocities, densities, energies and stress (test_core's)."""
    from test_core import random_state as rs
    return rs(ndim, with_stress=with_stress, seed=seed)


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("with_stress", [False, True])
def test_conservation_on_random_states_is_approximate(ndim, with_stress):
    """Stress difference is not antisymmetric: net force and power on a rough random state are
    small but not round-off (measured <= 3.5e-3 and 2.9e-3 of their scales with the free-surface
    term, <= 7.3e-3 and 4.7e-3 without it); SPH's are 1e-16."""
    st = random_state(ndim, with_stress)
    core.derivatives(st, ctl(ndim, SD), GAS)
    force, power = net_force_and_power(st)
    print(f"\n{ndim}D stress={with_stress}: net force / scale {force:.2e}, net power / scale {power:.2e}")
    assert 1e-8 < force < 2e-2, f"relative net force {force:.3e}"
    assert 1e-8 < power < 2e-2, f"relative net power {power:.3e}"


@pytest.mark.parametrize("ndim", [2, 3])
def test_viscosity_alone_conserves_momentum(ndim):
    """Uniform pressure, random velocities: the viscous part of a (with minus without viscosity)
    is pairwise antisymmetric, so its sum m a = 0 to round-off."""
    st = random_state(ndim, False)
    pressure_field(st, np.full(st.n, 0.7))
    core.derivatives(st, ctl(ndim, SD, alpha=0.0, beta=0.0), GAS)
    inviscid = st.a.copy()
    core.derivatives(st, ctl(ndim, SD), GAS)
    st.a -= inviscid
    force = st.m @ st.a
    scale = np.sum(st.m[:, None] * np.abs(st.a))
    assert scale > 0
    assert np.abs(force).max() < 1e-13 * scale, f"net force {force} (scale {scale:.3e})"


def test_stress_difference_identical_with_one_and_two_threads():
    """A 3D jittered box advanced 20 steps with stress difference is bitwise the same with 1 and 2 threads."""
    from test_core import random_state as rs
    assert_thread_count_independent(lambda: rs(3, n=3000, with_stress=False, seed=4),
                                    core.Controls(ndim=3, method=SD, balsara=True), GAS)


def test_deck_selects_the_method():
    """`method stress-difference` reaches the core's controls; the default stays standard SPH."""
    text = (DECKS / "rings.deck").read_text()
    assert core.Controls.from_deck(parse_deck_text(text)).method == "sph"
    deck = parse_deck_text(text + "\nmethod stress-difference\n")
    assert core.Controls.from_deck(deck).method == SD


BOX_2D = """
title    elastic box with free surfaces, shear velocity field
units    cm-g-us
geometry 2d
method   {method}
time     stop = 4 ms  cfl = 0.3
hydro    density = continuity  smoothing = rate  kernel = cubic
viscosity alpha = 1.0  beta = 2.0
resolution dx = 0.125 cm  h_over_dx = 1.5
watchdog energy_stop = 100  checks = no
material rubber
    eos = gruneisen  rho0 = 1.01 g/cc  c0 = 100 m/s  s = 0  gamma0 = 0
    strength = epp  shear = 2.525 MPa  yield = 100 MPa
end material
body box  material = rubber  lower = -2 -0.5 cm  upper = 2 0.5 cm  density = 1.01 g/cc  energy = 0
"""


def box_energy(method, t_end=2000.0, extra=""):
    """Total energy / initial of the rings' rubber as a free 4 x 1 cm box (32 x 8 particles)
    started with v_y = 5 m/s cos(pi x / 4 cm), at t_end [us]; inf if the run broke down.
    ``extra``: deck text appended."""
    from sphinxpy.run import Simulation
    from sphinxpy.io.history import diagnostics
    sim = Simulation(parse_deck_text(BOX_2D.format(method=method) + extra, filename="box.deck"))
    sim.state.v[:, 1] = 5e-4 * np.cos(np.pi * sim.state.x[:, 0] / 4.0)
    sim.start()
    try:
        sim.advance_to(t_end)
    except Exception:
        return np.inf
    return diagnostics(sim.state)["total"] / sim.reference["total"]


@pytest.mark.parametrize("method, tol", [("sph", 2e-5), ("mls", 2e-5), ("mls  order = 2", 2e-5)])
def test_box_with_free_surfaces_conserves_energy(method, tol):
    """The reference for the next test: standard SPH, linear and quadratic MLS keep the box's
    energy over 2 ms (measured 5.1e-6, 3.5e-6, 3.6e-7).  Quadratic MLS needs the MLS Courant
    factor of fortran/hydro/pass2_stress_difference.f90: without it the box gained 12% at cfl 0.3 (x4 at h = 2 dx)."""
    ratio = box_energy(method)
    print(f"\n{method} box: energy / initial at 2 ms {ratio:.8f}")
    assert abs(ratio - 1) < tol, f"energy ratio {ratio:.8f} (tol {tol})"


@pytest.mark.parametrize("ndim", [2, 3])
def test_deck_refuses_stress_difference_in_2d_and_3d(ndim):
    """In 2D the stress-difference method gains energy at free surfaces (measured on the box
    above: x6.7 over 2 ms, breakdown at 3.3 ms; x1.096 with conservative smoothing), so a 2D or
    3D deck is refused with a one-line error naming the file, line and keyword, and the fix;
    the 1D decks (swegle, tension flyer) keep the method."""
    from sphinxpy.errors import DeckError
    from sphinxpy.materials.table import MaterialTable
    text = BOX_2D.format(method=SD).replace("geometry 2d", f"geometry {ndim}d")
    if ndim == 3:
        text = text.replace("lower = -2 -0.5 cm  upper = 2 0.5 cm",
                            "lower = -2 -0.5 -0.5 cm  upper = 2 0.5 0.5 cm")
    with pytest.raises(DeckError) as err:
        MaterialTable.from_deck(parse_deck_text(text, filename="box.deck"))
    message = str(err.value)
    print(f"\n{message}")
    assert message.startswith("box.deck:5: method: stress-difference"), message
    assert err.value.keyword == "stress-difference", err.value.keyword
    assert "method mls" in message and "artificial_stress" in message, message
    one_d = read_deck(DECKS / "swegle_stress_difference.deck")
    assert MaterialTable.from_deck(one_d).names, "the 1D stress-difference deck was refused"
