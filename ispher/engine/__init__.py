"""numba kernels: plain functions of arrays and scalars (no classes, no I/O, no YAML).

All JIT flags live in :mod:`ispher.engine.jit`.
"""
