"""ispher calibrate: target parsing, the bracketing search on analytic responses, and a real
calibration of the rest density of a tank whose answer is known (pressure scales with rho0)."""
import math

import numpy as np
import pytest
import yaml

from conftest import tank_case
from ispher.sweep import SweepError
from ispher.sweep.calibrate import (
    CalibrationFailed, bracketing_search, calibrate, parse_range, parse_target, target_error,
)
from ispher.sweep.runner import LocalPool


def counted(fn):
    calls = []

    def evaluate(xs):
        calls.extend(xs)
        return [fn(x) for x in xs]
    return evaluate, calls


def test_root_of_a_monotone_response_in_few_runs():
    evaluate, calls = counted(lambda a: 1000.0 * (a - 0.0537) ** 1 + 30 * (a - 0.0537) ** 2)
    method, converged, why = bracketing_search(evaluate, 0.0, 1.0, signed=True, tol=0.5, xtol=1e-4, max_runs=12)
    assert method == "brent_root" and converged and "tol" in why
    best = min(calls, key=lambda a: abs(a - 0.0537))
    assert abs(best - 0.0537) < 5e-4 and len(calls) <= 6
    assert calls[:2] == [0.0, 1.0]  # the ends first, in one batch


def test_no_sign_change_minimises_the_absolute_error():
    # peak response with a maximum inside the range: the target 2.0 is never reached
    evaluate, calls = counted(lambda a: 1.5 - 4 * (a - 0.3) ** 2 - 2.0)
    method, converged, why = bracketing_search(evaluate, 0.0, 1.0, signed=True, tol=0.0, xtol=1e-3, max_runs=30)
    assert method == "brent_bounded_min" and not converged and "not reached" in why
    assert abs(min(calls, key=lambda a: abs(1.5 - 4 * (a - 0.3) ** 2 - 2.0)) - 0.3) < 2e-3


def test_interior_sign_change_switches_to_root_finding():
    # both ends overshoot the target; the response dips below it in the middle (as alpha does on a dam break)
    response = lambda a: 3000.0 - 9000.0 * a * (1.0 - a)  # noqa: E731; crosses 1576.9 at a = 0.215, 0.785
    evaluate, calls = counted(lambda a: response(a) - 1576.9)
    method, converged, _ = bracketing_search(evaluate, 0.0, 1.0, signed=True, tol=5.0, xtol=1e-4, max_runs=20)
    assert method == "brent_bounded_min+brent_root" and converged
    best = min(calls, key=lambda a: abs(response(a) - 1576.9))
    assert abs(response(best) - 1576.9) <= 5.0


def test_a_jump_across_the_target_is_not_reported_as_converged():
    evaluate, calls = counted(lambda a: (800.0 if a > 0.4 else 2500.0) - 1576.9)
    method, converged, why = bracketing_search(evaluate, 0.0, 1.0, signed=True, tol=15.0, xtol=1e-3,
                                               max_runs=30)
    assert method == "brent_root" and not converged and "jumps" in why
    assert min(c for c in calls if c > 0.4) - max(c for c in calls if c <= 0.4) <= 1e-3


def test_rms_target_minimises():
    evaluate, calls = counted(lambda a: abs(a - 0.62) * 10)
    method, converged, _ = bracketing_search(evaluate, 0.0, 1.0, signed=False, tol=0.0, xtol=1e-3, max_runs=40)
    assert method == "brent_bounded_min" and converged
    assert abs(min(calls, key=lambda a: abs(a - 0.62)) - 0.62) < 2e-3


def test_budget_and_failed_ends():
    evaluate, calls = counted(lambda a: math.exp(5 * a) - 2.0)
    _, converged, why = bracketing_search(evaluate, 0.0, 1.0, signed=True, tol=0.0, xtol=1e-9, max_runs=4)
    assert not converged and "--max-runs 4" in why and len(calls) == 4
    with pytest.raises(CalibrationFailed, match="end"):
        bracketing_search(lambda xs: [None if x == 1.0 else x for x in xs], 0.0, 1.0, signed=True, tol=0.0,
                          xtol=1e-3, max_runs=5)


def test_target_and_range_parsing(tmp_path):
    t = parse_target("A:max=1576.9", ["A"])
    assert t.signed and t.value == 1576.9
    series = tmp_path / "exp.csv"
    series.write_text("t,A\n0.0,0\n0.1,10\n0.2,20\n")
    t = parse_target(f"A:csv={series}", ["A"])
    assert not t.signed and list(t.values) == [0, 10, 20]
    with pytest.raises(SweepError, match="no probe 'B'.*probes: A"):
        parse_target("B:max=1", ["A"])
    with pytest.raises(SweepError, match="PROBE:max=VALUE"):
        parse_target("A=1", ["A"])
    with pytest.raises(SweepError, match="not a finite number"):
        parse_target("A:max=big", ["A"])
    with pytest.raises(SweepError, match="cannot read"):
        parse_target(f"A:csv={tmp_path / 'missing.csv'}", ["A"])
    assert parse_range("0:1") == (0.0, 1.0)
    with pytest.raises(SweepError, match="LO < HI"):
        parse_range("1:0")


def test_rms_error_interpolates_the_run_on_the_target_times(tmp_path):
    (tmp_path / "probes.csv").write_text("t,A\n0.0,0.0\n1.0,10.0\n")
    series = tmp_path / "exp.csv"
    series.write_text("t,A\n0.25,3.5\n0.5,5.0\n2.0,99\n")  # the sample past the run is ignored
    metric, error = target_error(parse_target(f"A:csv={series}", ["A"]), {"status": "ok"}, tmp_path)
    assert metric == error == pytest.approx(math.sqrt((1.0 ** 2 + 0.0) / 2))
    assert target_error(parse_target("A:max=1", ["A"]), {"status": "failed"}, tmp_path) is None


@pytest.fixture(scope="module")
def tank_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cal") / "tank.yaml"
    path.write_text(yaml.safe_dump(tank_case(d0=0.05, end=0.05)))
    return path


def test_calibrates_the_rest_density_against_a_peak(tank_file, tmp_path):
    """With gravity fixed the PPE source is a density ratio, so every pressure scales with rho0:
    the peak at rho0 is rho0 / 1000 times the peak at 1000, and the answer is known."""
    with LocalPool(2) as pool:
        ref = calibrate(tank_file, key="fluid.density", target="bottom:max=1", lo=1000, hi=1001,
                        out_dir=tmp_path / "ref", max_runs=2, backend=pool)
        peak_1000 = ref.evaluations[0].metric
        assert 0.9 < peak_1000 / (1000 * 9.81 * 0.4) < 1.15  # about rho g H
        seen = []
        result = calibrate(tank_file, key="fluid.density", target=f"bottom:max={peak_1000 * 1.234}", lo=900,
                           hi=1500, out_dir=tmp_path / "cal", tol=1e-3 * peak_1000, backend=pool,
                           on_evaluation=seen.append)
    assert result.converged and result.method == "brent_root"
    assert abs(result.best.value - 1234) < 1.0 and abs(result.best.error) <= 1e-3 * peak_1000
    assert len(result.evaluations) <= 4 and len(seen) == len(result.evaluations)
    rows = (tmp_path / "cal" / "calibrate.csv").read_text().splitlines()
    assert rows[0] == "run,fluid.density,metric,error,status,reason,member" and len(rows) == len(seen) + 1


def test_calibrates_against_a_time_series(tank_file, tmp_path):
    ref_dir = tmp_path / "ref"
    with LocalPool(2) as pool:
        ref = calibrate(tank_file, key="fluid.density", target="bottom:max=1", lo=1000, hi=1001, out_dir=ref_dir,
                        max_runs=2, backend=pool)
        probes = np.loadtxt(ref_dir / ref.evaluations[0].member / "probes.csv", delimiter=",", skiprows=1)
        series = tmp_path / "measured.csv"
        np.savetxt(series, np.c_[probes[::3, 0], 1.1 * probes[::3, 1]], delimiter=",", header="t,bottom",
                   comments="")
        rms_ref = float(np.sqrt(np.mean(probes[::3, 1] ** 2)))
        result = calibrate(tank_file, key="fluid.density", target=f"bottom:csv={series}", lo=900, hi=1400,
                           out_dir=tmp_path / "cal", tol=0.01 * rms_ref, max_runs=12, backend=pool)
    assert result.converged and result.method == "brent_bounded_min"
    assert abs(result.best.value - 1100) < 12


def test_a_bad_key_is_named_before_anything_runs(tank_file, tmp_path):
    with pytest.raises(SweepError, match="fluid.densty: unknown key; did you mean 'density'"):
        calibrate(tank_file, key="fluid.densty", target="bottom:max=1", lo=0, hi=1, out_dir=tmp_path / "c")
    with pytest.raises(SweepError, match=r"--key ppe.alpha --range 0:2: ppe.alpha = 2.0: must be <= 1"):
        calibrate(tank_file, key="ppe.alpha", target="bottom:max=1", lo=0, hi=2, out_dir=tmp_path / "c")
    assert not (tmp_path / "c").exists()


def test_a_probe_that_never_moved_gives_no_metric_and_says_why(tmp_path):
    from ispher.sweep.calibrate import missing_metric_reason

    target = parse_target("A:max=1576.9", ["A"])
    dry = {"status": "ok", "t_end": 0.45, "probes": {"A": {"max": 0.0, "min": 0.0, "t_at_max": 0.0}}}
    assert target_error(target, dry, tmp_path) is None
    assert "probe A stayed at 0" in missing_metric_reason(target, dry) and "time.end = 0.45" in missing_metric_reason(
        target, dry)
    wet = {"status": "ok", "probes": {"A": {"max": 12.0, "min": 0.0}}}
    assert target_error(target, wet, tmp_path) == (12.0, 12.0 - 1576.9)


def test_calibrating_on_a_probe_the_water_never_reaches_fails_naming_time_end(tmp_path):
    data = tank_case(d0=0.05, end=0.05)
    data["probes"].append({"name": "dry", "position": [0.0, 0.55]})  # on the left wall, above the water
    path = tmp_path / "tank.yaml"
    path.write_text(yaml.safe_dump(data))
    with LocalPool(2) as pool, pytest.raises(CalibrationFailed, match="lengthen time.end"):
        calibrate(path, key="fluid.density", target="dry:max=100", lo=1000, hi=1001, out_dir=tmp_path / "c",
                  max_runs=2, backend=pool)
    rows = (tmp_path / "c" / "calibrate.csv").read_text().splitlines()
    assert all(",no_metric,probe dry stayed at 0" in row for row in rows[1:]) and len(rows) == 3
