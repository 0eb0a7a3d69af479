"""Material properties of a porous medium from its grain size and porosity (thesis 6.2.3).

The two empirical laws the thesis uses (PHYSICS.md "Porous media", reference/FORMULAS.md):

- intrinsic permeability, McDougal, Sulisz & Wei (1993):
  ``K_p = 1.643e-7 (d50 / d0)^1.57 n^3 / (1 - n)^2`` m^2, ``d0 = 0.01 m``;
- nonlinear (Forchheimer) resistance coefficient, Arbhabhirama & Dinoy (1973):
  ``C_f = 100 [d50 sqrt(n / K_p)]^(-3/2)``.

For n = 0.39, d50 = 0.55 cm they give K_p = 1.0245e-8 m^2 and C_f = 0.506; the thesis
quotes 1.02e-8 m^2 and 0.51 (its porous-bed case, section 6.5).
"""
from __future__ import annotations

import math

#: reference grain size of McDougal's fit, m
MCDOUGAL_D0 = 0.01


def mcdougal_permeability(d50: float, porosity: float) -> float:
    """Intrinsic permeability K_p (m^2) of McDougal et al. (1993) (thesis 6.2.3)."""
    _check(d50, porosity)
    n = porosity
    return 1.643e-7 * (d50 / MCDOUGAL_D0) ** 1.57 * n ** 3 / (1.0 - n) ** 2


def arbhabhirama_dinoy_cf(d50: float, porosity: float, permeability: float) -> float:
    """Nonlinear resistance coefficient C_f of Arbhabhirama & Dinoy (1973) (thesis 6.2.3).

    The ``sqrt(n / K_p)`` form is the one that reproduces the thesis's 0.51 (FORMULAS.md).
    """
    _check(d50, porosity)
    if not permeability > 0.0:
        raise ValueError(f"permeability must be > 0 m^2, got {permeability!r}")
    return 100.0 * (d50 * math.sqrt(porosity / permeability)) ** -1.5


def hydraulic_conductivity(permeability: float, viscosity: float, g: float) -> float:
    """``K_h = K_p g / nu`` (m/s), the Darcy conductivity of the Packwood & Peregrine (1980) theory
    (FORMULAS.md, their ``C_s = 0.4 K_h h_p / (C_0 h0)``; thesis 6.5)."""
    return permeability * g / viscosity


def forchheimer_gradient(speed: float, *, permeability: float, cf: float, porosity: float,
                         viscosity: float) -> float:
    """Steady, uniform flow of the thesis momentum equation (6.4), per unit mass (m/s^2).

    With ``du/dt = 0`` and no viscous term, (6.4) divided by n leaves the Darcy-Forchheimer law
    ``g_eff = -grad(P)/rho + g = (nu / K_p) u + (C_f n / sqrt(K_p)) |u| u``, u the apparent
    (discharge) velocity; this returns ``g_eff`` for ``u = speed`` (signed).
    """
    return (viscosity / permeability) * speed + cf * porosity / math.sqrt(permeability) * abs(speed) * speed


def forchheimer_speed(gradient: float, *, permeability: float, cf: float, porosity: float,
                      viscosity: float) -> float:
    """The apparent velocity that :func:`forchheimer_gradient` maps to ``gradient`` (its inverse)."""
    a = viscosity / permeability
    b = cf * porosity / math.sqrt(permeability)
    s = abs(gradient)
    u = (-a + math.sqrt(a * a + 4.0 * b * s)) / (2.0 * b) if b > 0.0 else s / a
    return math.copysign(u, gradient)


def _check(d50: float, porosity: float) -> None:
    if not d50 > 0.0:
        raise ValueError(f"d50 must be > 0 m, got {d50!r}")
    if not 0.0 < porosity < 1.0:
        raise ValueError(f"porosity must be in (0, 1), got {porosity!r}")
