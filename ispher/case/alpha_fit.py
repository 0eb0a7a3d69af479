"""``ppe.alpha: auto``: the mixed-source weight α from the flow's height-to-length ratio (thesis 4.6).

The thesis relates α of eq. 4.1 to H/L, H the dam (water column) height or the wave
height and L the horizontal run from the dam to the wall or the length of the slope
over which the wave deforms; α falls as H/L grows (a more violent flow needs less of
the density-invariant term). It fits a hyperbola to five calibrated scenes (its
figure 4.28, correlation 0.9248) but gives neither the coefficients nor every α. The
points it states are H/L = 0.02 -> 0.55 (solitary run-up on a 1:20 beach, "0.50-0.55"),
0.24 -> 0.05 (Hu & Kashiwagi dam break) and 0.67 -> 0.03 (Lee et al. 2011 dam break).
The hyperbola here, ``α = A / (H/L) + B``, is the least-squares fit through those three
(it gives 0.550, 0.055, 0.026 there). It is a starting guess, as the thesis says;
``ispher calibrate`` against a measured peak is how the thesis found each α.
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["THESIS_POINTS", "FIT_A", "FIT_B", "AlphaEstimate", "alpha_from_height_length"]

#: (H/L, α) that thesis 4.6 states
THESIS_POINTS = ((0.02, 0.55), (0.24, 0.05), (0.67, 0.03))
#: least-squares coefficients of α = FIT_A / (H/L) + FIT_B through THESIS_POINTS
FIT_A = 0.0108039
FIT_B = 0.0095554


@dataclass(frozen=True)
class AlphaEstimate:
    value: float
    ratio: float
    source: str


def alpha_from_height_length(height: float, length: float) -> AlphaEstimate:
    """α from H/L by the hyperbola of thesis 4.6 (fig. 4.28), clipped to 0..1.

    ``source`` says where the number came from, for the resolved case file: the fit, the
    ratio, and whether H/L lies outside the range of the thesis's points (extrapolated)
    or the fit was clipped.
    """
    if not (height > 0 and length > 0):
        raise ValueError(f"height and length must be > 0 (got {height!r}, {length!r})")
    ratio = height / length
    raw = FIT_A / ratio + FIT_B
    value = min(1.0, max(0.0, raw))
    value = float(f"{value:.4g}")
    lo, hi = THESIS_POINTS[0][0], THESIS_POINTS[-1][0]
    notes = []
    if not lo <= ratio <= hi:
        notes.append(f"extrapolated: the thesis's points span H/L = {lo:g}..{hi:g}")
    if raw > 1.0:
        notes.append(f"clipped from {raw:.4g} to 1")
    source = (f"auto: thesis 4.6 hyperbola alpha = {FIT_A:g} / (H/L) + {FIT_B:g} at H/L = {height:g} m / "
              f"{length:g} m = {ratio:.4g}" + "".join(f"; {n}" for n in notes))
    return AlphaEstimate(value, ratio, source)
