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
def _count(x, n_centre, cutoff2, cell_of, cell_start, sorted_idx, nx, ny):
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
                        k += 1
        counts[a] = k
    return counts


@jit_parallel
def _fill(x, n_centre, cutoff2, cell_of, cell_start, sorted_idx, nx, ny, offsets):
    indices = np.empty(offsets[n_centre], np.int64)
    for a in prange(n_centre):
        c = cell_of[a]
        cx = c % nx
        cy = c // nx
        k = offsets[a]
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
                        indices[k] = b
                        k += 1
    return indices


def grid_for(x, cutoff):
    """Cell grid covering the particles: ``(lo0, lo1, nx, ny)``."""
    lo = x.min(axis=0) - 1e-9
    hi = x.max(axis=0) + 1e-9
    nx = max(int(np.ceil((hi[0] - lo[0]) / cutoff)), 1)
    ny = max(int(np.ceil((hi[1] - lo[1]) / cutoff)), 1)
    return float(lo[0]), float(lo[1]), nx, ny


def build_neighbour_list(x, n_centre, cutoff):
    """Full CSR neighbour list ``(offsets, indices)`` of the first ``n_centre`` particles.

    ``x`` is ``(N, 2)``; neighbours are all particles (any kind) with ``|r_ab| < cutoff``.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    lo0, lo1, nx, ny = grid_for(x, cutoff)
    cell_of, cell_start, sorted_idx = bin_particles(x, lo0, lo1, cutoff, nx, ny)
    counts = _count(x, n_centre, cutoff * cutoff, cell_of, cell_start, sorted_idx, nx, ny)
    offsets = np.zeros(n_centre + 1, np.int64)
    np.cumsum(counts, out=offsets[1:])
    indices = _fill(x, n_centre, cutoff * cutoff, cell_of, cell_start, sorted_idx, nx, ny, offsets)
    return offsets, indices


def cell_order(x, cutoff):
    """Permutation that sorts the particles of ``x`` by cell (row-major), for memory locality."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    lo0, lo1, nx, ny = grid_for(x, cutoff)
    _, _, sorted_idx = bin_particles(x, lo0, lo1, cutoff, nx, ny)
    return sorted_idx
