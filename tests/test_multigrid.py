"""The compiled multigrid-preconditioned CG (ispher.ppe.multigrid) against pyamg's cycle under scipy's cg,
on the manufactured PPE system of test_ppe (a Shao-Lo matrix with a Dirichlet frame)."""
import numba
import numpy as np
import pyamg
import pytest
import scipy.sparse.linalg as spla

from ispher.ppe import multigrid, solver
from ispher.ppe.solver import build_hierarchy, solve_ppe

from test_ppe import poisson_system


@pytest.fixture(scope="module")
def system():
    A, b, exact, _ = poisson_system(0.0125)  # 6241 unknowns: the finest level is swept in 4 hybrid blocks
    assert A.shape[0] >= 4 * multigrid.BLOCK_ROWS_MIN
    return A, b, exact


@pytest.mark.parametrize("smoother", ["symmetric", "forward_backward"])
@pytest.mark.parametrize("kind", ["ruge_stuben", "smoothed_aggregation"])
def test_compiled_cycle_solves_the_ppe_like_pyamg(system, kind, smoother, monkeypatch):
    A, b, exact = system
    compiled = solve_ppe(A, b, tol=1e-10, preconditioner=kind, smoother=smoother)
    monkeypatch.setattr(solver, "COMPILED_CYCLE", False)
    reference = solve_ppe(A, b, tol=1e-10, preconditioner=kind, smoother=smoother)
    assert compiled.converged and compiled.residual <= 1e-9
    # the same solution to the tolerance, and (hybrid sweep or not) about the same iterations
    assert np.abs(compiled.p - reference.p).max() <= 1e-8 * np.abs(reference.p).max()
    assert abs(compiled.iterations - reference.iterations) <= 1
    assert np.abs(compiled.p - exact).max() / np.abs(exact).max() < 0.02  # the discretisation's own error


def test_hybrid_vcycle_is_a_symmetric_positive_definite_preconditioner(system):
    """CG needs <M x, y> = <x, M y> and <M x, x> > 0; the hybrid sweep keeps both (forward then backward
    over the same blocks, before and after the coarse correction)."""
    A, _, _ = system
    cycle = multigrid.CompiledVCycle(build_hierarchy(A, "ruge_stuben"))
    assert cycle.fine_bounds.size == multigrid.BLOCKS + 1
    _assert_symmetric_positive(cycle, A, seed=3)


def _assert_symmetric_positive(cycle, A, seed):
    """``<M x, y> = <x, M y>`` and ``<M x, x> > 0`` for random vectors."""
    rng = np.random.default_rng(seed)
    for _ in range(3):
        x, y = rng.standard_normal((2, A.shape[0]))
        mx, my = cycle.apply(A, x), cycle.apply(A, y)
        assert abs(mx @ y - x @ my) <= 1e-12 * np.linalg.norm(mx) * np.linalg.norm(y)
        assert mx @ x > 0.0


@pytest.mark.parametrize("smoother", ["symmetric", "forward_backward"])
def test_plain_gauss_seidel_levels_reproduce_pyamgs_cycle(smoother):
    """With one block per level the compiled V-cycle is pyamg's with the same smoothers, to round-off."""
    A, _, _, _ = poisson_system(0.05)  # 361 unknowns: every level in one block
    ml = build_hierarchy(A, "ruge_stuben", smoother)
    cycle = multigrid.CompiledVCycle(ml)
    assert all(np.diff(cycle.lv_bnd) == 2)
    assert cycle.symmetric == (smoother == "symmetric")
    r = np.random.default_rng(1).standard_normal(A.shape[0])
    ours = cycle.apply(A, r)
    theirs = ml.aspreconditioner(cycle="V") @ r
    assert np.abs(ours - theirs).max() <= 1e-12 * np.abs(theirs).max()


def test_forward_backward_cycle_is_symmetric_positive_definite_and_solves_to_the_same_tolerance(system):
    """A forward sweep before the coarse correction and a backward one after (the transpose of the
    forward one, block for block) keep the hybrid V-cycle symmetric and positive, as CG needs, though
    neither sweep is symmetric alone; CG with it meets the tolerance and gives the symmetric cycle's
    solution to it, with half the sweeps per cycle and a few more iterations."""
    A, b, _ = system
    cycle = multigrid.CompiledVCycle(build_hierarchy(A, "ruge_stuben", "forward_backward"))
    assert cycle.fine_bounds.size == multigrid.BLOCKS + 1 and not cycle.symmetric
    _assert_symmetric_positive(cycle, A, seed=4)
    fb = solve_ppe(A, b, tol=1e-10, smoother="forward_backward")
    sym = solve_ppe(A, b, tol=1e-10)
    assert fb.converged and fb.residual <= 1e-9
    assert np.abs(fb.p - sym.p).max() <= 1e-8 * np.abs(sym.p).max()
    assert sym.iterations <= fb.iterations <= 2 * sym.iterations


def test_a_cycle_with_other_smoothers_is_refused():
    import pyamg as amg

    A, _, _, _ = poisson_system(0.05)
    ml = amg.ruge_stuben_solver(A, max_coarse=50, presmoother=("jacobi", {}), postsmoother=("jacobi", {}))
    with pytest.raises(ValueError, match="not one Gauss-Seidel sweep"):
        multigrid.CompiledVCycle(ml)
    mixed = amg.ruge_stuben_solver(A, max_coarse=50, **multigrid.smoothers("forward_backward"))
    mixed.levels[0].postsmoother = ml.levels[0].presmoother
    with pytest.raises(ValueError, match="not one Gauss-Seidel sweep"):
        multigrid.CompiledVCycle(mixed)


def test_result_does_not_depend_on_the_thread_count(system):
    A, b, _ = system
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = solve_ppe(A, b, tol=1e-10)
        numba.set_num_threads(max(threads, 2) if numba.config.NUMBA_NUM_THREADS > 1 else 1)
        two = solve_ppe(A, b, tol=1e-10)
    finally:
        numba.set_num_threads(threads)
    assert one.iterations == two.iterations
    assert np.array_equal(one.p, two.p)


def test_reused_hierarchy_preconditions_the_current_matrix(system):
    """The PPESolver passes each step's matrix to the kept hierarchy: a changed matrix is solved to
    the tolerance, not the set-up's."""
    A, b, _ = system
    policy = solver.PPESolver(tol=1e-9, max_iter=200, preconditioner="ruge_stuben", reuse_steps=5)
    first = policy(A, b)
    A2 = (A * 1.1).tocsr()  # a different matrix of the same layout
    second = policy(A2, b)
    assert policy.setups == 1
    assert first.converged and second.converged
    assert np.linalg.norm(b - A2 @ second.p) <= 1e-8 * np.linalg.norm(b)
    assert np.allclose(second.p, first.p / 1.1, rtol=1e-6, atol=0.0)


def test_tiny_system_is_its_own_coarsest_level():
    A = pyamg.gallery.poisson((5, 5), format="csr")
    b = np.arange(25.0)
    res = solve_ppe(A, b, tol=1e-12)
    assert res.converged
    assert np.allclose(res.p, spla.spsolve(A.tocsc(), b), rtol=1e-10)


def test_gauss_seidel_sweep_is_pyamgs_with_a_row_that_has_no_diagonal():
    """The sweep reads each row's diagonal from the layout split_csr records (no test per entry); a row
    without a diagonal entry is left as it is, as pyamg's gauss_seidel leaves it."""
    from pyamg.relaxation.relaxation import gauss_seidel

    A = pyamg.gallery.poisson((6, 6), format="csr").tolil()
    A[7, 7] = 0.0
    A = A.tocsr()
    A.eliminate_zeros()
    n = A.shape[0]
    rng = np.random.default_rng(5)
    b, x0 = rng.standard_normal((2, n))
    one_block = np.array([0, n], np.int64)
    ptr, marks, ind, val = multigrid.split_csr(A, one_block)
    assert marks[7, 0] == -1 and all(ind[marks[i, 0]] == i for i in range(n) if i != 7)
    ours = x0.copy()
    multigrid._symmetric_gs(ptr, marks, ind, val, ours, np.zeros(n), b, one_block)
    theirs = x0.copy()
    gauss_seidel(A, theirs, b, iterations=1, sweep="symmetric")
    assert ours[7] == x0[7]
    assert np.abs(ours - theirs).max() <= 1e-14 * np.abs(theirs).max()
