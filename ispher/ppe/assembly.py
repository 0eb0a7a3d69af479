"""Shao & Lo (2003) PPE Laplacian assembled directly into CSR (thesis eq. 2.36).

``div(grad P / rho)_a = sum_b m_b 8/(rho_a + rho_b)^2 P_ab (r_ab . grad_a W_ab)/(|r_ab|^2 + eta^2)``.
With rho0 on the left (as the thesis does) and ``V = m / rho0`` this is
``L_a(P) = (2/rho0) sum_b V_b F_ab (P_a - P_b)``, ``F_ab = r dW/dr / (r^2 + eta^2) < 0``.
Row ``a`` is multiplied by its volume ``V_a``; the coefficient
``k_ab = -2 V_a V_b F_ab / rho0 >= 0`` is then symmetric in a, b whatever the
particle masses (so a reduced wall spacing keeps the matrix symmetric), and

    M P = -V * source,   M_aa = sum_b k_ab,   M_ab = -k_ab  (b unknown)

where ``b`` runs over fluid and wall particles (the unknowns and the Dirichlet
free-surface particles, P = 0); dummy particles are not in the Laplacian (their
pressure follows the wall particle's, used only in the gradient), nor are boundary
particles flagged in ``skip`` (dry walls above a free surface: air).

``extra_diag[a] >= 0`` adds to row ``a``'s diagonal the free-surface ghosts: the kernel
support missing beyond a free surface is filled with ghost particles whose pressure
extrapolates linearly to P = 0 on the surface, ``P_g = P_a (1 - s_g / d_a)``; their
contribution ``sum_g k_ag (P_a - P_g) = P_a sum_g k_ag s_g / d_a`` is diagonal (see
:meth:`ispher.step.ISPHStep._surface_model`). A positive diagonal keeps M symmetric and
an M-matrix and anchors the row like a Dirichlet neighbour.

``coef[a] > 0`` (per centre; empty: all 1) is a variable coefficient of the operator,
``div(c grad P / rho0)``: each pair coefficient is scaled by the harmonic mean
``2 c_a c_b / (c_a + c_b)`` (Cleary & Monaghan 1999, heat conduction across a material
jump), which keeps M symmetric. The porous step uses it (``ispher.porous.media``).

M is symmetric and positive definite on every connected component that touches a
Dirichlet particle or a ghost; components that do not (a closed box) are pinned by
:func:`pin_rows` on the representatives :func:`unanchored_rows` returns.
"""
import numpy as np

from ..engine.jit import jit, jit_parallel, prange
from ..engine.kernel import dwdr_cubic


# The pair loops call the scalar forms below (no array arguments): a compiled helper that takes arrays
# pays a reference count on each array per call, which is a cost per pair (measured in the CSR
# products of ispher.ppe.multigrid, where it doubled the time).
@jit
def shao_lo_coefficient(dx, dy, va, vb, h, norm, eta2, rho0):
    """``k_ab = -2 V_a V_b F_ab / rho0 >= 0`` of the volume-weighted Shao-Lo Laplacian for ``r_ab = (dx, dy)``
    and the volumes ``va``, ``vb`` (0 outside 2h and for ``r_ab = 0``)."""
    r2 = dx * dx + dy * dy
    if r2 >= 4.0 * h * h or r2 <= 0.0:
        return 0.0
    r = np.sqrt(r2)
    return -2.0 * va * vb * (r * dwdr_cubic(r, h, norm)) / (r2 + eta2) / rho0


@jit
def pair_coefficient(x, volume, a, b, h, norm, eta2, rho0):
    """:func:`shao_lo_coefficient` of the particles ``a``, ``b``."""
    return shao_lo_coefficient(x[a, 0] - x[b, 0], x[a, 1] - x[b, 1], volume[a], volume[b], h, norm, eta2, rho0)


@jit
def harmonic_scaled(kab, ca, cb):
    """``k_ab`` times the harmonic mean of the coefficients ``ca``, ``cb`` of its two particles."""
    return kab * 2.0 * ca * cb / (ca + cb)


@jit_parallel
def _row_counts(x, n_centre, offsets, indices, row_of, support2, skip, full):
    n_rows = n_centre
    if not full:
        n_rows = 0
        for a in range(n_centre):
            if row_of[a] >= 0:
                n_rows += 1
    counts = np.ones(n_rows, np.int64)
    for a in prange(n_centre):
        ra = row_of[a]
        if ra < 0:
            continue
        k = 1
        for j in range(offsets[a], offsets[a + 1]):
            b = indices[j]
            if b >= n_centre or row_of[b] < 0 or skip[b]:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r2 = dx * dx + dy * dy
            if 0.0 < r2 < support2:  # the pairs shao_lo_coefficient keeps
                k += 1
        counts[ra] = k
    return counts


@jit_parallel
def _fill_rows(x, volume, n_centre, offsets, indices, row_of, h, norm, eta2, rho0, indptr, extra_diag, skip, full,
               coef, field):
    nnz = indptr[indptr.shape[0] - 1]
    cols = np.empty(nnz, np.int32)
    vals = np.empty(nnz)
    anchor = np.zeros(indptr.shape[0] - 1)
    with_field = field.shape[0] > 0
    with_coef = coef.shape[0] > 0  # empty: no porous coefficient
    lap = np.zeros(n_centre if with_field else 0)
    for a in prange(n_centre):
        ra = row_of[a]
        if ra < 0:
            if full:  # an identity row keeps the layout fixed (P = 0, right-hand side 0)
                cols[indptr[a]] = a
                vals[indptr[a]] = 1.0
                anchor[a] = 1.0
            continue
        start = indptr[ra]
        k = start + 1
        diag = 0.0
        dirichlet = 0.0
        acc = 0.0
        for j in range(offsets[a], offsets[a + 1]):
            b = indices[j]
            if b >= n_centre or skip[b]:
                continue
            kab = shao_lo_coefficient(x[a, 0] - x[b, 0], x[a, 1] - x[b, 1], volume[a], volume[b], h, norm, eta2,
                                      rho0)
            if kab == 0.0:
                continue
            if with_coef:
                kab = harmonic_scaled(kab, coef[a], coef[b])
            if with_field:
                acc += kab * (field[a] - field[b])
            diag += kab
            rb = row_of[b]
            if rb >= 0:
                cols[k] = rb
                vals[k] = -kab
                k += 1
            else:
                dirichlet += kab
        if extra_diag[a] > 0.0:
            # free-surface ghosts (pressure extrapolated linearly to P = 0 on the surface)
            diag += extra_diag[a]
            dirichlet += extra_diag[a]
        cols[start] = ra
        vals[start] = diag
        anchor[ra] = dirichlet
        if with_field:
            lap[a] = acc
        # insertion sort of the row by column (canonical CSR for pyamg)
        for i in range(start + 1, k):
            c = cols[i]
            v = vals[i]
            m = i - 1
            while m >= start and cols[m] > c:
                cols[m + 1] = cols[m]
                vals[m + 1] = vals[m]
                m -= 1
            cols[m + 1] = c
            vals[m + 1] = v
    return cols, vals, anchor, lap


def assemble_ppe_matrix(*, x, volume, n_centre, offsets, indices, row_of, h, norm, eta2, rho0, extra_diag=None,
                        skip=None, full=False, coef=None, laplacian_of=None):
    """CSR arrays ``(indptr, cols, vals)`` of M and the Dirichlet weight of each row.

    ``row_of[a]`` is the unknown index of centre ``a`` (rows numbered in centre
    order), or -1 for a Dirichlet (free-surface) particle. ``extra_diag`` (per centre,
    default 0): free-surface ghost weight added to the diagonal; ``skip`` (per particle,
    default none): neighbours left out of the Laplacian; ``coef`` (per centre, default
    none): the variable coefficient (see the module docstring).

    ``full=True``: one row per centre whatever its role (``row_of[a]`` must then be ``a``
    or -1); the rows of Dirichlet and skipped centres are identity rows (with a zero
    right-hand side their solution is P = 0, and they decouple from the rest because no
    other row has them as a column). The matrix keeps its size and layout from step to
    step, so a multigrid hierarchy built for one step preconditions the next ones.

    ``laplacian_of`` (a field on every centre, default none): also return, as a fifth item,
    :func:`pair_laplacian` of it on the rows that are unknowns (0 on the others), computed in the
    same pass from the same pair coefficients (equal to ``pair_laplacian`` there bit for bit).
    """
    if skip is None:
        skip = np.zeros(x.shape[0], np.bool_)
    if extra_diag is None:
        extra_diag = np.zeros(n_centre)
    counts = _row_counts(x, n_centre, offsets, indices, row_of, 4.0 * h * h, skip, full)
    indptr = np.zeros(counts.shape[0] + 1, np.int64)
    np.cumsum(counts, out=indptr[1:])
    field = np.zeros(0) if laplacian_of is None else np.ascontiguousarray(laplacian_of, dtype=np.float64)
    cols, vals, anchor, lap = _fill_rows(x, volume, n_centre, offsets, indices, row_of, h, norm, eta2, rho0, indptr,
                                         np.ascontiguousarray(extra_diag, dtype=np.float64), skip, full,
                                         _coef(coef), field)
    if laplacian_of is None:
        return indptr, cols, vals, anchor
    return indptr, cols, vals, anchor, lap


def _coef(coef):
    return np.zeros(0) if coef is None else np.ascontiguousarray(coef, dtype=np.float64)


def pair_laplacian(x, f, volume, skip, n_centre, offsets, indices, h, norm, eta2, rho0, coef=None):
    """``sum_b k_ab (f_a - f_b)`` over the pairs M is built from (see :func:`_pair_laplacian`)."""
    return _pair_laplacian(x, f, volume, skip, n_centre, offsets, indices, h, norm, eta2, rho0, _coef(coef))


@jit_parallel
def _pair_laplacian(x, f, volume, skip, n_centre, offsets, indices, h, norm, eta2, rho0, coef):
    """``sum_b k_ab (f_a - f_b)`` over the pairs M is built from (centres, no dummies, none skipped).

    The row sums of M applied to a field given on every centre, without Dirichlet or
    ghost terms (used for the hydrostatic balance of the PPE source); ``coef`` as in M.
    """
    out = np.zeros(n_centre)
    with_coef = coef.shape[0] > 0
    for a in prange(n_centre):
        if skip[a]:
            continue
        acc = 0.0
        for j in range(offsets[a], offsets[a + 1]):
            b = indices[j]
            if b >= n_centre or skip[b]:
                continue
            kab = shao_lo_coefficient(x[a, 0] - x[b, 0], x[a, 1] - x[b, 1], volume[a], volume[b], h, norm, eta2,
                                      rho0)
            if with_coef:
                kab = harmonic_scaled(kab, coef[a], coef[b])
            acc += kab * (f[a] - f[b])
        out[a] = acc
    return out


@jit
def _flood(indptr, cols, seen, queue, tail):
    """Breadth-first search of the matrix graph from the ``queue[:tail]`` rows, marking ``seen``."""
    head = 0
    while head < tail:
        i = queue[head]
        head += 1
        for k in range(indptr[i], indptr[i + 1]):
            j = cols[k]
            if not seen[j]:
                seen[j] = True
                queue[tail] = j
                tail += 1


@jit
def unanchored_rows(indptr, cols, anchor):
    """Rows not connected (through the matrix graph) to any row with a Dirichlet neighbour.

    Returns one representative row per such connected component (breadth-first search).
    """
    n = indptr.shape[0] - 1
    seen = np.zeros(n, np.bool_)
    queue = np.empty(n, np.int64)
    tail = 0
    for i in range(n):
        if anchor[i] > 0.0:
            seen[i] = True
            queue[tail] = i
            tail += 1
    _flood(indptr, cols, seen, queue, tail)
    reps = []
    for s in range(n):
        if seen[s]:
            continue
        reps.append(s)
        seen[s] = True
        queue[0] = s
        _flood(indptr, cols, seen, queue, 1)
    out = np.empty(len(reps), np.int64)
    for i in range(len(reps)):
        out[i] = reps[i]
    return out


@jit
def pin_rows(indptr, cols, vals, rhs, pinned):
    """Fix P = 0 at the ``pinned`` rows, keeping the matrix symmetric.

    The row becomes the identity row, the matching column entries are zeroed
    (harmless as the pinned value is 0), and the right-hand side is zeroed there.
    This removes the constant null space of a component with no free surface
    deterministically (pressure measured from that particle).
    """
    n = indptr.shape[0] - 1
    is_pinned = np.zeros(n, np.bool_)
    for r in pinned:
        is_pinned[r] = True
    for i in range(n):
        for k in range(indptr[i], indptr[i + 1]):
            j = cols[k]
            if is_pinned[i]:
                vals[k] = 1.0 if j == i else 0.0
            elif is_pinned[j]:
                vals[k] = 0.0
    for r in pinned:
        rhs[r] = 0.0
