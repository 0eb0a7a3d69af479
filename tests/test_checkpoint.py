"""Checkpoint and resume: a resumed run's probes equal an uninterrupted run's (to round-off);
Ctrl-C writes a checkpoint and exits 130."""
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from conftest import tank_case
from ispher.case import case_from_dict
from ispher.io import read_probes_csv
from ispher.simulation import Simulation


def _case(end):
    data = tank_case(d0=0.04, end=end)
    data["output"] = {"interval": 0.01, "format": "xdmf"}
    return case_from_dict(data, source="<test>")


def test_resumed_run_equals_uninterrupted_run(tmp_path):
    full = Simulation(_case(0.08), out_dir=tmp_path / "full", progress=False)
    assert full.run().status == "ok"

    def stop_midway(sim, _):
        if sim.t >= 0.035:
            sim._stop_requested = True

    part = Simulation(_case(0.08), out_dir=tmp_path / "part", progress=False, checkpoint_every=0.02)
    res = part.run(on_step=[stop_midway])
    assert res.status == "failed" and res.summary["guard"] == "interrupted"
    assert (tmp_path / "part" / "checkpoint.npz").exists()
    t_stop = part.t
    resumed = Simulation(_case(0.08), out_dir=tmp_path / "part", progress=False, resume=True)
    assert resumed.t == t_stop
    assert resumed.run().status == "ok"

    a = read_probes_csv(tmp_path / "full" / "probes.csv")
    b = read_probes_csv(tmp_path / "part" / "probes.csv")
    assert np.array_equal(a["t"], b["t"])  # no row lost or repeated
    np.testing.assert_allclose(b["bottom"], a["bottom"], rtol=1e-10, atol=0)
    sa = json.loads((tmp_path / "full" / "summary.json").read_text())
    sb = json.loads((tmp_path / "part" / "summary.json").read_text())
    assert sa["n_steps"] == sb["n_steps"]
    import xml.etree.ElementTree as ET
    times = [float(t.get("Value")) for t in ET.parse(tmp_path / "part" / "particles.xdmf").getroot().iter("Time")]
    assert len(times) == len(set(times)) and times == sorted(times)
    assert len(times) == len([float(t.get("Value")) for t in
                              ET.parse(tmp_path / "full" / "particles.xdmf").getroot().iter("Time")])


def test_a_resumed_run_keeps_checkpointing_at_the_interrupted_runs_interval(tmp_path):
    """Resuming without --checkpoint-every again keeps the interval the checkpoint was written with,
    so a long run resumed once still leaves recent checkpoints; a new interval overrides it."""
    out = tmp_path / "run"

    def stop_midway(sim, _):
        if sim.t >= 0.025:
            sim._stop_requested = True

    first = Simulation(_case(0.08), out_dir=out, progress=False, checkpoint_every=0.02)
    assert first.run(on_step=[stop_midway]).status == "failed"
    assert float(np.load(out / "checkpoint.npz")["clock.t"]) < 0.03
    again = Simulation(_case(0.08), out_dir=out, progress=False, resume=True)
    assert again.checkpoint_every == 0.02
    assert again.run().status == "ok"
    ck = np.load(out / "checkpoint.npz")
    assert float(ck["clock.t"]) >= 0.06 - 1e-9  # written on the way (0.04, 0.06), not left at 0.025
    assert float(ck["clock.checkpoint_every"]) == 0.02
    overridden = Simulation(_case(0.1), out_dir=out, progress=False, resume=True, checkpoint_every=0.005)
    assert overridden.checkpoint_every == 0.005
    assert overridden.t < overridden.next_checkpoint <= overridden.t + 0.005 + 1e-12


def _column(end, **sections):
    """A water column collapsing in the tank: particles move, the neighbour list is rebuilt."""
    data = tank_case(d0=0.04, end=end, time={"end": end, "cfl": 0.3},
                     geometry={"fluid_blocks": [{"origin": [0.0, 0.0], "size": [0.16, 0.32]}]},
                     probes=[{"name": "right", "position": [0.4, 0.02]}, {"name": "bottom", "position": [0.1, 0.0]}],
                     **sections)
    data["output"] = {"interval": 0.02, "format": "xdmf"}
    return case_from_dict(data, source="<test>")


def test_a_resumed_run_remembers_the_shifts_speeds(tmp_path):
    """With shifting.velocity_memory each particle's remembered speed is part of the state: the
    collapsing column resumed from its checkpoint at 0.04 s repeats the uninterrupted run to 0.07 s.
    (That the memory changes a run where speeds fall is tests/test_inert_options.py's control.)"""
    out = tmp_path / "run"
    memory = {"shifting": {"velocity_memory": 10.0}}
    full = Simulation(_column(0.07, **memory), out_dir=out, progress=False, checkpoint_every=0.04)
    assert full.run().status == "ok"
    a = read_probes_csv(out / "probes.csv")
    resumed = Simulation(_column(0.07, **memory), out_dir=out, progress=False, resume=True)
    assert 0.04 - 1e-12 <= resumed.t < 0.07
    assert resumed.stepper.shift_speed.max() > 0.3  # m/s: the checkpoint's memory, not zeros
    assert resumed.run().status == "ok"
    b = read_probes_csv(out / "probes.csv")
    assert np.array_equal(a["t"], b["t"]) and (b["t"] > resumed.resumed_from).sum() >= 3
    for name in ("right", "bottom"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-10, atol=0)


@pytest.mark.slow  # ~10 s
def test_resume_from_a_periodic_checkpoint_of_a_moving_flow_repeats_the_run(tmp_path):
    """A collapsing column run to t2 = 0.1 s with checkpoints every 0.04 s, then resumed from the
    last one (0.08 s) to t2 again: the rows after the checkpoint are dropped and redone, and equal
    the first run's (neighbour lists rebuilt, particles moving)."""
    out = tmp_path / "run"
    full = Simulation(_column(0.1), out_dir=out, progress=False, checkpoint_every=0.04)
    assert full.run().status == "ok"
    a = read_probes_csv(out / "probes.csv")
    da = read_probes_csv(out / "diagnostics.csv")
    resumed = Simulation(_column(0.1), out_dir=out, progress=False, resume=True)
    assert 0.08 - 1e-12 <= resumed.t < 0.1
    assert resumed.run().status == "ok"
    b = read_probes_csv(out / "probes.csv")
    db = read_probes_csv(out / "diagnostics.csv")
    assert np.array_equal(a["t"], b["t"]) and (b["t"] > resumed.resumed_from).sum() >= 3
    assert max(full.diag["v_max"]) > 0.3  # m/s: a real flow, not a tank at rest
    for name in ("right", "bottom"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-10, atol=0)
    for name in ("t", "dt", "E_den", "E_div", "ppe_iterations", "v_max"):
        np.testing.assert_allclose(db[name], da[name], rtol=1e-10, atol=0)


def test_ctrl_c_writes_a_checkpoint_and_resume_finishes(tmp_path):
    f = tmp_path / "tank.yaml"
    data = tank_case(d0=0.03, end=5.0)
    f.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "ispher", "run", str(f), "--out", str(out), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    diag = out / "diagnostics.csv"
    deadline = time.time() + 300
    while time.time() < deadline:
        if diag.exists() and len(diag.read_text().splitlines()) > 20:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert "checkpoint" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and s["guard"] == "interrupted"
    r = subprocess.run([sys.executable, "-m", "ispher", "run", "--resume", str(out), "--quiet",
                        "--set", "time.end=" + str(round(s["t_end"] + 0.02, 6))],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "summary.json").read_text())["status"] == "ok"


def test_progress_of_a_resumed_run_counts_from_the_checkpoint(monkeypatch):
    """After --resume at t = 5 s (step 1000), rate and ETA come from the steps run since then
    (they printed '9576 steps/s, ETA 1 s' at the first line of a resumed 33 000-particle run)."""
    import io

    import ispher.simulation as simulation

    monkeypatch.delenv("CI", raising=False)
    clock = iter([0.0, 100.0, 110.0])  # construction, start() at the resume, the update 10 s later
    monkeypatch.setattr(simulation.time, "perf_counter", lambda: next(clock))
    stream = io.StringIO()
    p = simulation.Progress(10.0, enabled=True, stream=stream)
    p.start(5.0, 1000)
    p.update(t=6.0, dt=1e-3, step=1100, iters=7)
    line = stream.getvalue()
    assert "10.0 steps/s" in line and "ETA 40 s" in line, line
