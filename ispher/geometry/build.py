"""Case -> particles and scene (walls, probes, domain box)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..engine.kernel import kernel_norm
from ..particles import DUMMY, FLUID, WALL, Particles
from .lattice import block_lattice, lattice_kernel_sum
from .walls import WallParticles, build_walls, signed_side


class GeometryError(ValueError):
    """The case's geometry cannot be built (it names the key and the problem)."""


@dataclass(frozen=True)
class PressureProbe:
    """Wall pressure at a point, interpolated between the two nearest wall particles (thesis 4.2)."""

    name: str
    position: tuple[float, float]
    wall_index: np.ndarray  # global particle indices
    weight: np.ndarray


@dataclass(frozen=True)
class Scene:
    spacing: float
    h: float
    rho0: float
    wall_spacing: float
    polylines: list
    walls: WallParticles
    probes: list
    domain_lo: np.ndarray
    domain_hi: np.ndarray
    fluid_height: float  # tallest fluid block, m: scale of sqrt(g H) for dt and E_div


def wall_polylines(case):
    lines = []
    if case.geometry.tank is not None:
        L, H = case.geometry.tank.length, case.geometry.tank.height
        lines.append(("tank", np.array([[0.0, H], [0.0, 0.0], [L, 0.0], [L, H]])))
    for w in case.geometry.walls:
        lines.append((w.name, np.asarray(w.points, float)))
    return lines


def probe_weights(tree, point, radius, d0, normals=None, dw=0.0):
    """Wall-particle indices and weights of a pressure probe at ``point``.

    ``radius = 0``: inverse-distance weights of the two nearest wall particles (the
    thesis's interpolation). ``radius > 0``: a sensor face, the plain mean of the wall
    particles within ``radius`` of the point (a transducer averages over its face; each
    wall particle stands for one wall spacing of it), the two nearest when fewer than two
    are that close; distances are measured on the line of
    the wall particles (the point moved ``dw / 2`` behind the wall along its normal).
    """
    if radius > 0.0:
        if normals is not None:
            point = point - 0.5 * dw * normals[tree.query(point)[1]]
        idx = np.asarray(tree.query_ball_point(point, radius), np.int64)
        if idx.size >= 2:
            return idx, np.full(idx.size, 1.0 / idx.size)
    dist, idx = tree.query(point, k=2)
    dist = np.maximum(dist, 1e-12)
    w = (1.0 / dist) / np.sum(1.0 / dist)
    if dist[0] < 1e-9 * d0:
        w = np.array([1.0, 0.0])
    return idx.astype(np.int64), w


def build(case) -> tuple[Particles, Scene]:
    d0 = case.particles.spacing
    h = case.particles.smoothing_ratio * d0
    rho0 = case.fluid.density
    dw = case.boundaries.wall_spacing_ratio * d0
    layers = case.boundaries.dummy_layers
    n_layers = math.ceil(2.0 * h / dw - 1e-9) if layers == "auto" else int(layers)
    norm = kernel_norm(h)

    polylines = wall_polylines(case)
    walls = build_walls(polylines, spacing=dw, n_layers=n_layers)

    xf = np.concatenate([block_lattice(b.origin, b.size, d0) for b in case.geometry.fluid_blocks])
    # fluid particles must start on the fluid side of every wall, at least D0/4 from it
    side = signed_side(xf, polylines)
    bad = side < 0.25 * d0
    if bad.any():
        raise GeometryError(
            f"geometry.fluid_blocks: {int(bad.sum())} fluid particles lie behind or on a wall "
            f"(first at {tuple(np.round(xf[bad][0], 6))}); fluid must lie on the fluid (left) side of the walls"
        )

    nf, nw, nd = len(xf), len(walls.x_wall), len(walls.x_dummy)
    x = np.concatenate([xf, walls.x_wall, walls.x_dummy])
    n = len(x)
    # lattice-calibrated masses: a lattice at rest has exactly rho0 (PHYSICS.md "Reference density")
    m_fluid = rho0 / lattice_kernel_sum(d0, h, norm)
    m_bound = rho0 / lattice_kernel_sum(dw, h, norm)
    mass = np.concatenate([np.full(nf, m_fluid), np.full(nw + nd, m_bound)])
    kind = np.concatenate([np.full(nf, FLUID), np.full(nw, WALL), np.full(nd, DUMMY)]).astype(np.int8)
    wall_of = np.concatenate([nf + np.arange(nw), nf + walls.dummy_wall]).astype(np.int64)

    particles = Particles(
        x=x, u=np.zeros((n, 2)), p=np.zeros(n), rho=np.full(n, rho0), mass=mass, kind=kind,
        id=np.arange(n, dtype=np.int64), free_surface=np.zeros(n, bool), wall_of=wall_of,
        wall_normal=walls.normal.copy(), n_fluid=nf, n_wall=nw,
    )

    tree = cKDTree(walls.x_wall)
    probes = []
    for pr in case.probes:
        idx, w = probe_weights(tree, np.asarray(pr.position, float), pr.radius, d0, walls.normal, dw)
        probes.append(PressureProbe(pr.name, tuple(pr.position), nf + idx, w))

    lo = x.min(axis=0) - 2.0 * h
    hi = x.max(axis=0) + 2.0 * h
    hi[1] += hi[1] - lo[1]  # open-top tanks: splashes may rise above the walls
    fluid_height = max(b.size[1] for b in case.geometry.fluid_blocks)
    scene = Scene(d0, h, rho0, dw, polylines, walls, probes, lo, hi, fluid_height)
    return particles, scene
