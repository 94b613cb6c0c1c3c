"""Bond breaking: the bonds set up, when they break, what a broken bond does, and that it is
reproducible (threads, restarts) -- the paper's "New Directions in Fracture Work".

The bar is the uniform 1D steel bar of test_damage.py (its interior at rest keeps a uniform
tension): with bond_stress below the tension every interior bond breaks at the first
evaluation and the particles then feel no force; above it none does.
"""

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from sphinxpy.deck import parse_deck_text
from sphinxpy.physics.damage import broken_bonds, broken_pairs
from sphinxpy.physics.damage_setup import BOND_REACH, bond_key, initial_bonds
from sphinxpy.run import Simulation

from helpers import DECKS, assert_states_equal
from test_damage import RHO0, _with_threads, interior

BAR = """
title    uniform steel bar with bonds
geometry 1d
time     stop = 0.2 us  cfl = 0.3
hydro    density = continuity  smoothing = rate  kernel = cubic
viscosity alpha = 1.0  beta = 2.0
resolution dx = {dx} cm  h_over_dx = 1.5
material steel  preset = steel4340  eos = gruneisen  strength = epp  damage = bonds  bond_stress = {sc}
body box  material = steel  lower = -1.0 cm  upper = 1.0 cm  density = {rho} g/cc  energy = 0
"""


def bar(sc="10 kbar", rho=0.99 * RHO0, dx=0.01):
    sim = Simulation(parse_deck_text(BAR.format(sc=sc, rho=rho, dx=dx), filename="bonds.deck"))
    sim.start()
    return sim


def test_initial_bonds_are_the_pairs_within_reach_both_ways():
    """Random 2D points: each particle's bonds are exactly the partners closer than
    BOND_REACH (h_i + h_j) (brute force), ascending, and every bond is seen from both ends."""
    rng = np.random.default_rng(3)
    x = np.zeros((300, 3))
    x[:, :2] = rng.random((300, 2))
    h = 0.03 + 0.02 * rng.random(300)
    ids = rng.permutation(300).astype(np.int64) * 3 + 7
    start, values = initial_bonds(x, h, ids, np.ones(300, dtype=bool))
    d = cdist(x, x)
    near = (d < BOND_REACH * (h[:, None] + h[None, :])) & ~np.eye(300, dtype=bool)
    for i in range(0, 300, 7):
        got = values[start[i]:start[i + 1]]
        assert np.all(np.diff(got) > 0) and np.all(got % 2 == 0)
        assert np.array_equal(np.sort(got), np.sort(2 * bond_key(ids[near[i]])))
    assert start[-1] == near.sum()


def test_bonds_to_mirror_images_through_a_reflecting_plane():
    """decks/bonds_2d.deck: the particles near the symmetry plane x = 0 have bonds to their
    partners' mirror images (image bit 1), and a particle's bond to its own image exists for
    the particles within reach of the plane."""
    sim = Simulation(parse_deck_text((DECKS / "bonds_2d.deck").read_text(),
                                     filename="bonds_2d.deck"))
    st = sim.state
    key = st.bonds // 2
    image = key % 8
    owner = np.repeat(np.arange(st.n), np.diff(st.bonds_start))
    assert set(np.unique(image)) == {0, 1}
    self_image = (image == 1) & (key // 8 == st.id[owner])
    reach = BOND_REACH * 2 * st.h
    assert np.array_equal(np.sort(owner[self_image]),
                          np.flatnonzero(2 * np.abs(st.x[:, 0]) < reach))


def test_bonds_break_in_tension_above_the_bond_stress_only():
    """The bar stretched to 1.64 GPa: bond_stress = 1 GPa breaks every interior bond within the
    kernel support (the partners at dx and 2 dx, and those at 3 dx that round-off puts inside)
    at the first evaluation, after which the interior particles feel no force (a = 0 exactly) and
    keep their state; bond_stress = 2 GPa breaks none and the bar stays in tension.  A
    compressed bar (P > 0) breaks none."""
    weak, strong = bar("10 kbar"), bar("20 kbar")
    inner = interior(weak.state)
    b_weak = broken_bonds(weak.state)
    x = weak.state.x[:, 0]
    in_support = np.sum(np.abs(x[:, None] - x[None, :]) < 2 * weak.state.h[:, None], axis=1) - 1
    assert np.all(b_weak[inner] == in_support[inner]) and np.all(in_support[inner] >= 4), \
        "not every bond in the support broke"
    assert np.all(weak.state.a[inner] == 0.0)
    assert np.all(broken_bonds(strong.state) == 0)
    weak.advance_to(0.1)
    strong.advance_to(0.1)
    assert np.all(weak.state.v[inner] == 0.0) and np.all(weak.state.p[inner] < -0.015)
    print(f"bond_stress 1 GPa: {b_weak.sum()} bonds broken; 2 GPa: "
          f"{broken_bonds(strong.state).sum()}")
    compressed = bar("1 kbar", rho=1.01 * RHO0)
    compressed.advance_to(0.05)
    assert np.all(broken_bonds(compressed.state)[interior(compressed.state)] == 0)


def test_broken_bonds_persist_and_pairs_are_listed_once():
    """A broken bond stays broken when the particles come back together, and broken_pairs
    lists each broken pair once (smaller id first), as the fragment finder reads them."""
    sim = bar("10 kbar")
    st = sim.state
    before = st.bonds.copy()
    st.v[:, 0] = -0.01 * st.x[:, 0]            # squeeze the bar: every pair compresses
    sim.advance_to(0.2)
    assert np.all((st.bonds & 1) >= (before & 1)), "a broken bond healed"
    pairs = broken_pairs(st.id, st.bonds_start, st.bonds)
    assert np.all(pairs[:, 0] < pairs[:, 1])
    assert 2 * len(pairs) == np.sum(st.bonds & 1), "each broken bond is seen from both ends"


def test_bond_deck_splits_the_disc_in_two():
    """decks/bonds_2d.deck: at 1.5 us the two largest fragments are the halves of the disc
    (each 40-50 % of the mass), mirror images of each other."""
    from sphinxpy.analysis.fragments import Particles, find_fragments
    sim = Simulation(parse_deck_text((DECKS / "bonds_2d.deck").read_text(),
                                     filename="bonds_2d.deck"))
    sim.start()
    sim.advance_to(1.5)
    st = sim.state
    frags = find_fragments(Particles(st.x, st.v, st.m, st.h, st.mat, np.zeros(st.n), st.id,
                                     st.t, 2, ["ceramic"]), 1.0, 1.0,
                           broken_pairs(st.id, st.bonds_start, st.bonds))
    share = frags.fragments.mass[:2] / frags.total_mass
    ycom = frags.fragments.com[:2, 1]
    print(f"{len(frags.fragments)} fragments; the largest two: {share} of the mass at y = {ycom}")
    assert np.all((share > 0.4) & (share < 0.5)) and ycom[0] * ycom[1] < 0


def test_bond_breaking_is_bitwise_independent_of_threads():
    """The 2000-particle bar stretched beyond the bond strength: bonds broken and the states
    bitwise the same with 1 and 2 threads."""
    def run():
        sim = bar("10 kbar", rho=0.99 * RHO0, dx=0.001)
        sim.advance_to(0.02)
        return sim.state
    one, two = _with_threads(1, run), _with_threads(2, run)
    assert one.n >= 2000 and np.sum(one.bonds & 1) > 0
    assert_states_equal(one, two)


def test_restart_keeps_broken_bonds_bitwise(tmp_path):
    """decks/bonds_2d.deck restarted from its 0.75 us checkpoint (bonds broken) ends bitwise
    equal to the uninterrupted run at 1.5 us; the file holds the ragged bonds."""
    from sphinxpy.io import restart
    text = (DECKS / "bonds_2d.deck").read_text()
    full = Simulation(parse_deck_text(text, filename="bonds_2d.deck"))
    full.run(tmp_path / "full", progress=False)
    checkpoint = sorted((tmp_path / "full").glob("restart_*.h5"))[0]
    data = restart.read_restart(checkpoint)
    assert data.time == pytest.approx(0.75) and np.sum(data.arrays["bonds"] & 1) > 0
    from sphinxpy.analysis.fragments import read_particles
    snapshot = read_particles(checkpoint)           # sphinxpy fragments on the restart file
    assert snapshot.has_damage and 2 * len(snapshot.broken) == np.sum(data.arrays["bonds"] & 1)
    resumed = Simulation(parse_deck_text(text, filename="bonds_2d.deck"))
    restart.restore(resumed, data)
    resumed.run(tmp_path / "resumed", progress=False, resume=True)
    assert_states_equal(full.state, resumed.state, "differs after the restart")
