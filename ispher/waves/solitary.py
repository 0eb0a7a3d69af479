"""Initial solitary wave: a pile of particles shaped to the first-order profile (thesis 3.6.3).

Monaghan & Kos (1999) and Shao & Lo (2003) stack particles above the still water so
that the surface follows eq. (3.23) and give the particles under it the velocity of
eq. (3.26); the thesis uses this start for its beach-house (4.3) and Robertson (5.3)
scenes. The stacked surface is a staircase of D0 steps; it smooths within a few steps
(thesis, after Monaghan & Kos), which :mod:`tools.validate_solitary` measures.
"""
from __future__ import annotations

import math

import numpy as np


def wave_number(amplitude: float, depth: float) -> float:
    """``k = sqrt(3 A / (4 d^3))`` (1/m), thesis eq. 3.23 (Lee et al. 1982)."""
    return math.sqrt(3.0 * amplitude / (4.0 * depth**3))


def celerity(amplitude: float, depth: float, g: float) -> float:
    """``c = sqrt(g (d + A))`` (m/s), thesis eq. 3.24."""
    return math.sqrt(g * (depth + amplitude))


def elevation(x, *, amplitude: float, depth: float, crest_x: float):
    """``eta = A sech^2(k (x - x0))`` (m) at time 0, thesis eq. 3.23 (Lee et al. 1982)."""
    k = wave_number(amplitude, depth)
    return amplitude / np.cosh(k * (np.asarray(x, float) - crest_x)) ** 2


def stack_particles(x_fluid: np.ndarray, *, amplitude: float, depth: float, crest_x: float,
                    bed: float, spacing: float) -> np.ndarray:
    """New particle centres piled on the top row of the still water (thesis 3.6.3, fig. 3.6).

    The still-water lattice's top row sits near ``bed + depth - D0/2`` (exactly there when
    the depth is a multiple of D0; a block's height is rounded to whole rows otherwise);
    above each of its particles ``round(eta(x) / D0)`` particles are added at
    ``y_top + (j + 1) D0``, continuing the lattice, so each column holds the volume of the
    sech^2 profile to within half a particle (Monaghan & Kos 1999; Shao & Lo 2003).
    """
    level = bed + depth
    rows = np.unique(np.round(x_fluid[:, 1] / (0.01 * spacing)))  # lattice rows, to D0/100
    y_top = 0.01 * spacing * rows[np.argmin(np.abs(0.01 * spacing * rows - (level - 0.5 * spacing)))]
    top = x_fluid[np.abs(x_fluid[:, 1] - y_top) < 0.25 * spacing]
    eta = elevation(top[:, 0], amplitude=amplitude, depth=depth, crest_x=crest_x)
    count = np.rint(eta / spacing).astype(np.int64)
    xs = np.repeat(top[:, 0], count)
    j = np.concatenate([np.arange(c) for c in count]) if count.size else np.zeros(0)
    return np.column_stack([xs, y_top + (j + 1.0) * spacing])


def initial_velocity(x: np.ndarray, *, amplitude: float, depth: float, crest_x: float, bed: float,
                     g: float, formula: str, sign: float = 1.0) -> np.ndarray:
    """Particle velocities under the initial wave, (n, 2) in m/s.

    Horizontal, uniform over the depth: ``formula = "thesis"`` gives
    ``u = eta sqrt(g/d)`` (thesis eq. 3.26, first-order shallow water, Shao & Lo 2003);
    ``"mass_flux"`` gives ``u = c eta / (d + eta)``, the depth-averaged velocity that
    carries the wave's mass flux ``c eta`` for a wave of permanent form (Goring 1978).
    Vertical from continuity with that ``u``: ``v = -(y - bed) du/dx``, zero on the bed.
    ``sign = -1`` reverses the direction of travel.
    """
    k = wave_number(amplitude, depth)
    xi = k * (x[:, 0] - crest_x)
    eta = amplitude / np.cosh(xi) ** 2
    deta = -2.0 * k * eta * np.tanh(xi)  # d eta / dx
    if formula == "thesis":
        s = math.sqrt(g / depth)
        u, du = s * eta, s * deta
    elif formula == "mass_flux":
        c = celerity(amplitude, depth, g)
        u = c * eta / (depth + eta)
        du = c * depth / (depth + eta) ** 2 * deta
    else:
        raise ValueError(f"waves.solitary.velocity = {formula!r}: expected 'thesis' or 'mass_flux'")
    return np.column_stack([sign * u, -(x[:, 1] - bed) * sign * du])
