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


def test_drag_dissipation_balances_the_work_of_gravity_in_a_darcy_column(tmp_path):
    """A water column sinking through a porous block (tests/test_porous.py's Darcy column,
    n = 0.39, d50 = 0.55 cm) reaches a slowly varying Darcy-Forchheimer flow. There, what gravity
    does on the water, -sum m g u_y, goes into the drag, less the slow change of the kinetic energy
    sum m |u|^2 / (2 n) (thesis eq. 6.4 times m u / n; the pressure does no net work on a
    divergence-free flow with P = 0 at the surface). The tool's Darcy + Forchheimer rate must balance
    it within 5 %. Both terms matter here (the quadratic one is about half), so a wrong Forchheimer
    factor shows: without the n, the tool read the drag 1.85 times too high. Measured: within 1.3 %."""
    from energy_budget import budget
    from test_porous import darcy_column

    from _refdata import particle_frames
    from ispher.case import case_from_dict
    from ispher.porous.zones import zone_index
    from ispher.simulation import Simulation

    data = darcy_column(d0=0.01, end=0.4)
    data["output"] = {"interval": 0.05, "format": "xdmf"}
    case = case_from_dict(data, source="<darcy column>")
    assert Simulation(case, out_dir=tmp_path, progress=False).run().status == "ok"
    zone = case.porous.zones[0]
    m = case.fluid.density * 0.01 ** 2
    rows, frames = budget(tmp_path), particle_frames(tmp_path)
    t = np.array([f["t"] for f in frames])
    gravity_work, kinetic = [], []
    for f in frames:
        fluid = f["kind"] == 0
        n = np.where(zone_index(f["x"], [np.asarray(zone.polygon, float)]) == 0, zone.porosity, 1.0)[fluid]
        u = f["u"][fluid]
        gravity_work.append(-m * G * u[:, 1].sum())
        kinetic.append((m * np.einsum("ij,ij->i", u, u) / (2.0 * n)).sum())
    kinetic_rate = np.gradient(kinetic, t)
    checked = 0
    for k in range(len(t)):
        if t[k] < 0.15 or k == len(t) - 1:  # the flow settled; a central difference for dKE/dt
            continue
        drag = rows[k]["darcy_w"] + rows[k]["forchheimer_w"]
        assert 0.3 < rows[k]["forchheimer_w"] / drag < 0.7
        assert drag == pytest.approx(gravity_work[k] - kinetic_rate[k], rel=0.05), (t[k], drag, gravity_work[k])
        checked += 1
    assert checked >= 4
