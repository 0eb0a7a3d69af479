import copy
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def tank_case(*, d0=0.02, width=0.4, depth=0.4, alpha=0.05, end=0.1, **sections):
    """A case dict for water at rest in an open tank (override sections by keyword)."""
    data = {
        "name": "tank",
        "particles": {"spacing": d0},
        "geometry": {"tank": {"length": width, "height": 1.5 * depth},
                     "fluid_blocks": [{"origin": [0.0, 0.0], "size": [width, depth]}]},
        "ppe": {"alpha": alpha},
        "time": {"end": end},
        "output": {"interval": 0.05, "format": "none"},
        "probes": [{"name": "bottom", "position": [width / 2, 0.0]}],
    }
    for key, value in sections.items():
        data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
    return copy.deepcopy(data)


@pytest.fixture
def make_tank():
    from ispher.case import case_from_dict

    def make(**kw):
        return case_from_dict(tank_case(**kw), source="<test>")
    return make
