"""Case -> particles and scene (walls, probes, domain box)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..engine.kernel import kernel_norm
from ..particles import DUMMY, FLUID, MOVING, WALL, Particles
from .lattice import block_lattice, lattice_kernel_sum
from ..case.schema import wall_polylines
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

    def sample(self, P) -> float:
        return float(P.p[self.wall_index] @ self.weight)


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
    fluid_height: float  # tallest fluid block (clear water with porous zones), m: scale of sqrt(g H)
    storage: object = None  # the porosity of storage (porous.storage: ispher.porous.zones.StorageRamp) or None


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


def moving_walls(case) -> tuple[str, ...]:
    """Names of the walls that move as pistons: the paddle, the absorbing wall."""
    waves = case.waves
    if waves is None:
        return ()
    return tuple(p.wall for p in (waves.paddle, waves.absorber) if p is not None)


def build(case) -> tuple[Particles, Scene]:
    d0 = case.particles.spacing
    h = case.particles.smoothing_ratio * d0
    rho0 = case.fluid.density
    dw = case.boundaries.wall_spacing_ratio * d0
    layers = case.boundaries.dummy_layers
    n_layers = math.ceil(2.0 * h / dw - 1e-9) if layers == "auto" else int(layers)
    norm = kernel_norm(h)

    polylines = wall_polylines(case)
    moving = moving_walls(case)
    # the walls' cells follow the fluid lattice where a segment is not a whole number of them
    walls = build_walls(polylines, spacing=dw, n_layers=n_layers, moving=moving,
                        blocks=[(b.origin, b.size) for b in case.geometry.fluid_blocks])

    xf = np.concatenate([block_lattice(b.origin, b.size, d0) for b in case.geometry.fluid_blocks])
    waves = case.waves
    sol = waves.solitary if waves is not None else None
    if sol is not None:
        from ..waves.solitary import stack_particles

        xf = np.concatenate([xf, stack_particles(xf, amplitude=sol.amplitude, depth=sol.depth,
                                                 crest_x=sol.crest_x, bed=sol.bed, spacing=d0)])
    # fluid particles start on the fluid side of every wall, about D0/2 from it or more (0.45 D0:
    # closer ones, next to a wall the lattice does not follow, are squeezed against its wall
    # particles and were shot off at 15 m/s on a 1:20 beach); the parts
    # of a block behind a wall (under a sloping beach, inside a structure) are dropped
    # (FluidBlock); a block entirely behind walls is an error of check_semantics
    xf = xf[signed_side(xf, polylines) >= 0.45 * d0]
    # inside a structure the nearest wall line can be the ground under it (fluid side up):
    # drop what lies within its outline [x0, x1] below its roof (geometry.structures)
    outlines = dict(polylines)
    for st in case.geometry.structures:
        pts = outlines[st.name]
        inside = (xf[:, 0] > pts[0, 0] - 0.45 * d0) & (xf[:, 0] < pts[2, 0] + 0.45 * d0) & \
                 (xf[:, 1] < pts[1, 1] + 0.45 * d0)
        xf = xf[~inside]
    if len(xf) == 0:
        raise GeometryError("geometry.fluid_blocks: every fluid particle lies behind or on a wall; "
                            "fluid must lie on the fluid (left) side of the walls")

    if case.particles.jitter > 0.0:  # an ensemble member's start (schema: particles.jitter)
        rng = np.random.default_rng(case.particles.jitter_seed)
        xf = xf + case.particles.jitter * d0 * rng.uniform(-1.0, 1.0, xf.shape)
    nf, nw, nd = len(xf), len(walls.x_wall), len(walls.x_dummy)
    x = np.concatenate([xf, walls.x_wall, walls.x_dummy])
    n = len(x)
    # lattice-calibrated masses: a lattice at rest has exactly rho0 (PHYSICS.md "Reference density")
    m_fluid = rho0 / lattice_kernel_sum(d0, h, norm)
    m_bound = rho0 / lattice_kernel_sum(dw, h, norm)
    mass = np.concatenate([np.full(nf, m_fluid), np.full(nw + nd, m_bound)])
    from ..porous.zones import storage_ramp

    storage = storage_ramp(case.porous, [pts for _, pts in polylines], d0)
    if storage is not None:  # storage porosity: a particle that starts in a zone holds its medium's pore water
        mass[:nf] *= storage(xf)
    kind = np.concatenate([np.full(nf, FLUID), np.full(nw, WALL), np.full(nd, DUMMY)]).astype(np.int8)
    wall_of = np.concatenate([nf + np.arange(nw), nf + walls.dummy_wall]).astype(np.int64)

    particles = Particles(
        x=x, u=np.zeros((n, 2)), p=np.zeros(n), rho=np.full(n, rho0), mass=mass, kind=kind,
        id=np.arange(n, dtype=np.int64), free_surface=np.zeros(n, bool), wall_of=wall_of,
        wall_normal=walls.normal.copy(), n_fluid=nf, n_wall=nw, wall_normal2=walls.normal2.copy(),
    )

    if sol is not None:
        from ..waves.solitary import initial_velocity

        particles.u[:nf] = initial_velocity(
            xf, amplitude=sol.amplitude, depth=sol.depth, crest_x=sol.crest_x, bed=sol.bed,
            g=float(np.linalg.norm(case.fluid.gravity)), formula=sol.velocity,
            sign=1.0 if sol.direction == "right" else -1.0)
    for name in moving:  # a piston's (paddle, absorbing wall) wall and dummy particles: kind MOVING (3)
        wid = walls.names.index(name)
        particles.kind[nf + np.flatnonzero(walls.wall_name == wid)] = MOVING
        particles.kind[nf + nw + np.flatnonzero(walls.dummy_wall_name == wid)] = MOVING

    tree = cKDTree(walls.x_wall)
    probes = []
    for pr in case.probes:
        if pr.type != "pressure":
            continue
        idx, w = probe_weights(tree, np.asarray(pr.position, float), pr.radius, d0, walls.normal, dw)
        probes.append(PressureProbe(pr.name, tuple(pr.position), nf + idx, w))

    lo = x.min(axis=0) - 2.0 * h
    hi = x.max(axis=0) + 2.0 * h
    if case.guards.domain_top == "auto":
        hi[1] += hi[1] - lo[1]  # open-top tanks: splashes may rise above the walls
    elif float(case.guards.domain_top) > hi[1]:
        hi[1] = float(case.guards.domain_top)
    else:
        raise GeometryError(f"guards.domain_top = {float(case.guards.domain_top):g} m lies below the walls or "
                            f"the fluid (with the kernel's reach they stand up to {hi[1]:.4g} m): allowed is a "
                            "height above that")
    fluid_height = max(b.size[1] for b in case.geometry.fluid_blocks)
    if case.porous is not None and case.porous.zones:
        from ..porous.zones import clear_water_height

        clear = clear_water_height(xf, [np.asarray(z.polygon, float) for z in case.porous.zones], d0)
        fluid_height = clear if clear > 0.0 else fluid_height
    scene = Scene(d0, h, rho0, dw, polylines, walls, probes, lo, hi, fluid_height, storage)
    if any(pr.type != "pressure" for pr in case.probes):
        from ..probes import build_probe

        built = {p.name: p for p in probes}
        for pr in case.probes:
            if pr.type != "pressure":
                try:
                    built[pr.name] = build_probe(pr, case=case, particles=particles, scene=scene)
                except ValueError as err:
                    raise GeometryError(f"probes: {pr.name!r}: {err}") from None
        probes[:] = [built[pr.name] for pr in case.probes]  # in the case's order
    return particles, scene
