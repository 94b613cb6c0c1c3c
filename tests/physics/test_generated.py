"""The generated Fortran side of the package declarations is current, and the hand-written
Fortran uses the generated codes and slots, never numbers of its own.

The codes and constant slots of every model family (EOS, strength, method), the controls,
statuses, votes and checks exist once, in the Python declarations; sphinxpy/physics/codegen.py
writes them into fortran/generated/ and the Fortran physics refers to them by name.  So the two
sides agree by construction as long as the generated files are regenerated after a change of
the declarations, which the first test checks.
"""

import re
from pathlib import Path

import numpy as np
import pytest

from sphinxpy import probes
from sphinxpy.materials import MaterialTable
from sphinxpy.physics import PACKAGES, codegen, layout

ROOT = Path(__file__).resolve().parents[2]
FORTRAN = ROOT / "fortran"


@pytest.mark.parametrize("path,text", sorted(codegen.generate().items()))
def test_generated_files_are_current(path, text):
    """Each committed generated file equals what the declarations generate now."""
    committed = (ROOT / path).read_text()
    assert committed == text, (f"{path} is not current: run `.venv/bin/python tools/generate.py` "
                               "and commit the result")


def _slot_constants():
    """Fortran slot constant -> (family, model, keyword, slot) of every declared model."""
    out = {}
    for _, fam in layout().families():
        for model in fam.models:
            for k, key in enumerate(model.slots, start=1):
                out[model.slot_constant(key)] = (fam.name, model.name, key, k)
    return out


def test_slot_constants_are_unique_and_per_model():
    """No two slots of different models share a Fortran name (one name, one meaning)."""
    names = [m.slot_constant(key) for _, fam in layout().families() for m in fam.models
             for key in m.slots]
    assert len(names) == len(set(names)), sorted(n for n in names if names.count(n) > 1)


LEAVES = sorted((FORTRAN / "eos").glob("eos_*.f90")) + sorted((FORTRAN / "strength").glob("strength_*.f90"))


@pytest.mark.parametrize("leaf", LEAVES, ids=lambda p: p.name)
def test_leaf_modules_index_constants_by_generated_slots_only(leaf):
    """A model's module reads its constants through the generated slot names of its own model
    (`spar(jc_a)`), never through a literal index (`spar(2)`) or another model's slot."""
    text = leaf.read_text()
    code = "\n".join(line.split("!")[0] for line in text.splitlines())
    literal = re.findall(r"\b(?:spar|par|matpar)\(\s*\d", code)
    assert not literal, f"{leaf.name} indexes constants by number: {literal}"
    prefix = {"eos_ideal": "ideal", "eos_gruneisen": "grun", "eos_tillotson": "till",
              "strength_epp": "epp", "strength_jc": "jc", "strength_sg": "sg",
              "strength_bp": "bp"}[leaf.stem]
    used = set(re.findall(r"\b(?:spar|par|matpar)\(\s*([a-z_0-9]+)\s*[,)]", code))
    slots = _slot_constants()
    foreign = {u for u in used if u in slots and not u.startswith(prefix + "_")}
    unknown = {u for u in used if u not in slots}
    assert not foreign and not unknown, (leaf.name, foreign, unknown)


def test_dispatchers_use_generated_codes():
    """The EOS and strength dispatchers select models by the generated code names, and those
    are the declared codes (read back from the generated module)."""
    codes = dict(re.findall(r"integer, parameter :: (code_\w+) = (-?\d+)",
                            (FORTRAN / "generated" / "sph_codes.f90").read_text()))
    for _, fam in layout().families():
        for model in fam.models:
            assert int(codes[f"code_{fam.name}_{model.code_name}"]) == model.code
    for path, family in ((FORTRAN / "eos" / "eos.f90", "eos"),
                         (FORTRAN / "strength" / "strength.f90", "strength")):
        text = "\n".join(line.split("!")[0] for line in path.read_text().splitlines())
        cases = re.findall(r"case \(([^)]*)\)", text)
        numbers = [c for c in cases if re.search(r"\d", c) and "code_" not in c]
        assert not numbers, f"{path.name} selects by number: {numbers}"
        named = {name for c in cases for name in re.findall(r"code_\w+", c)}
        expected = {f"code_{family}_{m.code_name}" for m in layout().family(family).models
                    if m.slots}
        assert expected <= named, f"{path.name} misses {expected - named}"


STRENGTH = layout().family("strength")


@pytest.mark.parametrize("model", [m for m in STRENGTH.models if m.slots], ids=lambda m: m.name)
def test_every_strength_slot_reaches_the_core(model):
    """Changing one constant of a strength model changes the shear modulus or yield stress
    the core computes at some state (so no slot is read from the wrong place or ignored),
    and the cv and t_room slots of thermal models enter through T = t_room + e/cv."""
    base = {key: 1.0 for key in model.slots}
    base.update(shear=0.3, sg_g0=0.3, rho0=2.7, t_room=300.0, t_melt=900.0, sg_tm0=900.0,
                sg_gt=-1e-4, sg_ymax=1.5, sg_eps_i=0.01, jc_rate0=1e-6, cv=1e-5, bp_z1=1.2, bp_n=1.0)
    rng = np.random.default_rng(3)
    n = 200      # states across the melt temperature (T up to 1300 K), rates and strains
    states = dict(rho=rng.uniform(2.5, 3.2, n), p=rng.uniform(0.0, 0.1, n),
                  e=rng.uniform(0.0, 1e-2, n), eps_p=rng.uniform(0.0, 1.0, n),
                  rate=rng.uniform(0.0, 10.0, n))
    # Bodner-Partom has no yield surface: its constants act through the relaxation
    probe = probes.viscoplastic_point if model.name == "bodner-partom" else None

    def evaluate(values):
        mats = MaterialTable(["m"], [{"gamma": 1.4, **values}], eos=["ideal-gas"],
                             strength=[model.name])
        mat = np.zeros(n, dtype=np.int32)
        mu, y = probes.strength_point(mats, mat, **states)
        if probe is None:
            return np.concatenate([mu, y])
        s = np.outer(rng_s.uniform(0.5, 2.0, n), [0.02, -0.01, -0.01, 0.004, 0.0, 0.0])
        z, d2p = probe(mats, mat, s, states["eps_p"] * 1e-2)
        return np.concatenate([z, d2p, mu])

    rng_s = np.random.default_rng(4)
    reference = evaluate(base)
    for key in model.slots:
        rng_s = np.random.default_rng(4)
        changed = evaluate({**base, key: base[key] * 3.0 + 0.5})
        assert not np.array_equal(changed, reference), f"{model.name}: slot {key} has no effect"


def test_ragged_fields_reach_the_generated_binding():
    """A package with a ragged field (offsets + values) and an optional fixed field gets
    pointers in the state type, arguments with hidden sizes in the stepping routines and a
    place in the argument order Python uses."""
    from sphinxpy.physics.registry import Field, Package, Ragged
    extra = Package("test_flaws", "a ragged field for the test", optional=True,
                    fields=(Ragged("flaws", dimension="pressure", description="thresholds"),
                            Field("damage", description="damage")))
    files = codegen.generate(PACKAGES + (extra,))
    state, api = files["fortran/generated/sph_state.f90"], files["fortran/generated/api_step.f90"]
    assert "integer(i8), pointer, contiguous :: flaws_start(:)" in state
    assert "real(dp), pointer, contiguous :: flaws(:)" in state
    assert "integer(kind=8), intent(inout), target :: flaws_start(n_test_flaws+1)" in api
    assert "double precision, intent(inout), target :: flaws(nv_flaws)" in api
    assert "!f2py integer, intent(hide), depend(flaws_start) :: n_test_flaws = len(flaws_start) - 1" in api
    assert "double precision, intent(inout), target :: damage(n_test_flaws)" in api
    names = [getattr(f, "name") for _, f in codegen.api_fields(layout().__class__(PACKAGES + (extra,)))]
    assert names[-2:] == ["flaws", "damage"]
