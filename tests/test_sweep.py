"""ispher sweep: spec parsing, the product and its names, up-front validation, failures that do not
stop the others, skip-complete re-runs, the table, and the same table from a Dask cluster."""
import io
import json
import os
import subprocess
import sys

import pytest
import yaml

from conftest import tank_case
from ispher.sweep import SweepError, Variation, expand, parse_spec, parse_vary, resolve_members
from ispher.sweep.driver import run_sweep
from ispher.sweep.runner import LocalPool, SweepProgress
from ispher.sweep.table import metric_column, read_sweep_csv

# Coarse tank at rest (8 x 8 fluid particles, ~35 steps): about a second a member.
FAST = dict(d0=0.05, end=0.05)


def write_case(path, **kw):
    path.write_text(yaml.safe_dump(tank_case(**{**FAST, **kw})))
    return path


# --------------------------------------------------------------------------- specs
def test_range_includes_stop_despite_float_round_off():
    values = parse_spec("0:1:0.1")
    assert len(values) == 11 and values[-1] == 1.0 and values[3] == 0.3 and values[7] == 0.7
    # (0.3 - 0) / 0.1 = 2.9999999999999996: a naive floor would drop the stop
    assert parse_spec("0:0.3:0.1") == (0.0, 0.1, 0.2, 0.3)
    assert parse_spec("0:1:0.3") == (0.0, 0.3, 0.6, 0.9)  # stop not on the grid: not added
    assert parse_spec("1:0:-0.25") == (1.0, 0.75, 0.5, 0.25, 0.0)
    assert parse_spec("0.004") == (0.004,)


def test_comma_list_keeps_yaml_types():
    assert parse_spec("0,0.03,1") == (0, 0.03, 1)
    assert parse_spec("ruge_stuben,none") == ("ruge_stuben", "none")
    assert parse_spec("[1.18,0.01],[1.18,0.02]") == ([1.18, 0.01], [1.18, 0.02])
    assert parse_spec("null,{model: sps, cs: 0.25}") == (None, {"model": "sps", "cs": 0.25})  # SPS off / on


@pytest.mark.parametrize("spec, words", [
    ("0:1", "start:stop:step"), ("0:1:0", "never reaches"), ("1:0:0.1", "never reaches"),
    ("0:x:0.1", "stop 'x'"), ("", "empty"), ("0,,1", "empty item"), ("0.1,0.1", "repeats"),
])
def test_bad_specs_are_named(spec, words):
    with pytest.raises(SweepError, match=words):
        parse_vary(f"ppe.alpha={spec}")


def test_vary_needs_a_key():
    with pytest.raises(SweepError, match="KEY=SPEC"):
        parse_vary("0:1:0.1")


# --------------------------------------------------------------------------- product and names
def test_product_order_and_folder_names():
    members = expand([Variation("ppe.alpha", (0.0, 0.05)), Variation("particles.spacing", (0.02, 0.01, 1.0))])
    assert len(members) == 6
    assert [m.params["ppe.alpha"] for m in members] == [0.0] * 3 + [0.05] * 3  # first key slowest
    assert members[1].name == "ppe.alpha=0.0__particles.spacing=0.01"
    assert members[2].overrides == ["ppe.alpha=0.0", "particles.spacing=1.0"]
    assert len({m.name for m in members}) == 6


def test_long_or_colliding_names_fall_back_to_short_stable_names():
    long = expand([Variation("probes.0.position", ([1.180000001, 0.0100000001],)),
                   Variation("description", ("x" * 100,))])
    assert long[0].name.startswith("member0000-")
    clash = expand([Variation("name", ("a/b", "a_b"))])
    assert clash[0].name != clash[1].name and all(m.name.startswith("member") for m in clash)
    assert expand([Variation("name", ("a/b", "a_b"))])[1].name == clash[1].name  # stable


def test_a_key_varied_twice_is_an_error():
    with pytest.raises(SweepError, match="varied twice"):
        expand([Variation("ppe.alpha", (0,)), Variation("ppe.alpha", (1,))])


# --------------------------------------------------------------------------- validation
def test_bad_member_key_or_value_fails_before_anything_runs(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    out = tmp_path / "sweep"
    with pytest.raises(SweepError) as err:
        run_sweep(case, [parse_vary("ppe.alpah=0,1"), parse_vary("ppe.alpha=0.5,1.5")], out_dir=out,
                  progress=False)
    text = str(err.value)
    assert "--vary ppe.alpah: ppe.alpah: unknown key; did you mean 'alpha'?" in text
    assert "ppe.alpha = 1.5: must be <= 1" in text
    assert text.count("unknown key") == 1  # once, not once per member
    assert not out.exists()


def test_cli_bad_sweep_exits_2_and_writes_nothing(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    r = subprocess.run([sys.executable, "-m", "ispher", "sweep", str(case), "--vary", "ppe.alpha=0,2",
                        "--out", str(tmp_path / "sweep")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "--vary ppe.alpha: ppe.alpha = 2: must be <= 1" in r.stderr
    assert not (tmp_path / "sweep").exists()


def test_cli_sweep_runs_and_reports_failed_members(tmp_path):
    case = write_case(tmp_path / "tank.yaml")
    args = [sys.executable, "-m", "ispher", "sweep", str(case), "--vary", "ppe.alpha=0,1", "--vary",
            "ppe.max_iter=1", "--jobs", "2", "--out", str(tmp_path / "sweep"), "--metric", "E_den_max"]
    r = subprocess.run(args, capture_output=True, text=True, timeout=300, env={**os.environ, "CI": ""})
    assert r.returncode == 1, r.stderr  # both members fail: one PCG iteration
    assert "2 members: 0 ok (0 already complete), 2 failed" in r.stdout
    assert "sweep: 2/2 done (2 failed), 0 running, 0 queued" in r.stderr  # plain progress lines off a terminal
    assert "failed: ppe.alpha=0__ppe.max_iter=1: ppe_not_converged" in r.stderr
    assert (tmp_path / "sweep" / "sweep.png").exists()


def test_metric_names_what_is_allowed():
    assert metric_column(None, ["A", "B"]) == "A_max"
    assert metric_column("B:t_at_max", ["A", "B"]) == "B_t_at_max"
    assert metric_column("E_den_max", ["A"]) == "E_den_max"
    with pytest.raises(SweepError, match="allowed: A:max, A:t_at_max"):
        metric_column("C:max", ["A"])


# --------------------------------------------------------------------------- runs
@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    """Four members, two of which fail fast (one PCG iteration cannot converge)."""
    root = tmp_path_factory.mktemp("sweep")
    case = write_case(root / "tank.yaml")
    out = root / "out"
    variations = [parse_vary("ppe.alpha=0,1"), parse_vary("ppe.max_iter=500,1")]
    first = run_sweep(case, variations, out_dir=out, jobs=2, progress=False)
    return case, out, variations, first


def test_the_workers_share_the_cores_out_and_record_their_threads(sweep_dir, tmp_path):
    """One worker at a time gets every core; two on two cores get one thread each (the fixture's
    jobs=2 members). summary.json says how many threads a member ran on."""
    from ispher.sweep.runner import worker_threads

    assert worker_threads(1, 2) == 2 and worker_threads(2, 2) == 1 and worker_threads(3, 2) == 1
    assert worker_threads(2, 8) == 4 and worker_threads(1, None) >= 1
    case, out, _, _ = sweep_dir
    for row in read_sweep_csv(out / "sweep.csv"):
        assert json.loads((out / row["member"] / "summary.json").read_text())["numba_threads"] == 1
    alone = run_sweep(case, [parse_vary("ppe.alpha=0.5")], out_dir=tmp_path / "alone", jobs=1, progress=False)
    summary = json.loads((tmp_path / "alone" / alone.rows[0]["member"] / "summary.json").read_text())
    cap = int(os.environ.get("NUMBA_NUM_THREADS") or 10 ** 6)
    assert summary["status"] == "ok" and summary["numba_threads"] == min(worker_threads(1), cap)


def test_a_failing_member_does_not_lose_the_others(sweep_dir):
    case, out, variations, first = sweep_dir
    rows = read_sweep_csv(out / "sweep.csv")
    assert [r["member"] for r in rows] == ["ppe.alpha=0__ppe.max_iter=500", "ppe.alpha=0__ppe.max_iter=1",
                                           "ppe.alpha=1__ppe.max_iter=500", "ppe.alpha=1__ppe.max_iter=1"]
    by_iter = {r["ppe.max_iter"]: [] for r in rows}
    for r in rows:
        by_iter[r["ppe.max_iter"]].append(r)
    assert all(r["status"] == "ok" and r["reason"] == "" for r in by_iter["500"])
    assert all(r["status"] == "failed" and "ppe_not_converged" in r["reason"] for r in by_iter["1"])
    for r in by_iter["500"]:  # the tank's bottom probe reads about rho g H = 3924 Pa
        assert 3500 < float(r["bottom_max"]) < 4500 and float(r["wall_time_s"]) > 0
        assert float(r["E_den_max"]) < 0.01 and r["E_div_max"] != ""
    assert set(rows[0]) >= {"member", "ppe.alpha", "ppe.max_iter", "status", "reason", "wall_time_s",
                            "bottom_max", "bottom_t_at_max", "E_den_max", "E_div_max"}
    assert first.n_failed == 2 and (out / "sweep.png").stat().st_size > 1000
    assert (out / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_rerun_skips_complete_members_and_reruns_a_missing_one(sweep_dir):
    case, out, variations, _ = sweep_dir
    ok = ["ppe.alpha=0__ppe.max_iter=500", "ppe.alpha=1__ppe.max_iter=500"]
    mtimes = {m: (out / m / "summary.json").stat().st_mtime_ns for m in ok}
    again = run_sweep(case, variations, out_dir=out, jobs=2, progress=False)
    assert sorted(n for n, o in again.outcomes.items() if o.skipped) == ok
    assert all((out / m / "summary.json").stat().st_mtime_ns == mtimes[m] for m in ok)
    # a sweep killed before one member finished: its summary.json is missing
    (out / ok[1] / "summary.json").unlink()
    third = run_sweep(case, variations, out_dir=out, jobs=2, progress=False)
    assert [n for n, o in third.outcomes.items() if o.skipped] == [ok[0]]
    assert (out / ok[0] / "summary.json").stat().st_mtime_ns == mtimes[ok[0]]
    assert json.loads((out / ok[1] / "summary.json").read_text())["status"] == "ok"
    rows = {r["member"]: r for r in read_sweep_csv(out / "sweep.csv")}
    assert rows[ok[1]]["status"] == "ok"


def test_a_changed_case_is_not_taken_as_complete(sweep_dir, tmp_path):
    case, out, variations, _ = sweep_dir
    result = run_sweep(case, [parse_vary("ppe.alpha=0")], base_overrides=["ppe.max_iter=500", "time.end=0.02"],
                       out_dir=out, jobs=1, progress=False)
    (name, outcome), = result.outcomes.items()
    assert name == "ppe.alpha=0" and not outcome.skipped and abs(outcome.summary["t_end"] - 0.02) < 1e-12


def test_a_member_that_raises_is_recorded_failed(tmp_path):
    from ispher.sweep.runner import run_member

    summary = run_member("particles: {spacing: -1}\n", str(tmp_path / "m"))
    assert summary["status"] == "failed" and summary["reason"].startswith("CaseError: ")
    assert json.loads((tmp_path / "m" / "summary.json").read_text())["status"] == "failed"


def test_progress_counts_done_running_failed(monkeypatch):
    from ispher.sweep.runner import MemberOutcome

    monkeypatch.delenv("CI", raising=False)  # under CI the non-terminal progress is off by design

    stream = io.StringIO()
    p = SweepProgress(3, workers=2, enabled=True, stream=stream)
    p.start(2, 1)
    p.member_done("a", MemberOutcome("failed", "boom"))
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("sweep: 1/3 done (0 failed, 1 already complete), 2 running, 0 queued")
    assert lines[1].startswith("sweep: 2/3 done (1 failed, 1 already complete), 1 running") and "a: FAILED: boom" in lines[1]


def test_progress_rewrites_one_line_on_a_terminal():
    from ispher.sweep.runner import MemberOutcome

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    p = SweepProgress(2, workers=2, enabled=True, stream=stream)
    p.start(2, 0)
    p.member_done("a", MemberOutcome("ok", None))
    p.member_done("b", MemberOutcome("failed", "boom"))
    p.close()
    text = stream.getvalue()
    assert text.count("\n") == 1 and text.endswith("\n") and text.count("\r") == 3
    assert "sweep: 2/2 done (1 failed), 0 running, 0 queued" in text.split("\r")[-1]


def test_progress_is_quiet_under_ci(monkeypatch):
    monkeypatch.setenv("CI", "true")
    stream = io.StringIO()
    p = SweepProgress(1, workers=1, enabled=True, stream=stream)
    p.start(1, 0)
    p.close()
    assert stream.getvalue() == ""


def _comparable(rows):
    drop = {"wall_time_s"}
    return [{k: v for k, v in r.items() if k not in drop} for r in rows]


def test_dask_local_cluster_gives_the_same_table_as_the_process_pool(tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed "
                                                            "(pip install 'ispher[cluster]')")
    from ispher.sweep.runner import DaskCluster

    case = write_case(tmp_path / "tank.yaml")
    variations = [parse_vary("ppe.alpha=0,1"), parse_vary("ppe.max_iter=500,1"),
                  parse_vary("time.cfl=0.1,0.2")]
    local = run_sweep(case, variations, out_dir=tmp_path / "pool", backend=LocalPool(2), progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  ) as cluster, distributed.Client(cluster) as client:
        on_dask = run_sweep(case, variations, out_dir=tmp_path / "dask", backend=DaskCluster(client=client),
                            progress=False)
    pool_rows = read_sweep_csv(tmp_path / "pool" / "sweep.csv")
    dask_rows = read_sweep_csv(tmp_path / "dask" / "sweep.csv")
    assert len(pool_rows) == 8 and local.n_failed == on_dask.n_failed == 4
    assert _comparable(pool_rows) == _comparable(dask_rows)


def test_scheduler_without_distributed_is_a_clear_error(monkeypatch):
    from ispher.sweep.runner import make_backend

    monkeypatch.setitem(sys.modules, "distributed", None)  # import fails as if not installed
    with pytest.raises(SweepError, match=r"pip install 'ispher\[cluster\]'"):
        make_backend(scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(SweepError, match="expected a Dask scheduler address"):
        make_backend(scheduler="localhost:8786")


@pytest.mark.parametrize("summary, kept", [
    ({"status": "ok"}, True),
    ({"status": "failed", "guard": "speed_limit", "reason": "speed_limit: ..."}, True),
    ({"status": "failed", "guard": "interrupted", "reason": "interrupted by the user"}, False),
    ({"status": "failed", "reason": "CaseError: ..."}, False),  # a crash: no guard
])
def test_keep_failed_skips_only_runs_a_guard_stopped(tmp_path, summary, kept):
    from ispher.case import dump_case
    from ispher.sweep.runner import completed_summary

    case = write_case(tmp_path / "tank.yaml")
    (member,) = resolve_members(case, expand([Variation("time.cfl", (0.1,))]))
    folder = tmp_path / member.name
    folder.mkdir()
    (folder / "case.yaml").write_text(dump_case(member.case))
    (folder / "summary.json").write_text(json.dumps(summary))
    assert (completed_summary(member, folder, keep_failed=True) is not None) == kept
    assert (completed_summary(member, folder) is not None) == (summary["status"] == "ok")


def test_a_sweep_killed_midway_reruns_only_the_missing_members(tmp_path):
    """kill -9 of the whole sweep (driver and worker) after its first member finished; the same command
    again skips what was complete (untouched) and runs the rest."""
    import signal
    import time

    case = write_case(tmp_path / "tank.yaml", end=0.3)  # about 2 s a member on one worker
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ispher", "sweep", str(case), "--vary", "ppe.alpha=0,0.25,0.5,0.75,1",
           "--jobs", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 240
        done = []
        while not done and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)
            done = [p.parent.name for p in out.glob("*/summary.json")]
        assert done and proc.poll() is None, "the sweep ended before it could be killed midway"
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    complete = sorted(p.parent.name for p in out.glob("*/summary.json"))
    assert 1 <= len(complete) < 5
    mtimes = {m: (out / m / "summary.json").stat().st_mtime_ns for m in complete}
    again = run_sweep(case, [parse_vary("ppe.alpha=0,0.25,0.5,0.75,1")], out_dir=out, jobs=1, progress=False)
    assert sorted(n for n, o in again.outcomes.items() if o.skipped) == complete
    assert all((out / m / "summary.json").stat().st_mtime_ns == mtimes[m] for m in complete)
    rows = read_sweep_csv(out / "sweep.csv")
    assert len(rows) == 5 and all(r["status"] == "ok" for r in rows)
