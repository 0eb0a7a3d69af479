"""Wall particles on polylines and dummy particles behind them (thesis 3.6.1, Shao & Lo 2003).

Convention: the fluid lies to the *left* of a polyline's direction of travel, so
the wall normal (into the fluid) is the left normal ``(-t_y, t_x)``. One layer of
wall particles sits on the line at spacing ``D_w`` (``wall_spacing_ratio * D0``,
reduced spacing of thesis 3.6.1.2 when below 1); dummy layers at multiples of
``D_w`` behind it fill the kernel support. At interior vertices the dummy rows are
extended past the corner, then candidates that duplicate another particle or fall
on the fluid side of any wall are dropped, which fills concave corners and trims
convex ones for any wall angle.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


@dataclass(frozen=True)
class WallParticles:
    x_wall: np.ndarray  # (nw, 2)
    normal: np.ndarray  # (nw, 2) unit, into the fluid
    wall_name: np.ndarray  # (nw,) index into names
    x_dummy: np.ndarray  # (nd, 2)
    dummy_wall: np.ndarray  # (nd,) index of the wall particle a dummy copies its pressure from
    names: tuple[str, ...]
    dummy_wall_name: np.ndarray  # (nd,) index into names of the polyline a dummy was built for
    #: (nw, 2) the other segment's normal where a wall particle stands for two segments at a
    #: convex corner (both segments' end cells fall on it), else ``normal``. The fluid there is
    #: outside the solid if it is in front of either segment: distance = max over the two
    normal2: np.ndarray | None = None
    #: (nw,) the length of wall line each wall particle stands for (its cell), m
    cell_length: np.ndarray | None = None


def _segments(polylines):
    segs = []
    for w, (_, pts) in enumerate(polylines):
        pts = np.asarray(pts, float)
        for i in range(len(pts) - 1):
            segs.append((w, i, pts[i], pts[i + 1], len(pts)))
    return segs


def signed_side(points, polylines):
    """Signed distance of ``points`` to the nearest wall line (> 0 on the fluid side).

    At a vertex the nearest point is shared by two segments; the side is then
    taken from the sum of their normals (pseudo-normal).
    """
    points = np.atleast_2d(points)
    best_d = np.full(len(points), np.inf)
    best_side = np.zeros(len(points))
    for _, pts in polylines:
        pts = np.asarray(pts, float)
        t = pts[1:] - pts[:-1]
        length = np.linalg.norm(t, axis=1)
        t = t / length[:, None]
        nrm = np.column_stack([-t[:, 1], t[:, 0]])
        vertex_n = np.zeros_like(pts)
        vertex_n[:-1] += nrm
        vertex_n[1:] += nrm
        for i in range(len(t)):
            rel = points - pts[i]
            s = np.clip(rel @ t[i], 0.0, length[i])
            q = pts[i] + s[:, None] * t[i]
            d = np.linalg.norm(points - q, axis=1)
            n_use = np.where((s <= 0.0)[:, None], vertex_n[i], np.where((s >= length[i])[:, None], vertex_n[i + 1], nrm[i]))
            side = np.einsum("ij,ij->i", points - q, n_use)
            closer = d < best_d - 1e-12
            best_d = np.where(closer, d, best_d)
            best_side = np.where(closer, np.sign(side) * d, best_side)
    return best_side


def segment_cells(a, b, spacing: float, phase=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray, float, bool]:
    """The wall cells of the segment ``a -> b``: (centres and lengths along it from ``a``, the step of
    the layers behind it and of the rows past its ends, whether the cells are equal).

    A horizontal or vertical segment keeps cells of exactly ``D_w`` on the lattice ``phase + (i + 1/2) D_w``
    (the fluid's), the cells at its two ends cut by the end and merged into their neighbour when shorter
    than ``D_w / 2``; its layers step ``D_w``. When it starts on a lattice line and is a whole number ``m``
    of cells long (to round-off), that is ``m`` equal cells of ``L / m``, computed as before session 19.
    Before, every segment was cut into ``round(L / D_w)`` equal cells from its start, which drift off the
    fluid's rows along it or sit between them from the start: a side wall of 22.5 D0 put its wall particles
    up to D0/2 between the rows of the water at rest beside it, whose first steps then reached 0.65 m/s
    (D0 = 0.02 m; ``tests/test_geometry.py``). An inclined segment keeps the equal cells: the lattice meets
    it at no fixed phase anyway.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    length = float(np.linalg.norm(b - a))
    m = max(int(round(length / spacing)), 1)
    axis = np.flatnonzero(np.abs(b - a) > 1e-12 * max(length, spacing))
    whole = abs(length - m * spacing) <= 1e-9 * max(length, spacing)
    k = int(axis[0]) if len(axis) == 1 else -1
    o = float(np.asarray(phase, float)[k]) if k >= 0 else 0.0
    offset = (a[k] - o) / spacing - round((a[k] - o) / spacing) if k >= 0 else 0.0
    if k < 0 or (whole and abs(offset) <= 1e-9 * max(1.0, abs(a[k] - o) / spacing)):
        ds = length / m
        return (np.arange(m) + 0.5) * ds, np.full(m, ds), ds, True
    sign = 1.0 if b[k] > a[k] else -1.0
    # lattice lines o + i D_w strictly inside the segment, in the distance from a
    first, last = np.floor((min(a[k], b[k]) - o) / spacing), np.ceil((max(a[k], b[k]) - o) / spacing)
    lines = o + spacing * np.arange(first, last + 1)
    cuts = np.sort(sign * (lines - a[k]))
    tol = 1e-9 * spacing
    cuts = cuts[(cuts > tol) & (cuts < length - tol)]
    edges = np.concatenate([[0.0], cuts, [length]])
    if len(edges) > 2 and edges[1] - edges[0] < 0.5 * spacing:
        edges = np.delete(edges, 1)
    if len(edges) > 2 and edges[-1] - edges[-2] < 0.5 * spacing:
        edges = np.delete(edges, -2)
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(edges), spacing, False


def build_walls(polylines, *, spacing: float, n_layers: int, moving: tuple[str, ...] = (),
                blocks=()) -> WallParticles:
    """Wall and dummy particles for named polylines ``[(name, (k, 2) points), ...]``.

    Each segment is cut into cells (:func:`segment_cells`); particles sit at the
    cell centres, the wall layer half a spacing behind the line and the dummy
    layers ``k + 1/2`` spacings behind it. A fluid lattice that starts on the line
    (first row D0/2 in front of it) thus continues the wall lattice without a gap
    or an overlap, so wall particles have rho0 at rest and the density source is
    not polluted at walls. The wall line itself is the physical wall. ``blocks`` are the
    fluid blocks' ``(origin, size)``: a horizontal or vertical segment whose length is not a
    whole number of cells keeps its cells on the lattice of the block nearest to its midpoint
    (see :func:`segment_cells`).

    Walls named in ``moving`` (a piston) keep every dummy on their own solid side even where
    another wall's fluid side lies (behind a paddle standing on a floor), and their dummies
    copy the pressure of their own wall particles only: the paddle carries its full kernel
    support with it.
    """
    rows = []  # (points, normals, wall index, priority)
    for w, (_, pts) in enumerate(polylines):
        pts = np.asarray(pts, float)
        nseg = len(pts) - 1
        for i in range(nseg):
            a, b = pts[i], pts[i + 1]
            length = float(np.linalg.norm(b - a))
            t = (b - a) / length
            n = np.array([-t[1], t[0]])
            centres, lengths, ds, equal = segment_cells(a, b, spacing, _nearest_origin(blocks, 0.5 * (a + b)))
            m = len(centres)
            # past an interior vertex the rows go on by whole steps from the vertex
            before = (np.arange(-(n_layers + 1), 0) + 0.5) * ds if i > 0 else np.zeros(0)
            after = np.zeros(0)
            if i < nseg - 1:
                after = (np.arange(m, m + n_layers + 1) + 0.5) * ds if equal else \
                    length + (np.arange(n_layers + 1) + 0.5) * ds
            along = np.concatenate([before, centres, after])
            inside = np.zeros(len(along), bool)
            inside[len(before):len(before) + m] = True
            cell = np.concatenate([np.full(len(before), ds), lengths, np.full(len(after), ds)])
            for k in range(n_layers + 1):
                p = a + along[:, None] * t - (k + 0.5) * ds * n
                priority = np.where(inside & (k == 0), 0, 1 + k)
                rows.append((p, np.repeat(n[None, :], len(along), axis=0), np.full(len(along), w), priority, cell,
                             ~inside))
    # per candidate: position, normal, wall index, priority, cell length, whether its row runs past a vertex
    pts, nrm, wid, pri, cell, past = (np.concatenate(column) for column in zip(*rows))
    # wall particles first, then dummies layer by layer; drop fluid-side candidates, then duplicates
    pts, nrm, wid, pri, cell, past = _take(np.argsort(pri, kind="stable"), pts, nrm, wid, pri, cell, past)
    side = signed_side(pts, polylines)
    for name in moving:
        w = [n for n, _ in polylines].index(name)
        own = wid == w
        side[own] = signed_side(pts[own], [polylines[w]])
    ok = (pri == 0) | (side < -0.25 * spacing)
    pts, nrm, wid, pri, cell, past = _take(ok, pts, nrm, wid, pri, cell, past)
    cand_w, cand_n = pts[pri == 0], nrm[pri == 0]
    pts, nrm, wid, pri, cell, past = _take(_dedupe(pts, 0.5 * spacing), pts, nrm, wid, pri, cell, past)
    # a row extended past a vertex fills a corner that its neighbour's rows leave empty; where it lies within
    # 0.75 D_w of a neighbour's own particle (closer than any two of a lattice) the corner is filled already.
    # Rows on one lattice coincide there and went as duplicates above; a segment cut by the fluid's lattice
    # (segment_cells) ends between two of its cells, and a shallow corner's rows then fell between them:
    # extra dummies under the toe of the Robertson reef's 1:12 slope shot its water off at 1.8 m/s
    if past.any() and (~past).any():
        dist, _ = cKDTree(pts[~past]).query(pts[past])
        crowded = np.flatnonzero(past)[dist < 0.75 * spacing]
        if crowded.size:
            pts, nrm, wid, pri, cell = _take(np.setdiff1d(np.arange(len(pts)), crowded), pts, nrm, wid, pri, cell)
    is_wall = pri == 0
    # convex corners: a wall particle that absorbed another segment's end cell keeps its normal too
    nrm2 = nrm[is_wall].copy()
    for i, twins in enumerate(cKDTree(cand_w).query_ball_point(pts[is_wall], 0.5 * spacing)):
        for j in twins:
            if cand_n[j] @ nrm2[i] < 0.999 and np.allclose(nrm2[i], nrm[is_wall][i]):
                nrm2[i] = cand_n[j]
    xw, xd = pts[is_wall], pts[~is_wall]
    _, nearest = cKDTree(xw).query(xd) if len(xd) else (None, np.zeros(0, np.int64))
    nearest = np.asarray(nearest, np.int64)
    wid_w, wid_d = wid[is_wall], wid[~is_wall]
    for name in moving:  # a moving wall's dummies map to its own wall particles, the others' to theirs
        w = [n for n, _ in polylines].index(name)
        for sel, pool in ((wid_d == w, wid_w == w), (wid_d != w, wid_w != w)):
            if sel.any() and pool.any():
                idx = np.flatnonzero(pool)
                nearest[sel] = idx[cKDTree(xw[idx]).query(xd[sel])[1]]
    return WallParticles(xw, nrm[is_wall], wid_w, xd, nearest,
                         tuple(name for name, _ in polylines), wid_d, nrm2, cell[is_wall])


def _take(index, *arrays):
    """Each of ``arrays`` indexed by ``index`` (a mask, an order or a selection)."""
    return tuple(a[index] for a in arrays)


def _nearest_origin(blocks, point) -> tuple[float, float]:
    """The origin of the block ``(origin, size)`` nearest to ``point`` (0, 0 without blocks)."""
    best, origin = np.inf, (0.0, 0.0)
    for o, size in blocks:
        lo = np.asarray(o, float)
        distance = float(np.hypot(*np.maximum(np.maximum(lo - point, point - (lo + np.asarray(size, float))), 0.0)))
        if distance < best:
            best, origin = distance, (float(lo[0]), float(lo[1]))
    return origin


def _dedupe(points, radius):
    """Indices of the points kept by greedy removal of any point closer than ``radius`` to an earlier kept one."""
    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")
    if not len(pairs):
        return np.arange(len(points))
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    removed = np.zeros(len(points), bool)
    for i, j in pairs:  # sorted by i: when i comes up, its own fate is settled
        if not removed[i]:
            removed[j] = True
    return np.flatnonzero(~removed)
