"""Tests of the VTK/ParaView output module :mod:`sphinxpy.io.vtkout`."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from sphinxpy.io import vtkout
from sphinxpy.io.vtkout import PvdSeries, read_vtp, write_vtp
from sphinxpy.tensors import von_mises

REPO = Path(__file__).resolve().parents[2]


def particles(n=40, ndim=2, seed=0):
    """Random positions (unused coordinates zero) and typical SPH fields."""
    rng = np.random.default_rng(seed)
    positions = np.zeros((n, 3))
    positions[:, :ndim] = rng.random((n, ndim))
    fields = {
        "density": 1.0 + rng.random(n),
        "velocity": rng.standard_normal((n, 3)),
        "stress": rng.standard_normal((n, 6)),
        "id": np.arange(n, dtype=np.int64),
        "material": rng.integers(0, 3, n).astype(np.int32),
    }
    return positions, fields


def assert_arrays_equal(name, got, expected):
    """Exact equality of values, shape and dtype, with a clear message."""
    assert got.shape == expected.shape, (
        f"{name}: shape {got.shape} != {expected.shape}")
    assert got.dtype == expected.dtype, (
        f"{name}: dtype {got.dtype} != {expected.dtype}")
    err = np.max(np.abs(got.astype(float) - expected.astype(float)),
                 initial=0.0)
    assert np.array_equal(got, expected), (
        f"{name}: max error {err:.3e} > tolerance 0 (exact round trip)")


def temp_files(directory):
    """Leftover temporary files of the atomic writes."""
    return sorted(p.name for p in Path(directory).iterdir()
                  if ".tmp" in p.name)


@pytest.mark.parametrize("ndim", [1, 2, 3])
def test_write_read_round_trip(tmp_path, ndim):
    positions, fields = particles(ndim=ndim)
    time = 1.2345678901234567e-6
    path = write_vtp(tmp_path / "snap.vtp", positions, fields, time, ndim)
    assert path == tmp_path / "snap.vtp" and path.is_file(), (
        f"write_vtp returned {path!r}, file exists: {path.is_file()}")
    got_positions, got_fields, got_time = read_vtp(path)
    assert_arrays_equal("positions", got_positions, positions)
    assert sorted(got_fields) == sorted(fields), (
        f"fields {sorted(got_fields)} != {sorted(fields)}")
    for name, values in fields.items():
        assert_arrays_equal(name, got_fields[name], values)
    assert got_time == time, f"time {got_time!r} != {time!r} (tolerance 0)"


def test_field_data_tensor_names_and_compression(tmp_path):
    import pyvista

    positions, fields = particles()
    path = write_vtp(tmp_path / "snap.vtp", positions, fields, 0.5, 2)
    mesh = pyvista.read(path)
    for key in ("TIME", "TimeValue"):
        value = np.asarray(mesh.field_data[key])
        assert value.shape == (1,) and value.dtype == np.float64, (
            f"{key}: shape {value.shape}, dtype {value.dtype}")
        assert value[0] == 0.5, f"{key} = {value[0]!r} != 0.5"
    ndim = int(mesh.field_data["NDIM"][0])
    assert ndim == 2, f"NDIM = {ndim} != 2"
    array = mesh.GetPointData().GetArray("stress")
    names = tuple(array.GetComponentName(i) for i in range(6))
    assert names == ("XX", "YY", "ZZ", "XY", "YZ", "XZ"), (
        f"tensor component names {names}")
    assert mesh.n_verts == len(positions), (
        f"{mesh.n_verts} vertex cells != {len(positions)} particles")
    header = path.read_bytes()[:400]
    assert b'compressor="vtkZLibDataCompressor"' in header, header
    assert b'format="ascii"' not in path.read_bytes(), "ascii arrays written"


def test_bad_inputs_raise(tmp_path):
    positions, fields = particles(ndim=2)
    target = tmp_path / "bad.vtp"
    with pytest.raises(ValueError, match="not all zero"):
        write_vtp(target, positions, fields, 0.0, 1)
    with pytest.raises(ValueError, match="shape"):
        write_vtp(target, positions[:, :2], fields, 0.0, 2)
    with pytest.raises(ValueError, match="density"):
        write_vtp(target, positions, {"density": np.ones(3)}, 0.0, 2)
    with pytest.raises(ValueError, match="ndim"):
        write_vtp(target, positions, fields, 0.0, 4)
    assert not target.exists(), "a file was written despite the error"
    assert temp_files(tmp_path) == [], f"temp files {temp_files(tmp_path)}"


def test_failed_write_keeps_old_file_and_no_temp(tmp_path, monkeypatch):
    positions, fields = particles()
    path = write_vtp(tmp_path / "snap.vtp", positions, fields, 1.0, 2)
    before = path.read_bytes()
    real_open = open

    class Partial:
        """A file that takes part of the data, then fails like a full disk."""

        def __init__(self, name, mode):
            self.file = real_open(name, mode)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.file.close()

        def write(self, data):
            self.file.write(data[:100])
            raise OSError(28, "No space left on device (simulated)")

    monkeypatch.setattr(vtkout, "open", Partial, raising=False)
    with pytest.raises(OSError, match="No space left"):
        write_vtp(path, positions, fields, 2.0, 2)
    assert path.read_bytes() == before, "old snapshot was overwritten"
    assert temp_files(tmp_path) == [], f"temp files {temp_files(tmp_path)}"


def write_series(directory, times, name="run"):
    """Write one snapshot per time into ``directory`` and list it."""
    series = PvdSeries(directory, name)
    positions, fields = particles(n=8)
    for i, time in enumerate(times):
        path = write_vtp(Path(directory) / f"{name}_{i:04d}.vtp", positions,
                         fields, time, 2)
        series.add(time, path)
    return series


def pvd_datasets(pvd_path):
    """``(time, file)`` of the DataSet elements, parsed with xml.etree."""
    root = ET.parse(pvd_path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection", (
        f"root <{root.tag} type={root.get('type')!r}>")
    return [(float(ds.get("timestep")), ds.get("file"))
            for ds in root.find("Collection").findall("DataSet")]


def test_pvd_lists_outputs_in_order(tmp_path):
    times = [0.0, 1e-7, 2.5e-7, 1 / 3]
    series = write_series(tmp_path, times)
    expected = [(t, f"run_{i:04d}.vtp") for i, t in enumerate(times)]
    assert series.path == tmp_path / "run.pvd"
    assert pvd_datasets(series.path) == expected, (
        f"pvd entries {pvd_datasets(series.path)} != {expected}")
    assert series.entries == expected and len(series) == len(times)
    for time, file in expected:
        _, _, got = read_vtp(tmp_path / file)
        assert got == time, f"{file} has time {got!r} != {time!r}"
    assert temp_files(tmp_path) == [], f"temp files {temp_files(tmp_path)}"


def test_pvd_relative_subdirectory(tmp_path):
    (tmp_path / "vtp").mkdir()
    positions, fields = particles(n=4)
    path = write_vtp(tmp_path / "vtp" / "a.vtp", positions, fields, 0.1, 2)
    series = PvdSeries(tmp_path, "run")
    series.add(0.1, path)
    assert pvd_datasets(series.path) == [(0.1, "vtp/a.vtp")], (
        f"entries {pvd_datasets(series.path)}")


def test_reopen_and_truncate_for_restart(tmp_path):
    write_series(tmp_path, [0.0, 1.0, 2.0, 3.0])
    reopened = PvdSeries(tmp_path, "run")
    loaded = PvdSeries.load(tmp_path / "run.pvd")
    assert reopened.entries == loaded.entries == pvd_datasets(
        tmp_path / "run.pvd"), "re-opened series lost entries"
    dropped = loaded.truncate_after(1.0)  # an entry at exactly 1.0 stays
    assert dropped == 2, f"dropped {dropped} entries, expected 2"
    assert pvd_datasets(loaded.path) == [(0.0, "run_0000.vtp"),
                                         (1.0, "run_0001.vtp")], (
        f"after truncation: {pvd_datasets(loaded.path)}")
    positions, fields = particles(n=8)
    loaded.add(1.0, write_vtp(tmp_path / "restart.vtp", positions, fields,
                              1.0, 2))
    loaded.add(1.75, write_vtp(tmp_path / "next.vtp", positions, fields,
                               1.75, 2))
    expected = [(0.0, "run_0000.vtp"), (1.0, "restart.vtp"),
                (1.75, "next.vtp")]
    assert pvd_datasets(loaded.path) == expected, (
        f"after restart: {pvd_datasets(loaded.path)} != {expected}")
    with pytest.raises(ValueError, match="truncate_after"):
        loaded.add(0.5, tmp_path / "next.vtp")
    assert temp_files(tmp_path) == [], f"temp files {temp_files(tmp_path)}"


def test_load_missing_or_invalid_pvd(tmp_path):
    with pytest.raises(FileNotFoundError):
        PvdSeries.load(tmp_path / "none.pvd")
    (tmp_path / "broken.pvd").write_text("<VTKFile><Collection>")
    with pytest.raises(ValueError, match="not valid XML"):
        PvdSeries(tmp_path, "broken")


def test_import_is_cheap():
    code = ("import sys, sphinxpy.io.vtkout; "
            "print(sorted(m for m in ('pyvista', 'vtk', 'vtkmodules') "
            "if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=REPO,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]", (
        f"importing sphinxpy.io.vtkout loaded {proc.stdout.strip()}")


def test_von_mises_of_pure_shear_and_uniaxial():
    voigt = np.array([[2.0, 0, 0, 0, 0, 0], [0, 0, 0, 1.0, 0, 0],
                      [1.0, 1.0, 1.0, 0, 0, 0]])
    expected = np.array([2.0, np.sqrt(3.0), 0.0])
    err = np.max(np.abs(von_mises(voigt) - expected))
    assert err <= 1e-14, f"von Mises error {err:.3e} > 1e-14"
