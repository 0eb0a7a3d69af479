"""Cell-linked-list neighbour search (cells of the cut-off size, particles binned by counting sort).

The result is a *full* list in CSR form: for every centre ``a`` the neighbours
``indices[offsets[a]:offsets[a+1]]`` (self excluded) within ``cutoff``. Full lists
let every particle loop be a race-free gather, so they parallelise with ``prange``.
Only the first ``n_centre`` particles get a list (fluid and wall particles; the
dummy particles behind the walls are neighbours but never centres).

A list built with ``cutoff = 2h + skin`` stays valid while no particle has moved
more than ``skin / 2`` since the build (Verlet list), which lets one list serve the
start-of-step, predicted and corrected positions of a step.
"""
import numpy as np

from .jit import jit, jit_parallel, prange


@jit
def bin_particles(x, lo0, lo1, cell, nx, ny):
    """Counting sort of particles into square cells.

    Returns ``(cell_of, cell_start, sorted_idx)``: particle ``i`` lies in cell
    ``cell_of[i]``; the particles of cell ``c`` are ``sorted_idx[cell_start[c]:cell_start[c+1]]``.
    """
    n = x.shape[0]
    cell_of = np.empty(n, np.int64)
    counts = np.zeros(nx * ny + 1, np.int64)
    for i in range(n):
        cx = int((x[i, 0] - lo0) / cell)
        cy = int((x[i, 1] - lo1) / cell)
        cx = min(max(cx, 0), nx - 1)
        cy = min(max(cy, 0), ny - 1)
        c = cy * nx + cx
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(nx * ny):
        counts[c + 1] += counts[c]
    cell_start = counts.copy()
    fill = counts[:-1].copy()
    sorted_idx = np.empty(n, np.int64)
    for i in range(n):
        c = cell_of[i]
        sorted_idx[fill[c]] = i
        fill[c] += 1
    return cell_of, cell_start, sorted_idx


@jit_parallel
def _gather(x, n_centre, cutoff2, cell_of, cell_start, sorted_idx, nx, ny, cap):
    """One search pass: the neighbours of each centre (cells row by row, particles in cell order) into
    row ``a`` of a ``(n_centre, cap)`` buffer, and their number (counted on past ``cap``: then the buffer
    is incomplete)."""
    buf = np.empty((n_centre, cap), np.int32)
    counts = np.zeros(n_centre, np.int64)
    for a in prange(n_centre):
        c = cell_of[a]
        cx = c % nx
        cy = c // nx
        k = 0
        for jy in range(max(cy - 1, 0), min(cy + 2, ny)):
            for jx in range(max(cx - 1, 0), min(cx + 2, nx)):
                cc = jy * nx + jx
                for s in range(cell_start[cc], cell_start[cc + 1]):
                    b = sorted_idx[s]
                    if b == a:
                        continue
                    dx = x[a, 0] - x[b, 0]
                    dy = x[a, 1] - x[b, 1]
                    if dx * dx + dy * dy < cutoff2:
                        if k < cap:
                            buf[a, k] = b
                        k += 1
        counts[a] = k
    return buf, counts


@jit_parallel
def _compact(buf, offsets):
    n_centre = offsets.size - 1
    indices = np.empty(offsets[n_centre], np.uint32)
    for a in prange(n_centre):
        k0 = offsets[a]
        for m in range(offsets[a + 1] - k0):
            indices[k0 + m] = buf[a, m]
    return indices


@jit
def _bounds(x):
    lo0 = lo1 = np.inf
    hi0 = hi1 = -np.inf
    for i in range(x.shape[0]):
        lo0 = min(lo0, x[i, 0])
        hi0 = max(hi0, x[i, 0])
        lo1 = min(lo1, x[i, 1])
        hi1 = max(hi1, x[i, 1])
    return lo0, lo1, hi0, hi1


def grid_for(x, cutoff):
    """Cell grid covering the particles: ``(lo0, lo1, nx, ny)``."""
    lo0, lo1, hi0, hi1 = _bounds(x)
    lo0, lo1, hi0, hi1 = lo0 - 1e-9, lo1 - 1e-9, hi0 + 1e-9, hi1 + 1e-9
    nx = max(int(np.ceil((hi0 - lo0) / cutoff)), 1)
    ny = max(int(np.ceil((hi1 - lo1) / cutoff)), 1)
    return float(lo0), float(lo1), nx, ny


#: neighbours per centre that the one-pass search holds (a square lattice has 22 within 2h + skin at
#: h = 1.3 D0; the Hu & Kashiwagi dam break at D0 = 0.01 and 0.004 m never has more than 30, impact
#: included); a centre with more makes the build search a second time with room for the most crowded.
#: The buffer is 4 bytes per slot and centre, part of the run's memory peak.
GATHER_CAPACITY = 40


def build_neighbour_list(x, n_centre, cutoff):
    """Full CSR neighbour list ``(offsets, indices)`` of the first ``n_centre`` particles.

    ``x`` is ``(N, 2)``; neighbours are all particles (any kind) with ``|r_ab| < cutoff``.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    lo0, lo1, nx, ny = grid_for(x, cutoff)
    cell_of, cell_start, sorted_idx = bin_particles(x, lo0, lo1, cutoff, nx, ny)
    buf, counts = _gather(x, n_centre, cutoff * cutoff, cell_of, cell_start, sorted_idx, nx, ny, GATHER_CAPACITY)
    offsets = np.zeros(n_centre + 1, np.int64)
    np.cumsum(counts, out=offsets[1:])
    if n_centre and counts.max() > GATHER_CAPACITY:  # a crowded centre: search again with room for it
        buf, _ = _gather(x, n_centre, cutoff * cutoff, cell_of, cell_start, sorted_idx, nx, ny, int(counts.max()))
    return offsets, _compact(buf, offsets)


@jit
def largest_displacement(x, x_ref):
    """The largest distance between a particle's position in ``x`` and in ``x_ref`` (0 for none): the
    Verlet test of a list built at ``x_ref`` (valid while it is under half the skin). One pass, no
    temporaries (the numpy form took 0.11 ms per call on the D0 = 0.004 m dam break, four calls a step)."""
    d2 = 0.0
    for i in range(x.shape[0]):
        dx = x[i, 0] - x_ref[i, 0]
        dy = x[i, 1] - x_ref[i, 1]
        v = dx * dx + dy * dy
        if v > d2:
            d2 = v
        elif v != v:  # not finite: as numpy's max, so that the list is rebuilt (and the guards see it)
            return np.nan
    return np.sqrt(d2)


def cell_order(x, cutoff):
    """Permutation that sorts the particles of ``x`` by cell (row-major), for memory locality."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    lo0, lo1, nx, ny = grid_for(x, cutoff)
    _, _, sorted_idx = bin_particles(x, lo0, lo1, cutoff, nx, ny)
    return sorted_idx
