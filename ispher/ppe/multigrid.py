"""Compiled multigrid-preconditioned conjugate gradients over a pyamg hierarchy.

Plain linear algebra, no particles. pyamg builds the hierarchy (Ruge-Stuben or smoothed
aggregation: interpolation ``P``, restriction ``R``, coarse operators); this module runs
the preconditioned CG and its V-cycle as one compiled loop, which removes what pyamg's
Python cycling and scipy's ``cg`` cost per iteration (measured: a third of a V-cycle on
the D0 = 0.004 m dam break's 5900-unknown PPE: two extra fine-level residuals per
preconditioner call, and one interpreter round trip per level and sweep).

The cycle is pyamg's V-cycle with its default smoother, one symmetric Gauss-Seidel
sweep before and after the coarse-grid correction (or, with ``ppe.smoother:
forward_backward``, a forward sweep before and a backward one after: each sweep paired
with its transpose, so the cycle stays symmetric at half the sweeps), and the
pseudo-inverse on the coarsest level (Briggs, Henson & McCormick 2000, "A Multigrid Tutorial", ch. 3; Saad
2003, "Iterative Methods for Sparse Linear Systems", alg. 9.1 for PCG). One departure
makes the fine levels use both cores: Gauss-Seidel is run in ``BLOCKS`` contiguous row
blocks at once, each block sweeping with its own latest values and the values of the
other blocks from before the sweep ("hybrid" Gauss-Seidel, Baker, Falgout, Kolev & Yang
2011, SIAM J. Sci. Comput. 33, 2864). The forward sweep is followed by the backward
one with the same blocks, so the smoother, and with it the V-cycle, stays symmetric as
CG needs; for a weakly diagonally dominant matrix (the PPE's) the hybrid sweep
converges. The number of blocks is fixed, not the number of threads: results do not
depend on ``NUMBA_NUM_THREADS``. Levels smaller than ``BLOCK_ROWS_MIN`` rows are swept
in one block (plain Gauss-Seidel, as pyamg). Dot products are summed serially in row
order, so runs are bit-for-bit repeatable.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from ..engine.jit import jit, jit_parallel, prange

#: row blocks of the hybrid Gauss-Seidel sweep on the levels with at least BLOCK_ROWS_MIN rows
BLOCKS = 4
BLOCK_ROWS_MIN = 1000
#: levels with fewer rows run their residual and transfers serially (a parallel launch costs more)
PARALLEL_ROWS_MIN = 1000


# The row loops are written out in each kernel: a call to a compiled helper that takes arrays costs a
# reference count on each array per call, which doubled the time of a CSR product of the D0 = 0.004 m PPE
# (measured: 0.17 ms against 0.088 ms on one thread). The large levels loop over both cores, the small ones
# serially (where a parallel launch costs more than it saves).
@jit_parallel
def _spmv(indptr, indices, data, x, y):
    """``y = A x``."""
    for i in prange(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] = s


@jit
def _spmv_serial(indptr, indices, data, x, y):
    for i in range(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] = s


@jit_parallel
def _residual(indptr, indices, data, x, b, r):
    """``r = b - A x``."""
    for i in prange(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        r[i] = b[i] - s


@jit
def _residual_serial(indptr, indices, data, x, b, r):
    for i in range(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        r[i] = b[i] - s


@jit_parallel
def _add_spmv(indptr, indices, data, x, y):
    """``y += A x``."""
    for i in prange(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] += s


@jit
def _add_spmv_serial(indptr, indices, data, x, y):
    for i in range(indptr.size - 1):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            s += data[k] * x[indices[k]]
        y[i] += s


@jit
def _gs_split_rows(indptr, marks, indices, data, x, x_old, b, lo, hi, forward):
    """Gauss-Seidel over the rows ``lo..hi-1`` (forward or backward, as pyamg's ``gauss_seidel``) of a
    block laid out by :func:`split_by_block`: row ``i`` holds its columns inside the block first
    (``indptr[i]..marks[i, 1]``, read from ``x``: the latest values), its diagonal at ``marks[i, 0]``
    among them, and the others after (``marks[i, 1]..indptr[i+1]``, read from ``x_old``: the values
    before the sweep). With one block every column is inside: plain Gauss-Seidel in place. The loops
    run around the diagonal (no test per entry); a row without a non-zero diagonal is left as it is."""
    n = hi - lo
    for m in range(n):
        i = lo + m if forward else hi - 1 - m
        d = marks[i, 0]
        if d < 0 or data[d] == 0.0:
            continue
        s = b[i]
        for k in range(indptr[i], d):
            s -= data[k] * x[indices[k]]
        for k in range(d + 1, marks[i, 1]):
            s -= data[k] * x[indices[k]]
        for k in range(marks[i, 1], indptr[i + 1]):
            s -= data[k] * x_old[indices[k]]
        x[i] = s / data[d]


@jit_parallel
def split_by_block(indptr, indices, data, bounds, out_indices, out_data, marks):
    """Reorder each row's entries so that the columns inside the row's block come first (each group in
    CSR order); ``marks[i, 0]`` is the entry of the diagonal (-1 if none; the matrices here are canonical
    CSR, each entry stored once), ``marks[i, 1]`` where the columns outside start."""
    n_blocks = bounds.size - 1
    for blk in prange(n_blocks):
        lo = bounds[blk]
        hi = bounds[blk + 1]
        for i in range(lo, hi):
            k_in = indptr[i]
            marks[i, 0] = -1
            for k in range(indptr[i], indptr[i + 1]):
                j = indices[k]
                if lo <= j < hi:
                    if j == i:
                        marks[i, 0] = k_in
                    out_indices[k_in] = j
                    out_data[k_in] = data[k]
                    k_in += 1
            marks[i, 1] = k_in
            for k in range(indptr[i], indptr[i + 1]):
                j = indices[k]
                if not lo <= j < hi:
                    out_indices[k_in] = j
                    out_data[k_in] = data[k]
                    k_in += 1


@jit_parallel
def _hybrid_sweep(indptr, marks, indices, data, x, x_old, b, bounds, forward):
    """One Gauss-Seidel sweep in all row blocks at once."""
    x_old[:] = x
    for blk in prange(bounds.size - 1):
        _gs_split_rows(indptr, marks, indices, data, x, x_old, b, bounds[blk], bounds[blk + 1], forward)


@jit
def _gs_sweep(indptr, marks, indices, data, x, x_old, b, bounds, forward):
    """One Gauss-Seidel sweep, forward or backward; hybrid over the blocks if more than one."""
    if bounds.size == 2:  # one block: in place, no snapshot (every column is read from x)
        _gs_split_rows(indptr, marks, indices, data, x, x, b, 0, bounds[1], forward)
    else:
        _hybrid_sweep(indptr, marks, indices, data, x, x_old, b, bounds, forward)


@jit
def _symmetric_gs(indptr, marks, indices, data, x, x_old, b, bounds):
    """pyamg's symmetric sweep (forward, then backward); hybrid over the blocks if more than one."""
    _gs_sweep(indptr, marks, indices, data, x, x_old, b, bounds, True)
    _gs_sweep(indptr, marks, indices, data, x, x_old, b, bounds, False)


@jit
def _smooth(indptr, marks, indices, data, x, x_old, b, bounds, symmetric, before):
    """The V-cycle's smoothing on one level, ``before`` or after its coarse-grid correction: the
    symmetric sweep both times (``symmetric``), or a forward sweep before and a backward one after.
    The second pairs each sweep with its transpose, so the cycle stays symmetric with half the sweeps
    (hypre's default for CG, forward on the way down and backward on the way up; Baker et al. 2011)."""
    if symmetric:
        _symmetric_gs(indptr, marks, indices, data, x, x_old, b, bounds)
    else:
        _gs_sweep(indptr, marks, indices, data, x, x_old, b, bounds, before)


@jit
def _level_operator(lvl, n, a_ptr, a_marks, a_ind, a_val, c_ptr, c_marks, c_ind, c_val, lv_ptr, lv_nz):
    """Level ``lvl``'s operator: the current matrix on level 0, the hierarchy's below."""
    if lvl == 0:
        return a_ptr, a_marks, a_ind, a_val
    p0 = lv_ptr[lvl - 1]
    z0 = lv_nz[lvl - 1]
    return c_ptr[p0:p0 + n + 1], c_marks[p0 - (lvl - 1):p0 - (lvl - 1) + n], c_ind[z0:], c_val[z0:]


@jit
def _vcycle(a_ptr, a_marks, a_ind, a_val,  # level 0: the current step's matrix, split by block
            lv_n, lv_vec, lv_bnd, bounds,  # per level: rows, offset in the work vectors, offset in bounds
            c_ptr, c_marks, c_ind, c_val, lv_ptr, lv_nz,  # coarse operators A_1..A_{L-1}, concatenated, split
            p_ptr, p_ind, p_val, lv_p_ptr, lv_p_nz,  # interpolations P_0..P_{L-2}
            r_ptr, r_ind, r_val, lv_r_ptr, lv_r_nz,  # restrictions R_0..R_{L-2}
            pinv, b0, x0, xs, bs, rs, olds, symmetric):
    """``x0 = M b0``: one V-cycle from a zero initial guess (pyamg's ``aspreconditioner``); ``symmetric``:
    see :func:`_smooth`."""
    n_lv = lv_n.size
    if n_lv == 1:  # the matrix is its own coarsest level
        for i in range(b0.size):
            s = 0.0
            for j in range(b0.size):
                s += pinv[i, j] * b0[j]
            x0[i] = s
        return
    # level l's vectors are xs[lv_vec[l]:lv_vec[l] + lv_n[l]] (likewise bs, rs, olds); level 0's x, b are x0, b0
    for lvl in range(n_lv - 1):
        n = lv_n[lvl]
        v0 = lv_vec[lvl]
        ap, am, ai, av = _level_operator(lvl, n, a_ptr, a_marks, a_ind, a_val, c_ptr, c_marks, c_ind, c_val,
                                         lv_ptr, lv_nz)
        x = x0 if lvl == 0 else xs[v0:v0 + n]
        b = b0 if lvl == 0 else bs[v0:v0 + n]
        x[:] = 0.0
        r = rs[v0:v0 + n]
        _smooth(ap, am, ai, av, x, olds[v0:v0 + n], b, bounds[lv_bnd[lvl]:lv_bnd[lvl + 1]], symmetric, True)
        nc = lv_n[lvl + 1]
        c0 = lv_vec[lvl + 1]
        q0 = lv_r_ptr[lvl]
        if n >= PARALLEL_ROWS_MIN:
            _residual(ap, ai, av, x, b, r)
            _spmv(r_ptr[q0:q0 + nc + 1], r_ind[lv_r_nz[lvl]:], r_val[lv_r_nz[lvl]:], r, bs[c0:c0 + nc])
        else:
            _residual_serial(ap, ai, av, x, b, r)
            _spmv_serial(r_ptr[q0:q0 + nc + 1], r_ind[lv_r_nz[lvl]:], r_val[lv_r_nz[lvl]:], r, bs[c0:c0 + nc])
    # coarsest level: the pseudo-inverse
    nc = lv_n[n_lv - 1]
    c0 = lv_vec[n_lv - 1]
    for i in range(nc):
        s = 0.0
        for j in range(nc):
            s += pinv[i, j] * bs[c0 + j]
        xs[c0 + i] = s
    for lvl in range(n_lv - 2, -1, -1):
        n = lv_n[lvl]
        v0 = lv_vec[lvl]
        nc = lv_n[lvl + 1]
        c0 = lv_vec[lvl + 1]
        ap, am, ai, av = _level_operator(lvl, n, a_ptr, a_marks, a_ind, a_val, c_ptr, c_marks, c_ind, c_val,
                                         lv_ptr, lv_nz)
        x = x0 if lvl == 0 else xs[v0:v0 + n]
        b = b0 if lvl == 0 else bs[v0:v0 + n]
        q0 = lv_p_ptr[lvl]
        if n >= PARALLEL_ROWS_MIN:
            _add_spmv(p_ptr[q0:q0 + n + 1], p_ind[lv_p_nz[lvl]:], p_val[lv_p_nz[lvl]:], xs[c0:c0 + nc], x)
        else:
            _add_spmv_serial(p_ptr[q0:q0 + n + 1], p_ind[lv_p_nz[lvl]:], p_val[lv_p_nz[lvl]:], xs[c0:c0 + nc], x)
        _smooth(ap, am, ai, av, x, olds[v0:v0 + n], b, bounds[lv_bnd[lvl]:lv_bnd[lvl + 1]], symmetric, False)


@jit
def _dot(a, b):
    s = 0.0
    for i in range(a.size):
        s += a[i] * b[i]
    return s


@jit
def _pcg(a_ptr, a_marks, a_ind, a_val, b, x, tol, max_iter,
         lv_n, lv_vec, lv_bnd, bounds, c_ptr, c_marks, c_ind, c_val, lv_ptr, lv_nz,
         p_ptr, p_ind, p_val, lv_p_ptr, lv_p_nz, r_ptr, r_ind, r_val, lv_r_ptr, lv_r_nz, pinv, symmetric):
    """Preconditioned CG on ``A x = b`` from ``x`` (overwritten); stops when the recurrence residual
    ``|r| <= tol |b|`` (as scipy's ``cg`` with ``rtol``). Returns ``(iterations, converged)``."""
    n = b.size
    work = lv_vec[-1] + lv_n[-1]
    xs = np.zeros(work)
    bs = np.zeros(work)
    rs = np.zeros(work)
    olds = np.zeros(work)
    r = np.empty(n)
    z = np.empty(n)
    q = np.empty(n)
    _residual(a_ptr, a_ind, a_val, x, b, r)
    target = tol * np.sqrt(_dot(b, b))
    if np.sqrt(_dot(r, r)) <= target:
        return 0, True
    _vcycle(a_ptr, a_marks, a_ind, a_val, lv_n, lv_vec, lv_bnd, bounds, c_ptr, c_marks, c_ind, c_val, lv_ptr, lv_nz,
            p_ptr, p_ind, p_val, lv_p_ptr, lv_p_nz, r_ptr, r_ind, r_val, lv_r_ptr, lv_r_nz, pinv, r, z, xs, bs,
            rs, olds, symmetric)
    d = z.copy()
    rz = _dot(r, z)
    for it in range(1, max_iter + 1):
        _spmv(a_ptr, a_ind, a_val, d, q)
        step = rz / _dot(d, q)
        for i in range(n):
            x[i] += step * d[i]
            r[i] -= step * q[i]
        if np.sqrt(_dot(r, r)) <= target:
            return it, True
        _vcycle(a_ptr, a_marks, a_ind, a_val, lv_n, lv_vec, lv_bnd, bounds, c_ptr, c_marks, c_ind, c_val, lv_ptr,
                lv_nz, p_ptr, p_ind, p_val, lv_p_ptr, lv_p_nz, r_ptr, r_ind, r_val, lv_r_ptr, lv_r_nz, pinv, r,
                z, xs, bs, rs, olds, symmetric)
        rz_new = _dot(r, z)
        beta = rz_new / rz
        rz = rz_new
        for i in range(n):
            d[i] = z[i] + beta * d[i]
    return max_iter, False


def row_blocks(n: int) -> np.ndarray:
    """Bounds of the Gauss-Seidel row blocks of a level with ``n`` rows."""
    k = BLOCKS if n >= BLOCK_ROWS_MIN else 1
    return np.linspace(0, n, k + 1).round().astype(np.int64)


def _csr(m):
    m = m.tocsr()
    # unsigned column indices: numba then skips its negative-index wraparound test on every x[j]
    # (measured: a CSR product 2.3x faster); scipy's int32 indices are viewed, not copied
    ind = m.indices.view(np.uint32) if m.indices.dtype == np.int32 else m.indices.astype(np.uint32)
    return m.indptr.astype(np.int64), ind, m.data.astype(np.float64, copy=False)


def split_csr(m, bounds):
    """``m``'s CSR arrays laid out for the Gauss-Seidel sweep by :func:`split_by_block`: (indptr, marks,
    indices, data). With one block the entries keep their order."""
    ptr, ind, val = _csr(m)
    marks = np.empty((m.shape[0], 2), np.int32)
    ind2 = np.empty_like(ind)
    val2 = np.empty_like(val)
    split_by_block(ptr, ind, val, bounds, ind2, val2, marks)
    return ptr, marks, ind2, val2


def _concat(parts):
    """Per-level CSR arrays ``(indptr, [marks,] indices, data)`` concatenated, with each level's start in
    indptr and in the entries (``parts`` not empty)."""
    ptr0 = np.cumsum([0] + [p[0].size for p in parts[:-1]]).astype(np.int64)
    nz0 = np.cumsum([0] + [p[-1].size for p in parts[:-1]]).astype(np.int64)
    arrays = tuple(np.concatenate([p[k] for p in parts]) for k in range(len(parts[0])))
    return arrays + (ptr0, nz0)


class CompiledVCycle:
    """A pyamg hierarchy in the flat arrays the compiled PCG reads (set up once per hierarchy; the
    finest operator is passed at each solve, so a reused hierarchy preconditions the current matrix)."""

    def __init__(self, ml):
        levels = ml.levels
        sweeps = {_sweep_of(lv) for lv in levels[:-1]}
        if len(sweeps) > 1 or not sweeps <= {SYMMETRIC, FORWARD_BACKWARD}:
            raise ValueError(f"compiled V-cycle: the pyamg smoothers {sorted(map(str, sweeps))} are not one "
                             "Gauss-Seidel sweep each, symmetric before and after, or forward before and "
                             "backward after")
        #: the smoothing of ``_smooth``: the symmetric sweep before and after (pyamg's default), or not
        self.symmetric = sweeps != {FORWARD_BACKWARD}
        n = np.array([lv.A.shape[0] for lv in levels], np.int64)
        self.lv_n = n
        self.lv_vec = np.concatenate([[0], np.cumsum(n[:-1])]).astype(np.int64)
        blocks = [row_blocks(int(k)) for k in n[:-1]]
        self.fine_bounds = blocks[0] if blocks else np.array([0, n[0]], np.int64)
        self.bounds = np.concatenate(blocks or [np.zeros(1, np.int64)]).astype(np.int64)
        self.lv_bnd = np.concatenate([[0], np.cumsum([b.size for b in blocks])]).astype(np.int64)
        coarse = [split_csr(lv.A, blk) for lv, blk in zip(levels[1:-1], blocks[1:])]
        if coarse:
            ptr, marks, ind, val, ptr0, nz0 = _concat(coarse)
        else:
            ptr, marks, ind = np.zeros(1, np.int64), np.zeros((0, 2), np.int32), np.zeros(0, np.uint32)
            val = np.zeros(0)
            ptr0 = nz0 = np.zeros(1, np.int64)
        self.coarse_a = (ptr, marks, ind, val, ptr0, nz0)
        self.interp = _concat([_csr(lv.P) for lv in levels[:-1]]) if len(levels) > 1 else _empty()
        self.restrict = _concat([_csr(lv.R) for lv in levels[:-1]]) if len(levels) > 1 else _empty()
        self.pinv = np.ascontiguousarray(scipy.linalg.pinv(levels[-1].A.toarray()))

    def apply(self, A, r):
        """``M r``: one V-cycle with the finest operator ``A`` (the preconditioner CG applies)."""
        work = int(self.lv_vec[-1] + self.lv_n[-1])
        z = np.zeros(r.size)
        _vcycle(*split_csr(A, self.fine_bounds), self.lv_n, self.lv_vec, self.lv_bnd, self.bounds, *self.coarse_a,
                *self.interp, *self.restrict, self.pinv, np.ascontiguousarray(r, dtype=np.float64), z,
                np.zeros(work), np.zeros(work), np.zeros(work), np.zeros(work), self.symmetric)
        return z

    def solve(self, A, b, x0, tol, max_iter):
        """CG on the CSR matrix ``A`` (same size as the hierarchy's finest level) from ``x0``:
        returns ``(x, iterations, converged)`` (converged: the recurrence residual met ``tol``)."""
        x = np.zeros(b.size) if x0 is None else np.array(x0, dtype=np.float64)
        fine = split_csr(A, self.fine_bounds)
        it, ok = _pcg(*fine, np.ascontiguousarray(b, dtype=np.float64), x, float(tol), int(max_iter),
                  self.lv_n, self.lv_vec, self.lv_bnd, self.bounds, *self.coarse_a, *self.interp, *self.restrict,
                  self.pinv, self.symmetric)
        return x, int(it), bool(ok)


#: the two smoothings the compiled cycle runs, as (pre-smoothing sweep, post-smoothing sweep) of pyamg's
#: ``gauss_seidel``: pyamg's default, and the one :func:`smoothers` gives for ``ppe.smoother: forward_backward``
SYMMETRIC = ("symmetric", "symmetric")
FORWARD_BACKWARD = ("forward", "backward")


def smoothers(smoother: str) -> dict:
    """pyamg's ``presmoother`` / ``postsmoother`` arguments for the case key ``ppe.smoother``."""
    pre, post = {"symmetric": SYMMETRIC, "forward_backward": FORWARD_BACKWARD}[smoother]
    return {"presmoother": ("gauss_seidel", {"sweep": pre}), "postsmoother": ("gauss_seidel", {"sweep": post})}


def _sweep_of(level):
    """``(pre, post)`` sweep of a pyamg level's smoothers, or a description of what else they are."""
    found = []
    for smoother in (getattr(level, "presmoother", None), getattr(level, "postsmoother", None)):
        func = getattr(smoother, "func", None)
        if func is None or func.__name__ != "gauss_seidel" or smoother.keywords.get("iterations", 1) != 1:
            return f"{smoother!r}"
        found.append(smoother.keywords.get("sweep", "forward"))
    return tuple(found)


def _empty():
    return np.zeros(1, np.int64), np.zeros(0, np.uint32), np.zeros(0), np.zeros(1, np.int64), np.zeros(1, np.int64)
