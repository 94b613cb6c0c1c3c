"""The damage models and options one by one, on the uniform steel bar of test_damage.py: the
load of the flaws (the maximum principal stress), the number of flaws kept, activation on
strain, the published choices (the paper's the default), the Cagnoux-Glenn scatter, the
minimum-pressure cut-off, the deviator coupling in the forces, and the output fields.
"""

import numpy as np
import pytest
from scipy import stats

from sphinxpy import core, probes
from sphinxpy.deck import parse_deck_text
from sphinxpy.physics import damage_reference as dr
from sphinxpy.physics.damage import OPTIONS, resolved
from sphinxpy.physics.damage_setup import youngs_modulus
from sphinxpy.physics.flaws import FlawSet
from sphinxpy.run import Simulation
from sphinxpy.run.outputs import output_fields

from test_damage import BAR, DX, RHO0, SPHSF, bar, interior

BENZ = "weibull_k = 1e37 1/cm^3  weibull_m = 20"


def test_load_is_the_largest_eigenvalue_of_the_stress():
    """sigma1 of every particle is the largest eigenvalue of -P I + S (numpy's eigvalsh) for
    random deviators with shear components, a diagonal one and one with a double eigenvalue
    (the trigonometric solution's edge cases); tolerance 1e-12 of |S| + |P|."""
    sim = bar(rho=0.99 * RHO0, strength="epp")
    st = sim.state
    rng = np.random.default_rng(5)
    a = rng.normal(scale=0.01, size=(st.n, 3, 3))
    a = 0.5 * (a + a.transpose(0, 2, 1))
    a[0] = np.diag([0.01, -0.004, -0.006])             # no shear
    a[1] = np.diag([0.01, 0.01, -0.02])                # a double eigenvalue
    a[2] = np.array([[0.0, 0.01, 0.0], [0.01, 0.0, 0.0], [0.0, 0.0, 0.0]])   # pure shear
    a -= np.trace(a, axis1=1, axis2=2)[:, None, None] / 3 * np.eye(3)
    st.s[:] = a[:, [0, 1, 2, 0, 1, 0], [0, 1, 2, 1, 2, 2]]
    core.derivatives(st, sim.controls, sim.materials)
    expected = np.linalg.eigvalsh(a - st.p[:, None, None] * np.eye(3))[:, -1]
    scale = np.abs(a).max(axis=(1, 2)) + np.abs(st.p)
    error = np.max(np.abs(st.sigma1 - expected) / scale)
    print(f"largest |sigma1 - eigvalsh| / (|S| + |P|) = {error:.1e}")
    assert error < 1e-12, f"max principal stress off by {error:.1e} (tol 1e-12)"


def test_keep_is_the_number_of_weakest_flaws_stored():
    """keep = 3: at most three flaws stored per particle, the three weakest of the same
    realisation (the first three of keep = 10, the default); the Poisson count of a particle
    with more flaws than it keeps is drawn anew (flaws.sphsf_flaws), the others' is the same."""
    ten, three = bar().state, bar(options="keep = 3").state
    kept = np.diff(three.flaws_start)
    assert kept.max() == 3 and np.array_equal(kept, np.minimum(ten.n_flaws, 3))
    few = ten.n_flaws < 3          # beyond the kept ones the count is a draw of its own
    assert np.array_equal(three.n_flaws[few], ten.n_flaws[few]) and ten.n_flaws.max() > 3
    assert np.all(three.n_flaws[~few] >= 3)
    first = ten.flaws_start[:-1, None] + np.arange(3)
    ok = np.arange(3) < kept[:, None]
    assert np.array_equal(three.flaws, ten.flaws[first[ok]])


def test_strain_activation_divides_thresholds_and_load_by_youngs_modulus():
    """activation = strain (Benz-Asphaug's): SPHSF's stress thresholds are stored over the
    set-up Young's modulus, and the flaws active at the first evaluation are those below
    sigma1/E, E = 9 K mu/(3 K + mu) with K = rho c^2 - 4 mu/3 of the longitudinal c."""
    stress = bar(strength="epp").state
    sim = bar(strength="epp", options="activation = strain")
    st = sim.state
    owner = np.repeat(np.arange(st.n), np.diff(st.flaws_start))
    e0 = youngs_modulus(st, sim.materials, np.arange(st.n))
    assert np.allclose(st.flaws * e0[owner], stress.flaws, rtol=1e-14, atol=0)
    mu, _ = probes.strength_point(sim.materials, st.mat, st.rho, st.p, st.e,
                                  np.zeros(st.n), np.zeros(st.n))
    bulk = st.rho * st.cs ** 2 - 4.0 * mu / 3.0
    load = st.sigma1 / (9.0 * bulk * mu / (3.0 * bulk + mu))
    expected = dr.active_flaws(FlawSet(st.flaws_start, st.flaws, st.n_flaws, "1"), load)
    assert expected[interior(st)].mean() > 1, "the load should activate flaws"
    assert np.array_equal(st.n_load, expected)
    assert np.array_equal(st.n_load[interior(st)], stress.n_load[interior(st)]), \
        "in the undisturbed interior both activations see the same flaws"


#: The published choices (coupling, separation, activation, multiplier, R_s): the paper's
#: (Wingate et al. 1997), Benz & Asphaug (1995), Spheral's GradyKippTensorDamage; the
#: threshold and cut-off models take the paper's where they have none.
PUBLISHED_CHOICES = {
    "sphsf": ("yield", "pressure-sum", "stress", "count", "volume"),
    "benz-asphaug": ("deviator", "exclude", "strain", "count", "volume"),
    "grady-kipp": ("deviator", "none", "strain", "fraction", "support"),
    "cagnoux-glenn": ("yield", "pressure-sum", "stress", "count", "volume"),
    "min-pressure": ("deviator", "pressure-sum", "stress", "count", "volume"),
}


@pytest.mark.parametrize("model,constants", [
    ("sphsf", SPHSF), ("benz-asphaug", BENZ), ("grady-kipp", BENZ),
    ("cagnoux-glenn", "spall_stress = 20 kbar"), ("min-pressure", "p_min = 20 kbar")])
def test_auto_options_are_the_published_choices(model, constants):
    """With every option auto, a deck takes its model's published choices, and the run's
    controls carry them; C_g = 0.4 c and ten flaws kept by default."""
    sim = bar(model=model, constants=constants, strength="epp")
    for option, expected in zip(OPTIONS, PUBLISHED_CHOICES[model]):
        assert resolved(sim.deck, option) == expected, (model, option)
        assert getattr(sim.controls, f"damage_{option}") == expected, (model, option)
    section = sim.deck.section("damage")
    assert section["crack_speed"] == 0.4 and sim.controls.crack_speed == 0.4
    assert section["keep"] == 10


def test_grady_kipp_has_benz_asphaug_flaws_and_grows_by_the_active_fraction():
    """grady-kipp seeds the Benz-Asphaug flaws (the same strains for the same seed), and its
    rate is eq. 21 with n = active/stored and R_s = 2 h (Spheral's GradyKippTensorDamage)."""
    ba = bar(rho=0.975 * RHO0, model="benz-asphaug", constants=BENZ, strength="epp").state
    gk = bar(rho=0.975 * RHO0, model="grady-kipp", constants=BENZ, strength="epp").state
    assert np.array_equal(ba.flaws, gk.flaws) and np.array_equal(ba.flaws_start, gk.flaws_start)
    inner = interior(gk)
    kept = np.diff(gk.flaws_start)
    assert gk.n_load[inner].min() > 0, "the stretched bar should activate flaws"
    rate = dr.damage_rate(gk.n_load, kept, dr.crack_speed(gk.cs), 2.0 * gk.h, "fraction")
    assert np.allclose(gk.dcbrtdt[inner], rate[inner], rtol=1e-14, atol=0)
    rate_ba = dr.damage_rate(ba.n_load, kept, dr.crack_speed(ba.cs), ba.m / ba.rho, "count")
    assert np.allclose(ba.dcbrtdt[inner], rate_ba[inner], rtol=1e-14, atol=0)


def test_cagnoux_glenn_thresholds_scatter_uniformly_by_ten_percent():
    """One flaw per particle, uniform on (0.9, 1.1) spall_stress (KS p > 0.001), different
    per particle and per seed; spall_scatter = 0 gives the spall stress itself."""
    sim = bar(model="cagnoux-glenn", constants="spall_stress = 20 kbar", dx=DX / 10)
    st = sim.state
    ratio = st.flaws / 0.02
    assert np.array_equal(np.diff(st.flaws_start), np.ones(st.n)) and np.all(st.n_flaws == 1)
    p = stats.kstest((ratio - 0.9) / 0.2, "uniform").pvalue
    print(f"{st.n} thresholds / spall_stress in [{ratio.min():.5f}, {ratio.max():.5f}], "
          f"KS p = {p:.3f}")
    assert ratio.min() >= 0.9 and ratio.max() < 1.1 and p > 1e-3, (ratio.min(), ratio.max(), p)
    text = BAR.format(rho=RHO0, model="cagnoux-glenn", constants="spall_stress = 20 kbar",
                      strength="none", options="", dx=DX / 10)
    other = Simulation(parse_deck_text(text.replace("seed = 11", "seed = 12"),
                                       filename="bar.deck")).state
    assert np.mean(other.flaws == st.flaws) < 0.01
    exact = bar(model="cagnoux-glenn", constants="spall_stress = 20 kbar  spall_scatter = 0")
    assert np.all(exact.state.flaws == 0.02)


@pytest.mark.parametrize("p_min,fails", [("10 kbar", True), ("20 kbar", False)])
def test_min_pressure_fails_below_minus_p_min_and_then_carries_no_tension(p_min, fails):
    """The bar stretched to P ~ -1.7 GPa: with p_min = 1 GPa every interior particle fails
    (D = 1 at the first kick) and from then on carries P = 0; with p_min = 2 GPa none does
    and the tension stays."""
    sim = bar(model="min-pressure", constants=f"p_min = {p_min}")
    st = sim.state
    inner = interior(st)
    assert -0.02 < st.p[inner].max() < -0.01
    sim.advance_to(0.02)
    if fails:
        assert np.all(st.dcbrt[inner] == 1.0) and np.all(st.n_active[inner] == 1)
        assert np.all(st.p[inner] == 0.0), f"failed particles carry P = {st.p[inner].min()}"
    else:
        assert np.all(st.dcbrt[inner] == 0.0) and st.p[inner].max() < -0.01


def test_deviator_coupling_scales_the_deviator_in_the_forces():
    """coupling = deviator (Benz-Asphaug): at D = 0.5 the deviator's part of the acceleration
    (a non-uniform S at rest, the EOS part taken off) is half the undamaged one, to 1e-12 of
    it; the yield coupling leaves it whole."""
    def stress_acceleration(d, coupling):
        sim = bar(rho=1.005 * RHO0, strength="epp", options=f"coupling = {coupling}")
        st = sim.state
        st.dcbrt[:] = d ** (1 / 3)
        core.derivatives(st, sim.controls, sim.materials)
        pressure_only = st.a[:, 0].copy()
        sxx = 0.005 * np.sin(np.pi * st.x[:, 0])
        st.s[:, 0], st.s[:, 1], st.s[:, 2] = sxx, -0.5 * sxx, -0.5 * sxx
        core.derivatives(st, sim.controls, sim.materials)
        return (st.a[:, 0] - pressure_only)[interior(st)]
    whole = stress_acceleration(0.0, "deviator")
    assert np.abs(whole).max() > 0
    for coupling, factor in (("deviator", 0.5), ("yield", 1.0)):
        error = np.abs(stress_acceleration(0.5, coupling) - factor * whole).max()
        assert error < 1e-12 * np.abs(whole).max(), \
            f"{coupling}: deviator acceleration off {factor} by {error:.1e}"


def test_output_fields_damage_active_flaws_broken_bonds():
    """The VTK point data of a damage run: damage D = (D^(1/3))^3, the active flaws, the flaw
    count, the load; with bonds, broken bonds per particle."""
    sim = bar(rho=0.975 * RHO0)
    sim.advance_to(0.02)
    st = sim.state
    fields = output_fields(st, sim.materials)
    assert np.array_equal(fields["damage"], st.dcbrt ** 3) and fields["damage"].max() > 0
    assert np.array_equal(fields["active_flaws"], st.n_active) and st.n_active.max() > 0
    assert np.array_equal(fields["flaws"], st.n_flaws)
    assert np.array_equal(fields["max_principal_stress"], st.sigma1)
    assert "broken_bonds" not in fields
    bonds = bar(model="bonds", constants="bond_stress = 10 kbar", strength="epp")
    bonds.advance_to(0.01)
    broken = output_fields(bonds.state, bonds.materials)["broken_bonds"]
    st = bonds.state
    owner = np.repeat(np.arange(st.n), np.diff(st.bonds_start))
    assert broken.dtype == np.int64 and np.array_equal(
        broken, np.bincount(owner, weights=st.bonds & 1, minlength=st.n))
    assert broken[interior(st)].min() >= 4, \
        "the bonds to the four partners inside the support should break (1.7 > 1 GPa)"
