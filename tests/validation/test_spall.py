"""1D spall with every damage model: decks/spall_1d*.deck (a 0.2 cm steel flyer at 300 m/s onto
a 0.4 cm target, the issue's case) and a triangular pulse for the spall strength.

* Plane: the spall plane opens where wave interaction puts the target in tension beyond the
  model's thresholds first -- the particle the model would fail first under the tension history
  of the same deck without fracture (the release waves meet near the middle of the target) --
  within two particle spacings, and nowhere else (one opening in the final state).
* Pull-back: the free-surface velocity falls after its plateau and rises again (the spall
  signal); rho0 c0 Delta u / 2 is reported against the tension at which the model failed.
* Strength, flyer decks: the acoustic formula rho0 c0 Delta u / 2 does not hold behind a
  flyer's step release, and no resolution makes it hold.  An independent solution of the same
  impact (sphinxpy/analysis/spall_reference.py, a Lagrangian finite-difference code) shows why:
  with the decks' elastic-plastic steel the free surface sees only the elastic release before
  the elastic front of the spall signal arrives, so the pull-back is the same for every spall
  stress from 2.5 to 4 GPa; with a negligible yield stress it grows with the spall stress but
  stays about a third below it (the spall signal's compression overtakes the steep release fan
  within the spall layer).  The spall strength is therefore read from the pull-back through
  the exact solution of the run's configuration (the spall stress whose instantaneous failure
  gives the same pull-back), with the yield stress lowered to 0.1 kbar so the pull-back carries
  the information, and compared with the model's threshold at the run's strain rate.
* Strength, triangular pulse (a ramped release, as explosive loading or a thin flyer's
  rarefaction gives): there rho0 c0 Delta u / 2 converges to the threshold of the minimum-
  pressure model and is within 15 % of it at dx = 0.001 cm.  For SPHSF the threshold depends on
  the strain rate (the tension keeps rising while D grows); its spall strength at the run's
  rate is the tension at which eq. 21 with the flaws of the first particle to fail reaches
  D = 1 under the undamaged tension history, and the pull-back gives it within 15 %.
* Strength, the literal formula where its assumptions hold: on an acoustic steel (linear
  Hugoniot, s = 0; negligible yield) and a pulse with a plateau and a ramped tail, the exact
  solution gives rho0 c0 Delta u / 2 = sigma* up to the resolution (-4 to -7 % at 0.0005
  cm, the viscosity's spread of the spall signal), and every model's rho0 c0 Delta u / 2 is
  within 15 % of its threshold at the run's strain rate.  A flyer on the same steel does not
  qualify: its step release opens the plane where both releases meet, about half low.
* Convergence: the plane's position at dx, dx/2, dx/4 (minimum pressure, whose threshold does
  not depend on the particles, without strength) and, with strength, at dx/4, dx/8, dx/16.
"""

import numpy as np
import pytest

from sphinxpy import probes
from sphinxpy.analysis.spall import pullback
from sphinxpy.analysis.spall_reference import (free_surface_velocity, matched_spall_stress,
                                              pulse_free_surface_velocity)
from sphinxpy.deck import parse_deck_text
from sphinxpy.materials import MaterialTable
from sphinxpy.physics import damage_reference as dr
from sphinxpy.physics.flaws import FlawSet
from sphinxpy.run import Simulation

from helpers import DECKS

RHO0, C0 = 7.83, 0.4578        # steel4340: g/cm^3, bulk sound speed [cm/us]
SHEAR = 0.818                  # steel4340 shear modulus [Mbar]
DX = 0.002                     # cm, the decks' spacing
MODELS = ["spall_1d", "spall_1d_benz_asphaug", "spall_1d_grady_kipp", "spall_1d_cagnoux_glenn",
          "spall_1d_min_pressure", "spall_1d_bonds"]
EVERY = 0.002                  # us between samples


def acoustic_strength(top, low):
    """rho0 c0 Delta u / 2 [Mbar] of a free-surface pull-back from top to low [m/s]."""
    return 0.5 * RHO0 * C0 * (top - low) * 1e-4


def deck_text(name, *changes):
    text = (DECKS / f"{name}.deck").read_text()
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new)
    return text


def run(text, stop, sample=None):
    """A started simulation advanced to ``stop`` [us] in steps of EVERY, calling
    ``sample(sim)`` after each; returns the simulation, the initial positions [cm], the sample
    times [us] and the free-surface velocity [m/s] (the particles keep their order)."""
    sim = Simulation(parse_deck_text(text, filename="spall.deck"))
    sim.start()
    x0 = sim.state.x[:, 0].copy()
    surface = int(np.argmax(sim.state.x[:, 0]))
    times = np.arange(EVERY, stop + 1e-9, EVERY)
    velocity = np.empty(times.size)
    for k, t in enumerate(times):
        sim.advance_to(t)
        velocity[k] = sim.state.v[surface, 0] * 1e4
        if sample is not None:
            sample(sim)
    return sim, x0, times, velocity


def openings(st, x0, dx):
    """Initial positions [cm] of the openings in the final state: gaps wider than 2 dx, those
    closer than 6 dx (two kernel supports, in x0) one opening, placed at their mean."""
    order = np.argsort(st.x[:, 0])
    gaps = np.flatnonzero(np.diff(st.x[order, 0]) > 2.0 * dx)
    mids = 0.5 * (x0[order][gaps] + x0[order][gaps + 1])
    groups = np.split(mids, np.flatnonzero(np.diff(mids) > 6.0 * dx) + 1) if mids.size else []
    return [float(g.mean()) for g in groups]


def young(st):
    """Local Young's modulus [Mbar] of the epp steel (the strain load sigma_1/E)."""
    bulk = st.rho * st.cs ** 2 - 4.0 * SHEAR / 3.0
    return 9.0 * bulk * SHEAR / (3.0 * bulk + SHEAR)


#: The decks' fixed thresholds [Mbar]: p_min and the bond strength (3.5 GPa).
FIXED = {"spall_1d_min_pressure": 0.035, "spall_1d_bonds": 0.035}
#: The flaw models' published choices: (strain activation, multiplier, R_s, coupling acts on
#: the tension before D = 1).
FLAWS = {"spall_1d": (False, "count", "volume", False),
         "spall_1d_benz_asphaug": (True, "count", "volume", True),
         "spall_1d_grady_kipp": (True, "fraction", "support", True),
         "spall_1d_cagnoux_glenn": (False, "count", "volume", False)}


def first_failures(name, text, initial, stop):
    """Time [us] at which each particle of deck ``text`` fails under the tension history of
    the same deck without fracture (inf: never), and its load sigma_1 [Mbar] then.  The
    particles of the models whose coupling leaves the tension alone before D = 1 (sphsf,
    cagnoux-glenn: yield) fail when eq. 21, integrated with their own flaws
    (sphinxpy/physics/damage_reference.py), reaches D = 1; those whose (1 - D) relieves the
    tension from the first active flaw on (benz-asphaug, grady-kipp) when a flaw activates,
    since from then on the undamaged history no longer holds; the others when -P exceeds
    p_min or sigma_1 the bond strength.  ``name`` is the deck whose model and choices apply."""
    flaws = FlawSet(initial.flaws_start, initial.flaws, initial.n_flaws, "Mbar")
    kept = np.diff(initial.flaws_start)
    line = next(ln for ln in text.splitlines() if ln.startswith("material"))
    text = text.replace(line, line[:line.index("damage =")] + "damage = min-pressure  "
                        "p_min = 1e5 kbar")       # never fails; sigma_1 still formed
    first = np.full(initial.n, np.inf)
    load_then = np.full(initial.n, np.nan)
    dcbrt = np.zeros(initial.n)

    def sample(sim):
        st = sim.state
        if name == "spall_1d_min_pressure":
            failed = -st.p > FIXED[name]
        elif name == "spall_1d_bonds":
            failed = st.sigma1 > FIXED[name]
        else:
            strain, multiplier, length, acts = FLAWS[name]
            load = st.sigma1 / young(st) if strain else st.sigma1
            active = dr.active_flaws(flaws, load)
            if acts:
                failed = active > 0
            else:
                r_s = 2.0 * st.h if length == "support" else st.m / st.rho
                rate = dr.damage_rate(active, kept, dr.crack_speed(st.cs), r_s, multiplier)
                top = np.cbrt(dr.damage_cap(active, kept))
                dcbrt[:] = np.maximum(dcbrt, np.minimum(dcbrt + EVERY * rate, top))
                failed = dcbrt >= 1.0
        now = failed & np.isinf(first)
        first[now] = st.t
        load_then[now] = st.sigma1[now]

    _, x0, _, _ = run(text, stop, sample)
    return x0, first, load_then


def predicted_plane(name, initial):
    """x0 [cm] of the particle(s) that the model fails first under the tension history of the
    deck without fracture (:func:`first_failures`), and that time [us]."""
    x0, first, _ = first_failures(name, deck_text(name), initial, 1.6)
    t = first.min()
    return float(np.mean(x0[first == t])), t


@pytest.mark.slow
@pytest.mark.parametrize("name", MODELS)
def test_spall_plane_opens_where_wave_interaction_predicts(name):
    """One opening, within 2 dx of the predicted plane; the free surface shows the pull-back
    and the spall signal.  Measured (dx = 0.002 cm): the planes open at 0.19-0.21 cm, the
    prediction of the undamaged run at 0.197-0.201 cm; rho0 c0 Delta u / 2 = 2.0-2.9 GPa
    against failure tensions of 3.3-4.4 GPa (the acoustic formula does not hold behind the
    flyer's step release, see the module doc)."""
    initial = Simulation(parse_deck_text(deck_text(name), filename="spall.deck")).state
    sim, x0, times, u = run(deck_text(name), 3.0)
    st = sim.state
    opened = openings(st, x0, DX)
    plane, t_first = predicted_plane(name, initial)
    top, low, t_low = pullback(times, u)
    k = int(np.searchsorted(times, t_low))
    rise = u[k:].max() - low
    sigma_fs = acoustic_strength(top, low)
    print(f"{name}: openings at x0 = {np.round(opened, 4)} cm, predicted {plane:.4f} cm "
          f"(failing first at {t_first:.3f} us); free surface {top:.1f} -> {low:.1f} m/s, "
          f"spall signal +{rise:.1f} m/s; rho0 c0 du/2 = {sigma_fs * 100:.2f} GPa")
    assert len(opened) == 1, f"{len(opened)} openings {opened} (expected one)"
    assert abs(opened[0] - plane) <= 2 * DX, \
        f"plane at {opened[0]:.4f} cm, predicted {plane:.4f} cm (tol 2 dx = {2 * DX} cm)"
    assert top - low > 0.2 * top and rise > 0.1 * top, "no pull-back and spall signal"


def triangular_pulse(dx, model="damage = min-pressure  p_min = 30 kbar", amplitude=0.06,
                     length=0.2, steps=20, plateau=0.0, steel="strength = none"):
    """A deck of a right-going compression pulse (front amplitude [Mbar], a plateau [cm] at
    it behind the front, then a linear tail over length [cm], as a staircase of simple-wave
    states u = p/(rho0 c0)) in a steel target whose free surface is 0.3 cm ahead of the
    front; ``steel`` completes the material line (strength, or the acoustic steel)."""
    head = (f"title triangular pulse\ngeometry 1d\ntime stop = 1.6 us  cfl = 0.3\n"
            f"hydro density = continuity  smoothing = rate\nviscosity alpha = 1.0  beta = 2.0\n"
            f"resolution dx = {dx} cm  h_over_dx = 1.5\n"
            f"material steel  preset = steel4340  eos = gruneisen  {steel}  {model}\n")
    mats = MaterialTable.from_deck(parse_deck_text(
        head + "body box material = steel lower = 0 upper = 1 density = 7.83 energy = 0\n",
        filename="t.deck"))
    bodies = ["body box material = steel lower = -0.1 cm upper = 0 density = 7.83 energy = 0"]
    edges = [k * length / steps for k in range(steps)] + [length, length + plateau]
    for k in range(steps + (plateau > 0)):
        p = amplitude * (k + 0.5) / steps if k < steps else amplitude
        rho = RHO0 * (1.0 + p / (RHO0 * C0 ** 2))
        for _ in range(30):                 # Newton on P(rho, 0) = p
            pk, ck = probes.eos(mats, np.array([0]), np.array([rho]), np.array([0.0]))
            rho -= (pk[0] - p) / ck[0] ** 2
        bodies.append(f"body box material = steel lower = {edges[k]} cm upper = "
                      f"{edges[k + 1]} cm density = {float(rho)!r} g/cc energy = 0 "
                      f"velocity = {float(p / (RHO0 * C0) * 1e4)!r} m/s")
    bodies.append(f"body box material = steel lower = {length + plateau} cm upper = "
                  f"{length + plateau + 0.3} cm density = 7.83 energy = 0")
    return head + "\n".join(bodies) + "\n"


@pytest.mark.slow
def test_spall_strength_from_the_pullback_of_a_triangular_pulse():
    """Minimum pressure (p_min = 3 GPa), triangular pulse: rho0 c0 Delta u / 2 within 15 % of
    p_min at dx = 0.001 cm and closer than at dx = 0.002 cm.  Measured: 2.48 GPa (-17 %) at
    0.002 cm, 2.62 GPa (-13 %) at 0.001 cm (first order: 2.76 GPa extrapolated)."""
    errors = []
    for dx in (0.002, 0.001):
        _, _, times, u = run(triangular_pulse(dx), 1.6)
        top, low, _ = pullback(times, u)
        sigma = acoustic_strength(top, low)
        errors.append(sigma / 0.03 - 1.0)
        print(f"dx = {dx} cm: free surface {top:.1f} -> {low:.1f} m/s, rho0 c0 du/2 = "
              f"{sigma * 100:.2f} GPa against p_min = 3 GPa ({errors[-1]:+.1%})")
    assert abs(errors[1]) < 0.15, f"spall strength off by {errors[1]:+.1%} (tol 15 %)"
    assert abs(errors[1]) < abs(errors[0]), "the pull-back does not converge"


@pytest.mark.slow
@pytest.mark.parametrize("strength,spacings", [("none", (DX, DX / 2, DX / 4)),
                                               ("epp", (DX / 4, DX / 8, DX / 16))])
def test_spall_plane_converges_with_resolution(strength, spacings):
    """decks/spall_1d_min_pressure.deck at three spacings: the first particles to fail are
    centred ever closer to one position (the last change below DX/4 = 5e-4 cm and smaller
    than the one before).  Without strength (one wave speed; the release waves meet in the
    middle of the target) at dx, dx/2, dx/4 -- measured 0.1990, 0.2005, 0.20025 cm.  With
    strength (epp) the elastic release fronts sharpen with the resolution and the plane
    drifts at the coarse spacings (0.1990, 0.1985, 0.19625 cm at dx, dx/2, dx/4); from dx/4
    on it converges: 0.19625, 0.19687, 0.19712 cm at dx/4, dx/8, dx/16 (changes 6.2e-4,
    2.5e-4 cm)."""
    planes = []
    for dx in spacings:
        text = deck_text("spall_1d_min_pressure", ("dx = 0.002 cm", f"dx = {dx} cm"),
                         ("stop = 3.0 us", "stop = 1.4 us"),
                         ("strength = epp", f"strength = {strength}"))
        first = []

        def sample(sim):
            if not first and np.any(sim.state.dcbrt >= 1.0):
                first.append(np.flatnonzero(sim.state.dcbrt >= 1.0))

        _, x0, _, _ = run(text, 1.4, sample)
        planes.append(float(x0[first[0]].mean()))
    steps = np.abs(np.diff(planes))
    print(f"strength {strength}: first failures at dx = {spacings} cm centred at "
          f"{np.round(planes, 5)} cm; changes {np.round(steps, 5)} cm")
    assert steps[1] < steps[0] and steps[1] < DX / 4, f"no convergence: {planes}"


#: SPHSF constants of the triangular pulse: thresholds 2-5 GPa, about ten flaws per particle at
#: dx = 0.001 cm (V0 = 1e-4 cm^3 against 1e-3 cm^3 of a particle of unit cross-section).
SPHSF_PULSE = ("damage = sphsf  weibull_m = 2  sigma_u = 20 kbar  sigma_0 = 30 kbar  "
               "flaw_volume = 1e-4 cm^3")


@pytest.mark.slow
def test_sphsf_spall_strength_is_its_failure_tension_at_the_runs_strain_rate():
    """SPHSF, triangular pulse (6 GPa, 0.2 cm tail: strain rate A/(rho0 c0 L) of its tail):
    rho0 c0 Delta u / 2 from the pull-back within 15 % of the model's spall strength at the
    run's strain rate -- the tension sigma_1 at which eq. 21, integrated with the flaws of the
    first particle to fail under the pulse's tension history without fracture, reaches D = 1
    (first_failures); that tension includes the rise during the growth of D, which is what
    makes SPHSF rate dependent."""
    dx = 0.001
    text = triangular_pulse(dx, model=SPHSF_PULSE)
    initial = Simulation(parse_deck_text(text, filename="pulse.deck")).state
    x0, first, load = first_failures("spall_1d", text, initial, 1.6)
    k = int(np.argmin(first))
    threshold = float(load[k])
    weakest = float(initial.flaws[initial.flaws_start[k]])
    _, _, times, u = run(text, 1.6)
    top, low, _ = pullback(times, u)
    sigma = acoustic_strength(top, low)
    error = sigma / threshold - 1.0
    rate = 0.06 / (RHO0 * C0 * 0.2)
    print(f"SPHSF pulse (tail strain rate {rate * 1e6:.2e} 1/s): first failure at x0 = "
          f"{x0[k]:.4f} cm, t = {first[k]:.3f} us, sigma_1 = {threshold * 100:.2f} GPa (its "
          f"weakest flaw {weakest * 100:.2f} GPa); free surface {top:.1f} -> {low:.1f} m/s, "
          f"rho0 c0 du/2 = {sigma * 100:.2f} GPa ({error:+.1%})")
    assert abs(error) < 0.15, f"spall strength off by {error:+.1%} (tol 15 %)"


def test_pullback_runs_through_a_pause_of_the_fall():
    """A synthetic history: rise to 300, fall to 190 (elastic release), a plateau with a
    1 m/s ripple, fall to 170, spall signal back to 250.  The minimum is 170 at t = 1.7 us,
    not the start of the plateau; the ripple and the plateau do not end the pull-back."""
    t = np.linspace(0.0, 2.0, 2001)
    u = np.interp(t, [0.0, 0.8, 0.82, 1.3, 1.45, 1.6, 1.7, 1.8, 2.0],
                  [0.0, 0.0, 300.0, 300.0, 190.0, 190.0, 170.0, 250.0, 250.0])
    u = u + np.where((t > 1.45) & (t < 1.6), np.sin(200.0 * t), 0.0)
    top, low, t_low = pullback(t, u)
    assert (top, low) == (300.0, 170.0) and abs(t_low - 1.7) < 1e-9, (top, low, t_low)

#: The decks' impact: flyer and target thicknesses [cm], impact velocity [cm/us].
FLYER, TARGET, IMPACT = 0.2, 0.4, 0.03
#: Cell size [cm] of the reference solution (its matched spall stress changes by 0.3 % from
#: 0.002 to 0.001 cm and by 3.4 % from 0.001 to 0.0005 cm).
DX_REFERENCE = 0.0005
#: The decks' steel with a negligible yield stress: the elastic release (2.6 GPa of the
#: longitudinal stress with the preset's 7.92 kbar) shrinks to 0.03 GPa.
LOW_YIELD = ("strength = epp", "strength = epp  yield = 0.1 kbar")


def reference(text, dx):
    """``solve(spall_stress)`` -> (times [us], free-surface velocity [cm/us]) of the exact
    solution of the deck ``text``'s impact with cells of ``dx`` [cm]."""
    mats = MaterialTable.from_deck(parse_deck_text(text, filename="spall.deck"))
    times = np.arange(EVERY, 2.4 + 1e-9, EVERY)
    return lambda stress: (times, free_surface_velocity(mats, FLYER, TARGET, IMPACT, RHO0,
                                                        stress, dx, times))


def test_reference_solution_matches_the_flyer_deck_without_fracture():
    """decks/spall_1d_min_pressure.deck without fracture (p_min = 1e5 kbar) against the
    finite-difference solution of the same impact: the plateau and the minimum of the
    free-surface velocity.  Measured: 291.6 and 24.5 m/s (SPH, dx = 0.002 cm) against 291.7
    and 25.0 m/s (reference, 0.001 cm)."""
    text = deck_text("spall_1d_min_pressure", ("p_min = 35 kbar", "p_min = 1e5 kbar"))
    _, _, times, u = run(text, 2.4)
    top, low, _ = pullback(times, u)
    ref_times, ref_u = reference(text, 0.001)(np.inf)
    ref_top, ref_low, _ = pullback(ref_times, ref_u * 1e4)
    print(f"free surface: SPH {top:.1f} -> {low:.1f} m/s, reference {ref_top:.1f} -> "
          f"{ref_low:.1f} m/s")
    assert abs(top - ref_top) < 1.0, f"plateau {top:.2f} against {ref_top:.2f} m/s (tol 1)"
    assert abs(low - ref_low) < 3.0, f"minimum {low:.2f} against {ref_low:.2f} m/s (tol 3)"


def test_pullback_of_the_elastic_plastic_flyer_decks_does_not_see_the_spall_stress():
    """The decks' configuration (steel4340, epp), exact solution: instantaneous spall at 2.5
    and at 4 GPa give the same pull-back, within 3 %, and it is the elastic release
    (Y (K + 4 mu/3)/mu = 2.64 GPa of the longitudinal stress, Delta u = 2 x 2.64 GPa/(rho0
    c_l)) within 15 %: the elastic front of the spall signal reaches the free surface before
    the plastic release.  Measured: 1.86 GPa (rho0 c0 Delta u/2) at both."""
    solve = reference(deck_text("spall_1d_min_pressure"), 0.001)
    weak, strong = (pullback(*solve(stress)) for stress in (0.025, 0.04))
    du_weak, du_strong = weak[0] - weak[1], strong[0] - strong[1]
    bulk = RHO0 * C0 ** 2
    c_long = np.sqrt((bulk + 4.0 * SHEAR / 3.0) / RHO0)
    elastic = 2.0 * 0.00792 * (bulk + 4.0 * SHEAR / 3.0) / SHEAR / (RHO0 * c_long)
    print(f"pull-back {du_weak * 1e4:.1f} m/s (2.5 GPa), {du_strong * 1e4:.1f} m/s (4 GPa), "
          f"elastic release {elastic * 1e4:.1f} m/s; rho0 c0 du/2 = "
          f"{0.5 * RHO0 * C0 * du_weak * 100:.2f} and {0.5 * RHO0 * C0 * du_strong * 100:.2f} GPa")
    assert abs(du_strong / du_weak - 1.0) < 0.03, "the pull-back sees the spall stress (tol 3 %)"
    assert abs(du_weak / elastic - 1.0) < 0.15, \
        f"pull-back {du_weak * 1e4:.1f} m/s, elastic release {elastic * 1e4:.1f} (tol 15 %)"


@pytest.mark.slow
@pytest.mark.parametrize("name", MODELS)
def test_spall_strength_of_the_flyer_decks_read_through_the_exact_solution(name):
    """Every flyer deck at dx = 0.001 cm with the yield stress lowered to 0.1 kbar: the spall
    stress whose instantaneous failure gives, in the exact solution of the impact, the run's
    pull-back, within 15 % of the model's threshold at the run's strain rate (the tension
    sigma_1 at which the first particle fails under the tension history of the run without
    fracture: first_failures).  The acoustic rho0 c0 Delta u / 2 is printed beside it.
    Measured: minimum pressure -1.2 %, bonds -4.0 %, Benz-Asphaug +0.6 %, Grady-Kipp +14.3 %
    (its threshold is the activation tension; the target carries up to 4.53 GPa, -4.9 %),
    SPHSF +5.5 %, Cagnoux-Glenn -11.0 % (acoustic: -18 % to -44 %)."""
    text = deck_text(name, LOW_YIELD, ("dx = 0.002 cm", "dx = 0.001 cm"))
    initial = Simulation(parse_deck_text(text, filename="spall.deck")).state
    x0, first, load = first_failures(name, text, initial, 1.6)
    k = int(np.argmin(first))
    threshold = float(load[k])
    _, _, times, u = run(text, 2.4)
    top, low, _ = pullback(times, u)
    du = (top - low) * 1e-4
    matched = matched_spall_stress(du, reference(text, DX_REFERENCE), (0.015, 0.049))
    acoustic = 0.5 * RHO0 * C0 * du
    error = matched / threshold - 1.0
    print(f"{name}: threshold {threshold * 100:.2f} GPa (first failure at x0 = {x0[k]:.4f} cm, "
          f"t = {first[k]:.3f} us); free surface {top:.1f} -> {low:.1f} m/s; rho0 c0 du/2 = "
          f"{acoustic * 100:.2f} GPa ({acoustic / threshold - 1.0:+.1%}); through the exact "
          f"solution {matched * 100:.2f} GPa ({error:+.1%})")
    assert abs(error) < 0.15, f"spall strength off by {error:+.1%} (tol 15 %)"


#: The acoustic steel: steel4340's rho0 and c0 on the linear Hugoniot P = rho0 c0^2 (1 -
#: rho0/rho) (Grueneisen with s = 0 and no Grueneisen term: rho c = rho0 c0 in compression,
#: so compression and release waves keep their shape), yield 0.1 kbar (E stays defined for
#: the strain activation of Benz-Asphaug and Grady-Kipp).
ACOUSTIC = "s = 0  gamma0 = 0  gamma_a = 0  strength = epp  yield = 0.1 kbar"
#: The acoustic pulse [Mbar, cm]: a 6 GPa front, a 0.1 cm plateau and a 0.4 cm linear tail.
PULSE = {"amplitude": 0.06, "length": 0.4, "plateau": 0.1}
#: Acoustic steel yield [Mbar]: the deviator 2Y/3 adds to -P in uniaxial tension.
YIELD_LOW = 1e-4


def acoustic_materials():
    """Material table of the acoustic steel (the minimum-pressure deck with it)."""
    text = deck_text("spall_1d_min_pressure", ("strength = epp", ACOUSTIC))
    return MaterialTable.from_deck(parse_deck_text(text, filename="acoustic.deck"))


def acoustic_pulse(name, dx):
    """The acoustic pulse deck with the damage model (and constants) of deck ``name``."""
    line = next(ln for ln in deck_text(name).splitlines() if ln.startswith("material"))
    return triangular_pulse(dx, model=line[line.index("damage ="):], steel=ACOUSTIC, **PULSE)


def test_reference_pullback_of_an_acoustic_pulse_reads_the_spall_stress():
    """Where the pull-back formula's assumptions hold -- an acoustic material and a ramped
    release (the tension at the spall plane made by the incident tail alone, the reflected
    wave on its plateau) -- the exact solution gives rho0 c0 Delta u / 2 = sigma*, up to the
    resolution: at 0.0005 cm within 8 % for sigma* = 2.5, 3.5, 4.5 GPa, and closer than at
    0.001 cm.  Measured -8.8, -6.8, -6.0 % at 0.001 cm; -7.2, -5.7, -4.4 % at 0.0005 cm
    (the artificial viscosity spreads the spall signal's compression front, whose foot
    reaches the free surface early and ends the fall before its minimum; the error falls
    about as dx^0.4)."""
    mats = acoustic_materials()
    times = np.arange(0.001, 1.8 + 1e-9, 0.001)
    errors = {}
    for dx in (0.001, 0.0005):
        for stress in (0.025, 0.035, 0.045):
            u = pulse_free_surface_velocity(mats, PULSE["amplitude"], PULSE["length"],
                                            PULSE["plateau"], 0.3, RHO0, C0, stress, dx, times)
            top, low, _ = pullback(times, u)
            errors[dx, stress] = 0.5 * RHO0 * C0 * (top - low) / stress - 1.0
    print("acoustic pulse, exact solution, rho0 c0 du/2 against sigma*: " + ", ".join(
        f"{s * 100:.1f} GPa at {dx} cm {e:+.2%}" for (dx, s), e in errors.items()))
    for stress in (0.025, 0.035, 0.045):
        fine, coarse = errors[0.0005, stress], errors[0.001, stress]
        assert abs(fine) < 0.08, f"sigma* {stress * 100} GPa: {fine:+.2%} (tol 8 %)"
        assert abs(fine) < abs(coarse), f"no convergence: {coarse:+.2%} -> {fine:+.2%}"


def test_pullback_of_an_acoustic_flyer_misses_the_spall_stress_by_about_half():
    """A flyer's release is a step: on the acoustic steel the spall plane opens where the
    flyer's release meets the target's reflected release, whose tension both make; the free
    surface sees only the incident part.  Exact solution, sigma* = 3.5 GPa: rho0 c0 Delta u
    / 2 more than 40 % low at 0.001 and 0.0005 cm, and no closer at the finer one (the step
    has no ramp to sample; the reading follows the numerical width of the fronts).  Measured:
    -50.2 % and -55.0 %."""
    mats = acoustic_materials()
    times = np.arange(EVERY, 2.4 + 1e-9, EVERY)
    errors = []
    for dx in (0.001, 0.0005):
        u = free_surface_velocity(mats, FLYER, TARGET, IMPACT, RHO0, 0.035, dx, times)
        top, low, _ = pullback(times, u)
        errors.append(0.5 * RHO0 * C0 * (top - low) / 0.035 - 1.0)
    print(f"acoustic flyer, exact solution: rho0 c0 du/2 {errors[0]:+.1%} (0.001 cm), "
          f"{errors[1]:+.1%} (0.0005 cm) against sigma* = 3.5 GPa")
    assert max(errors) < -0.4 and errors[1] <= errors[0], errors


def test_acoustic_spall_strength_minimum_pressure():
    """The literal check, fast case: minimum pressure (p_min = 3.5 GPa) on the acoustic
    pulse at dx = 0.001 cm, rho0 c0 Delta u / 2 within 15 % of its threshold, the tension
    p_min + 2Y/3.  Measured: -10.1 % (the exact solution: -6.8 % at 0.001 cm)."""
    _, _, times, u = run(acoustic_pulse("spall_1d_min_pressure", 0.001), 1.6)
    top, low, _ = pullback(times, u)
    sigma = acoustic_strength(top, low)
    threshold = FIXED["spall_1d_min_pressure"] + 2.0 * YIELD_LOW / 3.0
    error = sigma / threshold - 1.0
    print(f"acoustic pulse, minimum pressure: free surface {top:.1f} -> {low:.1f} m/s, "
          f"rho0 c0 du/2 = {sigma * 100:.3f} GPa against {threshold * 100:.3f} GPa "
          f"({error:+.1%})")
    assert abs(error) < 0.15, f"spall strength off by {error:+.1%} (tol 15 %)"


@pytest.mark.slow
@pytest.mark.parametrize("name", MODELS)
def test_acoustic_spall_strength_of_every_model(name):
    """The literal check of the issue: each model (its deck's damage line) on the acoustic
    pulse at dx = 0.0005 cm, rho0 c0 Delta u / 2 within 15 % of the model's threshold at the
    run's strain rate (the tension sigma_1 at which the first particle fails under the
    tension history of the run without fracture: first_failures).  Measured: SPHSF -6.8 %,
    Benz-Asphaug -7.4 %, Grady-Kipp -4.4 %, Cagnoux-Glenn -10.7 %, minimum pressure
    -10.2 %, bonds -9.8 %."""
    text = acoustic_pulse(name, 0.0005)
    initial = Simulation(parse_deck_text(text, filename="pulse.deck")).state
    x0, first, load = first_failures(name, text, initial, 1.6)
    k = int(np.argmin(first))
    threshold = float(load[k])
    _, _, times, u = run(text, 1.6)
    top, low, _ = pullback(times, u)
    sigma = acoustic_strength(top, low)
    error = sigma / threshold - 1.0
    print(f"{name}, acoustic pulse: threshold {threshold * 100:.3f} GPa (first failure at "
          f"x0 = {x0[k]:.4f} cm, t = {first[k]:.3f} us); free surface {top:.1f} -> {low:.1f} "
          f"m/s; rho0 c0 du/2 = {sigma * 100:.3f} GPa ({error:+.1%})")
    assert abs(error) < 0.15, f"spall strength off by {error:+.1%} (tol 15 %)"


@pytest.mark.slow
def test_exact_solution_reading_refuses_the_elastic_plastic_plateau():
    """The decks' steel: SPH's pull-back on decks/spall_1d_cagnoux_glenn.deck (rho0 c0 du/2 =
    2.04 GPa at dx = 0.002 cm, measured) lies just above the reference's plateau (1.86 GPa,
    the elastic release); read through the reference at dx/2 = 0.001 cm, as `sphinxpy
    ensemble` does, it has no exact-solution reading (the pull-back barely rises from half
    the match to it), instead of a match far above the model's 3.15-3.85 GPa.  The same
    deck's steel with the yield at 0.1 kbar and its measured pull-back (2.28 GPa at 0.001
    cm) reads 3.5 GPa."""
    from sphinxpy.analysis.spall_reference import flyer_of, matched_flyer_reading
    times = np.arange(0.005, 2.4, 0.005)
    for changes, acoustic, expected in (((), 0.0204, None), ((LOW_YIELD,), 0.0228, 0.035)):
        deck = parse_deck_text(deck_text("spall_1d_cagnoux_glenn", *changes), filename="d.deck")
        stress, note = matched_flyer_reading(flyer_of(deck), MaterialTable.from_deck(deck),
                                             times, 2.0 * acoustic / (RHO0 * C0), 0.001)
        print(f"acoustic {acoustic * 100:.2f} GPa: exact-solution reading "
              f"{stress * 100:.3f} GPa {note}")
        if expected is None:
            assert np.isnan(stress) and "does not see" in note, (stress, note)
        else:
            assert abs(stress / expected - 1.0) < 0.05, f"{stress} against {expected} (tol 5 %)"
