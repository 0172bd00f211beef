"""``results/dynamics/steady_[{case}_]{f}Hz.json`` (+ ``.h5``): one constant-speed run.

The figures of merit of a steady run at mesh frequency ``f`` (the JSON, written by
:func:`dynamics.runs.steady_summary`) and its time history (the HDF5, the datasets of
:mod:`formats.history`). The run of the configured ``dynamics.mesh_model``
has no case in its name (the report's runs); the other cases' runs have.
"""

from __future__ import annotations

from formats.labels import number


def name(frequency_Hz: float | str, case: str | None = None, suffix: str = ".json") -> str:
    """File name of a steady run: (6533.3) -> 'steady_6533.3Hz.json', with a case
    ('paper') -> 'steady_paper_6533.3Hz.json'. A string frequency is taken as a label."""
    label = frequency_Hz if isinstance(frequency_Hz, str) else number(frequency_Hz)
    return f"steady_{label}Hz{suffix}" if case is None else f"steady_{case}_{label}Hz{suffix}"
