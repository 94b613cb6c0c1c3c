"""Contact between bodies (sphinxpy/physics/contact.py, fortran/contact/contact.f90) against
the impedance match and the conservation laws: a flyer that rebounds from a stiffer target,
two discs that collide and part, a fast impact whose bodies do not interpenetrate.

The flyer (decks/contact_flyer_1d.deck): 6061-T6 aluminium at v0 = 200 m/s onto OFHC copper
(Mie-Grueneisen Hugoniots Us = c0 + s up of Steinberg 1996).  The interface velocity u solves
rho_f (c_f + s_f (v0 - u)) (v0 - u) = rho_t (c_t + s_t u) u; when the release from the
flyer's free back face has crossed it, the flyer is at rest in the frame moving at u - (v0 - u)
(the release mirrors the shock to second order in its strength), so it leaves the target at
v_f = 2 u - v0 = -83.9 m/s: a rebound, which only a contact without tension lets happen.
"""

import numpy as np
from scipy.optimize import brentq
from scipy.spatial import cKDTree

from sphinxpy.deck import parse_deck_text
from sphinxpy.io.history import diagnostics
from sphinxpy.run import Simulation

from helpers import DECKS

# Steinberg 1996: 6061-T6 Al rho0 2.703 g/cm^3, c0 0.524 cm/us, s 1.40; OFHC Cu 8.93, 0.394,
# 1.489 (the presets al6061t6 and ofhc_copper).
AL, CU = (2.703, 0.524, 1.40), (8.93, 0.394, 1.489)
V0 = 0.02                                       # cm/us: the flyer's 200 m/s


def interface_velocity(v0, flyer, target):
    """Particle velocity u [cm/us] of the impedance match of two Us = c0 + s up Hugoniots."""
    (rf, cf, sf), (rt, ct, st) = flyer, target
    return brentq(lambda u: rf * (cf + sf * (v0 - u)) * (v0 - u) - rt * (ct + st * u) * u,
                  0.0, v0)


def deck(name, remove_contact=False, overrides=()):
    text = (DECKS / name).read_text()
    if remove_contact:
        text = "\n".join(line for line in text.splitlines() if not line.startswith("contact"))
    return parse_deck_text(text, filename=name, overrides=list(overrides))


def run_sampled(sim, samples):
    """Advance to the deck's stop time; the closest distance between particles of bodies 1
    and 2 [cm] at `samples` equal intervals (the smallest)."""
    st, closest = sim.state, np.inf
    sim.start()
    for t in np.linspace(0.0, sim.deck.section("time")["stop"], samples + 1)[1:]:
        sim.advance_to(t)
        closest = min(closest, gap(st))
    return closest


def gap(st):
    """Closest distance between particles of bodies 1 and 2 [cm]."""
    a, b = st.x[st.body == 0], st.x[st.body == 1]
    return float(cKDTree(b).query(a)[0].min())


def flyer_velocity(st):
    """Mean velocity of body 1 [cm/us] (its momentum over its mass)."""
    f = st.body == 0
    return float(st.m[f] @ st.v[f, 0] / st.m[f].sum())


def test_flyer_rebounds_from_the_target_at_the_impedance_match_velocity():
    """The flyer leaves the copper at 2 u - v0 within 3 % (measured 1.5 %), the interface open
    (a gap beyond a particle spacing), momentum to 1e-14 of the flyer's; welded (no contact
    section) the copper's tension holds the flyer back: it leaves, if at all, at less than half
    that speed."""
    u = interface_velocity(V0, AL, CU)
    expect = 2 * u - V0
    sim = Simulation(deck("contact_flyer_1d.deck"))
    st = sim.state
    p0 = float(st.m @ st.v[:, 0])
    run_sampled(sim, 4)
    v_f = flyer_velocity(st)
    err = abs(v_f / expect - 1)
    drift = abs(float(st.m @ st.v[:, 0]) - p0) / p0
    opening = gap(st) / sim.deck.section("resolution")["dx"]
    welded = Simulation(deck("contact_flyer_1d.deck", remove_contact=True))
    welded.start()
    welded.advance_to(welded.deck.section("time")["stop"])
    v_w = flyer_velocity(welded.state)
    print(f"\nflyer rebound {v_f * 1e4:.2f} m/s against 2u - v0 = {expect * 1e4:.2f} m/s "
          f"(error {err:.2%}, tolerance 3%); interface open by {opening:.2f} dx; momentum "
          f"drift {drift:.1e}; welded flyer {v_w * 1e4:+.2f} m/s")
    assert err < 0.03, f"rebound error {err:.2%} (tolerance 3%)"
    assert opening > 1.5, f"interface opened by {opening:.2f} dx only (expected > 1.5 dx)"
    assert drift < 1e-14, f"momentum drift {drift:.1e} (tolerance 1e-14)"
    assert v_w > 0.5 * expect, (f"welded flyer at {v_w * 1e4:.2f} m/s: expected to be held "
                                f"back (slower than {0.5 * expect * 1e4:.2f} m/s)")


def test_discs_collide_and_part_booking_momentum_and_energy():
    """decks/contact_discs_2d.deck: the discs meet, bounce and part: their approach velocity
    reversed, a gap beyond the contact distance at the end, momentum to 1e-14 of one disc's
    and total energy (kinetic, internal and penalty) to 1e-3 of the initial."""
    sim = Simulation(deck("contact_discs_2d.deck"))
    st = sim.state
    run_sampled(sim, 8)
    d0, d = sim.reference, diagnostics(st, sim.controls)
    p_one = float(np.abs(st.m[st.body == 0] @ st.v[st.body == 0]).max())
    momentum = max(abs(d["px"] - d0["px"]), abs(d["py"] - d0["py"])) / p_one
    energy = abs(d["total"] / d0["total"] - 1)
    v1 = st.m[st.body == 0] @ st.v[st.body == 0, 0] / st.m[st.body == 0].sum()
    opening = gap(st) / sim.deck.section("resolution")["dx"]
    print(f"\ndiscs: disc 1 leaves at {v1 * 1e4:+.2f} m/s (came at +100), final gap "
          f"{opening:.2f} dx, penalty energy {d['package']:.1e}; momentum {momentum:.1e} "
          f"(tolerance 1e-14), energy {energy:.1e} (tolerance 1e-3)")
    assert v1 < -0.001, f"disc 1 at {v1 * 1e4:+.2f} m/s: expected to rebound (< -10 m/s)"
    assert opening > 1.0 and d["package"] == 0.0, f"discs still touch (gap {opening:.2f} dx)"
    assert momentum < 1e-14, f"momentum drift {momentum:.1e} (tolerance 1e-14)"
    assert energy < 1e-3, f"energy drift {energy:.1e} (tolerance 1e-3)"


def test_fast_impact_does_not_interpenetrate():
    """decks/contact_impact_2d.deck, tungsten at 2 km/s into aluminium: the closest particles
    of the two bodies, sampled 30 times, stay more than 0.5 dx apart (measured 0.63 dx)."""
    sim = Simulation(deck("contact_impact_2d.deck"))
    closest = run_sampled(sim, 30) / sim.deck.section("resolution")["dx"]
    print(f"\nfast impact: closest particles of the two bodies {closest:.3f} dx "
          f"(tolerance > 0.5 dx)")
    assert closest > 0.5, f"bodies interpenetrate: closest {closest:.3f} dx (tolerance 0.5)"
