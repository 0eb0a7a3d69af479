"""Solver policy for the PPE: conjugate gradients preconditioned by a pyamg hierarchy.

Plain linear algebra, no particles: ``solve_ppe(A, b, x0, ...) -> PPEResult``.
The matrix is symmetric positive definite (see :mod:`ispher.ppe.assembly`), so CG
applies; the algebraic multigrid V-cycle (Ruge-Stuben by default, smoothed
aggregation as an option) is a symmetric preconditioner. pyamg builds the hierarchy;
the CG and its V-cycle run compiled, on both cores (:mod:`ispher.ppe.multigrid`;
``COMPILED_CYCLE = False`` runs pyamg's cycle under scipy's ``cg`` instead, the same
preconditioner but for the hybrid Gauss-Seidel sweep). The residual reported is
the true relative residual ``|b - A p| / |b|`` recomputed after the solve, never the
recurrence estimate. A solve that misses the tolerance returns ``converged=False``;
the caller decides (the run stops by default).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .multigrid import CompiledVCycle, smoothers

#: run CG and the V-cycle compiled (ispher.ppe.multigrid) rather than pyamg's cycle under scipy's cg
COMPILED_CYCLE = True


class PPENotConverged(RuntimeError):
    """The PPE solve missed its tolerance within the iteration limit."""


@dataclass(frozen=True)
class PPEResult:
    p: np.ndarray
    iterations: int
    residual: float
    converged: bool
    setup_s: float
    solve_s: float


def build_hierarchy(A, kind: str, smoother: str = "symmetric"):
    """A pyamg multigrid hierarchy for ``A`` (None for ``kind == "none"``) whose V-cycle smooths by
    ``smoother`` (the case key ``ppe.smoother``: see :func:`ispher.ppe.multigrid.smoothers`)."""
    if kind == "none":
        return None
    import pyamg

    if kind == "ruge_stuben":
        return pyamg.ruge_stuben_solver(A, max_coarse=50, **smoothers(smoother))
    if kind == "smoothed_aggregation":
        return pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=50, **smoothers(smoother))
    raise ValueError(f"unknown preconditioner {kind!r}")


class Preconditioner:
    """A multigrid hierarchy ready to precondition CG: compiled, or as pyamg's linear operator."""

    def __init__(self, ml):
        self.ml = ml
        self.compiled = CompiledVCycle(ml) if ml is not None and COMPILED_CYCLE else None
        self.operator = ml.aspreconditioner(cycle="V") if ml is not None and self.compiled is None else None


def pcg(A, b, x0, M, tol, max_iter):
    """Preconditioned CG (``M``: a :class:`Preconditioner` or None); returns ``(p, iterations,
    true relative residual, converged)``."""
    bnorm = float(np.linalg.norm(b))
    if M is not None and M.compiled is not None:
        p, iters, ok = M.compiled.solve(A, b, x0, tol, max_iter)
        residual = float(np.linalg.norm(b - A @ p)) / bnorm
        return p, iters, residual, bool(ok and np.isfinite(residual) and residual <= 10.0 * tol)
    iters = 0

    def count(_):
        nonlocal iters
        iters += 1

    p, info = spla.cg(A, b, x0=x0, rtol=tol, atol=0.0, maxiter=max_iter, M=None if M is None else M.operator,
                      callback=count)
    residual = float(np.linalg.norm(b - A @ p)) / bnorm
    converged = bool(info == 0 and np.isfinite(residual) and residual <= 10.0 * tol)
    return p, iters, residual, converged


def solve_ppe(A: sp.csr_matrix, b: np.ndarray, x0: np.ndarray | None = None, *, tol: float = 1e-8,
              max_iter: int = 500, preconditioner: str = "ruge_stuben", smoother: str = "symmetric") -> PPEResult:
    """Solve ``A p = b`` by CG preconditioned with a fresh hierarchy, warm-started from ``x0``."""
    if A.shape[0] == 0 or not np.any(b):
        return PPEResult(np.zeros(A.shape[0]), 0, 0.0, True, 0.0, 0.0)
    t0 = time.perf_counter()
    ml = build_hierarchy(A, preconditioner, smoother)
    M = Preconditioner(ml) if ml is not None else None
    t1 = time.perf_counter()
    p, iters, residual, converged = pcg(A, b, x0, M, tol, max_iter)
    return PPEResult(p, iters, residual, converged, t1 - t0, time.perf_counter() - t1)


class PPESolver:
    """The solver policy of a run: tolerance, preconditioner and the reuse of its hierarchy.

    The multigrid hierarchy (the costly set-up) is rebuilt every ``reuse_steps`` time
    steps; in between, the finest level's matrix is replaced by the current one and the
    coarse levels (interpolation, coarse operators) are kept, so the V-cycle is a
    symmetric preconditioner close to the current matrix's. It is rebuilt early when a
    solve needs more than ``rebuild_ratio`` times the iterations of the solve after the
    last set-up, when the matrix changes size, and, before a failure is reported, when a
    solve with a reused hierarchy misses the tolerance. Re-solves within a step
    (``same_step=True``) always reuse. ``reuse_steps = 1`` is a fresh set-up every step.
    """

    def __init__(self, *, tol: float, max_iter: int, preconditioner: str, reuse_steps: int = 1,
                 rebuild_ratio: float = 2.0, smoother: str = "symmetric"):
        self.tol = tol
        self.max_iter = max_iter
        self.preconditioner = preconditioner
        self.smoother = smoother
        self.reuse_steps = int(reuse_steps)
        self.rebuild_ratio = float(rebuild_ratio)
        self._ml = None
        self._A_setup = None
        self._age = 0
        self._base_iters = 0
        self._last_iters = 0
        self.setups = 0

    def _needs_setup(self, A, same_step):
        if self._ml is None or self._ml.levels[0].A.shape != A.shape:
            return True
        if same_step:
            return False
        return (self._age >= self.reuse_steps
                or self._last_iters > self.rebuild_ratio * max(self._base_iters, 1) + 1)

    def __call__(self, A, b, x0=None, *, same_step: bool = False) -> PPEResult:
        if self.preconditioner == "none" or self.reuse_steps <= 1:
            return solve_ppe(A, b, x0, tol=self.tol, max_iter=self.max_iter, preconditioner=self.preconditioner,
                             smoother=self.smoother)
        if A.shape[0] == 0 or not np.any(b):
            return PPEResult(np.zeros(A.shape[0]), 0, 0.0, True, 0.0, 0.0)
        if not same_step:
            self._age += 1
        t0 = time.perf_counter()
        fresh = self._needs_setup(A, same_step)
        if fresh:
            self._setup(A)
        else:
            self._ml.levels[0].A = A
        t1 = time.perf_counter()
        p, iters, residual, converged = pcg(A, b, x0, self._M, self.tol, self.max_iter)
        t2 = time.perf_counter()
        setup_s, solve_s = t1 - t0, t2 - t1
        if not converged and not fresh:
            self._setup(A)  # a stale hierarchy is never the reason a run stops
            t3 = time.perf_counter()
            p, iters, residual, converged = pcg(A, b, x0, self._M, self.tol, self.max_iter)
            setup_s += t3 - t2
            solve_s += time.perf_counter() - t3
            fresh = True
        if fresh:
            self._base_iters = iters
        self._last_iters = iters
        # pyamg's own cycle (the fallback) reads the finest operator from the hierarchy during the solve only;
        # between solves the hierarchy points at its set-up matrix (kept anyway), not at this step's, which would
        # otherwise stay alive while the next step assembles its own (measured: the peak at D0 = 0.001 m)
        self._ml.levels[0].A = self._A_setup
        return PPEResult(p, iters, residual, converged, setup_s, solve_s)

    def _setup(self, A):
        # the old hierarchy (pyamg's, its compiled copy and its matrix) is let go before the new one is
        # built, so that the set-up never holds two (measured: 2.24 -> 2.01 kB per particle at the peak,
        # D0 = 0.002 m dam break, tools/scaling.py)
        self._ml = self._M = self._A_setup = None
        self._ml = build_hierarchy(A, self.preconditioner, self.smoother)
        self._M = Preconditioner(self._ml)
        self._A_setup = A  # kept for checkpoints: the hierarchy is rebuilt from it on resume
        self._age = 0
        self.setups += 1

    def reuse_state(self) -> dict:
        """Arrays from which :meth:`restore_reuse_state` rebuilds the reused hierarchy exactly as it
        stands (the matrix of its set-up and the counters), so that a resumed run repeats the
        uninterrupted one's preconditioner and iterations."""
        A = self._A_setup if self._ml is not None else sp.csr_matrix((0, 0))
        return {"ppe_setup_indptr": A.indptr, "ppe_setup_indices": A.indices, "ppe_setup_data": A.data,
                "ppe_setup_shape": np.asarray(A.shape), "ppe_counters": np.asarray(
                    [self._age, self._base_iters, self._last_iters])}

    def restore_reuse_state(self, state) -> None:
        shape = tuple(int(n) for n in state["ppe_setup_shape"])
        if shape[0] and self.preconditioner != "none" and self.reuse_steps > 1:
            self._setup(sp.csr_matrix((state["ppe_setup_data"], state["ppe_setup_indices"],
                                       state["ppe_setup_indptr"]), shape=shape))
            self.setups -= 1  # a rebuild of the checkpointed hierarchy, not a new set-up
        self._age, self._base_iters, self._last_iters = (int(n) for n in state["ppe_counters"])
