"""SPS turbulence (thesis 3.7): no stress for rigid rotation or uniform flow, the Smagorinsky nu_T of a
simple shear, the stress divergence of a parabolic profile, momentum conservation and dissipation of the
symmetric (adjoint) divergence, the splash particle of issue 6, and the switch in a run."""
import numpy as np
import pytest

from ispher.engine.kernel import kernel_norm
from ispher.engine.neighbours import build_neighbour_list
from ispher.engine.turbulence import (
    SUPPORT_MIN, corrected_kernel_factors, sps_acceleration, sps_eddy_viscosity, sps_stress_divergence,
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
    # S_xy = gamma / 2, |S| = sqrt(2 S_ij S_ij) = gamma, nu_T = (C_s D0)^2 gamma (thesis eq. 3.30-3.32),
    # at the edges and corners too (the corrected gradient)
    assert np.allclose(strain[:, 2], gamma / 2, rtol=1e-9) and np.allclose(strain[:, :2], 0.0, atol=1e-9)
    assert np.allclose(nu_t, (CS * D0) ** 2 * gamma, rtol=1e-9)
    # a uniform stress has no divergence inside; at the edges the traction of the cut stress acts,
    # and sums to nothing over the block (a uniform stress exerts no net force on a closed body)
    acc = accel(x, u, volume, offsets, indices)
    assert np.max(np.abs(acc[interior(x)])) < 1e-9
    assert np.max(np.abs(acc)) > 1e-3 and np.allclose(volume @ acc, 0.0, atol=1e-15)


def test_stress_divergence_is_exact_for_uniform_and_linear_stress_in_a_full_support():
    x, volume, offsets, indices = lattice()
    n = len(x)
    inner = interior(x)
    factors = corrected_kernel_factors(x, volume, n, offsets, indices, H, kernel_norm(H))
    uniform = np.tile([2.0, -1.0, 0.5], (n, 1))
    acc = sps_stress_divergence(x, volume, factors, uniform, n, n, offsets, indices, H, kernel_norm(H))
    assert np.max(np.abs(acc[inner])) < 1e-9
    # T_xx = 3 x, T_yy = -2 y, T_xy = 5 y: div T = (3 + 5, 0 - 2)
    linear = np.c_[3.0 * x[:, 0], -2.0 * x[:, 1], 5.0 * x[:, 1]]
    acc = sps_stress_divergence(x, volume, factors, linear, n, n, offsets, indices, H, kernel_norm(H))
    assert np.allclose(acc[inner], [8.0, -2.0], atol=1e-9)


def cloud(seed=3, n=14, jitter=0.3):
    """A jittered n x n block of fluid with unequal volumes, a random velocity field and its SPS operators."""
    rng = np.random.default_rng(seed)
    x, _, _, _ = lattice(n)
    x = x + rng.uniform(-jitter, jitter, x.shape) * D0
    volume = D0 * D0 * rng.uniform(0.8, 1.2, len(x))
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    u = rng.normal(0.0, 0.3, x.shape)
    return x, volume, offsets, indices, u


def test_stress_divergence_conserves_momentum_and_only_dissipates():
    """The symmetric divergence is the negative adjoint of the corrected strain-rate operator (Bonet & Lok
    1999): sum_a V_a (div T)_a = 0 for any stress (antisymmetric pair terms, thesis eq. 2.28), and the SPS
    power sum_a V_a u_a . (div T)_a = -sum_a V_a 2 nu_T S_a : S_a <= 0 (C_I = 0), cut supports included."""
    x, volume, offsets, indices, u = cloud()
    n = len(x)
    factors = corrected_kernel_factors(x, volume, n, offsets, indices, H, kernel_norm(H))
    stress = np.random.default_rng(4).normal(0.0, 1.0, (n, 3))
    acc = sps_stress_divergence(x, volume, factors, stress, n, n, offsets, indices, H, kernel_norm(H))
    assert np.abs(acc).max() > 10.0 and np.allclose(volume @ acc, 0.0, atol=1e-12 * np.abs(volume @ np.abs(acc)).max())
    strain, nu_t = strain_and_nu(x, u, volume, offsets, indices)
    a = accel(x, u, volume, offsets, indices)
    s_s = strain[:, 0] ** 2 + strain[:, 1] ** 2 + 2.0 * strain[:, 2] ** 2
    power = np.sum(volume * np.sum(u * a, axis=1))
    dissipation = np.sum(volume * 2.0 * nu_t * s_s)
    assert dissipation > 0.0 and power == pytest.approx(-dissipation, rel=1e-9)


def self_coupling(x, u, volume, offsets, indices, a, cs=0.25):
    """d (SPS acceleration of a) / d u_a (2 x 2), by central differences."""
    n = len(x)
    f = lambda v: sps_acceleration(x, v, volume, n, n, offsets, indices, H, kernel_norm(H), cs, 0.0, D0)[0][a]
    jac = np.zeros((2, 2))
    for j in range(2):
        du = np.zeros_like(u)
        du[a, j] = 1e-6
        jac[:, j] = (f(u + du) - f(u - du)) / 2e-6
    return jac


def test_the_issue_6_splash_particle_is_not_driven_by_its_own_stress():
    """Issue 6: a splash particle with three fluid neighbours near the edge of its support (their offsets,
    in D0, from the dam-break particle that left at 129 m/s) above a block. Its support is more truncated
    than a quarter plane, so it resolves no strain of its own (L_a = 0, SUPPORT_MIN) and the stress of its
    neighbours only damps it: the self-coupling d a_a / d u_a has no positive eigenvalue (the old
    difference-form divergence had +446 and +1360 1/s here; +585 and +2092 1/s in the dam break) and stays
    within the viscous limit."""
    rel = np.array([[1.856, -1.738], [2.045, -1.042], [0.974, -0.39]])  # neighbours - splash particle, in D0
    # the fluid the neighbours belong to, kept outside the splash particle's support (2.6 D0)
    i, j = np.meshgrid(np.arange(-2, 9), np.arange(-8, 2), indexing="ij")
    block = np.c_[i.ravel(), j.ravel() + 0.5].astype(float)
    to_rel = np.hypot(*(block[:, None] - rel[None]).transpose(2, 0, 1))
    keep = (np.hypot(*block.T) > 2.7) & (to_rel.min(axis=1) > 0.7)
    x = np.r_[block[keep], rel, [[0.0, 0.0]]] * D0
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    a = len(x) - 1
    volume = np.full(len(x), D0 * D0)
    assert np.sum(np.hypot(*x[:-1].T) < 2 * H) == 3
    factors = corrected_kernel_factors(x, volume, len(x), offsets, indices, H, kernel_norm(H))
    assert not factors[a].any()  # below SUPPORT_MIN
    assert sum(factors[k].any() for k in range(a - 3, a)) >= 2  # its neighbours resolve their strain
    rng = np.random.default_rng(5)
    u = np.c_[40.0 * x[:, 1], np.zeros(len(x))] + rng.normal(0.0, 0.3, x.shape)
    _, nu_t = strain_and_nu(x, u, volume, offsets, indices)
    ev = np.linalg.eigvals(self_coupling(x, u, volume, offsets, indices, a))
    nu_max = nu_t.max() * (0.25 / CS) ** 2
    assert np.all(ev.real <= 1e-9 * nu_max / D0 ** 2)
    assert np.all(np.abs(ev) * 0.1 * D0 ** 2 / nu_max < 2.0)  # explicit Euler stable at dt = 0.1 D0^2 / nu_T


def test_support_criterion_keeps_the_free_surface_and_the_corners():
    """SUPPORT_MIN drops only supports more truncated than a quarter plane: every particle of a block,
    corners included, keeps its correction, and its velocity gradient."""
    x, volume, offsets, indices = lattice()
    factors = corrected_kernel_factors(x, volume, len(x), offsets, indices, H, kernel_norm(H))
    b = np.linalg.inv(np.transpose(factors, (0, 2, 1)))
    s_min = np.linalg.svd(b, compute_uv=False).min(axis=1)
    assert s_min.min() >= SUPPORT_MIN and np.isclose(s_min.max(), 1.0, atol=0.02)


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


def test_wall_strain_none_leaves_the_walls_out_of_the_sps_terms():
    """physics.turbulence.wall_strain: a uniform stream over a wall at rest has strain (and SPS
    stress) in the rows next to the wall when the wall particles enter the sums ('no_slip', the
    step passes n_centre); with 'none' the step passes n_fluid, the SPS terms see the fluid
    only, and the uniform stream has none anywhere."""
    from ispher.case import case_from_dict
    from conftest import tank_case

    n = 20
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x = np.c_[i.ravel() * D0, j.ravel() * D0].astype(float)
    wall = x[:, 1] < 2.5 * D0  # the three bottom rows stand for a wall and its layers
    x = np.r_[x[~wall], x[wall]]  # fluid first, as in the engine
    nf = int((~wall).sum())
    u = np.zeros_like(x)
    u[:nf, 0] = 1.0
    volume = np.full(len(x), D0 * D0)
    offsets, indices = build_neighbour_list(x, len(x), 2.0 * H)
    norm = kernel_norm(H)
    with_walls, nu_walls = sps_acceleration(x, u, volume, nf, len(x), offsets, indices, H, norm, CS, 0.0, D0)
    fluid_only, nu_fluid = sps_acceleration(x, u, volume, nf, nf, offsets, indices, H, norm, CS, 0.0, D0)
    assert nu_walls > 1e-5 and np.abs(with_walls).max() > 0.1  # ~0.4 m/s2 in the row over the wall
    assert nu_fluid < 1e-12 and np.abs(fluid_only).max() < 1e-9
    case = case_from_dict(tank_case(physics={"turbulence": {"model": "sps", "wall_strain": "none"}}), source="<t>")
    assert case.physics.turbulence.wall_strain == "none"
