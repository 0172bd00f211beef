"""Parse-time checks of the ``sweeps`` section alone (run by pipeline.config.validate).

Only what needs no other section: unique design names, non-empty designs,
distinct grid values, a valid ``figure_x``. Each point's merged config is
validated by :func:`sweeps.design.plan`, which rules/common.smk calls with the
whole config before any job runs.
"""

from __future__ import annotations

from typing import Any

from sweeps.design import check_structure


def check_config(section: dict[str, Any]) -> None:
    """Raise :class:`pipeline.config.ConfigError` naming the design key at fault."""
    check_structure(section or {})
