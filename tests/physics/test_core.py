"""The Fortran core: EOS codes, conservation identities of the pair loops, and
results that do not depend on the number of OpenMP threads."""

import os
import subprocess
import sys

import numpy as np
import pytest

from sphinxpy import core, probes
from sphinxpy.materials import MaterialTable
from sphinxpy.physics.eos import FAMILY as EOS
from sphinxpy.state import ParticleState

from helpers import assert_states_equal, net_force_and_power, simulate, sod_deck

GAS = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])


def test_ideal_gas_code_and_values():
    """The Python EOS code reaches the Fortran ideal gas: P = (gamma-1) rho e, c^2 = gamma P/rho."""
    assert EOS.by_name["ideal-gas"].code == 1 and GAS.id("eos")[0] == 1
    rho, e = np.array([1.0, 0.125, 2.5]), np.array([2.5, 2.0, 0.1])
    p, cs = probes.eos(GAS, np.zeros(3, dtype=np.int32), rho, e)
    np.testing.assert_allclose(p, 0.4 * rho * e, rtol=1e-15)
    np.testing.assert_allclose(cs, np.sqrt(1.4 * p / rho), rtol=1e-15)


def test_unknown_eos_code_is_a_bad_state():
    """A material whose EOS code the core does not know gives NaN, which stops a run."""
    bogus = MaterialTable(["gas"], [{"gamma": 1.4}], eos=["ideal-gas"])
    bogus.id("eos")[:] = 99
    p, _ = probes.eos(bogus, np.zeros(1, dtype=np.int32), np.ones(1), np.ones(1))
    assert np.isnan(p[0])


def random_state(ndim, n=400, with_stress=False, seed=11):
    """Jittered lattice with random velocities, energies and (optionally) deviatoric stress."""
    rng = np.random.default_rng(seed)
    side = int(round(n ** (1 / ndim)))
    axes = np.meshgrid(*([np.arange(side) / side] * ndim), indexing="ij")
    pts = np.stack([a.ravel() for a in axes], axis=1)
    st = ParticleState(pts.shape[0], packages=("strength",) if with_stress else ())
    st.x[:, :ndim] = pts + 0.2 / side * rng.uniform(-1, 1, pts.shape)
    st.v[:, :ndim] = rng.standard_normal(pts.shape)
    st.rho[:] = rng.uniform(0.8, 1.2, st.n)
    st.m[:] = st.rho / side ** ndim
    st.h[:] = 1.3 / side * rng.uniform(0.9, 1.1, st.n)
    st.e[:] = rng.uniform(0.5, 1.5, st.n)
    if with_stress:
        s = rng.standard_normal((st.n, 6)) * 0.3
        s[:, :3] -= s[:, :3].mean(axis=1, keepdims=True)     # traceless
        if ndim < 3:                                        # keep the tensor in-plane compatible
            s[:, 4:] = 0.0 if ndim == 2 else s[:, 4:]
        st.s[:] = s
    return st


@pytest.mark.parametrize("ndim", [1, 2, 3])
@pytest.mark.parametrize("with_stress", [False, True])
def test_pair_loops_conserve_momentum_and_energy(ndim, with_stress):
    """sum m a = 0 and sum m (v.a + de/dt) = 0 to round-off, for sigma = -P I + S (eqs. 8, 10)."""
    st = random_state(ndim, with_stress=with_stress)
    core.derivatives(st, core.Controls(ndim=ndim, density="continuity", balsara=True), GAS)
    force, power = net_force_and_power(st)
    assert force < 1e-13, f"relative net force {force:.3e}"
    assert power < 1e-13, f"relative net power {power:.3e}"


@pytest.mark.parametrize("ndim", [2, 3])
def test_pressure_forces_conserve_angular_momentum(ndim):
    """Central pair forces (pressure + viscosity) give no net torque: sum m x cross a = 0."""
    st = random_state(ndim)
    core.derivatives(st, core.Controls(ndim=ndim, density="continuity"), GAS)
    torque = np.sum(st.m[:, None] * np.cross(st.x, st.a), axis=0)
    scale = np.sum(st.m * np.linalg.norm(st.x, axis=1) * np.linalg.norm(st.a, axis=1))
    assert np.max(np.abs(torque)) < 1e-13 * scale, f"net torque {torque} (scale {scale:.3e})"


def test_stress_changes_the_forces():
    """The deviatoric-stress terms are evaluated: a nonzero S changes a and de/dt."""
    a, b = random_state(2, with_stress=True), random_state(2, with_stress=True)
    b.s[:] = 0.0
    ctl = core.Controls(ndim=2, density="continuity")
    core.derivatives(a, ctl, GAS)
    core.derivatives(b, ctl, GAS)
    assert np.max(np.abs(a.a - b.a)) > 1e-3 * np.max(np.abs(b.a))


def _run_with_threads(nthreads, make):
    previous = core.threads()
    core.set_threads(nthreads)
    try:
        return make()
    finally:
        core.set_threads(previous)


def test_sod_identical_with_one_and_two_threads():
    """Gather loops: a 2800-particle Sod state (above the core's serial threshold of 2000
    particles) after t = 0.02 is bitwise the same with 1 and 2 threads."""
    one = _run_with_threads(1, lambda: simulate(sod_deck(0.0004), 0.02)).state
    two = _run_with_threads(2, lambda: simulate(sod_deck(0.0004), 0.02)).state
    assert one.n > 2000
    assert_states_equal(one, two)


def test_3d_steps_identical_with_one_and_two_threads():
    """A 3D jittered box advanced 30 steps is bitwise the same with 1 and 2 threads."""
    def advance():
        st = random_state(3, n=3000, seed=4)
        ctl = core.Controls(ndim=3, balsara=True)
        core.derivatives(st, ctl, GAS)
        core.advance(st, ctl, GAS, 1e9, 30)
        return st
    one, two = _run_with_threads(1, advance), _run_with_threads(2, advance)
    assert one.step == two.step == 30
    assert_states_equal(one, two)


def test_bad_state_stops_with_the_first_bad_particle():
    """A NaN injected into one particle's energy stops advance, before any step, naming it."""
    st = random_state(2, n=400)
    ctl = core.Controls(ndim=2)
    core.derivatives(st, ctl, GAS)
    st.e[123] = np.nan
    res = core.advance(st, ctl, GAS, 1e9, 10)
    assert res.status == "bad state" and res.bad == 123 and res.nsteps == 0, res


def test_time_step_collapse_is_reported():
    """A dt floor above the Courant step stops the run as a time-step collapse."""
    st = random_state(1, n=200)
    ctl = core.Controls(ndim=1, dt_min=1.0)
    core.derivatives(st, ctl, GAS)
    res = core.advance(st, ctl, GAS, 1e9, 10)
    assert res.status == "time step collapse" and res.nsteps == 1, res


@pytest.mark.parametrize("user, expected", [({}, "passive"),
                                            ({"OMP_WAIT_POLICY": "active"}, "active"),
                                            ({"GOMP_SPINCOUNT": "1000"}, "unset")])
def test_openmp_wait_policy_defaults_to_passive(user, expected):
    """Importing the core sets OMP_WAIT_POLICY = passive only when the user set no policy."""
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env.update(user)
    out = subprocess.run([sys.executable, "-c", "import os, sphinxpy.core; "
                          "print(os.environ.get('OMP_WAIT_POLICY', 'unset'))"],
                         env=env, capture_output=True, text=True, check=True)
    got = out.stdout.strip().splitlines()[-1]
    assert got == expected, f"OMP_WAIT_POLICY after import: {got}, expected {expected}"
