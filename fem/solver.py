"""Sparse direct solvers: one factorisation, many right-hand sides.

``auto`` is SciPy's SuperLU: with one BLAS thread per job (as ``python -m fem``
sets) it factorises and solves the condensation's ~280 right-hand sides of a
13k-DOF sector in 0.5 s, about 3x faster than MKL Pardiso via ``pypardiso``
(optional, used only when asked for). Measured in ``benchmarks/fem_sweep.py``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

try:  # MKL Pardiso from PyPI; optional
    import pypardiso as _pypardiso
except Exception:  # pragma: no cover - depends on the environment
    _pypardiso = None


def available_backends() -> list[str]:
    """Names of the sparse direct solvers that can be used here."""
    return ["superlu"] + (["pardiso"] if _pypardiso is not None else [])


class Factorized:
    """A factorised sparse matrix; ``solve(B)`` accepts a vector or a 2-D array of columns."""

    def __init__(self, A: sp.spmatrix, backend: str = "auto"):
        if backend == "auto":
            backend = available_backends()[0]
        self.backend = backend
        self.A = sp.csr_matrix(A)
        self.A.sort_indices()
        if backend == "pardiso":
            if _pypardiso is None:
                raise RuntimeError("pypardiso is not installed")
            self._solver = _pypardiso.PyPardisoSolver(mtype=11)
            self._solver.set_statistical_info_off()
            self._solver.factorize(self.A)
        elif backend == "superlu":
            self._lu = spla.splu(sp.csc_matrix(A))
        else:
            raise ValueError(f"unknown sparse solver backend {backend!r}")

    def solve(self, B: np.ndarray) -> np.ndarray:
        B = np.asarray(B, dtype=float)
        if self.backend == "pardiso":
            X = self._solver.solve(self.A, np.ascontiguousarray(B))
            return np.asarray(X).reshape(B.shape)
        return self._lu.solve(B)

    def free(self) -> None:
        if self.backend == "pardiso":
            self._solver.free_memory(everything=True)
