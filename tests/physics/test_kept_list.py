"""The neighbour list kept by the core between calls (step_driver): a run advanced in many
short calls is the run advanced in one, bit for bit, also when calls for other states come
in between, and a kept list is used only for the reference (x0, h0) it was built from."""

import numpy as np

from sphinxpy import core
from sphinxpy.materials import MaterialTable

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
