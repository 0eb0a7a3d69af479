"""Every guard fires through the real command line: ``ispher run`` exits 1 with a message naming
the guard and what to try, summary.json says ``status: failed`` and why, and the output holds
the last good state (probes.csv and diagnostics.csv whole up to it, the last XDMF frame at
that time and finite, the checkpoint readable).

Where physics alone cannot make a guard fire quickly and deterministically, a fault from
``guard_patches`` is installed in the subprocess before the CLI starts (an infinite pressure
from a solver that claims convergence, a speed reported to the Δt control, a particle pushed
behind the floor); the guard itself, the run and the writers are the real ones.
"""
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT, tank_case
from ispher.checkpoint import load_checkpoint
from output_checks import assert_last_good_state_saved, probes_rows, summary

D0 = 0.04
CHECKPOINT_EVERY = 0.002  # s: the faults act after ~1 ms


def run_cli(tmp_path, data, *args, fault=None):
    f = tmp_path / "case.yaml"
    f.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    install = ""
    if fault is not None:
        install = (f"sys.path.insert(0, {str(ROOT / 'tests')!r}); import guard_patches; "
                   f"guard_patches.install({fault!r}{', spacing=%r' % D0 if fault == 'wall_crossing' else ''}); ")
    code = f"import sys; {install}from ispher.cli import main; main(prog_name='ispher')"
    r = subprocess.run([sys.executable, "-c", code, "run", str(f), "--out", str(out), "--quiet", *args],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    return r, out


def tank(**kw):
    data = tank_case(d0=D0, end=0.1, **kw)
    data["output"] = {"interval": 0.01, "format": "xdmf"}
    return data


def falling_block(**kw):
    """A block released 0.2 m above the floor: free fall, v = g t."""
    return tank(geometry={"fluid_blocks": [{"origin": [0.0, 0.2], "size": [0.4, 0.2]}]}, **kw)


CASES = {
    # guard: (case, --set overrides, fault, text the message must contain besides the guard name)
    "non_finite": (tank(), [], "non_finite", "non-finite position"),
    "speed_limit": (falling_block(), ["--set", "guards.max_speed=0.3"], None, "faster than guards.max_speed = 0.3"),
    "left_domain": (tank(fluid={"gravity": [0.0, 50.0]}, time={"end": 1.0, "cfl": 0.4}), [], None,
                    "left the domain"),
    "wall_crossing": (tank(), [], "wall_crossing", "crossed a wall"),
    "ppe_not_converged": (tank(), ["--set", "ppe.max_iter=1", "--set", "ppe.tol=1e-14"], None,
                          "1 iterations, relative residual"),
    "dt_collapse": (tank(), [], "dt_collapse", "time step collapsed"),
}
TRY = {"non_finite": "Try a smaller time.cfl", "speed_limit": "Try a smaller time.cfl",
       "left_domain": "try a smaller time.cfl", "wall_crossing": "more boundaries.dummy_layers",
       "ppe_not_converged": "a larger ppe.max_iter", "dt_collapse": "set guards.max_speed"}


@pytest.mark.parametrize("guard", list(CASES))
def test_guard_fires_with_message_exit_code_and_saved_state(tmp_path, guard):
    data, overrides, fault, text = CASES[guard]
    r, out = run_cli(tmp_path, data, "--checkpoint-every", str(CHECKPOINT_EVERY), *overrides, fault=fault)
    assert r.returncode == 1, r.stderr
    assert f"run failed: {guard}: " in r.stderr and text in r.stderr and TRY[guard] in r.stderr, r.stderr
    s = summary(out)
    assert s["status"] == "failed" and s["guard"] == guard and s["reason"].startswith(f"{guard}: "), s
    assert text in s["reason"]
    assert_last_good_state_saved(out, t_end=s["t_end"], n_steps=s["n_steps"])
    if s["t_end"] >= CHECKPOINT_EVERY:
        ck = load_checkpoint(out / "checkpoint.npz")
        assert CHECKPOINT_EVERY - 1e-12 <= float(ck["clock"]["t"]) <= s["t_end"]
        assert f"checkpoint.npz holds t = {float(ck['clock']['t']):.4f} s" in r.stderr
        assert "--resume" in r.stderr
    if guard == "ppe_not_converged":  # the very first solve fails: the initial state is the last good one
        assert s["n_steps"] == 0 and s["t_end"] == 0.0
    else:
        assert s["n_steps"] >= 4
    if guard not in ("ppe_not_converged", "wall_crossing"):
        assert (out / "checkpoint.npz").exists()  # these two stop before the first checkpoint


def test_speed_limit_run_resumes_from_its_checkpoint_with_a_new_bound(tmp_path):
    r, out = run_cli(tmp_path, falling_block(), "--checkpoint-every", "0.02", "--set", "guards.max_speed=0.3")
    assert r.returncode == 1 and summary(out)["guard"] == "speed_limit"
    t_ck = float(load_checkpoint(out / "checkpoint.npz")["clock"]["t"])
    r = subprocess.run([sys.executable, "-m", "ispher", "run", "--resume", str(out), "--quiet",
                        "--set", "guards.max_speed=auto", "--set", "time.end=0.07"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    s = summary(out)
    assert s["status"] == "ok" and s["resumed_from"] == t_ck and abs(s["t_end"] - 0.07) < 1e-12
    t = probes_rows(out / "probes.csv")["t"]
    assert (t[1:] > t[:-1]).all() and t[-1] == s["t_end"]  # the rows after the checkpoint were replaced


def test_wall_crossing_warn_counts_and_goes_on(tmp_path):
    r, out = run_cli(tmp_path, tank(time={"end": 0.03}), "--set", "guards.wall_crossing=warn",
                     fault="wall_crossing")
    assert r.returncode == 0, r.stderr
    assert "warning: 1 fluid particles crossed a wall" in r.stderr and "guards.wall_crossing: warn" in r.stderr
    s = summary(out)
    assert s["status"] == "ok" and s["wall_crossings"] == 1


def test_escaped_remove_takes_water_thrown_over_the_top_out_of_the_flow_and_goes_on(tmp_path):
    """guards.escaped: remove - the left_domain scene (gravity pointing up, the water leaves the
    open tank through its top) runs to its end: each particle that leaves is parked at rest
    outside the domain, written with kind 4, counted in summary.json, and warned about once."""
    sys.path.insert(0, str(ROOT / "tools"))
    from _refdata import particle_frames

    data = CASES["left_domain"][0]
    r, out = run_cli(tmp_path, data, "--set", "guards.escaped=remove")
    assert r.returncode == 0, r.stderr
    assert "were removed from the flow (guards.escaped: remove" in r.stderr
    s = summary(out)
    n = s["n_fluid"]
    assert s["status"] == "ok" and s["t_end"] == pytest.approx(1.0) and s["particles_removed"] == n
    frames = particle_frames(out)
    kinds = [int((fr["kind"] == 4).sum()) for fr in frames]
    x, u = frames[-1]["x"][:n], frames[-1]["u"][:n]  # the fluid rows come first
    assert kinds[0] == 0 and kinds[-1] == n and all(b >= a for a, b in zip(kinds, kinds[1:]))  # none comes back
    assert (x[:, 1] < -1.0).all() and (u == 0.0).all()  # parked below the domain, at rest


def test_escaped_particles_stop_the_run_by_default(tmp_path):
    r, out = run_cli(tmp_path, CASES["left_domain"][0])
    assert r.returncode == 1 and "guards.escaped: remove" in r.stderr


def test_auto_speed_bound_is_ten_free_fall_speeds_over_the_scene_height(make_tank):
    from ispher.geometry.build import build
    from ispher.guards import StateGuard

    case = make_tank(d0=D0)  # tank walls 0.6 m high, water 0.4 m deep
    guard = StateGuard.from_case(case, build(case)[1])
    assert guard.max_speed == pytest.approx(10 * (2 * 9.81 * 0.6) ** 0.5)
    assert guard.max_speed_auto and guard.stop_on_crossing


def test_domain_top_raises_the_left_domain_bound_and_refuses_one_below_the_walls(make_tank):
    """guards.domain_top lets a splash thrown above twice the scene's height fall back instead of
    stopping the run (the Robertson bore throws particles 8 m above its reef); a top below the
    walls is refused at build time (ispher check and run), naming the key."""
    from ispher.geometry.build import GeometryError, build

    auto = build(make_tank(d0=D0))[1].domain_hi[1]
    raised = build(make_tank(d0=D0, guards={"domain_top": 5.0}))[1].domain_hi[1]
    assert raised == pytest.approx(5.0) and 0.6 < auto < 2.0  # walls 0.6 m high
    with pytest.raises(GeometryError, match="guards.domain_top = 0.3 m lies below"):
        build(make_tank(d0=D0, guards={"domain_top": 0.3}))


def test_one_pass_state_check_flags_exactly_what_the_named_guards_catch():
    """The compiled pass that lets a clean state through without the numpy checks is False for each
    fault the named guards report (so those checks, and their messages, run whenever one is there)."""
    import numpy as np

    from ispher.guards import _state_passes

    rng = np.random.default_rng(2)
    lo, hi = np.array([0.0, 0.0]), np.array([1.0, 2.0])
    x = rng.uniform(0.1, 0.9, (50, 2))
    u = rng.uniform(-1.0, 1.0, (50, 2))
    p = rng.uniform(0.0, 1e3, 60)
    assert _state_passes(x, u, p, 4.0, lo, hi)
    faults = []
    for arr, index, value in ((x, (7, 1), np.nan), (u, (3, 0), np.inf), (p, 55, np.nan), (u, (9, 1), 2.01),
                              (x, (4, 0), -1e-9), (x, (4, 1), 2.0 + 1e-9)):
        bad = arr.copy()
        bad[index] = value
        args = {"x": x, "u": u, "p": p}
        args[next(k for k, v in args.items() if v is arr)] = bad
        faults.append(_state_passes(args["x"], args["u"], args["p"], 4.0, lo, hi))
    assert not any(faults)
    assert _state_passes(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), 4.0, lo, hi)
