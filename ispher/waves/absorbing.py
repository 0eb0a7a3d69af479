"""Absorbing (damping) zone at an end of the domain (thesis 3.6.4, eq. 3.27-3.28).

In ``[x0, x0 + L_d]`` (distance ``s`` into the zone from its start line) the fluid
velocity is damped as ``U_d = U_0 f(s)`` with ``f(s) = 1 - exp(-beta (L_d - s))``
(thesis eq. 3.27, 3.28; Larsen & Dancy 1983, in ISPH after Xu 2010 and Li et al. 2012,
beta = 2). The thesis applies it to "the particle velocity"; here, as in those ISPH
papers, every fluid particle in the zone has its velocity multiplied by ``f`` once per
time step, after the pressure correction (so the move uses the damped velocity). Note
that a per-step factor makes the damping rate depend on dt (the thesis is silent on
this); f < 1 already at the start line (``1 - exp(-beta L_d)``).
"""
from __future__ import annotations

import numpy as np


def damping_factor(s, *, length: float, beta: float):
    """``f(s) = 1 - exp(-beta (L_d - s))`` for ``0 <= s <= L_d`` (thesis eq. 3.28), 1 outside."""
    s = np.asarray(s, float)
    inside = (s >= 0.0) & (s <= length)
    return np.where(inside, 1.0 - np.exp(-beta * (length - np.clip(s, 0.0, length))), 1.0)


class AbsorbingZones:
    """The absorbing zones of a case, located from the walls' x extent."""

    def __init__(self, zones, x_min: float, x_max: float):
        self.zones = []
        for z in zones:
            if z.side == "right":
                self.zones.append((x_max - z.length, 1.0, z.length, z.beta))
            else:
                self.zones.append((x_min + z.length, -1.0, z.length, z.beta))

    def damp(self, x: np.ndarray, u: np.ndarray) -> None:
        """Multiply the velocities ``u`` of the fluid particles at ``x`` by f (in place)."""
        for x0, direction, length, beta in self.zones:
            s = direction * (x[:, 0] - x0)
            sel = np.flatnonzero(s >= 0.0)
            if sel.size:
                u[sel] *= damping_factor(s[sel], length=length, beta=beta)[:, None]
