"""Gaussian-process surrogate of the study's outputs over the unknowns' unit cube.

One scikit-learn :class:`~sklearn.gaussian_process.GaussianProcessRegressor` per
scalar output (and one, with several targets, for the K_V curve): an anisotropic
Matern-5/2 kernel times a constant plus a small white-noise term (the steady runs'
K_V carries the tolerance noise of the integrator), fitted on the inputs ``u`` in
[0, 1]^k (the unknowns' quantiles), outputs normalised. It is validated on model runs
it was not trained on (:func:`validate`): the study states that error beside every
index and interval.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np


@dataclass
class Surrogate:
    """Fitted GPs, one per output name (``names``), on ``k`` inputs."""

    names: list[str]
    models: dict[str, object]

    def predict(self, u: np.ndarray, name: str, return_std: bool = False):
        """Mean (and standard deviation) of output ``name`` at the points ``u`` (n, k)."""
        return self.models[name].predict(np.atleast_2d(u), return_std=return_std)


def one_thread():
    """BLAS on one thread, for a whole study (entering it costs ~1 ms: not per call).

    The matrices are small, and on a loaded machine the threads of a parallel BLAS wait
    for each other: a GP prediction took 10x longer with them.
    """
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1)


def _gp(k: int, seed: int):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

    kernel = ConstantKernel(1.0, (1e-3, 1e3)) * Matern(
        length_scale=np.full(k, 0.5), length_scale_bounds=(0.03, 30.0), nu=2.5
    ) + WhiteKernel(1e-4, (1e-8, 1e-1))
    return GaussianProcessRegressor(
        kernel, normalize_y=True, n_restarts_optimizer=1, random_state=seed
    )


def fit(u: np.ndarray, y: dict[str, np.ndarray], seed: int = 0) -> Surrogate:
    """One GP per output of ``y`` (name -> values at the rows of ``u``; 2-D for a curve)."""
    from sklearn.exceptions import ConvergenceWarning

    models = {}
    for name, values in y.items():
        gp = _gp(u.shape[1], seed)
        with warnings.catch_warnings():
            # a length scale at its bound means the output does not depend on that input
            warnings.simplefilter("ignore", ConvergenceWarning)
            gp.fit(u, np.asarray(values, float))
        models[name] = gp
    return Surrogate(list(y), models)


def validate(
    s: Surrogate, u: np.ndarray, y: dict[str, np.ndarray], max_relative_rmse: float = 0.3
) -> list[dict]:
    """Error of the surrogate on held-out runs: one row per scalar output.

    ``rmse`` and ``max_abs_error`` in the output's unit; ``relative_rmse`` = rmse / the
    held-out outputs' standard deviation (0 = exact, 1 = no better than their mean);
    ``coverage_2sd``: fraction of held-out runs within two predicted standard deviations;
    ``passed``: ``relative_rmse <= max_relative_rmse`` (an output the held-out runs do not
    vary passes when the surrogate reproduces it to 1e-9 of its size).
    """
    rows = []
    for name in s.names:
        if name not in y or np.ndim(y[name]) != 1:
            continue  # the curve is validated on its own
        true = np.asarray(y[name], float)
        mean, sd = s.predict(u, name, return_std=True)
        err = mean - true
        spread = float(np.std(true))
        rmse = float(np.sqrt(np.mean(err**2)))
        if spread > 0:
            passed = rmse <= max_relative_rmse * spread
        else:
            passed = rmse <= 1e-9 * max(float(np.max(np.abs(true))), 1e-30)
        rows.append(
            {
                "output": name,
                "n_holdout": len(true),
                "rmse": rmse,
                "max_abs_error": float(np.max(np.abs(err))),
                "holdout_sd": spread,
                "relative_rmse": rmse / spread if spread > 0 else float("nan"),
                "coverage_2sd": float(np.mean(np.abs(err) <= 2.0 * sd + 1e-12)),
                "passed": bool(passed),
            }
        )
    return rows
