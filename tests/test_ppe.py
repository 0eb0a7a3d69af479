"""The PPE as plain linear algebra: manufactured Poisson problem, symmetry, definiteness, failure reporting."""
import numpy as np
import pytest
import scipy.sparse as sp

from ispher.engine.kernel import kernel_norm
from ispher.engine.neighbours import build_neighbour_list
from ispher.geometry.lattice import block_lattice
from ispher.ppe.assembly import assemble_ppe_matrix, pin_rows, unanchored_rows
from ispher.ppe.solver import solve_ppe

RHO0 = 1000.0


def poisson_system(d0):
    """Unit square of unknowns with a Dirichlet frame (P = exact) of 3 particle rows outside it."""
    h = 1.3 * d0
    pad = 3 * d0
    x = block_lattice((-pad, -pad), (1 + 2 * pad, 1 + 2 * pad), d0)
    inside = np.all((x > 0) & (x < 1), axis=1)
    order = np.argsort(~inside, kind="stable")
    x = x[order]
    inside = inside[order]
    n = len(x)
    norm = kernel_norm(h)
    offsets, indices = build_neighbour_list(x, n, 2 * h)
    row_of = np.where(inside, np.cumsum(inside) - 1, -1)
    vol = np.full(n, d0 * d0)
    indptr, cols, vals, anchor = assemble_ppe_matrix(
        x=x, volume=vol, n_centre=n, offsets=offsets, indices=indices, row_of=row_of, h=h, norm=norm,
        eta2=(0.1 * h) ** 2, rho0=RHO0)
    A = sp.csr_matrix((vals, cols, indptr), shape=(inside.sum(),) * 2)
    exact = np.sin(np.pi * x[:, 0]) * np.sin(np.pi * x[:, 1]) * 1e3
    # M p = -V lap(p)/rho0 with the Dirichlet values moved to the right-hand side
    lap = -2 * np.pi**2 * exact
    rhs = -vol[inside] * lap[inside] / RHO0
    full = sp.csr_matrix((vals, cols, indptr), shape=(inside.sum(),) * 2)
    # Dirichlet coupling: recompute M over all particles to move known values to the rhs
    row_all = np.arange(n)
    ip2, c2, v2, _ = assemble_ppe_matrix(x=x, volume=vol, n_centre=n, offsets=offsets, indices=indices,
                                         row_of=row_all, h=h, norm=norm, eta2=(0.1 * h) ** 2, rho0=RHO0)
    Mall = sp.csr_matrix((v2, c2, ip2), shape=(n, n))
    coupling = Mall[inside][:, ~inside]
    rhs = rhs - coupling @ exact[~inside]
    return full, rhs, exact[inside], anchor


@pytest.mark.parametrize("pre", ["ruge_stuben", "smoothed_aggregation", "none"])
def test_manufactured_poisson_problem(pre):
    A, b, exact, _ = poisson_system(0.025)
    res = solve_ppe(A, b, tol=1e-10, max_iter=2000, preconditioner=pre)
    assert res.converged and res.residual <= 1e-9
    err = np.abs(res.p - exact).max() / np.abs(exact).max()
    assert err < 0.02


def test_manufactured_problem_converges_with_resolution():
    errs = []
    for d0 in (0.05, 0.025, 0.0125):
        A, b, exact, _ = poisson_system(d0)
        res = solve_ppe(A, b, tol=1e-11)
        errs.append(np.abs(res.p - exact).max() / np.abs(exact).max())
    assert errs[2] < errs[1] < errs[0]
    assert errs[0] / errs[2] > 2.5  # at least ~first order in D0 (observed: second)


def test_matrix_symmetric_positive_definite_and_mmatrix():
    A, _, _, anchor = poisson_system(0.05)
    assert abs(A - A.T).max() == 0.0
    d = A.diagonal()
    off = A - sp.diags(d)
    assert (d > 0).all() and (off.data <= 0).all()
    assert np.linalg.eigvalsh(A.toarray()).min() > 0
    assert (anchor >= 0).all()


def test_non_convergence_is_reported():
    A, b, _, _ = poisson_system(0.025)
    res = solve_ppe(A, b, tol=1e-12, max_iter=1, preconditioner="none")
    assert not res.converged and res.iterations == 1 and res.residual > 1e-12


def test_closed_box_null_space_is_pinned():
    d0 = 0.1
    x = block_lattice((0, 0), (1, 1), d0)
    n = len(x)
    h = 1.3 * d0
    off, idx = build_neighbour_list(x, n, 2 * h)
    indptr, cols, vals, anchor = assemble_ppe_matrix(
        x=x, volume=np.full(n, d0 * d0), n_centre=n, offsets=off, indices=idx, row_of=np.arange(n), h=h,
        norm=kernel_norm(h), eta2=(0.1 * h) ** 2, rho0=RHO0)
    A = sp.csr_matrix((vals, cols, indptr), shape=(n, n))
    assert np.linalg.eigvalsh(A.toarray()).min() < 1e-10  # singular: constant null space
    reps = unanchored_rows(indptr, cols, anchor)
    assert reps.tolist() == [0]
    rhs = np.ones(n)
    pin_rows(indptr, cols, vals, rhs, reps)
    A = sp.csr_matrix((vals, cols, indptr), shape=(n, n))
    assert abs(A - A.T).max() == 0.0
    assert np.linalg.eigvalsh(A.toarray()).min() > 0


def test_assembly_pass_gives_the_pair_laplacian_of_a_field():
    """The hydrostatic balance takes ``M_pairs P_g`` from the assembly's own pass: on every unknown's row it
    equals the separate pair Laplacian bit for bit (with a variable coefficient and skipped neighbours too)."""
    from ispher.ppe.assembly import pair_laplacian

    d0 = 0.05
    x = block_lattice((0, 0), (1, 0.6), d0)
    n = len(x)
    h = 1.3 * d0
    rng = np.random.default_rng(5)
    x = x + rng.uniform(-0.1, 0.1, x.shape) * d0
    off, idx = build_neighbour_list(x, n, 2 * h + 0.3 * d0)
    skip = np.zeros(n, np.bool_)
    skip[rng.choice(n, 20, replace=False)] = True
    row_of = np.where((x[:, 1] < 0.55) & ~skip, np.arange(n), -1)
    coef = rng.uniform(0.3, 1.0, n)
    field = RHO0 * 9.81 * (0.6 - x[:, 1])
    kw = dict(x=x, volume=np.full(n, d0 * d0), n_centre=n, offsets=off, indices=idx, row_of=row_of, h=h,
              norm=kernel_norm(h), eta2=(0.1 * h) ** 2, rho0=RHO0, skip=skip, full=True, coef=coef)
    *matrix, lap = assemble_ppe_matrix(**kw, laplacian_of=field)
    plain = assemble_ppe_matrix(**kw)
    assert all(np.array_equal(a, b) for a, b in zip(matrix, plain))
    ref = pair_laplacian(x, field, kw["volume"], skip, n, off, idx, h, kw["norm"], kw["eta2"], RHO0, coef)
    rows = row_of >= 0
    assert np.array_equal(lap[rows], ref[rows])
    assert np.abs(ref[rows]).max() > 0 and (lap[~rows] == 0).all()
