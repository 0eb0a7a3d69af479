"""tools/validate_house.py's first-impact measure, on a force record whose peaks are known.

The thesis tabulates the house's first-impact force (thesis 4.3, table of F/(rho g d^2) at -R/4 ... 3R/4);
the tool reads it as the peak of running means of F_house in the 2 s from the wave's arrival. A record of
still water (0.005), then a triangular impact of 1 s base and height 0.4 from t = 10 s with a 5 ms spike of 3
on it, and a splash of 0.6 at t = 14 s (outside the window): the running means of a triangle are known in
closed form, the spike sets the raw peak, and the splash must be reported as later, not as the impact."""
import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))


def record():
    t = np.arange(0.0, 16.0, 1e-3)
    f = np.full_like(t, 0.005)
    f += np.clip(0.4 * (1.0 - np.abs(t - 10.5) / 0.5), 0.0, None)  # apex 0.4 at 10.5 s, base [10, 11] s
    f[(t >= 10.3) & (t < 10.305)] = 3.0  # a 5 ms spike
    f += np.clip(0.6 * (1.0 - np.abs(t - 14.0) / 0.05), 0.0, None)  # splash landing, 2.5 s after the window
    return t, f


def triangle_mean_peak(height, half_base, width):
    """The largest centred running mean of width ``width`` of a triangle (``width <= 2 half_base``)."""
    a = width / 2.0
    return height * (1.0 - a / (2.0 * half_base))


def test_first_impact_reads_the_window_after_the_arrival_and_keeps_the_splash_apart():
    from validate_house import first_impact

    t, f = record()
    hit = first_impact(t, f)
    assert hit["still"] == pytest.approx(0.005, abs=1e-9)
    # the 0.1 s mean rises 0.02 above still water when the triangle (and the spike's share) have built it up
    assert 10.0 < hit["t0"] < 10.2
    assert hit["raw"] == pytest.approx((10.3, 3.0), abs=5e-3)  # the spike (it replaces the triangle there)
    # the 0.5 and 1 s means: the triangle's mean (closed form) plus the spike's share 2.76 * 5 ms / width,
    # at most; the 0.1 s mean is set by the spike's window
    for w in (0.5, 1.0):
        value = hit["means"][w][1]
        tri = 0.005 + triangle_mean_peak(0.4, 0.5, w)
        assert tri - 1e-3 < value <= tri + 2.76 * 0.005 / w + 1e-3, (w, value, tri)
    assert hit["means"][0.1][1] > hit["means"][0.5][1] > hit["means"][1.0][1]
    assert hit["means"][0.1][1] < 0.6  # the splash is not in the window
    t_later, later = hit["later"]
    assert t_later == pytest.approx(14.0, abs=0.01)
    assert later == pytest.approx(0.005 + triangle_mean_peak(0.6, 0.05, 0.1), rel=1e-2)


def test_first_impact_of_a_record_that_never_rises_is_none():
    from validate_house import first_impact

    t = np.arange(0.0, 5.0, 1e-3)
    assert first_impact(t, np.full_like(t, 0.005) + 0.01 * np.sin(7.0 * t)) is None
