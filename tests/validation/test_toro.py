"""Toro's shock tubes 1-5 (Toro 2009, Riemann Solvers and Numerical Methods for Fluid
Dynamics, 3rd ed., chapter 4, table 4.1) with the default settings, against the exact Riemann
solution (issue 12, point 3): L1(rho) converges at an observed order of at least 0.9 from 400 to
1600 particles per unit length of the left state, and the star pressure and velocity on the
plateaus are within 0.5% at 1600 (test 2, the 123 problem: the star pressure within 10%).

Each tube is long enough that its free ends' rarefactions stay out of the compared window (the
wave fan with a quarter of its width on each side; sphinxpy.analysis.known_answers).  Slow: a
few minutes.
"""

import numpy as np
import pytest

from sphinxpy.analysis.convergence import TORO, measure, toro_deck

RESOLUTIONS = (400, 1600)


@pytest.fixture(scope="module")
def runs():
    return {(t, n): measure(toro_deck(t, n)) for t in TORO for n in RESOLUTIONS}


@pytest.mark.slow
@pytest.mark.parametrize("test", [1, 3, 4, 5])
def test_density_converges_at_first_order(runs, test):
    coarse, fine = (runs[test, n].errors["L1(rho)"] for n in RESOLUTIONS)
    order = np.log(coarse / fine) / np.log(RESOLUTIONS[1] / RESOLUTIONS[0])
    print(f"Toro {test}: L1(rho) {coarse:.3e} -> {fine:.3e}, observed order {order:.2f}")
    assert order >= 0.9, f"Toro {test}: observed order {order:.2f} < 0.9 ({coarse:.3e} -> {fine:.3e})"


@pytest.mark.slow
@pytest.mark.parametrize("test", [1, 3, 4, 5])
def test_plateau_within_half_a_percent(runs, test):
    errors = runs[test, RESOLUTIONS[-1]].errors
    print(f"Toro {test}: p* {errors['p*']:+.2e}, u* {errors['u*']:+.2e}")
    for key in ("p*", "u*"):
        assert abs(errors[key]) < 5e-3, f"Toro {test}: {key} off by {errors[key]:+.2e} (tolerance 0.5%)"


@pytest.mark.slow
def test_123_problem_star_pressure_within_ten_percent(runs):
    """Test 2: two rarefactions leave a near-vacuum star region (p* = 0.00189, rho* = 0.0219)
    that 1600 particles per cm resolve with a handful of particles."""
    errors = runs[2, RESOLUTIONS[-1]].errors
    print(f"Toro 2: p* {errors['p*']:+.2e}")
    assert abs(errors["p*"]) < 0.1, f"Toro 2: p* off by {errors['p*']:+.2e} (tolerance 10%)"
