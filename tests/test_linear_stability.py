"""Linear stability of the step about a tank at rest (ispher.linear_stability; docs/stability.md,
"Linear stability of the tank at rest").

- The linearisation is the step's: the Jacobian times a small perturbation matches the step's own
  response to it.
- Below the surface rows, any arrangement of particles at rest is an equilibrium at alpha = 0: the
  well-balanced source makes the hydrostatic field the PPE's solution on the perturbed positions, and
  the corrected gradient is exact for it, so a random displacement makes little flow 4 D0 and more
  below the surface (under a tenth of the surface row's); without the balance, or with the thesis's
  symmetric gradient, it does.
- The coarse tank at rest (10 particles over the depth) has no mode that grows faster than 0.05 /s
  (e-folding 20 s; the defaults measure 0.027 /s, and 0.22 /s without the rest shift
  ``shifting.at_rest``, docs/stability.md), and the check sees an unstable treatment: the thesis's
  Dirichlet free surface (P = 0 on the surface particles) grows at over 0.5 /s.
"""
import numpy as np

from conftest import tank_case
from ispher.case import case_from_dict
from ispher.linear_stability import _StepMap, linear_stability, step_jacobian
from ispher.simulation import Simulation

D0 = 0.04  # 10 particles over the 0.4 m depth, 100 fluid particles


def tank(alpha=0.05, *overrides):
    data = tank_case(d0=D0, alpha=alpha)
    data["ppe"].update({"tol": 1e-13, "max_iter": 3000})
    return case_from_dict(data, source="<tank>", overrides=overrides)


def test_jacobian_matches_the_step_for_a_small_perturbation():
    sim = Simulation(tank(), progress=False)
    J, dt, _ = step_jacobian(sim)
    step = _StepMap(sim, dt)
    z0, scale = step.state, step.scale
    # in D0 and D0/dt; small against the rest shift's gate speed (its (|u|/u_g)^2 is a non-linear term)
    dz = 1e-6 * np.random.default_rng(3).standard_normal(z0.size)
    response = (step(z0 + dz * scale) - step(z0 - dz * scale)) / (2.0 * scale)
    assert np.linalg.norm(response - J @ dz) < 1e-3 * np.linalg.norm(J @ dz)


def one_step_flow(*overrides):
    """|u| after one step of the tank at alpha = 0 from a random 1e-3 D0 displacement, less the flow
    of the same step from the lattice, per row (top row first), in g dt per D0 of displacement."""
    sim = Simulation(tank(0.0, "shifting.velocity=0", *overrides), progress=False)
    step = _StepMap(sim, sim.dt_max)
    nf = sim.particles.n_fluid
    z0 = step.state
    delta = 1e-3 * D0
    dz = np.zeros_like(z0)
    dz[:2 * nf] = delta * np.random.default_rng(1).standard_normal(2 * nf)
    du = (step(z0 + dz) - step(z0))[2 * nf:].reshape(nf, 2)
    flow = np.linalg.norm(du, axis=1) / (9.81 * sim.dt_max) / (delta / D0)
    row = np.round(z0[:2 * nf].reshape(nf, 2)[:, 1] / D0 - 0.5).astype(int)
    return np.array([flow[row == r].mean() for r in range(row.max(), -1, -1)])


def test_any_arrangement_at_rest_is_an_equilibrium_below_the_surface_rows():
    # measured: 0.50 in the surface row, at most 0.030 from 4 D0 down (the PPE's non-local answer
    # to the surface rows); without the balance 0.21-0.36 there, with the thesis's symmetric
    # gradient (and Dirichlet surface) 5-11
    flow = one_step_flow()
    assert flow[4:].max() < 0.1 * flow[0], flow
    unbalanced = one_step_flow("ppe.well_balanced=false")
    assert unbalanced[4:].max() > 0.3 * unbalanced[0], unbalanced
    symmetric = one_step_flow("physics.pressure_gradient=symmetric", "free_surface.model=dirichlet")
    assert symmetric[4:].max() > 3.0 * flow[0], symmetric


def test_tank_at_rest_has_no_fast_growing_mode():
    # measured 0.027 /s (e-folding 37 s) with the rest shift, 0.216 /s without it
    report = linear_stability(tank())
    assert report.max_rate < 0.05, report.modes[0]
    assert linear_stability(tank(0.05, "shifting.at_rest=0")).max_rate > 0.15


def test_the_check_sees_the_dirichlet_surface_grow():
    report = linear_stability(tank(0.05, "free_surface.model=dirichlet"))
    assert report.max_rate > 0.5, report.modes[0]  # measured 0.88 /s (3.0 /s without SHIFT_REST)
    assert report.modes[0].surface_share > 0.5
