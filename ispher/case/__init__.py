"""The case-file layer: YAML case -> ``--set`` overrides -> validated, frozen ``Case``.

    from ispher.case import load_case
    case = load_case("cases/dam_break.yaml", overrides=["ppe.alpha=0.3"])
    case.ppe.alpha, case.particles.spacing, case.time.end, case.time.cfl

Bad input raises ``CaseError`` (``str(err)`` is the user-facing message, ``err.problems``
one line per problem). ``describe_schema()`` lists every key; ``dump_case`` writes the
resolved case (with provenance) that a run saves next to its results.
"""
from .errors import CaseError
from .load import apply_overrides, case_from_dict, dump_case, load_case
from .schema import (
    PPE, Boundaries, Case, Fluid, FluidBlock, FreeSurface, Geometry, Guards, Output, Particles,
    Physics, Probe, Tank, Time, Wall, check_semantics, describe_schema, wall_polylines,
)

__all__ = [
    "CaseError", "load_case", "case_from_dict", "apply_overrides", "dump_case",
    "describe_schema", "wall_polylines", "check_semantics",
    "Case", "Fluid", "Particles", "Tank", "Wall", "FluidBlock", "Geometry", "Boundaries",
    "Physics", "PPE", "FreeSurface", "Time", "Output", "Guards", "Probe",
]
