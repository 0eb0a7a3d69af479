"""The pressure Poisson equation: matrix assembly (numba, straight into CSR) and the solver policy."""
from .solver import PPEResult, PPESolver, solve_ppe

__all__ = ["PPEResult", "PPESolver", "solve_ppe"]
