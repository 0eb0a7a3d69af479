"""The Pareto front of (cost, error) points: the members no other member beats on both.

A point *dominates* another when it is no worse in both coordinates and strictly better
in at least one. The front is the set of points no point dominates, so two members with
equal cost and equal error are both on it (neither dominates the other), while of two
with equal cost the more accurate one dominates. Points without a value (a failed
member, an error that could not be measured, a NaN) are never on the front and dominate
nothing.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["pareto_front"]


def _usable(point) -> bool:
    return point is not None and all(v is not None and math.isfinite(v) for v in point)


def pareto_front(points: Sequence[tuple[float, float] | None]) -> list[bool]:
    """For each (cost, error) point: is it on the front? (O(n^2); studies have tens of members.)"""
    usable = [_usable(p) for p in points]
    front = []
    for i, p in enumerate(points):
        if not usable[i]:
            front.append(False)
            continue
        dominated = any(usable[j] and q[0] <= p[0] and q[1] <= p[1] and (q[0] < p[0] or q[1] < p[1])
                        for j, q in enumerate(points) if j != i)
        front.append(not dominated)
    return front
