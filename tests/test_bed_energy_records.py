"""tools/validate_porous.py's energy measure of the porous bed, on a wave whose energy is known.

A solitary wave eta = H sech^2(kappa (x - c t)) whose height falls over the bed exactly as the
finite-depth Darcy theory says (ispher.porous.wave_damping.solitary_attenuation), read at gauges
1 m apart on a still level offset by 0.5 mm: each gauge's record must give the solitary wave's
energy of its height, and the energy the theory's dissipation leaves at the measured heights must
be the record's. So a run whose wave loses only part of what its bed dissipates (docs/porous.md,
"Session 26") shows it, and a wave that follows the theory reads 1."""
import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tools"))


def test_the_energy_records_of_a_wave_that_follows_the_theory_balance_its_dissipation():
    from validate_porous import energy_rows

    from ispher.porous.properties import hydraulic_conductivity, mcdougal_permeability
    from ispher.porous.wave_damping import soliton_celerity, solitary_attenuation
    from ispher.waves.solitary import elevation

    h0 = hp = 0.4
    hi, x_bed = 0.11, 3.0
    kh = hydraulic_conductivity(mcdougal_permeability(0.0055, 0.39), 1e-6, 9.81)
    c = soliton_celerity(hi, h0)
    gauges = np.arange(4.0, 31.0)
    t = np.arange(0.0, 16.0, 0.002)
    front = x_bed + 1.0 - c * 3.0 + c * t  # the crest reaches the first gauge at 3 s
    pr = {"t": t}
    for x, ratio in zip(gauges, solitary_attenuation(gauges - x_bed, hi=hi, h0=h0, hp=hp, conductivity=kh)):
        pr[f"G{x:g}"] = 0.0005 + elevation(x - front, amplitude=hi * ratio, depth=h0, crest_x=0.0)
    rows = energy_rows(pr, x_bed, h0=h0, hp=hp, kh=kh)
    assert len(rows) == len(gauges)  # every crest passes a gauge before the record ends
    checked = 0
    for dist, height, energy, solitary, left in rows:
        assert energy == pytest.approx(solitary, rel=5e-3)  # the record's energy is the solitary wave's (0.26 %)
        if left == left and dist > 5.0:
            assert energy == pytest.approx(left, rel=5e-3), dist  # the theory's dissipation accounts for its loss (0.21 %)
            checked += 1
    assert checked >= 20
    assert rows[-1][2] < 0.8 * rows[0][2]  # the wave did lose energy (23 % by 27 m)
