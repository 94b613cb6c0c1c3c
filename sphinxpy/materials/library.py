"""Named material presets: density, EOS and strength constants with their sources.

A deck uses a preset with ``material al  preset = al6061t6`` and may override
any constant (``material al  preset = al6061t6  c0 = 0.53``): the deck reader
fills every keyword the user did not give from :meth:`Preset.deck_values`.

Every group of constants is a :class:`Sourced` record: the numbers in internal
units (cm-g-us: density g/cm^3, velocity cm/us, pressure and moduli Mbar,
specific energy cm^2/us^2, temperature K) and the publication they come from.
``verified`` tells whether the numbers were compared with a transcription of
that source when this file was written (``False``: quoted from memory of the
source, or derived/assumed as the source text says; to be checked).

References
----------
- D. J. Steinberg, *Equation of state and strength properties of selected
  materials*, LLNL UCRL-MA-106439, change 1 (1996).
- M. A. Meyers, *Dynamic behavior of materials*, Wiley (1994), table 4.1.
- R. Kinslow (ed.), *High-velocity impact phenomena*, Academic Press (1970),
  appendix tables of Hugoniot data (PMMA).
- G. R. Johnson and W. H. Cook, 7th Int. Symp. Ballistics, 541 (1983).
- J. H. Tillotson, General Atomic report GA-3216 (1962), as tabulated by
  H. J. Melosh, *Impact cratering: a geologic process*, Oxford (1989), table AII.3.
- T. J. Holmquist et al., J. de Physique IV C8, 853 (1995) (float glass); the
  float-glass card of D. S. Cronin et al., 4th European LS-DYNA Users
  Conference (2003), repeats its density and shear modulus.
- R. Hickling, J. Acoust. Soc. Am. 34, 1582 (1962) (elastic wave speeds).
- ASM Handbook vol. 2, *Properties and selection: nonferrous alloys* (1990):
  density and specific heats of 1100 and 6061 aluminium (checked against the
  handbook figures as reproduced in suppliers' data sheets, not the volume).
- M. L. Wingate et al., *Progress in smooth particle hydrodynamics* (1997):
  the oblique-impact shear modulus and yield strengths of 1100 and 6061-T6 Al.

Where a record says "as transcribed in", the numbers were compared with that
public transcription of the publication (a table re-typed in another code's
input files), not with the printed table; see each record.
"""

from __future__ import annotations

from dataclasses import dataclass

from sphinxpy.units import parse_unit

__all__ = ["Sourced", "Preset", "PRESETS", "preset"]

# Unit factors to internal units.
# The units of the sources' tables, as factors to internal units (sphinxpy.units, exact).
GPA = parse_unit("GPa").factor_to_internal        # -> Mbar
MPA = parse_unit("MPa").factor_to_internal        # -> Mbar
KBAR = parse_unit("kbar").factor_to_internal      # -> Mbar
KM_S = parse_unit("km/s").factor_to_internal      # -> cm/us
MJ_KG = parse_unit("MJ/kg").factor_to_internal    # -> cm^2/us^2
J_GK = parse_unit("J/g/K").factor_to_internal     # -> cm^2/us^2/K


@dataclass(frozen=True)
class Sourced:
    """Constants from one source, in internal units.

    Parameters
    ----------
    values : dict
        Name -> value (cm-g-us units; pressures and moduli in Mbar).
    source : str
        The publication (table, entry) the numbers come from, or how they
        were derived from it.
    verified : bool
        Whether the numbers were checked against a transcription of the source.
    """

    values: dict
    source: str
    verified: bool = True


@dataclass(frozen=True)
class Preset:
    """A named material: density, EOS constants and strength data.

    Parameters
    ----------
    name : str
        Preset name used in decks (``preset = NAME``).
    doc : str
        One-line description.
    density : Sourced
        ``rho0`` [g/cm^3], the reference density of both EOS.
    gruneisen : Sourced
        ``c0`` [cm/us], ``s``, ``gamma0``, ``gamma_a`` (Steinberg's b).
    elastic : Sourced
        ``shear`` and ``yield`` [Mbar] (elastic-perfectly plastic).
    tillotson : Sourced or None
        ``till_*`` constants (A, B in Mbar; E0, Eiv, Ecv in cm^2/us^2).
    johnson_cook : Sourced or None
        ``jc_a``, ``jc_b`` [Mbar], ``jc_n``, ``jc_c``, ``jc_m``, ``t_melt`` [K],
        ``jc_rate0`` [1/us] (the ``johnson-cook`` keywords).
    thermal : Sourced
        ``cv`` [cm^2/us^2/K]: the specific heat at room temperature of
        T = t_room + e/cv (the thermal strength models).  Handbooks give c_p;
        for solids c_p - c_v is a few per cent at room temperature, below the
        accuracy of T = t_room + e/cv itself, and c_p is used.
    strength : str
        The strength model the preset brings (``strength = none`` in the deck runs it as
        a fluid): ``johnson-cook`` where the preset has Johnson & Cook's constants,
        ``epp`` (elastic-perfectly plastic with ``shear`` and ``yield``) otherwise.
    steinberg_guinan : Sourced or None
        ``sg_g0``, ``sg_y0``, ``sg_ymax`` [Mbar], ``sg_beta``, ``sg_n``, ``sg_gp`` =
        G'_P/G0 and ``sg_yp`` = Y'_P/Y0 [1/Mbar] (equal, as SCG 1980 assume), ``sg_gt``
        = G'_T/G0 [1/K] (negative: Steinberg's tables list -G'_T/G0 = B > 0),
        ``sg_tm0`` [K], ``sg_gamma0``, ``sg_a`` (the ``steinberg-guinan`` keywords).
    """

    name: str
    doc: str
    density: Sourced
    gruneisen: Sourced
    elastic: Sourced
    thermal: Sourced
    tillotson: Sourced = None
    johnson_cook: Sourced = None
    steinberg_guinan: Sourced = None
    eos: str = "gruneisen"

    @property
    def strength(self) -> str:
        return "johnson-cook" if self.johnson_cook is not None else "epp"

    def constant_sets(self):
        """Return ``(group name, Sourced)`` of every constant group the preset has."""
        groups = ("density", "gruneisen", "elastic", "thermal", "tillotson", "johnson_cook",
                  "steinberg_guinan")
        return [(g, getattr(self, g)) for g in groups if getattr(self, g) is not None]

    def deck_values(self):
        """Return the ``material`` keyword values of the preset (internal units)."""
        values = {"eos": self.eos, "strength": self.strength, **self.density.values,
                  **self.gruneisen.values,
                  **self.elastic.values, **self.thermal.values}
        for group in (self.tillotson, self.johnson_cook, self.steinberg_guinan):
            if group is not None:
                values.update(group.values)
        return values


# ---------------------------------------------------------------- shared sets

# Tillotson 1962 aluminium, Melosh 1989 table AII.3 (also the miluphcuda
# aluminium inputs): A 75.2 GPa, B 65 GPa, E0 5 MJ/kg, Eiv 3 MJ/kg,
# Ecv 13.9 MJ/kg, a 0.5, b 1.63, alpha 5, beta 5.
_TILLOTSON_AL = Sourced(
    {"till_a": 0.5, "till_b": 1.63, "till_bulk_a": 75.2 * GPA, "till_bulk_b": 65.0 * GPA,
     "till_alpha": 5.0, "till_beta": 5.0, "till_e0": 5.0 * MJ_KG, "till_eiv": 3.0 * MJ_KG,
     "till_ecv": 13.9 * MJ_KG},
    "Tillotson 1962 aluminium as tabulated by Melosh 1989, table AII.3 (rho0 2.7 g/cm^3)")

# Wingate et al. 1997, oblique impact: "shear modulus of 265 kbar".
_PAPER_SHEAR = 265.0 * KBAR
_PAPER = "Wingate et al. 1997, oblique impact (NASA EH1C): elastic-perfectly plastic"


PRESETS: dict[str, Preset] = {p.name: p for p in (
    Preset(
        "al1100", "1100 aluminium (the oblique-impact projectile).",
        # 1100 Al: c_p 0.904 J/(g C), the ASM handbook figure.
        thermal=Sourced({"cv": 0.904 * J_GK},
                        "1100 Al c_p = 0.904 J/(g C) (ASM Handbook vol. 2 figure, as reproduced "
                        "in the Alloys International 1100 data sheet; the volume itself not read). "
                        "Steinberg 1996 lists 884 J/(kg K) for 1100-O"),
        # 1100 Al: 2.71 g/cm^3 (Steinberg's 1100-O entry: 2.707).
        density=Sourced({"rho0": 2.71},
                        "1100 Al, 2.71 g/cm^3 (ASM Handbook vol. 2 figure, as reproduced in the "
                        "Alloys International 1100 data sheet); Steinberg 1996 1100-O: 2.707"),
        # Steinberg 1996, 1100-O Al: c0 0.5386 cm/us, S1 1.339, gamma0 1.97; b 0.48 assumed.
        gruneisen=Sourced(
            {"c0": 5.386 * KM_S, "s": 1.339, "gamma0": 1.97, "gamma_a": 0.48},
            "Steinberg 1996, 1100-O aluminium entry: rho0 2.707, C0 0.5386 cm/us, S1 1.339, "
            "gamma0 1.97, as transcribed in J. Diamond's shock_calculations EOS table "
            "(github Jake-Diamond-9/shock_calculations). NOT verified: b = 0.48 (Steinberg's "
            "value for 2024 and 6061-T6) is assumed, the transcription has no b column",
            verified=False),
        # Wingate et al. 1997: G 265 kbar, Y 0.345 kbar for 1100 Al.
        elastic=Sourced({"shear": _PAPER_SHEAR, "yield": 0.345 * KBAR},
                        _PAPER + ", 1100 Al"),
        tillotson=_TILLOTSON_AL),
    Preset(
        "al6061t6", "6061-T6 aluminium (the oblique-impact bumper).",
        thermal=Sourced({"cv": 0.896 * J_GK},
                        "6061 Al c_p = 896 J/(kg K) (ASM Handbook vol. 2 figure, as reproduced in "
                        "the SubsTech 6061 table and the BTI Metals 6061 sheet, which gives it at "
                        "100 C; the volume itself not read)"),
        # Steinberg 1996, 6061-T6 Al: rho0 2.703 g/cm^3.
        density=Sourced({"rho0": 2.703}, "Steinberg 1996, 6061-T6 aluminium"),
        # Steinberg 1996, 6061-T6 Al: c0 0.524 cm/us, S1 1.40, gamma0 1.97, b 0.48.
        gruneisen=Sourced({"c0": 5.24 * KM_S, "s": 1.40, "gamma0": 1.97, "gamma_a": 0.48},
                          "Steinberg 1996, 6061-T6 aluminium"),
        # Wingate et al. 1997: G 265 kbar, Y 2.75 kbar for 6061-T6 Al.
        elastic=Sourced({"shear": _PAPER_SHEAR, "yield": 2.75 * KBAR},
                        _PAPER + ", 6061-T6 Al"),
        tillotson=_TILLOTSON_AL,
        # Steinberg 1996, 6061-T6: G0 27.6 GPa, Y0 0.29 GPa, Ymax 0.68 GPa, beta 125,
        # n 0.10, G'_P/G0 6.52 /Mbar, G'_T/G0 6.16e-4 /K, Tm0 1220 K, gamma0 1.97, a 1.5.
        steinberg_guinan=Sourced(
            {"sg_g0": 27.6 * GPA, "sg_y0": 0.29 * GPA, "sg_ymax": 0.68 * GPA, "sg_beta": 125.0,
             "sg_n": 0.10, "sg_gp": 6.52, "sg_yp": 6.52, "sg_gt": -6.16e-4, "sg_tm0": 1220.0,
             "sg_gamma0": 1.97, "sg_a": 1.5},
            "Steinberg 1996, 6061-T6 aluminium")),
    Preset(
        "ofhc_copper", "OFHC copper (1/2 hard).",
        thermal=Sourced({"cv": 0.383 * J_GK},
                        "Steinberg 1996, OFHC copper: c_p 383 J/(kg K), as transcribed in "
                        "J. Diamond's shock_calculations EOS table (Johnson & Cook 1983 table 1 "
                        "is recalled to give the same 383, not checked)"),
        # Steinberg 1996, OFHC Cu: rho0 8.93 g/cm^3.
        density=Sourced({"rho0": 8.93}, "Steinberg 1996, OFHC copper"),
        # Steinberg 1996, OFHC Cu: c0 0.394 cm/us, S1 1.489, gamma0 2.02, b 0.47.
        gruneisen=Sourced({"c0": 3.94 * KM_S, "s": 1.489, "gamma0": 2.02, "gamma_a": 0.47},
                          "Steinberg 1996, OFHC copper"),
        # Steinberg 1996, OFHC Cu: G0 47.7 GPa, Y0 0.12 GPa.
        elastic=Sourced({"shear": 47.7 * GPA, "yield": 0.12 * GPA},
                        "Steinberg 1996, OFHC copper (G0, Y0)"),
        # Johnson & Cook 1983, OFHC Cu: A 90 MPa, B 292 MPa, n 0.31, C 0.025, m 1.09,
        # Tmelt 1356 K, reference strain rate 1/s.
        johnson_cook=Sourced(
            {"jc_a": 90.0 * MPA, "jc_b": 292.0 * MPA, "jc_n": 0.31, "jc_c": 0.025, "jc_m": 1.09,
             "t_melt": 1356.0, "jc_rate0": 1.0e-6},
            "Johnson & Cook 1983, table 1, OFHC copper"),
        # Steinberg 1996, OFHC Cu: G0 47.7 GPa, Y0 0.12 GPa, Ymax 0.64 GPa, beta 36,
        # n 0.45, G'_P/G0 2.83 /Mbar, G'_T/G0 3.77e-4 /K, Tm0 1790 K, gamma0 2.02, a 1.5.
        steinberg_guinan=Sourced(
            {"sg_g0": 47.7 * GPA, "sg_y0": 0.12 * GPA, "sg_ymax": 0.64 * GPA, "sg_beta": 36.0,
             "sg_n": 0.45, "sg_gp": 2.83, "sg_yp": 2.83, "sg_gt": -3.77e-4, "sg_tm0": 1790.0,
             "sg_gamma0": 2.02, "sg_a": 1.5},
            "Steinberg 1996, OFHC copper")),
    Preset(
        "steel4340", "4340 steel.",
        thermal=Sourced({"cv": 0.477 * J_GK},
                        "Johnson & Cook 1983, table 1, 4340 steel: c_p 477 J/(kg K), as transcribed "
                        "with that row's A, B, n, C, m, Tmelt in Uintah "
                        "MPM/JetPenetration/steel.xml and ijd2104/ShearBands get_properties.m "
                        "(Steinberg 1996 4340 RC38 lists 448)"),
        # Johnson & Cook 1983, 4340 steel: 7830 kg/m^3.
        density=Sourced({"rho0": 7.83}, "Johnson & Cook 1983, table 1, 4340 steel"),
        # Steinberg 1996, 4340 steel (RC 38): c0 0.4578 cm/us, S1 1.33, gamma0 1.67, b 0.43.
        gruneisen=Sourced({"c0": 4.578 * KM_S, "s": 1.33, "gamma0": 1.67, "gamma_a": 0.43},
                          "Steinberg 1996, 4340 steel RC 38: C0 0.4578 cm/us, S1 1.33, gamma0 1.67 "
                          "(rho0 7.81 there), as transcribed in J. Diamond's shock_calculations EOS "
                          "table. NOT verified: b = 0.43 is from memory, the transcription has no b "
                          "column", verified=False),
        # G 81.8 GPa (Steinberg-style 4340 data, Uintah SCGPlastic4340Steel.xml);
        # yield = Johnson-Cook A = 792 MPa.
        elastic=Sourced({"shear": 81.8 * GPA, "yield": 792.0 * MPA},
                        "G: Steinberg 1996 4340 steel as transcribed in Uintah "
                        "SCGPlastic4340Steel.xml; Y: Johnson & Cook 1983 A"),
        # Johnson & Cook 1983, 4340 steel: A 792 MPa, B 510 MPa, n 0.26, C 0.014,
        # m 1.03, Tmelt 1793 K.
        johnson_cook=Sourced(
            {"jc_a": 792.0 * MPA, "jc_b": 510.0 * MPA, "jc_n": 0.26, "jc_c": 0.014, "jc_m": 1.03,
             "t_melt": 1793.0, "jc_rate0": 1.0e-6},
            "Johnson & Cook 1983, table 1, 4340 steel")),
    Preset(
        "armco_iron", "Armco iron.",
        thermal=Sourced({"cv": 0.452 * J_GK},
                        "Johnson & Cook 1983, table 1, Armco iron: c_p 452 J/(kg K), as transcribed "
                        "(with that row's 7890 kg/m^3 and Tmelt 1811 K) in Uintah "
                        "MPM/MaterialData/MaterialConstArmcoIron.xml; Meyers 1994 table 4.1 gives "
                        "0.45 J/(g K) for Fe"),
        # Meyers 1994 table 4.1, Fe: rho0 7.85 g/cm^3 (Johnson & Cook's Armco row: 7.89).
        density=Sourced({"rho0": 7.85},
                        "Meyers 1994, table 4.1, Fe: 7.85 g/cm^3, as transcribed in J. Diamond's "
                        "shock_calculations EOS table (the reference density of the Us-Up fit; "
                        "Johnson & Cook 1983 list 7.89 for Armco iron)"),
        # Meyers 1994 table 4.1, Fe: c0 3.57 km/s, s 1.92, gamma0 1.8; a fit above the
        # 13 GPa alpha-epsilon transition.  gamma_a = 0: no volume correction given.
        gruneisen=Sourced({"c0": 3.57 * KM_S, "s": 1.92, "gamma0": 1.8, "gamma_a": 0.0},
                          "Meyers 1994, table 4.1, Fe (fit above the alpha-epsilon transition): "
                          "C0 3.57 km/s, S 1.92, gamma0 1.8, as transcribed in J. Diamond's "
                          "shock_calculations EOS table; gamma_a = 0 (the table gives no b)"),
        # G 81.8 GPa from handbook E 211 GPa, nu 0.29; yield = Johnson-Cook A 175 MPa.
        elastic=Sourced({"shear": 81.8 * GPA, "yield": 175.0 * MPA},
                        "Y: Johnson & Cook 1983 A (see johnson_cook). NOT verified: G = E/(2(1 + "
                        "nu)) with E = 211 GPa, nu = 0.29 recalled for pure iron; no source for "
                        "them was read", verified=False),
        # Tillotson 1962 iron (Melosh 1989 table AII.3): A 128 GPa, B 105 GPa,
        # E0 9.5 MJ/kg, Eiv 2.4 MJ/kg, Ecv 8.67 MJ/kg, a 0.5, b 1.5, alpha 5, beta 5.
        tillotson=Sourced(
            {"till_a": 0.5, "till_b": 1.5, "till_bulk_a": 128.0 * GPA,
             "till_bulk_b": 105.0 * GPA, "till_alpha": 5.0, "till_beta": 5.0,
             "till_e0": 9.5 * MJ_KG, "till_eiv": 2.4 * MJ_KG, "till_ecv": 8.67 * MJ_KG},
            "Tillotson 1962 iron as tabulated by Melosh 1989, table AII.3, as transcribed "
            "in the SWIFT and WoMa planetary EOS tables (Til_iron): rho0 7.8 g/cm^3 there "
            "(the preset keeps 7.85), A 128 GPa, B 105 GPa, E0 9.5, Eiv 2.4, Ecv 8.67 MJ/kg, "
            "a 0.5, b 1.5, alpha = beta = 5. Other iron sets differ (Spheral's 'iron 130pt': "
            "Eiv 1.42, Ecv 8.45 MJ/kg)"),
        # Johnson & Cook 1983, Armco iron: A 175 MPa, B 380 MPa, n 0.32, C 0.060,
        # m 0.55, Tmelt 1811 K.
        johnson_cook=Sourced(
            {"jc_a": 175.0 * MPA, "jc_b": 380.0 * MPA, "jc_n": 0.32, "jc_c": 0.060, "jc_m": 0.55,
             "t_melt": 1811.0, "jc_rate0": 1.0e-6},
            "Johnson & Cook 1983, table 1, Armco iron")),
    Preset(
        "tungsten_ha", "Tungsten heavy alloy (W-3.5Ni-1.5Fe).",
        thermal=Sourced({"cv": 0.134 * J_GK},
                        "Johnson & Cook 1983, table 1, tungsten alloy: 134 J/(kg K). NOT verified: "
                        "the table was not read; 134 J/(kg K) was seen only in Uintah "
                        "W_BU/MatConstW_BU.xml, uncited and next to pure-tungsten density and "
                        "melting point", verified=False),
        # Steinberg 1996, W-3.5Ni-1.5Fe: rho0 18.167 g/cm^3.
        density=Sourced({"rho0": 18.167}, "Steinberg 1996, W-3.5Ni-1.5Fe"),
        # Steinberg 1996, W-3.5Ni-1.5Fe: c0 0.403 cm/us, S1 1.237, gamma0 1.67, b 0.38.
        gruneisen=Sourced({"c0": 4.03 * KM_S, "s": 1.237, "gamma0": 1.67, "gamma_a": 0.38},
                          "Steinberg 1996, W-3.5Ni-1.5Fe"),
        # Steinberg 1996, W-3.5Ni-1.5Fe: G0 145 GPa, Y0 1.87 GPa.
        elastic=Sourced({"shear": 145.0 * GPA, "yield": 1.87 * GPA},
                        "Steinberg 1996, W-3.5Ni-1.5Fe (G0, Y0)"),
        # Johnson & Cook 1983, tungsten alloy (.07Ni, .03Fe; a 90W alloy, not the
        # 95W of the other sets): A 1506 MPa, B 177 MPa, n 0.12, C 0.016, m 1.00,
        # Tmelt 1723 K.
        johnson_cook=Sourced(
            {"jc_a": 1506.0 * MPA, "jc_b": 177.0 * MPA, "jc_n": 0.12, "jc_c": 0.016, "jc_m": 1.00,
             "t_melt": 1723.0, "jc_rate0": 1.0e-6},
            "Johnson & Cook 1983, table 1, tungsten alloy (.07Ni .03Fe). A 1.51 GPa, B 177 MPa, "
            "n 0.12, C 0.016, m 1.00 agree with Uintah MPM/MaterialData/JohnsonCookPlasticW.xml "
            "('Tungsten Alloy', uncited). NOT verified: Tmelt 1723 K (from memory) and the "
            "fourth digit of A (1506 vs 1.51e9 there); the table itself was not read",
            verified=False),
        # Steinberg 1996, W-3.5Ni-1.5Fe: G0 145 GPa, Y0 1.87 GPa, Ymax 4.0 GPa,
        # beta 7.7, n 0.13, G'_P/G0 1.03 /Mbar, G'_T/G0 1.52e-4 /K, Tm0 2263 K,
        # gamma0 1.67, a 1.3.
        steinberg_guinan=Sourced(
            {"sg_g0": 145.0 * GPA, "sg_y0": 1.87 * GPA, "sg_ymax": 4.0 * GPA, "sg_beta": 7.7,
             "sg_n": 0.13, "sg_gp": 1.03, "sg_yp": 1.03, "sg_gt": -1.52e-4, "sg_tm0": 2263.0,
             "sg_gamma0": 1.67, "sg_a": 1.3},
            "Steinberg 1996, W-3.5Ni-1.5Fe")),
    Preset(
        "pmma", "Polymethyl methacrylate (PMMA, Lucite, Plexiglas).",
        # Kinslow 1970 appendix, PMMA: c 1469 J/(kg K).
        thermal=Sourced({"cv": 1.469 * J_GK},
                        "Kinslow (ed.) 1970, High-velocity impact phenomena, appendix, PMMA: "
                        "1469 J/(kg K), as transcribed in J. Diamond's shock_calculations EOS table"),
        # Kinslow 1970 appendix, PMMA: rho0 1.185 g/cm^3.
        density=Sourced({"rho0": 1.185},
                        "Kinslow (ed.) 1970, High-velocity impact phenomena, appendix, PMMA: "
                        "1.185 g/cm^3, as transcribed in J. Diamond's shock_calculations EOS table"),
        # Kinslow 1970 appendix, PMMA: c0 2.572 km/s, s 1.536, gamma0 0.97.
        gruneisen=Sourced({"c0": 2.572 * KM_S, "s": 1.536, "gamma0": 0.97, "gamma_a": 0.0},
                          "Kinslow (ed.) 1970, High-velocity impact phenomena, appendix, PMMA: "
                          "C0 2.572 km/s, S 1.536, gamma0 0.97, as transcribed in J. Diamond's "
                          "shock_calculations EOS table; gamma_a = 0 (none given). (Steinberg "
                          "1996 Lucite is a quadratic fit, C0 0.218, S1 2.088, S2 -1.124, "
                          "gamma0 0.85, not usable with the linear Us-Up form)"),
        # G = rho cs^2 with Hickling 1962 Lucite: rho 1.18 g/cm^3, cs 1.10 km/s;
        # yield ~ 100 MPa (order of the handbook compressive yield).
        elastic=Sourced({"shear": 1.18 * (1.10 * KM_S) ** 2,
                         "yield": 100.0 * MPA},
                        "NOT verified: G = rho cs^2 with Hickling 1962 Lucite rho 1.18 g/cm^3, "
                        "cs 1.10 km/s (recalled, the paper was not read); Y = 100 MPa is an "
                        "order-of-magnitude compressive yield, no source", verified=False)),
    Preset(
        "ad85_alumina", "AD-85 alumina (85 % Al2O3 ceramic).",
        thermal=Sourced({"cv": 0.920 * J_GK},
                        "NOT verified: 920 J/(kg K) recalled from the CoorsTek AD-85 data sheet, "
                        "which was not found (generic aluminas list 870-940 J/(kg K))",
                        verified=False),
        # CoorsTek AD-85 data sheet: 3.42 g/cm^3.
        density=Sourced({"rho0": 3.42},
                        "NOT verified: 3.42 g/cm^3 recalled from the CoorsTek AD-85 data sheet, "
                        "which was not found", verified=False),
        # c0 = sqrt(K/rho0), K = E/(3(1 - 2 nu)) with E 221 GPa, nu 0.22 (data
        # sheet); s and gamma0 are placeholders, not a published fit.
        gruneisen=Sourced(
            {"c0": (221.0 * GPA / (3.0 * (1.0 - 0.44)) / 3.42) ** 0.5, "s": 1.0,
             "gamma0": 1.0, "gamma_a": 0.0},
            "NOT verified: c0 = sqrt(K/rho0) from E = 221 GPa, nu = 0.22 recalled from the "
            "CoorsTek AD-85 data sheet (not found); s = 1, gamma0 = 1 are ASSUMED "
            "placeholders, no published AD-85 Us-Up fit was found", verified=False),
        # G = E/(2(1 + nu)); Y = HEL (1 - 2 nu)/(1 - nu) with HEL ~ 6 GPa.
        elastic=Sourced({"shear": 221.0 * GPA / 2.44,
                         "yield": 6.0 * GPA * 0.56 / 0.78},
                        "NOT verified: G = E/(2(1 + nu)) from the recalled data-sheet E, nu; Y "
                        "from an HEL of about 6 GPa recalled, no source found", verified=False)),
    Preset(
        "soda_lime_glass", "Soda-lime (float) glass.",
        thermal=Sourced({"cv": 0.84 * J_GK},
                        "NOT verified: 0.84 J/(g K) attributed to the CRC Handbook glass entry, "
                        "which was not read; Pilkington technical bulletin ATS-129 (float glass), "
                        "as quoted in public code, gives 0.88 J/(g K)", verified=False),
        # Holmquist et al. 1995 (JH-2 float glass): rho0 2.53 g/cm^3.
        density=Sourced({"rho0": 2.53},
                        "Holmquist et al. 1995, float glass: 2530 kg/m^3, as transcribed in the "
                        "LS-DYNA *MAT_JOHNSON_HOLMQUIST_CERAMICS float-glass card of Cronin et "
                        "al. 2003"),
        # c0 = sqrt(K1/rho0), K1 45.4 GPa (Holmquist et al. 1995); s and gamma0 are
        # placeholders: glass has an anomalous (softening) low-pressure Hugoniot.
        gruneisen=Sourced(
            {"c0": (45.4 * GPA / 2.53) ** 0.5, "s": 1.0, "gamma0": 1.0, "gamma_a": 0.0},
            "NOT verified: c0 = sqrt(K1/rho0) with K1 = 45.4 GPa recalled from Holmquist et "
            "al. 1995 (not found in a transcription); s = 1, gamma0 = 1 are ASSUMED "
            "placeholders (no linear Us-Up fit applies to glass's anomalous low-pressure "
            "Hugoniot)", verified=False),
        # Holmquist et al. 1995: G 30.4 GPa, HEL 5.95 GPa; Y = HEL (1 - 2 nu)/(1 - nu)
        # with nu = 0.226 from K1 and G.
        elastic=Sourced({"shear": 30.4 * GPA,
                         "yield": 5.95 * GPA * (1 - 2 * 0.226) / (1 - 0.226)},
                        "Holmquist et al. 1995, float glass: G 30.4 GPa agrees with the Cronin et "
                        "al. 2003 LS-DYNA card. NOT verified: HEL 5.95 GPa (recalled, not in the "
                        "part of the card read), hence Y", verified=False)),
)}


def preset(name: str) -> Preset:
    """Return the preset ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS`.

    Raises
    ------
    KeyError
        With the list of known presets.
    """
    try:
        return PRESETS[name]
    except KeyError:
        raise KeyError(f"unknown material preset '{name}' (known: "
                       f"{', '.join(PRESETS)})") from None
