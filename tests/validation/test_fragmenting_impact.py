"""A 2D impact that fragments (decks/impact_2d_fragments.deck, SPHSF): fragment count and mass
distribution over 8 flaw realisations at two resolutions, with their scatter.

Statistical fracture gives a sample per run; the ensemble (sphinxpy.analysis.ensemble) gives
the distribution.  The test checks that every realisation fragments, that the seeds give
different outcomes and the same seed the same one, and that the fragments and the dust hold
all the mass; it prints the statistics at dx = 0.01 and 0.005 cm, where the resolution
dependence of the SPHSF crack pattern shows (the flaw population is the same at both, eq. 19,
but cracks grow only through flawed particles and a fragment needs particles).
"""

import numpy as np
import pytest

from sphinxpy.analysis.ensemble import run_ensemble, run_realisation, summary

from helpers import DECKS

DECK = DECKS / "impact_2d_fragments.deck"
SEEDS = range(1, 9)


def report(label, runs):
    stats = summary(runs)
    parts = [f"{name} {stats[name][0]:.3g} +- {stats[name][1]:.2g}"
             for name in ("fragments", "largest", "dust", "damaged")]
    masses = np.concatenate([r.masses / r.total_mass for r in runs])
    print(f"{label} ({runs[0].particles} particles): " + ", ".join(parts)
          + f"; fragment masses (fraction) median {np.median(masses):.2e}, "
          f"90th percentile {np.percentile(masses, 90):.2e}")
    return stats


@pytest.mark.slow
def test_fragment_statistics_over_eight_seeds_at_two_resolutions():
    text = DECK.read_text()
    results = {}
    for dx in ("0.01", "0.005"):
        runs = run_ensemble(text, str(DECK), SEEDS, overrides=[f"resolution.dx={dx}"])
        results[dx] = report(f"dx = {dx} cm", runs)
        for r in runs:
            assert r.masses.size >= 2, f"seed {r.seed} at dx = {dx}: no fragmentation"
            closes = (r.masses.sum() + r.dust_mass) / r.total_mass - 1
            assert abs(closes) < 1e-12, f"fragments + dust miss {closes:.1e} of the mass"
        assert results[dx]["fragments"][1] > 0 or results[dx]["largest"][1] > 0, \
            "every seed gave the same fragments"
    again = run_realisation(text, str(DECK), 3)
    first = run_realisation(text, str(DECK), 3)
    assert np.array_equal(again.masses, first.masses), "the same seed gave other fragments"
    ratio = results["0.005"]["fragments"][0] / results["0.01"]["fragments"][0]
    print(f"mean fragment count at dx/2 over dx: {ratio:.2f}")


def _fragmenting_disc(nthreads, stop=1.0):
    """The deck at dx = 0.005 cm (2828 particles: the loops run in parallel) to ``stop`` [us]
    with ``nthreads`` OpenMP threads."""
    from sphinxpy import core
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.run import Simulation
    previous = core.threads()
    core.set_threads(nthreads)
    try:
        text = DECK.read_text().replace("dx = 0.01 cm", "dx = 0.005 cm")
        sim = Simulation(parse_deck_text(text, filename=DECK.name))
        sim.start()
        sim.advance_to(stop)
        return sim.state
    finally:
        core.set_threads(previous)


@pytest.mark.slow
def test_fragmenting_impact_is_bitwise_independent_of_threads():
    """2D fracture with the symmetry plane's ghosts, the flaws' ragged list and the cuts of
    fully damaged pairs: 1 and 2 threads give the same bits in every array at 1 us."""
    from helpers import assert_states_equal
    one, two = _fragmenting_disc(1), _fragmenting_disc(2)
    print(f"{one.n} particles, {one.step} steps, D = 1 in {np.sum(one.dcbrt == 1.0)}")
    assert one.n > 2000 and one.step == two.step
    assert np.sum(one.dcbrt == 1.0) > 50, "the disc should be fracturing"
    assert_states_equal(one, two)
