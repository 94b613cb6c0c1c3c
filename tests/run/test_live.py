"""The run-time picture: live.png refreshed every picture_every steps while a run goes,
without changing the run; no window without a display."""

import numpy as np
from PIL import Image

from sphinxpy.deck import parse_deck_text
from sphinxpy.run import Simulation
from sphinxpy.run.live import LivePicture

from helpers import SOD

DECK = (SOD.format(dx=0.01, dx_right=0.08, density="summation", smoothing="density")
        .replace("stop = 0.2", "stop = 0.05") + "output every = 0.025\n")


def test_live_picture_every_n_steps_leaves_the_run_unchanged(tmp_path, monkeypatch):
    seen = []
    real = LivePicture.update

    def update(self, sim):
        real(self, sim)
        seen.append((sim.state.step, (self.folder.path / "live.png").stat().st_mtime_ns))

    monkeypatch.setattr(LivePicture, "update", update)
    monkeypatch.delenv("DISPLAY", raising=False)
    plain = Simulation(parse_deck_text(DECK, filename="plain.deck"))
    plain.run(tmp_path / "plain", progress=False)
    live = Simulation(parse_deck_text(DECK.replace("every = 0.025", "every = 0.025  "
                                                   "picture_every = 10  picture_field = pressure"),
                                      filename="live.deck"))
    live.run(tmp_path / "live", progress=False)
    steps = [step for step, _ in seen]
    assert steps == list(range(10, live.state.step + 1, 10)) and len(steps) >= 3, steps
    for name, a in plain.state.arrays().items():
        assert np.array_equal(a, getattr(live.state, name)), f"the picture changed {name}"
    with Image.open(tmp_path / "live" / "live.png") as picture:
        assert picture.format == "PNG" and picture.size == (960, 600)
        assert np.var(np.asarray(picture.convert("L"), dtype=float)) > 0
    assert "live.png" in (tmp_path / "live" / ".sphinxpy-files").read_text().split()


def test_no_window_without_a_display(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert not LivePicture(None, 10, "density").window
    monkeypatch.setenv("DISPLAY", ":99")
    assert LivePicture(None, 10, "density").window
    assert not LivePicture(None, 10, "density", window=False).window
    picture = LivePicture(None, 10, "density")
    assert [picture.steps_to_next(s) for s in (0, 3, 9, 10)] == [10, 7, 1, 10]


def test_window_shows_each_refresh_when_there_is_a_display(tmp_path, monkeypatch):
    """With a display and an interactive backend the window (matplotlib figure
    "sphinxpy") shows every refresh: its image is the pixels of live.png each time.

    No X server here: DISPLAY is set and pyplot reports a window backend, while the
    figure itself draws with Agg; pause (the window's event loop) is counted."""
    import matplotlib.pyplot as plt
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(plt, "get_backend", lambda: "TkAgg")
    pauses = []
    monkeypatch.setattr(plt, "pause", pauses.append)
    monkeypatch.setattr(plt, "ion", lambda: None)
    shown = []
    real = LivePicture._show

    def show(self, pixels):
        real(self, pixels)
        with Image.open(self.folder.path / "live.png") as picture:
            on_disk = np.asarray(picture.convert("RGB"))
        shown.append(np.array_equal(np.asarray(self._image.get_array())[..., :3], on_disk))

    monkeypatch.setattr(LivePicture, "_show", show)
    plt.close("sphinxpy")
    sim = Simulation(parse_deck_text(DECK.replace("every = 0.025", "every = 0.025  "
                                                  "picture_every = 10"), filename="w.deck"))
    sim.run(tmp_path / "w", progress=False)
    try:
        assert plt.fignum_exists("sphinxpy"), "no window was opened"
        assert len(shown) == len(pauses) == sim.state.step // 10 >= 3, (shown, pauses)
        assert all(shown), f"the window did not show live.png at refreshes {shown}"
    finally:
        plt.close("sphinxpy")
