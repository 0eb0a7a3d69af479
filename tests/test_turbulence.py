"""SPS turbulence (thesis 3.7): no stress for rigid rotation or uniform flow, the Smagorinsky nu_T of a
simple shear, the stress divergence of a parabolic profile, and the switch in a run."""
import numpy as np
import pytest

from ispher.engine.kernel import kernel_norm
from ispher.engine.neighbours import build_neighbour_list
from ispher.engine.turbulence import (
    corrected_kernel_factors, sps_acceleration, sps_eddy_viscosity, sps_stress_divergence,
)

D0 = 0.01
H = 1.3 * D0
CS = 0.12


def lattice(n=20):
    """An n x n square lattice (all fluid, so its edges are cut supports like a free surface)."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x = np.c_[i.ravel() * D0, j.ravel() * D0].astype(float)
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    return x, np.full(len(x), D0 * D0), offsets, indices


def interior(x, n=20, margin=6):
    """Two kernel supports in from the edges: the strain there, and the stress divergence, see full supports."""
    lo, hi = margin * D0 - 1e-12, (n - 1 - margin) * D0 + 1e-12
    return (x[:, 0] > lo) & (x[:, 0] < hi) & (x[:, 1] > lo) & (x[:, 1] < hi)


def strain_and_nu(x, u, volume, offsets, indices):
    n = len(x)
    factors = corrected_kernel_factors(x, volume, n, offsets, indices, H, kernel_norm(H))
    return sps_eddy_viscosity(x, u, volume, factors, n, offsets, indices, H, kernel_norm(H), (CS * D0) ** 2)


def accel(x, u, volume, offsets, indices, ci=0.0):
    return sps_acceleration(x, u, volume, len(x), len(x), offsets, indices, H, kernel_norm(H), CS, ci, D0)[0]


@pytest.mark.parametrize("name, field", [
    ("uniform", lambda x: np.tile([0.7, -0.3], (len(x), 1))),
    ("rigid rotation", lambda x: 2.5 * np.c_[-(x[:, 1] - 0.05), x[:, 0] - 0.07]),
])
def test_no_strain_and_no_stress_without_deformation(name, field):
    x, volume, offsets, indices = lattice()
    u = field(x)
    strain, nu_t = strain_and_nu(x, u, volume, offsets, indices)
    assert np.max(np.abs(strain)) < 1e-9 and np.max(nu_t) < 1e-12, name  # everywhere, edges included
    assert np.max(np.abs(accel(x, u, volume, offsets, indices, ci=0.0066))) < 1e-9, name


def test_simple_shear_has_the_smagorinsky_eddy_viscosity():
    x, volume, offsets, indices = lattice()
    gamma = 3.0
    u = np.c_[gamma * x[:, 1], np.zeros(len(x))]
    strain, nu_t = strain_and_nu(x, u, volume, offsets, indices)
    # S_xy = gamma / 2, |S| = sqrt(2 S_ij S_ij) = gamma, nu_T = (C_s D0)^2 gamma (thesis eq. 3.30-3.32)
    assert np.allclose(strain[:, 2], gamma / 2, rtol=1e-9) and np.allclose(strain[:, :2], 0.0, atol=1e-9)
    assert np.allclose(nu_t, (CS * D0) ** 2 * gamma, rtol=1e-9)
    # a uniform stress has no divergence: a simple shear gets no acceleration
    assert np.max(np.abs(accel(x, u, volume, offsets, indices))) < 1e-9


def test_stress_divergence_is_exact_for_uniform_and_linear_stress_even_at_the_edges():
    x, volume, offsets, indices = lattice()
    n = len(x)
    factors = corrected_kernel_factors(x, volume, n, offsets, indices, H, kernel_norm(H))
    uniform = np.tile([2.0, -1.0, 0.5], (n, 1))
    acc = sps_stress_divergence(x, volume, factors, uniform, n, n, offsets, indices, H, kernel_norm(H))
    assert np.max(np.abs(acc)) < 1e-9
    # T_xx = 3 x, T_yy = -2 y, T_xy = 5 y: div T = (3 + 5, 0 - 2)
    linear = np.c_[3.0 * x[:, 0], -2.0 * x[:, 1], 5.0 * x[:, 1]]
    acc = sps_stress_divergence(x, volume, factors, linear, n, n, offsets, indices, H, kernel_norm(H))
    assert np.allclose(acc, [8.0, -2.0], atol=1e-9)


def test_parabolic_profile_gets_the_stress_divergence():
    """u = (a y^2, 0) for y > 0: S_xy = a y, nu_T = (C_s X)^2 2 a y, T_xy = 2 nu_T S_xy = 4 (C_s X)^2 a^2 y^2,
    so (div T)_x = dT_xy/dy = 8 (C_s X)^2 a^2 y and (div T)_y = 0."""
    x, volume, offsets, indices = lattice()
    x = x + [0.0, 0.1]  # keep y > 0
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    a = 40.0
    u = np.c_[a * x[:, 1] ** 2, np.zeros(len(x))]
    acc = accel(x, u, volume, offsets, indices)
    inner = interior(x - [0.0, 0.1])
    expected = 8 * (CS * D0) ** 2 * a ** 2 * x[inner, 1]
    assert np.allclose(acc[inner, 0], expected, rtol=1e-6)
    assert np.max(np.abs(acc[inner, 1])) < 1e-6 * np.max(expected)


def test_isotropic_part_is_a_pressure_like_gradient():
    """With C_I > 0 the -(2/3) k I part pushes down the gradient of k = C_I X^2 |S|^2."""
    x, volume, offsets, indices = lattice()
    x = x + [0.0, 0.1]
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    a, ci = 40.0, 0.0066
    u = np.c_[a * x[:, 1] ** 2, np.zeros(len(x))]
    extra = accel(x, u, volume, offsets, indices, ci=ci) - accel(x, u, volume, offsets, indices)
    inner = interior(x - [0.0, 0.1])
    # |S|^2 = 4 a^2 y^2 -> d/dy [-(2/3) C_I X^2 4 a^2 y^2] = -(16/3) C_I X^2 a^2 y
    assert np.allclose(extra[inner, 1], -(16 / 3) * ci * D0 ** 2 * a ** 2 * x[inner, 1], rtol=1e-6)


def test_turbulence_is_off_by_default_and_switches_on_in_a_run(make_tank):
    from ispher.simulation import Simulation

    assert make_tank().physics.turbulence is None
    case = make_tank(d0=0.05, end=0.01, physics={"turbulence": {"model": "sps", "cs": 0.12}})
    assert case.physics.turbulence.cs == 0.12 and case.physics.turbulence.mixing_length_ratio == 1.0
    result = Simulation(case, progress=False).run()
    assert result.status == "ok" and result.summary["n_steps"] > 0


def test_bad_turbulence_input_is_named(make_tank):
    from ispher.case import CaseError

    with pytest.raises(CaseError, match=r"physics.turbulence.model = 'k-epsilon': must be 'sps'"):
        make_tank(physics={"turbulence": {"model": "k-epsilon"}})
    with pytest.raises(CaseError, match=r"physics.turbulence.cs = -0.1: must be > 0"):
        make_tank(physics={"turbulence": {"cs": -0.1}})


def test_eddy_viscosity_enters_the_viscous_time_step_limit(make_tank):
    """PHYSICS.md: dt <= 0.1 D0^2 / (nu + nu_T); a large nu_T of the last step shrinks the next dt."""
    from ispher.simulation import Simulation

    case = make_tank(d0=0.02, physics={"turbulence": {"model": "sps"}})
    sim = Simulation(case, progress=False)
    dt = 1e-3
    assert sim._next_dt(dt, 1e-6) == pytest.approx(min(1.1 * dt, sim.dt_max))
    sim.stepper.nu_t_max = 0.1 * 0.02 ** 2 / 1e-4  # viscous limit 1e-4 s, far below dt
    assert sim._next_dt(dt, 1e-6) == pytest.approx(0.9 * dt)
