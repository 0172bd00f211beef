"""``survey_{case}.h5`` and ``steady_[{case}_]{f}Hz.h5``: the time history of one run.

HDF5 datasets (one value per sample; :data:`DATASETS` always, the dynamics stage adds
the mesh phase and the contact events) and file attributes (:data:`ATTRS` always, the
dynamics stage adds its bookkeeping). SI units except the transmission errors in um.
The dynamics stage writes it (:func:`dynamics.runs.write_h5` through :func:`write`);
the report reads it (:func:`read`, which names the file and what is missing).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from formats.table import ContractError

#: Datasets every survey / steady-state HDF5 file holds.
DATASETS = (
    "time_s",
    "mesh_frequency_Hz",
    "dte_um",
    "excitation_um",
    "mesh_force_N",
    "contact_state",
    "accel_11_rad_per_s2",
    "accel_12_rad_per_s2",
)
#: Attributes every survey / steady-state HDF5 file holds.
ATTRS = (
    "torque_Nm",
    "static_mesh_force_N",
    "mesh_model",
    "mesh_damping_ratio",
    "sample_rate_Hz",
)


@dataclass
class Run:
    """One simulated time history (a survey or a steady-state run), SI units except TE in um."""

    time_s: np.ndarray
    mesh_frequency_Hz: np.ndarray
    dte_um: np.ndarray
    excitation_um: np.ndarray
    mesh_force_N: np.ndarray
    contact_state: np.ndarray
    accel_11_rad_per_s2: np.ndarray
    accel_12_rad_per_s2: np.ndarray
    attrs: dict = field(default_factory=dict)

    @property
    def static_mesh_force_N(self) -> float:
        return float(self.attrs["static_mesh_force_N"])

    @property
    def sample_rate_Hz(self) -> float:
        return float(self.attrs["sample_rate_Hz"])


def read(path: str | Path, datasets: tuple[str, ...] = DATASETS) -> Run:
    """Read a ``survey_{case}.h5`` or ``steady_{f}Hz.h5`` file.

    Datasets not in ``datasets`` are filled with empty arrays (saves memory when a
    figure needs only a few of them).
    """
    import h5py

    path = Path(path)
    if not path.is_file():
        raise ContractError(f"run file not found: {path}")
    try:
        with h5py.File(path, "r") as h5:
            missing = [d for d in datasets if d not in h5]
            if missing:
                raise ContractError(f"{path}: missing dataset(s) {', '.join(missing)}")
            attrs = {k: _plain(v) for k, v in h5.attrs.items()}
            miss_attrs = [a for a in ATTRS if a not in attrs]
            if miss_attrs:
                raise ContractError(f"{path}: missing attribute(s) {', '.join(miss_attrs)}")
            data = {d: (np.asarray(h5[d][()]) if d in datasets else np.empty(0)) for d in DATASETS}
    except (OSError, KeyError, RuntimeError) as exc:  # truncated, corrupt or not HDF5
        raise ContractError(
            f"{path}: not a readable HDF5 run file ({exc}); delete it and rerun the rule "
            "that writes it (snakemake --cores 2 re-creates a missing output)"
        ) from None
    return Run(**data, attrs=attrs)


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if hasattr(value, "item") and np.ndim(value) == 0:
        return value.item()
    return value


def write(
    path: str | Path,
    data: dict[str, np.ndarray],
    attrs: dict,
    descriptions: dict[str, str] | None = None,
    compress: bool = False,
) -> None:
    """Write ``data`` (at least the :data:`DATASETS`) and ``attrs`` (at least :data:`ATTRS`).

    ``descriptions``: a ``description`` attribute per dataset; ``compress``: gzip level 1
    with shuffle (the dynamics stage's long runs).
    """
    import h5py

    from pipeline.atomic import atomic_path

    missing = [d for d in DATASETS if d not in data] + [a for a in ATTRS if a not in attrs]
    if missing:
        raise KeyError(f"run file {path}: nothing given for {', '.join(missing)}")
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        for name, arr in data.items():
            opts = {}
            if compress:
                opts = dict(compression="gzip", compression_opts=1, shuffle=True)
                opts["chunks"] = True if len(arr) else None
            h5.create_dataset(name, data=arr, **opts)
        for name, text in (descriptions or {}).items():
            h5[name].attrs["description"] = text
        for key, value in attrs.items():
            h5.attrs[key] = value


def write_run(path: str | Path, run: Run) -> None:
    """Write a :class:`Run` (tests and synthetic result trees)."""
    write(path, {name: getattr(run, name) for name in DATASETS}, run.attrs)
