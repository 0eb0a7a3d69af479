"""Walls, dummy layers and fluid lattices."""
import numpy as np

from ispher.engine import operators as ops
from ispher.engine.kernel import kernel_norm
from ispher.engine.neighbours import build_neighbour_list
from ispher.geometry.build import build
from ispher.geometry.walls import build_walls, signed_side
from ispher.particles import DUMMY, FLUID, WALL


def test_wall_particles_half_a_spacing_behind_the_line_and_dummies_fill_support():
    d = 0.01
    lines = [("tank", np.array([[0, 0.3], [0, 0], [0.5, 0], [0.5, 0.3]]))]
    w = build_walls(lines, spacing=d, n_layers=3)
    side_w = signed_side(w.x_wall, lines)
    assert np.allclose(side_w, -0.5 * d, atol=1e-12)
    side_d = signed_side(w.x_dummy, lines)
    straight = (w.x_dummy[:, 1] > 0) & (w.x_dummy[:, 0] > 0) | (w.x_dummy[:, 1] > 0) & (w.x_dummy[:, 0] < 0.5)
    assert (side_d < -0.5 * d).all()  # corner dummies: Euclidean distance to the vertex
    assert np.allclose(np.sort(np.unique(np.round(side_d[straight] / d, 9))), [-3.5, -2.5, -1.5])
    # no two particles closer than half a spacing; corner squares are filled
    from scipy.spatial import cKDTree
    allp = np.concatenate([w.x_wall, w.x_dummy])
    assert not cKDTree(allp).query_pairs(0.5 * d)
    corner = (allp[:, 0] < 0) & (allp[:, 1] < 0)
    assert corner.sum() == 16  # 4 x 4 block below-left of the corner
    # normals point into the fluid
    assert np.allclose(np.linalg.norm(w.normal, axis=1), 1.0)
    left = w.x_wall[:, 0] < 0
    assert np.allclose(w.normal[left], [1, 0])


def test_sloped_wall_dummies_stay_behind_the_line():
    d = 0.02
    lines = [("beach", np.array([[0, 0.5], [0, 0], [2, 0], [4, 0.2], [4, 0.6]]))]
    w = build_walls(lines, spacing=d, n_layers=3)
    assert (signed_side(w.x_dummy, lines) < -0.25 * d).all()
    side_w = signed_side(w.x_wall, lines)
    # half a (segment-adjusted, L/round(L/D_w)) spacing behind the line, a little less next to a concave vertex
    assert (side_w >= -0.51 * d).all() and (side_w < -0.25 * d).all()


def test_scene_at_rest_has_reference_density_in_water_and_on_submerged_walls(make_tank):
    case = make_tank(d0=0.02)
    P, scene = build(case)
    assert (P.kind[:P.n_fluid] == FLUID).all() and (P.kind[P.n_fluid:P.n_centre] == WALL).all()
    assert (P.kind[P.n_centre:] == DUMMY).all()
    h = scene.h
    off, idx = build_neighbour_list(P.x, P.n_centre, 2 * h)
    rho = ops.summation_density(P.x, P.mass, P.n_centre, off, idx, h, kernel_norm(h))
    depth = 0.4
    deep = P.x[:P.n_centre, 1] < depth - 3 * h  # full support below the surface
    assert np.allclose(rho[deep], 1000.0, rtol=1e-9)
    # every dummy copies the pressure of its nearest wall particle
    from scipy.spatial import cKDTree
    wall_of = P.wall_of[P.n_wall:]
    dist = np.linalg.norm(P.x[P.n_centre:] - P.x[wall_of], axis=1)
    nearest, _ = cKDTree(P.x[P.n_fluid:P.n_centre]).query(P.x[P.n_centre:])
    assert np.allclose(dist, nearest)


def test_probe_interpolates_between_the_two_nearest_wall_particles(make_tank):
    P, scene = build(make_tank(d0=0.02))
    pr = scene.probes[0]
    assert np.isclose(pr.weight.sum(), 1.0) and len(pr.wall_index) == 2
    assert (P.kind[pr.wall_index] == WALL).all()
    assert np.linalg.norm(P.x[pr.wall_index] - np.array([0.2, 0.0]), axis=1).max() < 0.02


def test_wall_contact_puts_particles_back_at_the_contact_distance(make_tank):
    """A particle pushed into the floor is put back at the contact distance and loses its
    velocity into the wall; particles farther away are untouched."""
    case = make_tank(d0=0.02, width=0.2, depth=0.1)
    P, scene = build(case)
    nf = P.n_fluid
    x, u = P.x.copy(), np.zeros_like(P.x)
    bottom = np.flatnonzero(np.isclose(x[:nf, 1], 0.01))  # first row, half a spacing above the floor
    a, b = bottom[len(bottom) // 2], bottom[len(bottom) // 2 + 1]
    x[a, 1] = -0.004      # behind the floor line (y = 0)
    u[a] = [0.3, -1.0]    # moving into the floor
    u[b] = [0.3, -1.0]    # same velocity but at its lattice place: not touched
    offsets, indices = build_neighbour_list(x, P.n_centre, 2.0 * scene.h + 0.3 * scene.spacing)
    before = x.copy()
    hit = ops.wall_contact(x, u, nf, offsets, indices, P.wall_of, P.wall_normal, P.wall_normal2,
                           0.5 * scene.wall_spacing, 0.25 * scene.spacing)
    assert hit[a] == 1 and hit.sum() == 1
    assert np.isclose(x[a, 1], 0.25 * scene.spacing) and np.isclose(x[a, 0], before[a, 0])
    assert np.allclose(u[a], [0.3, 0.0])  # the tangential velocity is kept
    assert np.allclose(u[b], [0.3, -1.0]) and np.allclose(np.delete(x, a, 0), np.delete(before, a, 0))


def test_a_submerged_step_corner_leaves_the_lattice_alone_and_holds_at_rest():
    """A convex corner (the top of a submerged step): the corner wall particle stands for both
    segments, and no fluid particle at its lattice place beside or above it is in contact or
    behind a wall; water at rest around the step stays at rest (before the fix the particle
    beside the face was measured against the top, pushed up into its neighbour: 1.5 MPa)."""
    from ispher.case import case_from_dict
    from ispher.simulation import Simulation

    d0 = 0.04
    data = {"name": "step", "particles": {"spacing": d0},
            "geometry": {"walls": [{"name": "flume", "points": [[0.0, 1.2], [0.0, 0.4], [1.0, 0.4], [1.0, 0.0],
                                                                 [2.0, 0.0], [2.0, 1.2]]}],
                         "fluid_blocks": [{"origin": [0.0, 0.4], "size": [1.0, 0.4]},
                                          {"origin": [1.0, 0.0], "size": [1.0, 0.8]}]},
            "ppe": {"alpha": 0.05}, "time": {"end": 0.3}, "output": {"format": "none"}}
    case = case_from_dict(data, source="<step>")
    P, scene = build(case)
    nf = P.n_fluid
    corner = np.flatnonzero(np.linalg.norm(P.x[nf:P.n_centre] - [0.98, 0.38], axis=1) < 1e-9)
    assert corner.size == 1
    n1, n2 = P.wall_normal[corner[0]], P.wall_normal2[corner[0]]
    assert abs(n1 @ n2) < 1e-9 and np.allclose(np.sort(n1 + n2), [1.0, 1.0])  # up and right
    x, u = P.x.copy(), np.zeros_like(P.x)
    offsets, indices = build_neighbour_list(x, P.n_centre, 2.0 * scene.h + 0.3 * scene.spacing)
    hit = ops.wall_contact(x, u, nf, offsets, indices, P.wall_of, P.wall_normal, P.wall_normal2,
                           0.5 * scene.wall_spacing, 0.25 * scene.spacing)
    assert hit.sum() == 0 and np.array_equal(x, P.x)
    side = _wall_side(x, P, scene, offsets, indices)
    assert side.min() > 0.0
    # two particles pushed behind the step's faces read negative, the others are untouched; each side is
    # the distance along the normal(s) of the wall particle of the nearest boundary particle (numpy)
    rows = [int(np.argmin(np.linalg.norm(x[:nf] - p, axis=1))) for p in ([0.5, 0.42], [1.02, 0.2])]
    x[rows[0]] = [0.5, 0.37]   # behind the upper floor's wall particles (y = 0.38)
    x[rows[1]] = [0.97, 0.2]   # behind the step face's wall particles (x = 0.98)
    side = _wall_side(x, P, scene, offsets, indices)
    assert np.all(side[rows] < 0.0) and np.delete(side, rows).min() > 0.0
    for a in range(nf):
        lst = indices[offsets[a]:offsets[a + 1]]
        bnd = lst[lst >= nf]
        if bnd.size == 0:
            assert side[a] == np.inf
            continue
        b = bnd[np.argmin(np.sum((x[a] - x[bnd]) ** 2, axis=1))]
        w = P.wall_of[b - nf]
        r = x[a] - x[w]
        assert abs(side[a] - max(r @ P.wall_normal[w - nf], r @ P.wall_normal2[w - nf])) < 1e-12
    sim = Simulation(case, progress=False)
    res = sim.run()
    assert res.status == "ok", res.reason
    speed = np.linalg.norm(sim.particles.u[:nf], axis=1).max()
    assert speed < 0.01 * np.sqrt(9.81 * 0.8), speed
    assert sim.stepper.wall_contacts == 0


def test_probe_sensor_face_averages_the_wall_particles_within_its_radius(make_tank):
    d0 = 0.01
    case = make_tank(d0=d0, width=0.4, depth=0.2,
                     probes=[{"name": "point", "position": [0.4, 0.05]},
                             {"name": "face", "position": [0.4, 0.05], "radius": 0.021}])
    P, scene = build(case)
    point, face = scene.probes
    assert len(point.wall_index) == 2 and np.isclose(point.weight.sum(), 1.0)
    xs = P.x[face.wall_index]
    # right wall particles half a spacing behind x = 0.4, within 0.021 m of y = 0.05 along the wall
    assert np.allclose(xs[:, 0], 0.4 + 0.5 * d0)
    assert sorted(np.round(xs[:, 1], 6)) == [0.035, 0.045, 0.055, 0.065]
    assert np.allclose(face.weight, 0.25)


def test_jitter_displaces_only_the_fluid_within_its_bound_and_the_seed_reproduces_it(make_tank):
    """particles.jitter: an ensemble member's start. Fluid particles move by at most jitter x D0
    per coordinate, walls and dummies not at all; the same seed gives the same start, another
    seed another one, and jitter 0 (the default) the exact lattice."""
    d0, amp = 0.02, 0.01
    lattice, _ = build(make_tank(d0=d0))
    first, _ = build(make_tank(d0=d0, particles={"spacing": d0, "jitter": amp, "jitter_seed": 3}))
    again, _ = build(make_tank(d0=d0, particles={"spacing": d0, "jitter": amp, "jitter_seed": 3}))
    other, _ = build(make_tank(d0=d0, particles={"spacing": d0, "jitter": amp, "jitter_seed": 4}))
    nf = lattice.n_fluid
    assert first.n_fluid == nf and len(first.x) == len(lattice.x)
    shift = first.x[:nf] - lattice.x[:nf]
    assert np.abs(shift).max() <= amp * d0 and np.abs(shift).max() > 0.9 * amp * d0
    assert abs(shift.mean()) < 0.05 * amp * d0  # uniform in [-1, 1]: no drift of the block
    assert np.array_equal(first.x[nf:], lattice.x[nf:])
    assert np.array_equal(first.x, again.x)
    assert not np.array_equal(first.x[:nf], other.x[:nf])
    assert np.array_equal(build(make_tank(d0=d0, particles={"spacing": d0, "jitter": 0.0}))[0].x, lattice.x)


def _wall_side(x, P, scene, offsets, indices):
    """The wall side of every fluid particle, from the step's after-correction pass."""
    return ops.density_divergence_and_wall_side(x, np.zeros_like(x), P.mass, P.n_fluid, P.n_centre, offsets, indices,
                                                scene.h, kernel_norm(scene.h), P.wall_of, P.wall_normal,
                                                P.wall_normal2)[2]


def test_a_wall_of_a_fractional_number_of_cells_keeps_the_fluid_lattice():
    """A segment of 22.5 D0 (``segment_cells``): cells of exactly D0 on the fluid lattice, the end cut at
    the segment's end; a whole number keeps its equal cells; an inclined one keeps L / round(L / D0)."""
    from ispher.geometry.walls import segment_cells

    d = 0.02
    centres, lengths, step, equal = segment_cells([0.0, 0.45], [0.0, 0.0], d)  # a side wall, top down
    y = 0.45 - centres
    assert not equal and step == d
    # every cell but the top one is centred on a fluid row; the top one is [0.44, 0.45]
    assert np.allclose(np.sort(y), np.r_[(np.arange(22) + 0.5) * d, 0.445])
    assert np.isclose(lengths.sum(), 0.45) and np.isclose(lengths.min(), 0.5 * d)
    # a short end cell (under D0/2) merges into its neighbour
    centres, lengths, _, _ = segment_cells([0.0, 0.0], [0.405, 0.0], d)
    assert len(centres) == 20 and np.isclose(lengths[-1], 1.25 * d) and np.allclose(lengths[:-1], d)
    # phase: a block origin at x = 0.013 puts the cells' edges on 0.013 + i D0
    centres, _, _, _ = segment_cells([0.0, 0.0], [0.405, 0.0], d, phase=(0.013, 0.0))
    assert np.allclose(centres[1:-1] - 0.013, (np.arange(1, len(centres) - 1) - 0.5) * d)
    centres, lengths, step, equal = segment_cells([0.0, 0.0], [0.4, 0.0], d)
    assert equal and len(centres) == 20 and step == 0.4 / 20
    centres, lengths, step, equal = segment_cells([0.0, 0.0], [0.3, 0.2], d)
    assert equal and len(centres) == round(np.hypot(0.3, 0.2) / d)


def test_water_at_rest_beside_a_wall_of_a_fractional_number_of_cells_stays_at_rest():
    """The tank at rest with side walls of 22.5 D0 (0.45 m at D0 = 0.02 m): before the lattice-phase
    cells, its wall particles stood up to D0/2 between the water's rows and the first 7 steps reached
    0.65 m/s; now it holds as the 0.46 m tank does (1 % of sqrt(g H) allowed)."""
    from conftest import tank_case
    from ispher.case import case_from_dict
    from ispher.simulation import Simulation

    speeds = []
    for height in (0.45, 0.46):
        data = tank_case(d0=0.02, width=0.4, depth=0.3, end=0.05)
        data["geometry"]["tank"]["height"] = height
        sim = Simulation(case_from_dict(data, source="<tank>"), progress=False)
        assert sim.run().status == "ok"
        speeds.append(max(sim.diag["v_max"]))
    assert speeds[0] < 0.01 * np.sqrt(9.81 * 0.3), speeds
    assert speeds[0] < 2.0 * speeds[1], speeds
