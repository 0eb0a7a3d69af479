"""The dam breaks of thesis 5.2 (Lee et al. 2011) and 5.4 (Colagrossi & Landrini 2003): the case files
build what the thesis states (particle counts, probes on the right wall), the Buchner reference
converts as its header says, and each case runs a few coarse steps."""
import math

import numpy as np
import pytest

from conftest import CASES, ROOT
from ispher.case import load_case
from ispher.geometry.build import build
from ispher.io import read_probes_csv
from ispher.simulation import Simulation

SHARED_REF = ROOT.parent / "shared" / "reference" / "trixi_dambreak_2d"


def probe_positions(case):
    return {p.name: tuple(p.position) for p in case.probes}


def test_lee2011_builds_3200_fluid_particles_and_probe_p_on_the_right_wall():
    case = load_case(CASES / "dam_break_lee2011.yaml")
    particles, scene = build(case)
    assert case.particles.spacing == 0.01 and case.time.end == 3.0 and case.ppe.alpha == 0.03
    assert particles.n_fluid == 3200  # thesis 5.2: 0.4 m x 0.8 m at D0 = 0.01 m
    assert case.geometry.tank.length == 1.6 and case.geometry.tank.height == 1.6
    assert probe_positions(case) == {"P": (1.6, 0.02)}
    # the probe reads wall particles of the right wall (x = 1.6 + D0/2), the nearest to y = 0.02
    (probe,) = scene.probes
    xw = particles.x[probe.wall_index]
    np.testing.assert_allclose(xw[:, 0], 1.6 + 0.005)
    assert np.all(np.abs(xw[:, 1] - 0.02) <= 0.01 + 1e-12)


def test_colagrossi_builds_5000_fluid_particles_probes_at_0267h_and_02h_and_auto_alpha():
    case = load_case(CASES / "dam_break_colagrossi.yaml")
    particles, scene = build(case)
    assert particles.n_fluid == 5000  # 2 m x 1 m at D0 = 0.02 m
    assert case.geometry.tank.length == 5.366
    assert probe_positions(case) == {"P1": (5.366, 0.267), "P1_02H": (5.366, 0.2)}
    for probe in scene.probes:
        np.testing.assert_allclose(particles.x[probe.wall_index][:, 0], 5.366 + 0.01)
    # alpha: auto from H/L = 1 / 3.366 (thesis 4.6 fit), recorded with its source
    assert case.ppe.alpha == pytest.approx(0.0459, abs=5e-4) and "H/L" in case.ppe.alpha_source


def test_buchner_reference_is_the_shared_curve_froude_scaled_to_h_1m():
    case = load_case(CASES / "dam_break_colagrossi.yaml")
    ref = read_probes_csv(case.probes[0].reference.csv)
    src = read_probes_csv(SHARED_REF / "exp_pressure_sensor_P1.csv") if SHARED_REF.exists() else None
    if src is None:
        pytest.skip(f"{SHARED_REF} not present")
    np.testing.assert_allclose(ref["t"], src["time"] / math.sqrt(9.81 / 1.0), rtol=1e-5)
    np.testing.assert_allclose(ref["value"], src["P1"] * 1000.0 * 9.81 * 1.0, rtol=1e-5, atol=1e-3)


@pytest.mark.parametrize("name, d0", [("dam_break_lee2011", 0.05), ("dam_break_colagrossi", 0.1)])
def test_dam_break_case_smoke_run(name, d0):
    case = load_case(CASES / f"{name}.yaml",
                     overrides=[f"particles.spacing={d0}", "time.end=0.005", "output.format=none"])
    sim = Simulation(case, progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    assert res.summary["n_steps"] >= 3
    for probe in case.probes:
        assert np.all(np.isfinite(sim.series[probe.name]))
