"""The command line reaches materials and bodies by label (``--set material.al.yield=...``,
``--set body.2.velocity=...``), reads ``2ms`` like ``2 ms``, and counts the ETA of a
restarted run from the restart."""

import time

import numpy as np
import pytest

from sphinxpy.cli import main
from sphinxpy.deck import DeckError, parse_deck_text
from sphinxpy.run.control import ProgressReporter

DECK = """geometry 1d
time stop = 0.5
resolution dx = 0.01
material al  preset = al6061t6
material steel.4340  preset = steel4340  strength = epp
body box  material = al  lower = -0.2  upper = 0  energy = 0
body box  material = steel.4340  lower = 0  upper = 0.4  energy = 0
tracer gauge  position = 0.1
"""


def parse(overrides=(), text=DECK):
    return parse_deck_text(text, filename="set.deck", overrides=list(overrides))


def test_set_reaches_materials_bodies_and_tracers_by_label():
    deck = parse(["material.al.yield=3 kbar", "body.2.velocity=0.01 km/s",
                  "material.steel.4340.shear=80 GPa", "tracer.gauge.position=0.3"])
    assert deck.materials["al"]["yield"] == pytest.approx(3e-3, rel=1e-15)
    assert deck.materials["steel.4340"]["shear"] == pytest.approx(0.8, rel=1e-15)
    assert np.array_equal(deck.bodies[1]["velocity"], [1e-3]), deck.bodies[1]["velocity"]
    assert np.array_equal(deck.bodies[0]["velocity"], [0.0])
    assert deck.blocks("tracer")[0]["position"][0] == 0.3
    assert deck.materials["al"]["shear"] == parse().materials["al"]["shear"], "others kept"


@pytest.mark.parametrize("override, message", [
    ("material.alu.yield=1", "no material labelled 'alu'. Did you mean 'al'"),
    ("body.3.velocity=1", "the deck has 2 body statement(s); number them from 1"),
    ("body.first.velocity=1", "number them from 1"),
    ("material.yield=1", "must look like material.<label>.key=value"),
    ("material.al.yeild=1", "unknown keyword 'yeild'"),
])
def test_bad_label_overrides_are_one_line_errors(override, message):
    with pytest.raises(DeckError, match="<command line>:1: ") as info:
        parse([override])
    assert message in str(info.value) and "\n" not in str(info.value), str(info.value)


def test_override_from_the_command_line(tmp_path, capsys):
    path = tmp_path / "set.deck"
    path.write_text(DECK)
    assert main(["check", str(path), "--set", "body.1.density=2.5"]) == 0
    out = capsys.readouterr().out
    assert "density 2.5 g/cm^3" in out and "off material al's rho0 = 2.703" in out, out


JC = DECK.replace("strength = epp", "strength = johnson-cook")


@pytest.mark.parametrize("key, joined, spaced, text", [
    ("time.stop", "2ms", "2 ms", DECK), ("time.stop", "1.5e-3s", "1.5e-3 s", DECK),
    ("body.1.velocity", "-3.2km/s", "-3.2 km/s", DECK),
    ("body.1.density", "7.8g/cc", "7.8 g/cc", DECK),
    ("material.al.yield", ".5GPa", ".5 GPa", DECK),
    ("material.steel.4340.cv", "450J/kg/K", "450 J/kg/K", JC),
    ("material.steel.4340.t_room", "300K", "300 K", JC),
])
def test_number_against_its_unit_reads_like_a_spaced_one(key, joined, spaced, text):
    a, b = parse([f"{key}={joined}"], text), parse([f"{key}={spaced}"], text)
    assert a == b, f"{joined} and {spaced} differ"


def test_a_bad_unit_against_a_number_is_a_clean_error():
    with pytest.raises(DeckError, match="unknown unit 'msec'"):
        parse(["time.stop=2msec"])


def test_eta_after_a_restart_counts_from_the_restart(capsys, monkeypatch):
    """Restarted at t = 0.5 of 1.0, 10 s of wall time to reach 0.75: 10 s left, not 3.3."""
    reporter = ProgressReporter(1.0, t_start=0.5, step_start=1000)
    reporter.tty, reporter.t0, reporter.last = False, time.perf_counter() - 10.0, -1e9

    class Sim:
        class state:
            t, step, dt = 0.75, 2000, 1e-3
        limiter = "courant"

    reporter(Sim)
    err = capsys.readouterr().err
    assert "ETA 10 s" in err and "100 steps/s" in err and "75.0%" in err, err
