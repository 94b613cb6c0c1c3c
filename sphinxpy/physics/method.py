"""Discretisation methods: standard SPH (eqs. 8, 10), the stress-difference method (eq. 32
with Randles & Libersky's renormalised gradients) and moving least squares (eqs. 24-31, in
the conservative form of Dilts 1999), for the whole deck or per material (sph or mls).

The ``mls`` package is the optional part of MLS: its per-particle output (the basis order
each particle got after the fallback) and its scratch, present only when some material's
stress acts through MLS.
"""

from sphinxpy.keywords import Param, Range, Section
from sphinxpy.errors import DeckError
from sphinxpy.physics.registry import Control, Family, Field, Model, Package

METHODS = ("sph", "stress-difference", "mls")

METHOD = Section(
    "method", "Discretisation method.",
    positional=Param("name", "choice",
                     "Standard SPH (eqs. 8, 10); the stress-difference method (1D only; eq. 32 with "
                     "Randles-Libersky renormalised gradients); or moving least squares (MLS, "
                     "eqs. 24-31, in the conservative form of Dilts 1999).", default="sph",
                     choices=METHODS),
    params=(
        Param("order", "int", "Order of the MLS basis: 1 linear (eq. 29), 2 quadratic. A "
              "particle with too few or too flat a set of neighbours for it falls back to "
              "the next lower order (down to 0, Shepard, eq. 30).", default=1,
              range=Range(1, 2), applies={"name": ("mls",)}),
    ))

MATERIAL_METHOD = Param(
    "method", "choice", "Discretisation of this material's stress, when the deck's method is "
    "sph or mls: sph (eq. 8) or mls (eqs. 24-31, the basis order of the `method` section). "
    "Each particle's stress acts through its own material's method, which keeps momentum and "
    "energy conserved.", choices=("sph", "mls"), default_doc="the deck's method",
    example="mls")


def _material_method(deck, statement):
    """A material's method: its own keyword, else the deck's."""
    return statement["method"] or deck.section("method").label


def _check(deck):
    """Per-material methods mix only with sph and mls, not with the stress-difference method;
    the stress-difference method runs in 1D only.

    In 2D and 3D its free-surface term does work that no internal energy balances: a free
    elastic box (tests/physics/test_stress_difference.py) gains x6.7 in total energy over
    2 ms and breaks down at 3.3 ms, x1.096 with conservative smoothing, against 5e-6 for
    standard SPH and MLS.
    """
    method = deck.section("method")
    if method.label != "stress-difference":
        return
    if deck.ndim > 1:
        raise DeckError(f"method: stress-difference is for 1D decks only: in {deck.ndim}D it "
                        "gains energy at free surfaces (x6.7 over 2 ms on a free elastic box)",
                        method.file, method.line, "stress-difference",
                        "use `method mls` (stable in tension, conservative) or `method sph` "
                        "with `artificial_stress epsilon = 0.3`")
    for st in deck.materials.values():
        if st["method"] is not None:
            raise DeckError(f"material {st.label}: method = {st['method']} cannot be mixed "
                            "with the stress-difference method", st.file, st.line, "method",
                            "give the deck `method sph` or `method mls`, or drop the "
                            "material's method")


def uses_mls(deck) -> bool:
    """Whether some material's stress acts through MLS."""
    return any(_material_method(deck, st) == "mls" for st in deck.materials.values())


PACKAGE = Package(
    "method", "The discretisation: standard SPH, stress difference or MLS, per deck or material.",
    sections=(METHOD,),
    material_keywords=(MATERIAL_METHOD,),
    families=(Family("method", tuple(Model(name, code) for code, name in enumerate(METHODS)),
                     choose=_material_method),),
    controls=(
        Control("method", "choice", "sph", "the deck's method",
                codes={name: code for code, name in enumerate(METHODS)},
                from_deck=lambda d: d.section("method").label),
        Control("mls_order", "int", 1, "MLS basis order: 1 linear, 2 quadratic",
                from_deck=lambda d: d.section("method")["order"] or 1),
    ),
    check=_check,
)


def _basis(ndim, order):
    """Number of MLS basis functions (eqs. 26-29)."""
    return {1: 1 + ndim, 2: 1 + ndim + ndim * (ndim + 1) // 2}[order]


MLS = Package(
    "mls", "Moving least squares: the basis order each particle got, and its coefficients.",
    fields=(Field("mls_order", 1, "i4", description="MLS basis order the particle got (2, 1; "
                  "0 = the Shepard fallback; -1 = its material uses SPH)", role="derived",
                  output="mls_order"),),
    optional=True,
    active=lambda deck, materials: uses_mls(deck),
    # gamma_i and its gradient (4 x basis size) and a flag, per particle and step
    scratch_bytes=lambda ndim, controls: 8 * 4 * _basis(ndim, controls.mls_order) + 8,
)

__all__ = ["PACKAGE", "MLS", "METHOD", "METHODS", "uses_mls"]
