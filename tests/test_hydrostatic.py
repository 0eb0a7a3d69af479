"""Hydrostatic tank (issue 2 acceptance): after 1 s at rest, pressure within 2 % of rho g (H - y)
at mid-depth and at the bottom, maximum speed under 1 % of sqrt(g H), no particle through a wall,
for alpha = 0, 0.05 and 1 (the two pure schemes and the thesis's mixed one).

The pressure is averaged over the band of particles around each height and over the last
0.2 s (PHYSICS.md: the start-up transient settles within 50-250 steps; judge a window).
"""
import numpy as np
import pytest

from ispher.simulation import Simulation

G, RHO0, DEPTH = 9.81, 1000.0, 0.4


@pytest.fixture(scope="module", params=[0.0, 0.05, 1.0], ids=lambda a: f"alpha={a}")
def at_rest(request):
    from ispher.case import case_from_dict
    from conftest import tank_case

    case = case_from_dict(tank_case(d0=0.02, alpha=request.param, end=1.0), source="<hydrostatic>")
    samples = []

    def sample(sim, _report):
        if sim.t < 0.8:
            return
        P = sim.particles
        y = P.x[:P.n_fluid, 1]
        p = P.p[:P.n_fluid]
        mid = np.abs(y - DEPTH / 2) < 0.03
        bottom = y < 0.035
        samples.append((p[mid].mean() / (RHO0 * G * (DEPTH - y[mid])).mean(),
                        p[bottom].mean() / (RHO0 * G * (DEPTH - y[bottom])).mean()))

    sim = Simulation(case, progress=False)
    result = sim.run(on_step=[sample])
    assert result.status == "ok", result.reason
    P = sim.particles
    speed = np.linalg.norm(P.u[:P.n_fluid], axis=1).max()
    return np.asarray(samples), speed, sim.stepper.wall_crossings


def test_hydrostatic_pressure_within_2_percent(at_rest):
    ratios, _, _ = at_rest
    mid, bottom = ratios.mean(axis=0)
    assert abs(mid - 1.0) < 0.02, mid
    assert abs(bottom - 1.0) < 0.02, bottom


def test_particles_stay_at_rest(at_rest):
    _, speed, _ = at_rest
    assert speed < 0.01 * np.sqrt(G * DEPTH), speed


def test_no_particle_through_a_wall(at_rest):
    assert at_rest[2] == 0


@pytest.mark.parametrize("alpha", [0.0, 0.05, 1.0])
def test_the_scheme_as_the_thesis_writes_it_does_not_hold_the_tank(alpha):
    """Why ispher's defaults depart from the thesis (README, docs/method.md): the same tank with
    the thesis's symmetric gradient, Dirichlet surface, wall-pressure dummies, no hydrostatic
    balance and no shifting (ispher.step.THESIS_AS_WRITTEN) moves at over 10 times the 1 % of
    sqrt(g H) allowed within 1 s, at each alpha (measured at D0 = 0.04 m: 0.59, 0.37 and 0.88 m/s
    for alpha = 0, 0.05 and 1, against 0.0198 m/s)."""
    from ispher.case import case_from_dict
    from ispher.step import THESIS_AS_WRITTEN
    from conftest import tank_case

    case = case_from_dict(tank_case(d0=0.04, alpha=alpha, end=1.0), source="<thesis>", overrides=THESIS_AS_WRITTEN)
    sim = Simulation(case, progress=False)
    v_max = []
    result = sim.run(on_step=[lambda s, r: v_max.append(r.v_max)])
    assert result.status == "ok", result.reason
    assert max(v_max) > 10 * 0.01 * np.sqrt(G * DEPTH), max(v_max)


def test_a_run_lands_on_its_end_in_equal_steps_near_the_step_before():
    """The last steps of a run are equal and at least 0.9 of the step before them, and the run ends
    on time.end: a short last step would kick the pressure (the density source scales as 1/dt^2)."""
    from ispher.case import case_from_dict
    from conftest import tank_case

    case = case_from_dict(tank_case(d0=0.04, alpha=0.05, end=0.3137), source="<landing>")
    sim = Simulation(case, progress=False)
    assert sim.run().status == "ok"
    dt = np.asarray(sim.diag["dt"])
    assert sim.t == pytest.approx(0.3137, abs=1e-12) and dt.sum() == pytest.approx(0.3137, abs=1e-12)
    ending = dt[-Simulation.ENDING_STEPS:]
    assert np.ptp(ending) < 1e-12 * ending[0]
    assert np.all(dt[1:] / dt[:-1] > 0.89)
