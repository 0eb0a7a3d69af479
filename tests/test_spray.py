"""Spray: a droplet too small for a kernel support flies ballistically (``free_surface.spray_support``).

A 3 x 3 block of particles released at rest 0.3 m above the floor: its centre particle has 8
neighbours within 2h, its edges 5 and its corners 3 (a full support has 20), so every particle
is spray: flagged surface, P = 0, and falling at exactly g t with the droplet's shape kept.
Without the rule the ghost model (built for a flat half-plane) gives the droplet pressures and
internal motion."""
import numpy as np
import pytest

from conftest import tank_case

G = 9.81


def _drop(tmp_path, spray_support):
    from ispher.case import case_from_dict
    from ispher.simulation import Simulation

    d0 = 0.02
    data = tank_case(d0=d0, end=0.06, geometry={"fluid_blocks": [{"origin": [0.17, 0.3], "size": [3 * d0, 3 * d0]}]})
    case = case_from_dict(data, source="<droplet>", overrides=[f"free_surface.spray_support={spray_support}"])
    sim = Simulation(case, out_dir=tmp_path, progress=False)
    x0 = sim.particles.x[: sim.particles.n_fluid].copy()
    assert sim.run().status == "ok"
    return sim, x0


def test_a_droplet_flies_ballistically(tmp_path):
    sim, x0 = _drop(tmp_path, 0.5)
    P, nf = sim.particles, sim.particles.n_fluid
    t = sim.t
    assert nf == 9
    assert np.all(P.free_surface[:nf])
    assert np.all(P.p[:nf] == 0.0)
    assert np.abs(P.u[:nf, 0]).max() < 1e-12
    assert P.u[:nf, 1] == pytest.approx(-G * t, rel=1e-9)
    # the droplet keeps its shape: every particle has fallen by the same distance
    drop = (x0 - P.x[:nf])[:, 1]
    assert drop.max() - drop.min() < 1e-9
    assert drop.mean() == pytest.approx(0.5 * G * t * t, rel=0.02)  # trapezoidal positions


def test_without_the_spray_rule_the_droplet_has_pressure(tmp_path):
    sim, _ = _drop(tmp_path, 0.0)
    P, nf = sim.particles, sim.particles.n_fluid
    assert np.abs(P.p[:nf]).max() > 0.0
