"""Set-ups that pass the schema but mean nothing physically are refused or warned about,
with the reason and the fix; presets bring their density and strength model."""

import warnings

import numpy as np
import pytest

from sphinxpy.cli import main
from sphinxpy.deck import DeckError, parse_deck_text
from sphinxpy.errors import SetupWarning
from sphinxpy.kernels import lattice_errors
from sphinxpy.materials import MaterialTable
from sphinxpy.materials.library import PRESETS
from sphinxpy.run import Simulation
from sphinxpy.run.setup import density_notes

DECK = """geometry 1d
time stop = 1
resolution dx = 0.01  h_over_dx = {eta}
material w  preset = tungsten_ha {extra}
body box  material = w  lower = -0.2  upper = 0  {body}
{hydro}"""


def deck(body="energy = 0", eta=1.5, extra="", kernel=None):
    hydro = f"hydro kernel = {kernel}" if kernel else ""
    return parse_deck_text(DECK.format(body=body, eta=eta, extra=extra, hydro=hydro),
                           filename="w.deck")


def warnings_of(make):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SetupWarning)
        result = make()
    return result, [str(w.message) for w in caught if issubclass(w.category, SetupWarning)]


def test_body_density_defaults_to_the_materials_rho0():
    d = deck()
    assert d.bodies[0]["density"] == PRESETS["tungsten_ha"].density.values["rho0"] == 18.167
    sim, notes = warnings_of(lambda: Simulation(d))
    assert not notes, notes
    assert np.all(sim.state.rho == 18.167) and np.all(sim.state.p == 0.0)
    # summation density: the masses carry the kernel's lattice sum (docs/accuracy.md)
    lattice = 1.0 + lattice_errors(d.section("hydro")["kernel"], 1, 1.5).density
    mass = sim.state.m.sum()
    assert abs(mass - 18.167 * 0.2 / lattice) <= 1e-12 * mass, \
        f"mass {mass} != rho0 x length / {lattice}"


def test_a_material_without_rho0_needs_a_density():
    text = "geometry 1d\ntime stop = 1\nresolution dx = 0.1\nmaterial gas  eos = ideal-gas\n" \
           "body box  material = gas  lower = 0  upper = 1  pressure = 1\n"
    with pytest.raises(DeckError, match="5: body: missing required keyword 'density'"):
        parse_deck_text(text, filename="gas.deck")


def test_density_off_rho0_warns_with_the_pressure_it_implies():
    """17.0 against W's 18.167: at e = 0 the Mie-Grueneisen pressure rho0 c0^2 mu (mu < 0)
    is -18.95 GPa (the issue's -19 GPa); the warning names it to 4 digits."""
    d = deck("density = 17.0  energy = 0")
    mats = MaterialTable.from_deck(d)
    rho0, c0 = 18.167, 0.403
    expect = 100 * rho0 * c0 ** 2 * (17.0 / rho0 - 1)          # GPa
    notes = density_notes(d, mats)
    assert len(notes) == 1 and "-6.42% off material w's rho0 = 18.167" in notes[0], notes
    assert f"pressure of {expect:.4g} GPa" in notes[0], (expect, notes[0])
    _, shown = warnings_of(lambda: Simulation(d))
    assert shown == notes
    with_pressure = density_notes(deck("density = 17.0  pressure = 0"), mats)
    assert "needs a specific energy of" in with_pressure[0], with_pressure


def test_check_prints_the_density_warning(tmp_path, capsys):
    path = tmp_path / "w.deck"
    path.write_text(DECK.format(body="density = 17.0  energy = 0", eta=1.5, extra="", hydro=""))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "warning     body 1" in out and "GPa" in out and "omit density" in out, out


def test_no_neighbour_resolution_is_refused_and_few_warned():
    """The reach is the deck's kernel's: 2 h for the cubic, 3 h for the quintic (the default)."""
    with pytest.raises(DeckError, match="3: resolution: h_over_dx = 0.5 leaves every particle "
                                        "without a neighbour.*h_over_dx = 2, the kernel"):
        MaterialTable.from_deck(deck(eta=0.5, kernel="cubic"))
    _, notes = warnings_of(lambda: MaterialTable.from_deck(deck(eta=0.8, kernel="cubic")))
    assert any("h_over_dx = 0.8 gives 2 neighbours" in n for n in notes), notes
    _, notes = warnings_of(lambda: MaterialTable.from_deck(deck(eta=1.2, kernel="cubic")))
    assert not notes, notes
    with pytest.raises(DeckError, match="h_over_dx = 0.3 leaves every particle"):
        MaterialTable.from_deck(deck(eta=0.3))
    _, notes = warnings_of(lambda: MaterialTable.from_deck(deck(eta=0.5)))
    assert any("h_over_dx = 0.5 gives 2 neighbours" in n for n in notes), notes


def test_yield_above_shear_modulus_warns():
    _, notes = warnings_of(lambda: MaterialTable.from_deck(
        deck(extra=" strength = epp  yield = 2 Mbar")))
    assert any("yield = 200 GPa exceeds the shear modulus shear = 145 GPa" in n
               for n in notes), notes


def test_johnson_cook_melt_below_room_temperature_is_refused(tmp_path, capsys):
    with pytest.raises(DeckError, match="4: material w: t_melt = 250 K must exceed "
                                        "t_room = 300 K"):
        MaterialTable.from_deck(deck(extra=" t_melt = 250 K"))
    path = tmp_path / "jc.deck"
    path.write_text(DECK.format(body="energy = 0", eta=1.5, extra=" t_melt = 250", hydro=""))
    assert main(["check", str(path)]) == 2
    assert "t_melt" in capsys.readouterr().err


def test_preset_brings_its_strength_model_and_none_makes_a_fluid():
    assert deck().materials["w"]["strength"] == "johnson-cook"
    fluid = deck(extra=" strength = none")
    assert fluid.materials["w"]["strength"] == "none"
    assert fluid.materials["w"]["shear"] is None, "preset constants of no model stay blank"
    assert not Simulation(fluid).state.has("strength")
    assert PRESETS["al6061t6"].strength == "epp" and PRESETS["ofhc_copper"].strength == \
        "johnson-cook"


def test_materials_command_lists_presets_and_sources(capsys):
    assert main(["materials"]) == 0
    out = capsys.readouterr().out
    for name, p in PRESETS.items():
        assert name in out and p.strength in out, name
    assert main(["materials", "ofhc_copper"]) == 0
    out = capsys.readouterr().out
    p = PRESETS["ofhc_copper"]
    for group, sourced in p.constant_sets():
        assert sourced.source in out, f"{group} source missing"
        for key in sourced.values:
            assert f"    {key} " in out, f"{group}.{key} missing"
    assert "jc_a         0.0009" in out and "Mbar" in out, out
    assert main(["materials", "unobtainium"]) == 2
    assert "unknown material preset 'unobtainium'" in capsys.readouterr().err
