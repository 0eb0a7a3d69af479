"""The one place for numba JIT flags.

``cache=True`` keeps the compile cost out of every run after the first (it also
keeps the CI run short). ``NUMBA_DISABLE_JIT=1`` runs the same kernels as plain
Python for coverage and readable tracebacks. ``fastmath`` is off on purpose: the
PPE matrix must stay exactly symmetric, which reassociation could break.
"""
from numba import njit, prange  # noqa: F401  (re-exported)

#: serial kernels (small loops, reductions whose order matters for reproducibility)
jit = njit(cache=True, nogil=True)
#: particle loops: one iteration per particle, gather-only (no write races)
jit_parallel = njit(cache=True, nogil=True, parallel=True)
