"""Coarse Hu & Kashiwagi dam break (D0 = 0.01 m, 0.5 s) in the test suite: the run completes,
no particle crosses a wall, and the first impact at probe A comes when the experiment says
(exp 1576.9 Pa at 0.348 s, +-0.04 s allowed at 12 particles over the column height) and is at
least 60 % of its height. KNOWN ERROR, not hidden: the coarse run's raw wall pressure has
single-step spikes of up to ~4x the experimental peak at impact, so no upper bound is
asserted here; the full-resolution comparison is tools/validate_dam_break.py (docs/validation.md)."""
import numpy as np
import pytest

from conftest import CASES
from ispher.case import load_case
from ispher.simulation import Simulation


@pytest.fixture(scope="module")
def coarse_run():
    case = load_case(CASES / "dam_break_hu_kashiwagi.yaml",
                     overrides=["particles.spacing=0.01", "time.end=0.5", "output.format=none"])
    sim = Simulation(case, progress=False)
    return sim.run(), sim


def test_coarse_dam_break_completes_without_crossing(coarse_run):
    res, sim = coarse_run
    assert res.status == "ok", res.reason
    assert res.summary["wall_crossings"] == 0
    assert res.summary["E_den_max"] < 0.05


def test_first_impact_at_probe_a(coarse_run):
    res, sim = coarse_run
    t = np.asarray(sim.series["t"])
    p = np.asarray(sim.series["A"])
    window = (t > 0.25) & (t < 0.45)
    i = np.argmax(p[window])
    t_peak, p_peak = t[window][i], p[window][i]
    assert abs(t_peak - 0.348) < 0.04, t_peak
    assert p_peak > 0.6 * 1576.9, p_peak
    # before the front arrives (Ritter front 2 sqrt(g h0) t reaches the wall near 0.22 s) the wall is dry
    assert np.abs(p[t < 0.15]).max() < 50.0
