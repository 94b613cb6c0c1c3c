"""Monaghan's artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001).

R_i = -epsilon (tensile principal part of sigma_i/rho_i^2), added in the pair
loop as m_j (R_i + R_j) f_ij^n . grad_i W_ij to dv/dt and as the matching
-m_j f_ij^n v_ij . R_i . grad_i W_ij to de/dt (fortran/hydro/pass2_sph.f90,
fortran/sph_artificial_stress.f90).  Checked here: R against a numpy
eigen-decomposition in 1, 2 and 3D; momentum and total energy conserved to
round-off with it on; epsilon = 0 (and no deck section) bitwise the same as
without it; and the Swegle bar of tests/test_swegle.py stays bounded with
`artificial_stress epsilon = 0.3 n = 4`.
"""

import numpy as np
import pytest

from sphinxpy import core, probes
from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation

from helpers import DECKS, net_force_and_power
from test_core import GAS, random_state
from test_swegle import kicked_state, run_swegle_text

EPS = 0.3


def voigt_to_full(s):
    """(n, 6) Voigt xx, yy, zz, xy, yz, xz -> (n, 3, 3)."""
    i, j = [0, 1, 2, 0, 1, 0], [0, 1, 2, 1, 2, 2]
    full = np.zeros((s.shape[0], 3, 3))
    full[:, i, j] = s
    full[:, j, i] = s
    return full


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_artificial_stress_is_the_tensile_principal_part(ndim):
    """R = Q diag(-eps max(lambda, 0)) Q^T of the ndim x ndim block of sigma/rho^2 (numpy eigh)."""
    rng = np.random.default_rng(3)
    n = 200
    rho = rng.uniform(0.5, 2.0, n)
    p = rng.standard_normal(n)
    s = rng.standard_normal((n, 6))
    r = voigt_to_full(probes.artificial_stress(ndim, rho, p, s, EPS))
    sig = voigt_to_full(s) - p[:, None, None] * np.eye(3)
    block = sig[:, :ndim, :ndim] / rho[:, None, None] ** 2
    lam, q = np.linalg.eigh(block)
    want = np.einsum("nab,nb,ncb->nac", q, -EPS * np.clip(lam, 0.0, None), q)
    scale = np.abs(block).max()
    assert np.abs(r[:, :ndim, :ndim] - want).max() < 1e-13 * scale
    assert np.all(r[:, ndim:, :] == 0.0) and np.all(r[:, :, ndim:] == 0.0)
    assert np.any(lam > 0) and np.any(lam < 0)      # both branches exercised


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("with_stress", [False, True])
def test_conservation_with_artificial_stress(ndim, with_stress):
    """sum m a = 0 and sum m (v.a + de/dt) = 0 to round-off with R on, and R changes a and de/dt."""
    st = random_state(ndim, with_stress=with_stress)
    st.e[:] *= -1.0                                   # negative pressure: tension everywhere
    ctl = core.Controls(ndim=ndim, density="continuity", balsara=True, art_epsilon=EPS)
    core.derivatives(st, ctl, GAS)
    force, power = net_force_and_power(st)
    assert force < 1e-13, f"relative net force {force:.3e}"
    assert power < 1e-13, f"relative net power {power:.3e}"
    ref = random_state(ndim, with_stress=with_stress)
    ref.e[:] *= -1.0
    core.derivatives(ref, core.Controls(ndim=ndim, density="continuity", balsara=True), GAS)
    assert np.max(np.abs(st.a - ref.a)) > 1e-3 * np.max(np.abs(ref.a))
    assert np.max(np.abs(st.dedt - ref.dedt)) > 1e-3 * np.max(np.abs(ref.dedt))


def test_compression_has_no_artificial_stress():
    """Pure compression (P > 0, S = 0): every principal stress is compressive, R = 0, forces unchanged."""
    a, b = random_state(2), random_state(2)
    core.derivatives(a, core.Controls(ndim=2, art_epsilon=EPS), GAS)
    core.derivatives(b, core.Controls(ndim=2), GAS)
    assert np.all(a.p > 0)
    assert np.array_equal(a.a, b.a) and np.array_equal(a.dedt, b.dedt)


def test_epsilon_zero_is_bitwise_without_the_section():
    """No section, and `artificial_stress epsilon = 0`, give the same controls and bitwise
    the same 30 steps of a tensile 2D state with strength."""
    text = (DECKS / "rings.deck").read_text()
    plain = core.Controls.from_deck(parse_deck_text(text))
    zero = core.Controls.from_deck(parse_deck_text(text + "\nartificial_stress epsilon = 0\n"))
    on = core.Controls.from_deck(parse_deck_text(text + "\nartificial_stress epsilon = 0.3 n = 6\n"))
    assert plain.art_epsilon == 0.0 and plain.art_n == 4 and zero == plain
    assert (on.art_epsilon, on.art_n) == (0.3, 6)

    def steps(**kw):
        st = random_state(2, with_stress=True, seed=8)
        st.e[:] *= -1.0
        ctl = core.Controls(ndim=2, **kw)
        core.derivatives(st, ctl, GAS)
        core.advance(st, ctl, GAS, 1e9, 30)
        return st
    a, b, c = steps(), steps(art_epsilon=0.0, art_n=6), steps(art_epsilon=EPS)
    for name, arr in a.arrays().items():
        assert np.array_equal(arr, getattr(b, name)), f"field {name} differs with epsilon = 0"
    assert not np.array_equal(a.x, c.x)


def test_swegle_run_identical_with_epsilon_zero():
    """The kicked Swegle bar run to 0.5 us through the deck: `artificial_stress epsilon = 0`
    leaves every field bitwise the same as the deck without the section; epsilon = 0.3 does not."""
    base = (DECKS / "swegle.deck").read_text()

    def final(text):
        return kicked_state(text, 0.5)
    a = final(base)
    b = final(base + "\nartificial_stress epsilon = 0  n = 2\n")
    c = final(base + "\nartificial_stress epsilon = 0.3\n")
    assert a.step == b.step > 0
    for name, arr in a.arrays().items():
        assert np.array_equal(arr, getattr(b, name)), f"field {name} differs with epsilon = 0"
    assert not np.array_equal(a.v, c.v)


def test_swegle_bar_is_stable_with_artificial_stress():
    """Swegle bar (decks/swegle.deck, method sph) with `artificial_stress epsilon = 0.3 n = 4`:
    the perturbation stays below 1.5 A0 over 40 periods (standard SPH alone: x239)."""
    text = (DECKS / "swegle.deck").read_text() + "\nartificial_stress epsilon = 0.3  n = 4\n"
    n, amp, gap = run_swegle_text(text)
    a0 = amp[n <= 5].max()
    bound = amp.max() / a0
    late = amp[n >= 20].max() / a0
    print(f"\nSPH + artificial stress: A0 = {a0:.2e} dx, max amplitude / A0 over {n[-1]:.0f} periods "
          f"{bound:.3f} (after 20 periods {late:.3f}), final {amp[-1] / a0:.3f}, "
          f"smallest spacing {gap.min():.4f} dx")
    assert n[-1] >= 20
    assert bound < 1.5, f"amplitude bound {bound:.3f} A0 (tol 1.5)"
    assert gap.min() > 0.95, f"smallest spacing {gap.min():.4f} dx"


def test_artificial_stress_identical_with_one_and_two_threads():
    """A 3D jittered block in tension with stress and R on, 3000 particles, 20 steps: bitwise
    the same with 1 and 2 threads."""
    from helpers import assert_thread_count_independent

    def make():
        st = random_state(3, n=3000, with_stress=True, seed=5)
        st.e[:] *= -1.0                                    # tension everywhere
        st.v *= 0.01
        return st
    assert_thread_count_independent(make, core.Controls(ndim=3, density="continuity",
                                                        art_epsilon=EPS), GAS)
