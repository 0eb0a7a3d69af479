"""ispher: projection ISPH with a mixed density-invariant / divergence-free PPE source term.

The method follows the thesis in ``shared/seed/thesis.txt`` (restated in PHYSICS.md):
Chorin projection, Shao & Lo (2003) Laplacian, source term
``alpha (rho0 - rho*)/(rho0 dt^2) + (1 - alpha) div(u*)/dt`` (thesis eq. 4.1 / 5.1).
Heavy modules (numba kernels, pyamg) are imported lazily by the simulation.
"""
import os as _os

# BLAS threads: the PPE's vectors (1e4-1e5 entries) are too short for OpenBLAS to gain from
# threads, and its spinning threads compete with numba's: measured 40 % slower AMG V-cycles on
# 23 000 unknowns (tools/bench.py). Set before numpy loads; a user's own setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")

__version__ = "0.1.0"
