"""Release of a pre-stressed 1D slab at its free ends (decks/swegle.deck, no kick).

The bar (4 cm, EOS P = rho0 c0^2 (rho/rho0 - 1), c0 = 0.5 cm/us) starts at rest in uniform
tension (rho = 0.99 rho0, P0 = -6.75 kbar) or compression (rho = 1.01 rho0, P0 = +6.68 kbar).
Exactly, a release wave runs in from each free end at c0 (c = c0 at every density for this
EOS), leaving sigma = 0 and the velocity u = c0 ln(rho0/rho) behind it (the Riemann
invariant u + c0 ln rho is constant across the simple wave).  Measured at 1 and 2 us: the
pressure of the end particle, the front (where P crosses P0/2, interpolated between
particles) and its speed between the two times, the mean velocity over the released part
(away from the front and the end), and (kinetic + internal) / kinetic energy (the total is
zero exactly: e = 0 and the EOS does not depend on e).

Before the free-surface term of the stress-difference method (fortran/hydro/pass2_stress_difference.f90) its
ends did not release at all: a uniform stress exerted no force anywhere.
"""

import numpy as np
import pytest

from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation
from sphinxpy.io.history import diagnostics

from helpers import DECKS

C0, RHO0, DX = 0.5, 2.7, 0.01      # cm/us, g/cm^3, cm (the deck's)


def release(method, rho, h_over_dx=1.0):
    """{t: (end P/P0, front distance from the initial end [cm], released velocity, energy ratio)}."""
    text = (DECKS / "swegle.deck").read_text() + f"\nmethod {method}\n"
    text = text.replace("h_over_dx = 1.0", f"h_over_dx = {h_over_dx}")
    text = text.replace("density = 2.673 g/cc", f"density = {rho} g/cc")
    sim = Simulation(parse_deck_text(text, filename="release.deck"))
    st = sim.state
    sim.start()
    p0, x_end = st.p.mean(), st.x[:, 0].min()
    out = {}
    for t in (1.0, 2.0):
        sim.advance_to(t)
        order = np.argsort(st.x[:, 0])
        x, p, v = st.x[order, 0], st.p[order], st.v[order, 0]
        k = int(np.argmax(p / p0 > 0.5))            # first particle (from the left) past P0/2
        f = (0.5 - p[k - 1] / p0) / (p[k] / p0 - p[k - 1] / p0)
        front = x[k - 1] + f * (x[k] - x[k - 1]) - x_end
        behind = (x - x_end > 0.2 * front) & (x - x_end < 0.6 * front)
        d = diagnostics(st)
        out[t] = (p[0] / p0, front, float(v[behind].mean()), d["total"] / d["kinetic"])
    return out


@pytest.mark.parametrize("rho, h_over_dx", [(2.673, 1.0), (2.727, 1.0), (2.673, 1.5), (2.727, 1.5)])
def test_stress_difference_free_end_releases_at_the_sound_speed(rho, h_over_dx):
    """The end's pressure falls below 3% of P0, the front runs at c0 within 3% (measured
    0.982 .. 1.005 c0) and the released material moves at c0 ln(rho0/rho) within 2% (measured
    0.997 .. 1.006).  The energy error is bounded, not small: (KE + IE)/KE measured -5e-5 ..
    -6e-3 in tension, +4.4e-2 .. +7.5e-2 in compression at 2 us (energy is created there)."""
    out = release("stress-difference", rho, h_over_dx)
    speed = out[2.0][1] - out[1.0][1]
    u_exact = C0 * np.log(RHO0 / rho)
    end, _, u, energy = out[2.0]
    kind = "tension" if rho < RHO0 else "compression"
    print(f"\nstress difference, {kind}, h = {h_over_dx} dx: end P/P0 {out[1.0][0]:.4f} (1 us) "
          f"{end:.4f} (2 us); front speed {speed:.4f} cm/us = {speed / C0:.4f} c0; released u "
          f"{u:.5f} = {u / u_exact:.4f} of c0 ln(rho0/rho); (KE + IE)/KE {out[1.0][3]:+.2e} (1 us) "
          f"{energy:+.2e} (2 us)")
    assert abs(end) < 0.03, f"end pressure {end:.4f} P0 (tol 0.03)"
    assert abs(speed / C0 - 1) < 0.03, f"front speed {speed / C0:.4f} c0 (tol 3%)"
    assert abs(u / u_exact - 1) < 0.02, f"released velocity {u / u_exact:.4f} of exact (tol 2%)"
    assert abs(energy) < 0.1, f"energy error {energy:.3e} of the kinetic energy (tol 0.1)"
