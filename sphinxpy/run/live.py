"""The run-time picture: ``live.png`` of the particles coloured by a chosen field, refreshed
every ``output picture_every`` steps while a run goes (SPHINX had run-time graphics), and
shown in a window as well when a display is available (``picture_window``).

The picture is rendered off-screen (:mod:`sphinxpy.io.plotting`) and written atomically,
so a viewer that reloads the file never sees half a picture.  The window is a matplotlib
figure showing the same image; without a display, or with a non-interactive matplotlib
backend, there is no window and only the file is refreshed.
"""

from __future__ import annotations

import os

__all__ = ["LivePicture"]

NAME = "live.png"


class LivePicture:
    """Refreshes ``live.png`` in a run folder every ``every`` steps.

    Parameters
    ----------
    folder : sphinxpy.io.runfolder.RunFolder
    every : int
        Steps between refreshes.
    field : str
        Output field coloured (tensors by their von Mises value, vectors by magnitude).
    window : bool
        Also show the picture in a window when a display is available.
    """

    def __init__(self, folder, every: int, field: str, window: bool = True):
        self.folder, self.every, self.field = folder, int(every), field
        self.window = window and bool(os.environ.get("DISPLAY") or
                                      os.environ.get("WAYLAND_DISPLAY"))
        self._figure = None
        self.refreshed = 0

    def steps_to_next(self, step: int) -> int:
        """Steps from ``step`` to the next refresh (at least 1)."""
        return self.every - step % self.every

    def due(self, step: int) -> bool:
        return step % self.every == 0

    def update(self, sim) -> None:
        """Render the current state to live.png (and the window)."""
        from sphinxpy.io import plotting
        from sphinxpy.io.vtkout import write_atomic
        snap = plotting.snapshot_of(sim.state, sim.materials, sim.deck.ndim)
        options = plotting.PlotOptions(field=self.field, title=sim.deck.section("title").label,
                                       window_size=(960, 600))
        pixels = plotting.image(snap, options)
        path = self.folder.path / NAME
        self.folder.record(NAME)
        data = plotting.png_bytes(pixels)
        self.folder.ensure_space(NAME, len(data))
        with self.folder.writing(path):
            write_atomic(path, data)
        self.refreshed += 1
        if self.window:
            self._show(pixels)

    def _show(self, pixels) -> None:
        """Show the picture in a matplotlib window (none with a non-interactive backend)."""
        import matplotlib.pyplot as plt
        if plt.get_backend().lower() in ("agg", "pdf", "ps", "svg", "cairo", "template"):
            self.window = False
            return
        if self._figure is None:
            plt.ion()
            self._figure, ax = plt.subplots(num="sphinxpy")
            ax.set_axis_off()
            self._image = ax.imshow(pixels)
        else:
            self._image.set_data(pixels)
        self._figure.canvas.draw_idle()
        plt.pause(0.001)
