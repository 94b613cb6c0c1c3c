"""What a user looks at in ParaView: the declared output fields of the active packages and
the packages' derived outputs (von Mises stress, temperature, ...), with their units."""

from __future__ import annotations

import numpy as np

from sphinxpy.materials import MaterialTable
from sphinxpy.physics.registry import Field
from sphinxpy.state import ParticleState
from sphinxpy.units import INTERNAL_UNITS

__all__ = ["output_fields", "output_units"]


def output_fields(st: ParticleState, mats: MaterialTable) -> dict[str, np.ndarray]:
    """Output name -> per-particle array, in declaration order."""
    fields = {f.output: getattr(st, f.name) for p, f in st.layout.fields(include_inactive=False)
              if isinstance(f, Field) and f.output}
    for p in st.layout.packages:
        if p.outputs is not None and st.layout.is_active(p):
            fields.update(p.outputs(st, mats))
    return fields


def output_units(st: ParticleState, mats: MaterialTable) -> dict[str, str]:
    """Output name -> its unit in internal (cm-g-us) units, for the fields of
    :func:`output_fields` (the declared dimension of a field or of a derived output)."""
    units = {f.output: INTERNAL_UNITS[f.dimension]
             for p, f in st.layout.fields(include_inactive=False)
             if isinstance(f, Field) and f.output}
    for p in st.layout.packages:
        if st.layout.is_active(p):
            units.update({name: INTERNAL_UNITS[dim] for name, dim in p.output_dimensions})
    return units
