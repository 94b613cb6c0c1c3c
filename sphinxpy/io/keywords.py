"""The deck's output sections: when files are written (``output``), the gauges
(``tracer``) and the checks that warn or stop a run (``watchdog``, sphinxpy/run/watchdog.py)."""

from sphinxpy.keywords import NON_NEGATIVE, POSITIVE, Param, Range, Section, vector_param

__all__ = ["OUTPUT", "TRACER", "WATCHDOG"]

OUTPUT = Section("output", "Output files.", params=(
    Param("directory", "string", "Output directory.",
          default_doc="deck file stem + '_run'", example="myrun_run"),
    Param("every", "real", "Interval between output dumps.",
          dimension="time", range=POSITIVE,
          default_doc="stop/10", example="0.02"),
    Param("format", "choice", "File format.", default="vtk",
          choices=("vtk",)),
    Param("tracer_every", "real", "Interval between tracer records in "
          "tracers.csv (interpolated between steps: it does not shorten the time step).",
          dimension="time", range=POSITIVE, default_doc="every/10", example="0.005"),
    Param("history_every", "real", "Interval between the rows of history.csv "
          "(interpolated between steps: it does not shorten the time step).",
          dimension="time", range=POSITIVE, default_doc="every", example="0.001"),
    Param("restart_every", "real", "Interval between restart checkpoints (a "
          "checkpoint is also written at the end, on failure, on SIGINT/SIGTERM "
          "and when a file named STOP appears in the output directory).",
          dimension="time", range=POSITIVE,
          default_doc="stop/4", example="0.05"),
    Param("picture_every", "int", "Steps between refreshes of live.png, a picture of the "
          "particles while the run goes (and of a window when there is a display); "
          "none without it.", range=Range(lo=1), example="200"),
    Param("picture_field", "string", "Field coloured in live.png (a VTK output name, e.g. "
          "density, pressure, von_mises; tensors by their von Mises value).",
          default="density", example="pressure"),
    Param("picture_window", "bool", "Also show the live picture in a window when a "
          "display is available.", default=True),
))

TRACER = Section(
    "tracer", "A tracer: the particle nearest to a position at t = 0, whose "
    "position, velocity, density, pressure and energy are recorded in "
    "tracers.csv (a free-surface velocity, a gauge).",
    label=True, repeatable=True, block=True,
    example_label="gauge1", params=(
        vector_param("position", "Position of the tracer at t = 0.", "length",
                required=True, example="0.0"),
    ))

WATCHDOG = Section(
    "watchdog", "Checks of the state between calls of the core: a total energy that drifts, "
    "a density beyond a material's plausible range, a negative internal energy or a pressure "
    "outside the EOS's range warn or stop the run with a diagnostic and a checkpoint.",
    params=(
        Param("energy_warn", "real", "Relative change of the total energy since t = 0 beyond "
              "which the run warns (log and history.csv).", default=1e-2, range=POSITIVE),
        Param("energy_stop", "real", "Relative change of the total energy since t = 0 beyond "
              "which the run stops, naming where the energy grew.", default=0.1,
              range=POSITIVE),
        Param("density_max", "real", "Largest plausible density, in units of a material's "
              "reference density (its EOS rho0; a gas without one is not checked).",
              default=20.0, range=Range(lo=1.0)),
        Param("energy_floor", "real", "Most negative specific internal energy tolerated, in "
              "units of the run's largest c^2 or |v|^2 at t = 0 (a body started in tension at e = 0 "
              "releases its stored elastic energy to e < 0 of order P^2/(2 K rho): some 1e-4 "
              "of c^2; debris gone wrong reaches -0.3).", default=0.1,
              range=NON_NEGATIVE),
        Param("checks", "bool", "Whether the density, negative-energy and EOS-range checks "
              "stop the run (the energy checks always apply).", default=True),
    ))
