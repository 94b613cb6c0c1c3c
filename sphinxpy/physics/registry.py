"""The declarations a physics package makes, and the layout derived from the active ones.

A package (:class:`Package`) declares in one place its deck sections and ``material``
keywords, its per-particle fields (:class:`Field`, :class:`Ragged`), its per-material model
families (:class:`Family` of :class:`Model` with named constant slots), its run controls
(:class:`Control`), its time-step votes and its Python hooks.  Everything that lists
fields, keywords, models or controls reads these declarations: the deck schema
(:mod:`sphinxpy.deck.schema`), the particle arrays (:class:`sphinxpy.state.ParticleState`),
restart files, VTK output, the failure diagnostic, the memory estimate, the keyword
reference and the generated Fortran binding (:mod:`sphinxpy.physics.codegen`).

Nothing here imports the compiled core.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

__all__ = ["Field", "Ragged", "Control", "Model", "Family", "Package", "Layout", "ROLES",
           "TRANSFORMS", "CHECKS"]

#: What a field is to a run: ``evolved`` (advanced by the integrator, kept by restarts),
#: ``constant`` (set up once, kept by restarts, read-only to the core), ``derived``
#: (recomputed from the evolved state at every step, not kept).
ROLES = ("evolved", "constant", "derived")
#: How a field's value transforms under a reflection (ghost particles, symmetry planes):
#: a scalar is copied, a vector has its normal component reversed, a symmetric tensor
#: (Voigt order xx, yy, zz, xy, yz, xz) becomes R S R; an id or index is copied.
TRANSFORMS = ("scalar", "vector", "voigt")
#: The core's check of a field at the end of every step: finite, or finite and positive.
CHECKS = ("none", "finite", "positive")


@dataclass(frozen=True)
class Field:
    """One per-particle array.

    Parameters
    ----------
    name : str
        The one name of the array: numpy attribute, Fortran component ``ps%<name>``,
        restart dataset.
    width : int
        Values per particle: 1 (scalar), 3 (vector), 6 (Voigt tensor) or k.
    dtype : str
        ``"f8"``, ``"i4"`` or ``"i8"``.
    dimension : str
        Key of :data:`sphinxpy.units.DIMENSIONS` (the units follow).
    description : str
        One line, for restart attributes and documentation.
    role : str
        One of :data:`ROLES`.
    output : str or None
        Name of the VTK point-data array, or None (not written).
    transform : str
        One of :data:`TRANSFORMS`.
    rate_of : str or None
        The evolved field whose time rate this is; the leapfrog integrates the pair.
    integrated_if : str or None
        None: the leapfrog integrates the pair always; the name of a boolean control: only
        when it is true (e.g. the density only with the continuity equation);
        ``"package"``: the owning package's own half kicks do (a non-linear update, such as
        the plastic correction of the deviatoric stress).
    check : str
        One of :data:`CHECKS`, the core's check of the field after every step.
    from_deck : bool
        A constant the set-up computes from the deck and the particle's body alone: a
        restart file without it (written before the field existed) gets it recomputed.
    """

    name: str
    width: int = 1
    dtype: str = "f8"
    dimension: str = "dimensionless"
    description: str = ""
    role: str = "evolved"
    output: str | None = None
    transform: str = "scalar"
    rate_of: str | None = None
    integrated_if: str | None = None
    check: str = "none"
    from_deck: bool = False

    def __post_init__(self):
        assert self.role in ROLES and self.transform in TRANSFORMS and self.check in CHECKS
        assert self.dtype in ("f8", "i4", "i8")

    @property
    def kept(self) -> bool:
        """Whether restart files carry the field."""
        return self.role in ("evolved", "constant")

    def shape(self, rows: int) -> tuple:
        """Array shape for ``rows`` particles (numpy, C order)."""
        return (rows,) if self.width == 1 else (rows, self.width)


@dataclass(frozen=True)
class Ragged:
    """A variable number of values per particle (a flaw list, bonds): offsets and values.

    The values of particle i are ``<name>[<name>_start[i]:<name>_start[i+1]]`` (0-based
    offsets, ``<name>_start`` has n + 1 entries).  Restarts keep both arrays.
    """

    name: str
    dtype: str = "f8"
    dimension: str = "dimensionless"
    description: str = ""
    output_count: str | None = None   # VTK name of the per-particle count, or None

    @property
    def start(self) -> str:
        return f"{self.name}_start"


@dataclass(frozen=True)
class Control:
    """A run setting the core reads (from the deck, or given directly in tests).

    Parameters
    ----------
    name : str
        Python keyword of :class:`sphinxpy.core.Controls` and Fortran component ``ctl%<name>``.
    kind : str
        ``"real"``, ``"int"``, ``"bool"`` or ``"choice"`` (a string mapped to ``codes``).
    default : object
        Value when neither the deck nor the caller gives one.
    doc : str
        One line.
    codes : dict
        For a choice: value -> integer code (the Fortran constants ``<name>_<value>``).
    width : int
        Number of reals (a real control may be a short vector, e.g. a box).
    from_deck : callable or None
        ``(deck) -> value``; None: the default (or a derived value, see ``derive``).
    derive : callable or None
        ``(values) -> value`` from the other controls (e.g. a flag from a mode); then
        the control is never given directly.
    """

    name: str
    kind: str
    default: object = None
    doc: str = ""
    codes: dict = field(default_factory=dict)
    width: int = 1
    from_deck: Callable | None = None
    derive: Callable | None = None

    def __post_init__(self):
        assert self.kind in ("real", "int", "bool", "choice")

    @property
    def slots(self) -> str:
        """Which control array the core receives the value in: ``"real"`` or ``"int"``."""
        return "real" if self.kind == "real" else "int"

    def encode(self, value) -> list:
        """The value as the numbers the core receives."""
        if self.kind == "choice":
            return [self.codes[value]]
        if self.kind == "real":
            return [float(v) for v in np.broadcast_to(np.asarray(value, float), (self.width,))]
        return [int(value)]


@dataclass(frozen=True)
class Model:
    """One per-material law of a family, e.g. the Mie-Grueneisen EOS.

    Parameters
    ----------
    name : str
        Deck choice (``eos = gruneisen``).
    code : int
        Integer code the core dispatches on (Fortran ``code_<family>_<name>``).
    slots : tuple of str
        The material keywords whose values fill the table row, in slot order.
    prefix : str
        Prefix of the Fortran slot constants (``grun`` -> ``grun_rho0``).
    thermal : bool
        The law needs a temperature T = t_room + e/c_v (slots ``cv``, ``t_room``).
    """

    name: str
    code: int
    slots: tuple = ()
    prefix: str = ""
    thermal: bool = False

    def slot_constant(self, keyword: str) -> str:
        """Fortran name of a slot: the prefix and the keyword (without a repeated prefix)."""
        stem = keyword[len(self.prefix) + 1:] if keyword.startswith(self.prefix + "_") else keyword
        return f"{self.prefix}_{stem}"

    @property
    def code_name(self) -> str:
        return self.name.replace("-", "_")


@dataclass(frozen=True)
class Family:
    """Per-material models chosen by one ``material`` keyword (``eos``, ``strength``, ...).

    The core receives ``<name>_id (nmat,)`` codes and, when some model has slots,
    ``<name>_par (nmat, nslot)`` constants in internal units.

    Parameters
    ----------
    name : str
        Family name: the material keyword and the table name.
    models : tuple of Model
    choose : callable or None
        ``(deck, statement) -> model name`` when the choice is not simply the statement's
        keyword (e.g. a material's method defaults to the deck's).
    """

    name: str
    models: tuple
    choose: Callable | None = None

    @property
    def by_name(self) -> dict:
        return {m.name: m for m in self.models}

    @property
    def nslot(self) -> int:
        return max((len(m.slots) for m in self.models), default=0)

    def model_of(self, deck, statement) -> Model:
        """The model a material statement selects."""
        name = self.choose(deck, statement) if self.choose else statement[self.name]
        return self.by_name[name]


@dataclass(frozen=True)
class Package:
    """A physics package: what it declares, and when a run needs it.

    Parameters
    ----------
    name : str
        Registry key (deck ``package`` column, restart attribute, Fortran ``has_<name>``).
    doc : str
        One line.
    sections : tuple of Section
        The deck sections it owns.
    material_keywords : tuple of Param
        The keywords it adds to the ``material`` section.
    material_increasing : tuple of (str, str)
        Pairs of its material keywords where the second must exceed the first.
    families : tuple of Family
        Its per-material model families.
    fields : tuple of Field or Ragged
        Its per-particle arrays.
    controls : tuple of Control
        Its run settings.
    votes : tuple of str
        Names of its time-step limits (e.g. ``"courant"``); the core says which limited.
    optional : bool
        An optional package allocates its fields only when a run needs it.
    active : callable or None
        ``(deck, materials) -> bool`` for an optional package (None: always).
    outputs : callable or None
        ``(state, materials) -> {name: array}``: derived VTK fields.
    output_dimensions : tuple of (str, str)
        (output name, key of :data:`sphinxpy.units.DIMENSIONS`) of each derived output:
        the units written beside it.
    extra_energy : callable or None
        ``(state, controls) -> float``: energy outside the particles' kinetic and
        internal energy (e.g. the gravitational potential), booked in history.csv.
    scratch_bytes : callable or None
        ``(ndim, controls) -> bytes per particle`` the core allocates for the package
        during a step (for the memory estimate).
    check : callable or None
        ``(deck) -> None``: raises :class:`~sphinxpy.deck.DeckError` for a deck that is
        valid keyword by keyword but inconsistent for the package.
    initialise : callable or None
        ``(state, deck, materials) -> None``: fills the package's fields once, when the
        initial state is set up (e.g. flaws drawn from the deck's seed and the particle ids).
    """

    name: str
    doc: str
    sections: tuple = ()
    material_keywords: tuple = ()
    material_increasing: tuple = ()
    families: tuple = ()
    fields: tuple = ()
    controls: tuple = ()
    votes: tuple = ()
    optional: bool = False
    active: Callable | None = None
    outputs: Callable | None = None
    output_dimensions: tuple = ()
    extra_energy: Callable | None = None
    scratch_bytes: Callable | None = None
    check: Callable | None = None
    initialise: Callable | None = None


class Layout:
    """What a set of packages declares, in canonical order.

    Parameters
    ----------
    packages : sequence of Package
        Every package known to the code (the registry's order is the canonical one).
    active : iterable of str or None
        Names of the optional packages a run uses; None: all of them (as the generated
        binding sees it).
    """

    def __init__(self, packages, active=None):
        self.packages = tuple(packages)
        names = {p.name for p in self.packages if p.optional}
        self.active = frozenset(names if active is None else active)
        unknown = self.active - names
        if unknown:
            raise KeyError(f"unknown optional package(s) {sorted(unknown)}; known: {sorted(names)}")

    def is_active(self, package: Package) -> bool:
        return not package.optional or package.name in self.active

    def fields(self, include_inactive: bool = True) -> list:
        """(package, Field or Ragged) of every declared field, in order."""
        return [(p, f) for p in self.packages for f in p.fields
                if include_inactive or self.is_active(p)]

    def field(self, name: str):
        """The declaration of field ``name``."""
        for _, f in self.fields():
            if f.name == name:
                return f
        raise KeyError(f"no field {name!r}")

    def controls(self) -> list:
        """Every Control, in order."""
        return [c for p in self.packages for c in p.controls]

    def families(self) -> list:
        """(package, Family) of every family, in order."""
        return [(p, fam) for p in self.packages for fam in p.families]

    def family(self, name: str) -> Family:
        return next(fam for _, fam in self.families() if fam.name == name)

    def votes(self) -> list:
        """Every time-step vote name, in order (the core's limiter codes are 1, 2, ...)."""
        return [v for p in self.packages for v in p.votes]

    def optional_packages(self) -> list:
        return [p for p in self.packages if p.optional]
