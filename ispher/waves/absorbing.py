"""Absorbing (damping) zone at an end of the domain (thesis 3.6.4, eq. 3.27-3.28).

In ``[x0, x0 + L_d]`` (distance ``s`` into the zone from its start line) the fluid
velocity is damped as ``U_d = U_0 f(s)`` with ``f(s) = 1 - exp(-beta (L_d - s))``
(thesis eq. 3.27, 3.28; Larsen & Dancy 1983, in ISPH after Xu 2010 and Li et al. 2012,
beta = 2). The thesis applies it to "the particle velocity"; here, as in those ISPH
papers, every fluid particle in the zone has its velocity multiplied by ``f`` once per
time step, after the pressure correction (so the move uses the damped velocity). A
per-step factor makes the damping rate depend on dt (the thesis is silent on this) and
f < 1 already at the start line (``1 - exp(-beta L_d)``): with dt ~ 1e-3 s the zone's
entry stops the flow within tens of steps, which reflects. ``period: T`` (a departure,
off by default) applies ``f^(dt/T)`` instead: the thesis's factor once per T seconds
whatever dt, i.e. a relaxation ``du/dt = ln(f) u / T``. A long wave crossing the zone
at speed c then keeps ``exp(-int -ln f ds / (c T)) = exp(-pi^2 / (6 beta c T))`` of its
velocity per pass (for beta L_d >> 1), which is how T can be chosen before any run.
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
            start, direction = (x_max - z.length, 1.0) if z.side == "right" else (x_min + z.length, -1.0)
            self.zones.append((start, direction, z.length, z.beta, z.period))

    def damp(self, x: np.ndarray, u: np.ndarray, dt: float) -> None:
        """Multiply the velocities ``u`` of the fluid particles at ``x`` by f, or f^(dt/T) (in place)."""
        for x0, direction, length, beta, period in self.zones:
            s = direction * (x[:, 0] - x0)
            sel = np.flatnonzero(s >= 0.0)
            if sel.size:
                f = damping_factor(s[sel], length=length, beta=beta)
                if period is not None:
                    f = f ** (dt / period)
                u[sel] *= f[:, None]
