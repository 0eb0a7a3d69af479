"""The active absorbing wall (issue 4): its velocity laws, its controller, its case keys, its run.

The laws are checked against their equations; the controller, fed the elevation of a
solitary wave at the moving wall, must move the wall by the wave's volume over the depth;
the coarse SPH run must send back much less than the same wall held still.
"""
import math

import numpy as np
import pytest

from ispher.case import CaseError, load_case
from ispher.simulation import Simulation
from ispher.waves.absorber import ActiveAbsorber, absorber_velocity
from ispher.waves.solitary import celerity, wave_number

from conftest import CASES

G = 9.81
A, D = 0.03, 0.15


def test_the_laws_are_the_shallow_water_and_permanent_wave_velocities():
    eta = 0.02
    assert math.isclose(absorber_velocity(eta, depth=D, g=G, law="linear"), eta * math.sqrt(G / D))
    # mass_flux: the depth-averaged velocity c eta/(d + eta) of a permanent wave, with c = sqrt(g (d + eta));
    # at a solitary wave's crest that c is the wave's celerity sqrt(g (d + A)): Goring's paddle velocity
    crest = absorber_velocity(A, depth=D, g=G, law="mass_flux")
    assert math.isclose(crest, celerity(A, D, G) * A / (D + A), rel_tol=1e-12)
    assert absorber_velocity(-eta, depth=D, g=G, law="mass_flux") < 0.0  # a trough pulls the wall in
    with pytest.raises(ValueError, match="unknown absorber law"):
        absorber_velocity(eta, depth=D, g=G, law="quadratic")


def _solitary_at_the_wall(direction, law, *, offset=0.0, stroke=None, dt=1e-3, steps=8000):
    """The controller fed the elevation of a solitary wave at the moving wall (the reading is
    the gauge's water depth, ``offset`` its constant error); returns it after ``steps``."""
    c, k = celerity(A, D, G), wave_number(A, D)
    clock = {"t": 0.0}
    x_crest0 = -4.0 * c  # the crest 4 s before the wall's start

    def read(X):
        s = direction * X - (x_crest0 + c * clock["t"])  # the wall's distance ahead of the crest
        return D + offset + A / math.cosh(k * s) ** 2

    ab = ActiveAbsorber(depth=D, g=G, law=law, direction=direction, filter_time=0.0, stroke=stroke, read=read)
    for i in range(steps):
        clock["t"] = i * dt
        ab.advance(i * dt, dt)
    return ab


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_the_wall_makes_room_for_the_wave_volume(direction):
    """After a solitary wave has passed through it, the wall has moved away from the fluid by the
    wave's volume 2A/k over the depth, 2A/(kd) (Goring's stroke): within 5 % for mass_flux (-3.1 %
    in this set-up: the local celerity sqrt(g (d + eta)) is below the wave's on its flanks) and linear
    (+4.3 %), and it has stopped. A constant error of the gauge does not move it (the start's reading
    is the datum)."""
    S = 2.0 * A / (wave_number(A, D) * D)
    for law in ("mass_flux", "linear"):
        ab = _solitary_at_the_wall(direction, law)
        assert abs(direction * ab.X - S) < 0.05 * S, (law, ab.X, S)
        assert abs(ab.V) < 1e-3 * math.sqrt(G * D)
    shifted = _solitary_at_the_wall(direction, "mass_flux", offset=0.004)
    assert abs(shifted.X - _solitary_at_the_wall(direction, "mass_flux").X) < 1e-3 * S


def test_the_wall_stops_at_its_stroke_and_its_state_round_trips():
    ab = _solitary_at_the_wall(1.0, "mass_flux", stroke=0.05)
    assert ab.X == 0.05 and ab.V == 0.0 and ab.stopped_at is not None and ab.X_max == 0.05
    other = ActiveAbsorber(depth=D, g=G, law="mass_flux", direction=1.0, filter_time=0.01, stroke=0.05,
                           read=lambda X: D)
    other.restore(ab.state())
    assert (other.X, other.V, other.eta, other.datum, other.stopped_at, other.X_max) == \
        (ab.X, ab.V, ab.eta, ab.datum, ab.stopped_at, ab.X_max)
    fresh = ActiveAbsorber(depth=D, g=G, law="linear", direction=1.0, filter_time=0.0, stroke=None,
                           read=lambda X: D)
    other.restore(fresh.state())  # no reading yet: the datum stays unset
    assert other.datum is None and other.stopped_at is None


def test_absorber_keys_checked():
    def problems(sets):
        with pytest.raises(CaseError) as info:
            load_case(CASES / "solitary_absorbing_wall.yaml", overrides=sets)
        return info.value.problems

    probs = problems(["waves.absorber.wall=nowhere"])
    assert any("waves.absorber.wall = 'nowhere'" in p and "no such wall" in p for p in probs), probs
    probs = problems(["waves.absorber.wall=paddle"])
    assert any("already the paddle" in p for p in probs), probs
    probs = problems(["geometry.walls.1.points=[[2.8, 0.0], [2.9, 0.3]]"])
    assert any("not one vertical segment" in p for p in probs), probs
    probs = problems(["waves.absorber.law=active"])
    assert any("waves.absorber.law" in p and "'linear'" in p for p in probs), probs
    probs = problems(["waves.absorber.filter_time=-1"])
    assert any("waves.absorber.filter_time = -1" in p for p in probs), probs


def _reflection(sets):
    """The coarse absorbing-wall case: the largest elevation at G_ref after the incident wave has
    gone (what came back), the incident crest, and the run."""
    case = load_case(CASES / "solitary_absorbing_wall.yaml", overrides=[
        "particles.spacing=0.025", "time.end=4.6", "output.format=none"] + sets)
    sim = Simulation(case, progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    t, eta = np.asarray(sim.series["t"]), np.asarray(sim.series["G_ref"])
    c, k = celerity(A, D, G), wave_number(A, D)
    # the incident crest: the highest sample before anything can have come back from the wall 8 d on
    # (the echo of a fixed wall may come back higher than the incident crest: the coarse wave's own gain)
    arrival = t[int(np.argmax(eta > 0.5 * A))]
    i = int(np.argmax(np.where(t < arrival + 8.0 * D / c, eta, -np.inf)))
    later = t > t[i] + 3.0 / (k * c)  # the incident wave is below 1 % of A
    return eta[later].max(), eta[i], sim


def test_the_absorbing_wall_sends_back_far_less_than_a_fixed_wall():
    """D0 = d/6, the wall 8 d after G_ref, to 4.6 s (the fixed wall's echo passes G_ref by 4.2 s).
    Held still (waves.absorber: null), the wall sends the crest back: G_ref's later record reaches
    the incident height (measured: 0.94 of it in session 17; 1.10 in session 18's environment, numpy 2.4.6
    and scipy 1.17.1, where the paddle cases' state differs from session 17's in the last bits with
    the same code). Moving, what comes back is under a fifth of that
    (measured: 0.09), the wall moved by the wave's volume over the depth (within 10 % of 2A/(kd);
    measured -1.9 %), and no particle crossed it.
    (The validation at d/10 with a reference run: tools/validate_solitary.py --reflection --absorber.)"""
    back_fixed, crest_fixed, _ = _reflection(["waves.absorber=null"])
    back, crest, sim = _reflection([])
    assert back_fixed > 0.8 * crest_fixed
    assert back < 0.2 * back_fixed, (back, back_fixed)
    S = 2.0 * A / (wave_number(A, D) * D)
    assert abs(sim.stepper.waves.absorber.X - S) < 0.1 * S
    assert sim.stepper.wall_crossings == 0


def test_a_resumed_run_moves_the_absorbing_wall_as_the_uninterrupted_one(tmp_path):
    """The controller's state (datum, filtered elevation, X, V) is in the checkpoint: interrupted and
    resumed, the run ends with the wall where the uninterrupted run has it, to round-off."""
    def case():
        return load_case(CASES / "solitary_absorbing_wall.yaml", overrides=[
            "particles.spacing=0.03", "time.end=0.3", "output.format=none"])

    full = Simulation(case(), out_dir=tmp_path / "full", progress=False)
    assert full.run().status == "ok"

    def stop_midway(sim, _):
        if sim.t >= 0.15:
            sim._stop_requested = True

    part = Simulation(case(), out_dir=tmp_path / "part", progress=False, checkpoint_every=0.1)
    assert part.run(on_step=[stop_midway]).summary["guard"] == "interrupted"
    resumed = Simulation(case(), out_dir=tmp_path / "part", progress=False, resume=True)
    assert resumed.run().status == "ok"
    a, b = full.stepper.waves.absorber, resumed.stepper.waves.absorber
    assert a.X != 0.0 and a.datum == b.datum
    assert math.isclose(a.X, b.X, rel_tol=1e-9, abs_tol=1e-15) and math.isclose(a.V, b.V, rel_tol=1e-9, abs_tol=1e-15)
    np.testing.assert_allclose(resumed.particles.x, full.particles.x, rtol=0, atol=1e-12)


def test_an_absorbing_wall_on_the_left_retreats_to_minus_x():
    """The mirror image: a stacked solitary wave running left into an absorbing wall whose fluid lies on
    its +x side (points going down). The wall moves to -x, by about the wave's volume over the depth
    (the stacked start's wave is rougher than the paddle's: within 25 %; measured -14.6 % at D0 = d/6, to 3 s),
    and no particle crosses it."""
    from ispher.case import case_from_dict

    data = {
        "name": "absorber_left", "particles": {"spacing": 0.025},
        "geometry": {"tank": {"length": 3.4, "height": 0.3},
                     "walls": [{"name": "absorber", "points": [[0.6, 0.3], [0.6, 0.0]]}],
                     "fluid_blocks": [{"origin": [0.6, 0.0], "size": [2.8, 0.15]}]},
        "waves": {"solitary": {"amplitude": A, "depth": D, "crest_x": 2.4, "direction": "left"},
                  "absorber": {"wall": "absorber", "depth": D, "stroke": 0.45}},
        "time": {"end": 3.0}, "output": {"format": "none"},
    }
    sim = Simulation(case_from_dict(data, source="<test>"), progress=False)
    assert sim.run().status == "ok"
    S = 2.0 * A / (wave_number(A, D) * D)
    ab = sim.stepper.waves.absorber
    assert ab.direction == -1.0 and abs(-ab.X - S) < 0.25 * S, (ab.X, S)
    assert sim.stepper.wall_crossings == 0


def test_the_wall_stops_short_of_the_wall_behind_it():
    """With no stroke given the wall may travel the room behind it to the nearest other wall on its dry
    side, less its dummy layers (0.6 m of tank behind it, 3 dummy layers and the wall layer at D_w =
    0.015 m, half a spacing of gap: 0.54 m); a larger stroke is cut to that. The floor it stands on does
    not count; a slope rising behind it does, from where it enters the wall's height."""
    from ispher.waves import room_behind

    for sets, stroke in (([], 0.45), (["waves.absorber.stroke=null"], 0.54), (["waves.absorber.stroke=2"], 0.54)):
        case = load_case(CASES / "solitary_absorbing_wall.yaml", overrides=sets + ["time.end=0.01"])
        assert math.isclose(Simulation(case, progress=False).stepper.waves.absorber.stroke, stroke, rel_tol=1e-12)
    wall = ("absorber", [[2.8, 0.0], [2.8, 0.3]])
    beach = ("beach", [[0.0, 0.0], [3.0, 0.0], [4.0, 0.5]])
    assert math.isclose(room_behind([wall, beach], 0, 2.8, 1.0, 0.0, 0.3), 0.2)
    assert room_behind([wall, beach], 0, 2.8, -1.0, 0.0, 0.3) == math.inf  # nothing on its -x side but the floor
    left = ("tank", [[0.0, 0.3], [0.0, 0.0], [4.0, 0.0]])
    assert math.isclose(room_behind([wall, left], 0, 2.8, -1.0, 0.0, 0.3), 2.8)
