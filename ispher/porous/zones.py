"""Where the porous media are: porosity of a point, and the porous-fluid interface lines.

Pure geometry on the case's polygons (no SPH): the crossing-number point-in-polygon test,
segment distances, and the interface lines of thesis 6.4 (a zone's edges minus the parts
that lie on a wall, where there is no fluid on the other side). The point tests are numba
loops: with storage porosity they run several times per step and at every gauge sample.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.jit import jit_parallel, prange


def points_in_polygon(x: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Crossing-number test: True for the rows of ``x`` (n, 2) inside ``polygon`` (m, 2)."""
    return _points_in_polygon(np.ascontiguousarray(x, dtype=np.float64),
                              np.ascontiguousarray(polygon, dtype=np.float64))


@jit_parallel
def _points_in_polygon(x, polygon):
    n, m = x.shape[0], polygon.shape[0]
    inside = np.zeros(n, np.bool_)
    for i in prange(n):
        px, py = x[i, 0], x[i, 1]
        crossings = False
        for k in range(m):
            x1, y1 = polygon[k, 0], polygon[k, 1]
            x2, y2 = polygon[(k + 1) % m, 0], polygon[(k + 1) % m, 1]
            if y1 == y2:
                continue
            if ((y1 > py) != (y2 > py)) and px < x1 + (py - y1) * (x2 - x1) / (y2 - y1):
                crossings = not crossings
        inside[i] = crossings
    return inside


def nearest_points_on_segments(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearest point of the segments a[k]-b[k] to each row of ``x`` (n, 2), and its distance
    (inf where there is no segment; the first of equally near segments wins)."""
    return _nearest_points_on_segments(np.ascontiguousarray(x, dtype=np.float64),
                                       np.ascontiguousarray(a, dtype=np.float64).reshape(-1, 2),
                                       np.ascontiguousarray(b, dtype=np.float64).reshape(-1, 2))


@jit_parallel
def _nearest_points_on_segments(x, a, b):
    n = x.shape[0]
    foot = np.zeros((n, 2))
    best = np.full(n, np.inf)
    if a.shape[0] == 0:
        return foot, best
    for i in prange(n):
        best2 = np.inf
        for k in range(a.shape[0]):
            d0, d1 = b[k, 0] - a[k, 0], b[k, 1] - a[k, 1]
            length2 = d0 * d0 + d1 * d1
            t = 0.0
            if length2 > 0.0:
                t = min(max(((x[i, 0] - a[k, 0]) * d0 + (x[i, 1] - a[k, 1]) * d1) / length2, 0.0), 1.0)
            f0, f1 = a[k, 0] + t * d0, a[k, 1] + t * d1
            r2 = (x[i, 0] - f0) ** 2 + (x[i, 1] - f1) ** 2
            if r2 < best2:
                best2 = r2
                foot[i, 0], foot[i, 1] = f0, f1
        best[i] = np.hypot(x[i, 0] - foot[i, 0], x[i, 1] - foot[i, 1])  # as np.hypot, to the last bit
    return foot, best


def distance_to_segments(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each row of ``x`` (n, 2) to the nearest of the segments a[k]-b[k] (inf: none)."""
    return nearest_points_on_segments(x, a, b)[1]


def zone_index(x: np.ndarray, polygons, *, on_edge: float = 0.0) -> np.ndarray:
    """Index of the polygon holding each row of ``x``, -1 outside all (the first one wins).
    ``on_edge > 0`` also counts the points within that distance of an outline as inside."""
    idx = np.full(len(x), -1, np.int64)
    for k, poly in enumerate(polygons):
        inside = points_in_polygon(x, poly)
        if on_edge > 0.0:
            inside |= distance_to_segments(x, poly, np.roll(poly, -1, axis=0)) <= on_edge
        idx[inside & (idx < 0)] = k
    return idx


def clear_water_height(x: np.ndarray, polygons, spacing: float) -> float:
    """Tallest column of the fluid particles ``x`` outside every polygon, m: over each
    ``spacing``-wide column, the span of its clear-water particles plus one spacing.

    The scale of ``sqrt(g H)`` (automatic time step, divergence error) in a scene with porous
    media: the water in the pores moves far slower than the drag-free water above them, so a
    bed's thickness does not count (a 0.4 m bed under 0.4 m of water: H = 0.4 m, not 0.8 m)."""
    x = np.asarray(x, float)
    clear = x[zone_index(x, polygons) < 0]
    if len(clear) == 0:
        return 0.0
    col = np.floor(clear[:, 0] / spacing).astype(np.int64)
    col -= col.min()
    top = np.full(col.max() + 1, -np.inf)
    bottom = np.full(col.max() + 1, np.inf)
    np.maximum.at(top, col, clear[:, 1])
    np.minimum.at(bottom, col, clear[:, 1])
    filled = np.isfinite(top)
    return float(np.max(top[filled] - bottom[filled]) + spacing)


def polygon_edges(polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return polygon, np.roll(polygon, -1, axis=0)


def polygons_overlap(p: np.ndarray, q: np.ndarray) -> bool:
    """True when two polygons share interior area (a vertex or an edge midpoint of one strictly
    inside the other, or an edge crossing); touching along an edge is not overlap."""
    def probes(poly):
        a, b = polygon_edges(poly)
        mid = 0.5 * (a + b)
        centroid = poly.mean(axis=0)
        # points just inside each corner and each edge midpoint
        return np.concatenate([a + 1e-6 * (centroid - a), mid + 1e-6 * (centroid - mid), centroid[None]])
    return bool(points_in_polygon(probes(p), q).any() or points_in_polygon(probes(q), p).any())


def interface_segments(polygon: np.ndarray, walls: list[np.ndarray], spacing: float
                       ) -> tuple[np.ndarray, np.ndarray]:
    """The parts of a zone's outline that face fluid (thesis 6.4): each edge cut into pieces of
    ``spacing / 2``; a piece whose midpoint lies within ``spacing / 2`` of a wall line is dropped
    (rubble resting on the floor or against a wall has no interface there); adjacent kept
    pieces are merged back into one segment. Returns the segments' end points (k, 2), (k, 2)."""
    starts, ends = [], []
    wa = [w[:-1] for w in walls]
    wb = [w[1:] for w in walls]
    wall_a = np.concatenate(wa) if wa else np.zeros((0, 2))
    wall_b = np.concatenate(wb) if wb else np.zeros((0, 2))
    for p, q in zip(*polygon_edges(np.asarray(polygon, float))):
        length = float(np.hypot(*(q - p)))
        k = max(1, int(np.ceil(length / (0.5 * spacing))))
        t = np.linspace(0.0, 1.0, k + 1)
        nodes = p + t[:, None] * (q - p)
        mids = 0.5 * (nodes[:-1] + nodes[1:])
        keep = distance_to_segments(mids, wall_a, wall_b) > 0.5 * spacing if len(wall_a) else np.ones(k, bool)
        i = 0
        while i < k:
            if not keep[i]:
                i += 1
                continue
            j = i
            while j + 1 < k and keep[j + 1]:
                j += 1
            starts.append(nodes[i])
            ends.append(nodes[j + 1])
            i = j + 1
    if not starts:
        return np.zeros((0, 2)), np.zeros((0, 2))
    return np.asarray(starts), np.asarray(ends)


@dataclass(frozen=True)
class StorageRamp:
    """The porosity of storage of ``porous.storage`` at any points (:func:`ramped_porosity`)."""
    polygons: tuple
    segments: tuple  # per zone, the (starts, ends) of its fluid-facing outline
    porosity: np.ndarray
    half_width: float

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return ramped_porosity(x, self.polygons, self.segments, self.porosity, self.half_width)


def storage_ramp(porous, wall_lines, spacing: float) -> StorageRamp | None:
    """The storage ramp of a case's ``porous`` section over the walls ``wall_lines`` (polylines), or
    None without storage porosity."""
    if porous is None or not porous.storage:
        return None
    polygons = tuple(np.asarray(z.polygon, float) for z in porous.zones)
    lines = [np.asarray(w, float) for w in wall_lines]
    return StorageRamp(polygons, tuple(interface_segments(p, lines, spacing) for p in polygons),
                       np.array([z.porosity for z in porous.zones]), 0.5 * porous.interface.width * spacing)


def ramped_porosity(x: np.ndarray, polygons, segments, porosity, half_width: float) -> np.ndarray:
    """Porosity of each row of ``x`` that ramps linearly from 1 to the zone's across the band of
    ``half_width`` on each side of a zone's fluid-facing outline (``segments``, per zone, from
    :func:`interface_segments`), and is the zone's (1 outside) away from it: the storage porosity of
    ``porous.storage``, whose particles change their medium volume m / (n rho0) gradually as they
    cross an interface instead of by 1/n in one step (which shot them off). Zones sharing an edge
    ramp through 1 there."""
    n = np.ones(len(x))
    zone = zone_index(x, polygons)
    inside = zone >= 0
    n[inside] = np.asarray(porosity, float)[zone[inside]]
    for k, (a, b) in enumerate(segments):
        if not len(a):
            continue
        d = distance_to_segments(x, a, b)
        near = np.flatnonzero(d < half_width)
        if near.size == 0:
            continue
        signed = np.where(zone[near] == k, d[near], -d[near])
        n[near] = 1.0 + (0.5 + 0.5 * signed / half_width) * (porosity[k] - 1.0)
    return n

