"""ppe.alpha: auto: alpha from H/L by the thesis 4.6 hyperbola, recorded in the resolved case."""
import json

import pytest
import yaml

from conftest import tank_case
from ispher.case import CaseError, case_from_dict, dump_case
from ispher.case.alpha_fit import THESIS_POINTS, alpha_from_height_length


def test_fit_reproduces_the_points_the_thesis_states():
    for ratio, alpha in THESIS_POINTS:
        assert abs(alpha_from_height_length(ratio, 1.0).value - alpha) < 0.006, ratio
    values = [alpha_from_height_length(r, 1.0).value for r in (0.02, 0.037, 0.06, 0.24, 0.67)]
    assert values == sorted(values, reverse=True)  # alpha falls as H/L grows


def test_fit_says_when_it_extrapolates_or_clips():
    inside = alpha_from_height_length(0.12, 0.5)
    assert inside.ratio == pytest.approx(0.24) and "H/L = 0.12 m / 0.5 m = 0.24" in inside.source
    assert "extrapolated" not in inside.source
    tiny = alpha_from_height_length(0.005, 1.0)
    assert tiny.value == 1.0 and "clipped" in tiny.source and "extrapolated" in tiny.source
    with pytest.raises(ValueError, match="> 0"):
        alpha_from_height_length(0.0, 1.0)


def auto_case(**ppe):
    data = tank_case(d0=0.05, end=0.01)
    data["ppe"] = {"alpha": "auto", "alpha_auto": {"height": 0.12, "length": 0.5}, **ppe}
    return data


def test_auto_alpha_is_resolved_at_load_and_survives_the_resolved_file():
    case = case_from_dict(auto_case())
    expected = alpha_from_height_length(0.12, 0.5)
    assert case.ppe.alpha == expected.value and case.ppe.alpha_source == expected.source
    text = dump_case(case)
    assert f"alpha: {expected.value}" in text and "alpha_source: \"auto: thesis 4.6" in text
    again = case_from_dict(yaml.safe_load(text))
    assert again.ppe == case.ppe
    given = case_from_dict(yaml.safe_load(text), overrides=["ppe.alpha=0.3"])
    assert given.ppe.alpha == 0.3 and given.ppe.alpha_source == "ppe.alpha"  # no longer the fit's
    assert case_from_dict(tank_case()).ppe.alpha_source == "ppe.alpha"


def test_auto_without_scales_names_the_missing_keys():
    data = auto_case()
    del data["ppe"]["alpha_auto"]
    with pytest.raises(CaseError) as err:
        case_from_dict(data)
    assert "ppe.alpha_auto.height: required key missing" in str(err.value)
    assert "ppe.alpha_auto.length: required key missing" in str(err.value)
    with pytest.raises(CaseError, match=r"ppe.alpha_auto.length = -0.5: must be > 0"):
        case_from_dict(auto_case(alpha_auto={"height": 0.12, "length": -0.5}))
    with pytest.raises(CaseError, match=r"ppe.alpha = 'automatic': must be a number or 'auto'"):
        case_from_dict(auto_case(alpha="automatic"))


def test_a_run_records_the_alpha_used_and_where_it_came_from(tmp_path):
    from ispher.simulation import Simulation

    case = case_from_dict(auto_case())
    result = Simulation(case, out_dir=tmp_path, progress=False).run()
    resolved = yaml.safe_load((tmp_path / "case.yaml").read_text())
    assert resolved["ppe"]["alpha"] == case.ppe.alpha and resolved["ppe"]["alpha_source"].startswith("auto: ")
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert result.status == "ok" and summary["alpha"] == case.ppe.alpha
    assert summary["alpha_source"] == case.ppe.alpha_source
