"""The JSON summaries the report writes and reads again (gauges.json, case_comparison.json).

The result files with a fixed format (HDF5 runs, K_V and modal tables, pair.json, the FE
gauge tables and summary) have
their readers in :mod:`formats`; each raises :class:`ContractError` naming the file and
what is missing, so that a change in an upstream format fails loudly instead of
producing a wrong figure.
"""

from __future__ import annotations

import json
from pathlib import Path

from formats.table import ContractError


def read_json(path: str | Path) -> dict:
    """Read a JSON object; :class:`ContractError` naming the file when it is not one."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ContractError(f"{path}: not a readable JSON file: {exc}") from None
    if not isinstance(data, dict):
        raise ContractError(f"{path}: expected a JSON object, got {type(data).__name__}")
    return data
