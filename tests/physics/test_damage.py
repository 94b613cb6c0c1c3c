"""The damage package in a run: flaws from the seed and the ids, eq. 21 against its closed
form, no damage in compression, fully damaged material carrying compression and not tension,
the couplings, and the reproducibility of fracture (threads, restarts).

The bars are 1D steel (Mie-Grueneisen of the steel4340 preset) at rest with a uniform
density: their interior keeps that state exactly (the pair forces of a uniform lattice cancel
to round-off) until the release waves from the ends arrive, so eq. 21 can be compared with its
exact integral there (sphinxpy/physics/damage_reference.py).
"""

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import parse_deck_text
from sphinxpy.errors import DeckError
from sphinxpy.physics import damage_reference as dr
from sphinxpy.physics.damage_setup import flaw_measure
from sphinxpy.physics.flaws import FlawSet, sphsf_flaws
from sphinxpy.run import Simulation

from helpers import assert_states_equal

RHO0 = 7.83        # g/cm^3, steel4340
DX = 0.01          # cm

BAR = """
title    uniform steel bar
geometry 1d
time     stop = 0.2 us  cfl = 0.3
hydro    density = continuity  smoothing = rate
viscosity alpha = 1.0  beta = 2.0
resolution dx = {dx} cm  h_over_dx = 1.5
damage   seed = 11 {options}
material steel  preset = steel4340  eos = gruneisen  strength = {strength}  damage = {model}  {constants}
body box  material = steel  lower = -1.0 cm  upper = 1.0 cm  density = {rho} g/cc  energy = 0
"""
SPHSF = "weibull_m = 2  sigma_u = 0  sigma_0 = 30 kbar  flaw_volume = 1e-3 cm^3"


def bar(rho=0.99 * RHO0, model="sphsf", constants=SPHSF, strength="none", options="", dx=DX):
    """A started simulation of the uniform bar."""
    sim = Simulation(parse_deck_text(BAR.format(rho=rho, model=model, constants=constants,
                                                strength=strength, options=options, dx=dx),
                                     filename="bar.deck"))
    sim.start()
    return sim


def interior(st, half=0.4):
    """Particles that the release waves from the ends (at +-1 cm) reach only after 1 us."""
    return np.abs(st.x[:, 0]) < half


def test_flaws_are_the_seeding_of_the_seed_ids_and_volumes():
    """The state's flaws are sphsf_flaws(seed, ids, m/rho times the cross-section, ...), bit
    for bit, and their count is the Poisson count."""
    sim = bar()
    st = sim.state
    ref = sphsf_flaws(11, st.id, st.m / st.rho * 1.0, 2.0, 0.0, 0.03, 1e-3, 10)
    assert np.array_equal(flaw_measure(st, sim.deck), st.m / st.rho)
    assert np.array_equal(st.flaws_start, ref.start) and np.array_equal(st.flaws, ref.values)
    assert np.array_equal(st.n_flaws, ref.count)
    other = bar(options="cross_section = 2 cm^2")
    assert not np.array_equal(other.state.n_flaws, st.n_flaws)
    assert other.state.n_flaws.mean() > 1.5 * st.n_flaws.mean(), "the measure scales the count"


def test_no_damage_in_compression():
    """A bar compressed by 1 % (P ~ 1.7 GPa, sigma_1 = -P < 0): no interior particle activates
    a flaw, D = 0 (the released ends overshoot into tension, and may damage)."""
    sim = bar(rho=1.01 * RHO0)
    inner = interior(sim.state)
    for t in (0.05, 0.1, 0.2):
        sim.advance_to(t)
        st = sim.state
        assert st.p[inner].min() > 0 and st.sigma1[inner].max() < 0
        assert np.all(st.dcbrt[inner] == 0.0) and np.all(st.n_active[inner] == 0), \
            "damage under compression"


@pytest.mark.parametrize("multiplier,stretch,length", [
    ("count", 0.01, "volume"), ("fraction", 0.01, "volume"), ("count", 0.025, "volume"),
    ("count", 0.01, "h"), ("fraction", 0.01, "support")])
def test_eq21_matches_its_closed_form_under_sustained_tension(multiplier, stretch, length):
    """A bar stretched by 1 % (sigma_1 = -P ~ 1.7 GPa, among the thresholds of 0 .. 3 GPa) or
    2.5 % (~4 GPa, above all of them), constant in the interior: the flaws below the load
    activate at once and D = min((n C_g t/R_s)^3, n_act/n_stored) exactly
    (damage_reference.damage_after), n = n_act (count) or n_act/n_stored (fraction); with the
    paper's yield coupling, no strength and no separation nothing acts back on the stress;
    R_s the particle size (the paper), h or the support radius 2 h (length option).
    Every interior particle to 1e-12 at several times; above all thresholds, every one reaches
    D = 1."""
    sim = bar(rho=(1 - stretch) * RHO0,
              options=f"multiplier = {multiplier}  separation = none  length = {length}")
    st = sim.state
    inner = interior(st)
    load = st.sigma1[inner].copy()
    kept = np.diff(st.flaws_start)[inner]
    flaws = FlawSet(np.concatenate(([0], np.cumsum(kept))), np.concatenate(
        [st.flaws[a:b] for a, b in zip(st.flaws_start[:-1][inner], st.flaws_start[1:][inner])]),
        st.n_flaws[inner], "Mbar")
    n_act = dr.active_flaws(flaws, load)
    if stretch < 0.02:
        assert 0 < n_act.mean() < kept.mean(), "the load should lie among the thresholds"
    else:
        assert np.array_equal(n_act, kept), "the load should exceed every threshold"
    c_g = dr.crack_speed(st.cs[inner], 0.4)
    r_s = {"volume": st.m / st.rho, "h": st.h, "support": 2.0 * st.h}[length][inner].copy()
    worst = 0.0
    for t in (0.002, 0.005, 0.01, 0.03, 0.1):
        sim.advance_to(t)
        change = np.abs(st.sigma1[inner] / load - 1).max()
        assert change < 1e-12, f"the interior load changed by {change:.1e} (tol 1e-12)"
        expected = dr.damage_after(0.0, t, n_act, kept, c_g, r_s, multiplier)
        worst = max(worst, np.abs(st.dcbrt[inner] ** 3 - expected).max())
    print(f"{multiplier}, stretch {stretch}, R_s {length}: "
          f"largest |D - closed form| = {worst:.2e}; "
          f"D = 1 in {np.sum(st.dcbrt[inner] == 1)} of {inner.sum()} particles")
    assert worst < 1e-12, f"D differs from the closed form of eq. 21 by {worst:.2e} (tol 1e-12)"
    assert np.array_equal(st.n_active[inner], n_act) and np.all(st.dcbrt <= 1.0)
    if stretch > 0.02:
        assert np.all(st.dcbrt[inner] == 1.0), "sustained tension should damage fully"


def test_damage_vote_limits_the_change_of_the_cube_root():
    """While the damage grows, the damage vote limits the step, and no step changes D^(1/3)
    by much more than max_change (the vote uses the rates at the start of the step; the end's
    may be larger where more flaws activate during the step: 5 % allowed, 0.02 % measured)."""
    sim = bar(options="max_change = 0.05")
    st, worst, limited = sim.state, 0.0, False
    for _ in range(40):
        before = st.dcbrt.copy()
        res = core.advance(st, sim.controls, sim.materials, 1.0, 1)
        worst = max(worst, np.abs(st.dcbrt - before).max())
        limited |= res.limiter == "damage"
    print(f"largest change of D^(1/3) in one step: {worst:.4f} (limit 0.05)")
    assert limited, "the damage vote never limited the step"
    assert 0.01 < worst <= 0.05 * 1.05, f"change {worst:.4f} per step (limit 0.05, tol 5 %)"


BLOCKS = """
title    two blocks in contact
geometry 1d
time     stop = {stop} us  cfl = 0.3
hydro    density = continuity  smoothing = rate
viscosity alpha = 1.0  beta = 2.0
resolution dx = 0.005 cm  h_over_dx = 1.5
damage   separation = {separation}
material steel  preset = steel4340  eos = gruneisen  strength = none  damage = sphsf  {constants}
body box  material = steel  lower = -0.5 cm  upper = 0.0  density = 7.83 g/cc  energy = 0  velocity = {v} m/s
body box  material = steel  lower = 0.0  upper = 0.5 cm  density = 7.83 g/cc  energy = 0
"""


def blocks(v, damaged, separation="pressure-sum", stop=2.0):
    """Mean velocities [m/s] of the left and the right block at the stop time (2 us: the
    waves cross each block about twice), fully damaged (D = 1) or intact (flaws too strong to
    activate)."""
    strong = SPHSF.replace("sigma_u = 0", "sigma_u = 1000 kbar")
    text = BLOCKS.format(v=v, separation=separation, stop=stop,
                         constants=SPHSF if damaged else strong)
    sim = Simulation(parse_deck_text(text, filename="blocks.deck"))
    if damaged:
        sim.state.dcbrt[:] = 1.0
    sim.start()
    sim.advance_to(stop)
    st = sim.state
    return [float(np.mean(st.v[st.body == b, 0]) * 1e4) for b in (0, 1)]


def test_fully_damaged_material_carries_compression_not_tension():
    """Pushed (the left block at +100 m/s into the right one), fully damaged blocks exchange
    the momentum exactly as intact ones do (within 0.01 m/s; the right block leaves at about
    92 m/s).  Pulled (the left block at -100 m/s away from the right one), intact blocks hold
    the tension and drag each other (the right one leaves at about -89 m/s), fully damaged ones
    separate freely (within 1 m/s of their initial velocities)."""
    push_intact, push_damaged = blocks(100.0, False), blocks(100.0, True)
    pull_intact, pull_damaged = blocks(-100.0, False), blocks(-100.0, True)
    print(f"pushed: intact {push_intact}, damaged {push_damaged} m/s; "
          f"pulled: intact {pull_intact}, damaged {pull_damaged} m/s")
    assert abs(sum(push_intact) - 100.0) < 1.0 and push_intact[1] > 30.0
    assert np.allclose(push_damaged, push_intact, rtol=0, atol=0.01), "compression not carried"
    assert pull_intact[1] < -30.0, "intact blocks should hold tension"
    assert abs(pull_damaged[0] + 100.0) < 1.0 and abs(pull_damaged[1]) < 1.0, \
        f"damaged blocks carried tension: {pull_damaged} m/s (tol 1 m/s)"


def test_benz_asphaug_exclusion_carries_neither():
    """separation = exclude cuts every pair with a fully damaged particle: pushed damaged
    blocks pass through each other without exchanging momentum (1 m/s)."""
    left, right = blocks(100.0, True, "exclude", stop=0.5)
    print(f"exclude, pushed: {left:.2f}, {right:.2f} m/s")
    assert abs(left - 100.0) < 1.0 and abs(right) < 1.0


@pytest.mark.parametrize("coupling,factor", [("deviator", 0.5), ("randles", 0.75)])
def test_coupling_scales_tension_not_compression(coupling, factor):
    """Benz-Asphaug coupling: a particle of damage D feels (1 - D) P in tension, Randles'
    (1 - D^2) P; compression is not scaled.  Measured on the stretched and the compressed bar
    with D set to 0.5."""
    for rho, scaled in ((0.99 * RHO0, factor), (1.01 * RHO0, 1.0)):
        ref = bar(rho=rho, options=f"coupling = {coupling}").state.p.copy()
        sim = bar(rho=rho, options=f"coupling = {coupling}")
        sim.state.dcbrt[:] = 0.5 ** (1 / 3)
        core.derivatives(sim.state, sim.controls, sim.materials)
        ratio = sim.state.p / ref
        assert np.allclose(ratio, scaled, rtol=1e-12, atol=0), (rho, ratio.min(), ratio.max())


def test_auto_choices_that_disagree_need_an_explicit_one():
    """A deck mixing models whose published couplings differ must choose one."""
    text = BAR.format(rho=RHO0, model="sphsf", constants=SPHSF, strength="epp", options="",
                      dx=DX)
    text += ("material rock  preset = steel4340  eos = gruneisen  strength = epp  "
             "damage = benz-asphaug  weibull_k = 4e29 1/cm^3  weibull_m = 9\n"
             "body box  material = rock  lower = 2.0 cm  upper = 3.0 cm  density = 7.83 g/cc  "
             "energy = 0\n")
    with pytest.raises(DeckError, match="coupling = auto differs"):
        Simulation(parse_deck_text(text, filename="mixed.deck"))
    fixed = text.replace("damage   seed = 11 ", "damage   seed = 11  coupling = yield  "
                         "separation = pressure-sum  activation = stress  length = volume")
    Simulation(parse_deck_text(fixed, filename="mixed.deck"))


def test_strain_models_need_strength():
    with pytest.raises(DeckError, match="needs a Young's modulus"):
        bar(model="benz-asphaug", constants="weibull_k = 4e29 1/cm^3  weibull_m = 9")


def _with_threads(n, func, *args):
    previous = core.threads()
    core.set_threads(n)
    try:
        return func(*args)
    finally:
        core.set_threads(previous)


def _fractured_bar(stop):
    """A 2000-particle bar stretched by 2.5 % (parallel loops) advanced into fracture."""
    sim = bar(rho=0.975 * RHO0, dx=0.001)
    sim.advance_to(stop)
    return sim.state


def test_fracture_is_bitwise_independent_of_threads():
    """Damage growth, the pair cuts of fully damaged particles and the release they cause are
    bitwise the same with 1 and 2 threads (every array, the ragged flaws included)."""
    one, two = _with_threads(1, _fractured_bar, 0.06), _with_threads(2, _fractured_bar, 0.06)
    assert one.n >= 2000 and one.step == two.step
    assert np.sum(one.dcbrt == 1.0) > 100, "the bar should be fractured"
    assert_states_equal(one, two)


def test_restart_in_the_middle_of_fracture_continues_bitwise(tmp_path):
    """The fractured bar checkpointed at 0.02 us (damage growing, some particles cut) and
    restarted ends bitwise equal to the uninterrupted run at 0.06 us; the restart file carries
    the flaws (ragged), the damage and the active flaws."""
    from sphinxpy.io import restart
    text = BAR.format(rho=0.975 * RHO0, model="sphsf", constants=SPHSF, strength="none",
                      options="", dx=0.002).replace("stop = 0.2 us", "stop = 0.06 us")
    text += "output every = 0.02 us  restart_every = 0.02 us\n"
    full = Simulation(parse_deck_text(text, filename="bar-restart.deck"))
    full.run(tmp_path / "full", progress=False)
    checkpoint = sorted((tmp_path / "full").glob("restart_*.h5"))[0]
    data = restart.read_restart(checkpoint)
    assert data.time == pytest.approx(0.02)
    assert {"flaws_start", "flaws", "dcbrt", "dcbrtdt", "n_active", "bonds"} <= set(data.arrays)
    mid = data.arrays["dcbrt"]
    assert np.any(mid == 1.0) and np.any((mid > 0) & (mid < 1)), "checkpoint not mid-fracture"
    resumed = Simulation(parse_deck_text(text, filename="bar-restart.deck"))
    restart.restore(resumed, data)
    resumed.run(tmp_path / "resumed", progress=False, resume=True)
    assert resumed.state.step == full.state.step
    assert_states_equal(full.state, resumed.state, "differs after the restart")


def test_yield_coupling_removes_the_deviator_of_fully_damaged_material():
    """The paper's coupling: with strength (epp), a fully damaged particle's deviator is
    returned to (1 - D) Y = 0 by the next step; a half damaged one's von Mises stress is at
    most Y/2; the pressure is the EOS's."""
    from sphinxpy.tensors import von_mises
    strong = SPHSF.replace("sigma_u = 0", "sigma_u = 1000 kbar")     # no flaw activates
    sim = bar(rho=0.995 * RHO0, strength="epp", options="separation = none", constants=strong)
    st = sim.state
    st.v[:, 0] = 0.1 * st.x[:, 0]               # stretching: the deviator grows
    sim.start()                                 # derivatives and watchdog of the moving bar
    sim.advance_to(0.05)
    inner = interior(st)
    y0 = sim.materials.constant("strength", "yield")[0]
    assert von_mises(st.s)[inner].max() > 0.9 * y0, "the bar should yield"
    st.dcbrt[inner] = np.where(st.x[inner, 0] > 0, 1.0, 0.5 ** (1 / 3))
    core.advance(st, sim.controls, sim.materials, 1.0, 2)
    vm = von_mises(st.s)
    full, half = inner & (st.x[:, 0] > 0.05), inner & (st.x[:, 0] < -0.05)
    print(f"von Mises / Y: D = 1 {vm[full].max() / y0:.2e}, D = 0.5 {vm[half].max() / y0:.4f}")
    assert np.all(vm[full] == 0.0) and vm[half].max() <= 0.5 * y0 * (1 + 1e-12)


def test_yield_shear_coupling_halves_hookes_law_at_half_damage():
    """yield-shear: the elastic rate 2 mu dev(eps_dot) of eq. 12 is scaled by 1 - D; from S = 0
    under a uniform strain rate (no rotation term) dS/dt at D = 0.5 is half that at D = 0."""
    rates = []
    for d in (0.0, 0.5):
        sim = bar(rho=RHO0, strength="epp", options="coupling = yield-shear")
        st = sim.state
        st.v[:, 0] = 0.001 * st.x[:, 0]
        st.dcbrt[:] = d ** (1 / 3)
        core.derivatives(st, sim.controls, sim.materials)
        rates.append(st.dsdt[interior(st)].copy())
    ratio = rates[1][:, 0] / rates[0][:, 0]
    assert np.abs(rates[0][:, 0]).min() > 0 and np.allclose(ratio, 0.5, rtol=1e-12, atol=0), \
        f"ratio {ratio.min()} .. {ratio.max()} (expected 0.5)"


def test_h_reduction_shrinks_the_sums_of_damaged_particles():
    """separation = h-reduction (Randles et al. 1995): the pair sums of fully damaged particles
    use 0.8 h (2D disc: fewer neighbours inside the support), h itself is kept; pressure-sum
    leaves the support alone."""
    from helpers import DECKS
    counts = {}
    for separation in ("h-reduction", "pressure-sum"):
        text = (DECKS / "impact_2d_fragments.deck").read_text().replace(
            "damage   seed = 1", f"damage   seed = 1  separation = {separation}")
        sim = Simulation(parse_deck_text(text, filename="h.deck"))
        sim.state.dcbrt[:] = 1.0
        sim.state.v[:] = 0.0
        h = sim.state.h.copy()
        core.derivatives(sim.state, sim.controls, sim.materials)
        assert np.array_equal(sim.state.h, h)
        counts[separation] = np.median(sim.state.nneigh)
    print(f"median neighbours: {counts}")
    assert counts["h-reduction"] < 0.9 * counts["pressure-sum"]   # 20 against 24 measured
