"""The deck keyword table, assembled from the declarations of the physics packages.

Every section and keyword a deck accepts is declared once: the deck's own sections here
(title, units, geometry), each physics package's in its module under
:mod:`sphinxpy.physics` (sections and ``material`` keywords), the bodies' in
:mod:`sphinxpy.bodies.keywords`, the output sections in :mod:`sphinxpy.io.keywords`.  The
deck reader validates against :data:`SECTIONS` only; the keyword reference and the
complete example deck (:mod:`sphinxpy.deck.docs`) are generated from it.  Each keyword's
``package`` is the package that declares it.
"""

from dataclasses import replace

from sphinxpy.bodies.keywords import BODY, DOMAIN, RESOLUTION
from sphinxpy.keywords import (  # noqa: F401  (re-exported)
    KINDS, NON_NEGATIVE, POSITIVE, Param, Range, Section, applies)
from sphinxpy.io.keywords import OUTPUT, TRACER
from sphinxpy.materials.library import PRESETS
from sphinxpy.physics import PACKAGES
from sphinxpy.physics.geometry import GEOMETRIES

TITLE = Section(
    "title", "Run title, printed in output files (rest of the line, case kept).",
    positional=Param("text", "text", "Title text.", default="untitled", example="My run"))

UNITS = Section(
    "units", "Unit system of bare numbers; a number followed by a unit is converted from "
    "that unit. Must precede every statement with a number.",
    positional=Param("system", "choice", "cm-g-us (cm, g, us; pressure Mbar), si (m, kg, s) "
                     "or cgs (cm, g, s).", default="cm-g-us", choices=("cm-g-us", "si", "cgs")))

GEOMETRY = Section(
    "geometry", "Number of space dimensions and the symmetry of the problem.", required=True,
    frozen=True,
    positional=Param("dimension", "choice", "1d, 2d or 3d Cartesian; 1d-cylindrical or "
                     "1d-spherical (x is the radius; particles are cylindrical or spherical "
                     "shells); rz, 2D axisymmetric (x is the axial coordinate z, y the radius r "
                     ">= 0; particles are rings). See docs/geometry.md.",
                     choices=tuple(GEOMETRIES), required=True, example="3d"))

PRESET = Param("preset", "choice", "Named material of sphinxpy/materials/library.py: every "
               "keyword not given is taken from it (explicit values win).",
               choices=tuple(PRESETS), example="al6061t6")


def _owned(section: Section, package: str) -> Section:
    """The section with every keyword tagged with the package that declares it."""
    params = tuple(replace(p, package=package) for p in section.params)
    positional = section.positional and replace(section.positional, package=package)
    return replace(section, params=params, positional=positional, package=package)


def _material() -> Section:
    """The ``material`` section: a label, a preset, then every package's material keywords."""
    params = [PRESET]
    increasing = []
    for package in PACKAGES:
        params += [replace(p, package=package.name) for p in package.material_keywords]
        increasing += package.material_increasing
    return Section("material", "A material, named by a unique label used by bodies.",
                   label=True, repeatable=True, block=True, required=True, package="materials",
                   frozen=True,
                   example_label="gas", increasing=tuple(increasing),
                   presets={name: p.deck_values() for name, p in PRESETS.items()},
                   params=tuple(params))


def _assemble() -> dict:
    """Every section in canonical order: the deck's, the packages', bodies, output."""
    ordered = [_owned(s, "deck") for s in (TITLE, UNITS, GEOMETRY)]
    ordered += [_owned(s, p.name) for p in PACKAGES for s in p.sections]
    ordered += [_owned(RESOLUTION, "bodies"), _owned(DOMAIN, "bodies"),
                _owned(OUTPUT, "output"), _material(), _owned(BODY, "bodies"),
                _owned(TRACER, "output")]
    return {section.name: section for section in ordered}


#: Every deck section, in canonical order: name -> :class:`Section`.
SECTIONS = _assemble()
