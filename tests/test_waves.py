"""Waves (issue 4): solitary profile, absorbing zone, paddle laws, gauge/force/run-up probes, schema errors.

The physics runs are coarse versions of ``tools/validate_solitary.py`` with looser,
stated tolerances; the unit tests check the formulas against their equations.
"""
import math

import numpy as np
import pytest

from conftest import tank_case
from ispher.case import CaseError, case_from_dict

G = 9.81


def flat_case(*, d0=0.015, depth=0.15, amplitude=0.03, length=3.0, crest_x=1.05, end=1.0, **extra):
    """A flat channel with an initial solitary wave and gauges 0 and 2..8 d ahead of the crest."""
    data = {
        "name": "solitary_test",
        "particles": {"spacing": d0},
        "geometry": {"tank": {"length": length, "height": 2 * depth},
                     "fluid_blocks": [{"origin": [0.0, 0.0], "size": [length, depth]}]},
        "waves": {"solitary": {"amplitude": amplitude, "depth": depth, "crest_x": crest_x}},
        "time": {"end": end},
        "output": {"format": "none"},
        "probes": [{"name": f"G{n}", "type": "gauge", "x": crest_x + n * depth, "datum": depth}
                   for n in (0, 2, 3, 4, 5, 6, 7, 8)],
    }
    for key, value in extra.items():
        data[key] = value
    return data


def problems(data):
    with pytest.raises(CaseError) as info:
        case_from_dict(data, source="<t>")
    return info.value.problems


def one(probs, *needles):
    hits = [p for p in probs if all(n in p for n in needles)]
    assert len(hits) == 1, (needles, probs)
    return hits[0]


# ------------------------------------------------------------------ formulas
def test_solitary_formulas():
    from ispher.waves.solitary import celerity, elevation, initial_velocity, wave_number

    A, d = 0.03, 0.15
    k = wave_number(A, d)
    assert math.isclose(k, math.sqrt(3 * A / (4 * d**3)))
    assert math.isclose(celerity(A, d, G), math.sqrt(G * (d + A)))
    assert math.isclose(float(elevation(1.0, amplitude=A, depth=d, crest_x=1.0)), A)
    assert math.isclose(float(elevation(1.0 + 1.0 / k, amplitude=A, depth=d, crest_x=1.0)),
                        A / math.cosh(1.0) ** 2)
    x = np.array([[1.0, 0.05], [1.0 + 0.3, 0.1]])
    u_th = initial_velocity(x, amplitude=A, depth=d, crest_x=1.0, bed=0.0, g=G, formula="thesis")
    u_mf = initial_velocity(x, amplitude=A, depth=d, crest_x=1.0, bed=0.0, g=G, formula="mass_flux")
    assert math.isclose(u_th[0, 0], A * math.sqrt(G / d))  # thesis eq. 3.26 at the crest
    assert math.isclose(u_mf[0, 0], celerity(A, d, G) * A / (d + A))
    assert u_th[0, 1] == 0.0 and u_th[1, 1] > 0.0  # the surface rises ahead of the crest
    left = initial_velocity(x, amplitude=A, depth=d, crest_x=1.0, bed=0.0, g=G, formula="thesis", sign=-1.0)
    np.testing.assert_allclose(left[:, 0], -u_th[:, 0])


def test_arrival_time_is_the_crest_time_of_a_noisy_flat_topped_pulse():
    """The half-height centroid finds a sech^2 pulse's crest time through gauge noise that moves the largest
    sample by a tenth of the pulse's width, and refuses a record that cuts the pulse's upper half."""
    from ispher.waves.gauges import arrival_time, crest

    t = np.arange(0.0, 2.0, 2e-3)
    pulse = 0.03 / np.cosh((t - 0.8) / 0.29) ** 2
    noise = 0.004 * np.sin(2 * np.pi * t / 0.5 + 1.0)  # the +-D0/3, 0.5 s oscillation of a coarse gauge
    assert abs(crest(t, pulse + noise)[0] - 0.8) > 0.02
    assert abs(arrival_time(t, pulse + noise) - 0.8) < 0.006
    assert abs(arrival_time(t, pulse) - 0.8) < 1e-4
    with pytest.raises(ValueError, match="run longer"):
        arrival_time(t[t < 0.9], pulse[t < 0.9])


def test_stacked_columns_hold_the_profile():
    from ispher.geometry.build import build
    from ispher.waves.solitary import elevation

    case = case_from_dict(flat_case(), source="<t>")
    P, _ = build(case)
    d0 = case.particles.spacing
    x = P.x[:P.n_fluid]
    cols = np.round(x[:, 0] / d0 - 0.5).astype(int)
    height = np.bincount(cols) * d0 - 0.15
    xc = (np.arange(len(height)) + 0.5) * d0
    eta = elevation(xc, amplitude=0.03, depth=0.15, crest_x=1.05)
    assert np.abs(height - eta).max() <= 0.5 * d0 + 1e-12
    assert P.u[:P.n_fluid, 0].max() > 0.0 and P.u[P.n_fluid:].max() == 0.0


def test_damping_factor():
    from ispher.waves.absorbing import AbsorbingZones, damping_factor

    f = damping_factor(np.array([-0.1, 0.0, 0.5, 1.0, 1.1]), length=1.0, beta=2.0)
    np.testing.assert_allclose(f, [1.0, 1.0 - math.exp(-2.0), 1.0 - math.exp(-1.0), 0.0, 1.0])

    class Zone:
        side, length, beta, period = "left", 1.0, 2.0, None
    z = AbsorbingZones([Zone()], 0.0, 5.0)
    x = np.array([[0.0, 0.1], [0.5, 0.1], [2.0, 0.1]])
    u = np.ones((3, 2))
    z.damp(x, u, 1e-3)
    np.testing.assert_allclose(u[:, 0], [0.0, 1.0 - math.exp(-1.0), 1.0])  # left zone: s from x = 1
    Zone.period = 0.1
    z = AbsorbingZones([Zone()], 0.0, 5.0)
    u = np.ones((3, 2))
    for _ in range(100):  # 100 steps of 1 ms = one period: the thesis's factor once
        z.damp(x, u, 1e-3)
    np.testing.assert_allclose(u[:, 0], [0.0, 1.0 - math.exp(-1.0), 1.0])


def test_sponge_rate_profile_and_dt_independence():
    """The sponge (Israeli & Orszag 1981): rate 0 at the entry with zero slope, rising
    smoothly to sigma_max at the end wall; the damping over a time does not depend on dt."""
    from ispher.waves.absorbing import AbsorbingZones, damping_rate

    L, smax = 3.0, 5.0
    s = np.linspace(0.0, L, 3001)
    sig = damping_rate(s, length=L, sigma_max=smax, power=2.0)
    assert sig[0] == 0.0 and math.isclose(sig[-1], smax)
    assert np.all(np.diff(sig) >= 0.0)
    slope = np.gradient(sig, s)
    assert abs(slope[0]) < 1e-2 * smax / L  # no kink at the entry
    assert np.abs(np.diff(slope)).max() < 1e-2 * smax / L  # smooth: no jump in the slope
    assert damping_rate(np.array([-0.1, L + 0.1]), length=L, sigma_max=smax).tolist() == [0.0, 0.0]

    class Zone:
        side, length, form, sigma_max, power, beta, period = "right", L, "sponge", smax, 2.0, 2.0, None
    z = AbsorbingZones([Zone()], 0.0, 6.0)  # zone [3, 6]
    x = np.array([[2.0, 0.1], [3.0, 0.1], [4.5, 0.1], [6.0, 0.1]])
    expect = np.exp(-np.array([0.0, 0.0, smax / 4.0, smax]) * 0.2)  # 0.2 s of damping
    for dt, n in ((2e-3, 100), (5e-4, 400), (0.2, 1)):
        u = np.ones((4, 2))
        for _ in range(n):
            z.damp(x, u, dt)
        np.testing.assert_allclose(u[:, 0], expect, rtol=1e-12)
        np.testing.assert_allclose(u[:, 1], expect, rtol=1e-12)
    Zone.components = "horizontal"
    u = np.ones((4, 2))
    z.damp(x, u, 0.2)
    np.testing.assert_allclose(u[:, 0], expect, rtol=1e-12)
    assert np.all(u[:, 1] == 1.0)


def test_sponge_keys_validated():
    data = flat_case()
    data["waves"]["absorbing"] = [{"side": "right", "length": 1.0, "form": "sponge", "period": 0.3,
                                   "beta": 3.0}]
    probs = problems(data)
    one(probs, "waves.absorbing[0].sigma_max", "needs the damping rate")
    one(probs, "waves.absorbing[0].period = 0.3", "belongs to form 'thesis'")
    one(probs, "waves.absorbing[0].beta = 3.0", "belongs to form 'thesis'")
    data["waves"]["absorbing"] = [{"side": "right", "length": 1.0, "sigma_max": 5.0, "power": 3}]
    probs = problems(data)
    one(probs, "waves.absorbing[0].sigma_max = 5.0", "belongs to form 'sponge'")
    one(probs, "waves.absorbing[0].power = 3", "belongs to form 'sponge'")
    data["waves"]["absorbing"] = [{"side": "right", "length": 1.0, "form": "sponge", "sigma_max": -1.0,
                                   "power": 0.5}]
    probs = problems(data)
    one(probs, "waves.absorbing[0].sigma_max")
    one(probs, "waves.absorbing[0].power")
    data["waves"]["absorbing"] = [{"side": "right", "length": 1.0, "form": "sponge", "sigma_max": 5.0}]
    z = case_from_dict(data, source="<t>").waves.absorbing[0]
    assert (z.form, z.sigma_max, z.power) == ("sponge", 5.0, 2.0)


def test_goring_motion_law():
    from ispher.waves.paddle import GoringMotion
    from ispher.waves.solitary import celerity

    A, d = 0.03, 0.15
    m = GoringMotion(amplitude=A, depth=d, g=G, start_ratio=0.002, t_end=6.0)
    assert math.isclose(m.stroke, math.sqrt(16 * A * d / 3))
    X_end, V_end, _ = m(6.0)
    assert abs(X_end - m.stroke) < 0.01 * m.stroke and V_end < 1e-3
    X0, V0, _ = m(0.0)
    assert X0 == 0.0 and math.isclose(V0, celerity(A, d, G) * 0.002 * A / (d + 0.002 * A), rel_tol=1e-3)
    # V is dX/dt and a is dV/dt (central differences)
    for t in (0.6, 1.0, 1.4):
        h = 1e-4
        Xp, Vp, _ = m(t + h)
        Xm, Vm, _ = m(t - h)
        _, V, a = m(t)
        assert math.isclose((Xp - Xm) / (2 * h), V, rel_tol=1e-3, abs_tol=1e-6)
        assert math.isclose((Vp - Vm) / (2 * h), a, rel_tol=1e-2, abs_tol=1e-4)


def test_goring_motion_does_not_depend_on_the_runs_end():
    """A run to 2 s moves the paddle as the first 2 s of a run to 7 s, to the last bit (the paddle's
    round-off once changed a solitary wave's crest 12 m on by 5 %)."""
    from ispher.waves.paddle import GoringMotion

    short, long = (GoringMotion(amplitude=0.11, depth=0.4, g=G, start_ratio=0.002, t_end=end) for end in (2.0, 7.0))
    for t in np.linspace(0.0, 2.0, 97):
        assert short(t) == long(t)


def test_series_motion(tmp_path):
    from ispher.waves.paddle import SeriesMotion

    t = np.linspace(0.0, 2.0, 201)
    path = tmp_path / "paddle.csv"
    path.write_text("t,displacement\n" + "\n".join(f"{a},{0.1 * math.sin(a)}" for a in t))
    m = SeriesMotion(str(path))
    X, V, a = m(1.0)
    assert math.isclose(X, 0.1 * math.sin(1.0), rel_tol=1e-6)
    assert math.isclose(V, 0.1 * math.cos(1.0), rel_tol=1e-4)
    assert math.isclose(a, -0.1 * math.sin(1.0), rel_tol=1e-2)
    assert m(3.0)[1:] == (0.0, 0.0) and m(-1.0) == (0.0, 0.0, 0.0)
    path.write_text("t,x\n0,0\n1,0.1\nnot,a number\n")
    with pytest.raises(ValueError, match="line 4 is not two numbers"):
        SeriesMotion(str(path))
    path.write_text("0,0\n1,0.1\n0.5,0.2\n2,0\n")
    with pytest.raises(ValueError, match="increase strictly"):
        SeriesMotion(str(path))


# ------------------------------------------------------------------ schema
def test_probe_keys_by_type():
    data = tank_case()
    data["probes"] = [{"name": "g", "type": "gauge", "position": [0.2, 0.0]},
                      {"name": "f", "type": "force", "wall": "nowhere"},
                      {"name": "F", "type": "force", "wall": "tank", "segments": [2, 3],
                       "normalise": "rho_g_d2"},
                      {"name": "p", "type": "pressure"}]
    probs = problems(data)
    one(probs, "probes[0].position", "not read by a 'gauge' probe")
    one(probs, "probes[0].x", "required key missing for a 'gauge' probe")
    one(probs, "probes[1].wall = 'nowhere'", "no such wall", "'tank'")
    one(probs, "probes[2].segments = [2, 3]", "3 segments")
    one(probs, "probes[2].depth", "required key missing")
    one(probs, "probes[3].position", "required key missing for a 'pressure' probe")


def test_wave_keys_checked():
    data = flat_case()
    data["waves"]["solitary"]["amplitude"] = 0.1
    data["waves"]["absorbing"] = [{"side": "right", "length": 0.5}, {"side": "right", "length": 4.0}]
    data["waves"]["paddle"] = {"wall": "tank", "goring": {"amplitude": 0.03, "depth": 0.15},
                               "series": {"file": "x.csv"}}
    probs = problems(data)
    one(probs, "waves.solitary.amplitude = 0.1", "amplitude/depth = 0.667 > 0.6")
    one(probs, "waves.absorbing[1].side = 'right'", "one zone per side")
    one(probs, "waves.absorbing[1].length = 4.0", "longer than the domain")
    one(probs, "waves.paddle", "exactly one of goring")
    one(probs, "waves.paddle.wall = 'tank'", "no such wall")
    data = flat_case()
    data["waves"]["solitary"]["depth"] = 0.2
    one(problems(data), "waves.solitary.depth = 0.2", "not the top of any fluid block")
    data = flat_case()
    data["waves"]["absorbing"] = [{"side": "middle", "length": 1.0}]
    one(problems(data), "waves.absorbing[0].side = 'middle'", "'left' or 'right'")


def test_case_without_waves_builds_no_wave_hooks(make_tank):
    from ispher.geometry.build import build
    from ispher.step import ISPHStep

    case = make_tank()
    P, scene = build(case)
    assert ISPHStep(case, P, scene).waves is None
    assert set(np.unique(P.kind)) == {0, 1, 2}


# ------------------------------------------------------------------ runs
def test_hydrostatic_force_gauge_and_runup():
    """Tank at rest (0.4 m, D0 = 0.02 m): force on the right wall = rho g H^2 / 2 within 3 %,
    on the floor rho g H L within 2 %; gauge reads the still level within D0/10; run-up on
    the right wall within one D0 of the surface (its wet particles sit D0/2 below it)."""
    from ispher.simulation import Simulation

    H, L = 0.4, 0.4
    data = tank_case(d0=0.02, end=0.6)
    data["probes"] = [
        {"name": "F_right", "type": "force", "wall": "tank", "segments": [2, 2]},
        {"name": "F_norm", "type": "force", "wall": "tank", "segments": [2, 2], "normalise": "rho_g_d2",
         "depth": H},
        {"name": "F_floor", "type": "force", "wall": "tank", "segments": [1, 1]},
        {"name": "eta", "type": "gauge", "x": 0.2, "datum": H},
        {"name": "R", "type": "runup", "wall": "tank", "datum": H},
    ]
    sim = Simulation(case_from_dict(data, source="<t>"), progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    t = np.asarray(sim.series["t"])
    late = t > 0.4
    mean = {k: float(np.mean(np.asarray(v)[late])) for k, v in sim.series.items() if k != "t"}
    rho_g = 1000.0 * G
    assert abs(mean["F_right"] / (rho_g * H**2 / 2) - 1.0) < 0.03, mean
    assert abs(mean["F_norm"] - 0.5) < 0.015, mean
    assert abs(mean["F_floor"] / (rho_g * H * L) - 1.0) < 0.02, mean
    assert abs(mean["eta"]) < 0.002, mean
    assert -0.02 <= mean["R"] <= 0.0, mean


@pytest.mark.parametrize("form", ["sponge", None])
def test_sponge_takes_the_energy_of_a_wave_entering_it(form):
    """Coarse (D0 = d/6) solitary wave A/d = 0.2 from x = 0.6 m into a sponge [1.2, 3.0] m
    (sigma_max = 5 /s, power 2). By t = 1.6 s the crest is 1.5 m into the zone, short of
    the end wall: a long wave's crest keeps exp(-2 int_0^s sigma ds / c) ~ 7 % of its
    kinetic energy there, but the wave is 2.3 m long and its tail and the start's
    left-going part are still outside. Measured: 0.35 of the initial kinetic energy with
    the zone, 0.75 without (what that one has lost is the front reaching the wall).
    Tolerances are loose: the check is that the zone takes the energy, not its rate."""
    from ispher.simulation import Simulation

    extra = {}
    if form:
        extra = {"form": "sponge", "sigma_max": 5.0}
    data = flat_case(d0=0.025, crest_x=0.6, end=1.6, probes=[])
    data["waves"]["absorbing"] = [{"side": "right", "length": 1.8, **extra}] if form else []
    sim = Simulation(case_from_dict(data, source="<t>"), progress=False)
    P = sim.particles
    nf = P.n_fluid
    ke0 = 0.5 * float(np.sum(P.mass[:nf] * np.einsum("ij,ij->i", P.u[:nf], P.u[:nf])))
    res = sim.run()
    assert res.status == "ok", res.reason
    ke = 0.5 * float(np.sum(P.mass[:nf] * np.einsum("ij,ij->i", P.u[:nf], P.u[:nf])))
    ratio = ke / ke0
    if form:
        assert ratio < 0.45, ratio
    else:
        assert ratio > 0.6, ratio


@pytest.fixture(scope="module")
def coarse_solitary():
    from ispher.simulation import Simulation

    # to 1.25 s: the record holds the upper half of the pulse at G8 (crest at 0.9 s, half-height 0.26 s later)
    case = case_from_dict(flat_case(end=1.25), source="<t>")
    sim = Simulation(case, progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    return case, {k: np.asarray(v) for k, v in sim.series.items()}, sim.stepper.wall_crossings


def test_solitary_celerity_coarse(coarse_solitary):
    """D0 = d/10 (A = 2 D0): celerity fitted over the gauges 4 d .. 8 d ahead within 4 % of
    sqrt(g (d + A)) (the validation tool at d/15: see docs/validation.md). The crest of the stacked start is
    uneven (single-gauge crest times scatter by up to 0.08 s, heights by -2 .. +30 %): over 2 d .. 8 d
    the times of the largest samples gave +0.6 %, +1.5 %, +3.1 % and +7.0 % in four runs that differ
    only by round-off in the PPE solve, and over 4 d .. 8 d -7.4 % and -5.0 % in two of them. The
    arrival times are therefore the half-height centroids of the pulses (those two: -0.2 % and
    -2.0 %), from 4 d on because at 2 d and 3 d the upper half of the pulse is already there at t = 0.
    Heights are only checked to stay in 0.9 .. 1.4 A."""
    from ispher.waves.gauges import arrival_time, celerity_fit, crest
    from ispher.waves.solitary import celerity

    case, s, crossings = coarse_solitary
    c = celerity(0.03, 0.15, G)
    n = range(4, 9)
    c_num = celerity_fit([1.05 + 0.15 * i for i in n], [arrival_time(s["t"], s[f"G{i}"]) for i in n])
    assert abs(c_num / c - 1.0) < 0.04, (c_num, c)
    crests = [crest(s["t"], s[f"G{i}"]) for i in range(2, 9)]
    heights = np.array([hc for _, hc in crests]) / 0.03
    assert heights.min() > 0.9 and heights.max() < 1.4, heights
    assert crossings == 0


def test_paddle_makes_the_target_wave_coarse():
    """Goring paddle at D0 = d/10: crest 5 d from the paddle within 8 % of A (the validation
    tool at d/15 gives the figure of docs/validation.md); no fluid particle ever behind the paddle."""
    from ispher.case import load_case
    from ispher.simulation import Simulation
    from ispher.waves.gauges import crest
    from conftest import CASES

    case = load_case(CASES / "solitary_paddle.yaml", overrides=[
        "particles.spacing=0.015", "time.end=1.75", "waves.paddle.goring.start_ratio=0.01"])
    behind = []

    def follow(sim, _report):
        P = sim.particles
        behind.append(int(np.sum(P.x[:P.n_fluid, 0] < 0.1 + sim.stepper.waves.X)))

    sim = Simulation(case, progress=False)
    res = sim.run(on_step=[follow])
    assert res.status == "ok", res.reason
    _, h5 = crest(sim.series["t"], sim.series["G5d"])
    assert abs(h5 / 0.03 - 1.0) < 0.08, h5
    assert max(behind) == 0 and sim.stepper.wall_crossings == 0
    stroke = math.sqrt(16 * 0.03 * 0.15 / 3)
    assert 0.9 * stroke < sim.stepper.waves.X <= stroke  # the stroke done (crest gone), not more


def test_structure_placed_by_elevation():
    from ispher.case import load_case
    from ispher.case.schema import wall_polylines
    from conftest import CASES

    for h in (-0.63, 0.0, 1.26):
        case = load_case(CASES / "solitary_runup_house.yaml", overrides=[f"geometry.structures.0.elevation={h}"])
        pts = dict(wall_polylines(case))["house"]
        x0, y0 = pts[0]
        assert math.isclose(y0, 5.0 + h) and math.isclose(x0, 171.0 + 20.0 * h)  # on the 1:20 beach
        assert math.isclose(pts[3][1], 5.0 + h + 10.0 / 20.0)  # lee toe 10 m further up the slope
    from ispher.geometry.build import build

    P, _ = build(case := load_case(CASES / "solitary_runup_house.yaml",
                                   overrides=["geometry.structures.0.elevation=-0.63"]))
    pts = dict(wall_polylines(case))["house"]
    x = P.x[:P.n_fluid]
    inside = (x[:, 0] > pts[0, 0]) & (x[:, 0] < pts[2, 0]) & (x[:, 1] < pts[1, 1])
    assert not inside.any()  # the house stands in the water at -R/4: none of it is left inside
    near = np.abs(x[:, 0] - pts[0, 0]) < 1.0
    assert near.sum() > 0 and np.min(pts[0, 0] - x[near & (x[:, 0] < pts[0, 0]), 0]) >= 0.45 * 0.2
    with pytest.raises(CaseError, match=r"geometry.structures\[0\].elevation = 9.0: wall 'beach' never reaches"):
        load_case(CASES / "solitary_runup_house.yaml", overrides=["geometry.structures.0.elevation=9"])


@pytest.mark.parametrize("name, sets", [
    ("solitary_runup_house", ["geometry.structures.0.elevation=-0.63"]),
    ("solitary_runup_house", ["geometry.structures.0.elevation=1.89"]),
    ("solitary_runup", []), ("tsunami_bore_robertson", []), ("solitary_flat", []), ("solitary_paddle", []),
    ("solitary_absorbing", []), ("solitary_violent_slope", []), ("solitary_paddle_travel", []),
    ("solitary_absorbing_paddle", []), ("solitary_absorbing_wall", [])])
def test_wave_cases_run_a_few_steps(name, sets):
    """A few steps of each wave case: no failure, no crossing, and no particle faster than
    twice the initial speed (a fluid lattice squeezed against a sloping wall or trapped in a
    structure was shot off at 15-480 m/s in the first steps)."""
    from ispher.case import load_case
    from ispher.simulation import Simulation
    from conftest import CASES

    case = load_case(CASES / f"{name}.yaml")
    depth = max(b.size[1] for b in case.geometry.fluid_blocks)
    dt0 = 0.1 * case.time.cfl * case.particles.spacing / math.sqrt(G * depth)  # the run's first step
    case = load_case(CASES / f"{name}.yaml", overrides=["output.format=none", f"time.end={3.5 * dt0:.6g}"] + sets)
    sim = Simulation(case, progress=False)
    P = sim.particles
    v0 = max(np.linalg.norm(P.u[:P.n_fluid], axis=1).max(), 0.01)
    res = sim.run()
    assert res.status == "ok", res.reason
    assert res.summary["n_steps"] >= 3 and sim.stepper.wall_crossings == 0
    assert np.linalg.norm(P.u[:P.n_fluid], axis=1).max() < 2.0 * v0 + 0.1
    assert all(np.isfinite(v[-1]) or k.startswith("R") for k, v in sim.series.items())


def test_series_paddle_moves_its_particles(tmp_path):
    """A CSV-driven paddle: after the run its wall and dummy particles (kind 3) stand at
    x0 + X(t) and move at V(t) of the spline; the other boundary particles have not moved."""
    from ispher.case import load_case
    from ispher.particles import MOVING
    from ispher.simulation import Simulation
    from ispher.waves.paddle import SeriesMotion
    from conftest import CASES

    csv = tmp_path / "paddle.csv"
    ts = np.linspace(0.0, 1.0, 101)
    csv.write_text("t,displacement\n" + "\n".join(f"{t:.3f},{0.02 * math.sin(2 * math.pi * t):.8f}" for t in ts))
    case = load_case(CASES / "solitary_paddle.yaml", overrides=[
        "particles.spacing=0.02", "time.end=0.05", "waves.paddle.goring=null", f"waves.paddle.series.file={csv}"])
    sim = Simulation(case, progress=False)
    P = sim.particles
    moving = np.flatnonzero(P.kind == MOVING)
    still = np.flatnonzero(P.kind[P.n_fluid:] != MOVING) + P.n_fluid
    x0, xs0 = P.x[moving].copy(), P.x[still].copy()
    assert moving.size > 0 and np.all(x0[:, 0] < 0.1)  # wall + dummies behind the line x = 0.1
    res = sim.run()
    assert res.status == "ok", res.reason
    X, V, _ = SeriesMotion(str(csv))(sim.t)
    np.testing.assert_allclose(P.x[moving, 0] - x0[:, 0], X, atol=1e-12)
    np.testing.assert_allclose(P.u[moving, 0], V, atol=1e-12)
    np.testing.assert_array_equal(P.x[still], xs0)
    assert X > 0.005 and sim.stepper.wall_crossings == 0
