"""ispher ensemble: the peak of the ensemble mean against a known answer, the common grid, and a small
real ensemble of a coarse tank at rest (its table recomputed from each member's own probes.csv),
with bad input reported before anything runs."""
import json
import os
import subprocess
import sys

import numpy as np
import yaml

from conftest import tank_case
from ispher.io import read_probes_csv
from ispher.study.ensemble import common_grid, peak_statistics, run_ensemble
from ispher.sweep.table import read_sweep_csv


def test_the_peak_of_the_mean_of_pulses_apart_in_time_is_lower_than_their_own_peaks():
    """Two Gaussian pulses of unit height and width s, at -d and +d: their mean peaks at t = 0 with
    exp(-d^2 / 2 s^2) (one maximum for d < s); each pulse's own peak is 1, at -d and +d (standard
    deviation of the two times: d sqrt 2). This is why an experiment's mean of repeated series has
    a lower peak than its repeats, and why a model is compared with it the same way."""
    s, d = 0.004, 0.002
    grid = np.linspace(-0.05, 0.05, 20001)
    pulses = np.array([np.exp(-0.5 * ((grid - c) / s) ** 2) for c in (-d, d)])
    st = peak_statistics(grid, pulses, None)
    assert abs(st["peak_of_mean"] - np.exp(-0.5 * (d / s) ** 2)) < 1e-6
    assert abs(st["time_of_peak"]) < 1e-5
    assert abs(st["members_peak_mean"] - 1.0) < 1e-6 and st["members_peak_sd"] < 1e-6
    assert abs(st["members_time_sd"] - d * np.sqrt(2)) < 1e-5
    # the bootstrap draws both pulses, one of them twice, or the other: the spread of the peak is real
    assert 0.01 < st["peak_of_mean_se"] < 1.0 - np.exp(-0.5 * (d / s) ** 2)
    # a window keeps the peak inside it
    assert st["window"] is None and peak_statistics(grid, pulses, (0.01, 0.05))["time_of_peak"] >= 0.01
    assert peak_statistics(grid, pulses, (0.2, 0.3))["peak_of_mean"] is None  # past the record


def test_identical_members_have_no_spread():
    grid = np.linspace(0.0, 1.0, 1001)
    one = np.sin(np.pi * grid)
    st = peak_statistics(grid, np.array([one, one, one]), None)
    assert st["peak_of_mean_se"] == 0.0 and st["members_peak_sd"] == 0.0 and st["time_of_peak"] == 0.5


def test_the_common_grid_merges_the_sample_times_and_the_mean_on_it_is_exact():
    """Two records with different steps: the grid holds both sets of times up to the shorter end, so
    the mean of two one-step spikes keeps each at half its height, where a uniform grid would cut it."""
    a = np.linspace(0.0, 1.0, 101)             # steps of 0.01
    b = np.sort(np.r_[np.linspace(0.0, 0.8, 401), 0.4003])  # steps of 0.002 and one odd sample
    grid = common_grid([a, b])
    assert grid[-1] == 0.8 and set(np.round(b, 12)) <= set(np.round(grid, 12)) and 0.5 in grid
    spike_a, spike_b = np.where(np.isclose(a, 0.5), 1.0, 0.0), np.where(b == 0.4003, 1.0, 0.0)
    mean = 0.5 * (np.interp(grid, a, spike_a) + np.interp(grid, b, spike_b))
    assert mean[grid == 0.5][0] == 0.5 and mean[grid == 0.4003][0] == 0.5


def _tank(tmp_path):
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(tank_case(d0=0.05, end=0.05)))
    return path


def test_a_small_ensemble_writes_the_mean_and_spread_of_its_members(tmp_path):
    """Three members of a tank at rest, 1e-4 D0 apart: ensemble.csv is the mean and standard deviation
    of the members' own series on the common grid, ensemble.json the peak of that mean; a second call
    with another window re-measures without running a member again."""
    case, out = _tank(tmp_path), tmp_path / "ens"
    res = run_ensemble(case, members=3, jitter=1e-4, out_dir=out, windows=["0.01:0.05"], progress=False, jobs=1)
    assert res.ok and len(res.ok) == 3 and not res.failed
    rows = read_sweep_csv(out / "sweep.csv")
    assert [r["particles.jitter_seed"] for r in rows] == ["0", "1", "2"]
    members = [read_probes_csv(out / r["member"] / "probes.csv") for r in rows]
    table = read_probes_csv(out / "ensemble.csv")
    on_grid = np.array([np.interp(table["t"], m["t"], m["bottom"]) for m in members])
    assert np.allclose(table["bottom_mean"], on_grid.mean(axis=0), rtol=1e-8)
    assert np.allclose(table["bottom_sd"], on_grid.std(axis=0, ddof=1), rtol=1e-6, atol=1e-9)
    assert table["bottom_sd"].max() > 0.0  # the starts differ, so the series do
    stats = json.loads((out / "ensemble.json").read_text())
    peak = stats["probes"]["bottom"][0]
    assert stats["members"] == 3 and peak["window"] == [0.01, 0.05]
    assert stats["member_folders"] == [r["member"] for r in rows]
    assert 0.01 <= peak["time_of_peak"] <= 0.05
    assert np.isclose(peak["peak_of_mean"], table["bottom_mean"][table["t"] >= 0.01].max(), rtol=1e-8)  # 9 digits
    assert abs(peak["peak_of_mean"] / (1000.0 * 9.81 * 0.4) - 1.0) < 0.1  # the bottom of 0.4 m of water
    assert (out / "ensemble.png").stat().st_size > 0
    stamps = [(out / r["member"] / "summary.json").stat().st_mtime_ns for r in rows]
    again = run_ensemble(case, members=3, jitter=1e-4, out_dir=out, windows=["0.0:0.02"], progress=False, jobs=1)
    assert [(out / r["member"] / "summary.json").stat().st_mtime_ns for r in rows] == stamps
    assert again.stats["probes"]["bottom"][0]["window"] == [0.0, 0.02]


def test_cli_bad_ensemble_lists_every_problem_exits_2_and_runs_nothing(tmp_path):
    case, out = _tank(tmp_path), tmp_path / "ens"
    r = subprocess.run([sys.executable, "-m", "ispher", "ensemble", str(case), "--members", "4", "--window", "0.3:0.1",
                        "--smooth", "9", "--out", str(out)], capture_output=True, text=True, timeout=120,
                       env={**os.environ, "CI": "1"})
    assert r.returncode == 2 and "ispher: invalid ensemble" in r.stderr
    assert "--window 0.3:0.1: expected t0:t1" in r.stderr and "--smooth 9: expected a running-mean width" in r.stderr
    assert not out.exists()
    r = subprocess.run([sys.executable, "-m", "ispher", "ensemble", str(case), "--members", "1", "--jitter", "0",
                        "--window", "0.3:0.1", "--set", "ppe.alpha=7", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--members 1: an ensemble needs at least 2 members" in r.stderr
    assert "--jitter 0: the start offset" in r.stderr and "ppe.alpha = 7: must be <= 1" in r.stderr
    assert not out.exists()
