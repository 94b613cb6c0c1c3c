"""Convergence studies (sphinxpy.analysis.convergence, known_answers) and ``sphinxpy converge``:
the known answers recognised from decks, the flyer-plate Hugoniot state against the runs, and
the command's table, CSV file and picture."""

import csv

import numpy as np
import pytest

from sphinxpy.analysis.convergence import measure, observed_orders, variant_deck
from sphinxpy.analysis.known_answers import HugoniotAnswer, RiemannAnswer, known_answer
from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.errors import SetupError
from sphinxpy.materials import MaterialTable

from helpers import DECKS

FLYER = (DECKS / "flyer_plate.deck").read_text()
AL = {"rho0": 2.703, "c0": 0.524, "s": 1.40}              # Steinberg 1996, 6061-T6
CU = {"rho0": 8.93, "c0": 0.394, "s": 1.49}               # Steinberg 1996, OFHC copper


def answer_of(deck):
    return known_answer(deck, MaterialTable.from_deck(deck))


def test_decks_are_recognised():
    """Sod is a shock tube with Sod's star state; the flyer plate an Al-Al impact at 390 m/s
    whose interface jump is half the impact speed; the rings have no known answer."""
    sod = answer_of(read_deck(DECKS / "sod.deck"))
    assert isinstance(sod, RiemannAnswer)
    assert sod.p_star == pytest.approx(0.30313, rel=1e-4), f"p* = {sod.p_star}"
    flyer = answer_of(read_deck(DECKS / "flyer_plate.deck"))
    assert isinstance(flyer, HugoniotAnswer)
    assert flyer.up == pytest.approx(0.0195, rel=1e-14), f"up = {flyer.up}"
    with pytest.raises(SetupError, match="no known answer"):
        answer_of(read_deck(DECKS / "rings.deck"))


def test_impedance_matching_balances_the_two_hugoniots():
    """Copper onto aluminium at 1 km/s: equal pressures on both sides of the interface, the
    velocity jumps add up to the impact speed, and the softer aluminium takes the larger jump."""
    a = HugoniotAnswer(CU, AL, 0.1, 0.0, 0.0, 1.0)
    p_target = AL["rho0"] * (AL["c0"] + AL["s"] * a.up) * a.up
    u_flyer = 0.1 - a.up
    p_flyer = CU["rho0"] * (CU["c0"] + CU["s"] * u_flyer) * u_flyer
    assert abs(p_target / p_flyer - 1) < 1e-12, f"P {p_target} != {p_flyer}"
    assert a.sigma == pytest.approx(p_target, rel=1e-14)
    assert 0.05 < a.up < 0.1, f"aluminium's jump {a.up} not the larger"


def test_two_wave_state_satisfies_its_jump_conditions():
    """With EPP strength the plastic state is on sigma = P_H(eps) + 2Y/3 and its shock speed
    lies between the bulk sound speed and c_L (the precursor runs ahead)."""
    al = dict(AL, mu=0.265, Y=0.00275)
    a = HugoniotAnswer(al, al, 0.039, 0.0, 0.0, 0.7)
    c_l = np.sqrt((al["rho0"] * al["c0"] ** 2 + 4 * al["mu"] / 3) / al["rho0"])
    assert AL["c0"] < a.shock_speed < c_l, f"plastic shock {a.shock_speed}, c_L {c_l}"
    hydro = HugoniotAnswer(AL, AL, 0.039, 0.0, 0.0, 0.7)
    gap = a.sigma - hydro.sigma
    assert 0 < gap < 2 * 0.00275, f"strength adds {gap:.3e} Mbar to the Hugoniot stress"


@pytest.mark.parametrize("strength,tolerance", [("none", 1e-3), ("epp", 5e-3)])
def test_flyer_plate_reaches_the_hugoniot_state(strength, tolerance):
    """The shipped flyer at 250 particles per cm: sigma_xx within 0.1% of the impedance-matched
    Hugoniot (measured 4.5e-5) without strength, within 0.5% with EPP (measured 2.5e-3: the
    two-wave reference neglects the energy difference between the two-wave path and the
    hydrodynamic Hugoniot); the interface velocity jump within 1e-6 (symmetric impact)."""
    deck = parse_deck_text(FLYER.replace("strength = epp", f"strength = {strength}"),
                           filename="flyer.deck")
    errors = measure(variant_deck(deck, 250)).errors
    print(f"{strength}: {errors}")
    assert abs(errors["sigma_xx"]) < tolerance, \
        f"sigma_xx off by {errors['sigma_xx']:+.2e} (tolerance {tolerance:g})"
    assert abs(errors["u_p"]) < 1e-6, f"u_p off by {errors['u_p']:+.2e} (tolerance 1e-6)"


def test_variant_deck_scales_every_spacing():
    """Sod at 100 particles per cm: dx = 0.01, the right body's own dx 8 times that; another
    kernel and method on request."""
    deck = variant_deck(read_deck(DECKS / "sod.deck"), 100, method="mls", kernel="cubic")
    assert deck.section("resolution")["dx"] == pytest.approx(0.01, rel=1e-14)
    assert deck.bodies[1]["dx"] == pytest.approx(0.08, rel=1e-14)
    assert deck.section("hydro")["kernel"] == "cubic"
    assert deck.section("method").label == "mls"


def test_converge_command_writes_table_csv_and_picture(tmp_path, capsys):
    """``sphinxpy converge`` on Sod at 100 and 200 particles per cm, two kernels: four runs, the
    observed orders in the table (positive: the error falls), a CSV row per run, a PNG."""
    out = tmp_path / "study"
    code = main(["converge", str(DECKS / "sod.deck"), "--resolutions", "100", "200",
                 "--kernels", "quintic", "cubic", "-o", str(out), "-q"])
    text = capsys.readouterr().out
    assert code == 0, text
    with open(out / "convergence.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 and {r["kernel"] for r in rows} == {"quintic", "cubic"}
    assert (out / "convergence.png").stat().st_size > 1000
    assert "p* = 0.30313" in text, text
    table = (out / "convergence.md").read_text()
    orders = [float(line.rstrip(" |").rsplit("|", 1)[1]) for line in table.splitlines()
              if line.startswith("|") and line.rstrip(" |").rsplit("|", 1)[1].strip()
              .replace(".", "", 1).replace("-", "", 1).isdigit()]
    assert len(orders) == 2 and min(orders) > 0, f"orders {orders} in\n{table}"


def test_converge_refuses_a_deck_without_known_answer(capsys):
    code = main(["converge", str(DECKS / "rings.deck"), "--resolutions", "8"])
    err = capsys.readouterr().err
    assert code == 2 and "no known answer" in err, err


def test_observed_order_of_a_first_order_sequence():
    """Errors 1, 1/2, 1/4 at 1, 2, 4 particles per cm: order exactly 1 on each doubling."""
    from sphinxpy.analysis.convergence import Measurement
    ms = [Measurement(r, "sph", "quintic", 1.1, 1, 1, 0.0, 0.0, {"L1(rho)": 1.0 / r})
          for r in (1.0, 2.0, 4.0)]
    assert [o for *_, o in observed_orders(ms)] == pytest.approx([1.0, 1.0], rel=1e-14)
