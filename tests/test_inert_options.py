"""Case options without effect (``ispher.case.inert``): each warning says a key changes nothing.

For every rule, a small dam break is run twice, with and without the key, in a case where the
rule holds: the two states must be the same bit for bit, and the warning must name the key.
Where the rule does not hold (the control), the same key must change the state, so the test
can fail: a rule that claimed too much would be caught there.
"""
import functools
import hashlib
from pathlib import Path

import pytest

from conftest import tank_case

ROOT = Path(__file__).resolve().parents[1]

D0 = 0.02
#: a dam break (a 0.2 x 0.3 m column) with a 2 x 2 droplet above it (spray), and water at rest (0.6 x 0.3 m)
#: (started 1e-5 D0 off the lattice, or the lattice holds still to the last bit)
DROPLET = {"origin": [0.4, 0.4], "size": [2 * D0, 2 * D0]}
BLOCKS = {"dam": [{"origin": [0.0, 0.0], "size": [0.2, 0.3]}, DROPLET],
          "rest": [{"origin": [0.0, 0.0], "size": [0.6, 0.3]}]}


def _case(overrides, base="dam"):
    from ispher.case import case_from_dict

    data = tank_case(d0=D0, width=0.6, depth=0.3, end=0.03, geometry={"fluid_blocks": BLOCKS[base]},
                     particles={"spacing": D0, "jitter": 1e-5})  # off the lattice: water at rest moves a little
    return case_from_dict(data, source="<inert>", overrides=list(overrides))


@functools.lru_cache(maxsize=None)
def _state_of(overrides: tuple, base: str) -> str:
    from ispher.simulation import Simulation

    sim = Simulation(_case(overrides, base), out_dir=None, progress=False)
    assert sim.run().status == "ok"
    P = sim.particles
    return hashlib.sha1(P.x.tobytes() + P.u.tobytes() + P.p.tobytes()).hexdigest()


def _state(overrides, base="dam") -> str:
    return _state_of(tuple(overrides), base)


def _inert_keys(overrides, base="dam"):
    from ispher.case.inert import inert_options

    return [item.key for item in inert_options(_case(overrides, base))]


# (key=value, the overrides under which it has no effect, the overrides under which it has one, the flow)
RULES = [
    ("ppe.density_source=full", ["ppe.alpha=0"], ["ppe.alpha=0.05"], "dam"),
    ("ppe.density_expansion=never", ["ppe.alpha=0"], ["ppe.alpha=0.05"], "dam"),
    ("ppe.density_expansion=never", ["ppe.density_source=full"], [], "dam"),
    ("ppe.amg_reuse_steps=3", ["ppe.preconditioner=none"], [], "dam"),
    ("ppe.smoother=forward_backward", ["ppe.preconditioner=none"], [], "dam"),
    # no control: this small case's PCG takes 4-5 iterations throughout, so no ratio (>= 1) triggers a rebuild
    ("ppe.amg_rebuild_ratio=1.0", ["ppe.amg_reuse_steps=1"], None, "dam"),
    ("ppe.alpha_auto={height: 0.3, length: 0.2}", [], None, "dam"),  # the control is alpha: auto (test below)
    ("free_surface.clamp_passes=2", ["free_surface.model=dirichlet"], [], "dam"),
    # no control: the spray's Courant number sets dt only when the spray is several times faster than the bulk
    # and dt_max (the bulk's Courant step at sqrt(g H)) does not bind, which takes far longer than a test
    ("free_surface.spray_cfl=1.5", ["free_surface.spray_support=0"], None, "dam"),
    ("shifting.near_surface=off", ["shifting.constant=0", "shifting.at_rest=0"], [], "dam"),
    ("shifting.clump=0.4", ["ppe.alpha=0.05"], ["ppe.alpha=0", "shifting.clump_distance=1.0"], "dam"),
    ("shifting.clump_distance=1.0", ["ppe.alpha=0.05"], ["ppe.alpha=0"], "dam"),
    # the rest shift's gate is shut within a step of a dam break (or of a falling droplet): water at rest
    ("shifting.rest_speed=0.02", ["shifting.at_rest=0"], [], "rest"),
    ("shifting.rest_memory=1", ["shifting.at_rest=0"], [], "rest"),
    ("shifting.velocity_scale=strain", ["shifting.velocity=0"], [], "dam"),
    ("shifting.velocity_near_surface=off", ["shifting.velocity=0"], [], "dam"),
    # water at rest whose speeds rise and fall: in a collapsing column every speed only grows at first
    ("shifting.velocity_memory=10", ["shifting.velocity=0"], [], "rest"),
    ("shifting.velocity_memory=10", ["shifting.velocity_scale=strain"], [], "rest"),
    ("shifting.kernel_h=1.2", ["shifting.constant=0", "shifting.at_rest=0", "shifting.velocity=0"], [], "dam"),
    ("boundaries.no_slip=false", ["physics.viscosity=none"], [], "dam"),
    # the viscous time-step limit 0.1 D0^2 / nu (4e-4 s here, under the Courant step) reads it too
    ("fluid.viscosity=0.25", ["physics.viscosity=none"], [], "dam"),
]


@pytest.mark.parametrize("setting,inert_when,active_when,base", RULES,
                         ids=[f"{r[0]}|{','.join(r[1])}" for r in RULES])
def test_an_option_reported_without_effect_changes_nothing(setting, inert_when, active_when, base):
    key = setting.partition("=")[0]
    assert key in _inert_keys([*inert_when, setting], base)
    assert key not in _inert_keys(inert_when, base)
    assert _state([*inert_when, setting], base) == _state(inert_when, base)
    if active_when is not None:
        assert key not in _inert_keys([*active_when, setting], base)
        assert _state([*active_when, setting], base) != _state(active_when, base), \
            f"{setting} has no effect with {active_when} either"


def test_alpha_auto_is_read_only_with_alpha_auto():
    auto = "ppe.alpha_auto={height: 0.3, length: 0.2}"
    case = _case([auto])
    assert case.ppe.alpha == 0.05
    assert _inert_keys(["ppe.alpha=auto", auto]) == []
    assert _case(["ppe.alpha=auto", auto]).ppe.alpha != 0.05


def test_the_viscosity_of_a_porous_case_is_read_without_the_laminar_term():
    """The Darcy drag (nu / K_p) of a porous zone reads fluid.viscosity with physics.viscosity: none."""
    from ispher.case import load_case
    from ispher.case.inert import inert_options

    sets = ["physics.viscosity=none", "fluid.viscosity=2e-6"]
    porous = load_case(ROOT / "cases" / "porous_bed.yaml", overrides=sets)
    assert "fluid.viscosity" not in [item.key for item in inert_options(porous)]
    assert "fluid.viscosity" in _inert_keys(sets)


def test_a_resolved_case_read_back_gives_the_same_warnings(tmp_path):
    """The resolved case.yaml writes every key; only values away from the default are reported."""
    from ispher.case import dump_case, load_case
    from ispher.case.inert import inert_options

    case = _case(["shifting.clump=0.4", "ppe.preconditioner=none"])
    path = tmp_path / "case.yaml"
    path.write_text(dump_case(case))
    assert [str(i) for i in inert_options(load_case(path))] == [str(i) for i in inert_options(case)]
    assert [i.key for i in inert_options(case)] == ["shifting.clump"]
    assert inert_options(_case([])) == []


def test_the_run_records_the_warnings_and_the_cli_prints_them(tmp_path):
    from click.testing import CliRunner

    from ispher.cli import main

    case = tmp_path / "c.yaml"
    from ispher.case import dump_case

    case.write_text(dump_case(_case(["time.end=0.002"])))
    result = CliRunner().invoke(main, ["run", str(case), "--out", str(tmp_path / "out"), "--quiet",
                                       "--set", "shifting.velocity=0", "--set", "shifting.velocity_scale=strain"])
    assert result.exit_code == 0, result.output
    assert "warning" in result.output and "shifting.velocity_scale = 'strain' has no effect" in result.output
    import json

    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["warnings"] == ["shifting.velocity_scale = 'strain' has no effect: shifting.velocity = 0 "
                                   "(the velocity-scaled shift is off)"]


def test_a_sweep_names_each_option_without_effect_once_with_its_members(tmp_path):
    import io

    from ispher.case import dump_case
    from ispher.sweep.members import Variation, expand, resolve_members, warn_inert_options

    path = tmp_path / "c.yaml"
    path.write_text(dump_case(_case([])))
    members = expand([Variation("ppe.alpha", (0.0, 0.05, 1.0))])
    resolved = resolve_members(path, members, base_overrides=["shifting.clump=0.4"])
    out = io.StringIO()
    lines = warn_inert_options(resolved, stream=out)
    assert len(lines) == 1
    assert "shifting.clump = 0.4 has no effect" in lines[0] and "(in 2 of 3 members: ppe.alpha=0.05, ppe.alpha=1.0)" \
        in lines[0], lines
    assert out.getvalue() == "".join(line + "\n" for line in lines)
    assert warn_inert_options(resolve_members(path, members), stream=out) == []
