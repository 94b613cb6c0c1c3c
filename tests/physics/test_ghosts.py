"""Ghost particles (fortran/boundary/bnd_ghosts.f90): a reflecting plane made of ghosts gives
the state of the mirrored, doubled problem, to round-off, in 1D, 2D and 3D, for every method.

The half problem lives in x > 0 with a symmetry plane at x = 0; the doubled problem is it plus
its mirror image (x -> -x, v_x -> -v_x, S_xy and S_xz -> -S_xy, -S_xz) and no plane.  Both run
the same steps; the half run's particles must match their counterparts of the doubled run to
round-off (the pair sums run in other orders, so the bits may differ).
"""

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import DeckError, parse_deck_text
from sphinxpy.materials import MaterialTable
from sphinxpy.physics.boundary import MAX_PLANES, PER_PLANE
from sphinxpy.state import ParticleState

MATS = MaterialTable(["m"], [{"gamma": 1.4, "shear": 0.3, "yield": 0.05}], eos=["ideal-gas"],
                     strength=["epp"])
SIDE = {1: 30, 2: 12, 3: 7}
TOL = 1e-9


def planes(*specs):
    """The planes control: (kind, axis, a, b) of each given plane (b = 0 if not given), the
    rest none."""
    out = [0.0] * (PER_PLANE * MAX_PLANES)
    for k, spec in enumerate(specs):
        spec = tuple(spec) + (0.0,) * (PER_PLANE - len(spec))
        out[PER_PLANE * k:PER_PLANE * (k + 1)] = spec
    return tuple(out)


def half_state(ndim, seed=2, side=None):
    """A jittered block in 0 < x < 1 (and 0..1 in the other axes) with random v, e, S."""
    rng = np.random.default_rng(seed)
    side = side or SIDE[ndim]
    axes = np.meshgrid(*([(np.arange(side) + 0.5) / side] * ndim), indexing="ij")
    pts = np.stack([a.ravel() for a in axes], axis=1)
    st = ParticleState(len(pts), packages=("strength",))
    st.x[:, :ndim] = pts + 0.15 / side * rng.uniform(-1, 1, pts.shape)
    st.v[:, :ndim] = 0.02 * rng.standard_normal(pts.shape)
    st.rho[:] = rng.uniform(0.9, 1.1, st.n)
    st.m[:] = st.rho / side ** ndim
    st.h[:] = 1.3 / side
    st.e[:] = rng.uniform(0.8, 1.2, st.n)
    s = 0.01 * rng.standard_normal((st.n, 6))
    s[:, :3] -= s[:, :3].mean(axis=1, keepdims=True)
    if ndim < 3:
        s[:, 4:] = 0.0
    if ndim < 2:
        s[:, 3] = 0.0
    st.s[:] = s
    st.id[:] = np.arange(st.n)
    return st


def mirrored(half):
    """The half state and its mirror image in x = 0, as one state (the mirror second)."""
    n = half.n
    st = ParticleState(2 * n, packages=("strength",))
    for name in ("x", "v", "e", "rho", "h", "m", "mat", "s", "eps_p"):
        a, b = getattr(half, name), getattr(st, name)
        b[:n] = a
        b[n:] = a
    st.x[n:, 0] *= -1
    st.v[n:, 0] *= -1
    st.s[n:, 3] *= -1
    st.s[n:, 5] *= -1
    st.id[:] = np.arange(2 * n)
    return st


def run(st, ctl, steps=15):
    core.derivatives(st, ctl, MATS)
    core.advance(st, ctl, MATS, 1e30, steps)
    return st


CASES = [dict(method="sph", art_epsilon=0.3), dict(method="sph", density="continuity"),
         dict(method="stress-difference", smoothing_alpha=0.1), dict(method="mls", mls_order=1),
         dict(method="mls", mls_order=2, balsara=True)]


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(f"{k}={v}" for k, v in c.items()))
def test_reflecting_plane_equals_the_mirrored_doubled_problem(ndim, case):
    half = run(half_state(ndim), core.Controls(ndim=ndim, planes=planes((1, 1, 0.0)), **case))
    full = run(mirrored(half_state(ndim)), core.Controls(ndim=ndim, **case))
    assert half.step == full.step and abs(half.t - full.t) <= 1e-12 * full.t
    n = half.n
    worst = {}
    for name in ("x", "v", "e", "rho", "h", "s", "a", "dedt", "p"):
        a, b = getattr(half, name), getattr(full, name)[:n]
        scale = np.abs(b).max() + 1e-300
        worst[name] = np.abs(a - b).max() / scale
    print(f"\n{ndim}D {case}: largest difference / scale {max(worst.values()):.1e} ({worst})")
    assert max(worst.values()) < TOL, f"half run with ghosts differs from the doubled run: {worst}"
    assert np.all(half.nneigh >= full.nneigh[:n]), "ghosts missing from neighbour counts"


def test_two_planes_make_the_corner_image():
    """Planes x = 0 and y = 0 in 2D: the quarter equals the fourfold mirrored problem."""
    quarter = half_state(2, seed=5)
    ctl = core.Controls(ndim=2, planes=planes((1, 1, 0.0), (1, 2, 0.0)), art_epsilon=0.3)
    half = mirrored(quarter)                                  # x mirrored
    full = ParticleState(2 * half.n, packages=("strength",))
    for name in ("x", "v", "e", "rho", "h", "m", "mat", "s"):
        getattr(full, name)[:half.n] = getattr(half, name)
        getattr(full, name)[half.n:] = getattr(half, name)
    full.x[half.n:, 1] *= -1
    full.v[half.n:, 1] *= -1
    full.s[half.n:, 3] *= -1
    run(quarter, ctl)
    run(full, core.Controls(ndim=2, art_epsilon=0.3))
    err = np.abs(quarter.x - full.x[:quarter.n]).max() / np.abs(full.x).max()
    assert err < TOL, f"corner: positions differ by {err:.1e} of their scale"


DECK = """geometry 2d
time stop = 0.1
resolution dx = 0.1
material gas  eos = ideal-gas
body box  material = gas  lower = 0 0  upper = 1 1  density = 1  pressure = 1
boundary reflect  axis = {axis}  position = 0
"""


def test_deck_boundary_reaches_the_controls():
    deck = parse_deck_text(DECK.format(axis="y"), filename="b.deck")
    assert core.Controls.from_deck(deck).planes[:4] == (1, 2, 0.0, 0.0)
    with pytest.raises(DeckError, match="axis = z in a 2d deck"):
        core.Controls.from_deck(parse_deck_text(DECK.format(axis="z"), filename="b.deck"))


def test_ghosts_bitwise_independent_of_threads():
    """With a reflecting plane, 1 and 2 threads give bitwise the same state (3D, 2744 particles)."""
    from helpers import assert_thread_count_independent
    assert_thread_count_independent(
        lambda: half_state(3, seed=8, side=14),
        core.Controls(ndim=3, planes=planes((1, 1, 0.0)), art_epsilon=0.3), MATS, steps=5)
