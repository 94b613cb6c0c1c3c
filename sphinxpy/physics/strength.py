"""Strength: the deviatoric stress S with the Jaumann rate (eq. 12), its von Mises radial
return (eqs. 15-17) and the plastic strain, for the per-material strength models
(fortran/strength/):

* ``epp``: elastic-perfectly plastic (the paper's model; Libersky & Petschek 1990);
* ``johnson-cook``: Johnson & Cook 1983, with the temperature T = t_room + e/c_v;
* ``steinberg-guinan``: Steinberg, Cochran & Guinan 1980;
* ``bodner-partom``: Bodner & Partom 1975 viscoplasticity (hardening by plastic work).

An optional package: its fields exist only when some material has strength.
"""

import numpy as np

from sphinxpy.keywords import NON_NEGATIVE, POSITIVE, Param
from sphinxpy.errors import DeckError
from sphinxpy.physics.registry import Family, Field, Model, Package
from sphinxpy.tensors import principal_values, total_stress, von_mises

_CONST_SHEAR = {"strength": ("epp", "johnson-cook", "bodner-partom")}
_JC = {"strength": ("johnson-cook",)}
_SG = {"strength": ("steinberg-guinan",)}
_THERMAL = {"strength": ("johnson-cook", "steinberg-guinan")}
_BP = {"strength": ("bodner-partom",)}
THERMAL_SLOTS = ("cv", "t_room")


def _constant(name, doc, applies, dimension="dimensionless", range=POSITIVE, **kw):
    """A required strength constant of the ``material`` section."""
    return Param(name, "real", doc, dimension=dimension, range=range, required=True,
                 applies=applies, **kw)


MATERIAL_KEYWORDS = (
    Param("strength", "choice", "Strength model: none (fluid), epp (elastic-perfectly-plastic, "
          "paper eqs. 12-17), johnson-cook (Johnson & Cook 1983), steinberg-guinan (Steinberg, "
          "Cochran & Guinan 1980) or bodner-partom (viscoplastic, Bodner & Partom 1975).",
          default="none", choices=("none", "epp", "johnson-cook", "steinberg-guinan",
                                   "bodner-partom"), example="epp"),
    _constant("shear", "Shear modulus mu of Hooke's law (eq. 12), constant.", _CONST_SHEAR,
              dimension="pressure", example="265 kbar"),
    _constant("yield", "Von Mises yield stress Y0 (eq. 15).", {"strength": ("epp",)},
              dimension="pressure", example="2.75 kbar"),
    _constant("cv", "Specific heat c_v of the temperature T = t_room + e/c_v.", _THERMAL,
              dimension="specific_heat", example="385 J/kg/K"),
    Param("t_room", "real", "Room temperature: T at e = 0, and the reference temperature of "
          "Johnson-Cook.", default=300.0, dimension="temperature", range=POSITIVE,
          applies=_THERMAL),
    _constant("jc_a", "Johnson-Cook A: yield stress at zero plastic strain.", _JC,
              dimension="pressure", example="90 MPa"),
    _constant("jc_b", "Johnson-Cook B: strain-hardening modulus.", _JC, dimension="pressure",
              range=NON_NEGATIVE, example="292 MPa"),
    _constant("jc_n", "Johnson-Cook n: strain-hardening exponent.", _JC, example="0.31"),
    _constant("jc_c", "Johnson-Cook C: strain-rate coefficient of 1 + C ln(eps_dot_p/jc_rate0).",
              _JC, range=NON_NEGATIVE, example="0.025"),
    _constant("jc_m", "Johnson-Cook m: thermal-softening exponent of 1 - T*^m.", _JC,
              example="1.09"),
    _constant("t_melt", "Melt temperature of T* = (T - t_room)/(t_melt - t_room) (> t_room).",
              _JC, dimension="temperature", example="1356 K"),
    Param("jc_rate0", "real", "Johnson-Cook reference strain rate eps_dot0.", default=1.0e-6,
          dimension="rate", range=POSITIVE, applies=_JC),
    _constant("sg_g0", "Steinberg-Guinan G0: shear modulus at 300 K, P = 0.", _SG,
              dimension="pressure", example="47.7 GPa"),
    _constant("sg_y0", "Steinberg-Guinan Y0: yield stress at 300 K, P = 0, eps_p = 0.", _SG,
              dimension="pressure", example="0.12 GPa"),
    _constant("sg_ymax", "Steinberg-Guinan Y_max: cap of the work-hardened yield stress.", _SG,
              dimension="pressure", example="0.64 GPa"),
    _constant("sg_beta", "Steinberg-Guinan beta of [1 + beta (eps_i + eps_p)]^n.", _SG,
              range=NON_NEGATIVE, example="36"),
    _constant("sg_n", "Steinberg-Guinan work-hardening exponent n.", _SG, range=NON_NEGATIVE,
              example="0.45"),
    Param("sg_eps_i", "real", "Steinberg-Guinan initial plastic strain eps_i.", default=0.0,
          range=NON_NEGATIVE, applies=_SG),
    _constant("sg_gp", "Steinberg-Guinan G'_P/G0: pressure derivative of the shear modulus "
              "over G0.", _SG, dimension="inverse_pressure", range=NON_NEGATIVE,
              example="2.83 1/Mbar"),
    _constant("sg_yp", "Steinberg-Guinan Y'_P/Y0 (SCG 1980 take it equal to G'_P/G0).", _SG,
              dimension="inverse_pressure", range=NON_NEGATIVE, example="2.83 1/Mbar"),
    _constant("sg_gt", "Steinberg-Guinan G'_T/G0: temperature derivative of the shear modulus "
              "over G0 (negative for metals).", _SG, dimension="inverse_temperature",
              range=None, example="-3.77e-4 1/K"),
    _constant("sg_tm0", "Steinberg-Guinan melt temperature T_m0 at rho0.", _SG,
              dimension="temperature", example="1790 K"),
    _constant("sg_a", "Steinberg-Guinan a of the melt law T_m = T_m0 exp(2a(1 - 1/eta)) "
              "eta^(2(gamma0 - a - 1/3)).", _SG, range=NON_NEGATIVE, example="1.5"),
    _constant("sg_gamma0", "Steinberg-Guinan gamma0 of the melt law.", _SG, range=NON_NEGATIVE,
              example="2.02"),
    _constant("bp_d0", "Bodner-Partom D0: limiting plastic strain rate of D_2^p = D0^2 "
              "exp(-((n+1)/n) (Z^2/(3 J2))^n).", _BP, dimension="rate", example="1e8 1/s"),
    _constant("bp_z0", "Bodner-Partom Z0: initial hardness.", _BP, dimension="pressure",
              example="1.15 GPa"),
    _constant("bp_z1", "Bodner-Partom Z1: saturated hardness of Z = Z1 - (Z1 - Z0) "
              "exp(-m W_p/Z0).", _BP, dimension="pressure", example="1.4 GPa"),
    _constant("bp_n", "Bodner-Partom n: rate-sensitivity exponent (large n: nearly "
              "rate-independent).", _BP, example="1.0"),
    _constant("bp_m", "Bodner-Partom m: hardening rate of Z with the plastic work W_p per unit "
              "volume (0: no hardening).", _BP, range=NON_NEGATIVE, example="100"),
)

FAMILY = Family("strength", (
    Model("none", 0),
    Model("epp", 1, ("shear", "yield"), prefix="epp"),
    Model("johnson-cook", 2, ("shear", "jc_a", "jc_b", "jc_n", "jc_c", "jc_m", "t_melt",
                              "jc_rate0") + THERMAL_SLOTS, prefix="jc", thermal=True),
    Model("steinberg-guinan", 3, ("sg_g0", "sg_y0", "sg_ymax", "sg_beta", "sg_n", "sg_eps_i",
                                  "sg_gp", "sg_yp", "sg_gt", "sg_tm0", "sg_a", "sg_gamma0",
                                  "rho0") + THERMAL_SLOTS, prefix="sg", thermal=True),
    Model("bodner-partom", 4, ("shear", "bp_d0", "bp_z0", "bp_z1", "bp_n", "bp_m"),
          prefix="bp"),
))


def has_strength(deck) -> bool:
    """Whether some material of the deck has a strength model."""
    return any(st["strength"] != "none" for st in deck.materials.values())


def temperature(materials, mat: np.ndarray, e: np.ndarray) -> np.ndarray:
    """T = t_room + e/c_v [K] of particles of thermal models (NaN elsewhere).

    Parameters
    ----------
    materials : sphinxpy.materials.MaterialTable
    mat : ndarray of int
        Material index of each particle.
    e : ndarray
        Specific internal energy [cm^2/us^2].
    """
    cv, t_room = materials.constant("strength", "cv"), materials.constant("strength", "t_room")
    thermal = np.array([FAMILY.by_name[m].thermal for m in materials.models("strength")])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(thermal[mat], t_room[mat] + e / cv[mat], np.nan)


def _outputs(state, materials):
    """Derived VTK fields: the von Mises stress sqrt(3 J), the total stress
    sigma = -p I + S with its principal values (largest first), the temperature of the
    thermal models (NaN for other materials)."""
    sigma = total_stress(state.p, state.s)
    fields = {"von_mises": von_mises(state.s), "stress": sigma,
              "principal_stress": principal_values(sigma)}
    if any(FAMILY.by_name[m].thermal for m in materials.models("strength")):
        fields["temperature"] = temperature(materials, state.mat, state.e)
    return fields


#: Per model, the (yield stress, shear modulus) keywords compared by :func:`_check`.
_YIELD_AND_SHEAR = {"epp": ("yield", "shear"), "johnson-cook": ("jc_a", "shear"),
                    "steinberg-guinan": ("sg_y0", "sg_g0")}


def _check(deck):
    """A strength model's constants that the material's EOS must define (rho0 of SG), a
    Johnson-Cook melt temperature above room temperature, and a warning for a yield stress
    above the shear modulus."""
    import warnings

    from sphinxpy.errors import SetupWarning
    from sphinxpy.physics.eos import FAMILY as EOS
    for label, st in deck.materials.items():
        model = FAMILY.by_name[st["strength"]]
        needs = [key for key in model.slots
                 if key not in EOS.by_name[st["eos"]].slots and st.values.get(key) is None]
        if needs:
            raise DeckError(f"material {label}: strength = {st['strength']} needs "
                            f"{', '.join(needs)}, which eos = {st['eos']} does not define",
                            st.file, st.line, "strength",
                            "use eos = gruneisen or tillotson (they give rho0)")
        if model.name == "johnson-cook" and not st["t_melt"] > st["t_room"]:
            raise DeckError(f"material {label}: t_melt = {st['t_melt']:g} K must exceed "
                            f"t_room = {st['t_room']:g} K (Johnson-Cook's T* = (T - t_room)"
                            "/(t_melt - t_room))", *st.site_of("t_melt"), "t_melt",
                            "give the melt temperature in K (e.g. t_melt = 1356 K)")
        yield_key, shear_key = _YIELD_AND_SHEAR.get(model.name, (None, None))
        if yield_key and st[yield_key] > st[shear_key]:
            warnings.warn(f"material {label}: {yield_key} = {100 * st[yield_key]:.4g} GPa "
                          f"exceeds the shear modulus {shear_key} = {100 * st[shear_key]:.4g} "
                          f"GPa, so it yields only at shear strains above "
                          f"{st[yield_key] / st[shear_key]:.2g} (metals yield near 1e-3); "
                          "check the units of both", SetupWarning, stacklevel=2)


PACKAGE = Package(
    "strength", "Deviatoric stress (eq. 12), von Mises return (eqs. 15-17), plastic strain.",
    material_keywords=MATERIAL_KEYWORDS,
    families=(FAMILY,),
    fields=(
        Field("s", 6, dimension="pressure", description="deviatoric stress S (Voigt "
              "xx,yy,zz,xy,yz,xz)", output="deviatoric_stress", transform="voigt",
              check="finite"),
        Field("dsdt", 6, dimension="pressure_rate", description="deviatoric stress rate dS/dt "
              "(eq. 12, Voigt); integrated by the strength package's half kicks with the "
              "plastic correction", transform="voigt", rate_of="s", integrated_if="package",
              check="finite"),
        Field("eps_p", dimension="dimensionless", description="equivalent plastic strain (sum "
              "of (sqrt(3J) - Y)/(3 mu) of the radial returns)", output="plastic_strain",
              check="finite"),
        Field("epsdot_p", dimension="rate", description="equivalent plastic strain rate of the "
              "last step"),
        Field("w_p", dimension="pressure", description="plastic work per unit volume (sum of "
              "(q_trial^2 - q^2)/(6 mu) of the plastic corrections; the hardening of "
              "Bodner-Partom)", check="finite"),
    ),
    optional=True,
    active=lambda deck, materials: has_strength(deck),
    outputs=_outputs,
    output_dimensions=(("von_mises", "pressure"), ("stress", "pressure"),
                       ("principal_stress", "pressure"), ("temperature", "temperature")),
    check=_check,
    scratch_bytes=lambda ndim, controls: 8 * (9 + 6 + 2),   # velocity gradient, half kicks
)

__all__ = ["PACKAGE", "FAMILY", "has_strength", "temperature"]
