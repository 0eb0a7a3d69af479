"""kill -9 never corrupts what a run has written, and ``--resume`` continues from the checkpoint.

The run writes an XDMF and a VTU frame every 2 ms of simulated time (every step or two).
One kill is deterministic: the process SIGKILLs itself in the middle of writing an HDF5
frame, after the frame's group and first datasets were flushed to the file and before the
frame is complete (``guard_patches.kill_in_h5_write``). The others come from outside at
moments drawn at random once output exists. After each: the XDMF index parses and every h5
dataset it references opens with the shape it declares, every PVD frame reads, every line of
probes.csv and diagnostics.csv parses, and the checkpoint loads. The resumed run then equals
the uninterrupted one: the same frame times and the same probe values.
"""
import random
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from conftest import ROOT, tank_case
from ispher.checkpoint import load_checkpoint
from output_checks import probes_rows, pvd_frames, summary, xdmf_frames

END = 0.05
KILL_FRAME = 12  # t ~ 0.026 s; checkpoints every 0.01 s


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    data = tank_case(d0=0.04, end=END)
    data["output"] = {"interval": 0.002, "format": "both"}
    f = tmp_path_factory.mktemp("case") / "tank.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.fixture(scope="module")
def uninterrupted(case_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("full") / "out"
    r = subprocess.run([sys.executable, "-m", "ispher", "run", str(case_file), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return out


def start(case_file, out, fault=""):
    code = "import sys; from ispher.cli import main; main(prog_name='ispher')"
    if fault:
        code = (f"import sys; sys.path.insert(0, {str(ROOT / 'tests')!r}); import guard_patches; "
                f"guard_patches.install({fault}); " + code.split("; ", 1)[1])
    return subprocess.Popen([sys.executable, "-c", code, "run", str(case_file), "--out", str(out), "--quiet",
                             "--checkpoint-every", "0.01", "--set", "time.end=100"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)


def assert_readable(out):
    frames = xdmf_frames(out / "particles.xdmf")
    times = [t for t, _ in frames]
    assert times and times == sorted(set(times))
    for _, arrays in frames:
        assert {"points", "pressure", "velocity", "density", "kind", "free_surface"} <= set(arrays)
    vtu = pvd_frames(out / "particles.pvd")
    assert vtu and all(m.points.shape[0] == frames[0][1]["points"].shape[0] for _, m in vtu)
    probes = probes_rows(out / "probes.csv")
    probes_rows(out / "diagnostics.csv")
    ck = load_checkpoint(out / "checkpoint.npz")
    assert float(ck["clock"]["t"]) <= probes["t"][-1]
    return times


def resume_and_compare(out, uninterrupted):
    r = subprocess.run([sys.executable, "-m", "ispher", "run", "--resume", str(out), "--quiet",
                        "--set", f"time.end={END}"], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert summary(out)["status"] == "ok"
    a, b = probes_rows(uninterrupted / "probes.csv"), probes_rows(out / "probes.csv")
    assert np.array_equal(a["t"], b["t"])
    np.testing.assert_allclose(b["bottom"], a["bottom"], rtol=1e-10, atol=0)
    assert [t for t, _ in xdmf_frames(out / "particles.xdmf")] == \
        [t for t, _ in xdmf_frames(uninterrupted / "particles.xdmf")]
    assert [t for t, _ in pvd_frames(out / "particles.pvd")] == \
        [t for t, _ in pvd_frames(uninterrupted / "particles.pvd")]


def test_kill_9_inside_an_h5_frame_write(case_file, uninterrupted, tmp_path):
    out = tmp_path / "out"
    proc = start(case_file, out, fault=f"'kill_in_h5_write', frame={KILL_FRAME}")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == -signal.SIGKILL, err
    times = assert_readable(out)
    assert len(times) == KILL_FRAME  # the frame cut short is not in the index
    assert not (out / "summary.json").exists()  # the process had no chance to write one
    resume_and_compare(out, uninterrupted)


@pytest.mark.slow  # ~10 s: two runs killed from outside
def test_kill_9_at_random_moments(case_file, uninterrupted, tmp_path):
    rng = random.Random(7)
    for trial in range(2):
        out = tmp_path / f"out{trial}"
        proc = start(case_file, out)
        deadline = time.time() + 120
        while time.time() < deadline and not (out / "checkpoint.npz").exists():
            time.sleep(0.02)
        time.sleep(rng.uniform(0.0, 0.3))  # a few more frames: the kill lands anywhere in the loop
        proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=60)
        assert proc.returncode == -signal.SIGKILL
        assert_readable(out)
        if trial == 0 and float(load_checkpoint(out / "checkpoint.npz")["clock"]["t"]) < END - 0.01:
            resume_and_compare(out, uninterrupted)
