"""The particle state: a struct of arrays, ordered fluid | wall | dummy.

Fluid particles ``[0, n_fluid)`` move; wall particles ``[n_fluid, n_centre)`` sit on
the wall lines and are PPE unknowns; dummy particles ``[n_centre, n)`` fill the
kernel support behind the walls. Boundary particles never change index, so probes
and the dummy-to-wall map stay valid; only fluid particles are re-sorted (by cell,
for memory locality), carrying their ``id`` with them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLUID, WALL, DUMMY, MOVING, REMOVED = 0, 1, 2, 3, 4
#: ``moving`` (3): wall and dummy particles of a moving wall (a piston wave maker); they
#: keep their place in the wall | dummy blocks, so ``index < n_centre`` still tells which.
#: ``removed`` (4): a fluid particle that left the domain over the walls with
#: ``guards.escaped: remove``; it keeps its row (every index stays valid), parked at rest
#: outside the domain where it has no neighbours (``ISPHStep.park``)
KIND_CODES = {"fluid": FLUID, "wall": WALL, "dummy": DUMMY, "moving": MOVING, "removed": REMOVED}


@dataclass
class Particles:
    x: np.ndarray  # (n, 2) position, m
    u: np.ndarray  # (n, 2) velocity, m/s
    p: np.ndarray  # (n,) pressure, Pa (dummies: their wall particle's)
    rho: np.ndarray  # (n,) summation density, kg/m3 (dummies: rho0)
    mass: np.ndarray  # (n,) kg (per unit width)
    kind: np.ndarray  # (n,) int8: 0 fluid, 1 wall, 2 dummy, 3 moving wall or dummy
    id: np.ndarray  # (n,) int64, stable particle identity
    free_surface: np.ndarray  # (n,) bool
    wall_of: np.ndarray  # (n - n_fluid,) boundary particle -> its wall particle (global index)
    wall_normal: np.ndarray  # (n_wall, 2) unit normal into the fluid
    n_fluid: int
    n_wall: int
    #: (n_wall, 2) second normal of a wall particle at a convex corner (walls.WallParticles.normal2);
    #: None: the same as wall_normal
    wall_normal2: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.x.shape[0]

    @property
    def n_centre(self) -> int:
        return self.n_fluid + self.n_wall

    @property
    def n_boundary(self) -> int:
        return self.n - self.n_fluid

    def permute_fluid(self, order: np.ndarray) -> None:
        """Reorder the fluid block by ``order`` (a permutation of ``range(n_fluid)``)."""
        nf = self.n_fluid
        for name in ("x", "u", "p", "rho", "mass", "kind", "id", "free_surface"):
            arr = getattr(self, name)
            arr[:nf] = arr[:nf][order]
