"""Pictures of the tensile-instability comparison, one per method (docs/images/).

For every method of the comparison (standard SPH at 1 and 1.5 particles per h, SPH with
the artificial stress, stress difference, MLS) this runs

* the tension flyer plate (decks/flyer_plate_tension*.deck) to 2.5 us and draws the
  spacing of each particle to its right-hand neighbour, in dx, against x: an intact
  plate stays at 1, a gap shows as a spike, pairing as a dip (the paper's Figs. 7-8);
* the Swegle bar (decks/swegle*.deck, middle particle kicked as in tests/test_swegle.py)
  to 40 oscillation periods and draws the displacement from the lattice, in dx, over the
  middle 1 cm that the test measures (the free ends' rarefactions have not reached it).

Usage: python bench/plot_methods.py [output directory, default docs/images]
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent / "tests" / d) for d in ("", "physics", "validation")]

import numpy as np  # noqa: E402

from sphinxpy.io import plotting  # noqa: E402
from sphinxpy.deck import parse_deck_text  # noqa: E402
from sphinxpy.run import Simulation  # noqa: E402
from test_swegle import KICK, PERIOD  # noqa: E402

DECKS = HERE.parent / "decks"
VARIANTS = {   # file stem: (title, deck text to append, h/dx)
    "sph_h1": ("standard SPH, h = dx", "", 1.0),
    "sph_h1.5": ("standard SPH, h = 1.5 dx", "", 1.5),
    "artificial_stress": ("SPH + artificial stress, h = dx",
                          "artificial_stress epsilon = 0.3 n = 4\n", 1.0),
    "stress_difference": ("stress difference, h = dx", "method stress-difference\n", 1.0),
    "stress_difference_smoothed": ("stress difference + conservative smoothing 0.1, h = dx",
                                   "method stress-difference\nconservative_smoothing alpha = 0.1\n",
                                   1.0),
    "mls": ("MLS (linear), h = dx", "method mls\n", 1.0),
}


def picture(png: Path, x, field: str, values, title: str, time: float):
    """Render one 1D field against x [cm] at time [us] to png."""
    pos = np.zeros((len(x), 3))
    pos[:, 0] = x
    snap = plotting.Snapshot(pos, {field: values}, time, 1, {"position": "cm"})
    plotting.render(snap, png, plotting.PlotOptions(field=field, title=title))


def run(deck: str, extra: str, h_over_dx: float, kick: bool, stop: float):
    text = (DECKS / deck).read_text().replace("h_over_dx = 1.0", f"h_over_dx = {h_over_dx}")
    sim = Simulation(parse_deck_text(text + "\n" + extra, filename=deck))
    x0 = sim.state.x[:, 0].copy()
    if kick:
        sim.state.v[int(np.argmin(np.abs(x0 - 2.0))), 0] = KICK
    sim.start()
    sim.advance_to(stop)
    return sim, x0


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE.parent / "docs" / "images"
    out.mkdir(parents=True, exist_ok=True)
    for stem, (title, extra, hdx) in VARIANTS.items():
        sim, _ = run("flyer_plate_tension.deck", extra, hdx, False, 2.5)
        x = np.sort(sim.state.x[:, 0])
        spacing = np.diff(x) / 0.002
        picture(out / f"flyer_tension_{stem}.png", x[:-1], "spacing_over_dx", spacing,
                f"tension flyer plate, {title}", sim.state.t)
        if stem == "sph_h1.5":
            continue
        sim, x0 = run("swegle.deck", extra, hdx, True, 40 * PERIOD)
        mid = np.abs(x0 - 2.0) < 0.5
        picture(out / f"swegle_{stem}.png", x0[mid], "displacement_over_dx",
                (sim.state.x[mid, 0] - x0[mid]) / 0.01, f"Swegle bar after 40 periods, {title}",
                sim.state.t)
        print(f"wrote {out}/flyer_tension_{stem}.png and swegle_{stem}.png")


if __name__ == "__main__":
    main()
