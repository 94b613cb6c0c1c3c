"""Command-line misuse: one line on standard error naming the mistake, exit status 2, no
traceback and no usage block."""

import pytest
from helpers import DECKS

from sphinxpy.cli import main

SOD = (DECKS / "sod.deck").read_bytes()


def one_line_error(capsys, argv):
    """Run the command line; return its one error line (asserting exit 2 and one line)."""
    try:
        code = main(argv)
    except SystemExit as exit_:          # argparse's way out
        code = exit_.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, f"exit status {code}, expected 2; stderr: {err}"
    assert len(err) == 1 and err[0].startswith("sphinxpy"), f"not one line: {err}"
    return err[0]


def test_a_folder_given_as_the_deck_is_named_a_folder(tmp_path, capsys):
    line = one_line_error(capsys, ["check", str(tmp_path)])
    assert "it is a directory, not a deck file" in line and "not found" not in line, line


@pytest.mark.parametrize("argv, words", [
    (["frobnicate"], "invalid choice: 'frobnicate'"),
    (["check"], "the following arguments are required: deck"),
    (["check", "x.deck", "--bogus"], "unrecognized arguments: --bogus"),
    (["run", "x.deck", "--steps", "3"], "unrecognized arguments: --steps 3"),
    (["restart", "x.h5", "--stop", "soon"], "argument --stop: invalid float value: 'soon'"),
])
def test_argument_mistakes_are_one_line(capsys, argv, words):
    line = one_line_error(capsys, argv)
    assert words in line and "--help" in line, line


@pytest.mark.parametrize("name, content", [
    ("bom.deck", b"\xef\xbb\xbf" + SOD),
    ("crlf.deck", SOD.replace(b"\n", b"\r\n")),
    ("tabs.deck", SOD.replace(b"  ", b"\t")),
])
def test_bom_crlf_and_tabs_read_as_the_plain_deck(tmp_path, capsys, name, content):
    (tmp_path / name).write_bytes(content)
    assert main(["check", str(tmp_path / name)]) == 0, capsys.readouterr().err
    assert "450  (2 bodies" in capsys.readouterr().out


def test_non_utf8_bytes_name_the_line(tmp_path, capsys):
    (tmp_path / "latin1.deck").write_bytes(SOD + b"$ caf\xe9\n")
    line = one_line_error(capsys, ["check", str(tmp_path / "latin1.deck")])
    assert "latin1.deck:21" in line and "0xe9" in line and "UTF-8" in line, line


def test_restart_does_not_repeat_the_set_up_warnings(tmp_path, capsys):
    """The set-up's warnings (here overlapping bodies) are the run's: the restart, whose
    state replaces the set-up, does not repeat them (it named the stored canonical deck's
    lines as if they were the deck file's)."""
    deck = tmp_path / "overlap.deck"
    deck.write_text(SOD.decode().replace("lower =  0.0  upper = 1.0", "lower = -0.1  upper = 1.0")
                    .replace("stop = 0.2", "stop = 0.01")
                    .replace("every = 0.05", "every = 0.005  restart_every = 0.005"))
    out = tmp_path / "run"
    assert main(["run", str(deck), "-o", str(out), "-q"]) == 0
    assert "replaces" in capsys.readouterr().err, "the deck's bodies do not overlap"
    assert main(["restart", str(out), "--stop", "0.02", "-q"]) == 0
    err = capsys.readouterr().err
    assert "replaces" not in err, f"the restart repeats the set-up warning: {err}"


@pytest.mark.parametrize("deck, eta", [("sedov_3d.deck", "30"), ("noh_spherical_rz.deck", "1e9")])
def test_a_kernel_wider_than_any_sum_needs_is_refused_at_its_line(tmp_path, capsys, deck, eta):
    text = (DECKS / deck).read_text().replace("h_over_dx = 1.5", f"h_over_dx = {eta}")
    path = tmp_path / deck
    path.write_text(text)
    line = one_line_error(capsys, ["check", str(path)])
    row = next(n for n, s in enumerate(text.splitlines(), 1) if s.startswith("resolution"))
    assert f"{deck}:{row}: resolution: h_over_dx = {float(eta):g} gives about" in line, line
    assert "use h_over_dx" in line, line
