"""ispher: projection ISPH with a mixed density-invariant / divergence-free PPE source term.

The method follows the thesis in ``shared/seed/thesis.txt`` (restated in PHYSICS.md):
Chorin projection, Shao & Lo (2003) Laplacian, source term
``alpha (rho0 - rho*)/(rho0 dt^2) + (1 - alpha) div(u*)/dt`` (thesis eq. 4.1 / 5.1).
Heavy modules (numba kernels, pyamg) are imported lazily by the simulation.
"""
__version__ = "0.1.0"
