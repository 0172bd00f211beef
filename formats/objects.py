"""Result files that hold one JSON object: reading one and checking its numbers.

The JSON formats (:mod:`formats.steady`, :mod:`formats.fem_summary`,
:mod:`formats.calibration`) read through :func:`read` and check their figures with
:func:`non_finite`, so a bad file is refused with the same kind of message naming it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from formats.table import ContractError


def read(path: str | Path, what: str) -> dict[str, Any]:
    """The JSON object in ``path``; ``what`` names the file's kind in the error.

    Raises
    ------
    ContractError
        Naming the file when it is unreadable, not JSON or not a JSON object.
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ContractError(f"{path}: not a readable {what} ({exc})") from None
    return require_object(path, data)


def require_object(path: str | Path, data: Any) -> dict[str, Any]:
    """``data`` itself when it is a JSON object (a dict), else a ContractError."""
    if not isinstance(data, dict):
        raise ContractError(f"{path}: expected a JSON object, got {type(data).__name__}")
    return data


def is_finite_number(x: Any) -> bool:
    """A finite int or float (a bool is not a number here)."""
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def non_finite(data: dict[str, Any], keys: tuple[str, ...]) -> list[str]:
    """The ``keys`` of ``data`` that are missing or hold no finite number."""
    return [k for k in keys if not is_finite_number(data.get(k))]
