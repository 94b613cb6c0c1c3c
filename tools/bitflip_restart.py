"""The bit-flip experiment of issue 14: flip one bit of a restart file, load it and continue.

Writes a checkpoint of a small flyer-plate run (EPP strength, so every kind of particle array
is present), then for each trial flips one random bit of a copy, either inside the data of a
random ``/particles/*`` dataset or anywhere in the file, and classifies what follows:

* ``refused``: ``read_restart`` or ``restore`` raised a :class:`RestartError` (one line);
* ``crash``: the process died (a segfault of the core);
* ``same``: accepted, and 20 steps continued from it equal those from the intact file;
* ``changed``: accepted, and the continued state differs (a silently wrong result);
* ``other``: another exception (a traceback a user would see).

Each trial runs in a forked child, so a crash is counted rather than fatal.
    .venv/bin/python tools/bitflip_restart.py [trials]
"""

import os
import shutil
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

from sphinxpy import core
from sphinxpy.deck import parse_deck_text
from sphinxpy.io.restart import RestartError, read_restart, restore, write_restart
from sphinxpy.run import Simulation

DECK = """geometry 1d
time stop = 1
resolution dx = 0.01
material al  preset = al6061t6  strength = epp
body box  material = al  lower = -0.2  upper = 0  velocity = 0.039  energy = 0
body box  material = al  lower = 0  upper = 0.4  energy = 0
"""
OUTCOMES = ("refused", "crash", "same", "changed", "other")


def continued(path, deck):
    """The arrays after 20 steps continued from a restart file."""
    sim = Simulation(deck)
    restore(sim, read_restart(path))
    core.advance(sim.state, sim.controls, sim.materials, 1e30, 20)
    return sim.state.arrays()


def trial(good, bad, deck, reference) -> str:
    """The outcome of loading and continuing the damaged copy, in a forked child."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        try:
            state = continued(bad, deck)
            same = all(np.array_equal(a, reference[k], equal_nan=True) for k, a in state.items())
            outcome = "same" if same else "changed"
        except RestartError:
            outcome = "refused"
        except BaseException:
            outcome = "other"
        os.write(write, outcome.encode())
        os._exit(0)
    os.close(write)
    answer = os.read(read, 64).decode()
    os.close(read)
    os.waitpid(pid, 0)
    return answer or "crash"


def extents(path):
    with h5py.File(path, "r") as f:
        return [(ds.id.get_offset(), ds.id.get_storage_size()) for ds in f["particles"].values()
                if ds.id.get_offset() is not None]


def main(trials=100):
    deck = parse_deck_text(DECK, filename="bitflip.deck")
    sim = Simulation(deck)
    sim.start()
    core.advance(sim.state, sim.controls, sim.materials, 1e30, 30)
    folder = Path(tempfile.mkdtemp())
    good = write_restart(folder / "good.h5", sim)
    reference = continued(good, deck)
    size = good.stat().st_size
    rng = np.random.default_rng(2024)
    for where in ("inside /particles/*", "anywhere in the file"):
        counts = dict.fromkeys(OUTCOMES, 0)
        places = extents(good)
        for _ in range(trials):
            if where.startswith("inside"):
                start, length = places[rng.integers(len(places))]
                offset = start + int(rng.integers(length))
            else:
                offset = int(rng.integers(size))
            bad = folder / "bad.h5"
            shutil.copyfile(good, bad)
            with open(bad, "r+b") as f:
                f.seek(offset)
                byte = f.read(1)[0]
                f.seek(offset)
                f.write(bytes([byte ^ (1 << int(rng.integers(8)))]))
            counts[trial(good, bad, deck, reference)] += 1
        print(f"{trials} flips {where} of a {size}-byte file: "
              + ", ".join(f"{k} {v}" for k, v in counts.items()))
    shutil.rmtree(folder)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100)
