"""Case-file layer: loading, defaults, --set overrides, dump round trip, error messages."""
from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from ispher.case import (
    Case, CaseError, apply_overrides, case_from_dict, check_semantics, describe_schema,
    dump_case, load_case, wall_polylines,
)

MINIMAL = """\
name: dam
particles:
  spacing: 0.01
geometry:
  tank: {length: 1.18, height: 0.5}
  fluid_blocks:
    - origin: [0.0, 0.0]
      size: [0.68, 0.12]
time:
  end: 0.5
probes:
  - {name: A, position: [1.18, 0.01]}
"""


def write(tmp_path: Path, text: str, name: str = "x.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def problems_of(path: Path, overrides=()) -> CaseError:
    with pytest.raises(CaseError) as info:
        load_case(path, overrides)
    return info.value


def one_line(err: CaseError, *needles: str) -> str:
    """The single problem line containing every needle."""
    hits = [p for p in err.problems if all(n in p for n in needles)]
    assert len(hits) == 1, (needles, err.problems)
    return hits[0]


def modified(**edits) -> str:
    """MINIMAL with top-level sections replaced (YAML text per section)."""
    import yaml

    data = yaml.safe_load(MINIMAL)
    for key, text in edits.items():
        data[key] = yaml.safe_load(textwrap.dedent(text))
    return yaml.safe_dump(data, sort_keys=False)


# ------------------------------------------------------------------ loading, defaults
def test_minimal_case_loads_with_defaults(tmp_path):
    case = load_case(write(tmp_path, MINIMAL))
    assert isinstance(case, Case)
    assert case.name == "dam"
    assert case.particles.spacing == 0.01 and case.particles.smoothing_ratio == 1.3
    assert case.fluid.density == 1000.0 and case.fluid.gravity == (0.0, -9.81)
    assert case.ppe.alpha == 0.05 and case.ppe.tol == 1e-8 and case.ppe.max_iter == 500
    assert case.ppe.preconditioner == "ruge_stuben" and case.ppe.density_source == "compression"
    assert case.boundaries.dummy_layers == "auto" and case.boundaries.no_slip is True
    assert case.time.end == 0.5 and case.time.cfl == 0.1 and case.time.dt_max == "auto"
    assert case.output.format == "xdmf" and case.free_surface.beta == 0.95
    assert case.geometry.walls == () and case.geometry.fluid_blocks[0].name == "fluid"
    assert case.probes[0].type == "pressure" and case.provenance is None


def test_case_is_frozen_and_hashable(tmp_path):
    case = load_case(write(tmp_path, MINIMAL))
    with pytest.raises(ValidationError):
        case.ppe.alpha = 0.3
    assert hash(case) == hash(load_case(write(tmp_path, MINIMAL)))


def test_numbers_written_as_yaml_strings_are_accepted(tmp_path):
    # YAML 1.1 reads 1e-9 (no dot) as a string; pydantic converts it.
    case = load_case(write(tmp_path, modified(ppe="{tol: 1e-9}")))
    assert case.ppe.tol == 1e-9


def test_empty_file_lists_required_keys(tmp_path):
    err = problems_of(write(tmp_path, ""))
    for key in ("particles.spacing", "geometry.fluid_blocks", "time.end"):
        assert "x.yaml: " + key + ": required key missing" in str(err)


# ------------------------------------------------------------------ dump round trip
def test_dump_round_trip_gives_equal_case(tmp_path):
    text = modified(description="""'a: quoted, "tricky" text\n2nd line'""",
                    ppe="{alpha: 0.3, tol: 1.0e-10}", boundaries="{dummy_layers: 4}",
                    time="{end: 0.5, dt_max: 0.001}", name="'007'")
    case = load_case(write(tmp_path, text))
    dumped = dump_case(case)
    assert dumped.startswith("#")
    again = load_case(write(tmp_path, dumped, "resolved.yaml"))
    assert again == case


def test_dump_with_provenance_reloads(tmp_path):
    case = load_case(write(tmp_path, MINIMAL))
    extra = {"ispher_version": "0.1.0", "git": "abc123", "argv": ["ispher", "run", "x: y"]}
    dumped = dump_case(case, extra=extra)
    assert "\nprovenance:\n" in dumped
    again = load_case(write(tmp_path, dumped, "resolved.yaml"))
    assert again.provenance == extra
    assert again.model_copy(update={"provenance": None}) == case


# ------------------------------------------------------------------ --set overrides
def test_set_public_keys(tmp_path):
    path = write(tmp_path, MINIMAL)
    case = load_case(path, ["ppe.alpha=0.3", "particles.spacing=0.005", "time.end=1.5",
                            "time.cfl=0.2"])
    assert (case.ppe.alpha, case.particles.spacing, case.time.end, case.time.cfl) == \
        (0.3, 0.005, 1.5, 0.2)


def test_set_parses_yaml_values_and_list_indices(tmp_path):
    path = write(tmp_path, MINIMAL)
    case = load_case(path, ["probes.0.position=[1.18, 0.02]", "boundaries.no_slip=false",
                            "probes.1.name=B", "probes.1.position=[0.0, 0.05]",
                            "name=dam two"])
    assert case.probes[0].position == (1.18, 0.02)
    assert case.boundaries.no_slip is False
    assert [p.name for p in case.probes] == ["A", "B"]
    assert case.name == "dam two"


def test_apply_overrides_does_not_mutate_and_creates_dicts():
    data = {"ppe": {"alpha": 0.1}}
    out = apply_overrides(data, ["ppe.alpha=0.3", "time.end=2"], source="<test>")
    assert data == {"ppe": {"alpha": 0.1}}
    assert out == {"ppe": {"alpha": 0.3}, "time": {"end": 2}}
    with pytest.raises(CaseError, match=r"--set ppe\.alpha\.x=1: ppe\.alpha is 0\.1"):
        apply_overrides(data, ["ppe.alpha.x=1"], source="<test>")
    with pytest.raises(CaseError, match="expected KEY=VALUE"):
        apply_overrides(data, ["ppe.alpha"], source="<test>")


def test_set_problem_names_the_override(tmp_path):
    err = problems_of(write(tmp_path, MINIMAL), ["ppe.alpha=1.5", "ppe.alpah=0.3"])
    one_line(err, "--set ppe.alpha=1.5: ppe.alpha = 1.5: must be <= 1", "0..1")
    line = one_line(err, "--set ppe.alpah=0.3: ppe.alpah: unknown key")
    assert "did you mean 'alpha'?" in line


# ------------------------------------------------------------------ field errors
def test_unknown_key_suggests_nearest_name(tmp_path):
    err = problems_of(write(tmp_path, modified(ppe="{alpah: 0.3}")))
    line = one_line(err, "x.yaml: ppe.alpah: unknown key; did you mean 'alpha'?")
    assert "(allowed: alpha, tol, max_iter" in line


def test_key_in_wrong_section_suggests_dotted_name(tmp_path):
    err = problems_of(write(tmp_path, MINIMAL + "alpha: 0.3\n"))
    one_line(err, "x.yaml: alpha: unknown key; did you mean 'ppe.alpha'?")


def test_unknown_key_inside_list_item(tmp_path):
    err = problems_of(write(tmp_path, modified(probes="[{name: A, position: [1.18, 0.01], "
                                                      "postion: [1, 1]}]")))
    one_line(err, "x.yaml: probes[0].postion: unknown key; did you mean 'position'?")


def test_out_of_range(tmp_path):
    err = problems_of(write(tmp_path, modified(ppe="{alpha: 1.5}")))
    line = one_line(err, "x.yaml: ppe.alpha = 1.5: must be <= 1")
    assert "(weight of the density-invariant source term, 0..1 or 'auto')" in line


def test_wrong_type(tmp_path):
    err = problems_of(write(tmp_path, modified(particles="{spacing: abc}")))
    line = one_line(err, "x.yaml: particles.spacing = 'abc': must be a number")
    assert "(m, > 0)" in line


def test_boolean_is_not_a_number(tmp_path):
    err = problems_of(write(tmp_path, modified(particles="{spacing: true}")))
    one_line(err, "particles.spacing = true: must be a number")


def test_union_value_reports_all_alternatives(tmp_path):
    err = problems_of(write(tmp_path, modified(boundaries="{dummy_layers: 0}")))
    line = one_line(err, "x.yaml: boundaries.dummy_layers = 0: must be >= 1 or 'auto'")
    assert "1..10" in line


def test_choice_lists_the_options(tmp_path):
    err = problems_of(write(tmp_path, modified(output="{format: vtk}")))
    one_line(err, "output.format = 'vtk': must be 'xdmf', 'vtu', 'both' or 'none'")


def test_pair_needs_two_numbers(tmp_path):
    err = problems_of(write(tmp_path, modified(fluid="{gravity: 9.81}")))
    one_line(err, "fluid.gravity = 9.81: must be a list of 2 numbers", "m/s2")


def test_missing_required(tmp_path):
    err = problems_of(write(tmp_path, modified(time="{cfl: 0.1}")))
    one_line(err, "x.yaml: time.end: required key missing (s, > 0)")


def test_missing_section_lists_its_required_keys(tmp_path):
    text = MINIMAL.replace("particles:\n  spacing: 0.01\n", "")
    err = problems_of(write(tmp_path, text))
    one_line(err, "x.yaml: particles.spacing: required key missing (m, > 0)")


def test_probe_name_cannot_be_time_column(tmp_path):
    err = problems_of(write(tmp_path, modified(probes="[{name: t, position: [1.18, 0.01]}]")))
    one_line(err, "probes[0].name = 't'", "time column")


# ------------------------------------------------------------------ file / YAML errors
def test_yaml_syntax_error_names_line(tmp_path):
    path = write(tmp_path, "particles:\n  spacing: 0.01\n time: [1, 2\n")
    err = problems_of(path)
    assert len(err.problems) == 1
    assert "x.yaml: YAML syntax error at line" in str(err)


def test_missing_file(tmp_path):
    err = problems_of(tmp_path / "nope.yaml")
    assert str(err) == f"{tmp_path / 'nope.yaml'}: file not found"


def test_top_level_must_be_mapping(tmp_path):
    err = problems_of(write(tmp_path, "- 1\n- 2\n"))
    assert "x.yaml: the top level must be a mapping" in str(err)


def test_duplicate_yaml_key(tmp_path):
    err = problems_of(write(tmp_path, MINIMAL + "ppe: {alpha: 0.1}\nppe: {alpha: 0.2}\n"))
    one_line(err, "x.yaml: ppe: duplicate key (lines")


# ------------------------------------------------------------------ semantic errors
def test_fluid_outside_tank(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        tank: {length: 1.18, height: 0.5}
        fluid_blocks: [{origin: [0.9, 0.0], size: [0.5, 0.12]}]""")))
    line = one_line(err, "x.yaml: geometry.fluid_blocks[0]:", "not inside the tank")
    assert "[0.9, 1.4] x [0, 0.12]" in line and "[0, 1.18] x [0, 0.5]" in line


def test_overlapping_blocks(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        tank: {length: 1.18, height: 0.5}
        fluid_blocks:
          - {origin: [0.0, 0.0], size: [0.5, 0.12]}
          - {name: second, origin: [0.4, 0.0], size: [0.5, 0.12]}
          - {name: touching, origin: [0.9, 0.0], size: [0.2, 0.12]}""")))
    line = one_line(err, "x.yaml: geometry.fluid_blocks[1]:", "overlaps")
    assert "geometry.fluid_blocks[0]" in line and "may touch but not overlap" in line


def test_block_smaller_than_two_spacings(tmp_path):
    err = problems_of(write(tmp_path, MINIMAL), ["particles.spacing=0.1"])
    one_line(err, "geometry.fluid_blocks[0].size = [0.68, 0.12]", "2 * particles.spacing")


def test_crossing_walls(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        tank: {length: 1.18, height: 0.5}
        walls:
          - {name: baffle, points: [[0.9, -0.1], [0.9, 0.3]]}
        fluid_blocks: [{origin: [0.0, 0.0], size: [0.68, 0.12]}]""")))
    line = one_line(err, "x.yaml: geometry.walls[0].points:", "crosses wall 'tank'")
    assert "'baffle'" in line and "(0.9, 0)" in line


def test_walls_crossing_at_a_vertex_are_caught(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        walls:
          - {name: floor, points: [[0.0, 0.0], [2.0, 0.0]]}
          - {name: vee, points: [[0.5, 0.5], [1.0, 0.0], [1.5, -0.5]]}
        fluid_blocks: [{origin: [0.0, 0.0], size: [0.5, 0.12]}]""")))
    one_line(err, "geometry.walls[1].points:", "'vee' crosses wall 'floor'")


def test_walls_touching_at_end_points_are_fine(tmp_path):
    # An obstacle standing on the floor, a beach meeting the right wall, a structure on
    # the beach: all end points on other walls. The block cut by the beach is kept
    # (the builder drops the particles under it).
    case = load_case(write(tmp_path, modified(geometry="""
        tank: {length: 20.0, height: 4.0}
        walls:
          - {name: beach, points: [[8, 0], [20, 1.2]]}
          - {name: box, points: [[3, 0], [3, 0.5], [3.5, 0.5], [3.5, 0]]}
          - {name: house, points: [[15, 0.7], [15, 1.5], [16, 1.5], [16, 0.8]]}
        fluid_blocks:
          - {origin: [0, 0], size: [3, 1]}
          - {origin: [3.5, 0], size: [16.5, 1]}""", probes="[{name: P, position: [20, 0.5]}]")))
    names = [n for n, _ in wall_polylines(case)]
    assert names == ["tank", "beach", "box", "house"]


def test_overlapping_walls(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        tank: {length: 1.18, height: 0.5}
        walls: [{name: plate, points: [[0.2, 0.0], [0.4, 0.0]]}]
        fluid_blocks: [{origin: [0.0, 0.0], size: [0.68, 0.12]}]""")))
    one_line(err, "geometry.walls[0].points:", "'plate' overlaps wall 'tank'")


def test_block_inside_obstacle_is_on_the_solid_side(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        tank: {length: 1.18, height: 0.5}
        walls: [{name: box, points: [[0.8, 0.0], [0.8, 0.1], [0.9, 0.1], [0.9, 0.0]]}]
        fluid_blocks:
          - {origin: [0.0, 0.0], size: [0.68, 0.12]}
          - {name: buried, origin: [0.82, 0.02], size: [0.05, 0.05]}""")))
    one_line(err, "geometry.fluid_blocks[1]:", "solid side of wall 'box'")


def test_no_walls(tmp_path):
    err = problems_of(write(tmp_path, modified(geometry="""
        fluid_blocks: [{origin: [0.0, 0.0], size: [0.68, 0.12]}]""", probes="[]")))
    one_line(err, "x.yaml: geometry: no walls")


def test_duplicate_names(tmp_path):
    err = problems_of(write(tmp_path, modified(
        geometry="""
          tank: {length: 1.18, height: 0.5}
          walls:
            - {name: tank, points: [[0.2, 0.3], [0.3, 0.3]]}
            - {name: w, points: [[0.2, 0.4], [0.3, 0.4]]}
            - {name: w, points: [[0.2, 0.45], [0.3, 0.45]]}
          fluid_blocks: [{origin: [0.0, 0.0], size: [0.68, 0.12]}]""",
        probes="[{name: A, position: [1.18, 0.01]}, {name: A, position: [0.0, 0.05]}]")))
    one_line(err, "x.yaml: probes[1].name = 'A': duplicate probe name", "probes[0].name")
    one_line(err, "geometry.walls[2].name = 'w': duplicate wall name")
    one_line(err, "geometry.walls[0].name = 'tank':", "reserved")


def test_probe_far_from_walls(tmp_path):
    err = problems_of(write(tmp_path, modified(probes="[{name: mid, position: [0.6, 0.3]}]")))
    line = one_line(err, "x.yaml: probes[0].position = [0.6, 0.3]: probe 'mid'")
    assert "within 2 * particles.spacing = 0.02 m of a wall" in line


def test_dt_initial_above_dt_max(tmp_path):
    err = problems_of(write(tmp_path, MINIMAL), ["time.dt_max=0.001", "time.dt_initial=0.01"])
    one_line(err, "time.dt_initial = 0.01: must be <= time.dt_max")



def test_the_discretisation_keys_default_to_ispher_and_reach_the_thesis(tmp_path):
    """Every departure from the thesis is a case key with ispher's default; the overrides that give
    the thesis's scheme (ispher.step.THESIS_AS_WRITTEN) validate; the ghost surface without the
    renormalised gradient is refused, the fix named; a wrong choice lists the options."""
    from ispher.step import THESIS_AS_WRITTEN

    c = load_case(write(tmp_path, MINIMAL))
    assert (c.physics.pressure_gradient, c.free_surface.model, c.boundaries.dummy_pressure) == \
        ("renormalised", "ghost", "hydrostatic")
    assert (c.ppe.density_expansion, c.ppe.well_balanced, c.free_surface.clamp_passes) == ("full_support", True, 0)
    assert (c.shifting.constant, c.shifting.at_rest, c.shifting.velocity, c.shifting.kernel_h) == (0.01, 0.07, 2.0, 0.9)
    thesis = load_case(write(tmp_path, MINIMAL), THESIS_AS_WRITTEN)
    assert (thesis.physics.pressure_gradient, thesis.free_surface.model, thesis.shifting.velocity) == \
        ("symmetric", "dirichlet", 0.0)
    err = problems_of(write(tmp_path, MINIMAL), ["physics.pressure_gradient=symmetric"])
    one_line(err, "free_surface.model", "'renormalised'", "'symmetric'", "dirichlet")
    err = problems_of(write(tmp_path, MINIMAL), ["shifting.velocity_scale=sped", "shifting.velocty=1"])
    one_line(err, "shifting.velocity_scale", "'speed'", "'strain'")
    one_line(err, "shifting.velocty", "velocity")

# ------------------------------------------------------------------ all at once
def test_many_problems_in_one_error(tmp_path):
    text = textwrap.dedent("""\
        particles: {spacing: abc}
        geometry:
          tank: {length: 1.18, height: 0.5}
          fluid_blocks: [{origin: [0.9, 0.0], size: [0.5, 0.12]}]
        ppe: {alpah: 0.3, alpha: 1.5}
        time: {cfl: 20}
        probes:
          - {name: A, position: [1.18, 0.01]}
          - {name: A, position: [0.6, 0.3]}
        """)
    err = problems_of(write(tmp_path, text), ["output.interval=-1"])
    msg = str(err)
    assert msg.startswith("invalid case in ") and f"{len(err.problems)} problems" in msg
    for needle in ("particles.spacing = 'abc'", "ppe.alpah: unknown key", "ppe.alpha = 1.5",
                   "time.cfl = 20: must be <= 10", "time.end: required key missing",
                   "--set output.interval=-1", "geometry.fluid_blocks[0]: block",
                   "probes[1].name = 'A': duplicate"):
        assert needle in msg, needle
    # each line names its source
    assert all(p.startswith((str(tmp_path), "--set ")) for p in err.problems)


def test_case_from_dict_source_label():
    with pytest.raises(CaseError) as info:
        case_from_dict({"particles": {"spacing": -1}}, source="sweep[3]")
    assert "sweep[3]: particles.spacing = -1: must be > 0" in str(info.value)


def test_direct_construction_runs_semantic_checks():
    with pytest.raises(ValidationError, match="not inside the tank"):
        Case(particles={"spacing": 0.01}, time={"end": 1.0},
             geometry={"tank": {"length": 1.0, "height": 1.0},
                       "fluid_blocks": [{"origin": [0.5, 0.0], "size": [1.0, 0.5]}]})



def test_the_case_keys_page_is_current():
    """docs/case_keys.md is `ispher check --schema` (python tools/write_case_keys.py rewrites it)."""
    import sys

    from conftest import ROOT

    sys.path.insert(0, str(ROOT / "tools"))
    from write_case_keys import PAGE, page

    assert PAGE.read_text() == page(), "docs/case_keys.md is out of date: run python tools/write_case_keys.py"

# ------------------------------------------------------------------ helpers
def test_wall_polylines_tank_first(tmp_path):
    case = load_case(write(tmp_path, MINIMAL))
    [(name, pts)] = wall_polylines(case)
    assert name == "tank"
    np.testing.assert_array_equal(pts, [[0, 0.5], [0, 0], [1.18, 0], [1.18, 0.5]])
    assert check_semantics(geometry=case.geometry, particles=case.particles,
                           probes=case.probes, time=case.time) == []


def test_schema_description_and_json_schema():
    text = describe_schema()
    for key in ("ppe.alpha", "particles.spacing", "time.end", "time.cfl",
                "geometry.walls[].points", "probes[].position", "boundaries.dummy_layers"):
        assert f"\n{key}: " in text, key
    assert "particles.spacing: float (required)" in text
    assert "ppe.alpha: float | 'auto' = 0.05" in text
    schema = Case.model_json_schema()
    json.dumps(schema)
    alpha = schema["$defs"]["PPE"]["properties"]["alpha"]["anyOf"]  # a number 0..1 or 'auto'
    assert alpha[0]["maximum"] == 1.0 and alpha[1]["const"] == "auto"


def test_every_field_has_a_description():
    def walk(model):
        for name, f in model.model_fields.items():
            assert f.description, f"{model.__name__}.{name}"
            from ispher.case.schema import _list_item, _model_in
            sub = _model_in(f.annotation) or _model_in(_list_item(f.annotation) or int)
            if sub is not None:
                walk(sub)
    walk(Case)


@pytest.mark.parametrize("path", sorted((Path(__file__).resolve().parents[1] / "cases").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_every_shipped_case_reads_back_from_its_resolved_case(path, tmp_path):
    """The resolved case.yaml of a run (every key, defaults filled) loads back to the same case,
    so `ispher run --resume` and re-runs work (a sponge zone's written default beta was refused)."""
    from ispher.case.load import dump_case, load_case

    case = load_case(path)
    again = load_case(write(tmp_path, dump_case(case), "resolved.yaml"))
    assert again.model_dump(exclude={"provenance"}) == case.model_dump(exclude={"provenance"})


@pytest.mark.parametrize("path", sorted((Path(__file__).resolve().parents[1] / "cases").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_every_shipped_case_validates_and_builds(path):
    """What `ispher check` does for each file in cases/: schema, semantics and the particle build."""
    from ispher.case.load import load_case
    from ispher.geometry.build import build

    case = load_case(path)
    particles, scene = build(case)
    assert particles.n_fluid > 0 and len(scene.probes) == len(case.probes)
