"""The porous media of a run: porosity and drag of each particle, and the interface zone.

One momentum equation for fluid and porous regions in the apparent (discharge) velocity
(thesis eq. 6.4, 6.7; PHYSICS.md "Porous media"):

    du/dt = -(n/rho) grad P + n g + nu lap(u) - (nu n / K_p) u - (C_f n^2 / sqrt(K_p)) |u| u,

with n = 1 (no drag) outside the zones. The step (``ispher.step``) treats the drag
implicitly: with the drag rate ``D = nu n / K_p + C_f n^2 |u^t| / sqrt(K_p)`` (|u| lagged)

    (1 + dt D) u^{t+1} = u^t + dt (n g + nu lap u) - dt (n / rho) grad P^{t+1},

so ``u* = (u^t + dt (n g + nu lap u)) / (1 + dt D)`` and ``u^{t+1} = u* - dt c grad P / rho``
with ``c = n / (1 + dt D)``. Requiring ``div u^{t+1} = 0`` (or rho^{t+1} = rho0) gives the PPE
``div(c grad P / rho) = source``: the Shao-Lo Laplacian with the pair coefficient scaled by the
harmonic mean of c_a and c_b (Cleary & Monaghan 1999 for a discontinuous coefficient), which
keeps the matrix symmetric. A steady flow of this scheme satisfies the Darcy-Forchheimer
balance of (6.4) exactly, whatever dt (``docs/porous.md`` has the derivation).
"""
from __future__ import annotations

import numpy as np

from .interface import LINEAR, SHEPARD
from .zones import distance_to_segments, interface_segments, nearest_points_on_segments, zone_index


class PorousMedia:
    """Porosity, permeability and C_f per particle from the case's zones (``porous.zones``)."""

    def __init__(self, porous, scene, viscosity: float):
        self.zones = porous.zones
        self.polygons = [np.asarray(z.polygon, float) for z in porous.zones]
        self.n = np.array([z.porosity for z in porous.zones])
        self.kp = np.array([z.permeability for z in porous.zones])
        self.cf = np.array([z.cf for z in porous.zones])
        self.nu = float(viscosity)
        self.spacing = scene.spacing
        #: interface average: None (off), SHEPARD (thesis 6.4) or LINEAR (ispher.porous.interface)
        self.averaging = {"none": None, "kernel": SHEPARD, "linear": LINEAR}[porous.interface.averaging]
        self.half_width = 0.5 * porous.interface.width * scene.spacing
        #: the porosity of storage (``porous.storage``: a particle in a zone holds pore water only), or None
        self.ramp = scene.storage
        if self.ramp is not None:  # the builder found the interface lines for the ramp already
            segs = self.ramp.segments
        else:
            walls = [np.asarray(pts, float) for _, pts in scene.polylines]
            segs = [interface_segments(poly, walls, scene.spacing) for poly in self.polygons]
        self.seg_a = np.concatenate([s[0] for s in segs])
        self.seg_b = np.concatenate([s[1] for s in segs])
        self._fixed_zone = None  # zone index of the boundary particles (they do not move)
        self._zone = None  # zone index of every centre at the last state()

    def zone_index(self, x: np.ndarray, *, on_edge: float = 0.0) -> np.ndarray:
        """Index of the zone holding each point, -1 outside all. ``on_edge > 0`` also counts the
        points within that distance of a zone's outline as inside (wall particles on it)."""
        return zone_index(x, self.polygons, on_edge=on_edge)

    def state(self, x: np.ndarray, u: np.ndarray, n_fluid: int, n_centre: int, dt: float):
        """Porosity ``n`` (length n_centre), drag rate ``D`` (1/s, fluid rows) and PPE
        coefficient ``c = n / (1 + dt D)`` (length n_centre; walls: their porosity) at ``x``, ``u``.

        Fluid particles take the porosity of where they are now; wall particles on a zone's
        outline (within 1e-6 D0) count as inside it; the builder places walls half a spacing behind
        the wall line, so in the shipped cases none is (docs/porous.md, "The discrete step")."""
        zone = np.concatenate([self.zone_index(x[:n_fluid]), self._wall_zone(x, n_fluid, n_centre)])
        self._zone = zone
        inside = zone >= 0
        n = np.ones(n_centre)
        n[inside] = self.n[zone[inside]]
        drag = np.zeros(n_fluid)
        fin = inside[:n_fluid]
        zf = zone[:n_fluid][fin]
        speed = np.sqrt(np.einsum("ij,ij->i", u[:n_fluid][fin], u[:n_fluid][fin]))
        nz = self.n[zf]
        drag[fin] = self.nu * nz / self.kp[zf] + self.cf[zf] * nz * nz / np.sqrt(self.kp[zf]) * speed
        c = n.copy()
        c[:n_fluid] = n[:n_fluid] / (1.0 + dt * drag)
        return n, drag, c

    @property
    def storage(self) -> bool:
        """Whether the case has storage porosity (``porous.storage``)."""
        return self.ramp is not None

    def storage_porosity(self, x: np.ndarray, n_fluid: int, n_centre: int) -> np.ndarray:
        """The porosity of storage (``porous.storage``) of each centre at ``x`` (length n_centre): the
        fluid particles' ramps from 1 to the zone's across the interface zone (:func:`ramped_porosity`),
        the walls' is their zone's (:meth:`state`)."""
        n = np.ones(n_centre)
        n[:n_fluid] = self.ramp(x[:n_fluid])
        walls = self._wall_zone(x, n_fluid, n_centre)
        n[n_fluid:][walls >= 0] = self.n[walls[walls >= 0]]
        return n

    def _wall_zone(self, x, n_fluid, n_centre):
        """Zone index of the wall particles (they do not move: found once)."""
        if self._fixed_zone is None:
            self._fixed_zone = self.zone_index(x[n_fluid:n_centre], on_edge=1e-6 * self.spacing)
        return self._fixed_zone

    def pressure_jump(self, x, u, drag, porosity, n_fluid: int, reach: float, rho0: float):
        """What the pressure gradient of the step needs to carry P across an interface (its
        ``jump`` form): ``medium`` (n_fluid), each fluid particle's zone as :meth:`state` last
        found it (-1 in clear water), ``rel`` (n_fluid, 2), each one's offset from the nearest
        interface point (0 beyond ``reach``), and ``K`` (n_fluid, 2) = rho0 D u / n, the drag
        force density of the porous ones (0 in clear water). P is continuous across the
        interface and its normal gradient jumps by -K going into the bed: the momentum of
        thesis 6.4 on both sides, with the same velocity and acceleration at the interface
        (the (1/n - 1) rho a_n part of the jump is left out: under a long wave the vertical
        acceleration is small). So P_b + rel_b . K_b is a bed particle's pressure continued
        along the clear water's gradient, and P_b - rel_b . K_a a clear one's along the bed's
        (``ispher.engine.operators.renormalised_pressure_gradient``)."""
        rel = np.zeros((n_fluid, 2))
        if len(self.seg_a):
            foot, d = nearest_points_on_segments(x[:n_fluid], self.seg_a, self.seg_b)
            near = d < reach
            rel[near] = x[:n_fluid][near] - foot[near]
        K = (rho0 * drag / porosity[:n_fluid])[:, None] * u[:n_fluid]
        return self._zone[:n_fluid], rel, K

    def interface_zone(self, x: np.ndarray, n_centre: int) -> np.ndarray:
        """Centres within half the interface width of a porous-fluid interface line (thesis 6.4)."""
        if not len(self.seg_a):
            return np.zeros(n_centre, bool)
        return distance_to_segments(x[:n_centre], self.seg_a, self.seg_b) < self.half_width


def runtime_porous(case, scene) -> PorousMedia | None:
    """The porous media of a case, or None without ``porous`` (then nothing porous runs)."""
    if case.porous is None:
        return None
    return PorousMedia(case.porous, scene, case.fluid.viscosity)
