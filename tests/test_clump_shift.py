"""alpha = 0 has no density term: a clump (two particles 0.5 D0 apart) is separated only by the
shift, and ``shifting.clump`` shifts such particles harder (alpha = 0 only). Without it the
Hu & Kashiwagi dam break at D0 = 0.004 m and alpha = 0 blew up at 0.80 s in a clump at 0.48-0.65 D0
spacing (docs/validation.md); with it that run completes 1 s."""
import numpy as np
import pytest

D0 = 0.04


def _closest_after(make_tank, alpha, clump, steps=20):
    from ispher.simulation import Simulation

    # the tank is at rest: without shifting.at_rest = 0 the rest shift (0.08 in all) would separate the pair too
    case = make_tank(d0=D0, alpha=alpha, end=1.0, shifting={"clump": clump, "at_rest": 0.0})
    sim = Simulation(case, out_dir=None, progress=False)
    P, nf = sim.particles, sim.particles.n_fluid
    x = P.x[:nf]
    # an interior particle moved to 0.5 D0 from its right-hand neighbour
    centre = np.argmin(np.hypot(x[:, 0] - 0.2 + D0 / 2, x[:, 1] - 0.2 + D0 / 2))
    P.x[centre, 0] += 0.5 * D0
    for _ in range(steps):
        sim.stepper.advance(sim.dt)
    d = np.hypot(*(P.x[:nf, None, :] - P.x[None, centre, :]).T)
    d = d.ravel()
    return np.sort(d)[1] / D0  # nearest neighbour of the moved particle


def test_the_clump_shift_separates_a_close_pair_at_alpha_zero(make_tank):
    without = _closest_after(make_tank, 0.0, 0.0)
    with_clump = _closest_after(make_tank, 0.0, 0.1)
    assert with_clump > without + 0.05
    assert with_clump > 0.6


def test_the_clump_shift_is_off_for_alpha_above_zero(make_tank):
    assert _closest_after(make_tank, 0.05, 0.1) == pytest.approx(_closest_after(make_tank, 0.05, 0.0), abs=1e-12)


def test_strain_rate_of_the_strain_scaled_shift_is_exact_for_a_linear_flow(make_tank):
    """``shifting.velocity_scale: strain`` scales the shift by |S| = sqrt(2 S_ij S_ij): for
    u = (gamma y, 0) that is gamma, for a solid rotation 0 and for a uniform stream 0 (Galilean
    invariant, where the |u|-scaled shift is not), at every particle with a full support."""
    from ispher.engine.neighbours import build_neighbour_list
    from ispher.simulation import Simulation

    sim = Simulation(make_tank(d0=D0, end=1.0), out_dir=None, progress=False)
    st, P = sim.stepper, sim.particles
    nf, nc = P.n_fluid, P.n_centre
    offsets, indices = build_neighbour_list(P.x, nc, 2.0 * st.h)
    y = P.x[:, 1] - 0.2
    x = P.x[:, 0] - 0.2
    inner = (np.abs(x[:nf]) < 0.1) & (np.abs(y[:nf]) < 0.1)
    for field, expect in ((np.column_stack([0.3 * y, 0 * y]), 0.3), (np.column_stack([-y, x]) * 0.5, 0.0),
                          (np.column_stack([0 * y + 2.0, 0 * y - 1.0]), 0.0)):
        u = np.zeros_like(P.u)
        u[:nc] = field[:nc]
        s = st._strain_rate(P.x, u, offsets, indices)
        assert s.shape == (nf,)
        np.testing.assert_allclose(s[inner], expect, atol=1e-9)
