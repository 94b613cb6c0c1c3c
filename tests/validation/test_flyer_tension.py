"""The paper's tensile-instability flyer plate (Figs. 7, 8): decks/flyer_plate_tension.deck.

Al-Al at 390 m/s in 1D, run into the tension phase.  The measure is the largest and the
smallest spacing between neighbouring target particles at 2.5 us, in units of dx: an
intact target keeps them near 1; a gap opens where the largest exceeds 2, particles pair
where the smallest falls below 0.8.
"""

import numpy as np
import pytest

from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation

from helpers import DECKS

DX = 0.002   # cm, the deck's spacing


def final_positions(h_over_dx=1.0, method="sph", extra=""):
    """Sorted x [cm] and body index of every particle at the stop time."""
    text = (DECKS / "flyer_plate_tension.deck").read_text()
    text = text.replace("h_over_dx = 1.0", f"h_over_dx = {h_over_dx}")
    text += f"\nmethod {method}\n" + extra
    sim = Simulation(parse_deck_text(text, filename="flyer_plate_tension.deck"))
    sim.start()
    sim.advance_to(sim.deck.section("time")["stop"])
    order = np.argsort(sim.state.x[:, 0])
    return sim.state.x[order, 0], sim.state.body[order]


def target_spacing(h_over_dx=1.0, method="sph", extra=""):
    """(largest, smallest) spacing / dx between neighbouring target particles at the stop time."""
    x, body = final_positions(h_over_dx, method, extra)
    inside = (body[:-1] == 1) & (body[1:] == 1)
    gaps = np.diff(x)[inside] / DX
    return float(gaps.max()), float(gaps.min())


def test_standard_sph_opens_gaps_at_one_particle_per_h():
    big, small = target_spacing(1.0)
    print(f"SPH, h = dx: spacing {small:.2f} .. {big:.2f} dx")
    assert big > 2.0 and small < 0.8, "expected the tensile instability (gap and pairing)"


def test_standard_sph_is_stable_at_one_and_a_half_particles_per_h():
    big, small = target_spacing(1.5)
    print(f"SPH, h = 1.5 dx: spacing {small:.2f} .. {big:.2f} dx")
    assert big < 1.2 and small > 0.8


def test_artificial_stress_keeps_the_target_intact_at_one_particle_per_h():
    big, small = target_spacing(1.0, extra="artificial_stress epsilon = 0.3 n = 4\n")
    print(f"SPH + artificial stress, h = dx: spacing {small:.2f} .. {big:.2f} dx")
    assert big < 1.2 and small > 0.8


def test_mls_keeps_the_target_intact_at_one_particle_per_h():
    """method = mls (linear basis), h = dx: no gap, no pairing (the paper's Fig. 8, right)."""
    big, small = target_spacing(1.0, method="mls")
    print(f"MLS, h = dx: spacing {small:.2f} .. {big:.2f} dx")
    assert big < 1.2 and small > 0.8


def test_mls_at_one_particle_per_h_agrees_with_stable_sph():
    """MLS at h = dx and standard SPH at h = 1.5 dx (stable) end in the same state: every
    particle's position at 2.5 us within 0.3 dx (measured 0.20 dx, largest at the free ends,
    whose velocities differ by ~1%; standard SPH at h = dx: 14.9 dx)."""
    x_mls, _ = final_positions(1.0, "mls")
    x_ref, _ = final_positions(1.5, "sph")
    x_sph, _ = final_positions(1.0, "sph")
    diff = np.abs(x_mls - x_ref).max() / DX
    print(f"largest position difference from SPH at h = 1.5 dx: MLS h = dx {diff:.3f} dx, "
          f"SPH h = dx {np.abs(x_sph - x_ref).max() / DX:.2f} dx")
    assert diff < 0.3


def test_stress_difference_keeps_the_target_intact_at_one_particle_per_h():
    """With the free-surface term (zero-stress ghosts, fortran/hydro/pass2_stress_difference.f90) the target keeps
    its lattice: spacing within 0.9 .. 1.1 dx at 2.5 us (measured 0.97 .. 1.00; before the term,
    the free surfaces did not release and the whole target stretched to 1.23 .. 1.57 dx)."""
    big, small = target_spacing(1.0, method="stress-difference")
    print(f"stress difference, h = dx: spacing {small:.3f} .. {big:.3f} dx")
    assert 0.9 < small and big < 1.1, f"spacing {small:.3f} .. {big:.3f} dx (tol 0.9 .. 1.1)"


def test_mixed_methods_sph_flyer_on_mls_target():
    """Per-material method: the flyer in standard SPH, the target `method = mls`, h = dx.
    The interface couples the two forms conservatively (total energy within 1e-4, momentum
    to 1e-12 of the flyer's); the SPH flyer opens its gaps, the MLS target none (spacing
    below 1.5 dx). Measured: flyer 0.72 .. 4.16 dx, target 0.80 .. 1.21 dx (pure MLS:
    0.97 .. 1.00: the flyer's break-up disturbs the waves it sends in), energy -1.8e-5."""
    from sphinxpy.io.history import diagnostics
    text = (DECKS / "flyer_plate_tension.deck").read_text()
    old = "material al  preset = al6061t6  eos = gruneisen  strength = epp"
    assert text.count(old) == 1
    text = text.replace(old, old + "\n" + old.replace("material al ", "material target ")
                        + "  method = mls")
    text = text.replace("body box  material = al  lower =  0.0", "body box  material = target  lower =  0.0")
    sim = Simulation(parse_deck_text(text, filename="mixed.deck"))
    assert sim.materials.models("method") == ["sph", "mls"]
    sim.start()
    p0 = diagnostics(sim.state)["px"]
    sim.advance_to(2.5)
    order = np.argsort(sim.state.x[:, 0])
    x, body = sim.state.x[order, 0], sim.state.body[order]
    spacing = {}
    for b in (0, 1):
        inside = (body[:-1] == b) & (body[1:] == b)
        gaps = np.diff(x)[inside] / DX
        spacing[b] = (gaps.min(), gaps.max())
    d = diagnostics(sim.state)
    drift_e = d["total"] / sim.reference["total"] - 1
    print(f"mixed: SPH flyer {spacing[0][0]:.2f} .. {spacing[0][1]:.2f} dx, MLS target "
          f"{spacing[1][0]:.2f} .. {spacing[1][1]:.2f} dx, energy {drift_e:.1e}")
    assert abs(drift_e) < 1e-4 and abs(d["px"] / p0 - 1) < 1e-12
    assert spacing[0][1] > 2.0 and spacing[1][1] < 1.5
