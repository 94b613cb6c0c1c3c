"""Reuse of the neighbour list.  Kept by the core between calls (step_driver): a run
advanced in many short calls is the run advanced in one, bit for bit, also when calls for
other states come in between, and a kept list is used only for the reference (x0, h0) it
was built from.  Reused over steps with the skin measured from a common displacement
(neigh_cells): a rigid translation never rebuilds it, and colliding bodies miss no pair."""

import numpy as np

from sphinxpy import core
from sphinxpy.materials import MaterialTable
from sphinxpy.state import ParticleState

from helpers import assert_states_equal
from test_core import random_state

GAS = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])
CTL = core.Controls(ndim=2, density="continuity", h_mode="fixed")


def started(seed):
    """A jittered 2D gas state with its derivatives at t = 0."""
    st = random_state(2, n=900, seed=seed)
    st.v *= 0.05
    core.derivatives(st, CTL, GAS)
    return st


def test_short_calls_equal_one_long_call_with_other_states_between():
    """20 one-step calls of state A, each followed by a call for state B, equal 20 steps in one."""
    one = started(3)
    core.advance(one, CTL, GAS, 1e9, 20)
    many, other = started(3), started(4)
    builds = 0
    for _ in range(20):
        builds += core.advance(many, CTL, GAS, 1e9, 1).builds
        core.advance(other, CTL, GAS, 1e9, 1)
    assert_states_equal(one, many, why="differs between one call and 20 interleaved calls")
    assert builds >= 20, f"A's list was rebuilt in only {builds} of 20 calls though B's came between"


def test_kept_list_is_reused_only_for_its_reference():
    """Calls in a row reuse the list (no build); a changed reference (x0) makes a new one."""
    st = started(5)
    first = core.advance(st, CTL, GAS, 1e9, 1).builds
    again = core.advance(st, CTL, GAS, 1e9, 1).builds
    assert again == 0, f"{again} builds in a call right after another of the same state"
    st.x0[0, 0] = np.nextafter(st.x0[0, 0], np.inf)           # one bit of the reference
    moved = core.advance(st, CTL, GAS, 1e9, 1).builds
    assert moved >= 1, f"a changed reference gave {moved} builds (first call: {first})"


def brute_force_counts(st):
    """Neighbours j != i with |x_i - x_j| < h_i + h_j (inside the support 2 h_ij), by pairs."""
    from scipy.spatial import cKDTree
    pairs = cKDTree(st.x).query_pairs(2 * st.h.max(), output_type="ndarray")
    i, j = pairs.T
    inside = np.linalg.norm(st.x[i] - st.x[j], axis=1) < st.h[i] + st.h[j]
    return np.bincount(np.r_[i[inside], j[inside]], minlength=st.n)


def test_translating_body_keeps_its_list():
    """A block of stress-free water moving as a whole travels 100 skins without a rebuild."""
    water = MaterialTable(["water"], [{"rho0": 1.0, "c0": 1.0, "s": 0.0, "gamma0": 0.0,
                                       "gamma_a": 0.0}], eos=["gruneisen"])
    side = 30
    st = ParticleState(side * side)
    grid = (np.indices((side, side)).reshape(2, -1).T + 0.5) / side
    st.x[:, :2] = grid
    st.rho[:], st.m[:], st.h[:] = 1.0, 1.0 / side ** 2, 1.3 / side
    st.v[:, 0] = 50.0                            # 50 times the sound speed, in x
    core.derivatives(st, CTL, water)
    builds = core.advance(st, CTL, water, 1e9, 30).builds
    travelled = st.x[:, 0].min() - grid[:, 0].min()
    assert travelled > 100 * CTL.skin * st.h[0], f"the block travelled only {travelled:.3g} cm"
    assert builds == 0, f"{builds} list builds in 30 steps of a rigid translation"


def test_colliding_blocks_miss_no_pair():
    """Two blocks driven into each other: every pair inside the support is found, every step."""
    a, b = started(7), started(8)
    st = ParticleState(a.n + b.n)
    for name in ("x", "v", "rho", "m", "h", "e"):
        getattr(st, name)[:] = np.concatenate([getattr(a, name), getattr(b, name)])
    st.x[b.n:, 0] += 1.05                        # side by side, a small gap between them
    st.v[:a.n, 0] += 1.0                         # closing at 2 cm/us
    st.v[a.n:, 0] -= 1.0
    core.derivatives(st, CTL, GAS)
    builds = 0
    for step in range(30):
        builds += core.advance(st, CTL, GAS, 1e9, 1).builds
        missing = brute_force_counts(st) - st.nneigh
        assert not missing.any(), (f"step {step + 1}: {int(missing.max())} pairs inside the "
                                   f"support missing from the list (tolerance 0)")
    assert builds > 0, "the blocks closed in without a single list build: the test saw no rebuild"
