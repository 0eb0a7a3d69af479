"""Stability at the extremes, short versions (the full map: tools/stability_map.py, docs/stability.md).

- Large Courant numbers on the coarse Hu & Kashiwagi dam break: the run stops on a guard, through
  the real command line, with exit 1, a message naming the guard and what to try, summary.json
  ``status: failed``, and finite probe values up to the last good state (no NaN, no hang); the
  same case at C = 1 reaches the end.
- A coarse tank (10 particles over the depth) held at rest: pressure within 2 % of rho g (H - y)
  at the bottom and mid-depth (the hydrostatic acceptance of tests/test_hydrostatic.py), speed
  under 1 % of sqrt(g H), drift under a tenth of D0, no particle outside the tank or through a wall.
- The violent solitary wave (cases/solitary_violent_slope.yaml: H/d = 0.6 on a 1:10 slope, 10
  particles over the depth) at alpha = 0 and alpha = 1 to 0.8 s: reaches the end, the crest
  arrives at the toe on time and at full height; at a large Courant number it stops on a guard
  (exit 1, status failed, finite probes).
"""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import CASES, ROOT
from ispher.guards import GUARDS
from output_checks import probes_rows

DAM = CASES / "dam_break_hu_kashiwagi.yaml"


def run_dam_break(tmp_path, cfl, end):
    out = tmp_path / f"cfl{cfl}"
    r = subprocess.run([sys.executable, "-m", "ispher", "run", str(DAM), "--out", str(out), "--quiet",
                        "--set", "particles.spacing=0.02", "--set", f"time.end={end}", "--set", f"time.cfl={cfl}",
                        "--set", "output.format=none"], capture_output=True, text=True, timeout=300, cwd=ROOT)
    return r, out, json.loads((out / "summary.json").read_text())


def assert_stopped_on_a_guard(r, out, s, what, *, end):
    """A run that must have failed on a named guard before any NaN: exit 1, the guard and what to
    try in stderr, status and reason in summary.json, finite probes up to the failure."""
    assert s["status"] == "failed", f"no Courant number up to 10 made {what} fail"
    assert r.returncode == 1, r.stderr
    assert s["guard"] in GUARDS and s["guard"] != "non_finite", s["reason"]  # caught before any NaN
    assert f"ispher: run failed: {s['guard']}: " in r.stderr and "time.cfl" in r.stderr  # what to try
    assert s["reason"].startswith(f"{s['guard']}: ") and s["t_end"] < end
    probes = probes_rows(out / "probes.csv")
    assert probes["t"][-1] == pytest.approx(s["t_end"]) and all(np.isfinite(v).all() for v in probes.values())


def test_large_courant_number_stops_on_a_guard_not_nan(tmp_path):
    """Up the ladder C = 4, 8, 10 until a run fails (measured: C = 4 fails at 0.38 s, left_domain;
    where exactly depends on the step sequence, docs/stability.md)."""
    for cfl in (4, 8, 10):
        r, out, s = run_dam_break(tmp_path, cfl, 1.0)
        if s["status"] != "ok":
            break
    assert_stopped_on_a_guard(r, out, s, "the coarse dam break", end=1.0)


def test_the_same_dam_break_at_courant_1_reaches_the_end(tmp_path):
    r, _, s = run_dam_break(tmp_path, 1.0, 1.0)
    assert r.returncode == 0, r.stderr
    assert s["status"] == "ok" and s["t_end"] == pytest.approx(1.0) and s["wall_crossings"] == 0


def test_coarse_tank_held_at_rest(make_tank):
    from ispher.simulation import Simulation
    from ispher.stability import RestMonitor

    sim = Simulation(make_tank(d0=0.04, end=1.0), progress=False)  # 10 particles over the 0.4 m depth
    monitor = RestMonitor(sim, every=0.25)
    result = sim.run(on_step=[monitor])
    assert result.status == "ok", result.reason
    assert [round(s.t, 2) for s in monitor.samples] == [0.0, 0.25, 0.5, 0.75, 1.0]
    w = monitor.worst(after=0.5)
    assert w["p_error_bottom"] < 0.02 and w["p_error_mid"] < 0.02, w
    assert w["speed_max"] < 0.01 * math.sqrt(9.81 * 0.4), w
    assert w["drift_max_d0"] < 0.1 and w["n_outside"] == 0 and w["wall_crossings"] == 0, w


def test_the_rest_shift_is_shut_by_a_flow_and_stays_shut(make_tank):
    """The rest shift (``shifting.at_rest``) acts only while the water is at rest: its gate is 1 at rest, 0 as soon as any
    fluid particle moves faster than u_g, and it stays shut while the remembered speed decays over tau (a
    standing wave's velocities vanish twice a period; a gate without memory fed the sloshing tank)."""
    from ispher.simulation import Simulation

    st = Simulation(make_tank(d0=0.04, end=1.0), progress=False).stepper
    u_g, tau = st.shift_rest_speed, st.shift_rest_memory
    assert u_g == pytest.approx(0.005 * math.sqrt(9.81 * 0.4)) and tau == pytest.approx(25 * math.sqrt(0.4 / 9.81))
    speed = np.zeros(st.P.n_fluid)  # |u| of each fluid particle
    assert st._rest_gate(speed, 1e-3) == 1.0
    speed[7] = 2.0 * u_g  # one particle is enough
    assert st._rest_gate(speed, 1e-3) == 0.0
    speed[:] = 0.0
    assert st._rest_gate(speed, 0.5 * tau) == 0.0  # remembered: 2 u_g e^-0.5 = 1.21 u_g
    assert st._rest_gate(speed, 1.0 * tau) == pytest.approx((1.0 - (2.0 * math.exp(-1.5)) ** 2) ** 2)
    assert st.resume_state()["rest_speed"] == pytest.approx(2.0 * u_g * math.exp(-1.5))


def test_rest_monitor_sees_drift_and_leaks(make_tank):
    from ispher.simulation import Simulation
    from ispher.stability import RestMonitor

    sim = Simulation(make_tank(d0=0.04, end=0.1), progress=False)
    monitor = RestMonitor(sim, every=1.0)
    P = sim.particles
    start5 = P.x[5].copy()
    P.x[3] += [0.0, 0.02]  # half a spacing up
    P.x[5] = [-0.01, 0.2]  # through the left wall
    P.permute_fluid(np.roll(np.arange(P.n_fluid), 7))  # drift is by particle id, not by row
    s = monitor.sample(sim)
    assert s.n_outside == 1
    assert s.drift_max_d0 == pytest.approx(max(0.5, np.linalg.norm([-0.01, 0.2] - start5) / 0.04))
    P.x[np.flatnonzero(P.x[:P.n_fluid, 0] < 0)[0]] = [0.02, 0.3]
    assert monitor.sample(sim).n_outside == 0


# --------------------------------------------------------------------------- solitary waves
VIOLENT = CASES / "solitary_violent_slope.yaml"  # H/d = 0.6 on a 1:10 slope, 10 particles over d = 0.1 m


def run_violent(tmp_path, *sets, timeout=600):
    # the timeout catches a hang, not slowness: a cold numba cache on a loaded machine took > 120 s
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "ispher", "run", str(VIOLENT), "--out", str(out), "--quiet",
                        "--set", "output.format=none", *(a for s in sets for a in ("--set", s))],
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    return r, out, json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("alpha", [0, 1])
def test_violent_solitary_wave_at_pure_source_terms(tmp_path, alpha):
    """H/d = 0.6 at 10 particles over the depth, alpha = 0 and 1, to 0.8 s (the crest has passed
    the toe of the slope and is shoaling): the run reaches the end, nothing crosses a wall, the
    probes stay finite, and the crest reaches the toe at about its speed sqrt(g (d + H)) with its
    height (measured over 3 s: G_toe max 0.068 m at alpha = 0, 0.075 m at alpha = 1, at 0.54-0.55 s;
    docs/stability.md)."""
    H, d = 0.06, 0.1
    c = math.sqrt(9.81 * (d + H))
    r, out, s = run_violent(tmp_path, f"ppe.alpha={alpha}", "time.end=0.8")
    assert r.returncode == 0 and s["status"] == "ok", s.get("reason")
    assert s["t_end"] == pytest.approx(0.8) and s["wall_crossings"] == 0
    probes = probes_rows(out / "probes.csv")
    assert all(np.isfinite(v).all() for v in probes.values())
    toe = s["probes"]["G_toe"]
    assert 0.9 * H < toe["max"] < 1.5 * H, toe
    assert toe["t_at_max"] == pytest.approx((1.3 - 0.6) / c, abs=0.1), toe  # crest at x = 0.6 m, toe at 1.3 m
    assert s["probes"]["R"]["max"] < 0.01  # no run-up yet: the shoreline is 1 m further on


def test_violent_solitary_wave_at_large_courant_number_stops_on_a_guard(tmp_path):
    """Up the ladder C = 4, 8, 10 until the violent case fails (measured: C = 3 reaches 3 s, C = 4
    stops at 0.55 s on left_domain, a particle pushed through the flat bed under the crest)."""
    for cfl in (4, 8, 10):
        r, out, s = run_violent(tmp_path, f"time.cfl={cfl}", "time.end=1.0")
        if s["status"] != "ok":
            break
    assert_stopped_on_a_guard(r, out, s, "the violent solitary wave", end=1.0)
