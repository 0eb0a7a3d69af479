"""The ghost free-surface terms, compiled (ispher/engine/ghosts.py): numpy's interpolation rule and the
numpy expressions of the step's surface model, bit for bit."""
import numpy as np

from ispher.engine.ghosts import ghost_terms, interp
from ispher.engine.kernel import kernel_norm
from ispher.step import ISPHStep, half_plane_tables

H = 0.013


def test_interp_is_numpys_at_nodes_between_them_and_outside():
    tab = half_plane_tables(H, kernel_norm(H), (0.1 * H) ** 2, 1000.0, n=200)
    xp, fp = tab["S"], tab["d"]
    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.uniform(xp[0] - 0.1, xp[-1] + 0.1, 500), xp, [xp[0], xp[-1], -1.0, 2.0]])
    got = np.array([interp(x, xp, fp) for x in xs])
    assert np.array_equal(got, np.interp(xs, xp, fp))
    steps = np.array([0.0, 1.0, 1.0, 2.0, 3.0])  # a repeated node: numpy takes the last one
    vals = np.array([0.0, 1.0, 5.0, 6.0, 7.0])
    for x in (0.5, 1.0, 1.5, 3.0):
        assert interp(x, steps, vals) == np.interp(x, steps, vals)


def test_ghost_terms_are_the_numpy_expressions_they_replace():
    rng = np.random.default_rng(5)
    nf, nc = 300, 360
    tab = half_plane_tables(H, kernel_norm(H), (0.1 * H) ** 2, 1000.0, n=200)
    S = np.concatenate([rng.uniform(0.3, 1.01, nc - 20), np.full(20, 1.0)])
    gs = rng.normal(size=(nc, 2)) * 30.0
    gs[5] = 0.0  # no gradient: the normal falls back to 0
    near = rng.random(nc) < 0.7
    skip = np.zeros(nc + 40, np.bool_)
    skip[nf:nc] = rng.random(nc - nf) < 0.5
    spray = np.zeros(nc, np.bool_)
    spray[:10] = True
    vol = rng.uniform(1e-4, 2e-4, nc + 40)
    st = ISPHStep
    d_min, s0, s1 = st.GHOST_DMIN * H, st.GHOST_S0, st.GHOST_S1
    nrm, d, dirichlet, extra, tg, rg = ghost_terms(S, gs, near, skip, spray, vol, nf, tab["S"], tab["d"], tab["a1"],
                                                   tab["b"], tab["bt"], d_min, s0, s1)
    # the numpy form (ispher.step before it was compiled)
    nrm_ref = -gs / np.maximum(np.linalg.norm(gs, axis=1), 1e-300)[:, None]
    d_ref = np.interp(S, tab["S"], tab["d"])
    dir_ref = ((S <= 0.5) | (d_ref <= d_min) | spray) & ~skip[:nc]
    z = np.clip((s1 - S) / (s1 - s0), 0.0, 1.0)
    taper = z * z * (3.0 - 2.0 * z)
    cut = near & ~dir_ref & ~skip[:nc] & (taper > 0.0)
    extra_ref = np.zeros(nc)
    extra_ref[cut] = taper[cut] * vol[:nc][cut] * np.interp(d_ref[cut], tab["d"], tab["a1"]) / d_ref[cut]
    cf = np.flatnonzero(cut[:nf])
    df, nx, ny = d_ref[cf], nrm_ref[cf, 0], nrm_ref[cf, 1]
    bn = np.interp(df, tab["d"], tab["b"]) * taper[cf]
    bt = np.interp(df, tab["d"], tab["bt"]) * taper[cf]
    tg_ref = np.zeros((nf, 3))
    tg_ref[cf, 0] = -(bn * nx * nx + bt * ny * ny)
    tg_ref[cf, 1] = -(bn - bt) * nx * ny
    tg_ref[cf, 2] = -(bn * ny * ny + bt * nx * nx)
    rg_ref = np.zeros((nf, 2))
    rg_ref[cf] = (bn / df)[:, None] * nrm_ref[cf]
    for got, ref in ((nrm, nrm_ref), (d, d_ref), (dirichlet, dir_ref), (extra, extra_ref), (tg, tg_ref),
                     (rg, rg_ref)):
        assert np.array_equal(got, ref)
    assert cut[:nf].sum() > 20 and cut[nf:].any() and dir_ref.any()  # every branch is exercised
