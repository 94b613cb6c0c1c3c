"""Frozen numbers: the state after a few steps of every shipped deck and of the benchmark
problems, bit for bit, with 1 and with 2 OpenMP threads.

The checksums in ``tests/data/regression_checksums.json`` were recorded before the
architecture refactor (issue 9) and change only with a deliberate change of the
numerics; such a change regenerates them (``python tests/run/test_regression.py --record``)
and says why in ``docs/numerics-changes.md``.  A mismatch names the case and the
first array that differs.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from sphinxpy import core
from sphinxpy.deck import parse_deck_text, read_deck
from sphinxpy.run import Simulation

HERE = Path(__file__).resolve().parent
DECKS = HERE.parents[1] / "decks"
STORE = HERE.parent / "data" / "regression_checksums.json"
STEPS = 25

#: The arrays compared, by the name they had when the checksums were recorded.
FIELDS = ("x", "v", "e", "rho", "h", "a", "dedt", "drhodt", "dhdt", "p", "cs", "divv", "curlv",
          "vsig", "nneigh", "x0", "h0", "s", "dsdt", "eps_p", "epsdot_p", "w_p")

STRENGTH_VARIANTS = {
    # the flyer plate with each strength model of the library (OFHC copper has JC and SG)
    "flyer_johnson_cook": ("flyer_plate.deck", "material al  preset = al6061t6  eos = gruneisen  "
                           "strength = epp",
                           "material al  preset = ofhc_copper  eos = gruneisen  "
                           "strength = johnson-cook"),
    "flyer_steinberg_guinan": ("flyer_plate.deck", "material al  preset = al6061t6  "
                               "eos = gruneisen  strength = epp",
                               "material al  preset = ofhc_copper  eos = gruneisen  "
                               "strength = steinberg-guinan"),
    "flyer_bodner_partom": ("flyer_plate.deck", "material al  preset = al6061t6  eos = gruneisen"
                            "  strength = epp",
                            "material al  preset = al6061t6  eos = gruneisen  strength = "
                            "bodner-partom  bp_d0 = 1e2  bp_z0 = 1.15e-2  bp_z1 = 1.4e-2  "
                            "bp_n = 1.5  bp_m = 100"),
    "flyer_tillotson": ("flyer_plate.deck", "material al  preset = al6061t6  eos = gruneisen  "
                        "strength = epp",
                        "material al  preset = al6061t6  eos = tillotson  strength = epp"),
}

BLOCK_VARIANTS = {
    # the 3D jittered block with EPP strength of bench/bench_methods.py, per method
    "block_sph": dict(method="sph"),
    "block_artificial_stress": dict(method="sph", art_epsilon=0.3),
    "block_stress_difference": dict(method="stress-difference"),
    "block_sph_smoothing": dict(method="sph", smoothing_alpha=0.1),
    "block_sd_smoothing": dict(method="stress-difference", smoothing_alpha=0.1),
    "block_mls1": dict(method="mls", mls_order=1),
    "block_mls2": dict(method="mls", mls_order=2),
    "block_mls1_summation": dict(method="mls", mls_order=1, density="summation"),
    "block_sph_balsara": dict(method="sph", balsara=True),
}


def deck_cases():
    return sorted(p.stem for p in DECKS.glob("*.deck"))


def _array_of(st, name):
    return getattr(st, name)


def checksums(st) -> dict[str, str]:
    """sha256 of each compared array (and of t, dt, step)."""
    out = {}
    for name in FIELDS:
        a = np.ascontiguousarray(_array_of(st, name))
        out[name] = hashlib.sha256(a.tobytes()).hexdigest()[:20]
    out["t,dt,step"] = hashlib.sha256(np.array([st.t, st.dt, float(st.step)]).tobytes()
                                      ).hexdigest()[:20]
    return out


def run_deck_steps(deck, steps=STEPS):
    sim = Simulation(deck)
    sim.start()
    core.advance(sim.state, sim.controls, sim.materials, 1e30, steps)
    return sim.state


def run_case(name: str):
    """The state after STEPS steps of case ``name``."""
    if name in STRENGTH_VARIANTS:
        deck, old, new = STRENGTH_VARIANTS[name]
        text = (DECKS / deck).read_text()
        assert old in text
        return run_deck_steps(parse_deck_text(text.replace(old, new), filename=deck))
    if name in BLOCK_VARIANTS:
        return run_block(**BLOCK_VARIANTS[name])
    if name == "box3d":
        return run_box()
    return run_deck_steps(read_deck(DECKS / f"{name}.deck"))


def run_block(density="continuity", **kw):
    from sphinxpy.materials import MaterialTable
    from test_core import random_state
    mats = MaterialTable(["m"], [{"gamma": 1.4, "shear": 0.3, "yield": 0.01}],
                         eos=["ideal-gas"], strength=["epp"])
    st = random_state(3, n=2744, with_stress=True, seed=4)
    st.v *= 0.01
    ctl = core.Controls(ndim=3, density=density, **kw)
    core.derivatives(st, ctl, mats)
    core.advance(st, ctl, mats, 1e30, 20)
    return st


def run_box(side=14):
    from sphinxpy.bodies import box_lattice
    from sphinxpy.materials import MaterialTable
    from sphinxpy.state import ParticleState
    gas = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])
    lattice = box_lattice([0.0] * 3, [1.0] * 3, 1.0 / side)
    st = ParticleState(lattice.x.shape[0])
    st.x[:] = lattice.x
    st.rho[:] = 1.0
    st.m[:] = lattice.volume
    st.h[:] = 1.2 / side
    st.e[:] = 1.0
    ctl = core.Controls(ndim=3, h_factor=1.2)
    core.derivatives(st, ctl, gas)
    core.advance(st, ctl, gas, 1e30, 20)
    return st


def all_cases():
    return deck_cases() + sorted(STRENGTH_VARIANTS) + sorted(BLOCK_VARIANTS) + ["box3d"]


def with_threads(n, func, *args):
    previous = core.threads()
    core.set_threads(n)
    try:
        return func(*args)
    finally:
        core.set_threads(previous)


@pytest.fixture(scope="module")
def stored():
    return json.loads(STORE.read_text())["cases"]


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("case", all_cases())
def test_state_is_bitwise_the_recorded_one(case, threads, stored):
    """Every compared array equals the recorded one bit for bit."""
    assert case in stored, f"no recorded checksums for case {case}: record them (see the header)"
    got = checksums(with_threads(threads, run_case, case))
    bad = [k for k in stored[case] if stored[case][k] != got.get(k)]
    assert not bad, f"case {case} ({threads} threads): arrays {bad} differ from the recorded state"


def record():
    cases = {}
    for case in all_cases():
        one = checksums(with_threads(1, run_case, case))
        two = checksums(with_threads(2, run_case, case))
        assert one == two, f"{case}: 1 and 2 threads differ"
        cases[case] = one
        print(case, "recorded")
    STORE.parent.mkdir(exist_ok=True)
    STORE.write_text(json.dumps({"steps": STEPS, "cases": cases}, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    if "--record" in sys.argv:
        sys.path[:0] = [str(HERE.parent), str(HERE.parent / "physics")]
        record()
