"""Cell-linked list equals a brute-force search."""
import numpy as np

from ispher.engine import neighbours
from ispher.engine.neighbours import build_neighbour_list, cell_order, largest_displacement


def brute(x, n_centre, cutoff):
    d = np.linalg.norm(x[:n_centre, None, :] - x[None, :, :], axis=2)
    out = []
    for a in range(n_centre):
        nb = np.flatnonzero(d[a] < cutoff)
        out.append(set(nb[nb != a].tolist()))
    return out


def test_neighbour_list_equals_brute_force():
    rng = np.random.default_rng(1)
    x = rng.uniform([-0.3, 0.0], [0.7, 0.4], size=(1500, 2))
    n_centre = 1100
    cutoff = 0.037
    offsets, indices = build_neighbour_list(x, n_centre, cutoff)
    ref = brute(x, n_centre, cutoff)
    assert offsets.shape == (n_centre + 1,)
    for a in range(n_centre):
        got = indices[offsets[a]:offsets[a + 1]].tolist()
        assert len(got) == len(set(got)), "duplicate neighbour"
        assert set(got) == ref[a]


def test_crowded_centres_fall_back_to_a_second_search(monkeypatch):
    """A centre with more neighbours than the one-pass buffer holds gets the same list, in the same order."""
    rng = np.random.default_rng(4)
    x = rng.uniform([0.0, 0.0], [0.5, 0.5], size=(800, 2))
    one_pass = build_neighbour_list(x, 600, 0.06)
    assert np.diff(one_pass[0]).max() > 8
    monkeypatch.setattr(neighbours, "GATHER_CAPACITY", 8)
    two_pass = build_neighbour_list(x, 600, 0.06)
    assert np.array_equal(one_pass[0], two_pass[0]) and np.array_equal(one_pass[1], two_pass[1])
    ref = brute(x, 600, 0.06)
    assert all(set(two_pass[1][two_pass[0][a]:two_pass[0][a + 1]].tolist()) == ref[a] for a in range(600))


def test_cell_order_is_a_permutation():
    rng = np.random.default_rng(2)
    x = rng.uniform(0, 1, size=(500, 2))
    order = cell_order(x, 0.1)
    assert sorted(order.tolist()) == list(range(500))


def test_largest_displacement_is_numpys_and_flags_a_non_finite_position():
    rng = np.random.default_rng(11)
    x_ref = rng.uniform(size=(500, 2))
    x = x_ref + rng.normal(scale=1e-3, size=x_ref.shape)
    d = x - x_ref
    assert largest_displacement(x, x_ref) == np.sqrt(np.max(np.einsum("ij,ij->i", d, d)))
    assert largest_displacement(x[:0], x_ref[:0]) == 0.0
    x[100, 1] = np.nan
    assert np.isnan(largest_displacement(x, x_ref))  # the Verlet list is rebuilt, not kept
