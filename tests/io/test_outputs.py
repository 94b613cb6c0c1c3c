"""What a run writes for its user: total and principal stresses, temperature and units in
the VTK files, .pvd times without float noise, history at its own interval with wall clock,
particle count and energies per material, tracers with stress, plastic strain and
temperature, and the end-of-run summary."""

import csv
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import pyvista

from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation
from sphinxpy.tensors import principal_values, total_stress

FLYER = """title copper flyer on aluminium
geometry 1d
time stop = 0.3
hydro density = continuity  smoothing = rate
resolution dx = 0.01
material cu  preset = ofhc_copper
material al  preset = al6061t6
body box  material = cu  lower = -0.2  upper = 0  energy = 0  velocity = 0.04
body box  material = al  lower = 0  upper = 0.4  energy = 0
output every = 0.1  history_every = 0.025  tracer_every = 0.01
tracer inside  position = 0.1
"""


@pytest.fixture(scope="module")
def flyer(tmp_path_factory):
    out = tmp_path_factory.mktemp("flyer")
    sim = Simulation(parse_deck_text(FLYER, filename="flyer.deck"))
    sim.run(out, progress=False)
    return sim, out


def table(path):
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_principal_values_of_a_rotated_tensor():
    """R diag(3, -1, 0.5) R^T has principal values 3, 0.5, -1 (largest first) to 1e-14."""
    angle = 0.7
    c, s = np.cos(angle), np.sin(angle)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c, -s],
                                                                    [0, s, c]])
    m = rot @ np.diag([3.0, -1.0, 0.5]) @ rot.T
    voigt = np.array([[m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[1, 2], m[0, 2]]])
    err = np.abs(principal_values(voigt)[0] - [3.0, 0.5, -1.0]).max()
    assert err <= 1e-14, f"principal values off by {err:.2e} > 1e-14"
    sigma = total_stress(np.array([2.0]), voigt)
    assert np.array_equal(sigma[0], voigt[0] - [2, 2, 2, 0, 0, 0])


def test_vtk_files_carry_stresses_temperature_and_units(flyer):
    sim, out = flyer
    mesh = pyvista.read(out / "particles_00003.vtp")
    st = sim.state
    stress = np.asarray(mesh.point_data["stress"])
    expect = st.s.copy()
    expect[:, :3] -= st.p[:, None]
    assert np.array_equal(stress, expect), "stress is not -p I + S of the final state"
    principal = np.asarray(mesh.point_data["principal_stress"])
    assert np.all(principal[:, 0] >= principal[:, 1]) and np.all(principal[:, 1] >= principal[:, 2])
    trace = np.abs(principal.sum(axis=1) - stress[:, :3].sum(axis=1)).max()
    assert trace <= 1e-14 * max(np.abs(stress).max(), 1e-300) * 10, f"trace error {trace:.2e}"
    temperature = np.asarray(mesh.point_data["temperature"])
    cu = st.mat == sim.materials.index("cu")
    assert np.all(temperature[cu] >= 300.0 - 1e-9) and temperature[cu].max() > 300.0
    units = dict(str(u).split(": ") for u in mesh.field_data["UNITS"])
    assert set(mesh.point_data.keys()) <= set(units), set(mesh.point_data.keys()) - set(units)
    for name, unit in {"density": "g/cm^3", "velocity": "cm/us", "pressure": "Mbar",
                       "stress": "Mbar", "principal_stress": "Mbar", "temperature": "K",
                       "internal_energy": "cm^2/us^2", "position": "cm", "id": "1"}.items():
        assert units[name] == unit, f"{name}: unit {units[name]!r}, expected {unit!r}"
    assert str(mesh.field_data["TIME_UNIT"][0]) == "us"


def test_pvd_times_have_no_float_noise(tmp_path):
    """Outputs every 0.01 us to 0.07: 0.01 x 3 is written 0.03, not 0.030000000000000002."""
    text = FLYER.replace("stop = 0.3", "stop = 0.07").replace("output every = 0.1",
                                                              "output every = 0.01")
    Simulation(parse_deck_text(text, filename="noise.deck")).run(tmp_path, progress=False)
    stamps = [d.get("timestep") for d in ET.parse(tmp_path / "particles.pvd").iter("DataSet")]
    assert stamps == ["0.0", "0.01", "0.02", "0.03", "0.04", "0.05", "0.06", "0.07"], stamps
    times = [r["t"] for r in table(tmp_path / "history.csv")]
    assert times == ["0", "0.025", "0.05", "0.07"], times


def test_history_and_tracer_columns_are_labelled_with_their_units(flyer):
    """units.csv names the unit of every column of history.csv and tracers.csv."""
    sim, out = flyer
    units = {(r["file"], r["column"]): r["unit"] for r in table(out / "units.csv")}
    for name in ("history.csv", "tracers.csv"):
        with (out / name).open(newline="") as f:
            header = next(csv.reader(f))
        assert {c for f, c in units if f == name} == set(header), (name, header)
    expect = {("history.csv", "t"): "us", ("history.csv", "wall"): "s",
              ("history.csv", "px"): "g cm/us", ("history.csv", "total"): "g cm^2/us^2",
              ("history.csv", "kinetic_cu"): "g cm^2/us^2", ("tracers.csv", "x"): "cm",
              ("tracers.csv", "vx"): "cm/us", ("tracers.csv", "rho"): "g/cm^3",
              ("tracers.csv", "p"): "Mbar", ("tracers.csv", "sigma_xy"): "Mbar",
              ("tracers.csv", "e"): "cm^2/us^2", ("tracers.csv", "temperature"): "K",
              ("tracers.csv", "eps_p"): "1"}
    wrong = {key: (units[key], unit) for key, unit in expect.items() if units[key] != unit}
    assert not wrong, f"(got, expected) units: {wrong}"
    assert "units.csv" in (out / ".sphinxpy-files").read_text().split()


def test_history_at_its_own_interval_with_clock_count_and_materials(flyer):
    sim, out = flyer
    rows = table(out / "history.csv")
    assert [float(r["t"]) for r in rows] == pytest.approx(np.arange(13) * 0.025), \
        [r["t"] for r in rows]
    walls = [float(r["wall"]) for r in rows]
    assert walls == sorted(walls) and walls[-1] > 0
    assert {r["particles"] for r in rows} == {str(sim.state.n)}
    for r in rows:
        for kind in ("kinetic", "internal"):
            parts = float(r[f"{kind}_cu"]) + float(r[f"{kind}_al"])
            whole = float(r[kind])
            assert abs(parts - whole) <= 1e-12 * max(abs(whole), 1e-30), (kind, parts, whole)
    assert float(rows[0]["kinetic_cu"]) > 0 and float(rows[0]["kinetic_al"]) == 0


def test_tracers_carry_stress_plastic_strain_and_temperature(flyer):
    sim, out = flyer
    rows = [r for r in table(out / "tracers.csv") if r["tracer"] == "inside"]
    assert len(rows) == 31
    last, st = rows[-1], sim.state
    i = int(np.flatnonzero(st.id == int(last["id"]))[0])
    for k, comp in enumerate(("xx", "yy", "zz", "xy", "yz", "xz")):
        expect = st.s[i, k] - (st.p[i] if k < 3 else 0.0)
        assert last[f"sigma_{comp}"] == f"{expect:.12g}", (comp, last[f"sigma_{comp}"], expect)
    assert last["eps_p"] == f"{st.eps_p[i]:.12g}"
    assert "temperature" in last and last["temperature"] == "nan", "aluminium is epp"
    assert max(abs(float(r["sigma_xx"])) for r in rows) > 1e-3, "the shock never arrived"


def test_summary_is_printed_and_kept(tmp_path, capsys):
    deck = tmp_path / "flyer.deck"
    deck.write_text(FLYER.replace("stop = 0.3", "stop = 0.05"))
    assert main(["run", str(deck), "-o", str(tmp_path / "run"), "--quiet"]) == 0
    out = capsys.readouterr().out
    for part in ("run         completed at t = 0.05 us", "steps ", "wall time", "energy ",
                 "relative change since t = 0", "time step   limited by", "particles.pvd",
                 "checkpoint  "):
        assert part in out, f"'{part}' missing from the summary:\n{out}"
    assert (tmp_path / "run" / "summary.txt").read_text().strip() == out.strip()
