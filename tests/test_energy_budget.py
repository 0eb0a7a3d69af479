"""tools/energy_budget.py on a flow whose energy is known: a block of water in free fall.

Released at rest 0.2 m above the floor, every particle falls at g t until the block lands
(0.2 s): the kinetic energy must be N m (g t)^2 / 2 and the potential energy must fall by as
much (energy conserved), both read back from the saved frames by the tool."""
import sys

import numpy as np
import pytest

from conftest import ROOT, tank_case

sys.path.insert(0, str(ROOT / "tools"))

G = 9.81


def test_free_fall_energy_is_read_back_and_conserved(tmp_path):
    from energy_budget import budget
    from ispher.case import case_from_dict
    from ispher.simulation import Simulation

    data = tank_case(d0=0.04, end=0.12, geometry={"fluid_blocks": [{"origin": [0.0, 0.2], "size": [0.4, 0.2]}]})
    data["output"] = {"interval": 0.04, "format": "xdmf"}
    case = case_from_dict(data, source="<free fall>")
    sim = Simulation(case, out_dir=tmp_path, progress=False)
    assert sim.run().status == "ok"
    rows = budget(tmp_path)
    last = rows[-1]
    n_fluid = sim.particles.n_fluid
    m = case.fluid.density * 0.04 ** 2
    assert last["t"] == pytest.approx(0.12, abs=1e-6)
    assert last["ke"] == pytest.approx(0.5 * n_fluid * m * (G * last["t"]) ** 2, rel=0.02)
    assert abs(last["ke"] + last["pe"]) < 0.02 * last["ke"]  # what the fall gains, the height loses
    assert all(r["darcy_w"] == 0.0 and r["forchheimer_w"] == 0.0 for r in rows)  # no porous zone
    assert np.all(np.diff([r["ke"] for r in rows]) > 0.0)
