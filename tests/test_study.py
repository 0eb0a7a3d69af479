"""ispher study: the Pareto front, each reference form's error measure on series with a known answer,
input errors that name what is allowed, and small real studies on a coarse tank at rest (the table's
rows recomputed from each member's own probes.csv; a failed member has no error and is off the front)."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import tank_case
from ispher.io import read_probes_csv
from ispher.study import pareto_front, parse_reference, parse_window
from ispher.study.driver import run_study
from ispher.study.reference import finest_member, measure
from ispher.sweep import SweepError, expand, parse_vary, resolve_members
from ispher.sweep.runner import LocalPool
from ispher.sweep.table import read_sweep_csv

# Coarse tank at rest (8 x 8 fluid particles at D0 = 0.05 m, ~35 steps to 0.05 s): about a second a member.
FAST = dict(d0=0.05, end=0.05)
RHO_G_H = 1000.0 * 9.81 * 0.4  # the bottom probe reads about this


def write_case(path, **kw):
    path.write_text(yaml.safe_dump(tank_case(**{**FAST, **kw})))
    return path


# --------------------------------------------------------------------------- Pareto front
def test_front_drops_dominated_points():
    pts = [(1.0, 10.0), (2.0, 5.0), (3.0, 6.0), (4.0, 1.0), (2.5, 5.0), (5.0, 1.0)]
    # (3, 6) is beaten by (2, 5); (2.5, 5) by (2, 5) (slower, equally accurate); (5, 1) by (4, 1)
    assert pareto_front(pts) == [True, True, False, True, False, False]


def test_front_keeps_both_of_two_equal_points_and_the_better_of_equal_cost():
    assert pareto_front([(1.0, 2.0), (1.0, 2.0), (3.0, 1.0)]) == [True, True, True]
    assert pareto_front([(1.0, 2.0), (1.0, 3.0)]) == [True, False]


def test_missing_points_are_off_the_front_and_dominate_nothing():
    pts = [None, (2.0, 5.0), (1.0, math.nan), (3.0, 4.0), (0.5, None)]
    assert pareto_front(pts) == [False, True, False, True, False]
    assert pareto_front([]) == [] and pareto_front([None]) == [False]


# --------------------------------------------------------------------------- measures on known series
def pulse(t, centre, height, width=0.005):
    return height * np.exp(-((t - centre) / width) ** 2)


def test_peak_error_is_relative_in_value_and_time_and_combined():
    ref = parse_reference("A:peak=1600@0.35", ["A"])
    t = np.linspace(0.0, 0.5, 5001)
    p = pulse(t, 0.30, 2000.0) + pulse(t, 0.45, 5000.0)  # a higher second peak outside the window
    m = measure(ref, t, p, window=(0.2, 0.4))
    assert m.columns["A_peak"] == pytest.approx(2000.0) and m.columns["A_t_peak"] == pytest.approx(0.30)
    assert m.columns["peak_error"] == pytest.approx(0.25)
    assert m.columns["t_peak_error"] == pytest.approx(-0.05)
    assert m.error == pytest.approx(math.hypot(0.25, 0.05 / 0.35))
    whole = measure(ref, t, p)  # no window: the larger, later peak
    assert whole.columns["A_peak"] == pytest.approx(5000.0) and whole.columns["t_peak_error"] == pytest.approx(0.10)


def test_csv_rms_interpolates_onto_reference_times_inside_the_run(tmp_path):
    series = tmp_path / "exp.csv"
    ref_t = np.arange(-10, 71) / 100  # reaches outside the run's span 0..0.5 on both sides
    series.write_text("t,A\n" + "".join(f"{float(a)!r},{float(3 * a + 1)!r}\n" for a in ref_t))
    ref = parse_reference(f"A:csv={series}", ["A", "B"])
    t = np.linspace(0.0, 0.5, 11)  # coarse: linear interpolation of a line is exact
    run = 3 * t + 1 + 2.0  # offset by 2 everywhere
    m = measure(ref, t, run)
    inside = ((ref_t >= 0.0) & (ref_t <= 0.5)).sum()
    assert m.error == pytest.approx(2.0) and m.columns["n_compared"] == inside == 51
    bumped = run + np.where(t > 0.3, 4.0, 0.0)  # differs from the reference only after 0.3 s
    assert measure(ref, t, bumped, window=(0.0, 0.25)).error == pytest.approx(2.0)
    assert measure(ref, t, bumped).error > 2.5
    assert measure(ref, t[:1], run[:1]).error is None  # one sample spans nothing


def test_finest_rms_against_the_reference_members_series():
    ref = parse_reference("finest", ["bottom", "side"])
    assert ref.kind == "finest" and ref.probe == "bottom"  # the first probe
    fine_t = np.linspace(0.0, 1.0, 101)
    fine = np.sin(fine_t)
    t = np.linspace(0.0, 1.0, 1001)
    m = measure(ref, t, np.sin(t) + np.where(t >= 0.5, 1.0, -1.0), finest=(fine_t, fine))
    assert m.error == pytest.approx(1.0, abs=1e-3) and m.columns["rms_error"] == m.error


def test_finest_member_is_the_smallest_resolved_value_of_every_key(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    variations = [parse_vary("particles.spacing=0.05,0.04"), parse_vary("ppe.tol=1e-4,1e-10,1e-6")]
    members = expand(variations)  # ppe.tol values are YAML strings ('1e-4'): compared as the case reads them
    resolved = resolve_members(case, members)
    assert finest_member(resolved, variations, "--reference finest").params == {
        "particles.spacing": 0.04, "ppe.tol": "1e-10"}
    alpha = [parse_vary("ppe.alpha=0,1")]
    with pytest.raises(SweepError, match="--vary ppe.alpha has no finer direction.*particles.spacing, time.cfl"):
        finest_member(resolve_members(case, expand(alpha)), alpha, "--reference finest")
    one = [parse_vary("time.cfl=0.1")]
    with pytest.raises(SweepError, match="at least two members"):
        finest_member(resolve_members(case, expand(one)), one, "--reference finest")


# --------------------------------------------------------------------------- input errors
@pytest.mark.parametrize("text, words", [
    ("A:max=1576.9", "expected PROBE:peak=VALUE@TIME"),
    ("A:peak=1576.9", "VALUE and TIME finite numbers"),
    ("A:peak=big@0.3", "VALUE and TIME finite numbers"),
    ("A:peak=1576.9@0", "TIME > 0 s"),
    ("A:peak=0@0.3", "VALUE must be non-zero"),
    ("B:peak=1@0.3", "the case has no probe 'B' (probes: A, A_face)"),
    ("A:finest=x", "expected PROBE:peak=VALUE@TIME"),
    ("finest:", "expected PROBE:peak"),
    ("A:csv=/nonexistent/exp.csv", "cannot read /nonexistent/exp.csv"),
])
def test_bad_reference_names_the_form_and_what_is_allowed(text, words):
    with pytest.raises(SweepError, match=None) as err:
        parse_reference(text, ["A", "A_face"])
    assert str(err.value).startswith(f"--reference {text}: ") and words in str(err.value), str(err.value)


@pytest.mark.parametrize("text, words", [
    ("0.3", "expected t0:t1"), ("0.4:0.3", "0 <= t0 < t1"), ("a:b", "expected t0:t1"),
    ("2:3", "starts at or after the members' time.end = 1 s"),
    ("0.1:0.2", "the reference peak's time 0.348 s is outside the window"),
])
def test_bad_window_is_named(text, words):
    ref = parse_reference("A:peak=1576.9@0.348", ["A"])
    with pytest.raises(SweepError, match=None) as err:
        parse_window(text, t_end=1.0, reference=ref)
    assert str(err.value).startswith(f"--window {text}: ") and words in str(err.value), str(err.value)
    assert parse_window("0.3:0.4", t_end=1.0, reference=ref) == (0.3, 0.4)


def test_cli_bad_reference_exits_2_and_runs_nothing(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    out = tmp_path / "study"
    r = subprocess.run([sys.executable, "-m", "ispher", "study", str(case), "--vary", "time.cfl=0.1,0.2",
                        "--reference", "bottom:peak=3924", "--out", str(out)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "ispher: invalid study" in r.stderr
    assert "--reference bottom:peak=3924: expected PROBE:peak=VALUE@TIME" in r.stderr
    assert not out.exists()


def test_bad_vary_value_is_reported_before_anything_runs(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    with pytest.raises(SweepError, match="--vary time.cfl: time.cfl = 20: must be <= 10"):
        run_study(case, [parse_vary("time.cfl=0.1,20")], reference="bottom:peak=3924@0.05",
                  out_dir=tmp_path / "study", progress=False)
    assert not (tmp_path / "study").exists()


# --------------------------------------------------------------------------- real studies
def _floats(row, *cols):
    return [float(row[c]) for c in cols]


@pytest.fixture(scope="module")
def tank_study(tmp_path_factory):
    """2 x 2 members (spacing x Courant number) on the coarse tank, measured against the bottom
    pressure's rho g H as a 'peak' at 0.04 s, then again (runs reused) against the finest member."""
    root = tmp_path_factory.mktemp("study")
    case = write_case(root / "tank.yaml")
    out = root / "out"
    variations = [parse_vary("particles.spacing=0.05,0.04"), parse_vary("time.cfl=0.1,0.2")]
    with LocalPool(2) as pool:  # one pool for both studies
        peak = run_study(case, variations, reference=f"bottom:peak={RHO_G_H}@0.04", out_dir=out, backend=pool,
                         progress=False)
        peak_rows = read_sweep_csv(out / "study.csv")
        png = (out / "study.png").read_bytes()
        finest = run_study(case, variations, reference="finest", out_dir=out, backend=pool, progress=False)
    return out, peak, peak_rows, png, finest, read_sweep_csv(out / "study.csv")


def test_study_writes_a_row_per_member_with_its_measured_peak_error(tank_study):
    out, result, rows, png, _, _ = tank_study
    assert [r["member"] for r in rows] == [
        "particles.spacing=0.05__time.cfl=0.1", "particles.spacing=0.05__time.cfl=0.2",
        "particles.spacing=0.04__time.cfl=0.1", "particles.spacing=0.04__time.cfl=0.2"]
    assert list(rows[0]) == ["member", "particles.spacing", "time.cfl", "status", "reason", "wall_time_s",
                             "n_steps", "bottom_peak", "bottom_t_peak", "peak_error", "t_peak_error", "error",
                             "pareto", "note"]
    for r in rows:  # recomputed from the member's own probes.csv
        assert r["status"] == "ok" and int(r["n_steps"]) > 10 and float(r["wall_time_s"]) > 0
        probes = read_probes_csv(out / r["member"] / "probes.csv")
        k = int(np.argmax(probes["bottom"]))
        assert _floats(r, "bottom_peak", "bottom_t_peak") == [probes["bottom"][k], probes["t"][k]]
        rel, dt = probes["bottom"][k] / RHO_G_H - 1, probes["t"][k] - 0.04
        assert float(r["peak_error"]) == pytest.approx(rel) and float(r["t_peak_error"]) == pytest.approx(dt)
        assert float(r["error"]) == pytest.approx(math.hypot(rel, dt / 0.04))
    assert (out / "sweep.csv").exists() and png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000


def test_the_front_is_exactly_the_undominated_members(tank_study):
    _, result, rows, _, _, _ = tank_study
    pts = [_floats(r, "wall_time_s", "error") for r in rows]
    for r, (w, e) in zip(rows, pts):
        beaten = any(w2 <= w and e2 <= e and (w2, e2) != (w, e) for w2, e2 in pts)
        assert r["pareto"] == ("0" if beaten else "1"), (r["member"], pts)
    fastest = min(rows, key=lambda r: float(r["wall_time_s"]))
    best = min(rows, key=lambda r: float(r["error"]))
    assert fastest["pareto"] == best["pareto"] == "1"
    assert [r["member"] for r in result.front] == sorted(
        (r["member"] for r in rows if r["pareto"] == "1"), key=lambda m: next(
            float(r["wall_time_s"]) for r in rows if r["member"] == m))


def test_finest_reference_reuses_the_runs_and_measures_against_the_finest_member(tank_study):
    out, _, _, _, result, rows = tank_study
    assert result.reference_member == "particles.spacing=0.04__time.cfl=0.1"
    ref_row = next(r for r in rows if r["member"] == result.reference_member)
    assert ref_row["note"] == "reference member" and ref_row["error"] == "" and ref_row["pareto"] == ""
    fine = read_probes_csv(out / result.reference_member / "probes.csv")
    for r in rows:
        if r is ref_row:
            continue
        mine = read_probes_csv(out / r["member"] / "probes.csv")
        inside = (fine["t"] >= mine["t"][0]) & (fine["t"] <= mine["t"][-1])
        rms = np.sqrt(np.mean((np.interp(fine["t"][inside], mine["t"], mine["bottom"]) - fine["bottom"][inside]) ** 2))
        assert float(r["rms_error"]) == pytest.approx(rms) and int(r["n_compared"]) == inside.sum()
        assert 0 < rms < 0.2 * RHO_G_H  # a tank at rest: the resolutions agree to a fraction of rho g H


def test_cli_study_with_a_failing_member(tmp_path):
    """One PCG iteration cannot converge: those members fail, have no error and are off the front."""
    case = write_case(tmp_path / "tank.yaml")
    out = tmp_path / "study"
    r = subprocess.run([sys.executable, "-m", "ispher", "study", str(case), "--vary", "time.cfl=0.1,0.2",
                        "--vary", "ppe.max_iter=500,1", "--reference", f"bottom:peak={RHO_G_H}@0.04",
                        "--window", "0.01:0.05", "--smooth", "0.002", "--jobs", "2", "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300, env={**os.environ, "CI": ""})
    assert r.returncode == 1, r.stderr
    rows = read_sweep_csv(out / "study.csv")
    failed = [x for x in rows if x["ppe.max_iter"] == "1"]
    ok = [x for x in rows if x["ppe.max_iter"] == "500"]
    assert len(failed) == len(ok) == 2
    for x in failed:
        assert x["status"] == "failed" and x["reason"].startswith("ppe_not_converged: ")
        assert x["error"] == x["peak_error"] == x["pareto"] == ""
        assert f"failed: {x['member']}: ppe_not_converged" in r.stderr
    for x in ok:
        assert x["status"] == "ok" and x["error"] != "" and x["pareto"] in ("0", "1")
        assert 0.01 <= float(x["bottom_t_peak"]) <= 0.05  # the window
    front = r.stdout.split("Pareto front (fastest first):\n")[1]
    assert "max_iter=1:" not in front and "max_iter=500:" in front
    assert "4 members (2 failed) against bottom peak 3924 at 0.04 s (2 ms running mean)" in r.stdout
    assert (out / "study.png").exists()
    # re-measured without the mean: --keep-failed runs nothing again, the failed members included
    stamps = {x["member"]: (out / x["member"] / "summary.json").stat().st_mtime_ns for x in rows}
    again = subprocess.run([sys.executable, "-m", "ispher", "study", str(case), "--vary", "time.cfl=0.1,0.2",
                            "--vary", "ppe.max_iter=500,1", "--reference", f"bottom:peak={RHO_G_H}@0.04",
                            "--keep-failed", "--jobs", "1", "--out", str(out), "--quiet"],
                           capture_output=True, text=True, timeout=300)
    assert again.returncode == 1, again.stderr
    assert {m: (out / m / "summary.json").stat().st_mtime_ns for m in stamps} == stamps
    rows2 = read_sweep_csv(out / "study.csv")
    assert [x["status"] for x in rows2] == [x["status"] for x in rows]
    assert all(x["error"] == "" for x in rows2 if x["status"] == "failed")
    for x, y in zip(ok, (x for x in rows2 if x["ppe.max_iter"] == "500")):  # raw peak >= its running mean
        assert float(y["bottom_peak"]) >= float(x["bottom_peak"]) - 1e-9


# --------------------------------------------------------------------------- smoothing
def test_running_mean_keeps_a_line_and_spreads_a_one_step_spike():
    from ispher.sweep.measures import running_mean

    t = np.concatenate([np.linspace(0.0, 0.5, 501), np.linspace(0.5, 1.0, 51)[1:]])  # uneven steps
    line = 3.0 * t + 1.0
    inner = (t > 0.01) & (t < 0.99)
    assert np.allclose(running_mean(t, line, 0.02)[inner], line[inner])
    spike = np.zeros_like(t)
    spike[250] = 1000.0  # at t = 0.25, steps of 1 ms: the triangle's area is 1000 * 0.001 = 1
    smoothed = running_mean(t, spike, 0.01)
    assert smoothed[250] == pytest.approx(100.0) and smoothed.max() == pytest.approx(100.0)
    assert np.trapezoid(smoothed, t) == pytest.approx(1.0, rel=1e-2)  # area kept
    with pytest.raises(ValueError, match="> 0 s"):
        running_mean(t, line, 0.0)


def test_smoothed_peak_measure_and_bad_smooth():
    from ispher.study.reference import parse_smooth

    ref = parse_reference("A:peak=100@0.25", ["A"])
    t = np.linspace(0.0, 0.5, 501)
    p = np.zeros_like(t)
    p[250] = 1000.0
    assert measure(ref, t, p).columns["A_peak"] == 1000.0
    smoothed = measure(ref, t, p, smooth=parse_smooth("0.01", t_end=0.5))
    assert smoothed.columns["A_peak"] == pytest.approx(100.0)  # flat within +-4 ms of the spike: the first
    dt = smoothed.columns["t_peak_error"]
    assert -0.0045 < dt < 0 and smoothed.error == pytest.approx(abs(dt) / 0.25, abs=1e-6)
    for bad in ("0", "-1", "x", "0.6"):
        with pytest.raises(SweepError, match=f"--smooth {bad}: expected a running-mean width"):
            parse_smooth(bad, t_end=0.5)
