"""SPH operators reproduce linear and quadratic fields in the interior of a lattice.

Tolerances: the cubic spline at h = 1.3 D0 on a square lattice; interior particles
(support untruncated). Divergence and gradient of linear fields are exact up to
the lattice's discrete kernel moment (sum_b V_b r_ab (x) grad W_ab = -1.0106 I at
h = 1.3 D0, so 1.5 % is allowed); the Shao-Lo Laplacian of a quadratic field
within 2 %.
"""
import numpy as np
import pytest

from ispher.engine import operators as ops
from ispher.engine.kernel import kernel_norm
from ispher.engine.neighbours import build_neighbour_list
from ispher.geometry.lattice import block_lattice, lattice_kernel_sum
from ispher.ppe.assembly import assemble_ppe_matrix

D0 = 0.01
H = 1.3 * D0
RHO0 = 1000.0


@pytest.fixture(scope="module")
def lattice():
    x = block_lattice((0.0, 0.0), (0.3, 0.3), D0)
    norm = kernel_norm(H)
    mass = np.full(len(x), RHO0 / lattice_kernel_sum(D0, H, norm))
    offsets, indices = build_neighbour_list(x, len(x), 2 * H)
    interior = np.all((x > 3 * H) & (x < 0.3 - 3 * H), axis=1)
    return x, mass, norm, offsets, indices, interior


def test_summation_density_is_rho0_at_rest(lattice):
    x, mass, norm, off, idx, inner = lattice
    rho = ops.summation_density(x, mass, len(x), off, idx, H, norm)
    assert np.allclose(rho[inner], RHO0, rtol=1e-12)


def test_divergence_of_linear_field(lattice):
    x, mass, norm, off, idx, inner = lattice
    u = np.column_stack([0.3 * x[:, 0] - 0.7 * x[:, 1] + 1.0, 0.2 * x[:, 0] + 0.5 * x[:, 1]])
    rho = ops.summation_density(x, mass, len(x), off, idx, H, norm)
    div_r = ops.position_divergence(x, mass / RHO0, len(x), off, idx, H, norm)
    skip = np.zeros(len(x), np.bool_)
    div_u = ops.wet_support_and_divergence(x, u, u, rho, mass, mass / RHO0, mass / RHO0, skip, len(x), off, idx, H,
                                           norm)[3]
    assert np.allclose(div_u[inner], 0.8, rtol=1.5e-2)
    assert np.allclose(div_r[inner], 2.0, rtol=1.5e-2)  # Lee et al. (2008): 2 in the 2D interior


def test_symmetric_gradient_of_linear_field(lattice):
    x, mass, norm, off, idx, inner = lattice
    p = 2000.0 + 1500.0 * x[:, 0] - 9810.0 * x[:, 1]
    g = ops.symmetric_pressure_gradient(x, p, mass, RHO0, len(x), off, idx, H, norm)
    assert np.allclose(g[inner] * RHO0, [1500.0, -9810.0], rtol=1.5e-2, atol=1.5e-2 * 9810)


def test_shao_lo_laplacian_of_quadratic_field(lattice):
    x, mass, norm, off, idx, inner = lattice
    n = len(x)
    vol = mass / RHO0
    row_of = np.arange(n)
    indptr, cols, vals, _ = assemble_ppe_matrix(x=x, volume=vol, n_centre=n, offsets=off, indices=idx,
                                               row_of=row_of, h=H, norm=norm, eta2=(0.1 * H) ** 2, rho0=RHO0)
    import scipy.sparse as sp
    M = sp.csr_matrix((vals, cols, indptr), shape=(n, n))
    p = 3.0 * x[:, 0] ** 2 + 2.0 * x[:, 1] ** 2 + x[:, 0] * x[:, 1]
    lap = -(M @ p) / vol * RHO0  # M p = -V lap(p)/rho0
    assert np.allclose(lap[inner], 10.0, rtol=2e-2)


def test_laminar_viscosity_vanishes_for_uniform_flow_and_damps_shear(lattice):
    x, mass, norm, off, idx, inner = lattice
    rho = np.full(len(x), RHO0)
    u = np.tile([0.3, -0.1], (len(x), 1))
    acc = ops.laminar_viscosity(x, u, rho, mass, len(x), len(x), off, idx, H, norm, 1e-6, (0.1 * H) ** 2, True)
    assert np.abs(acc[inner]).max() < 1e-12
    # u_x = y^2 -> nu lap u = 2 nu
    u = np.column_stack([x[:, 1] ** 2, np.zeros(len(x))])
    acc = ops.laminar_viscosity(x, u, rho, mass, len(x), len(x), off, idx, H, norm, 1e-3, (0.1 * H) ** 2, True)
    assert np.allclose(acc[inner, 0], 2e-3, rtol=3e-2)


def test_a_list_with_a_skin_gives_the_sums_of_the_exact_support():
    """The passes drop a pair past 2h before its kernel (ops.support2): with a list three times
    wider than the support, including pairs within rounding of r = 2h, the summation density, the
    divergences and the Shepard moments equal the sums over the pairs within 2h bit for bit."""
    rng = np.random.default_rng(3)
    x = block_lattice((0.0, 0.0), (0.2, 0.2), D0) + rng.uniform(-0.2, 0.2, (400, 2)) * D0
    # pairs just inside 2h, at 2h and just past it (within the 1e-9 margin of ops.support2)
    for k, r in enumerate((2 * H * (1 - 2e-10), 2 * H, 2 * H * (1 + 2e-10))):
        x[10 + 3 * k] = x[200 + 3 * k] + (r, 0.0)
    n = len(x)
    norm = kernel_norm(H)
    mass = np.full(n, RHO0 * D0 * D0)
    u = rng.normal(size=(n, 2))
    wide = build_neighbour_list(x, n, 6 * H)
    # the same list, in the same order, without its pairs past 2h (so the sums run in the same order)
    centre = np.repeat(np.arange(n), np.diff(wide[0]))
    keep = np.linalg.norm(x[centre] - x[wide[1]], axis=1) / H < 2.0
    exact = (np.concatenate([[0], np.cumsum(np.bincount(centre[keep], minlength=n))]), wide[1][keep])
    assert wide[1].size > 2 * exact[1].size
    rho_w = ops.summation_density(x, mass, n, *wide, H, norm)
    rho_e = ops.summation_density(x, mass, n, *exact, H, norm)
    assert np.array_equal(rho_w, rho_e)
    dr_w = ops.position_divergence(x, mass / RHO0, n, *wide, H, norm)
    dr_e = ops.position_divergence(x, mass / RHO0, n, *exact, H, norm)
    assert np.array_equal(dr_w, dr_e)
    skip = np.zeros(n, np.bool_)
    s_w, g_w, c_w, du_w, dv_w, r_w = ops.wet_support_and_divergence(x, u, -u, rho_w, mass, mass / RHO0, mass / RHO0,
                                                                    skip, n, *wide, H, norm)
    s_e, g_e, c_e, du_e, dv_e, r_e = ops.wet_support_and_divergence(x, u, -u, rho_e, mass, mass / RHO0, mass / RHO0,
                                                                    skip, n, *exact, H, norm)
    assert np.array_equal(s_w, s_e) and np.array_equal(g_w, g_e) and np.array_equal(c_w, c_e)
    assert np.array_equal(r_w, dr_w) and np.array_equal(r_e, dr_w)
    assert np.array_equal(du_w, du_e) and np.array_equal(dv_w, dv_e) and np.array_equal(dv_w, -du_w)
    # and no pair within 2h was dropped: the neighbour counts within 2h are numpy's
    assert np.array_equal(c_w, np.bincount(centre[keep], minlength=n))


def test_the_fused_passes_equal_their_sums_one_at_a_time():
    """The step's fused passes: three summation densities in one pass equal three passes bit for bit,
    and the wet support moments and divergences equal a brute-force sum over the pairs within 2h that
    are not skipped (a quarter of the particles skipped at random), while the position divergence in
    the same pass, over all pairs, equals its own pass bit for bit."""
    from ispher.engine.kernel import dwdr_cubic, w_cubic

    rng = np.random.default_rng(7)
    x = block_lattice((0.0, 0.0), (0.2, 0.2), D0) + rng.uniform(-0.25, 0.25, (400, 2)) * D0
    n = len(x)
    norm = kernel_norm(H)
    mass = RHO0 * D0 * D0 * rng.uniform(0.9, 1.1, n)
    vol = mass / RHO0
    lst = build_neighbour_list(x, n, 2 * H + 0.3 * D0)  # with a skin, as in a run
    xs = [x + rng.normal(scale=0.05 * D0, size=x.shape) for _ in range(3)]
    rho3 = ops.summation_density_triple(*xs, mass, n, *lst, H, norm)
    for xi, r in zip(xs, rho3):
        assert np.array_equal(r, ops.summation_density(xi, mass, n, *lst, H, norm))

    u, v = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
    rho = rho3[0]
    skip = rng.random(n) < 0.25
    vol_r = mass / rho
    S, gS, count, du, dv, dr = ops.wet_support_and_divergence(x, u, v, rho, mass, vol, vol_r, skip, n, *lst, H, norm)
    # the position divergence over every neighbour, skipped or not, is its own pass's bit for bit
    assert np.array_equal(dr, ops.position_divergence(x, vol_r, n, *lst, H, norm))
    d = x[:, None, :] - x[None, :, :]
    r = np.linalg.norm(d, axis=2)
    pair = (r > 0) & (r < 2 * H) & ~skip[None, :]
    w = np.where(pair, np.vectorize(w_cubic)(r, H, norm), 0.0)
    f = np.where(pair, np.vectorize(dwdr_cubic)(r, H, norm) / np.where(r > 0, r, 1.0), 0.0)  # grad_a W = f r_ab
    assert np.allclose(S, vol * w_cubic(0.0, H, norm) + w @ vol, rtol=1e-12)
    assert np.allclose(gS, np.einsum("ab,b,abk->ak", f, vol, d), rtol=1e-10, atol=1e-12 * np.abs(gS).max())
    assert np.array_equal(count, pair.sum(axis=1))
    for field, div in ((u, du), (v, dv)):
        ref = np.einsum("ab,b,abk,abk->a", f, mass, field[None, :, :] - field[:, None, :], d) / rho
        assert np.allclose(div, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
    assert skip.any() and count.min() > 0  # not a vacuous test: every centre has wet neighbours
