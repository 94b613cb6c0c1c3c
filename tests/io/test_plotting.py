"""Pictures and movies: `sphinxpy plot` reads .vtp files, .pvd series and restart files,
with components, colour range, log scale, 3D views and slices, units on the axes and the
colour bar; a movie of a series."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from sphinxpy.cli import main
from sphinxpy.deck import parse_deck_text
from sphinxpy.io import plotting
from sphinxpy.io.plotting import PlotOptions, Snapshot, values_of
from sphinxpy.io.vtkout import write_vtp
from sphinxpy.run import Simulation
from sphinxpy.tensors import principal_values, von_mises

REPO = Path(__file__).resolve().parents[2]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

BLOCK = """geometry 2d
time stop = 0.02
resolution dx = 0.05
material al  preset = al6061t6
body box  material = al  lower = 0 0  upper = 1 0.5  energy = 0  velocity = 0.01 0
body box  material = al  lower = 1 0  upper = 1.5 0.5  energy = 0
output every = 0.01
"""


@pytest.fixture(scope="module")
def run2d(tmp_path_factory):
    out = tmp_path_factory.mktemp("block")
    Simulation(parse_deck_text(BLOCK, filename="block.deck")).run(out, progress=False)
    return out


def snapshot(n=60, ndim=3, seed=1):
    rng = np.random.default_rng(seed)
    x = np.zeros((n, 3))
    x[:, :ndim] = rng.random((n, ndim))
    fields = {"density": 1 + rng.random(n), "velocity": rng.standard_normal((n, 3)),
              "stress": rng.standard_normal((n, 6)), "smoothing_length": np.full(n, 0.1)}
    units = {"density": "g/cm^3", "velocity": "cm/us", "stress": "Mbar", "position": "cm"}
    return Snapshot(x, fields, 0.5, ndim, units)


def is_picture(path, size=(1280, 720)):
    assert Path(path).read_bytes()[:8] == PNG_SIGNATURE
    pixels = np.asarray(Image.open(path).convert("RGB"))
    assert pixels.shape[:2] == size[::-1], pixels.shape
    assert np.var(pixels.astype(float)) > 0, "a uniform picture"
    return pixels


@pytest.mark.parametrize("component, expect, label", [
    ("xx", lambda s: s[:, 0], "stress_xx [Mbar]"),
    (None, von_mises, "stress (von Mises) [Mbar]"),
    ("max-principal", lambda s: principal_values(s)[:, 0], "stress (max-principal) [Mbar]"),
    ("min-principal", lambda s: principal_values(s)[:, 2], "stress (min-principal) [Mbar]"),
    ("mean", lambda s: s[:, :3].mean(axis=1), "stress (mean normal) [Mbar]"),
])
def test_tensor_components(component, expect, label):
    snap = snapshot()
    values, got = values_of(snap, PlotOptions(field="stress", component=component))
    assert np.array_equal(values, expect(snap.fields["stress"])) and got == label, got


def test_vector_components_and_errors():
    snap = snapshot()
    values, label = values_of(snap, PlotOptions(field="velocity"))
    assert np.array_equal(values, np.linalg.norm(snap.fields["velocity"], axis=1))
    assert label == "|velocity| [cm/us]"
    values, label = values_of(snap, PlotOptions(field="velocity", component="y"))
    assert np.array_equal(values, snap.fields["velocity"][:, 1]) and label == "velocity_y [cm/us]"
    with pytest.raises(ValueError, match="available fields: density, smoothing_length"):
        values_of(snap, PlotOptions(field="pressure"))
    with pytest.raises(ValueError, match="valid: x, y, z, magnitude"):
        values_of(snap, PlotOptions(field="velocity", component="xx"))
    with pytest.raises(ValueError, match="--log needs positive values"):
        values_of(Snapshot(snap.points, {"f": -np.ones(60)}, 0.0, 3), PlotOptions("f", log=True))


def test_slice_keeps_the_particles_near_the_plane():
    snap = snapshot(n=2000)
    mask = plotting._sliced(snap, PlotOptions(slice=("z", 0.5)))
    expect = np.abs(snap.points[:, 2] - 0.5) <= 0.1
    assert np.array_equal(mask, expect) and 0 < mask.sum() < 2000
    with pytest.raises(ValueError, match="no particle lies within"):
        plotting._sliced(snap, PlotOptions(slice=("z", 5.0)))


def test_range_log_view_and_slice_change_the_picture(tmp_path):
    snap = snapshot(n=400)
    base = is_picture(plotting.render(snap, tmp_path / "a.png"))
    for k, options in enumerate((PlotOptions(vmin=1.2, vmax=1.4), PlotOptions(log=True),
                                 PlotOptions(view="xz"), PlotOptions(slice=("z", 0.5)))):
        other = is_picture(plotting.render(snap, tmp_path / f"b{k}.png", options))
        assert np.any(other != base), f"{options} drew the same picture"


def test_plot_reads_series_restarts_and_snapshots(run2d, tmp_path, capsys):
    pvd = run2d / "particles.pvd"
    assert main(["plot", str(pvd), "--field", "pressure", "--png", str(tmp_path / "p.png")]) == 0
    is_picture(tmp_path / "p.png")
    first = plotting.read_snapshot(pvd, index=0)
    last = plotting.read_snapshot(pvd)
    near = plotting.read_snapshot(pvd, time=0.011)
    assert (first.time, near.time, last.time) == (0.0, 0.01, 0.02)
    assert last.units["pressure"] == "Mbar"
    ckpt = sorted(run2d.glob("restart_*.h5"))[-1]
    from_restart = plotting.read_snapshot(ckpt)
    assert np.array_equal(from_restart.fields["density"], last.fields["density"])
    assert np.array_equal(from_restart.fields["pressure"], last.fields["pressure"])
    assert main(["plot", str(ckpt), "--field", "stress", "--component", "xy",
                 "--range=-1e-3,1e-3", "--png", str(tmp_path / "r.png")]) == 0
    is_picture(tmp_path / "r.png")
    assert main(["plot", str(run2d / "particles_00001.vtp"), "--log"]) == 0
    assert (run2d / "particles_00001.png").exists()
    assert "wrote" in capsys.readouterr().out


def test_movie_of_a_series(run2d, tmp_path, capsys):
    gif = tmp_path / "run.gif"
    assert main(["plot", str(run2d / "particles.pvd"), "--field", "velocity", "--movie",
                 str(gif), "--fps", "10"]) == 0
    with Image.open(gif) as movie:
        assert movie.n_frames == 3 and movie.info["duration"] == 100, movie.info
    apng = plotting.movie(run2d / "particles.pvd", tmp_path / "run.png")
    with Image.open(apng) as movie:
        assert movie.n_frames == 3
    assert main(["plot", str(run2d / "particles.pvd"), "--movie", str(tmp_path / "m.mp4")]) == 2
    assert "MP4 needs ffmpeg" in capsys.readouterr().err


@pytest.mark.parametrize("args, message", [
    (["--slice", "q=1"], "must look like AXIS=VALUE"),
    (["--range", "2,1"], "MIN must be below MAX"),
    (["--range", "2"], "must be MIN,MAX"),
    (["--field", "densty"], "available fields"),
    (["--time", "0.01", "--component", "xx"], "does not apply to scalar field"),
])
def test_plot_mistakes_are_one_line(run2d, capsys, args, message):
    assert main(["plot", str(run2d / "particles.pvd"), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err


RENDER_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from sphinxpy.io import plotting

    png, ndim, field = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    rng = np.random.default_rng(3)
    n = 500
    positions = np.zeros((n, 3))
    positions[:, :ndim] = rng.random((n, ndim))
    r = np.linalg.norm(positions - 0.5, axis=1)
    fields = {"density": 1.0 + np.exp(-20.0 * r ** 2), "velocity": positions - 0.5,
              "stress": rng.standard_normal((n, 6))}
    snap = plotting.Snapshot(positions, fields, 0.25, ndim, {"density": "g/cm^3"})
    plotting.render(snap, png, plotting.PlotOptions(field=field, title=f"{ndim}D test",
                                                    window_size=(640, 400)))
""")


@pytest.mark.parametrize("ndim, field", [(1, "density"), (2, "velocity"), (3, "stress")])
def test_render_headless(tmp_path, ndim, field):
    """Pictures render with no display (a subprocess without DISPLAY)."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in [env.get("PYTHONPATH")] if p])
    png = tmp_path / "snap.png"
    proc = subprocess.run([sys.executable, "-c", RENDER_SCRIPT, str(png), str(ndim), field],
                          env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"render subprocess failed ({proc.returncode}):\n{proc.stderr}"
    is_picture(png, size=(640, 400))
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_snapshot_with_units_written_by_write_vtp(tmp_path):
    snap = snapshot(ndim=2)
    path = write_vtp(tmp_path / "s.vtp", snap.points, snap.fields, 0.5, 2, snap.units)
    back = plotting.read_snapshot(path)
    assert back.units == snap.units and back.time == 0.5
