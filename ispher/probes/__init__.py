"""Probes other than wall pressure: wave gauge, force on a wall face, run-up (issue 4).

Each probe is built once from the case and the built particles (``build_probe``) and
sampled with ``probe.sample(particles)`` -> float, one probes.csv column each. Wall and
dummy particles never change index, so a probe may keep their indices.

* ``GaugeProbe`` (wave gauge, PHYSICS.md "Diagnostics", thesis 5.3): the free-surface
  elevation at a fixed x, measured as the bed elevation plus the kernel-integrated water
  column ``h(x) = sum_b V_b w1(x - x_b)``, where ``w1(s) = int W(sqrt(s^2 + y^2)) dy`` is
  the cubic spline integrated over the vertical. This is the depth of fluid the SPH
  interpolant holds at x: it conserves mass, does not see the particle order inside the
  column and resolves a fraction of D0, whereas "the highest particle within +-D0" jumps
  in steps of D0 and sits D0/2 below the surface. It assumes one layer of water over the
  bed (no overturning jet, no air pocket) and a bed that varies little over 2h. With
  storage porosity (``porous.storage``) ``V_b`` is the medium volume ``m_b / (n_b rho0)``,
  so through a porous zone it reads the level of the water in the pores.
* ``ForceProbe`` (thesis 4.3, PHYSICS.md "F = sum P_i D0"): ``F = sum_i P_i ds_i`` over
  the wall particles of a face, ``ds_i`` the length of the wall cell each one stands for
  (``WallParticles.cell_length``); per unit width, N/m; on a plane face this is
  the normal force, positive when the fluid pushes on the wall. A wall particle sits
  ``D_w/2`` behind the wall line, so its pressure is carried to the line by the
  hydrostatic Neumann gradient (the dummy-pressure rule of the step), ``P_i + rho0 g . n_i
  D_w/2`` (never below 0 for a wet particle; dry ones, P = 0, add nothing): on a floor the
  raw sum is ``rho0 g D_w/2`` per unit length too high. Optionally divided by
  ``rho0 |g| d^2`` (thesis 4.3).
* ``RunupProbe``: the elevation of the highest wet point of a wall, a fluid particle
  within one D0 of the wall line on its fluid side, projected onto the line.
* ``FluidPressureProbe`` (issue 5, thesis table 6-1: pressure pairs across a porous
  interface): the pressure at a point inside the fluid, the value at the point of the
  kernel-weighted least-squares plane through the fluid particles within 2h that lie in
  the same medium as the point (the same porous zone, or clear water). One-sided by
  design, so a pair of probes on either side of an interface compares the two media's
  pressures; first order, so the hydrostatic gradient does not bias a one-sided
  support (a plain kernel average would, by about rho g h / 2).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["GaugeProbe", "ForceProbe", "RunupProbe", "FluidPressureProbe", "build_probe", "column_kernel",
           "bed_elevation"]


@functools.lru_cache(maxsize=8)
def column_kernel(h: float, n: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    """Table ``(s, w1(s))`` on ``s in [0, 2h]`` of the 2D cubic spline integrated over y.

    ``w1(s) = int W(sqrt(s^2 + y^2), h) dy`` (kernel of thesis eq. 2.13); ``int w1 ds = 1``.
    """
    from ..engine.kernel import kernel_norm

    norm = kernel_norm(h)
    s = np.linspace(0.0, 2.0 * h, 401)
    y = (np.arange(n) + 0.5) * (2.0 * h / n)
    q = np.hypot(s[:, None], y[None, :]) / h
    W = norm * np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    w1 = 2.0 * W.sum(axis=1) * (2.0 * h / n)
    s.flags.writeable = w1.flags.writeable = False  # cached: shared by every gauge of the run
    return s, w1


def bed_elevation(x: float, polylines, x_fluid: np.ndarray, spacing: float) -> float:
    """Elevation of the bed under abscissa ``x``: where the vertical through x meets a wall
    whose fluid side faces up; of those, the highest below the initial fluid at x (or the
    lowest, if no fluid stands there at t = 0)."""
    hits = []
    for _, pts in polylines:
        pts = np.asarray(pts, float)
        for a, b in zip(pts[:-1], pts[1:]):
            lo, hi = min(a[0], b[0]), max(a[0], b[0])
            if b[0] == a[0] or not lo <= x <= hi:
                continue
            if b[0] - a[0] <= 0.0:  # fluid on the left of travel: faces up only when going +x
                continue
            hits.append(a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]))
    if not hits:
        raise ValueError(f"no bed under x = {x:g} m: no wall facing up crosses that vertical")
    hits = np.sort(hits)
    col = x_fluid[np.abs(x_fluid[:, 0] - x) < spacing, 1]
    if col.size:
        below = hits[hits <= col.min() + 1e-9]
        if below.size:
            return float(below[-1])
    return float(hits[0])


@dataclass(frozen=True)
class GaugeProbe:
    name: str
    x: float
    bed: float
    datum: float
    s: np.ndarray  # column-kernel table
    w1: np.ndarray
    reach: float  # 2h
    rho0: float
    storage: object = None  # porous.storage: the porosity of storage (StorageRamp), a particle's volume m/(n rho0)

    def sample(self, P) -> float:
        nf = P.n_fluid
        dx = np.abs(P.x[:nf, 0] - self.x)
        sel = dx < self.reach
        volume = P.mass[:nf][sel] / self.rho0
        if self.storage is not None:  # the medium's volume: through a porous zone the gauge reads its level
            volume = volume / self.storage(P.x[:nf][sel])
        depth = float(np.sum(volume * np.interp(dx[sel], self.s, self.w1)))
        return self.bed + depth - self.datum


@dataclass(frozen=True)
class ForceProbe:
    name: str
    index: np.ndarray  # global indices of the face's wall particles
    ds: np.ndarray  # length each stands for, m
    to_line: np.ndarray  # rho0 g . n D_w/2: from the particle to the wall line, Pa
    scale: float  # 1 or 1 / (rho0 |g| d^2)

    def sample(self, P) -> float:
        p = P.p[self.index]
        p = np.where(p > 0.0, np.maximum(p + self.to_line, 0.0), p)
        return float(p @ self.ds) * self.scale


@dataclass(frozen=True)
class RunupProbe:
    name: str
    a: np.ndarray  # (m, 2) segment starts
    t: np.ndarray  # (m, 2) unit tangents
    length: np.ndarray  # (m,)
    reach: float  # a wet particle is within this distance of the line (D0)
    datum: float
    box: tuple  # (xmin, xmax, ymin, ymax) of the wall, widened by reach

    def sample(self, P) -> float:
        x = P.x[:P.n_fluid]
        x0, x1, y0, y1 = self.box
        x = x[(x[:, 0] > x0) & (x[:, 0] < x1) & (x[:, 1] > y0) & (x[:, 1] < y1)]
        best = -math.inf
        for a, t, L in zip(self.a, self.t, self.length):
            rel = x - a
            s = rel @ t
            d = rel[:, 1] * t[0] - rel[:, 0] * t[1]  # cross(t, rel): > 0 on the fluid (left) side
            wet = (s >= 0.0) & (s <= L) & (d > 0.0) & (d <= self.reach)
            if wet.any():
                best = max(best, float(np.max(a[1] + s[wet] * t[1])))
        return best - self.datum if best > -math.inf else math.nan


@dataclass(frozen=True)
class FluidPressureProbe:
    name: str
    point: np.ndarray  # (2,)
    h: float
    polygons: tuple  # the porous zones' outlines (empty without porous zones)
    medium: int  # index of the zone holding the point, -1: clear water

    def sample(self, P) -> float:
        from ..engine.kernel import kernel_norm, w_cubic
        from ..porous.zones import zone_index

        x = P.x[:P.n_fluid]
        d = x - self.point
        r = np.hypot(d[:, 0], d[:, 1])
        sel = np.flatnonzero(r < 2.0 * self.h)
        if self.polygons:
            sel = sel[zone_index(x[sel], self.polygons) == self.medium]
        if sel.size == 0:
            return math.nan
        norm = kernel_norm(self.h)
        w = np.array([w_cubic(float(q), self.h, norm) for q in r[sel]])
        p = P.p[:P.n_fluid][sel]
        A = np.column_stack([np.ones(sel.size), d[sel]])
        M = A.T @ (w[:, None] * A)
        if sel.size >= 3 and np.linalg.cond(M) < 1e8:
            return float(np.linalg.solve(M, A.T @ (w * p))[0])
        return float(w @ p / w.sum())


def _wall_points(polylines, name):
    for n, pts in polylines:
        if n == name:
            return np.asarray(pts, float)
    raise ValueError(f"no wall named {name!r}")


def build_probe(pr, *, case, particles, scene):
    """The sampler of a non-pressure probe ``pr`` (a ``case.probes`` item)."""
    P = particles
    d0 = scene.spacing
    if pr.type == "gauge":
        s, w1 = column_kernel(scene.h)
        bed = bed_elevation(pr.x, scene.polylines, P.x[:P.n_fluid], d0)
        return GaugeProbe(pr.name, float(pr.x), bed, float(pr.datum), s, w1, 2.0 * scene.h, scene.rho0,
                          scene.storage)
    if pr.type == "fluid_pressure":
        point = np.asarray(pr.position, float)
        polygons = tuple(np.asarray(z.polygon, float) for z in case.porous.zones) if case.porous else ()
        from ..porous.zones import zone_index

        medium = int(zone_index(point[None], polygons)[0])
        return FluidPressureProbe(pr.name, point, scene.h, polygons, medium)
    pts = _wall_points(scene.polylines, pr.wall)
    if pr.type == "force":
        first, last = pr.segments if pr.segments is not None else (0, len(pts) - 2)
        walls = scene.walls
        wid = walls.names.index(pr.wall)
        mine = np.flatnonzero(walls.wall_name == wid)
        xw = walls.x_wall[mine]
        # each wall particle belongs to the segment it stands behind (nearest segment)
        dist = np.full(len(mine), np.inf)
        seg = np.full(len(mine), -1)
        for k, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
            t = b - a
            u = np.clip((xw - a) @ t / (t @ t), 0.0, 1.0)
            dk = np.linalg.norm(xw - (a + u[:, None] * t), axis=1)
            closer = dk < dist
            dist[closer], seg[closer] = dk[closer], k
        on = (seg >= first) & (seg <= last)
        ds = walls.cell_length[mine[on]]
        scale = 1.0
        if pr.normalise == "rho_g_d2":
            scale = 1.0 / (case.fluid.density * float(np.linalg.norm(case.fluid.gravity)) * pr.depth**2)
        to_line = case.fluid.density * 0.5 * scene.wall_spacing * (walls.normal[mine[on]] @ np.asarray(
            case.fluid.gravity, float))
        return ForceProbe(pr.name, P.n_fluid + mine[on], ds, to_line, scale)
    if pr.type == "runup":
        t = pts[1:] - pts[:-1]
        length = np.linalg.norm(t, axis=1)
        box = (pts[:, 0].min() - d0, pts[:, 0].max() + d0, pts[:, 1].min() - d0, pts[:, 1].max() + d0)
        return RunupProbe(pr.name, pts[:-1].copy(), t / length[:, None], length, d0, float(pr.datum), box)
    raise ValueError(f"probe {pr.name!r}: unknown type {pr.type!r}")
