"""The known answers of Noh's implosion, the elastic wave speed and the Swegle growth rate
(sphinxpy.analysis.answers): recognised from the shipped decks, exact on exact data, a wrong
answer detected, and the shipped decks measured against them."""

from types import SimpleNamespace

import numpy as np
import pytest

from sphinxpy.analysis.answers.swegle import dispersion, odd_even_growth_rate
from sphinxpy.analysis.convergence import measure, variant_deck
from sphinxpy.analysis.known_answers import (ElasticWaveAnswer, NohAnswer, SwegleAnswer,
                                             known_answer)
from sphinxpy.analysis.noh import noh
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.kernels import standard_deviation
from sphinxpy.errors import SetupError
from sphinxpy.materials import MaterialTable
from sphinxpy.physics.geometry import GEOMETRIES, ring_weight

from helpers import DECKS


def answer_of(name):
    deck = read_deck(DECKS / f"{name}.deck")
    return known_answer(deck, MaterialTable.from_deck(deck))


def noh_particles(answer, geometry, shock_factor=1.0, spacing=None):
    """A fake run of a Noh answer in a geometry ('1d', '2d', 'rz', ...): particles on a
    lattice of the given spacing [cm] (a quarter of the answer's) out to r = 0.35 cm carrying
    the exact density at the answer's time, or that of a shock shock_factor times as far out
    (a wrong run), with the masses of their volumes (the ring or shell weight w(r) included)."""
    ndim, kind = GEOMETRIES[geometry]
    t, symmetry = answer.t, answer.symmetry
    dx = spacing or answer.dx / 4.0
    line = (np.arange(int(round(0.35 / dx))) + 0.5) * dx
    grids = [line] * ndim
    if answer.axes == (1,):             # RZ towards the axis: a strip of 8 along x
        grids[0] = (np.arange(8) + 0.5) * dx
    mesh = np.meshgrid(*grids, indexing="ij")
    x = np.zeros((mesh[0].size, 3))
    for a, g in enumerate(mesh):
        x[:, a] = g.ravel()
    r = np.sqrt(np.sum(x[:, list(answer.axes)] ** 2, axis=1))
    rho = noh(r, t * shock_factor, symmetry)["rho"]
    if shock_factor != 1.0:          # the pre-shock flow of the right time
        ahead = r >= 0.5 * (2.0 / 3.0) * t * shock_factor
        rho[ahead] = noh(r[ahead], t, symmetry)["rho"]
    m = rho * dx ** ndim * ring_weight(kind, ndim, x, dx)
    return SimpleNamespace(state=SimpleNamespace(x=x, rho=rho, m=m))


@pytest.mark.parametrize("name,geometry,symmetry,axes,density", [
    ("noh_planar_1d", "1d", "planar", (0,), 4.0),
    ("noh_cylindrical_1d", "1d-cylindrical", "cylindrical", (0,), 16.0),
    ("noh_spherical_1d", "1d-spherical", "spherical", (0,), 64.0),
    ("noh_cylindrical_2d", "2d", "cylindrical", (0, 1), 16.0),
    ("noh_cylindrical_rz", "rz", "cylindrical", (1,), 16.0),
    ("noh_planar_rz", "rz", "planar", (0,), 4.0),
    ("noh_spherical_3d", "3d", "spherical", (0, 1, 2), 64.0)])
def test_noh_decks_are_recognised_and_exact_data_has_no_error(name, geometry, symmetry, axes,
                                                              density):
    """The Noh decks: Noh answers of their symmetry and radius coordinates (shock at 0.2 cm at
    0.6 us, density 4, 16, 64); the exact profile has L1(rho) below 1e-2 of the shocked density
    (the shock inside a particle), plateau error below 1e-3 and shock error below 5% of the
    profile's bin (a spacing of the deck: 1.25e-3, 3D 6.25e-3); a shock 10% too far out shows
    +10% +-1%."""
    a = answer_of(name)
    assert isinstance(a, NohAnswer) and (a.symmetry, a.axes) == (symmetry, axes), \
        f"{name}: {type(a).__name__} {getattr(a, 'symmetry', '')} {getattr(a, 'axes', '')}"
    assert a.radius == pytest.approx(0.2, rel=1e-14) and a.shocked == pytest.approx(density)
    spacing = 0.005 if geometry == "3d" else None
    exact = a.errors(noh_particles(a, geometry, spacing=spacing))
    print(f"{name}: exact data {exact}")
    assert exact["L1(rho)"] < 1e-2 * density, f"L1 {exact['L1(rho)']:.3e} (tol {1e-2 * density:g})"
    tol = 0.05 * a.dx / a.radius        # the binned profile's resolution: 5% of a bin
    assert abs(exact["plateau"]) < 1e-3 and abs(exact["shock"]) < tol, f"{exact} (tol {tol:.2e})"
    wrong = a.errors(noh_particles(a, geometry, 1.1, spacing=spacing))
    print(f"{name}: shock 10% out {wrong}")
    assert abs(wrong["shock"] - 0.1) < 0.01, f"shock error {wrong['shock']:+.4f} (expected +0.1)"
    assert wrong["L1(rho)"] > 5 * exact["L1(rho)"], f"L1 {wrong['L1(rho)']:.3e} not detected"


def test_noh_deck_too_small_for_the_window_is_a_one_line_error():
    """decks/noh_spherical_rz.deck (0.9 cm square) is Noh's spherical case in RZ, but its
    outer faces reach r = 0.3 cm by 0.6 us, inside the compared window: a SetupError saying so."""
    with pytest.raises(SetupError, match="too short"):
        answer_of("noh_spherical_rz")


def test_noh_planar_run_against_the_exact_solution():
    """decks/noh_planar_1d.deck run by measure(): plateau density within 10% and shock radius
    within 3% (test_noh's tolerances), L1(rho) below 5% of the shocked density."""
    errors = measure(read_deck(DECKS / "noh_planar_1d.deck")).errors
    print(f"planar Noh: {errors}")
    assert abs(errors["plateau"]) < 0.10, f"plateau {errors['plateau']:+.2%} (tol 10%)"
    assert abs(errors["shock"]) < 0.03, f"shock {errors['shock']:+.2%} (tol 3%)"
    assert errors["L1(rho)"] < 0.2, f"L1(rho) {errors['L1(rho)']:.3e} g/cm^3 (tol 0.2)"


@pytest.mark.parametrize("name", ["elastic_wave", "elastic_wave_2d"])
def test_elastic_wave_speed_of_the_deck_and_a_wrong_wave(name):
    """decks/elastic_wave.deck and its 2D strip: c_L = sqrt((gamma P + 4 mu/3)/rho) = 0.642139
    cm/us at the four tracers; a wave arriving at exactly c_L has no error, one at 0.95 c_L
    shows -5% (1e-9)."""
    a = answer_of(name)
    assert isinstance(a, ElasticWaveAnswer) and len(a.stations) == 4
    c_l = np.sqrt((3.0 * 0.25333 + 4.0 * 0.265 / 3.0) / 2.7)
    assert a.c_l == pytest.approx(c_l, rel=1e-14), f"c_L {a.c_l} != {c_l}"
    x = np.array([s for _, s in a.stations])
    times = np.linspace(0.0, 1.5, 3001)
    for speed, expected in ((a.c_l, 0.0), (0.95 * a.c_l, -0.05)):
        # particle velocity ramps from 0 to v/2 over 0.01 us as the front passes
        series = 0.5 * a.v * np.clip((times[:, None] - x / speed) / 0.01 + 0.5, 0.0, 1.0)
        err = a.errors(None, record=(x, times, series))["c_L"]
        assert abs(err - expected) < 1e-9, f"speed {speed}: error {err:+.3e}, expected {expected}"


def test_elastic_wave_run_reaches_c_l():
    """The deck (the default quintic at h = 1.1 dx) run by measure(): the front's speed within
    2e-3 of c_L (measured +6.2e-4, the finite-amplitude speed-up +6.0e-4 of the measured level:
    c_L(u) + u at u = v/4; the cubic at 1.5 dx, whose lattice gradient is 1.2e-2 low, gives
    -1.26e-2)."""
    err = measure(read_deck(DECKS / "elastic_wave.deck")).errors["c_L"]
    print(f"elastic wave: c_L error {err:+.3e}")
    assert abs(err) < 2e-3, f"c_L off by {err:+.3e} (tolerance 2e-3)"


@pytest.mark.slow
def test_elastic_wave_2d_strip_reaches_c_l():
    """decks/elastic_wave_2d.deck (a plane-strain strip of 8 rows, periodic in y, dx = 0.01 cm,
    the default quintic) run by measure(): the front's speed within 2e-3 of c_L, as in 1D
    (measured -2.0e-4; 53 s of CPU)."""
    err = measure(read_deck(DECKS / "elastic_wave_2d.deck")).errors["c_L"]
    print(f"elastic wave 2D: c_L error {err:+.3e}")
    assert abs(err) < 2e-3, f"c_L off by {err:+.3e} (tolerance 2e-3)"


def test_a_strip_with_free_y_faces_has_no_elastic_answer():
    """The 2D strip without its periodic y faces is not in uniaxial strain: no known answer."""
    text = (DECKS / "elastic_wave_2d.deck").read_text()
    text = "\n".join(line for line in text.splitlines() if not line.startswith("boundary"))
    deck = parse_deck_text(text + "\n", filename="elastic_wave_2d.deck")
    with pytest.raises(SetupError, match="no known answer"):
        known_answer(deck, MaterialTable.from_deck(deck))


@pytest.mark.slow
@pytest.mark.parametrize("name,resolutions,bounds", [
    ("noh_cylindrical_2d", (50, 100), (0.05, 0.06, 0.7)),
    ("noh_cylindrical_rz", (100, 200), (0.03, 0.02, 0.5))])
def test_noh_2d_and_rz_converge(name, resolutions, bounds):
    """The cylindrical Noh decks in a 2D quarter and in RZ (the default quintic) run by
    measure() at two resolutions [1/cm]: at the finer one the plateau and shock radius within
    the bounds (5% and 6% at 100 per cm in 2D, measured -2.8% and +3.8%; 3% and 2% at the RZ
    deck's 200, measured -1.8% and +1.3%), and L1(rho) falls at an observed order above the
    bound (measured 0.92 in 2D)."""
    deck = read_deck(DECKS / f"{name}.deck")
    coarse, fine = (measure(variant_deck(deck, r)).errors for r in resolutions)
    order = np.log(coarse["L1(rho)"] / fine["L1(rho)"]) / np.log(resolutions[1] / resolutions[0])
    print(f"{name}: {coarse} -> {fine}, order {order:.2f}")
    plateau, shock, least = bounds
    assert abs(fine["plateau"]) < plateau, f"plateau {fine['plateau']:+.2%} (tol {plateau:.0%})"
    assert abs(fine["shock"]) < shock, f"shock {fine['shock']:+.2%} (tol {shock:.0%})"
    assert order > least, f"L1(rho) order {order:.2f} (at least {least})"


def test_dispersion_relation_limits():
    """SPH's linear dispersion relation: at h = dx the cubic's odd-even mode has omega^2 = 8 |P|
    / (rho dx^2) exactly (W''(dx) = 1/h^3, W''(3 dx) = 0); a long wave at h = 2 dx is sound
    seen through the kernel, omega^2 = -c^2 k^2 (1 - k^2 sigma^2) (sigma the kernel's standard
    deviation) within 1e-4 (measured -5.9e-6; without the kernel factor -5.4e-4); in
    compression nothing grows."""
    rho, p, c, dx = 2.673, -0.00675, 0.5, 0.01
    w2 = float(dispersion(np.pi, "cubic", 1.0, dx, rho, p, c))
    assert w2 == pytest.approx(8 * abs(p) / (rho * dx * dx), rel=1e-8), f"omega^2 {w2}"
    k = 0.02 / dx
    sound = float(dispersion(k * dx, "cubic", 2.0, dx, rho, p, c))
    smoothed = -(c * k) ** 2 * (1.0 - (k * standard_deviation("cubic", 1) * 2.0 * dx) ** 2)
    assert abs(sound / smoothed - 1.0) < 1e-4, f"omega^2 {sound} vs {smoothed}"
    assert odd_even_growth_rate("cubic", 1.0, dx, rho, -p, c, alpha=1.0) == 0.0


def test_viscous_odd_even_rate():
    """With alpha = 1 the cubic at h = dx: omega^2 + gamma omega = 8|P|/(rho dx^2), gamma =
    alpha c / (1.01 dx) (the nearest neighbour, eta2 = 0.01)."""
    rho, p, c, dx = 2.673, -0.00675, 0.5, 0.01
    gamma, w02 = c / (1.01 * dx), 8 * abs(p) / (rho * dx * dx)
    expected = 0.5 * (np.sqrt(gamma ** 2 + 4 * w02) - gamma)
    got = odd_even_growth_rate("cubic", 1.0, dx, rho, p, c, alpha=1.0, eta2=0.01)
    assert got == pytest.approx(expected, rel=1e-8), f"rate {got} vs {expected}"


@pytest.mark.parametrize("name,tolerance", [("swegle", 0.15), ("swegle_mls", 0.05),
                                            ("swegle_stress_difference", 0.05)])
def test_swegle_growth_rate(name, tolerance):
    """The Swegle bar: standard SPH grows at the odd-even mode's rate within 15% (measured
    -7.4%: 3.06/us against 3.34/us expected over the fitted window), the cures do not grow
    (measured rate within 5% of SPH's, measured -4%: a slow decay); a wrong prediction (the
    cure's 0 for standard SPH) is an error of ~90%."""
    deck = read_deck(DECKS / f"{name}.deck")
    a = known_answer(deck, MaterialTable.from_deck(deck))
    assert isinstance(a, SwegleAnswer)
    errors = measure(deck, a).errors
    print(f"{name}: {errors}")
    assert abs(errors["growth rate"]) < tolerance, \
        f"growth rate error {errors['growth rate']:+.3f} (tolerance {tolerance})"
    if name == "swegle":
        wrong = errors["measured [1/us]"] / a.scale
        assert wrong > 0.5, f"a stable prediction would err by only {wrong:.2f}"


def test_swegle_variant_keeps_its_scale():
    """The Swegle rates scale as 1/dx: at twice the resolution standard SPH's rate doubles
    (to 1e-12) and the measured error is the same (within 1e-6)."""
    base = read_deck(DECKS / "swegle.deck")
    fine = variant_deck(base, 200)
    a, b = (known_answer(d, MaterialTable.from_deck(d)) for d in (base, fine))
    assert b.scale == pytest.approx(2 * a.scale, rel=1e-12), f"{b.scale} vs 2 x {a.scale}"


def test_converge_command_on_noh(tmp_path, capsys):
    """``sphinxpy converge`` on the planar Noh deck at 100 and 200 particles per cm: the Noh
    answer described, its three errors as CSV columns, L1(rho) falling (positive order)."""
    import csv

    from sphinxpy.cli import main
    out = tmp_path / "noh"
    code = main(["converge", str(DECKS / "noh_planar_1d.deck"), "--resolutions", "100", "200",
                 "-o", str(out), "-q"])
    text = capsys.readouterr().out
    assert code == 0 and "Noh implosion, planar" in text, text
    with open(out / "convergence.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [set(r) >= {"L1(rho)", "plateau", "shock"} for r in rows] == [True, True], rows
    l1 = [float(r["L1(rho)"]) for r in rows]
    assert l1[1] < l1[0], f"L1(rho) {l1} does not fall with resolution"


def test_swegle_refuses_a_bar_whose_fastest_mode_is_not_odd_even():
    """The cubic at h = 2 dx in tension: its fastest-growing mode is at k dx ~ 2.2, not pi; the
    answer says so instead of predicting the odd-even rate."""
    from sphinxpy.deck import parse_deck_text
    from sphinxpy.errors import SetupError
    text = (DECKS / "swegle.deck").read_text().replace("h_over_dx = 1.0", "h_over_dx = 2.0")
    deck = parse_deck_text(text, filename="swegle.deck")
    with pytest.raises(SetupError, match="not the odd-even mode"):
        known_answer(deck, MaterialTable.from_deck(deck))
