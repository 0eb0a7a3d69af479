"""Porous media (issue 5, thesis chapter 6): material laws, case keys, the variable-coefficient
PPE, the interface average, a tank at rest over a porous bed and the Darcy-Forchheimer column."""
import numpy as np
import pytest

from conftest import tank_case
from ispher.case import CaseError, case_from_dict, dump_case
from ispher.porous.properties import (
    arbhabhirama_dinoy_cf, forchheimer_gradient, forchheimer_speed, mcdougal_permeability,
)

G = 9.81


def test_thesis_permeability_and_cf_from_d50_and_porosity():
    # thesis 6.5: n = 0.39, d50 = 0.55 cm -> K_p = 1.02e-8 m^2, C_f = 0.51 (FORMULAS.md: 1.0245e-8, 0.506)
    kp = mcdougal_permeability(0.0055, 0.39)
    assert kp == pytest.approx(1.02e-8, rel=5e-3)
    assert arbhabhirama_dinoy_cf(0.0055, 0.39, kp) == pytest.approx(0.51, rel=1.5e-2)


def test_forchheimer_speed_inverts_the_gradient():
    kw = dict(permeability=1.02e-8, cf=0.51, porosity=0.39, viscosity=1e-6)
    for u in (1e-4, 0.03, -0.2):
        assert forchheimer_speed(forchheimer_gradient(u, **kw), **kw) == pytest.approx(u, rel=1e-12)


def _porous(zone=None, **interface):
    zone = zone or {"name": "bed", "polygon": [[0.0, 0.0], [0.4, 0.0], [0.4, 0.2], [0.0, 0.2]],
                    "porosity": 0.39, "d50": 0.0055}
    return {"zones": [zone], **({"interface": interface} if interface else {})}


def test_case_derives_and_records_kp_and_cf():
    case = case_from_dict(tank_case(porous=_porous()), source="<t>")
    z = case.porous.zones[0]
    assert z.permeability == pytest.approx(mcdougal_permeability(0.0055, 0.39))
    assert z.cf == pytest.approx(arbhabhirama_dinoy_cf(0.0055, 0.39, z.permeability))
    assert "McDougal" in z.properties_source and "Arbhabhirama" in z.properties_source
    # the resolved case reads back to the same values and source
    import yaml
    again = case_from_dict(yaml.safe_load(dump_case(case)), source="<resolved>")
    assert again.porous.zones[0] == z
    # values given win over d50, and the source says so
    given = case_from_dict(tank_case(porous=_porous({**_porous()["zones"][0], "permeability": 2e-8, "cf": 0.3})),
                           source="<t>")
    assert given.porous.zones[0].permeability == 2e-8 and given.porous.zones[0].properties_source == "given"


@pytest.mark.parametrize("zone, words", [
    ({"porosity": 0.39}, ["porous.zones[0]", "d50", "permeability"]),
    ({"porosity": 1.2, "d50": 0.005}, ["porous.zones[0].porosity", "1.2", "< 1"]),
    ({"porosity": 0.4, "d50": 0.005, "polygon": [[0, 0], [1, 1], [2, 2]]}, ["polygon", "no area"]),
])
def test_bad_porous_zone_is_a_clear_error(zone, words):
    base = {"name": "bed", "polygon": [[0.0, 0.0], [0.4, 0.0], [0.4, 0.2], [0.0, 0.2]]}
    with pytest.raises(CaseError) as err:
        case_from_dict(tank_case(porous={"zones": [{**base, **zone}]}), source="case.yaml")
    text = str(err.value)
    assert "case.yaml" in text and all(w in text for w in words), text


def test_overlapping_zones_are_an_error():
    a = {"name": "a", "polygon": [[0, 0], [0.2, 0], [0.2, 0.2], [0, 0.2]], "porosity": 0.4, "d50": 0.01}
    b = {**a, "name": "b", "polygon": [[0.1, 0.1], [0.3, 0.1], [0.3, 0.3], [0.1, 0.3]]}
    with pytest.raises(CaseError, match="overlap"):
        case_from_dict(tank_case(porous={"zones": [a, b]}), source="<t>")
    touching = {**a, "name": "c", "polygon": [[0.2, 0], [0.4, 0], [0.4, 0.2], [0.2, 0.2]]}
    case_from_dict(tank_case(porous={"zones": [a, touching]}), source="<t>")  # sharing an edge is fine


def test_variable_coefficient_ppe_is_symmetric_and_harmonic():
    from ispher.engine.kernel import kernel_norm
    from ispher.engine.neighbours import build_neighbour_list
    from ispher.ppe.assembly import assemble_ppe_matrix, pair_coefficient

    rng = np.random.default_rng(3)
    d0, h = 0.01, 0.013
    g = np.stack(np.meshgrid(np.arange(12), np.arange(12)), -1).reshape(-1, 2) * d0
    x = g + rng.uniform(-0.2, 0.2, g.shape) * d0
    n = len(x)
    vol = np.full(n, d0 * d0)
    off, idx = build_neighbour_list(x, n, 2 * h)
    coef = np.where(x[:, 1] < 0.06, 0.3, 1.0)
    row_of = np.where(x[:, 1] > 0.1, -1, np.arange(n))
    norm = kernel_norm(h)
    ip, c, v, _ = assemble_ppe_matrix(x=x, volume=vol, n_centre=n, offsets=off, indices=idx, row_of=row_of, h=h,
                                      norm=norm, eta2=(0.1 * h) ** 2, rho0=1000.0, full=True, coef=coef)
    import scipy.sparse as sp
    M = sp.csr_matrix((v, c, ip), shape=(n, n))
    active = row_of >= 0
    Ma = M[active][:, active]
    assert abs(Ma - Ma.T).max() <= 1e-12 * abs(Ma).max()
    a, b = next((a, b) for a in range(n) for b in range(n) if active[a] and active[b] and a != b
                and coef[a] != coef[b] and M[a, b] != 0.0)
    k = pair_coefficient(x, vol, a, b, h, norm, (0.1 * h) ** 2, 1000.0)
    assert -M[a, b] == pytest.approx(k * 2 * 0.3 / 1.3, rel=1e-12)  # harmonic mean of 0.3 and 1


def test_interface_average_keeps_a_uniform_pressure_and_only_touches_the_zone():
    from ispher.engine.kernel import kernel_norm
    from ispher.engine.neighbours import build_neighbour_list
    from ispher.porous.interface import interface_average

    d0, h = 0.01, 0.013
    x = np.stack(np.meshgrid(np.arange(10), np.arange(10)), -1).reshape(-1, 2) * d0
    n = len(x)
    off, idx = build_neighbour_list(x, n, 2 * h)
    vol = np.full(n, d0 * d0)
    zone = np.abs(x[:, 1] - 0.045) < 0.02
    fixed = np.zeros(n, bool)
    p = np.full(n, 7.0)
    out = interface_average(x, p, vol, zone, fixed, n, off, idx, h, kernel_norm(h))
    assert np.allclose(out, 7.0)
    jump = np.where(x[:, 1] < 0.045, 100.0, 0.0)
    out = interface_average(x, jump, vol, zone, fixed, n, off, idx, h, kernel_norm(h))
    assert np.array_equal(out[~zone], jump[~zone])
    z = zone & (np.abs(x[:, 0] - 0.05) < 1e-9)
    assert np.all(np.diff(out[z][np.argsort(x[z, 1])]) < 0)  # the jump is smoothed, monotone, inside (0, 100)
    assert out[z].min() > 0.0 and out[z].max() < 100.0
    # the first-order form reproduces a linear (hydrostatic) field, also at the zone's edges
    from ispher.porous.interface import LINEAR, SHEPARD
    ramp = 1000.0 * 9.81 * (0.3 - x[:, 1]) + 50.0 * x[:, 0]
    lin = interface_average(x, ramp, vol, zone, fixed, n, off, idx, h, kernel_norm(h), LINEAR)
    she = interface_average(x, ramp, vol, zone, fixed, n, off, idx, h, kernel_norm(h), SHEPARD)
    assert np.allclose(lin, ramp, rtol=0, atol=1e-9 * ramp.max())
    assert np.abs(she - ramp)[zone].max() > 10.0  # Shepard shifts it at the edges (> 10 Pa here)


def test_no_porous_zone_no_porous_work(make_tank):
    from ispher.simulation import Simulation

    sim = Simulation(make_tank(end=0.01), progress=False)
    assert sim.stepper.porous is None and "porosity" not in sim.point_data()


@pytest.mark.parametrize("averaging", ["linear", False])
def test_tank_at_rest_over_a_porous_bed_stays_hydrostatic(averaging):
    """Water at rest over (and in) a porous bed: n g and n grad P balance, P = rho g (H - y)
    through the interface, for the pure and mixed schemes; 1 s, D0 = 0.02 m. (The thesis's
    zeroth-order 'kernel' average does not keep it: 0.029 m/s at alpha = 0, docs/porous.md.)"""
    from ispher.simulation import Simulation

    for alpha in (0.0, 0.05, 1.0):
        case = case_from_dict(tank_case(d0=0.02, alpha=alpha, end=1.0, porous=_porous(averaging=averaging)),
                              source="<t>")
        samples = []

        def sample(sim, _r):
            if sim.t < 0.8:
                return
            P = sim.particles
            y, p = P.x[:P.n_fluid, 1], P.p[:P.n_fluid]
            inner = (y > 0.05) & (y < 0.33)
            samples.append(p[inner].mean() / (1000.0 * G * (0.4 - y[inner])).mean())

        sim = Simulation(case, progress=False)
        res = sim.run(on_step=[sample])
        assert res.status == "ok", res.reason
        assert abs(np.mean(samples) - 1.0) < 0.02, (alpha, np.mean(samples))
        speed = np.linalg.norm(sim.particles.u[:sim.particles.n_fluid], axis=1).max()
        assert speed < 0.01 * np.sqrt(G * 0.4), (alpha, speed)
        assert "porosity" in sim.point_data()


def darcy_column(d0=0.01, end=0.5, averaging="linear"):
    """A 0.4 m water column falling in a free-slip tube, its lower 0.3 m inside a porous block
    (n = 0.39, d50 = 0.55 cm): the upper part pushes the lower through the block."""
    return {
        "name": "darcy_column",
        "particles": {"spacing": d0},
        "geometry": {"tank": {"length": 0.1, "height": 2.5},
                     "fluid_blocks": [{"origin": [0.0, 1.6], "size": [0.1, 0.4]}]},
        "boundaries": {"no_slip": False},
        "porous": _porous({"name": "block", "polygon": [[0, 0.5], [0.1, 0.5], [0.1, 1.9], [0, 1.9]],
                           "porosity": 0.39, "d50": 0.0055}, averaging=averaging),
        "ppe": {"alpha": 0.05},
        "time": {"end": end},
        "output": {"interval": 0.05, "format": "none"},
    }


def column_speeds(case):
    """(t, measured falling speed, Darcy-Forchheimer speed at the column's hydraulic gradient)."""
    from ispher.simulation import Simulation

    z = case.porous.zones[0]
    top = max(p[1] for p in z.polygon)
    d0 = case.particles.spacing
    rows = []

    def sample(sim, _r):
        P = sim.particles
        y, v = P.x[:P.n_fluid, 1], P.u[:P.n_fluid, 1]
        lo, hi = y.min() - 0.5 * d0, y.max() + 0.5 * d0
        gradient = (hi - lo) / (min(top, hi) - lo)  # total head over the wetted block length
        law = forchheimer_speed(G * gradient, permeability=z.permeability, cf=z.cf, porosity=z.porosity,
                                viscosity=case.fluid.viscosity)
        rows.append((sim.t, -v.mean(), law))

    sim = Simulation(case, progress=False)
    res = sim.run(on_step=[sample])
    assert res.status == "ok", res.reason
    return np.asarray(rows)


def test_darcy_forchheimer_column_within_5_percent():
    """Thesis eq. 6.4 at steady state is the Darcy-Forchheimer law (nu/K_p) u + (C_f n/sqrt K_p) u^2
    = g i, i = column length / wetted block length; the scheme must reach it (issue 5: within 5 %)."""
    rows = column_speeds(case_from_dict(darcy_column(), source="<column>"))
    late = rows[rows[:, 0] > 0.05]
    ratio = late[:, 1] / late[:, 2]
    assert np.all(np.abs(ratio - 1.0) < 0.05), (ratio.min(), ratio.max())
    # both drag terms matter here: the quadratic one is 40-60 % of the total
    z = case_from_dict(darcy_column(), source="<c>").porous.zones[0]
    u = late[-1, 2]
    quad = z.cf * z.porosity / np.sqrt(z.permeability) * u * u
    assert 0.3 < quad / forchheimer_gradient(u, permeability=z.permeability, cf=z.cf, porosity=z.porosity,
                                             viscosity=1e-6) < 0.7


def test_interface_gradient_is_exact_for_the_pressure_kink_of_the_bed_drag():
    """P continuous across a tilted interface, its normal gradient jumping by the drag force
    density K = rho D u / n going into the bed: the renormalised gradient with the neighbours
    across carried over the kink (ispher.engine.operators) is exact on both sides; the plain
    sum smears the kink over 2h."""
    from ispher.engine import operators as ops
    from ispher.engine.kernel import kernel_norm
    from ispher.engine.neighbours import build_neighbour_list
    from ispher.geometry.lattice import block_lattice

    d0, h = 0.01, 0.013
    x = block_lattice((0.0, 0.0), (0.3, 0.3), d0)
    n = len(x)
    a, b = np.array([0.0, 0.13]), np.array([0.3, 0.17])  # the interface line, bed below
    t = (b - a) / np.linalg.norm(b - a)
    normal = np.array([-t[1], t[0]])  # out of the bed
    s = (x - a) @ normal  # signed distance, < 0 in the bed
    rel = s[:, None] * normal[None, :]  # offset from the nearest interface point
    medium = np.where(s < 0.0, 0, -1)
    K = np.where((s < 0.0)[:, None], 1000.0 * 80.0 / 0.39 * np.array([0.02, -0.05]), 0.0)
    g_clear = np.array([1500.0, -9810.0])
    p = 2000.0 + x @ g_clear - np.where(s < 0.0, (rel * K).sum(1), 0.0)
    g_bed = g_clear - normal * (normal @ K[s < 0.0][0])
    offsets, indices = build_neighbour_list(x, n, 2 * h)
    vol = np.full(n, d0 * d0)
    args = (x, p, vol, np.zeros(n, bool), 1.0, n, offsets, indices, h, kernel_norm(h), np.zeros((n, 3)),
            np.zeros((n, 2)))
    jump = ops.renormalised_pressure_gradient(*args, medium, rel, K)
    plain = ops.renormalised_pressure_gradient(*args, np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2)))
    inner = np.all((x > 3 * h) & (x < 0.3 - 3 * h), axis=1)
    near = inner & (np.abs(s) < 2 * h)
    exact = np.where((s < 0.0)[:, None], g_bed, g_clear)
    scale = np.abs(g_clear).max()
    assert np.abs(jump[inner] - exact[inner]).max() < 1e-9 * scale
    assert np.abs(plain[near] - exact[near]).max() > 0.3 * np.abs(g_bed - g_clear).max()


def column_interface_pressure(d0=0.01, end=0.5, averaging="linear", gradient="across"):
    """Relative error of the pressure 1 mm above and 1 mm below the top of the Darcy column's
    block against rho g (water above it), sampled every step after 0.1 s."""
    from ispher.simulation import Simulation

    data = darcy_column(d0=d0, end=end, averaging=averaging)
    data["porous"]["interface"]["gradient"] = gradient
    data["probes"] = [{"name": "above", "type": "fluid_pressure", "position": [0.05, 1.901]},
                      {"name": "below", "type": "fluid_pressure", "position": [0.05, 1.899]}]
    rows = []

    def sample(sim, _r):
        if sim.t > 0.1:
            P = sim.particles
            top = P.x[:P.n_fluid, 1].max() + 0.5 * d0
            rows.append([pr.sample(P) for pr in sim.scene.probes] + [1000.0 * G * (top - 1.9)])

    sim = Simulation(case_from_dict(data, source="<column>"), progress=False)
    assert sim.run(on_step=[sample]).status == "ok"
    r = np.asarray(rows)
    return r[:, 0] / r[:, 2] - 1.0, r[:, 1] / r[:, 2] - 1.0


def test_darcy_column_pressure_is_continuous_across_the_interface():
    """In the steady flow from clear water into the block, P is continuous and its gradient
    kinks (-rho g above, +0.3 rho g in the block). With the kink carried across
    (``porous.interface.gradient: jump``) both sides of the interface read the hydrostatic pressure of
    the water above: measured mean error -1.7 % above and +0.2 % below (rms 1.4 %). The
    default smears the kink and reads +8.5 % below (docs/porous.md, "Pressure gradient at the
    interface", says why it is still the default)."""
    _, below = column_interface_pressure()
    assert below.mean() > 0.06, below.mean()
    above, below = column_interface_pressure(gradient="jump")
    assert abs(above.mean()) < 0.03 and abs(below.mean()) < 0.03, (above.mean(), below.mean())
    assert np.sqrt(np.mean(below ** 2)) < 0.03


@pytest.mark.parametrize("name", ["porous_bed", "submerged_breakwater", "porous_dam_break_liu"])
def test_porous_cases_run_a_few_steps(name):
    """A few steps of each porous case: no failure, no crossing, no particle shot off (the
    porous bed's submerged step corner once gave 1.5 MPa and 1.5 m/s in the second step)."""
    import math

    from conftest import CASES
    from ispher.case import load_case
    from ispher.simulation import Simulation

    case = load_case(CASES / f"{name}.yaml")
    depth = max(b.size[1] for b in case.geometry.fluid_blocks)
    dt0 = 0.1 * case.time.cfl * case.particles.spacing / math.sqrt(G * depth)
    case = load_case(CASES / f"{name}.yaml", overrides=["output.format=none", f"time.end={4.5 * dt0:.6g}"])
    sim = Simulation(case, progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    P = sim.particles
    assert res.summary["n_steps"] >= 3 and sim.stepper.wall_crossings == 0
    assert np.linalg.norm(P.u[:P.n_fluid], axis=1).max() < 0.1
    assert sim.stepper.porous is not None and np.isfinite(sim.probe_values()).all()


def test_fluid_pressure_probe_reads_each_side_of_an_interface():
    """The pressure-pair probe: exact for a linear field, and one-sided, so a pressure jump at the
    interface shows as the difference of a pair 1 mm either side of it."""
    from ispher.geometry.build import build

    case = case_from_dict(tank_case(d0=0.02, porous=_porous(), probes=[
        {"name": "above", "type": "fluid_pressure", "position": [0.2, 0.201]},
        {"name": "below", "type": "fluid_pressure", "position": [0.2, 0.199]}]), source="<t>")
    P, scene = build(case)
    above, below = scene.probes
    y = P.x[:, 1]
    P.p[:] = 1000.0 * G * (0.4 - y) + 30.0 * P.x[:, 0]
    expect = 1000.0 * G * 0.2 + 30.0 * 0.2
    assert above.sample(P) == pytest.approx(expect - 1000.0 * G * 0.001, abs=1e-6)
    assert below.sample(P) == pytest.approx(expect + 1000.0 * G * 0.001, abs=1e-6)
    P.p[:] = np.where(y < 0.2, 500.0, 0.0)  # a jump at the interface
    assert below.sample(P) == pytest.approx(500.0) and above.sample(P) == pytest.approx(0.0, abs=1e-9)


def test_time_step_scale_is_the_clear_water_depth_over_a_porous_bed():
    """sqrt(g H) of the automatic step (thesis 3.20) takes H from the water above the bed: the
    pores' water is held by the drag. With the bed counted (0.8 m) the step was 0.71 of this,
    and at that step the constant-rate shift broke the porous bed's solitary wave up
    (docs/stability.md, "Time step")."""
    import math

    from conftest import CASES
    from ispher.case import load_case
    from ispher.geometry.build import build
    from ispher.porous.zones import clear_water_height

    case = load_case(CASES / "porous_bed.yaml")
    _, scene = build(case)
    assert scene.fluid_height == pytest.approx(0.4, abs=1e-9)  # h0, not h0 + hp
    # the function on its own: a 0.3 m bed under 0.5 m of water, and the same with no bed
    d0 = 0.05
    xs, ys = np.meshgrid(np.arange(0.025, 2.0, d0), np.arange(0.025, 0.8, d0))
    pts = np.column_stack([xs.ravel(), ys.ravel()])
    bed = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 0.3], [0.0, 0.3]])
    assert clear_water_height(pts, [bed], d0) == pytest.approx(0.5, abs=1e-9)
    assert clear_water_height(pts, [], d0) == pytest.approx(0.8, abs=1e-9)
    assert math.isclose(clear_water_height(pts[pts[:, 1] < 0.3], [bed], d0), 0.0)


def test_sloshing_over_a_darcy_bed_damps_as_linear_theory():
    """A standing wave over a porous bed loses amplitude at the rate of the linear dispersion
    relation of ispher.porous.wave_damping (eq. 1': potential flow over the bed momentum of thesis
    eq. 6.4; to first order K_h k tanh(k hp) / (2 cosh^2 kh), Reid & Kajiura 1957). The step's
    linearised damping of sloshing modes 1-3 (ispher.linear_stability.mode_near), over the bed
    minus over a solid floor (the numerics' own damping), must match it within 15 %. Measured
    0.89 / 0.96 / 1.01 at 8 particles over the depth, 0.86-0.97 at 10 and 15 (tools/porous_sloshing.py
    --linear); without the drag the difference would be 0.

    Without the rest shift (``shifting.at_rest: 0``): linearised about rest, the rest shift is fully on (it is gated off
    above 0.5 % of sqrt(g H), which a wave of these amplitudes exceeds); with it the bed's extra
    damping is 0.40 of the theory's."""
    import math
    import sys

    from conftest import ROOT
    from ispher.porous.properties import mcdougal_permeability
    from ispher.porous.wave_damping import darcy_wave_mode

    sys.path.insert(0, str(ROOT / "tools"))
    from porous_sloshing import case_dict, modal_rates

    common = dict(spacing=0.025, length=1.0, depth=0.2, bed=0.2, end=1.0, cf_off=True, sets=("shifting.at_rest=0",))
    bed, _ = modal_rates(case_dict(porous=True, **common), modes=3, depth=0.2)
    solid, _ = modal_rates(case_dict(porous=False, **common), modes=3, depth=0.2)
    for (n, _, f_bed, r_bed), (_, _, f_solid, r_solid) in zip(bed, solid):
        f, theory = darcy_wave_mode(n * math.pi, depth=0.2, bed_depth=0.2, porosity=0.39,
                                    permeability=mcdougal_permeability(0.0055, 0.39))
        assert abs(f_bed / f - 1.0) < 0.04 and abs(f_solid / f - 1.0) < 0.04, (n, f, f_bed, f_solid)
        assert r_solid < 0.0, (n, r_solid)  # at rest, the step damps the wave slightly
        assert (r_solid - r_bed) / theory == pytest.approx(1.0, abs=0.15), (n, r_solid - r_bed, theory)


def test_darcy_wave_mode_first_order_is_the_energy_argument():
    """The root of the dispersion relation (1') tends to the first-order rate (1) as the bed's
    conductivity falls (K_h k / omega -> 0), and its frequency to the solid-floor wave's."""
    import math

    from ispher.porous.wave_damping import darcy_damping_rate, darcy_wave_mode

    k, h, hp, n = math.pi, 0.2, 0.2, 0.39
    for kp in (1e-10, 1e-11):
        f, rate = darcy_wave_mode(k, depth=h, bed_depth=hp, porosity=n, permeability=kp)
        first = darcy_damping_rate(k, depth=h, bed_depth=hp, conductivity=kp * G / 1e-6)
        assert rate == pytest.approx(first, rel=2e-3)
        assert f == pytest.approx(math.sqrt(G * k * math.tanh(k * h)) / (2 * math.pi), rel=1e-3)


def test_solitary_attenuation_long_wave_limit_is_packwood_peregrine():
    """The adiabatic energy balance of ispher.porous.wave_damping with the thin-bed, long-wave
    dissipation reproduces the thesis's Packwood & Peregrine formula (0.694 at 36 m,
    FORMULAS.md); with the bed's and the water's finite depths it dissipates less (0.789)."""
    from ispher.porous.properties import hydraulic_conductivity, mcdougal_permeability
    from ispher.porous.wave_damping import packwood_peregrine, solitary_attenuation

    kh = hydraulic_conductivity(mcdougal_permeability(0.0055, 0.39), 1e-6, G)
    x = np.array([5.0, 20.0, 36.0])
    kw = dict(hi=0.11, h0=0.4, hp=0.4, conductivity=kh)
    formula = packwood_peregrine(x, **kw)
    assert formula[-1] == pytest.approx(0.695, abs=0.002)
    np.testing.assert_allclose(solitary_attenuation(x, long_wave=True, **kw), formula, rtol=1e-5)
    finite = solitary_attenuation(x, **kw)
    assert np.all(finite > formula) and finite[-1] == pytest.approx(0.789, abs=0.002)


def test_zone_geometry_against_brute_force():
    """Point in a non-convex polygon (an L) against its two rectangles; the nearest point on a set
    of segments (one of them degenerate) against the segments sampled at most 5e-5 m apart; no segment
    gives an infinite distance."""
    from ispher.porous.zones import nearest_points_on_segments, points_in_polygon

    rng = np.random.default_rng(7)
    x = rng.uniform(-0.1, 1.1, (4000, 2))
    ell = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.4], [0.4, 0.4], [0.4, 1.0], [0.0, 1.0]])
    in_ell = ((x[:, 0] > 0) & (x[:, 0] < 1) & (x[:, 1] > 0) & (x[:, 1] < 0.4)) | \
             ((x[:, 0] > 0) & (x[:, 0] < 0.4) & (x[:, 1] > 0) & (x[:, 1] < 1))
    assert np.array_equal(points_in_polygon(x, ell), in_ell)

    a = np.array([[0.1, 0.2], [0.9, 0.9], [0.5, 0.5]])
    b = np.array([[0.8, 0.3], [0.2, 0.7], [0.5, 0.5]])  # the last one is a point
    foot, dist = nearest_points_on_segments(x[:300], a, b)
    s = np.linspace(0.0, 1.0, 20_001)[:, None]  # samples at most 5e-5 m apart
    samples = np.concatenate([p + s * (q - p) for p, q in zip(a, b)])
    brute = np.array([np.hypot(*(samples - xi).T).min() for xi in x[:300]])
    assert np.all(dist <= brute + 1e-12) and np.all(dist > brute - 5e-5)
    assert np.allclose(np.hypot(*(x[:300] - foot).T), dist, rtol=0, atol=1e-15)
    assert np.all(np.isinf(nearest_points_on_segments(x[:3], np.zeros((0, 2)), np.zeros((0, 2)))[1]))


def test_storage_ramp_goes_from_clear_water_to_the_zone_across_the_interface():
    """The porosity of storage (porous.storage) is 1 in clear water, the zone's inside it, and linear
    across the interface zone (2 D0 each side of a fluid-facing edge); not ramped along a wall."""
    from ispher.porous.zones import interface_segments, ramped_porosity

    poly = np.array([[0.0, 0.0], [0.4, 0.0], [0.4, 0.2], [0.0, 0.2]])
    tank = [np.array([[0.0, 1.0], [0.0, 0.0], [0.4, 0.0], [0.4, 1.0]])]
    seg = interface_segments(poly, tank, 0.02)
    y = np.array([0.3, 0.24, 0.22, 0.2, 0.18, 0.16, 0.1, 0.01])
    n = ramped_porosity(np.column_stack([np.full_like(y, 0.2), y]), (poly,), (seg,), np.array([0.4]), 0.04)
    assert n == pytest.approx([1.0, 1.0, 0.85, 0.7, 0.55, 0.4, 0.4, 0.4])
    # next to the floor (on the wall line) nothing ramps
    assert ramped_porosity(np.array([[0.2, 0.001]]), (poly,), (seg,), np.array([0.4]), 0.04) == pytest.approx(0.4)


def filling_layer(storage, end=1.5, porosity=0.7):
    """A 0.1 m layer of water released over a dry porous layer 0.1 m thick (d50 = 2 cm) in a 0.4 m
    tank, D0 = 0.01 m; gauges at x = 0.1, 0.2, 0.3 m."""
    por = {"zones": [{"name": "layer", "polygon": [[0, 0], [0.4, 0], [0.4, 0.1], [0, 0.1]],
                      "porosity": porosity, "d50": 0.02}], "storage": storage}
    d = tank_case(d0=0.01, alpha=0.05, end=end, porous=por,
                  probes=[{"name": f"g{k}", "type": "gauge", "x": 0.1 * k} for k in (1, 2, 3)])
    d["geometry"]["fluid_blocks"] = [{"origin": [0.0, 0.1], "size": [0.4, 0.1]}]
    d["geometry"]["tank"]["height"] = 0.4
    return case_from_dict(d, source="<filling layer>")


@pytest.mark.parametrize("storage, level", [(True, 0.1 + 0.1 * (1 - 0.5)), (False, 0.1)])
def test_water_entering_a_dry_layer_fills_its_pores_with_storage_porosity(storage, level):
    """Volume of water: 0.1 m of water over a dry layer of porosity 0.5, 0.1 m thick, settles with
    its surface at 0.1 + 0.1 (1 - n) = 0.15 m. With storage porosity (porous.storage) the gauges read
    0.1473 m from 1.2 to 1.5 s (measured; 0.1285, 0.1375, 0.1573 m against 0.13, 0.14, 0.16 m at
    n = 0.7, 0.6, 0.4): within 4 mm (0.4 D0) asserted. The thesis's apparent-velocity formulation fills
    the whole volume instead of the pores and settles at the layer's top, 0.100 m, 50 mm lower."""
    from ispher.simulation import Simulation

    sim = Simulation(filling_layer(storage, porosity=0.5), progress=False)
    rows = []
    res = sim.run(on_step=[lambda s, _r: rows.append((s.t, *s.probe_values())) if s.t > 1.2 else None])
    assert res.status == "ok", res.reason
    rows = np.asarray(rows)
    assert abs(rows[:, 1:].mean() - level) < 0.004, rows[:, 1:].mean()
    P = sim.particles
    assert sim.stepper.wall_crossings == 0 and np.linalg.norm(P.u[:P.n_fluid], axis=1).max() < 0.3


def test_storage_porosity_keeps_a_saturated_bed_at_rest_hydrostatic():
    """Storage porosity (porous.storage) at rest: particles in the bed carry n times the clear-water
    mass (their pore water), the bed stays saturated and P = rho g (H - y) through it (1 s, D0 = 0.02 m)."""
    from ispher.simulation import Simulation

    por = _porous()
    por["storage"] = True
    case = case_from_dict(tank_case(d0=0.02, alpha=0.05, end=1.0, porous=por), source="<t>")
    sim = Simulation(case, progress=False)
    P = sim.particles
    y0 = P.x[:P.n_fluid, 1]
    assert P.mass[:P.n_fluid][y0 < 0.15].max() == pytest.approx(0.39 * P.mass[:P.n_fluid][y0 > 0.25].max())
    res = sim.run()
    assert res.status == "ok", res.reason
    y, p = P.x[:P.n_fluid, 1], P.p[:P.n_fluid]
    inner = (y > 0.05) & (y < 0.33)
    assert p[inner].mean() / (1000.0 * G * (0.4 - y[inner])).mean() == pytest.approx(1.0, abs=0.02)
    assert np.linalg.norm(P.u[:P.n_fluid], axis=1).max() < 0.01 * np.sqrt(G * 0.4)


def test_a_resumed_storage_run_repeats_the_run(tmp_path):
    """Storage porosity keeps its state in the particles (masses n m) and the step's volumes: water
    entering a dry layer, run to 0.12 s with checkpoints every 0.05 s and resumed from the last one
    (0.10 s), repeats the gauges' rows after the checkpoint."""
    from ispher.io import read_probes_csv
    from ispher.simulation import Simulation

    out = tmp_path / "run"
    case = filling_layer(True, end=0.12, porosity=0.5)
    full = Simulation(case, out_dir=out, progress=False, checkpoint_every=0.05)
    assert full.run().status == "ok"
    a = read_probes_csv(out / "probes.csv")
    resumed = Simulation(case, out_dir=out, progress=False, resume=True)
    assert 0.1 - 1e-12 <= resumed.t < 0.12
    assert resumed.run().status == "ok"
    b = read_probes_csv(out / "probes.csv")
    assert np.array_equal(a["t"], b["t"]) and (b["t"] > resumed.resumed_from).sum() >= 3
    for name in ("g1", "g2", "g3"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-10, atol=0)
