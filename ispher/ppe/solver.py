"""Solver policy for the PPE: conjugate gradients preconditioned by a pyamg hierarchy.

Plain linear algebra, no particles: ``solve_ppe(A, b, x0, ...) -> PPEResult``.
The matrix is symmetric positive definite (see :mod:`ispher.ppe.assembly`), so CG
applies; the algebraic multigrid V-cycle (Ruge-Stuben by default, smoothed
aggregation as an option) is a symmetric preconditioner. The residual reported is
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


def _preconditioner(A, kind: str):
    if kind == "none":
        return None
    import pyamg

    if kind == "ruge_stuben":
        ml = pyamg.ruge_stuben_solver(A, max_coarse=50)
    elif kind == "smoothed_aggregation":
        ml = pyamg.smoothed_aggregation_solver(A, symmetry="symmetric", max_coarse=50)
    else:
        raise ValueError(f"unknown preconditioner {kind!r}")
    return ml.aspreconditioner(cycle="V")


def solve_ppe(A: sp.csr_matrix, b: np.ndarray, x0: np.ndarray | None = None, *, tol: float = 1e-8,
              max_iter: int = 500, preconditioner: str = "ruge_stuben") -> PPEResult:
    """Solve ``A p = b`` by preconditioned CG, warm-started from ``x0``."""
    bnorm = float(np.linalg.norm(b))
    if A.shape[0] == 0 or bnorm == 0.0:
        return PPEResult(np.zeros(A.shape[0]), 0, 0.0, True, 0.0, 0.0)
    t0 = time.perf_counter()
    M = _preconditioner(A, preconditioner)
    t1 = time.perf_counter()
    iters = 0

    def count(_):
        nonlocal iters
        iters += 1

    p, info = spla.cg(A, b, x0=x0, rtol=tol, atol=0.0, maxiter=max_iter, M=M, callback=count)
    t2 = time.perf_counter()
    residual = float(np.linalg.norm(b - A @ p)) / bnorm
    converged = bool(info == 0 and np.isfinite(residual) and residual <= 10.0 * tol)
    return PPEResult(p, iters, residual, converged, t1 - t0, t2 - t1)


class PPESolver:
    """Holds the solver settings of a run; one call per time step."""

    def __init__(self, *, tol: float, max_iter: int, preconditioner: str):
        self.tol = tol
        self.max_iter = max_iter
        self.preconditioner = preconditioner

    def __call__(self, A, b, x0=None) -> PPEResult:
        return solve_ppe(A, b, x0, tol=self.tol, max_iter=self.max_iter, preconditioner=self.preconditioner)
