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

``form: sponge`` (a departure from the thesis, the default of cases/solitary_absorbing.yaml):
a sponge layer (Israeli & Orszag 1981, J. Comput. Phys. 41, 115-135), a damping term
``du/dt = -sigma(s) u`` whose rate rises from 0 at the start line as
``sigma(s) = sigma_max (s/L_d)^n`` (their polynomial profiles; n = 2 by default), applied
exactly over the step as ``u <- u exp(-sigma dt)``: the velocity relaxes towards 0 at a
rate that does not depend on dt (it is the relaxation zone of Jacobsen et al. 2012,
Int. J. Numer. Meth. Fluids 70, 1073-1088, towards still water, written as a rate). With
only the velocity damped, a long wave of speed c keeps ``exp(-int sigma ds / (2 c))`` of
its height per pass, ``exp(-sigma_max L_d / ((n + 1) c))`` over the round trip to the end
wall and back; what it reflects comes from the rate's gradient, small when sigma rises
over a length longer than the wave and sigma stays below the wave's frequency near the
entry (tools/sponge_1d.py, linear shallow water, puts sigma_max = 5 /s, n = 2, L_d = 20 d
at 2.7 % reflected; the SPH case measures 14 %, docs/validation.md). ``components`` damps only the
horizontal or only the vertical velocity instead of both (for either form).
"""
from __future__ import annotations

import numpy as np


def damping_factor(s, *, length: float, beta: float):
    """``f(s) = 1 - exp(-beta (L_d - s))`` for ``0 <= s <= L_d`` (thesis eq. 3.28), 1 outside."""
    s = np.asarray(s, float)
    inside = (s >= 0.0) & (s <= length)
    return np.where(inside, 1.0 - np.exp(-beta * (length - np.clip(s, 0.0, length))), 1.0)


def damping_rate(s, *, length: float, sigma_max: float, power: float = 2.0):
    """Sponge rate ``sigma(s) = sigma_max (s/L_d)^n`` (1/s) for ``0 <= s <= L_d``, 0 outside
    (Israeli & Orszag 1981): 0 at the start line, with zero slope there for n > 1."""
    s = np.asarray(s, float)
    inside = (s >= 0.0) & (s <= length)
    return np.where(inside, sigma_max * (np.clip(s, 0.0, length) / length) ** power, 0.0)


class AbsorbingZones:
    """The absorbing zones of a case, located from the walls' x extent."""

    def __init__(self, zones, x_min: float, x_max: float):
        self.zones = []
        for z in zones:
            start, direction = (x_max - z.length, 1.0) if z.side == "right" else (x_min + z.length, -1.0)
            self.zones.append((start, direction, z))

    def damp(self, x: np.ndarray, u: np.ndarray, dt: float) -> None:
        """Damp the velocities ``u`` of the fluid particles at ``x`` over a step dt (in place):
        by f, or f^(dt/T) (form thesis), or by exp(-sigma dt) (form sponge)."""
        for x0, direction, z in self.zones:
            s = direction * (x[:, 0] - x0)
            sel = np.flatnonzero(s >= 0.0)
            if not sel.size:
                continue
            if getattr(z, "form", "thesis") == "sponge":
                f = np.exp(-damping_rate(s[sel], length=z.length, sigma_max=z.sigma_max,
                                         power=z.power) * dt)
            else:
                f = damping_factor(s[sel], length=z.length, beta=z.beta)
                if z.period is not None:
                    f = f ** (dt / z.period)
            comp = getattr(z, "components", "both")
            if comp == "both":
                u[sel] *= f[:, None]
            else:
                u[sel, 0 if comp == "horizontal" else 1] *= f
