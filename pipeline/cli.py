"""Command-line helpers shared by the stages' ``python -m <stage>`` entry points."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import yaml

from pipeline import config as cfg


def add_params_argument(parser: argparse.ArgumentParser, section: str) -> None:
    """Add ``--params``: the stage's config section as JSON text, or ``@file`` (YAML/JSON).

    Without it the schema defaults are used. Snakemake rules pass the section
    from ``config.yaml`` here, so a stage run by hand with the same ``--params``
    gives the same result.
    """
    parser.add_argument(
        "--params",
        default=None,
        help=f"the '{section}' config section as JSON text or @FILE (YAML or JSON); "
        "default: the schema defaults",
    )


def parse_params(text: str | None, section: str) -> dict[str, Any]:
    """Turn a ``--params`` value into a validated, default-filled section dict."""
    if text is None:
        data: dict[str, Any] = {}
    elif text.startswith("@"):
        data = yaml.safe_load(Path(text[1:]).read_text()) or {}
    else:
        data = json.loads(text)
    if not isinstance(data, dict):
        raise cfg.ConfigError(
            f"--params for '{section}' must be a mapping, got {type(data).__name__}"
        )
    full = cfg.validate({section: data})
    return full[section]
