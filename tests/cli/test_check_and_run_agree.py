"""``sphinxpy check`` refuses every deck ``sphinxpy run`` refuses, with the same one line
(issue 14, item 4): each deck value of the issue's list, through both commands.

A deck ``check`` passed but ``run`` refused (a density of 1e-300 g/cm^3 was the last: its
sound speed of ~1e150 cm/us allows no time step) would show here as ``check`` returning 0.
"""

import os

import pytest

from sphinxpy.cli import main

SOD = """\
title    Sod
geometry 1d
time     stop = 0.002
resolution dx = 0.01
material gas  eos = ideal-gas
body box  material = gas  lower = -1.0  upper = 0.0  density = 1.0    pressure = 1.0
body box  material = gas  lower =  0.0  upper = 1.0  density = 0.125  pressure = 0.1
output   every = 0.001
"""
BODY = 6                                    # the line of the first body
END = SOD.count("\n") + 1                   # the line of a statement added at the end
DISC = """\
geometry 2d
time stop = 0.002
resolution dx = 0.1
material gas  eos = ideal-gas
body box  material = gas  lower = 0 0  upper = 1 1  density = 1.0  pressure = 1.0
body sphere  material = gas  center = 5.05 5.05  radius = 0.01  density = 1.0  pressure = 1.0
"""


def nested(folder, depth=600):
    """``depth`` include files, each including the next."""
    for k in range(depth):
        (folder / f"inc{k}.deck").write_text(f"include inc{k + 1}.deck\n" if k < depth - 1
                                             else "title deep\n")
    return SOD + "include inc0.deck\n"


def fifo(folder):
    os.mkfifo(folder / "pipe.inc")
    return SOD + "include pipe.inc\n"


# name: (deck text, or a function of the folder making it; file:line of the error; fragment)
CASES = {
    "int beyond 32 bits": (SOD + "artificial_stress epsilon = 0.3  n = 3e9\n", END,
                           "does not fit the core's 32-bit integers"),
    "dx = 1 m^400": (SOD.replace("dx = 0.01", "dx = 1 m^400"), 4, "power 400 of 'm'"),
    "every = 1e-300": (SOD.replace("every = 0.001", "every = 1e-300"), 8, "would write"),
    "tracer_every = 1e-300": (SOD.replace("every = 0.001", "every = 0.001  tracer_every = "
                                          "1e-300") + "tracer p  position = 0.1\n", 8,
                              "tracer records"),
    "restart_every = 1e-300": (SOD.replace("every = 0.001", "every = 0.001  restart_every = "
                                           "1e-300"), 8, "checkpoints"),
    "every = 1e-10": (SOD.replace("every = 0.001", "every = 1e-10"), 8, "2e+07 outputs"),
    "dx = 1e-9 (count before memory)": (SOD.replace("dx = 0.01", "dx = 1e-9"), BODY,
                                        "particles at dx = 1e-09 cm"),
    "body outside the domain": (SOD + "domain lower = 5  upper = 6\n", BODY,
                                "lie outside the domain"),
    "domain upper < lower": (SOD + "domain lower = 1  upper = -1\n", END,
                             "'upper' must exceed 'lower'"),
    "density = 1e-300": (SOD.replace("density = 1.0 ", "density = 1e-300 "), BODY,
                         "below dt_min"),
    "energy = 1e300": (SOD.replace("density = 1.0    pressure = 1.0",
                                   "density = 1.0  energy = 1e300"), BODY, "below dt_min"),
    "velocity = 1e300": (SOD.replace("pressure = 1.0", "pressure = 1.0  velocity = 1e300"),
                         BODY, "below dt_min"),
    "dt_min above any time step": (SOD.replace("stop = 0.002", "stop = 0.002  dt_min = 1"),
                                   BODY, "below dt_min = 1 us"),
    "sphere holding no lattice point": (DISC, 6, "holds no lattice point"),
    "600 nested includes": (nested, ("inc30.deck", 1), "nested 33 files deep"),
    "include /dev/zero": (SOD + "include /dev/zero\n", END, "character device"),
    "include of a FIFO": (fifo, END, "it is a FIFO"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_check_refuses_what_run_refuses_in_one_line(tmp_path, capsys, name):
    text, where, fragment = CASES[name]
    text = text(tmp_path) if callable(text) else text
    deck = tmp_path / "t.deck"
    deck.write_text(text)
    file, line = where if isinstance(where, tuple) else ("t.deck", where)
    messages = {}
    for command, extra in (("check", []), ("run", ["-o", str(tmp_path / "out"), "-q"])):
        code = main([command, str(deck), *extra])
        err = capsys.readouterr().err
        assert code == 2, f"{command} of the {name!r} deck exited {code}, want 2: {err!r}"
        assert err.count("\n") == 1 and "Traceback" not in err, f"{command}: {err!r}"
        assert f"{file}:{line}: " in err and fragment in err, \
            f"{command}: want {file}:{line} and {fragment!r} in {err!r}"
        messages[command] = err
    assert messages["check"] == messages["run"], messages
