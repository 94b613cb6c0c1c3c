"""Damage and fracture: the paper's statistical fracture model (SPHSF, eqs. 18-21) and the
models it is compared with, per material, and bond breaking (fortran/damage/).

Per material (``damage = ...``):

* ``sphsf``: the paper's model (Wingate et al. 1997, "The Fracture Model"): a Poisson number
  of flaws per particle with Weibull stress thresholds (eqs. 18-20), the ``keep`` weakest
  kept; a flaw activates when the maximum principal stress exceeds its threshold; eq. 21,
  d(D^(1/3))/dt = n C_g/R_s with C_g = 0.4 c and R_s the particle size; the yield stress
  falls linearly with D; a fully damaged particle drops out of a pair's sums while the pair's
  pressure sum is negative;
* ``benz-asphaug``: Benz & Asphaug (1995, Comput. Phys. Commun. 87, 253): activation strains
  at uniform steps of the Weibull count on random particles until each has one; (1 - D) on the
  deviatoric stress and on tensile pressure; fully damaged particles excluded from the sums;
* ``grady-kipp``: tensile damage as Spheral (GradyKippTensorDamage with Benz-Asphaug flaws,
  the active fraction as the rate multiplier, R_s the kernel support radius) and miluphcuda
  implement it, damaged particles kept in the sums;
* ``cagnoux-glenn``: threshold damage (Cagnoux 1985, Glenn et al. 1990, the paper's Mock-Holt
  spall model): one flaw per particle at the threshold stress varied at random by
  +-``spall_scatter`` (10 %), damage grown by eq. 21 with one flaw;
* ``min-pressure``: a tensile cut-off: a particle whose pressure falls below -p_min fails
  (D = 1) and carries no tension or deviatoric stress afterwards;
* ``bonds``: the paper's new direction: a bond between two particles breaks when they are in
  tension and their maximum principal stress exceeds ``bond_stress``; particles keep their
  properties and stop interacting across a broken bond.

The choices the literature makes differently are options of the ``damage`` section, ``auto``
taking each model's published one (the paper's for SPHSF).  Flaws and bonds are set up from
the deck's seed and the particle ids (:mod:`sphinxpy.physics.damage_setup`), so they are the
same for any thread count; they, the damage and the broken bonds are kept by restarts.
docs/fracture.md gives the formulation.
"""

from __future__ import annotations

import numpy as np

from sphinxpy.errors import DeckError
from sphinxpy.keywords import NON_NEGATIVE, POSITIVE, Param, Range, Section
from sphinxpy.physics.registry import Control, Family, Field, Model, Package, Ragged

MODELS = ("none", "sphsf", "benz-asphaug", "grady-kipp", "cagnoux-glenn", "min-pressure",
          "bonds")
#: The choices a run may make differently from the model as published.
OPTIONS = ("coupling", "separation", "activation", "multiplier", "length")
#: Each model's published choice of every option (None: the option does not apply to it).
PUBLISHED = {
    "sphsf": ("yield", "pressure-sum", "stress", "count", "volume"),
    "benz-asphaug": ("deviator", "exclude", "strain", "count", "volume"),
    "grady-kipp": ("deviator", "none", "strain", "fraction", "support"),
    "cagnoux-glenn": ("yield", "pressure-sum", "stress", None, "volume"),
    "min-pressure": ("deviator", "pressure-sum", None, None, None),
}
#: Models whose thresholds are strains as published (converted when activation = stress).
STRAIN_FLAWS = ("benz-asphaug", "grady-kipp")
#: Models with a flaw list.
FLAW_MODELS = ("sphsf", "benz-asphaug", "grady-kipp", "cagnoux-glenn")
CODES = {
    "coupling": {"yield": 1, "yield-shear": 2, "deviator": 3, "randles": 4},
    "separation": {"none": 0, "pressure-sum": 1, "exclude": 2, "h-reduction": 3},
    "activation": {"stress": 1, "strain": 2},
    "multiplier": {"count": 1, "fraction": 2},
    "length": {"volume": 1, "h": 2, "support": 3},
}

DAMAGE = Section(
    "damage", "Fracture options of the materials' damage models (material keyword damage): "
    "the seed of the flaws and the choices the literature makes differently; auto is each "
    "model's published choice (the paper's for sphsf).", frozen=True, params=(
        Param("seed", "int", "Seed of the flaw draws: a flaw is a function of the seed and the "
              "particle id, the same for any thread count.", default=1, range=Range(lo=0)),
        Param("keep", "int", "Weakest flaws kept per particle (the paper keeps ten).",
              default=10, range=Range(1, 1000)),
        Param("coupling", "choice", "How damage acts on the stress: yield (the paper: the "
              "yield stress falls linearly to zero with D), yield-shear (the shear modulus "
              "too), deviator (Benz-Asphaug: (1 - D) on the deviatoric stress and on tensile "
              "pressure), randles (Randles et al. 1995: 1 - D^2 on tensile pressure and on the "
              "yield stress in tension).", default="auto",
              choices=("auto",) + tuple(CODES["coupling"])),
        Param("separation", "choice", "How a fully damaged particle leaves its neighbours' "
              "sums: pressure-sum (the paper: only while the pair's pressure sum is "
              "negative), exclude (Benz-Asphaug: always), h-reduction (Randles et al. 1995: "
              "h of damaged particles falls with D, never below 0.8 h), none.",
              default="auto", choices=("auto",) + tuple(CODES["separation"])),
        Param("activation", "choice", "What activates a flaw: stress (the paper: the maximum "
              "principal stress exceeds its threshold) or strain (Benz-Asphaug: the maximum "
              "principal stress over the Young's modulus exceeds it).", default="auto",
              choices=("auto",) + tuple(CODES["activation"])),
        Param("multiplier", "choice", "Rate multiplier n of eq. 21: count (the paper: the "
              "number of active flaws) or fraction (Spheral: active over stored flaws).",
              default="auto", choices=("auto",) + tuple(CODES["multiplier"])),
        Param("length", "choice", "R_s of eq. 21: volume (the paper: the particle size "
              "(m/rho)^(1/d)), h, or support (the kernel support radius 2 h).",
              default="auto", choices=("auto",) + tuple(CODES["length"])),
        Param("crack_speed", "real", "Crack growth speed C_g over the sound speed (eq. 21: 0.4).",
              default=0.4, range=POSITIVE),
        Param("max_change", "real", "Largest change of D^(1/3) in one time step (a time-step "
              "vote; miluphcuda's 0.15).", default=0.15, range=Range(0.0, 1.0, lo_open=True)),
        Param("thickness", "real", "2d: depth of the model out of its plane; a particle's flaw "
              "volume is its area times it.", default=1.0, dimension="length", range=POSITIVE),
        Param("cross_section", "real", "1d: cross-section of the model; a particle's flaw "
              "volume is its length times it.", default=1.0, dimension="area", range=POSITIVE),
        Param("bond_criterion", "choice", "When a bond in tension breaks: principal (the paper: "
              "the maximum principal stress of the pair exceeds bond_stress) or normal (the "
              "pair's stress along the bond does).", default="principal",
              choices=("principal", "normal")),
    ))


def _constant(name, doc, models, dimension="dimensionless", range=POSITIVE, **kw):
    """A required damage constant of the ``material`` section."""
    return Param(name, "real", doc, dimension=dimension, range=range, required=True,
                 applies={"damage": models}, **kw)


MATERIAL_KEYWORDS = (
    Param("damage", "choice", "Damage model: none, sphsf (the paper's statistical fracture, "
          "eqs. 18-21), benz-asphaug (1995), grady-kipp (as Spheral and miluphcuda), "
          "cagnoux-glenn (threshold, +-10 %), min-pressure (tensile cut-off) or bonds (bond "
          "breaking).", default="none", choices=MODELS, example="sphsf"),
    _constant("weibull_m", "Weibull modulus m (eq. 20; Benz-Asphaug's k eps^m).",
              ("sphsf", "benz-asphaug", "grady-kipp"), example="6"),
    _constant("sigma_u", "SPHSF threshold stress sigma_u below which no flaw activates (eq. 20).",
              ("sphsf",), dimension="pressure", range=NON_NEGATIVE, example="1 kbar"),
    _constant("sigma_0", "SPHSF width sigma_0 of the threshold range (eq. 20): every flaw lies "
              "in [sigma_u, sigma_u + sigma_0].", ("sphsf",), dimension="pressure",
              example="10 kbar"),
    _constant("flaw_volume", "SPHSF mean volume per flaw V0 (eq. 19).", ("sphsf",),
              dimension="volume", example="1e-4 cm^3"),
    _constant("weibull_k", "Benz-Asphaug Weibull constant k: flaws per unit volume with "
              "activation strain below eps are k eps^m.", ("benz-asphaug", "grady-kipp"),
              dimension="inverse_volume", example="4e29 1/cm^3"),
    _constant("spall_stress", "Cagnoux-Glenn threshold of the maximum principal stress.",
              ("cagnoux-glenn",), dimension="pressure", example="20 kbar"),
    Param("spall_scatter", "real", "Cagnoux-Glenn random variation of the threshold: uniform "
          "in +-spall_scatter of spall_stress.", default=0.1, range=Range(0.0, 1.0, hi_open=True),
          applies={"damage": ("cagnoux-glenn",)}),
    _constant("p_min", "Minimum-pressure tensile cut-off: the material fails when its pressure "
              "falls below -p_min.", ("min-pressure",), dimension="pressure", example="20 kbar"),
    _constant("bond_stress", "Bond breaking: the maximum principal stress at which a bond in "
              "tension breaks.", ("bonds",), dimension="pressure", example="20 kbar"),
)

FAMILY = Family("damage", (
    Model("none", 0),
    Model("sphsf", 1, ("weibull_m", "sigma_u", "sigma_0", "flaw_volume"), prefix="sf"),
    Model("benz-asphaug", 2, ("weibull_k", "weibull_m"), prefix="ba"),
    Model("grady-kipp", 3, ("weibull_k", "weibull_m"), prefix="gk"),
    Model("cagnoux-glenn", 4, ("spall_stress", "spall_scatter"), prefix="cg"),
    Model("min-pressure", 5, ("p_min",), prefix="mp"),
    Model("bonds", 6, ("bond_stress",), prefix="bond"),
))


def has_damage(deck) -> bool:
    """Whether some material of the deck has a damage model."""
    return any(st["damage"] != "none" for st in deck.materials.values())


def resolved(deck, option: str) -> str:
    """The deck's choice of ``option`` (one of :data:`OPTIONS`), ``auto`` resolved.

    ``auto`` is the published choice of the deck's damage models when they agree, the
    paper's (sphsf) when no model has one; models that disagree need an explicit choice.
    """
    section = deck.section("damage")
    if section[option] != "auto":
        return section[option]
    k = OPTIONS.index(option)
    published = {}
    for label, st in deck.materials.items():
        choice = PUBLISHED.get(st["damage"], (None,) * len(OPTIONS))[k]
        if choice is not None:
            published.setdefault(choice, []).append(f"{label} ({st['damage']})")
    if len(published) > 1:
        which = "; ".join(f"{choice} for {', '.join(m)}" for choice, m in published.items())
        raise DeckError(f"damage: {option} = auto differs between the materials' models "
                        f"({which})", section.file, section.line, option,
                        f"give {option} = one of {', '.join(CODES[option])} in the damage "
                        "section")
    return next(iter(published)) if published else PUBLISHED["sphsf"][k]


def _check(deck):
    """The options resolve; strain thresholds and strain loads need a Young's modulus."""
    if not has_damage(deck):
        return
    for option in OPTIONS:
        resolved(deck, option)
    strain = resolved(deck, "activation") == "strain"
    for label, st in deck.materials.items():
        model = st["damage"]
        if model in FLAW_MODELS and (strain or model in STRAIN_FLAWS) \
                and st["strength"] == "none":
            why = ("activation = strain compares the strain sigma_1/E" if strain else
                   f"{model} thresholds are strains, converted with E")
            raise DeckError(f"material {label}: damage = {model} needs a Young's modulus E "
                            f"({why}) and so a strength model", st.file, st.line, "damage",
                            "give the material a strength model (e.g. strength = epp)")


def _control(option):
    return Control(f"damage_{option}", "choice", PUBLISHED["sphsf"][OPTIONS.index(option)],
                   f"damage {option} (the deck's, auto resolved)", codes=CODES[option],
                   from_deck=lambda d: resolved(d, option) if has_damage(d)
                   else PUBLISHED["sphsf"][OPTIONS.index(option)])


def broken_bonds(state) -> np.ndarray:
    """Broken bonds of each particle (n,) int64 (the low bit of a bond entry)."""
    kept = np.diff(state.bonds_start)
    owner = np.repeat(np.arange(state.n), kept)
    return np.bincount(owner, weights=state.bonds & 1, minlength=state.n).astype(np.int64)


def broken_pairs(ids, bonds_start, bonds) -> np.ndarray:
    """Particle-id pairs (k, 2) of the broken bonds between particles (each once, the smaller
    id first; bonds to ghost images left out), as sphinxpy.analysis.fragments reads them.

    Parameters
    ----------
    ids : ndarray (n,) of int64
        Particle ids.
    bonds_start, bonds : ndarray of int64
        The ragged bond entries of the particles (field ``bonds``).
    """
    owner = np.repeat(np.asarray(ids, dtype=np.int64), np.diff(bonds_start))
    bonds = np.asarray(bonds, dtype=np.int64)
    key = bonds // 2
    partner, image = key // 8, key % 8
    pick = ((bonds & 1) == 1) & (image == 0) & (owner < partner)
    return np.column_stack((owner[pick], partner[pick]))


def _outputs(state, materials):
    fields = {"damage": state.dcbrt ** 3}
    if materials.uses("damage", "bonds"):
        fields["broken_bonds"] = broken_bonds(state)
    return fields


def _initialise(state, deck, materials):
    from sphinxpy.physics.damage_setup import initialise
    initialise(state, deck, materials)


PACKAGE = Package(
    "damage", "Damage and fracture (SPHSF eqs. 18-21, Benz-Asphaug, Grady-Kipp, Cagnoux-Glenn, "
    "minimum pressure) and bond breaking.",
    sections=(DAMAGE,),
    material_keywords=MATERIAL_KEYWORDS,
    families=(FAMILY,),
    fields=(
        Field("dcbrt", description="cube root of the damage, D^(1/3) (eq. 21)", check="finite"),
        Field("dcbrtdt", dimension="rate", description="rate of D^(1/3) (eq. 21); integrated by "
              "the damage package's half kicks, capped at (n_active/n_stored)^(1/3)",
              rate_of="dcbrt", integrated_if="package", check="finite"),
        Field("n_active", 1, "i4", description="flaws activated so far (the largest number "
              "below the load); min-pressure: 1 once failed", output="active_flaws"),
        Field("n_load", 1, "i4", description="flaws below the load of the last evaluation",
              role="derived"),
        Field("n_flaws", 1, "i4", description="flaws the particle has (the Poisson count; "
              "the stored ones are the weakest `keep`)", role="constant", output="flaws"),
        Field("sigma1", dimension="pressure", description="maximum principal stress of "
              "-P I + S, the load of the flaws", role="derived",
              output="max_principal_stress"),
        Ragged("flaws", description="activation thresholds, ascending, in the units of the "
               "load: stress [Mbar] (activation = stress) or strain (activation = strain)"),
        Ragged("bonds", dtype="i8", description="bonds: (8 partner id + image) * 2 + broken, "
               "ascending (image: the reflections of a ghost partner, one bit per axis)"),
    ),
    controls=tuple(_control(option) for option in OPTIONS) + (
        Control("crack_speed", "real", 0.4, "crack growth speed over the sound speed (eq. 21)",
                from_deck=lambda d: d.section("damage")["crack_speed"]),
        Control("damage_max_change", "real", 0.15, "largest change of D^(1/3) per step",
                from_deck=lambda d: d.section("damage")["max_change"]),
        Control("bond_criterion", "choice", "principal", "when a bond in tension breaks",
                codes={"principal": 1, "normal": 2},
                from_deck=lambda d: d.section("damage")["bond_criterion"]),
    ),
    votes=("damage",),
    optional=True,
    active=lambda deck, materials: has_damage(deck),
    outputs=_outputs,
    check=_check,
    initialise=_initialise,
    # effective deviator and h, the pair rule's damage and keys, half-step damage
    scratch_bytes=lambda ndim, controls: 8 * (6 + 1 + 2 + 1),
)

__all__ = ["PACKAGE", "FAMILY", "DAMAGE", "MODELS", "OPTIONS", "PUBLISHED", "CODES",
           "has_damage", "resolved", "broken_bonds", "broken_pairs"]
