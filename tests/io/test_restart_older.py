"""Restart files written by an older sphinxpy: a field added since that the deck determines
is recomputed with a one-line notice; any other missing field is refused as 'written by an
older sphinxpy (format N)', not as a damaged file."""

import h5py
import numpy as np
import pytest
from helpers import DECKS, simulate

from sphinxpy.cli import main
from sphinxpy.deck import read_deck
from sphinxpy.io import integrity
from sphinxpy.io.restart import (FORMAT_VERSION, RestartError, read_restart,
                                 read_restart_or_earlier, restart_name, restore, write_restart)
from sphinxpy.io.restart_format import RestartDamaged
from sphinxpy.run import Simulation

STOP = 0.01        # [us]: a few steps of the contact flyer


@pytest.fixture(scope="module")
def contact_run():
    """The contact flyer (two bodies, a contact section) advanced a few steps."""
    deck = read_deck(DECKS / "contact_flyer_1d.deck", overrides=[f"time.stop={STOP} us"])
    return simulate(deck, STOP / 2)


def older_file(tmp_path, sim, drop, version=None):
    """A checkpoint of ``sim`` without the particle array ``drop``, as a sphinxpy that did not
    yet store it wrote it (format ``version``, default this one)."""
    path = write_restart(restart_name(tmp_path, sim.state.step), sim)
    with h5py.File(path, "r+") as f:
        del f[f"particles/{drop}"]
        if version is not None:
            f.attrs["format_version"] = np.int64(version)
        integrity.seal(f)          # the older writer sealed what it wrote
    return path


def test_missing_contact_group_is_recomputed_from_the_deck(tmp_path, contact_run):
    """A contact checkpoint written before `contact_group` existed restores with the groups
    the deck gives, and says so in one notice line."""
    path = older_file(tmp_path, contact_run, "contact_group")
    data = read_restart(path)
    assert len(data.notes) == 1 and "contact_group" in data.notes[0] \
        and "\n" not in data.notes[0], data.notes
    sim = Simulation(contact_run.deck)
    restore(sim, data)
    assert np.array_equal(sim.state.contact_group, contact_run.state.contact_group), \
        "recomputed contact groups differ from the run's"


def test_cli_restart_of_a_file_without_contact_group_continues(tmp_path, contact_run, capsys):
    path = older_file(tmp_path, contact_run, "contact_group")
    code = main(["restart", str(path), "--stop", str(STOP), "--quiet"])
    err = capsys.readouterr().err
    assert code == 0, err
    notices = [line for line in err.splitlines() if "contact_group" in line]
    assert len(notices) == 1 and "recomputed" in notices[0], err


def test_missing_field_of_an_older_format_is_not_called_damaged(tmp_path, contact_run):
    """A missing array the deck does not determine, in a file of an older format: the error
    names both format versions and is not a damaged-file error (no fallback to an earlier
    checkpoint would help)."""
    path = older_file(tmp_path, contact_run, "contact_size", version=FORMAT_VERSION - 1)
    with pytest.raises(RestartError) as err:
        read_restart_or_earlier(path)
    msg = str(err.value)
    assert not isinstance(err.value, RestartDamaged), msg
    assert (f"written by an older sphinxpy (format {FORMAT_VERSION - 1}), this version reads "
            f"{FORMAT_VERSION}") in msg and str(path) in msg and "damaged" not in msg, msg


def test_missing_field_of_this_format_is_damaged(tmp_path, contact_run):
    path = older_file(tmp_path, contact_run, "contact_size")
    with pytest.raises(RestartDamaged, match="lacks particle array '/particles/contact_size'"):
        read_restart(path)
